"""Scenario files (TOML) -> validated, frozen descriptions of a run.

A scenario names the spacecraft, the controller, the reference and the simulation
settings; every field the paper leaves open is a field here. Unknown keys are errors, and
every error is one line: ``FILE: FIELD = VALUE: what is allowed``. See ``scenarios/`` for
examples and the README for the schema.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from wbc_mujoco.controllers.force_wbc import ForceWbc, ForceWbcGains
from wbc_mujoco.errors import ParameterError, ScenarioError
from wbc_mujoco.params import AppendageParams, BusParams, SimulationParams, SpacecraftParams, check_positive
from wbc_mujoco.references import Constant, PiecewiseLinear, Ramp, Reference, Signal, path_through_waypoints

T = TypeVar("T")
PLANAR_AXES = ("x", "y", "theta")
CONTROLLER_TYPES = ("force_wbc",)


@dataclass(frozen=True)
class ForceWbcSpec:
    """The [controller] table of a force-WBC scenario (defaults: the core issue's)."""

    k0x_n_per_m: float = 1000.0
    k0y_n_per_m: float = 1000.0
    kt_nm_per_rad: float = 500.0
    moment_axis: str = "system_com"
    use_interface: bool = True
    design_kx_n_per_m: float = 7000.0
    design_ky_n_per_m: float = 8000.0
    design_kd_n_per_m: float = 10000.0
    design_mass_kg: float = 0.2
    zc_override: tuple[float | None, float | None, float | None] = (None, None, None)
    z0_override: tuple[float | None, float | None, float | None] = (None, None, None)

    def gains(self, bus: BusParams) -> ForceWbcGains:
        base = ForceWbcGains.planar(
            bus,
            self.k0x_n_per_m,
            self.k0y_n_per_m,
            self.kt_nm_per_rad,
            self.design_kx_n_per_m,
            self.design_ky_n_per_m,
            self.design_kd_n_per_m,
            self.design_mass_kg,
            use_interface=self.use_interface,
            moment_axis=self.moment_axis,
        )
        zc = tuple(o if o is not None else z for o, z in zip(self.zc_override, base.zc, strict=True))
        z0 = tuple(o if o is not None else z for o, z in zip(self.z0_override, base.z0, strict=True))
        return dataclasses.replace(base, zc=zc, z0=z0)


@dataclass(frozen=True)
class Scenario:
    """Everything one run needs.

    Attributes:
        id: scenario identifier (the file stem unless the file says otherwise).
        title: one line for reports.
        horizon_s: simulated time.
        simulation: physics and loop settings.
        spacecraft: the spacecraft.
        controller: the controller settings.
        reference: x, y, theta references.
        source: the file it came from, if any.
    """

    id: str
    title: str
    horizon_s: float
    simulation: SimulationParams
    spacecraft: SpacecraftParams
    controller: ForceWbcSpec
    reference: Reference
    source: Path | None = None
    paper: dict[str, Any] = field(default_factory=dict)

    def make_controller(self) -> ForceWbc:
        return ForceWbc(self.controller.gains(self.spacecraft.bus), self.reference)


def _fields(cls: type) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def _check_keys(table: dict[str, Any], allowed: list[str], where: str) -> None:
    for key in table:
        if key not in allowed:
            raise ParameterError(
                f"{where}.{key}" if where else key, table[key], f"unknown field; allowed: {', '.join(allowed)}"
            )


def _table(doc: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(f"{where}{key}", value, "must be a table")
    return value


def _construct(cls: Callable[..., T], table: dict[str, Any], where: str, allowed: list[str]) -> T:
    _check_keys(table, allowed, where)
    try:
        return cls(**table)
    except ParameterError as err:
        raise err.within(where) from None
    except TypeError as err:  # a missing required field
        raise ParameterError(where, table, f"incomplete: {err}") from None


def _spacecraft(table: dict[str, Any]) -> SpacecraftParams:
    _check_keys(table, ["name", "bus", "appendages"], "spacecraft")
    bus = _construct(BusParams, _table(table, "bus", "spacecraft."), "spacecraft.bus", _fields(BusParams))
    apps_raw = table.get("appendages")
    if apps_raw is None:
        apps = (AppendageParams(side="left"), AppendageParams(side="right"))
    else:
        if not isinstance(apps_raw, list) or not all(isinstance(a, dict) for a in apps_raw):
            raise ParameterError(
                "spacecraft.appendages", apps_raw, "must be an array of tables [[spacecraft.appendages]]"
            )
        apps = tuple(
            _construct(AppendageParams, a, f"spacecraft.appendages[{i}]", _fields(AppendageParams))
            for i, a in enumerate(apps_raw)
        )
    try:
        return SpacecraftParams(name=table.get("name", "table1"), bus=bus, appendages=apps)
    except ParameterError as err:
        raise err.within("spacecraft") from None


_IMPEDANCE_KEYS = {f"zc{a}": a for a in ("x", "y", "t")} | {f"z0{a}": a for a in ("x", "y", "t")}


def _controller(table: dict[str, Any]) -> ForceWbcSpec:
    kind = table.get("type", "force_wbc")
    if kind not in CONTROLLER_TYPES:
        raise ParameterError("controller.type", kind, f"must be one of {', '.join(CONTROLLER_TYPES)}")
    plain = {k: v for k, v in table.items() if k != "type" and k not in _IMPEDANCE_KEYS}
    allowed = [f for f in _fields(ForceWbcSpec) if not f.endswith("_override")]
    _check_keys(plain, allowed + list(_IMPEDANCE_KEYS), "controller")
    zc: list[float | None] = [None, None, None]
    z0: list[float | None] = [None, None, None]
    for key, axis in _IMPEDANCE_KEYS.items():
        if key in table:
            check_positive(f"controller.{key}", table[key])
            (zc if key.startswith("zc") else z0)["xyt".index(axis)] = table[key]
    spec = _construct(
        ForceWbcSpec,
        {**plain, "zc_override": tuple(zc), "z0_override": tuple(z0)},
        "controller",
        allowed + ["zc_override", "z0_override"],
    )
    if not isinstance(spec.use_interface, bool):
        raise ParameterError("controller.use_interface", spec.use_interface, "must be true or false")
    return spec


def _signal(table: dict[str, Any], where: str) -> Signal:
    kind = table.get("type", "ramp")
    body = {k: v for k, v in table.items() if k != "type"}
    if kind == "ramp":
        return _construct(Ramp, body, where, _fields(Ramp))
    if kind == "constant":
        return _construct(Constant, body, where, _fields(Constant))
    if kind == "piecewise_linear":
        _check_keys(body, ["times_s", "values"], where)
        return _construct(PiecewiseLinear, body, where, _fields(PiecewiseLinear))
    raise ParameterError(f"{where}.type", kind, "must be one of ramp, constant, piecewise_linear")


def _reference(table: dict[str, Any]) -> Reference:
    allowed = [*PLANAR_AXES, "path"]
    _check_keys(table, allowed, "reference")
    signals: dict[str, Signal] = {}
    if "path" in table:
        path = table["path"]
        _check_keys(path, ["waypoints", "leg_duration_s", "start_s"], "reference.path")
        if "x" in table or "y" in table:
            raise ParameterError("reference.path", "with x/y", "give either a path or x and y signals, not both")
        points = path.get("waypoints")
        if not isinstance(points, list) or not all(isinstance(p, list) and len(p) == 2 for p in points):
            raise ParameterError("reference.path.waypoints", points, "must be a list of [x, y] pairs in metres")
        try:
            signals["x"], signals["y"] = path_through_waypoints(
                [(p[0], p[1]) for p in points], path.get("leg_duration_s", 1.0), path.get("start_s", 0.0)
            )
        except ParameterError as err:
            raise err.within("reference.path") from None
    for axis in PLANAR_AXES:
        if axis in table:
            sub = table[axis]
            if not isinstance(sub, dict):
                raise ParameterError(f"reference.{axis}", sub, "must be a table")
            signals[axis] = _signal(sub, f"reference.{axis}")
    return Reference(tuple(signals.get(a, Constant(0.0)) for a in PLANAR_AXES))


TOP_LEVEL = ["id", "title", "horizon_s", "simulation", "spacecraft", "controller", "reference", "paper"]


def parse_scenario(doc: dict[str, Any], scenario_id: str, source: Path | None = None) -> Scenario:
    """A scenario from a parsed TOML document; raises ParameterError on bad fields."""
    _check_keys(doc, TOP_LEVEL, "")
    horizon = doc.get("horizon_s")
    check_positive("horizon_s", horizon)  # type: ignore[arg-type]
    sim = _construct(SimulationParams, _table(doc, "simulation", ""), "simulation", _fields(SimulationParams))
    ident = doc.get("id", scenario_id)
    if not isinstance(ident, str) or not ident:
        raise ParameterError("id", ident, "must be a non-empty string")
    return Scenario(
        id=ident,
        title=str(doc.get("title", ident)),
        horizon_s=float(horizon),  # type: ignore[arg-type]
        simulation=sim,
        spacecraft=_spacecraft(_table(doc, "spacecraft", "")),
        controller=_controller(_table(doc, "controller", "")),
        reference=_reference(_table(doc, "reference", "")),
        source=source,
        paper=_table(doc, "paper", ""),
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Raises:
        ScenarioError: with a one-line message naming the file, the field and the problem.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise ScenarioError(f"{path}: cannot read: {err}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"{path}: not valid TOML: {err}") from None
    try:
        return parse_scenario(doc, path.stem, path)
    except ParameterError as err:
        raise ScenarioError(f"{path}: {err}") from None


def scenario_files(directory: str | Path) -> list[Path]:
    """Every scenario file in a directory, sorted by name."""
    return sorted(Path(directory).glob("*.toml"))
