"""The verdict a user cannot miss: the last line of run and stability, exit 6 with
--fail-on-unstable, the settling time of an unstable loop noted, and the tune command."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT, SCENARIOS, png_size
from user_spacecraft import UNCAPPED, write_sat120

from wbc_mujoco.cli.status import EXIT_BAD_INPUT, EXIT_OK, EXIT_UNSTABLE
from wbc_mujoco.sinks.verdict_text import TRANSIENT_NOTE

ENV = {**os.environ, "MUJOCO_GL": "disable"}


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", *args], capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300
    )


def _last(result: subprocess.CompletedProcess[str]) -> str:
    return result.stdout.strip().splitlines()[-1]


@pytest.mark.slow
def test_a_damped_loop_is_stable_and_exits_0_even_when_asked_to_fail(tmp_path: Path) -> None:
    case = write_sat120(tmp_path / "sat.toml", controller="kt_nm_per_rad = 700.0")
    result = cli("stability", str(case), "--fail-on-unstable")
    assert result.returncode == EXIT_OK, result.stderr
    assert _last(result) == "verdict: stable"


@pytest.mark.slow
def test_stiffness_typed_in_n_per_mm_is_unstable_and_exits_6_only_when_asked(tmp_path: Path) -> None:
    """Springs 1000x too stiff (N/mm typed as N/m): the panel modes beyond 100 Hz outrun the
    1 ms RK4 step and grow; the verdict names the growth rate and where it lives."""
    case = write_sat120(tmp_path / "stiff.toml", stiffness=(3e6, 3.5e6, 4e6), controller="kt_nm_per_rad = 700.0")
    plain = cli("stability", str(case))
    assert plain.returncode == EXIT_OK, plain.stderr
    line = _last(plain)
    assert line.startswith("verdict: UNSTABLE (+") and "1/s at" in line and "left" in line
    failing = cli("stability", str(case), "--fail-on-unstable")
    assert failing.returncode == EXIT_UNSTABLE and _last(failing) == line


@pytest.mark.slow
def test_an_unstable_loop_that_happens_to_settle_gets_no_bare_settling_time(tmp_path: Path) -> None:
    """Table 1's attitude bandwidth on this plant (no panel cap) makes the attitude loop
    unstable; an x move never excites it, so the run settles: every line that shows a
    settling time says beside it that it is a transient."""
    case = write_sat120(tmp_path / "sat.toml", horizon_s=4.0, controller=UNCAPPED)
    result = cli("run", str(case), "--fail-on-unstable")
    assert result.returncode == EXIT_UNSTABLE, result.stderr
    lines = result.stdout.splitlines()
    shown = [x for x in lines if "settl" in x]
    assert shown and all(TRANSIENT_NOTE in x for x in shown)
    assert lines[-1].startswith("verdict: UNSTABLE (") and "theta loop" in lines[-1]
    growing = next(x for x in lines if x.startswith("    mode ") and "growth +" in x)
    assert "(bus_theta " in growing and "left" in growing and "right" in growing  # which loop, which panels
    assert cli("run", str(case)).returncode == EXIT_OK


@pytest.mark.slow
def test_modes_the_bus_sees_within_their_error_are_marginal_without_blame(tmp_path: Path) -> None:
    """Fig. 9's undamped panels: some marginal modes are seen by the bus, so the verdict does
    not say only that the bus cannot see them; its counts are the analysis's, and it says
    why in words: Table 1's springs have no damping."""
    out = tmp_path / "s.json"
    result = cli("stability", str(SCENARIOS / "fig09_xy_translation.toml"), "--fail-on-unstable", "--json", str(out))
    assert result.returncode == EXIT_OK, result.stderr
    written = json.loads(out.read_text())
    marginal = written["marginal"]
    unseen = sum(m["bus_sees"] is False for m in marginal)
    assert 0 < unseen < len(marginal)
    line = _last(result)
    assert line.startswith(f"verdict: marginal — {len(marginal)} undamped flexible modes (")
    assert f"the bus can neither see nor damp {unseen} of them" in line
    assert f"the controller damps the other {len(marginal) - unseen} too little to measure" in line
    assert line.endswith("the structure has no damping of its own")
    assert written["structurally_damped"] is False and written["verdict_line"] == line.removeprefix("verdict: ")


@pytest.mark.slow
def test_a_run_the_analysis_cannot_judge_says_so_last(tmp_path: Path) -> None:
    """A delayed sensor makes the loop periodic, not time-invariant at the period: no verdict."""
    case = write_sat120(tmp_path / "delayed.toml", horizon_s=3.0, extra="\n[sensors.bus_pos]\ndelay_s = 0.002\n")
    result = cli("run", str(case), "--fail-on-unstable")
    assert result.returncode == EXIT_OK, result.stderr
    assert _last(result).startswith("verdict: not analysed (no linear form")


