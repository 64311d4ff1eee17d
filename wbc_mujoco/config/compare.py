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

Every controller is designed once, on the base scenario's (nominal) plant, and then flown
on every dispersed plant: the robustness says what model error does to each design. The
dispersions are the plant's own dotted parameters (``spacecraft.*``, ``chain.*``), drawn as
a sweep's Monte Carlo is (``config/sweep.draw_montecarlo``). Every problem is one line,
``FILE: FIELD = VALUE: allowed``, all of them at once.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario, parse_controller
from wbc_mujoco.config.schema import read_toml, unknown_keys
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.config.sweep import draw_montecarlo
from wbc_mujoco.errors import ParameterError, Problems, ScenarioError

__all__ = ["Compare", "Robustness", "load_compare", "parse_compare"]

TOP_LEVEL: Final = ["title", "base", "horizon_s", "bound_from", "controllers", "robustness"]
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
class Compare:
    """A validated compare file.

    Attributes:
        id: the file stem.
        title: one line for the table.
        base: the base scenario (its horizon replaced if the file says so).
        controllers: (name, spec) in file order.
        types: each controller's ``type``.
        bound_from: the controller whose peak |f| the time-optimal bound uses, or None.
        robustness: the Monte Carlo, or None.
        source: the file.
    """

    id: str
    title: str
    base: Scenario
    controllers: tuple[tuple[str, Any], ...]
    types: tuple[str, ...]
    bound_from: str | None
    robustness: Robustness | None
    source: Path | None = None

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
    if base is not None:
        controllers = _controllers(doc.get("controllers"), base, problems)
        if "robustness" in doc:
            robustness = problems.attempt(_robustness, doc["robustness"], base)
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
    )


def load_compare(path: str | Path) -> Compare:
    """Read and validate a compare file (errors: one line each, naming the file)."""
    path = Path(path)
    doc = read_toml(path, "compare")
    try:
        return parse_compare(doc, path.stem, path)
    except ParameterError as err:
        raise err.from_file(path) from None
