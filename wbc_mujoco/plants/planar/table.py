"""The ``[spacecraft]`` table of a scenario file (with the ``[actuators]`` and ``[sensors]``
tables, ``hardware_table.py``), and the dotted parameter names under them.

    [spacecraft]                name = "table1"
    [spacecraft.bus]            BusParams fields
    [[spacecraft.appendages]]   AppendageParams fields, one table per panel (side = ...); or its
                                physical data (``plants/appendages/lattice_fit.py``); or, with
                                ``model = "hinged" | "beam" | "modal"``, another appendage
                                model (``plants/appendages/structures.py``: not swept by name)

A panel's fields are named by its side (``spacecraft.appendages.left.kx_n_per_m``), both
in error messages and as sweep parameters; so are the hardware's
(``actuators.thrusters.thrust_error_std``, ``sensors.bus_pos.white_std``,
``sensors.noise_scale``).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from wbc_mujoco.config.schema import construct, fields, replace_within, table, unknown_keys
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants import hardware_table
from wbc_mujoco.plants.appendages.planar_panels import is_physical, physical_appendage
from wbc_mujoco.plants.appendages.structures import parse_structure
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.naming import SIDES
from wbc_mujoco.plants.planar.params import AppendageParams, BusParams, SpacecraftParams

__all__ = ["TABLE", "get_parameter", "parameter_names", "parse_spacecraft", "with_parameters"]

TABLE = "spacecraft"
EXTRA_TABLES = hardware_table.TABLES  # the [actuators] and [sensors] tables


def _appendage_path(raw: dict[str, Any], index: int) -> str:
    side = raw.get("side")
    return f"{TABLE}.appendages.{side}" if isinstance(side, str) and side in SIDES else f"{TABLE}.appendages[{index}]"


def _appendage(raw: dict[str, Any], where: str, bus: BusParams | None) -> AppendageParams:
    """A panel: springs as typed, or fitted to its physical data (``plants/appendages``)."""
    if is_physical(raw):
        return physical_appendage(raw, where, bus)
    return construct(AppendageParams, raw, where, fields(AppendageParams))


def parse_spacecraft(doc: dict[str, Any], extra: dict[str, Any] | None = None) -> SpacecraftParams:
    """SpacecraftParams from the table (and the hardware tables in ``extra``, by name),
    every problem reported under its field path."""
    problems = Problems()
    extra = extra or {}
    actuators = problems.attempt(lambda: hardware_table.parse_actuators(extra.get("actuators", {})))
    sensors = problems.attempt(lambda: hardware_table.parse_sensors(extra.get("sensors", {})))
    for err in unknown_keys(doc, ["name", "bus", "appendages"], TABLE):
        problems.add(err)
    bus = problems.attempt(lambda: construct(BusParams, table(doc, "bus", TABLE), f"{TABLE}.bus", fields(BusParams)))
    apps_raw = doc.get("appendages")
    apps: list[AppendageParams | None]
    if apps_raw is None:
        apps, structures = [AppendageParams(side="left"), AppendageParams(side="right")], []
    elif not isinstance(apps_raw, list) or not apps_raw or not all(isinstance(a, dict) for a in apps_raw):
        problems.add(
            ParameterError(
                f"{TABLE}.appendages", apps_raw, f"must be a non-empty array of tables [[{TABLE}.appendages]]"
            )
        )
        apps, structures = [], []
    else:
        lattices = [(i, a) for i, a in enumerate(apps_raw) if a.get("model", "lattice") == "lattice"]
        apps = [problems.attempt(lambda a=a, i=i: _appendage(a, _appendage_path(a, i), bus)) for i, a in lattices]
        structures = [
            problems.attempt(lambda a=a, i=i: parse_structure(a, _appendage_path(a, i)))
            for i, a in enumerate(apps_raw)
            if a.get("model", "lattice") != "lattice"
        ]
    name = doc.get("name", "table1")
    problems.raise_if_any()
    try:
        sc = SpacecraftParams(
            name=name,
            bus=bus,  # type: ignore[arg-type]
            appendages=tuple(a for a in apps if a is not None),
            structures=tuple(s for s in structures if s is not None),
        )
    except ParameterError as err:
        raise err.within(TABLE) from None
    try:
        sc = dataclasses.replace(sc, actuators=actuators, sensors=sensors)
    except ParameterError as err:
        raise ParameterError.several([err]) from None
    _check_sensor_names(sc)
    return sc


def parameter_names(sc: SpacecraftParams) -> list[str]:
    """Every dotted parameter under the table a sweep may vary."""
    names = [f"{TABLE}.bus.{f}" for f in fields(BusParams) if f != "size_m"]  # numbers only
    for app in sc.appendages:
        names += [f"{TABLE}.appendages.{app.side}.{f}" for f in fields(AppendageParams) if f != "side"]
    spatial_only = ("actuators.wheel.cant_angle_deg",)  # a six-DOF wheel set's
    return names + [n for n in hardware_table.parameter_names(sc) if n not in spatial_only]


def get_parameter(sc: SpacecraftParams, name: str) -> Any:
    parts = name.split(".")
    if parts[0] in EXTRA_TABLES:
        return hardware_table.get_parameter(sc, name)
    if parts[1] == "bus":
        return getattr(sc.bus, parts[2])
    return getattr(sc.appendage(parts[2]), parts[3])  # type: ignore[arg-type]


def with_parameters(sc: SpacecraftParams, values: dict[str, Any]) -> SpacecraftParams:
    """sc with the dotted values set (names already checked), validated."""
    bus: dict[str, Any] = {}
    apps: dict[str, dict[str, Any]] = {}
    hardware = {name: value for name, value in values.items() if name.split(".")[0] in EXTRA_TABLES}
    if hardware:
        sc = hardware_table.with_parameters(sc, hardware)
    for name, value in values.items():
        parts = name.split(".")
        if parts[0] in EXTRA_TABLES:
            continue
        if parts[1] == "bus":
            bus[parts[2]] = value
        else:
            apps.setdefault(parts[2], {})[parts[3]] = value
    if not bus and not apps:
        return sc
    new_bus = replace_within(sc.bus, bus, f"{TABLE}.bus")
    new_apps = tuple(replace_within(a, apps.get(a.side, {}), f"{TABLE}.appendages.{a.side}") for a in sc.appendages)
    return dataclasses.replace(sc, bus=new_bus, appendages=new_apps)


def sensor_names(sc: SpacecraftParams) -> list[str]:
    """Every name a ``[sensors.NAME]`` table may use: the groups, then each sensor the
    spacecraft's reader and actuators offer."""
    from wbc_mujoco.plants.planar.lattice import spacecraft_springs

    roots = [s.name for s in spacecraft_springs(sc) if s.is_root]
    names = [*nm.SENSOR_GROUPS, nm.SENSOR_BUS_POS, nm.SENSOR_BUS_THETA, nm.SENSOR_SYSTEM_COM]
    names += list(nm.sensor_group("applied", roots))
    for group in ("loadcell_length", "loadcell_rate", "loadcell_vector"):
        names += list(nm.sensor_group(group, roots))
    if sc.actuators.torque == "wheel":
        names.append(nm.SENSOR_WHEEL_TORQUE)
    return list(dict.fromkeys(names))


def _check_sensor_names(sc: SpacecraftParams) -> None:
    """ParameterError for every ``[sensors.NAME]`` that names no sensor of this spacecraft."""
    problems = Problems()
    for err in hardware_table.unknown_sensor_names(sc.sensors.specs, sensor_names(sc), nm.SENSOR_GROUPS):
        problems.add(err)
    if sc.actuators.torque != "wheel" and any(n == "wheel_speed" for n, _ in sc.sensors.specs):
        problems.add(ParameterError("sensors.wheel_speed", "(table)", 'needs a reaction wheel (torque = "wheel")'))
    problems.raise_if_any()
