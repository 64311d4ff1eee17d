"""Metric definitions on signals whose answers are known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.analysis.metrics import point_metrics, residual
from wbc_mujoco.analysis.settling import settling_time
from wbc_mujoco.plants.planar.targets import rigid_target

DT = 1e-4


def test_first_order_approach_settles_at_tau_ln_50() -> None:
    """p = 1 - exp(-t/tau): |p - 1| <= 2 % from t = tau ln 50 on; no overshoot."""
    tau = 0.7
    t = np.arange(0, 10, DT)
    p = 1 - np.exp(-t / tau)
    m = point_metrics(t, p, np.array([1.0]), band=0.02)
    assert m.settling_time_s == pytest.approx(tau * math.log(50), abs=2 * DT)
    assert m.overshoot_pct == 0.0
    assert m.final_error == pytest.approx(math.exp(-10 / tau), rel=1e-3)


def test_second_order_overshoot_formula() -> None:
    """Underdamped step response: overshoot = exp(-zeta pi / sqrt(1 - zeta^2))."""
    zeta, wn = 0.3, 4.0
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.arange(0, 20, DT)
    p = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    m = point_metrics(t, np.column_stack([p, 2 * p]), np.array([1.0, 2.0]), band=0.02)  # a 2-D point along (1, 2)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-4)


def test_never_settling_and_no_motion() -> None:
    t = np.arange(0, 5, 0.01)
    assert point_metrics(t, np.sin(t), np.array([1.0]), band=0.02).settling_time_s is None
    still = point_metrics(t, np.zeros_like(t), np.array([0.0]), band=0.0)  # a manoeuvre that moves nothing
    assert still.settling_time_s is None and still.overshoot_pct is None


def test_settling_time_is_after_the_last_excursion() -> None:
    t = np.arange(10.0)
    err = np.array([5, 4, 0.1, 0.1, 3, 0.1, 0.1, 0.1, 0.1, 0.1])
    assert settling_time(t, err, 1.0, dwell=1.0) == 5.0


def test_residual_of_a_sinusoid_is_its_amplitude() -> None:
    t = np.arange(0, 20, DT)
    assert residual(t, 3.0 + 0.01 * np.sin(2 * np.pi * 3 * t)) == pytest.approx(0.01, rel=1e-6)


def test_rigid_target_rotates_about_the_initial_bus_centre() -> None:
    p0 = np.array([[1.25, 0.0], [0.0, 0.5]])
    target = rigid_target(p0, np.array([0.0, 0.0]), np.array([0.0, 0.5, math.pi / 2]))
    np.testing.assert_allclose(target, [[0.0, 1.75], [-0.5, 0.5]], atol=1e-15)


def test_small_values_print_their_size_not_zero() -> None:
    """A 61 nm error shown in mm with three decimals would read 0.000 mm: it shows 6.10e-05 mm."""
    from wbc_mujoco.analysis.metrics import fmt

    assert fmt(61e-9, 1e3, 3, "mm") == "6.10e-05 mm"
    assert fmt(2.006e-3, 1e3, 3, "mm") == "2.006 mm"
    assert fmt(0.0, 1e3, 3, "mm") == "0.000 mm"
    assert fmt(None, 1.0, 3, "s") == "never"


def test_the_runs_table_json_and_sweep_row_give_one_settling_time(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The text table of ``wbc-mujoco run`` prints the JSON's settling_time_s, and a sweep row
    of the same run carries the same number (Fig. 9 at 5 s: the tips and the bus settle by
    3.3 s and stay inside for the 1 s dwell)."""
    import dataclasses

    from conftest import FIG09

    from wbc_mujoco.analysis.pointing import pointing_summary
    from wbc_mujoco.config.scenario import load_scenario
    from wbc_mujoco.sim.run import run_scenario
    from wbc_mujoco.sinks.summary import format_table, summarize
    from wbc_mujoco.studies.sweep import _row

    scenario = dataclasses.replace(load_scenario(FIG09), horizon_s=5.0)
    traj = run_scenario(scenario)
    summary = summarize(scenario, traj, None, 0.0)
    settling = summary["metrics"]["settling_time_s"]
    assert settling == max(summary["metrics"][p]["settling_time_s"] for p in ("bus", "tip_left", "tip_right"))
    assert f"settled at {settling:.3f} s" in format_table(summary)
    row = _row(0, {}, traj, None, scenario, None)
    assert row["settling_time_s"] == settling
    # the sweep's pointing columns are the run summary's pointing block, summed up
    expected = pointing_summary(summary["pointing"])
    assert expected["pointing_ape_m"] is not None and expected["pointing_ape_rad"] is not None
    assert {k: row[k] for k in expected} == expected
