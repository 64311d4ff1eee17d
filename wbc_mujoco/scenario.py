"""Scenario files (TOML) -> validated, frozen descriptions of a run.

A scenario names the plant (a planar spacecraft or a 1-D chain), the controller, the
reference and the simulation settings; every field the paper leaves open is a field here.
Unknown keys are errors, and every error is one line: ``FILE: FIELD = VALUE: what is
allowed``. See ``scenarios/`` for examples and the README for the schema.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final, TypeVar

from wbc_mujoco.controller_specs import CHAIN_CONTROLLERS, SPACECRAFT_CONTROLLERS, ControllerSpec
from wbc_mujoco.controllers import Controller
from wbc_mujoco.errors import ParameterError, ScenarioError
from wbc_mujoco.params import (
    AppendageParams,
    BusParams,
    ChainParams,
    SimulationParams,
    SpacecraftParams,
    check_non_negative,
    check_positive,
)
from wbc_mujoco.references import Constant, PiecewiseLinear, Ramp, Reference, Signal, path_through_waypoints

T = TypeVar("T")
PLANAR_AXES: Final = ("x", "y", "theta")
KINDS: Final = ("spacecraft", "chain")
ACTUATORS: Final = ("force", "ideal")
OUTCOMES: Final = ("settles", "bus_settles", "vibrates", "unstable")
DEFAULT_TARGET_TOLERANCE_M: Final = 5e-3


@dataclass(frozen=True)
class Expectation:
    """What the scenario's own test asserts (the ``[expect]`` table).

    Attributes:
        outcome: ``settles``: every point ends within target_tolerance_m of its target
            and settles. ``bus_settles``: the bus does, and the structure comes to rest as
            a rigid body, rotated by a final attitude error. ``vibrates``: no mode grows, but a
            residual vibration outlasts the run, at the frequency and decay rate of a lightly
            damped mode of the analysis.
            ``unstable``: the closed loop has a growing mode, and the simulation's energy
            grows at the analysed rate.
        target_tolerance_m: final-error bound for the points that must reach the target (m).
    """

    outcome: str = "settles"
    target_tolerance_m: float = DEFAULT_TARGET_TOLERANCE_M

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ParameterError("outcome", self.outcome, f"must be one of {', '.join(OUTCOMES)}")
        check_positive("target_tolerance_m", self.target_tolerance_m)


@dataclass(frozen=True)
class PaperClaim:
    """What the paper says of this case (the ``[paper]`` table), for the report.

    Attributes:
        figure: e.g. "Fig. 9".
        claim: the paper's words.
        stable: the paper says the closed loop is stable (True) or unstable (False).
        settles: the paper says the system settles at its target.
        settling_time_max_s: the paper's bound on the settling time of the furthest points.
        attitude_error_max_rad: the paper's bound on the final attitude error.
    """

    figure: str = ""
    claim: str = ""
    stable: bool | None = None
    settles: bool | None = None
    settling_time_max_s: float | None = None
    attitude_error_max_rad: float | None = None

    def __post_init__(self) -> None:
        for name in ("stable", "settles"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, bool):
                raise ParameterError(name, value, "must be true or false")
        for name in ("settling_time_max_s", "attitude_error_max_rad"):
            if getattr(self, name) is not None:
                check_non_negative(name, getattr(self, name))


@dataclass(frozen=True)
class Scenario:
    """Everything one run needs.

    Attributes:
        id: scenario identifier (the file stem unless the file says otherwise).
        title: one line for reports.
        kind: ``spacecraft`` or ``chain``.
        horizon_s: simulated time.
        simulation: physics and loop settings.
        controller: the controller spec.
        reference: (x, y, theta) for a spacecraft, (x,) for a chain.
        spacecraft: the spacecraft (kind spacecraft).
        chain: the chain (kind chain).
        actuator: ``force`` (a mass driven by a force) or ``ideal`` (kinematic), chains only.
        expect: what the scenario's test asserts.
        paper: the paper's claim for the report.
        source: the file it came from, if any.
    """

    id: str
    title: str
    kind: str
    horizon_s: float
    simulation: SimulationParams
    controller: ControllerSpec
    reference: Reference
    spacecraft: SpacecraftParams | None = None
    chain: ChainParams | None = None
    actuator: str = "force"
    expect: Expectation = field(default_factory=Expectation)
    paper: PaperClaim = field(default_factory=PaperClaim)
    source: Path | None = None

    @property
    def plant_params(self) -> BusParams | ChainParams:
        if self.spacecraft is not None:
            return self.spacecraft.bus
        assert self.chain is not None
        return self.chain

    def make_controller(self) -> Controller:
        return self.controller.make(self.plant_params, self.reference)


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


def _chain(table: dict[str, Any]) -> tuple[ChainParams, str]:
    body = {k: v for k, v in table.items() if k != "actuator"}
    actuator = table.get("actuator", "force")
    if actuator not in ACTUATORS:
        raise ParameterError("chain.actuator", actuator, f"must be one of {', '.join(ACTUATORS)}")
    return _construct(ChainParams, body, "chain", _fields(ChainParams)), actuator


def _controller(table: dict[str, Any], registry: dict[str, type]) -> ControllerSpec:
    kind = table.get("type", "force_wbc")
    if kind not in registry:
        raise ParameterError("controller.type", kind, f"must be one of {', '.join(registry)}")
    cls = registry[kind]
    return _construct(cls, {k: v for k, v in table.items() if k != "type"}, "controller", _fields(cls))


def _signal(table: dict[str, Any], where: str) -> Signal:
    kind = table.get("type", "ramp")
    body = {k: v for k, v in table.items() if k != "type"}
    if kind == "ramp":
        return _construct(Ramp, body, where, _fields(Ramp))
    if kind == "constant":
        return _construct(Constant, body, where, _fields(Constant))
    if kind == "piecewise_linear":
        return _construct(PiecewiseLinear, body, where, _fields(PiecewiseLinear))
    raise ParameterError(f"{where}.type", kind, "must be one of ramp, constant, piecewise_linear")


def _reference(table: dict[str, Any], axes: tuple[str, ...]) -> Reference:
    allowed = [*axes, "path"] if "y" in axes else list(axes)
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
    for axis in axes:
        if axis in table:
            sub = table[axis]
            if not isinstance(sub, dict):
                raise ParameterError(f"reference.{axis}", sub, "must be a table")
            signals[axis] = _signal(sub, f"reference.{axis}")
    return Reference(tuple(signals.get(a, Constant(0.0)) for a in axes))


TOP_LEVEL: Final = [
    "id",
    "title",
    "kind",
    "horizon_s",
    "simulation",
    "spacecraft",
    "chain",
    "controller",
    "reference",
    "expect",
    "paper",
]


def parse_scenario(doc: dict[str, Any], scenario_id: str, source: Path | None = None) -> Scenario:
    """A scenario from a parsed TOML document; raises ParameterError on bad fields."""
    _check_keys(doc, TOP_LEVEL, "")
    kind = doc.get("kind", "spacecraft")
    if kind not in KINDS:
        raise ParameterError("kind", kind, f"must be one of {', '.join(KINDS)}")
    horizon = doc.get("horizon_s")
    check_positive("horizon_s", horizon)  # type: ignore[arg-type]
    sim = _construct(SimulationParams, _table(doc, "simulation", ""), "simulation", _fields(SimulationParams))
    ident = doc.get("id", scenario_id)
    if not isinstance(ident, str) or not ident:
        raise ParameterError("id", ident, "must be a non-empty string")
    common: dict[str, Any] = {
        "id": ident,
        "title": str(doc.get("title", ident)),
        "kind": kind,
        "horizon_s": float(horizon),  # type: ignore[arg-type]
        "simulation": sim,
        "expect": _construct(Expectation, _table(doc, "expect", ""), "expect", _fields(Expectation)),
        "paper": _construct(PaperClaim, _table(doc, "paper", ""), "paper", _fields(PaperClaim)),
        "source": source,
    }
    if kind == "spacecraft":
        if "chain" in doc:
            raise ParameterError("chain", "...", 'only for kind = "chain"')
        return Scenario(
            **common,
            spacecraft=_spacecraft(_table(doc, "spacecraft", "")),
            controller=_controller(_table(doc, "controller", ""), SPACECRAFT_CONTROLLERS),
            reference=_reference(_table(doc, "reference", ""), PLANAR_AXES),
        )
    if "spacecraft" in doc:
        raise ParameterError("spacecraft", "...", 'only for kind = "spacecraft"')
    chain, actuator = _chain(_table(doc, "chain", ""))
    controller = _controller(_table(doc, "controller", ""), CHAIN_CONTROLLERS)
    needs_ideal = type(controller).__name__ == "IdealWbcSpec"
    if needs_ideal != (actuator == "ideal"):
        raise ParameterError("chain.actuator", actuator, 'must be "ideal" exactly when controller.type = "ideal_wbc"')
    return Scenario(
        **common,
        chain=chain,
        actuator=actuator,
        controller=controller,
        reference=_reference(_table(doc, "reference", ""), ("x",)),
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
    """Every scenario file in a directory, sorted by name.

    Raises:
        ScenarioError: if the directory does not exist or holds no ``*.toml`` file.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise ScenarioError(f"{directory}: no such scenario directory")
    files = sorted(directory.glob("*.toml"))
    if not files:
        raise ScenarioError(f"{directory}: no scenario files (*.toml) in this directory")
    return files
