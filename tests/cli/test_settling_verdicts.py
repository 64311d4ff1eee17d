"""The verdict line carries the run's settling (analysis/settling.py): "stable, settled at" or
"stable, not settled within H s (predicted P s)", the JSON says the same, and
--fail-on-unsettled exits 7 only for a run that did not settle within its horizon."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT
from user_spacecraft import write_sat120

from wbc_mujoco.analysis.settling import dwell_s
from wbc_mujoco.cli.status import EXIT_OK, EXIT_UNSETTLED

ENV = {**os.environ, "MUJOCO_GL": "disable"}
RAMP_S = 2.0  # the user spacecraft's x ramp (user_spacecraft.SAT120)


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", *args], capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300
    )


@pytest.mark.slow
def test_a_run_that_settles_says_when_and_passes_fail_on_unsettled(tmp_path: Path) -> None:
    """kt = 700 N m/rad on the 120 kg satellite: the run settles, and no later than the
    analysis allows: the least-damped mode the controller damps, excited at the full move when
    the ramp ends, is inside 2 % by the ramp's end plus ln 50 / |sigma|."""
    case = write_sat120(tmp_path / "sat.toml", controller="kt_nm_per_rad = 700.0", horizon_s=12.0)
    out = tmp_path / "run.json"
    result = cli("run", str(case), "--fail-on-unsettled", "--no-progress", "--json", str(out))
    assert result.returncode == EXIT_OK, result.stderr
    summary = json.loads(out.read_text())
    m = summary["metrics"]
    settled = m["settling_time_s"]
    assert summary["verdict"] == "stable" and summary["settled"] is True and m["settled"] is True
    assert settled <= 12.0 - dwell_s(12.0)
    assert settled <= RAMP_S + summary["least_damped_controlled"]["predicted_settling_s"]
    line = result.stdout.strip().splitlines()[-1]
    assert line == f"verdict: stable, settled at {settled:.2f} s"
    assert summary["verdict_line"] == line.removeprefix("verdict: ")


@pytest.mark.slow
def test_a_stable_loop_too_slow_for_its_horizon_is_not_settled_and_exits_7_when_asked(tmp_path: Path) -> None:
    """k0 = 5 N/m on a 120 kg bus (a stiffness typed 100x too soft): the translation loop is
    stable but decays at -0.1 1/s, ln 50 / 0.1 = 39 s, against a 6 s horizon. The verdict says
    stable, not settled, with the analysis's prediction; exit 7 with --fail-on-unsettled only."""
    case = write_sat120(
        tmp_path / "slow.toml",
        controller="k0x_n_per_m = 5.0\nk0y_n_per_m = 5.0\nkt_nm_per_rad = 700.0",
        horizon_s=6.0,
    )
    out = tmp_path / "run.json"
    failing = cli("run", str(case), "--fail-on-unsettled", "--no-progress", "--json", str(out))
    assert failing.returncode == EXIT_UNSETTLED, failing.stderr
    summary = json.loads(out.read_text())
    predicted = summary["least_damped_controlled"]["predicted_settling_s"]
    assert predicted > 6.0 and "shorter than the slowest settling the analysis predicts" in failing.stderr
    assert summary["verdict"] == "stable" and summary["settled"] is False
    assert summary["metrics"]["settling_time_s"] is None
    line = failing.stdout.strip().splitlines()[-1]
    assert line == f"verdict: stable, not settled within 6 s (predicted {predicted:.3g} s)"
    plain = cli("run", str(case), "--no-progress")
    assert plain.returncode == EXIT_OK and plain.stdout.strip().splitlines()[-1] == line
