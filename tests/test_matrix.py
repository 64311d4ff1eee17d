"""The combination matrix (``tests/matrix.py``): every plant kind x actuator set x sensor
model x controller x engine x sink flown for a short horizon on a small model. Each cell
passes its outcome check or is refused with the refusal's own message, and
docs/combinations.md shows exactly this table."""

from __future__ import annotations

from pathlib import Path

import matrix as mx
import pytest
from conftest import ROOT

from wbc_mujoco.plants import KINDS, plant_kind

# every test reads the matrix's flights (one module fixture, ~30 s): one xdist group, so that
# one worker flies them once (ungrouped, each worker that gets a test flies them all again)
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("matrix")]

DOC = ROOT / "docs" / "combinations.md"


@pytest.fixture(scope="module")
def rows(tmp_path_factory: pytest.TempPathFactory) -> tuple[mx.Row, ...]:
    return mx.run_matrix(tmp_path_factory.mktemp("matrix"))


def test_every_registered_kind_and_controller_type_is_in_the_matrix() -> None:
    """A kind or a controller type the package offers but the matrix leaves out is untested:
    the matrix must name every one (one line each in tests/matrix.py)."""
    assert set(mx.KINDS) == set(KINDS)
    offered = {name for kind in KINDS for name in plant_kind(kind).controllers}
    assert offered <= set(mx.CONTROLLERS)


@pytest.mark.slow
def test_every_cell_passes_or_says_why_not(rows: tuple[mx.Row, ...]) -> None:
    """No crash, no failed outcome: a refused cell carries the refusal's message (the kind's
    parsing or checks, a hook's NotSupported), a flying cell passes on every engine (the
    compiled one may refuse and run in Python, with its reason) and every sink's file is
    written and read back, or refused with its reason (the drawings once per kind, actuator set
    and sensor model: "as" the row that made them)."""
    failures = {}
    for r in rows:
        if r.refused:
            assert r.refused.strip(), r.key
            continue
        assert r.engines is not None and r.sinks is not None
        bad = {e: v for e, v in r.engines.items() if not mx.passed(v)}
        bad |= {s: v for s, v in r.sinks.items() if v != "ok" and not v.startswith(("refused: ", "as "))}
        if bad:
            failures["/".join(r.key)] = bad
    assert not failures, failures


def test_each_kind_flies_with_its_own_hardware_and_every_controller(rows: tuple[mx.Row, ...]) -> None:
    """The matrix is not all refusals: every kind flies every controller type it accepts
    with its default actuators, and the planar kind with each of its actuator sets and
    sensor models."""
    flown = {r.key for r in rows if not r.refused}
    for kind in KINDS:
        for controller in plant_kind(kind).controllers:
            actuators = "kinematic" if (kind, controller) == ("chain", "ideal_wbc") else "motors"
            assert (kind, actuators, "perfect", controller) in flown
    for actuators in ("motors", "saturated", "thrusters", "wheel"):
        for sensors in ("perfect", "noisy", "attitude"):
            assert ("spacecraft", actuators, sensors, "force_wbc") in flown
    for actuators in ("motors", "saturated", "thrusters", "wheel"):  # six-DOF hardware and sensor models
        for sensors in ("perfect", "noisy", "star_tracker"):
            assert ("spacecraft6", actuators, sensors, "force_wbc") in flown


def test_every_kind_records_its_runs(rows: tuple[mx.Row, ...]) -> None:
    """The chain too (plants/chain/recording.py): each kind's first flying row writes a
    recording that reads back."""
    for kind in KINDS:
        first = next(r for r in rows if r.kind == kind and not r.refused)
        assert first.sinks is not None and first.sinks["recording"] == "ok", first


@pytest.mark.slow
def test_the_combinations_page_is_the_matrix(rows: tuple[mx.Row, ...]) -> None:
    """docs/combinations.md is what the matrix gives now (``tools/combinations.py`` writes it)."""
    assert DOC.read_text(encoding="utf-8") == mx.render(rows), "stale: run tools/combinations.py"


def test_a_cell_is_one_scenario_file(tmp_path: Path) -> None:
    """A cell is the file a user would write: its text loads as that user's file would."""
    from wbc_mujoco.config.scenario import load_scenario

    path = tmp_path / "cell.toml"
    path.write_text(mx.scenario_text("spacecraft", "thrusters", "noisy", "force_wbc"), encoding="utf-8")
    scenario = load_scenario(path)
    assert scenario.plant.actuators.forces == "thrusters" and scenario.plant.sensors.specs
