"""The ``[actuators]`` and ``[sensors]`` tables of a spacecraft's scenario file (every
spacecraft kind reads them): parsing (every problem under its field path), the check of
the names a ``[sensors.NAME]`` uses against the kind's own list, and the dotted parameter
names a sweep may vary under them.

    [actuators]                  forces, torque
    [actuators.saturation]       SaturationParams fields
    [actuators.thrusters]        ThrustersParams fields (but ``set``)
    [[actuators.thrusters.set]]  ThrusterParams fields, one table per thruster
    [actuators.wheel]            WheelParams fields
    [sensors]                    noise_scale
    [sensors.NAME]               SensorNoiseParams fields; NAME a sensor or a group
"""

from __future__ import annotations

import dataclasses
from typing import Any, Final

from wbc_mujoco.actuators.saturation import SaturationParams
from wbc_mujoco.actuators.thrusters import ThrusterParams
from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.config.schema import construct, fields, table, unknown_keys
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants.hardware import ActuatorsParams, SensorsParams, ThrustersParams
from wbc_mujoco.sensing.noise import SensorNoiseParams

__all__ = [
    "TABLES",
    "get_parameter",
    "parameter_names",
    "parse_actuators",
    "parse_sensors",
    "unknown_sensor_names",
    "with_parameters",
]

TABLES: Final = ("actuators", "sensors")
_PARTS: Final = {"saturation": SaturationParams, "thrusters": ThrustersParams, "wheel": WheelParams}
_NUMBERS: Final = ("float", "float | None", "int")


def _numbers(cls: type) -> list[str]:
    """The numeric fields of a parameter dataclass (what a sweep may vary)."""
    return [f.name for f in dataclasses.fields(cls) if f.type in _NUMBERS]


def _thrusters(raw: dict[str, Any], where: str) -> ThrustersParams:
    problems = Problems()
    body = {k: v for k, v in raw.items() if k != "set"}
    entries = raw.get("set", [])
    thrusters: list[ThrusterParams] = []
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        problems.add(ParameterError(f"{where}.set", entries, f"must be an array of tables [[{where}.set]]"))
    elif "set" in raw and not entries:  # an empty set is not the default: say so, not guess
        problems.add(
            ParameterError(
                f"{where}.set",
                entries,
                "is empty: list at least four thrusters, or leave set out for the eight corner jets",
            )
        )
    else:
        for i, entry in enumerate(entries):
            path = f"{where}.set[{i}]"
            made = problems.attempt(lambda e=entry, p=path: construct(ThrusterParams, e, p, fields(ThrusterParams)))
            if made is not None:
                thrusters.append(made)
    allowed = [f for f in fields(ThrustersParams) if f != "set"] + ["set"]
    out = problems.attempt(lambda: construct(ThrustersParams, body, where, allowed))
    problems.raise_if_any()
    assert out is not None
    if thrusters:
        try:
            return dataclasses.replace(out, set=tuple(thrusters))
        except ParameterError as err:
            raise err.within(where) from None
    return out


def parse_actuators(doc: dict[str, Any]) -> ActuatorsParams:
    """ActuatorsParams from the ``[actuators]`` table (an empty table: the ideal motors)."""
    if not isinstance(doc, dict):
        raise ParameterError("actuators", doc, "must be a table")
    problems = Problems()
    for err in unknown_keys(doc, ["forces", "torque", *_PARTS], "actuators"):
        problems.add(err)
    parts: dict[str, Any] = {}
    for name, cls in _PARTS.items():
        if name not in doc:
            continue
        where = f"actuators.{name}"
        raw = problems.attempt(lambda n=name: table(doc, n, "actuators"))
        if raw is None:
            continue
        if cls is ThrustersParams:
            parts[name] = problems.attempt(lambda r=raw, w=where: _thrusters(r, w))
        else:
            parts[name] = problems.attempt(lambda r=raw, w=where, c=cls: construct(c, r, w, fields(c)))
    problems.raise_if_any()
    top = {k: doc[k] for k in ("forces", "torque") if k in doc}
    try:
        return ActuatorsParams(**top, **parts)
    except ParameterError as err:
        raise err.within("actuators") from None


def parse_sensors(doc: dict[str, Any]) -> SensorsParams:
    """SensorsParams from the ``[sensors]`` table; the names are checked against the model
    later (``check_sensor_names``), once the spacecraft is known."""
    if not isinstance(doc, dict):
        raise ParameterError("sensors", doc, "must be a table")
    problems = Problems()
    specs: list[tuple[str, SensorNoiseParams]] = []
    for name, raw in doc.items():
        if name == "noise_scale":
            continue
        if not isinstance(raw, dict):
            problems.add(ParameterError(f"sensors.{name}", raw, "must be a table of one sensor's (or group's) figures"))
            continue
        where = f"sensors.{name}"
        spec = problems.attempt(lambda r=raw, w=where: construct(SensorNoiseParams, r, w, fields(SensorNoiseParams)))
        if spec is not None:
            specs.append((name, spec))
    problems.raise_if_any()
    try:
        return SensorsParams(noise_scale=doc.get("noise_scale", 1.0), specs=tuple(specs))
    except ParameterError as err:
        raise err.within("sensors") from None


def unknown_sensor_names(specs: Any, allowed: list[str], groups: tuple[str, ...]) -> list[ParameterError]:
    """A problem for every ``[sensors.NAME]`` of ``specs`` (name, figures) pairs that is not
    in ``allowed`` (the kind's groups, then each sensor of this spacecraft)."""
    return [
        ParameterError(f"sensors.{name}", "(table)", f"no such sensor or group; groups: {', '.join(groups)}")
        for name, _ in specs
        if name not in allowed
    ]


def parameter_names(sc: Any) -> list[str]:
    """The dotted hardware parameters a sweep may vary (the tables the scenario has)."""
    names = []
    for part, cls in _PARTS.items():
        if getattr(sc.actuators, part) is not None:
            names += [f"actuators.{part}.{f}" for f in _numbers(cls)]
    names.append("sensors.noise_scale")
    for name, _ in sc.sensors.specs:
        names += [f"sensors.{name}.{f}" for f in _numbers(SensorNoiseParams)]
    return names


def get_parameter(sc: Any, name: str) -> Any:
    parts = name.split(".")
    if parts[0] == "actuators":
        return getattr(getattr(sc.actuators, parts[1]), parts[2])
    if parts[1] == "noise_scale":
        return sc.sensors.noise_scale
    spec = sc.sensors.spec(parts[1])
    return None if spec is None else getattr(spec, parts[2])


def with_parameters(sc: Any, values: dict[str, Any]) -> Any:
    """sc with the dotted hardware values set (names already checked), validated."""
    actuators, sensors = sc.actuators, sc.sensors
    try:
        for name, value in values.items():
            parts = name.split(".")
            if parts[0] == "actuators":
                part = dataclasses.replace(getattr(actuators, parts[1]), **{parts[2]: value})
                actuators = dataclasses.replace(actuators, **{parts[1]: part})
            elif parts[1] == "noise_scale":
                sensors = dataclasses.replace(sensors, noise_scale=value)
            else:
                specs = tuple(
                    (n, dataclasses.replace(s, **{parts[2]: value}) if n == parts[1] else s) for n, s in sensors.specs
                )
                sensors = dataclasses.replace(sensors, specs=specs)
    except ParameterError as err:
        raise ParameterError.several([ParameterError(name, err.value, err.allowed)]) from None
    return dataclasses.replace(sc, actuators=actuators, sensors=sensors)
