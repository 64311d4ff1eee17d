"""The appendage models' matrix (``tests/appendage_matrix.py``): every spacecraft kind x
appendage model x controller flown on both engines, analysed and recorded (issue 28 item 6:
every appendage model with every controller and analysis the lattice has, in the plane and
in 6-DOF, mixed appendages among them). Each cell passes or is refused with its own message,
and docs/appendage_combinations.md shows exactly this table."""

from __future__ import annotations

import appendage_matrix as am
import matrix as mx
import pytest
from conftest import ROOT

from wbc_mujoco.plants import plant_kind

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("appendage_matrix")]  # one module fixture, ~10 s

DOC = ROOT / "docs" / "appendage_combinations.md"


@pytest.fixture(scope="module")
def cells(tmp_path_factory: pytest.TempPathFactory) -> tuple[am.Cell, ...]:
    return am.run_appendage_matrix(tmp_path_factory.mktemp("appendage_matrix"))


def test_every_cell_passes_or_says_why_not(cells: tuple[am.Cell, ...]) -> None:
    """No crash, no failed outcome: every flying cell passes on both engines (the compiled one
    may refuse by name and run in Python), its analysis gives finite eigenvalues (or the
    controller has none), its recording is written and read back; a refusal is one line."""
    failures = {}
    for c in cells:
        if c.refused:
            assert c.refused.strip() and "\n" not in c.refused, c.key
            continue
        assert c.engines is not None
        bad = {e: v for e, v in c.engines.items() if not mx.passed(v)}
        if c.analysis not in ("ok", "no linear form"):
            bad["analysis"] = c.analysis
        if c.recording != "ok" and not c.recording.startswith("as "):
            bad["recording"] = c.recording
        if bad:
            failures["/".join(c.key)] = bad
    assert not failures, failures


def test_every_model_flies_every_controller_its_kind_accepts(cells: tuple[am.Cell, ...]) -> None:
    """Not all refusals: each appendage model flies each controller type of each kind (the
    six-DOF lattice by its modes excepted: refused by name, the fit is the planar lattice's)."""
    flown = {c.key for c in cells if not c.refused}
    for kind in am.SPACECRAFT:
        for model in am.MODELS:
            if (kind, model) == ("spacecraft6", "lattice_by_modes"):
                continue
            for controller in plant_kind(kind).controllers:
                assert (kind, model, controller) in flown
    refused = next(c for c in cells if c.key == ("spacecraft6", "lattice_by_modes", "force_wbc"))
    assert "fitted for the planar kind only" in refused.refused


def test_the_page_is_the_matrix(cells: tuple[am.Cell, ...]) -> None:
    """docs/appendage_combinations.md is what the matrix gives now (``tools/combinations.py``)."""
    assert DOC.read_text(encoding="utf-8") == am.render(cells), "stale: run tools/combinations.py"
