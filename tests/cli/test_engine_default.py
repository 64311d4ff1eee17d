"""The compiled loop is the default engine of ``run`` (and ``sweep``, ``compare``) where it
can run the scenario; elsewhere the Python loop runs and says so, once, on stderr and in the
JSON; ``--engine python`` is the reference loop. The compiled loop is bitwise the Python
loop where it runs, so the default moves no metric."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import ROOT

from wbc_mujoco import cli
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.plants.planar import kind as planar_kind
from wbc_mujoco.sim import compiled

FIG01 = ROOT / "scenarios" / "fig01_ideal_actuator.toml"
THRUSTERS = ROOT / "scenarios" / "fig09_thrusters.toml"  # on/off jets, PWM


class UserThrusters(ThrusterDrive):
    """A user's own thruster model (a subclass may compute otherwise): no compiled form."""


needs_numba = pytest.mark.skipif(compiled.unavailable() is not None, reason="the compiled engine needs numba")


def _run(tmp_path: Path, scenario: Path, *extra: str, horizon_s: float = 3.0) -> dict:
    out = tmp_path / f"{len(list(tmp_path.iterdir()))}.json"
    args = ["run", str(scenario), "--horizon", str(horizon_s), "--no-progress", "--json", str(out), *extra]
    assert cli.main(args) == 0
    return json.loads(out.read_text())


@needs_numba
@pytest.mark.parametrize("scenario", [FIG01, THRUSTERS], ids=["fig01", "fig09_thrusters"])
def test_the_default_is_the_compiled_loop_and_moves_no_metric(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], scenario: Path
) -> None:
    horizon = 6.5 if scenario == THRUSTERS else 3.0  # past each reference's end
    default = _run(tmp_path, scenario, horizon_s=horizon)
    reference = _run(tmp_path, scenario, "--engine", "python", horizon_s=horizon)
    assert default["run"]["engine"] == "compiled" and default["run"]["engine_note"] is None
    assert reference["run"]["engine"] == "python"
    assert default["metrics"] == reference["metrics"]
    assert default["run"]["trajectory_sha256"] == reference["run"]["trajectory_sha256"]  # bitwise
    assert "note:" not in capsys.readouterr().err


@pytest.mark.slow
def test_where_the_compiled_loop_cannot_run_the_python_loop_says_why_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """fig09_thrusters flown on a user's own thruster model, which no compiled form knows."""
    monkeypatch.setattr(planar_kind, "ThrusterDrive", UserThrusters)
    summary = _run(tmp_path, THRUSTERS, horizon_s=6.5)  # its reference ends at 6 s
    notes = [line for line in capsys.readouterr().err.splitlines() if line.startswith("note:")]
    assert summary["run"]["engine"] == "python"
    assert len(notes) == 1 and notes[0].startswith("note: fig09_thrusters: ran the Python loop: ")
    assert summary["run"]["engine_note"] == notes[0].split("ran the Python loop: ", 1)[1]
    assert "UserThrusters has no compiled form" in summary["run"]["engine_note"]


def test_the_sweep_default_keeps_the_engine_a_started_sweep_has(tmp_path: Path) -> None:
    from wbc_mujoco.studies.sweep import MANIFEST_NAME, started_engine

    assert started_engine(tmp_path) is None
    (tmp_path / MANIFEST_NAME).write_text(json.dumps({"sweep": "s"}))  # started before engines were recorded
    assert started_engine(tmp_path) == "python"
    (tmp_path / MANIFEST_NAME).write_text(json.dumps({"sweep": "s", "engine": "compiled"}))
    assert started_engine(tmp_path) == "compiled"
