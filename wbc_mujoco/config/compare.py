"""Compare files (``scenarios/compare/*.toml``): one manoeuvre, several controllers side by side.

    title = "..."
    base = "../fig09_xy_translation.toml"   # the plant, the manoeuvre, the simulation settings
    horizon_s = 20.0                         # optional: replaces the base scenario's
    bound_from = "force_wbc"                 # optional: whose peak |f| the rigid time-optimal
                                             # bound uses (default: the first force_wbc)
    [controllers.NAME]                       # one table per controller, in the order shown
    type = "rigid_pd"                        # a [controller] type of the base's plant kind
    ...                                      # and its fields, as in a scenario's [controller]
    [robustness]                             # optional: a seeded Monte Carlo of the plant
    runs = 32
    seed = 20261215
    [robustness.parameters]
    "spacecraft.appendages.left.kx_n_per_m" = { distribution = "uniform", relative = 0.3 }
    [contest]                                # optional: every controller at the same limits, each
    max_force_n = 40.0                       # one's loop gains chosen by the same search
    max_torque_nm = 10.0                     # (studies/contest.py); the limits of the ideal
    force_mode = "axis"                      # motors, as [actuators.saturation]'s fields

Every controller is designed once, on the base scenario's (nominal) plant, and then flown
on every dispersed plant: the robustness says what model error does to each design. The
dispersions are the plant's own dotted parameters (``spacecraft.*``, ``chain.*``), drawn as
a sweep's Monte Carlo is (``config/sweep.draw_montecarlo``). Every problem is one line,
``FILE: FIELD = VALUE: allowed``, all of them at once.

A ``[contest]`` needs a spacecraft base (a kind with actuators) and controllers whose loop
gains ``wbc-mujoco tune`` can scale (``spec.tunable``); its limits replace the base's
``[actuators.saturation]``. With none given the base's own limited actuators are the common
ones: its saturated motors, or its thrusters (whose limits are then the only ones: a
contest gives none over them). A reaction wheel's torque is the wheel's: no torque limit.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.actuators.saturation import SaturationParams
from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario, parse_controller
from wbc_mujoco.config.schema import read_toml, unknown_keys
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.config.sweep import draw_montecarlo
from wbc_mujoco.errors import ParameterError, Problems, ScenarioError
from wbc_mujoco.plants.specs import ControllerSpec

__all__ = ["Compare", "Contest", "Robustness", "load_compare", "parse_compare"]

TOP_LEVEL: Final = ["title", "base", "horizon_s", "bound_from", "controllers", "robustness", "contest"]
CONTEST_FIELDS: Final = ["max_force_n", "max_torque_nm", "force_mode"]
MAX_CONTROLLERS: Final = 32
_NAME: Final = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
BOUND_TYPE: Final = "force_wbc"


@dataclass(frozen=True)
class Robustness:
    """The Monte Carlo of the plant: ``values[i]`` are run i's dotted parameters."""

    runs: int
    seed: int
    names: tuple[str, ...]
    values: tuple[dict[str, Any], ...]


@dataclass(frozen=True)
class Contest:
    """Every controller at the same actuator limits, its loop gains chosen by one search.

    Attributes:
        saturation: the limits of the ideal motors every controller flies with; None: the
            base's own limited actuators (its saturated motors or its thrusters).
    """

    saturation: SaturationParams | None

    def limited(self, base: Scenario) -> Scenario:
        """The base scenario with the contest's limits in place of its own."""
        if self.saturation is None:
            return base
        actuators = dataclasses.replace(base.plant.actuators, saturation=self.saturation)
        return dataclasses.replace(base, plant=dataclasses.replace(base.plant, actuators=actuators))

    def as_dict(self, base: Scenario) -> dict[str, Any]:
        """The limits flown: ``{"source", "max_force_n", "max_torque_nm", "force_mode",
        "thrusters_max_thrust_n"}`` (source ``contest``, ``base saturation`` or ``base thrusters``)."""
        a = self.limited(base).plant.actuators
        sat, jets = a.saturation, a.thrusters if a.uses_thrusters else None
        source = "contest" if self.saturation is not None else ("base thrusters" if jets else "base saturation")
        return {
            "source": source,
            "max_force_n": None if sat is None else sat.max_force_n,
            "max_torque_nm": None if sat is None else sat.max_torque_nm,
            "force_mode": None if sat is None else sat.force_mode,
            "thrusters_max_thrust_n": None if jets is None else jets.max_thrust_n,
        }