@pytest.mark.slow
def test_an_undamped_panel_mode_the_bus_cannot_see_is_marginal_not_damped(tmp_path: Path) -> None:
    """No structural damping, one-segment panels: the symmetric panel modes are invisible to
    the bus and so undamped by anything; every other mode the controller damps."""
    case = write_sat120(
        tmp_path / "bare.toml",
        segments=1,
        stiffness=(300.0, 350.0, 400.0),
        damping=0.0,
        controller="kt_nm_per_rad = 700.0",
    )
    result = cli("stability", str(case), "--fail-on-unstable", "--json", str(tmp_path / "s.json"))
    assert result.returncode == EXIT_OK, result.stderr
    line = _last(result)
    written = json.loads((tmp_path / "s.json").read_text())
    assert written["verdict"] == "marginal" and all(m["bus_sees"] is False for m in written["marginal"])
    n = len(written["marginal"])
    assert line.startswith(f"verdict: marginal — {n} undamped flexible mode{'s' if n > 1 else ''} (")
    assert "the bus can neither see nor damp" in line and "of them" not in line  # every one of them
    assert line.endswith("the structure has no damping of its own")
    assert all("participation" in m for m in written["modes"])


@pytest.mark.slow
def test_a_diverged_run_says_so_last(tmp_path: Path) -> None:
    """Springs 1000x too soft (kN/m typed as N/m): the bus runs away; exit 3 as before."""
    case = write_sat120(tmp_path / "soft.toml", stiffness=(3.0, 3.5, 4.0), controller=UNCAPPED)
    result = cli("run", str(case), "--horizon", "3")
    assert result.returncode == 3
    assert _last(result).startswith("verdict: DIVERGED at t = ")


MARGIN_KEYS = ("gain_db", "gain_hz", "phase_deg", "crossover_hz", "delay_s", "modulus_db")


@pytest.mark.slow
def test_tune_writes_margins_a_figure_and_a_confirmed_suggestion(tmp_path: Path) -> None:
    out, plot = tmp_path / "tune.json", tmp_path / "tune.png"
    result = cli("tune", str(SCENARIOS / "fig05_force_wbc_k0_50.toml"), "--json", str(out), "--plot", str(plot))
    assert result.returncode == EXIT_OK, result.stderr
    written = json.loads(out.read_text())
    (loop,) = written["loops"]
    assert loop["gain"] == "k0_n_per_m" and loop["upper_factor"] > 1 and loop["points"]
    assert written["confirmation"]["settles"] and written["suggestion"]["margin_reached"]
    for key in ("margins", "margins_at_suggestion"):  # the frequency-domain margins of the one loop
        (name,) = written[key]
        assert name == "x" and set(MARGIN_KEYS) <= set(written[key]["x"])
        assert written[key]["x"]["stable"] and written[key]["x"]["delay_s"] > 0
    assert "margins per loop" in result.stdout
    assert png_size(plot)[0] > 0
    assert _last(result) == "verdict: suggestion confirmed (it settles)"


@pytest.mark.slow
def test_tune_names_a_controller_it_cannot_tune(tmp_path: Path) -> None:
    """A controller with no gains to scale (the LQR oracle), and a loop with no linear form at
    the control period (a delayed sensor makes it periodic): exit 2, the controller named."""
    delayed = write_sat120(tmp_path / "delayed.toml", extra="\n[sensors.bus_pos]\ndelay_s = 0.002\n")
    for case, fragment in (
        (SCENARIOS / "fig09_lqr_oracle.toml", "controller.type = 'lqr_oracle': offers no gains to scale"),
        (delayed, "controller.type = 'force_wbc': has no linear form"),
    ):
        result = cli("tune", str(case))
        assert result.returncode == EXIT_BAD_INPUT, result.stdout
        assert fragment in result.stderr and "Traceback" not in result.stderr


@pytest.mark.slow
def test_a_sweep_with_an_unstable_run_exits_6_only_when_asked(tmp_path: Path) -> None:
    """kt = 700 N m/rad is stable on the user's spacecraft, the derived 2860 is not (above the
    bisected limit of 0.68 x 2860 = 1950)."""
    from wbc_mujoco.cli import main

    base = write_sat120(tmp_path / "sat.toml", horizon_s=3.0)
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'base = "{base}"\n[grid]\n"controller.kt_nm_per_rad" = [700.0, 2860.0]\n', encoding="utf-8")
    args = ["sweep", str(sweep), "--workers", "1", "--no-progress"]
    assert main([*args, "--out", str(tmp_path / "a")]) == EXIT_OK
    assert main([*args, "--out", str(tmp_path / "b"), "--fail-on-unstable"]) == EXIT_UNSTABLE
