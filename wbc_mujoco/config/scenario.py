"""Scenario files (TOML) -> validated, frozen descriptions of a run.

A scenario names the plant (its ``kind`` and the kind's table), the controller, the
reference and the simulation settings; every field the paper leaves open is a field here.
Unknown keys are errors, and every error is one line: ``FILE: FIELD = VALUE: what is
allowed``. See ``scenarios/`` for examples and docs/scenarios.md for the schema.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

from wbc_mujoco.config.checks import check_choice
from wbc_mujoco.config.claims import Expectation, PaperClaim, parse_paper
from wbc_mujoco.config.reference import parse_reference
from wbc_mujoco.config.schema import construct, fields, read_toml, table, unknown_keys
from wbc_mujoco.config.simulation import SimulationParams, check_horizon, parse_simulation
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import NotSupported, ParameterError, Problems, ScenarioError
from wbc_mujoco.plants import DEFAULT_KIND, KINDS, plant_kind
from wbc_mujoco.references import Reference

if TYPE_CHECKING:
    from wbc_mujoco.plants.base import PlantKind
    from wbc_mujoco.plants.specs import ControllerSpec

__all__ = [
    "TOP_LEVEL",
    "Scenario",
    "given_keys",
    "load_scenario",
    "parse_controller",
    "parse_scenario",
    "scenario_files",
]

DEFAULT_CONTROLLER: Final = "force_wbc"


@dataclass(frozen=True)
class Scenario:
    """Everything one run needs.

    Attributes:
        id: scenario identifier (the file stem unless the file says otherwise).
        title: one line for reports.
        kind: the plant kind (``plants/``: ``spacecraft``, ``chain``).
        horizon_s: simulated time.
        simulation: physics and loop settings.
        controller: the controller spec (a type the kind accepts).
        reference: one signal per axis of the kind.
        plant: the kind's parameters (``SpacecraftParams``, ``ChainParams``, ...).
        expect: what the scenario's test asserts.
        paper: the paper's claim for the report.
        disturbances: the ``[[disturbances]]`` on the spacecraft (``sim/disturbances.py``).
        source: the file it came from, if any.
        given: the dotted names of every value the file gave (``given_keys``), for the
            sources of the configuration flown (``sinks/resolved.py``).
    """

    id: str
    title: str
    kind: str
    horizon_s: float
    simulation: SimulationParams
    controller: ControllerSpec
    reference: Reference
    plant: Any
    expect: Expectation = field(default_factory=Expectation)
    paper: PaperClaim = field(default_factory=PaperClaim)
    disturbances: tuple[Any, ...] = ()
    source: Path | None = None
    given: frozenset[str] = frozenset()

    @property
    def plant_kind(self) -> PlantKind:
        return plant_kind(self.kind)

    def make_controller(self) -> Controller:
        """The controller its spec makes for this plant, reference and simulation settings."""
        return self.controller.make(self.plant, self.reference, simulation=self.simulation)


def _tables() -> list[str]:
    return [plant_kind(k).table for k in KINDS]


def _extra_tables(kind: str) -> tuple[str, ...]:
    """Top-level tables a kind reads besides its own (the planar spacecraft's [actuators], [sensors])."""
    return tuple(plant_kind(kind).extra_tables)


def top_level() -> list[str]:
    """Every key a scenario file may have at its top level."""
    extra = list(dict.fromkeys(t for k in KINDS for t in _extra_tables(k)))
    return [
        "id",
        "title",
        "kind",
        "horizon_s",
        "simulation",
        *_tables(),
        *extra,
        "controller",
        "reference",
        "disturbances",
        "expect",
        "paper",
    ]


TOP_LEVEL: Final = ["id", "title", "kind", "horizon_s", "simulation", "controller", "reference", "expect", "paper"]


def parse_controller(doc: dict[str, Any], registry: dict[str, type], where: str = "controller") -> ControllerSpec:
    """The spec of a ``[controller]`` table (``type`` and its fields), problems under ``where``."""
    kind = doc.get("type", DEFAULT_CONTROLLER)
    if not isinstance(kind, str) or kind not in registry:
        raise ParameterError(f"{where}.type", kind, f"must be one of {', '.join(registry)}")
    cls = registry[kind]
    return construct(cls, {k: v for k, v in doc.items() if k != "type"}, where, fields(cls))


def parse_scenario(doc: dict[str, Any], scenario_id: str, source: Path | None = None) -> Scenario:
    """A scenario from a parsed TOML document.

    Raises:
        ParameterError: carrying every problem found (``problems``), one line each.
    """
    if not isinstance(doc, dict):
        raise ParameterError("(document)", doc, "must be a TOML table")
    problems = Problems()
    for err in unknown_keys(doc, top_level(), ""):
        problems.add(err)
    kind_name = doc.get("kind", DEFAULT_KIND)
    kind = plant_kind(kind_name) if problems.check(check_choice, "kind", kind_name, KINDS) else None
    ident = doc.get("id", scenario_id)
    if not isinstance(ident, str) or not ident:
        problems.add(ParameterError("id", ident, "must be a non-empty string"))
    title = doc.get("title", ident)
    if not isinstance(title, str):
        problems.add(ParameterError("title", title, "must be a string"))
    horizon = doc.get("horizon_s")
    if horizon is None:
        problems.add(ParameterError("horizon_s", "(missing)", "required: the simulated time in seconds, > 0"))
    sim = problems.attempt(lambda: parse_simulation(table(doc, "simulation", "")))
    expect = problems.attempt(lambda: construct(Expectation, table(doc, "expect", ""), "expect", fields(Expectation)))
    paper = problems.attempt(lambda: parse_paper(table(doc, "paper", "")))
    plant = controller = reference = None
    if kind is not None:
        for other in KINDS:
            for other_table in (plant_kind(other).table, *_extra_tables(other)):
                if other_table != kind.table and other_table not in _extra_tables(kind_name) and other_table in doc:
                    problems.add(ParameterError(other_table, doc[other_table], f'only for kind = "{other}"'))
        extra = {name: doc[name] for name in _extra_tables(kind_name) if name in doc}
        if _extra_tables(kind_name):
            plant = problems.attempt(lambda: kind.parse(table(doc, kind.table, ""), extra))  # type: ignore[call-arg]
        else:
            plant = problems.attempt(lambda: kind.parse(table(doc, kind.table, "")))
        controller = problems.attempt(lambda: parse_controller(table(doc, "controller", ""), dict(kind.controllers)))
        reference = problems.attempt(lambda: parse_reference(table(doc, "reference", ""), kind.axes))
        if plant is not None and controller is not None:
            for err in kind.check(plant, controller):
                problems.add(err)
        if plant is not None and sim is not None:
            for err in kind.check_simulation(plant, sim):
                problems.add(err)
    if sim is not None and horizon is not None:
        problems.check(check_horizon, horizon, sim, reference)
    disturbances: tuple[Any, ...] = ()
    if "disturbances" in doc and kind is not None and plant is not None:
        disturbances = problems.attempt(lambda: _disturbances(doc["disturbances"], kind, plant)) or ()
    problems.raise_if_any()
    assert kind is not None and plant is not None and reference is not None and sim is not None
    return Scenario(
        id=ident,
        title=title,
        kind=kind_name,
        horizon_s=float(horizon),  # type: ignore[arg-type]
        simulation=sim,
        controller=controller,  # type: ignore[arg-type]
        reference=reference,
        plant=plant,
        expect=expect,  # type: ignore[arg-type]
        paper=paper,  # type: ignore[arg-type]
        disturbances=disturbances,
        source=source,
        given=given_keys(doc),
    )


def _disturbances(raw: Any, kind: PlantKind, plant: Any) -> tuple[Any, ...]:
    """The ``[[disturbances]]`` on this kind's bodies (a kind without them: one line)."""
    from wbc_mujoco.sim.disturbances import parse_disturbances

    try:
        targets = kind.disturbance_targets(plant)
    except NotSupported as err:
        raise ParameterError("disturbances", "(tables)", f'not for kind = "{kind.name}": {err.reason}') from None
    return parse_disturbances(raw, targets, kind.disturbance_planar)


def given_keys(doc: dict[str, Any], prefix: str = "") -> frozenset[str]:
    """The dotted names of every value in a parsed document: ``spacecraft.bus.mass_kg``; an
    array of tables by each entry's ``side`` where it has one (``spacecraft.appendages.left``,
    the names the errors and sweeps use), else by its index (``actuators.thrusters.set[0]``)."""
    out: set[str] = set()
    for key, value in doc.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            out |= given_keys(value, f"{path}.")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for i, entry in enumerate(value):
                side = entry.get("side")
                out |= given_keys(entry, f"{path}.{side}." if isinstance(side, str) else f"{path}[{i}].")
        else:
            out.add(path)
    return frozenset(out)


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