@dataclass(frozen=True)
class Compare:
    """A validated compare file.

    Attributes:
        id: the file stem.
        title: one line for the table.
        base: the base scenario (its horizon replaced if the file says so).
        controllers: (name, spec) in file order.
        types: each controller's ``type``.
        bound_from: the controller whose peak |f| the time-optimal bound uses, or None.
        robustness: the Monte Carlo, or None (with a contest: of the tuned designs).
        source: the file.
        contest: the common limits and the one gain search, or None.
    """

    id: str
    title: str
    base: Scenario
    controllers: tuple[tuple[str, Any], ...]
    types: tuple[str, ...]
    bound_from: str | None
    robustness: Robustness | None
    source: Path | None = None
    contest: Contest | None = None

    @property
    def names(self) -> list[str]:
        return [name for name, _ in self.controllers]

    def scenario(self, name: str) -> Scenario:
        """The base scenario flown by one controller (its id ``<base>.<name>``)."""
        spec = dict(self.controllers)[name]
        return dataclasses.replace(self.base, controller=spec, id=f"{self.base.id}.{name}")

    def variant(self, name: str, run: int) -> Scenario:
        """That scenario on the dispersed plant of robustness run ``run``."""
        assert self.robustness is not None
        return apply_parameters(self.scenario(name), self.robustness.values[run])


def _controllers(doc: Any, base: Scenario, problems: Problems) -> list[tuple[str, str, Any]]:
    if not isinstance(doc, dict) or not doc:
        problems.add(ParameterError("controllers", doc, "must be a table of [controllers.NAME] tables (at least one)"))
        return []
    if len(doc) > MAX_CONTROLLERS:
        problems.add(ParameterError("controllers", len(doc), f"at most {MAX_CONTROLLERS} controllers"))
    registry = dict(base.plant_kind.controllers)
    out = []
    for name, table in doc.items():
        where = f"controllers.{name}"
        if not _NAME.match(name):
            problems.add(ParameterError(where, name, "a name of letters, digits and '_', starting with a letter"))
            continue
        if not isinstance(table, dict) or "type" not in table:
            problems.add(ParameterError(where, table, f"must be a table with a type: one of {', '.join(registry)}"))
            continue
        spec = problems.attempt(parse_controller, table, registry, where)
        if spec is None:
            continue
        for err in base.plant_kind.check(base.plant, spec):
            problems.add(err.within(where))
        out.append((name, table["type"], spec))
    return out


def _robustness(doc: Any, base: Scenario) -> Robustness:
    allowed = base.plant_kind.parameter_names(base.plant)  # the plant's own: every controller flies the same plants
    names, values, seed = draw_montecarlo(doc, base, allowed, "robustness")
    for run, run_values in enumerate(values):
        try:
            apply_parameters(base, run_values)
        except ParameterError as err:
            raise ParameterError(err.field, err.value, f"{err.allowed} (robustness run {run})") from None
    return Robustness(runs=len(values), seed=seed, names=names, values=tuple(values))


