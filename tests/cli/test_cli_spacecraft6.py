"""The six-DOF scenarios from the command line: run (summary, table, recording, figure) and
stability, in-process (``cli.main``, the console script's code path)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import SCENARIOS, png_size

from wbc_mujoco import cli
from wbc_mujoco.sinks.figures import figure_size_px


def _quick(tmp_path: Path) -> Path:
    """The z translation with its ramp over 0.1 s (a 0.4 s horizon outlasts it)."""
    text = (
        (SCENARIOS / "z_translation_3d.toml")
        .read_text(encoding="utf-8")
        .replace("duration_s = 2.0", "duration_s = 0.1")
    )
    path = tmp_path / "z_quick.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.slow
def test_run_writes_the_summary_the_recording_and_the_figure(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    args = ["run", str(_quick(tmp_path)), "--horizon", "0.4", "--json", str(out / "s.json")]
    args += ["--rrd", str(out / "s.rrd"), "--plot", str(out / "s.png")]
    assert cli.main(args) == 0
    text = capsys.readouterr().out
    summary = json.loads((out / "s.json").read_text())
    # one word for the loop in the text and the JSON: Table 1's undamped panels make it marginal
    assert "tip_right" in text and f"closed loop: {summary['verdict']}, " in text and summary["verdict"] == "marginal"
    assert summary["run"]["kind"] == "spacecraft6" and summary["stable"] is True
    attitude = summary["metrics"]["attitude"]
    assert set(attitude) == {
        "final_error_rad",
        "final_error_axis",
        "peak_deviation_rad",
        "residual_rad",
        "settling_time_s",
        "overshoot_pct",
    }
    assert attitude["final_error_axis"] is None  # a move along z turns nothing: no axis to report
    assert summary["stability"]["n_states"] == 2 * 126 + 6 + 18  # (dq, qvel) of 126 dofs, held command, 3 per loop
    assert png_size(out / "s.png") == figure_size_px(4)
    assert (out / "s.rrd").stat().st_size > 0


@pytest.mark.slow
def test_stability_of_a_six_dof_scenario(tmp_path: Path, capsys) -> None:
    assert cli.main(["stability", str(_quick(tmp_path)), "--json", str(tmp_path / "st.json")]) == 0
    result = json.loads((tmp_path / "st.json").read_text())
    assert result["stable"] is True and result["max_growth_rate_per_s"] < 0
    assert "least-damped modes" in capsys.readouterr().out
