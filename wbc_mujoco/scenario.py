"""Scenario files (TOML) -> validated, frozen descriptions of a run.

A scenario names the plant (a planar spacecraft or a 1-D chain), the controller, the
reference and the simulation settings; every field the paper leaves open is a field here.
Unknown keys are errors, and every error is one line: ``FILE: FIELD = VALUE: what is
allowed``. See ``scenarios/`` for examples and the README for the schema.
"""

from __future__ import annotations

import dataclasses
import difflib
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final, TypeVar

from wbc_mujoco.controller_specs import CHAIN_CONTROLLERS, SPACECRAFT_CONTROLLERS, ControllerSpec, IdealWbcSpec
from wbc_mujoco.controllers import Controller
from wbc_mujoco.errors import ParameterError, Problems, ScenarioError, ScenarioFileError
from wbc_mujoco.naming import SIDES
from wbc_mujoco.params import (
    MAX_STEPS,
    AppendageParams,
    BusParams,
    ChainParams,
    SimulationParams,
    SpacecraftParams,
    check_bool,
    check_choice,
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
PERIOD_TOLERANCE: Final = 1e-9  # relative: times given in decimal seconds are not exact binary multiples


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
        p = Problems()
        p.check(check_choice, "outcome", self.outcome, OUTCOMES)
        p.check(check_positive, "target_tolerance_m", self.target_tolerance_m)
        p.raise_if_any()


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
        p = Problems()
        for name in ("figure", "claim"):
            if not isinstance(getattr(self, name), str):
                p.add(ParameterError(name, getattr(self, name), "must be a string"))
        for name in ("stable", "settles"):
            if getattr(self, name) is not None:
                p.check(check_bool, name, getattr(self, name))
        for name in ("settling_time_max_s", "attitude_error_max_rad"):
            if getattr(self, name) is not None:
                p.check(check_non_negative, name, getattr(self, name))
        p.raise_if_any()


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


def _path(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def suggest(key: str, allowed: list[str]) -> str | None:
    """The allowed name a user most likely meant: one the key begins (``k0x`` for
    ``k0x_n_per_m``), else the closest spelling; None if nothing is close. Dotted names
    (``spacecraft.bus.mas_kg``) are matched on their last part, among the same table's."""
    if "." in key:
        table, last = key.rsplit(".", 1)
        siblings = {a.rsplit(".", 1)[1]: a for a in allowed if "." in a and a.rsplit(".", 1)[0] == table}
        best = suggest(last, list(siblings)) if siblings else None
        return None if best is None else siblings[best]
    low = key.lower()
    starts = [a for a in allowed if a.lower().startswith(low) or low.startswith(a.lower())]
    if len(low) >= 2 and starts:
        return min(starts, key=lambda a: abs(len(a) - len(low)))
    close = difflib.get_close_matches(low, allowed, n=1, cutoff=0.6)
    return close[0] if close else None


def _unknown_keys(table: dict[str, Any], allowed: list[str], where: str) -> list[ParameterError]:
    """One problem per unknown key, each with the closest allowed name as a suggestion."""
    found = []
    for key in table:
        if key not in allowed:
            close = suggest(str(key), allowed)
            hint = f"did you mean '{close}'? " if close else ""
            found.append(
                ParameterError(
                    _path(where, str(key)), table[key], f"unknown field; {hint}allowed: {', '.join(allowed)}"
                )
            )
    return found


def _check_keys(table: dict[str, Any], allowed: list[str], where: str) -> None:
    found = _unknown_keys(table, allowed, where)
    if found:
        raise ParameterError.several(found)


def _table(doc: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(_path(where, key), value, "must be a table")
    return value


def _construct(cls: Callable[..., T], table: dict[str, Any], where: str, allowed: list[str]) -> T:
    """cls(**table), every problem (unknown keys, bad values) under the field path ``where``."""
    problems = Problems()
    for err in _unknown_keys(table, allowed, where):
        problems.add(err)
    known = {k: v for k, v in table.items() if k in allowed}
    try:
        obj = cls(**known)
    except ParameterError as err:
        problems.add(err, where)
    except TypeError as err:  # a required field is missing
        missing = str(err).split(":")[-1].strip() if "required" in str(err) else str(err)
        problems.add(ParameterError(where, "(missing)", f"required field missing: {missing}"))
    problems.raise_if_any()
    return obj


def _appendage_path(raw: dict[str, Any], index: int) -> str:
    side = raw.get("side")
    return (
        f"spacecraft.appendages.{side}"
        if isinstance(side, str) and side in SIDES
        else f"spacecraft.appendages[{index}]"
    )


def _spacecraft(table: dict[str, Any]) -> SpacecraftParams:
    problems = Problems()
    for err in _unknown_keys(table, ["name", "bus", "appendages"], "spacecraft"):
        problems.add(err)
    bus = problems.attempt(
        lambda: _construct(BusParams, _table(table, "bus", "spacecraft"), "spacecraft.bus", _fields(BusParams))
    )
    apps_raw = table.get("appendages")
    apps: list[AppendageParams | None]
    if apps_raw is None:
        apps = [AppendageParams(side="left"), AppendageParams(side="right")]
    elif not isinstance(apps_raw, list) or not apps_raw or not all(isinstance(a, dict) for a in apps_raw):
        problems.add(
            ParameterError(
                "spacecraft.appendages", apps_raw, "must be a non-empty array of tables [[spacecraft.appendages]]"
            )
        )
        apps = []
    else:
        apps = [
            problems.attempt(
                lambda a=a, i=i: _construct(AppendageParams, a, _appendage_path(a, i), _fields(AppendageParams))
            )
            for i, a in enumerate(apps_raw)
        ]
    name = table.get("name", "table1")
    problems.raise_if_any()
    try:
        return SpacecraftParams(name=name, bus=bus, appendages=tuple(a for a in apps if a is not None))  # type: ignore[arg-type]
    except ParameterError as err:
        raise err.within("spacecraft") from None


def _chain(table: dict[str, Any]) -> tuple[ChainParams, str]:
    body = {k: v for k, v in table.items() if k != "actuator"}
    actuator = table.get("actuator", "force")
    problems = Problems()
    problems.check(check_choice, "chain.actuator", actuator, ACTUATORS)
    chain = problems.attempt(lambda: _construct(ChainParams, body, "chain", [*_fields(ChainParams), "actuator"]))
    problems.raise_if_any()
    assert chain is not None
    return chain, actuator


def _controller(table: dict[str, Any], registry: dict[str, type]) -> ControllerSpec:
    kind = table.get("type", "force_wbc")
    if not isinstance(kind, str) or kind not in registry:
        raise ParameterError("controller.type", kind, f"must be one of {', '.join(registry)}")
    cls = registry[kind]
    return _construct(cls, {k: v for k, v in table.items() if k != "type"}, "controller", _fields(cls))


SIGNALS: Final[dict[str, type]] = {"ramp": Ramp, "constant": Constant, "piecewise_linear": PiecewiseLinear}


def _signal(table: dict[str, Any], where: str) -> Signal:
    kind = table.get("type", "ramp")
    if not isinstance(kind, str) or kind not in SIGNALS:
        raise ParameterError(f"{where}.type", kind, f"must be one of {', '.join(SIGNALS)}")
    cls = SIGNALS[kind]
    body = {k: v for k, v in table.items() if k != "type"}
    return _construct(cls, body, where, _fields(cls))


def _path_signals(path: object) -> tuple[Signal, Signal]:
    if not isinstance(path, dict):
        raise ParameterError("reference.path", path, "must be a table with waypoints and leg_duration_s")
    _check_keys(path, ["waypoints", "leg_duration_s", "start_s"], "reference.path")
    try:
        return path_through_waypoints(path.get("waypoints"), path.get("leg_duration_s", 1.0), path.get("start_s", 0.0))  # type: ignore[arg-type]
    except ParameterError as err:
        raise err.within("reference.path") from None


def _reference(table: dict[str, Any], axes: tuple[str, ...]) -> Reference:
    allowed = [*axes, "path"] if "y" in axes else list(axes)
    problems = Problems()
    for err in _unknown_keys(table, allowed, "reference"):
        problems.add(err)
    signals: dict[str, Signal] = {}
    if "path" in table:
        if "x" in table or "y" in table:
            problems.add(
                ParameterError("reference.path", "with x/y", "give either a path or x and y signals, not both")
            )
        pair = problems.attempt(_path_signals, table["path"])
        if pair is not None:
            signals["x"], signals["y"] = pair
    for axis in axes:
        if axis in table:
            sub = table[axis]
            if not isinstance(sub, dict):
                problems.add(ParameterError(f"reference.{axis}", sub, "must be a table"))
                continue
            signal = problems.attempt(_signal, sub, f"reference.{axis}")
            if signal is not None:
                signals[axis] = signal
    problems.raise_if_any()
    return Reference(tuple(signals.get(a, Constant(0.0)) for a in axes))


def _simulation(table: dict[str, Any]) -> SimulationParams:
    """[simulation]; ``control_period_s`` (a whole multiple of the step) may replace the step count."""
    body = {k: v for k, v in table.items() if k != "control_period_s"}
    sim = _construct(SimulationParams, body, "simulation", [*_fields(SimulationParams), "control_period_s"])
    if "control_period_s" not in table:
        return sim
    period = table["control_period_s"]
    check_positive("simulation.control_period_s", period)
    steps = round(period / sim.timestep_s)
    if steps < 1 or abs(steps * sim.timestep_s - period) > PERIOD_TOLERANCE * period:
        raise ParameterError(
            "simulation.control_period_s",
            period,
            f"must be a whole multiple of simulation.timestep_s ({sim.timestep_s:g} s)",
        )
    if "control_period_steps" in table and table["control_period_steps"] != steps:
        raise ParameterError(
            "simulation.control_period_steps",
            table["control_period_steps"],
            f"contradicts control_period_s / timestep_s = {steps}; give one of the two",
        )
    try:
        return dataclasses.replace(sim, control_period_steps=steps)
    except ParameterError as err:
        raise err.within("simulation") from None


def check_horizon(horizon_s: object, sim: SimulationParams, reference: Reference | None) -> None:
    """The horizon is a whole number of control periods, of bounded length, past the reference's end."""
    check_positive("horizon_s", horizon_s)  # type: ignore[arg-type]
    assert isinstance(horizon_s, (int, float))
    period = sim.control_period_s
    n = round(horizon_s / period)
    if n < 1 or abs(n * period - horizon_s) > PERIOD_TOLERANCE * max(1.0, horizon_s):
        raise ParameterError("horizon_s", horizon_s, f"must be a whole number of control periods ({period:g} s)")
    if n * sim.control_period_steps > MAX_STEPS:
        raise ParameterError(
            "horizon_s",
            horizon_s,
            f"needs {n * sim.control_period_steps:.3g} physics steps of {sim.timestep_s:g} s; at most {MAX_STEPS:.0e}",
        )
    if reference is not None and horizon_s <= reference.end_s:
        raise ParameterError(
            "horizon_s", horizon_s, f"must be longer than the reference, which ends at {reference.end_s:g} s"
        )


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
    """A scenario from a parsed TOML document.

    Raises:
        ParameterError: carrying every problem found (``problems``), one line each.
    """
    if not isinstance(doc, dict):
        raise ParameterError("(document)", doc, "must be a TOML table")
    problems = Problems()
    for err in _unknown_keys(doc, TOP_LEVEL, ""):
        problems.add(err)
    kind = doc.get("kind", "spacecraft")
    if not problems.check(check_choice, "kind", kind, KINDS):
        kind = None
    ident = doc.get("id", scenario_id)
    if not isinstance(ident, str) or not ident:
        problems.add(ParameterError("id", ident, "must be a non-empty string"))
    title = doc.get("title", ident)
    if not isinstance(title, str):
        problems.add(ParameterError("title", title, "must be a string"))
    horizon = doc.get("horizon_s")
    if horizon is None:
        problems.add(ParameterError("horizon_s", "(missing)", "required: the simulated time in seconds, > 0"))
    sim = problems.attempt(lambda: _simulation(_table(doc, "simulation", "")))
    expect = problems.attempt(
        lambda: _construct(Expectation, _table(doc, "expect", ""), "expect", _fields(Expectation))
    )
    paper = problems.attempt(lambda: _construct(PaperClaim, _table(doc, "paper", ""), "paper", _fields(PaperClaim)))
    plant: dict[str, Any] | None = None
    reference: Reference | None = None
    if kind == "spacecraft":
        if "chain" in doc:
            problems.add(ParameterError("chain", doc["chain"], 'only for kind = "chain"'))
        spacecraft = problems.attempt(lambda: _spacecraft(_table(doc, "spacecraft", "")))
        controller = problems.attempt(lambda: _controller(_table(doc, "controller", ""), SPACECRAFT_CONTROLLERS))
        reference = problems.attempt(lambda: _reference(_table(doc, "reference", ""), PLANAR_AXES))
        plant = {"spacecraft": spacecraft, "controller": controller}
    elif kind == "chain":
        if "spacecraft" in doc:
            problems.add(ParameterError("spacecraft", doc["spacecraft"], 'only for kind = "spacecraft"'))
        chain_actuator = problems.attempt(lambda: _chain(_table(doc, "chain", "")))
        controller = problems.attempt(lambda: _controller(_table(doc, "controller", ""), CHAIN_CONTROLLERS))
        reference = problems.attempt(lambda: _reference(_table(doc, "reference", ""), ("x",)))
        if chain_actuator is not None and controller is not None:
            needs_ideal = isinstance(controller, IdealWbcSpec)
            if needs_ideal != (chain_actuator[1] == "ideal"):
                problems.add(
                    ParameterError(
                        "chain.actuator",
                        chain_actuator[1],
                        'must be "ideal" exactly when controller.type = "ideal_wbc"',
                    )
                )
        plant = {
            "chain": None if chain_actuator is None else chain_actuator[0],
            "actuator": "force" if chain_actuator is None else chain_actuator[1],
            "controller": controller,
        }
    if sim is not None and horizon is not None:
        problems.check(check_horizon, horizon, sim, reference)
    problems.raise_if_any()
    assert plant is not None and reference is not None and sim is not None
    return Scenario(
        id=ident,
        title=title,
        kind=kind,  # type: ignore[arg-type]
        horizon_s=float(horizon),  # type: ignore[arg-type]
        simulation=sim,
        reference=reference,
        expect=expect,  # type: ignore[arg-type]
        paper=paper,  # type: ignore[arg-type]
        source=source,
        **plant,
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Raises:
        ScenarioFileError: the file is missing, unreadable, empty or not TOML.
        ParameterError: one line per bad field, each naming the file, the field, the value
            and what is allowed (``problems`` holds them one by one).
    """
    path = Path(path)
    doc = read_toml(path, "scenario")
    try:
        return parse_scenario(doc, path.stem, path)
    except ParameterError as err:
        raise err.from_file(path) from None


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """The parsed TOML document of a scenario or sweep file, or a ScenarioFileError."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioFileError(f"{path}: no such {what} file", path) from None
    except IsADirectoryError:
        raise ScenarioFileError(f"{path}: is a directory, not a {what} file", path) from None
    except UnicodeDecodeError as err:
        raise ScenarioFileError(f"{path}: not UTF-8 text ({err.reason} at byte {err.start})", path) from None
    except OSError as err:
        raise ScenarioFileError(f"{path}: cannot read: {err.strerror or err}", path) from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioFileError(f"{path}: not valid TOML: {err}", path) from None
    if not doc:
        raise ScenarioFileError(f"{path}: empty {what} file (it needs at least horizon_s)", path)
    return doc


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