def _contest(doc: Any, base: Scenario, controllers: list[tuple[str, str, Any]], problems: Problems) -> Contest | None:
    """The [contest] table (module docstring), every problem added to ``problems``."""
    if not isinstance(doc, dict):
        problems.add(ParameterError("contest", doc, f"must be a table of {', '.join(CONTEST_FIELDS)}"))
        return None
    before = len(problems.found)
    for err in unknown_keys(doc, CONTEST_FIELDS, "contest"):
        problems.add(err)
    actuators = getattr(base.plant, "actuators", None)
    if actuators is None:
        allowed = f'kind = "{base.kind}" has no actuator limits to share: a contest needs a base with [actuators]'
        problems.add(ParameterError("contest", "(table)", allowed + ' (kind = "spacecraft" or "spacecraft6")'))
        return None
    if base.plant_kind.sensors_timed(base.plant):
        problems.add(
            ParameterError("contest", "(table)", "the base's sensors are timed: the margins need a linear form")
        )
    tunable = [n for n, spec in base.plant_kind.controllers.items() if spec.tunable is not ControllerSpec.tunable]
    for name, kind, spec in controllers:
        if not spec.tunable(base.plant):
            allowed = f"a contest tunes each controller's loop gains: one of {', '.join(tunable)}"
            problems.add(ParameterError(f"controllers.{name}.type", kind, allowed))
    given = {k: doc[k] for k in CONTEST_FIELDS if k in doc}
    saturation = None
    if actuators.uses_thrusters:
        for key, value in given.items():
            allowed = "the base flies thrusters: their thrust is every controller's limit already; give none"
            problems.add(ParameterError(f"contest.{key}", value, allowed))
    elif "max_torque_nm" in given and actuators.torque == "wheel":
        allowed = "the base's torque is its reaction wheel's, with the wheel's own limits; give none"
        problems.add(ParameterError("contest.max_torque_nm", given["max_torque_nm"], allowed))
    elif "max_force_n" not in given and "max_torque_nm" not in given:
        if actuators.saturation is None:
            allowed = "must be given (a force > 0, N): the base's motors are unlimited"
            problems.add(ParameterError("contest.max_force_n", None, allowed))
    else:
        report = "achieved" if actuators.saturation is None else actuators.saturation.report
        saturation = problems.attempt(SaturationParams, **given, report=report, prefix="contest")
    return Contest(saturation) if len(problems.found) == before else None


def parse_compare(doc: dict[str, Any], compare_id: str, source: Path) -> Compare:
    """A compare file from its parsed TOML; a ParameterError carrying every problem."""
    problems = Problems()
    for err in unknown_keys(doc, TOP_LEVEL, ""):
        problems.add(err)
    title = doc.get("title", compare_id)
    if not isinstance(title, str):
        problems.add(ParameterError("title", title, "must be a string"))
    base_name = doc.get("base")
    base: Scenario | None = None
    if not isinstance(base_name, str) or not base_name:
        problems.add(ParameterError("base", base_name, "must name the base scenario file (relative to this file)"))
    elif not (source.parent / base_name).is_file():
        problems.add(
            ParameterError("base", base_name, f"no such scenario file ({(source.parent / base_name).resolve()})")
        )
    else:
        try:
            base = load_scenario((source.parent / base_name).resolve())
        except ScenarioError as err:  # the base's own problems, each on its own line
            problems.add(ParameterError("base", base_name, f"is not a valid scenario: {str(err).splitlines()[0]}"))
    if base is not None and "horizon_s" in doc:
        if problems.check(check_positive, "horizon_s", doc["horizon_s"]):
            base = dataclasses.replace(base, horizon_s=float(doc["horizon_s"]))
            problems.check(check_horizon, base.horizon_s, base.simulation, base.reference)
    controllers: list[tuple[str, str, Any]] = []
    robustness = None
    contest = None
    if base is not None:
        controllers = _controllers(doc.get("controllers"), base, problems)
        if "robustness" in doc:
            robustness = problems.attempt(_robustness, doc["robustness"], base)
        if "contest" in doc:
            contest = _contest(doc["contest"], base, controllers, problems)
    bound_from = doc.get("bound_from")
    names = [n for n, _, _ in controllers]
    if bound_from is None:
        bound_from = next((n for n, kind, _ in controllers if kind == BOUND_TYPE), None)
    elif base is not None and bound_from not in names and not problems:
        problems.add(ParameterError("bound_from", bound_from, f"must name one of the controllers: {', '.join(names)}"))
    problems.raise_if_any()
    assert base is not None
    return Compare(
        id=compare_id,
        title=str(title),
        base=base,
        controllers=tuple((n, spec) for n, _, spec in controllers),
        types=tuple(kind for _, kind, _ in controllers),
        bound_from=bound_from,
        robustness=robustness,
        source=source,
        contest=contest,
    )


def load_compare(path: str | Path) -> Compare:
    """Read and validate a compare file (errors: one line each, naming the file)."""
    path = Path(path)
    doc = read_toml(path, "compare")
    try:
        return parse_compare(doc, path.stem, path)
    except ParameterError as err:
        raise err.from_file(path) from None
