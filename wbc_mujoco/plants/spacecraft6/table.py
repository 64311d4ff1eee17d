"""The ``[spacecraft6]`` table of a scenario file, and the dotted parameter names under it.

    [spacecraft6]            name = "table1_6dof"
    [spacecraft6.bus]        Bus6Params fields (inertia_kgm2: a 3x3 array of arrays)
    [[spacecraft6.panels]]   Panel6Params fields, one table per panel (side = ...); or, with
                             ``model = "hinged" | "beam" | "modal"``, another appendage model
                             (``plants/appendages/structures.py``, its six-DOF defaults: a
                             hinged array flaps about y; not swept by name)
    [actuators], [sensors]   as for a planar spacecraft (``plants/hardware_table.py``); the
                             jets of an explicit thruster set are (x, y, z)

A panel's fields are named by its side (``spacecraft6.panels.left.thickness_m``), both in
error messages and as sweep parameters. The bus inertia tensor is not a sweep parameter
(a sweep varies numbers); every other number is.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Final

from wbc_mujoco.config.schema import construct, fields, replace_within, table, unknown_keys
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants import hardware_table
from wbc_mujoco.plants.appendages.lattice_fit import PHYSICAL_KEYS
from wbc_mujoco.plants.appendages.structures import parse_structure
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.naming import SIDES
from wbc_mujoco.plants.spacecraft6.params import Bus6Params, Panel6Params, Spacecraft6Params

__all__ = [
    "BUS_SWEEP_FIELDS",
    "EXTRA_TABLES",
    "TABLE",
    "get_parameter",
    "parameter_names",
    "parse_spacecraft6",
    "sensor_names",
    "with_parameters",
]

TABLE: Final = "spacecraft6"
EXTRA_TABLES: Final = hardware_table.TABLES  # the [actuators] and [sensors] tables
BUS_SWEEP_FIELDS: Final = ("mass_kg", "bar_height_m", "attach_offset_x_m")


def _lattice_panel(raw: dict[str, Any], where: str) -> Panel6Params:
    """A lattice panel of its springs; one given by its physical data is refused in one line
    (the fit is the planar lattice's: the six-DOF panel's webs and thickness have none)."""
    physical = [key for key in PHYSICAL_KEYS if key in raw]
    if physical:
        raise ParameterError(
            f"{where}.{physical[0]}",
            raw[physical[0]],
            "a panel by its physical data is fitted for the planar kind only (a six-DOF panel's webs "
            'and thickness have no fit): give its springs, or its modes (model = "modal")',
        )
    return construct(Panel6Params, raw, where, fields(Panel6Params))


def _panel_path(raw: dict[str, Any], index: int) -> str:
    side = raw.get("side")
    return f"{TABLE}.panels.{side}" if isinstance(side, str) and side in SIDES else f"{TABLE}.panels[{index}]"


def parse_spacecraft6(doc: dict[str, Any], extra: dict[str, Any] | None = None) -> Spacecraft6Params:
    """Spacecraft6Params from the table (and the hardware tables in ``extra``, by name),
    every problem reported under its field path."""
    problems = Problems()
    extra = extra or {}
    actuators = problems.attempt(lambda: hardware_table.parse_actuators(extra.get("actuators", {})))
    sensors = problems.attempt(lambda: hardware_table.parse_sensors(extra.get("sensors", {})))
    for err in unknown_keys(doc, ["name", "bus", "panels"], TABLE):
        problems.add(err)
    bus = problems.attempt(lambda: construct(Bus6Params, table(doc, "bus", TABLE), f"{TABLE}.bus", fields(Bus6Params)))
    raw = doc.get("panels")
    panels: list[Panel6Params | None]
    structures: list[Any] = []
    if raw is None:
        panels = [Panel6Params(side="left"), Panel6Params(side="right")]
    elif not isinstance(raw, list) or not raw or not all(isinstance(a, dict) for a in raw):
        problems.add(ParameterError(f"{TABLE}.panels", raw, f"must be a non-empty array of tables [[{TABLE}.panels]]"))
        panels = []
    else:
        panels = [
            problems.attempt(lambda a=a, i=i: _lattice_panel(a, _panel_path(a, i)))
            for i, a in enumerate(raw)
            if a.get("model", "lattice") == "lattice"
        ]
        structures = [
            problems.attempt(lambda a=a, i=i: parse_structure(a, _panel_path(a, i), spatial=True))
            for i, a in enumerate(raw)
            if a.get("model", "lattice") != "lattice"
        ]
    name = doc.get("name", "table1_6dof")
    problems.raise_if_any()
    try:
        sc = Spacecraft6Params(
            name=name,
            bus=bus,  # type: ignore[arg-type]
            panels=tuple(a for a in panels if a is not None),
            structures=tuple(s for s in structures if s is not None),
        )
    except ParameterError as err:
        raise err.within(TABLE) from None
    try:
        sc = dataclasses.replace(sc, actuators=actuators, sensors=sensors)
    except ParameterError as err:
        raise ParameterError.several([err]) from None
    unknown = hardware_table.unknown_sensor_names(sc.sensors.specs, sensor_names(sc), nm.SENSOR_GROUPS)
    if unknown:
        raise ParameterError.several(unknown)
    return sc


def sensor_names(sc: Spacecraft6Params) -> list[str]:
    """Every name a ``[sensors.NAME]`` table may use: the groups, then each sensor."""
    from wbc_mujoco.plants.spacecraft6.lattice import spacecraft_springs

    roots = [s.name for s in spacecraft_springs(sc) if s.is_root]
    names = [*nm.SENSOR_GROUPS, nm.SENSOR_BUS_POS, nm.SENSOR_BUS_QUAT, nm.SENSOR_SYSTEM_COM]
    names += list(nm.sensor_group("applied", roots))
    for group in ("loadcell_length", "loadcell_rate", "loadcell_vector"):
        names += list(nm.sensor_group(group, roots))
    return list(dict.fromkeys(names))


def parameter_names(sc: Spacecraft6Params) -> list[str]:
    """Every dotted parameter under the table a sweep may vary."""
    names = [f"{TABLE}.bus.{f}" for f in BUS_SWEEP_FIELDS]
    for panel in sc.panels:
        names += [f"{TABLE}.panels.{panel.side}.{f}" for f in fields(Panel6Params) if f != "side"]
    return names + hardware_table.parameter_names(sc)


def get_parameter(sc: Spacecraft6Params, name: str) -> Any:
    parts = name.split(".")
    if parts[0] in EXTRA_TABLES:
        return hardware_table.get_parameter(sc, name)
    if parts[1] == "bus":
        return getattr(sc.bus, parts[2])
    return getattr(sc.panel(parts[2]), parts[3])  # type: ignore[arg-type]


def with_parameters(sc: Spacecraft6Params, values: dict[str, Any]) -> Spacecraft6Params:
    """sc with the dotted values set (names already checked), validated."""
    bus: dict[str, Any] = {}
    panels: dict[str, dict[str, Any]] = {}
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
            panels.setdefault(parts[2], {})[parts[3]] = value
    if not bus and not panels:
        return sc
    new_bus = replace_within(sc.bus, bus, f"{TABLE}.bus")
    new_panels = tuple(replace_within(a, panels.get(a.side, {}), f"{TABLE}.panels.{a.side}") for a in sc.panels)
    try:
        return dataclasses.replace(sc, bus=new_bus, panels=new_panels)
    except ParameterError as err:
        raise err.within(TABLE) from None
