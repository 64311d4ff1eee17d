"""The one settling definition (analysis/settling.py): a band of 2 % of the manoeuvre's largest
move, the same for every point, and a dwell inside it before the horizon ends."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.analysis.metrics import point_metrics
from wbc_mujoco.analysis.settling import (
    MIN_DWELL_S,
    SETTLING_FRACTION,
    band_of,
    dwell_s,
    run_settling,
    settling_time,
)

DT = 1e-3


def test_the_dwell_is_one_second_or_a_tenth_of_the_horizon() -> None:
    assert dwell_s(4.0) == MIN_DWELL_S
    assert dwell_s(120.0) == pytest.approx(12.0)


def test_a_point_that_enters_its_band_too_late_has_not_settled() -> None:
    """e = exp(-(t - t0)/tau) clipped at 1 reaches 2 % at t0 + tau ln 50. On a 10 s run (dwell 1 s)
    it settles when that leaves a second, and not when it leaves half a second."""
    t = np.arange(0.0, 10.0 + DT / 2, DT)
    tau = 0.5
    for t0, settles in ((10.0 - 1.5 - tau * math.log(50), True), (10.0 - 0.5 - tau * math.log(50), False)):
        error = np.minimum(1.0, np.exp(-(t - t0) / tau))
        got = settling_time(t, error, SETTLING_FRACTION * 1.0)
        if settles:
            assert got == pytest.approx(t0 + tau * math.log(50), abs=2 * DT)
        else:
            assert got is None


def test_the_issue_s_120_s_run_that_settles_at_119_6_s_has_not_settled() -> None:
    """A decaying ringing whose last excursion out of the band is at 119.6 s of a 120 s run:
    the old definition said 'settled from 119.600 s'; the dwell (12 s) says not within 120 s."""
    t = np.arange(0.0, 120.0 + DT / 2, DT)
    error = np.where(t < 119.6, 0.05, 0.0)
    assert settling_time(t, error, 0.02) is None
    assert settling_time(t, error, 0.02, dwell=0.3) == pytest.approx(119.6, abs=DT)


def test_the_band_is_the_manoeuvre_s_not_each_point_s_own_move() -> None:
    """A slew that nearly cancels one tip's move: the bus moves 1 m and settles on tau = 0.2 s;
    the tip moves only 5 mm and rings at 2 Hz with a 7 mm amplitude decaying on 3 s. Against 2 %
    of its own 5 mm the tip settles only once the ringing is below 0.1 mm (3 ln 70 = 12.7 s);
    against 2 % of the manoeuvre's 1 m (20 mm) it is inside from the start, and the run settles
    when the bus does, 0.2 ln 50 = 0.78 s."""
    t = np.arange(0.0, 30.0 + DT / 2, DT)
    bus = 1.0 - np.exp(-t / 0.2)
    ring = 0.007 * np.exp(-t / 3.0) * np.cos(2 * math.pi * 2.0 * t)
    tip = 0.005 + ring
    tip[0] = 0.0
    own = point_metrics(t, tip, np.array([0.005]), band=band_of([0.005]))
    assert own.settling_time_s == pytest.approx(3.0 * math.log(70), abs=0.3)  # the envelope's crossing
    band = band_of([1.0, 0.005])
    assert band == pytest.approx(0.02)
    points = {
        "bus": point_metrics(t, bus, np.array([1.0]), band=band),
        "tip": point_metrics(t, tip, np.array([0.005]), band=band),
    }
    assert points["tip"].settling_time_s == pytest.approx(DT, abs=DT)  # out of the band at t = 0 only
    run = run_settling([p.settling_time_s for p in points.values()], band_m=band, band_rad=None, time_s=t)
    assert run.time_s == pytest.approx(0.2 * math.log(50), abs=2 * DT)
    assert run.settled and run.dwell_s == pytest.approx(3.0)


def test_one_unsettled_signal_or_none_at_all_leaves_the_run_unsettled() -> None:
    t = np.arange(0.0, 10.0, DT)
    assert run_settling([1.0, None], band_m=0.02, band_rad=0.001, time_s=t).time_s is None
    assert run_settling([], band_m=0.0, band_rad=None, time_s=t).time_s is None
    record = run_settling([1.0, 2.5], band_m=0.02, band_rad=0.001, time_s=t)
    assert record.time_s == 2.5
    assert type(record).from_dict(record.as_dict()) == record


def test_a_manoeuvre_that_moves_nothing_has_no_band() -> None:
    t = np.arange(0.0, 5.0, DT)
    assert band_of([0.0, 0.0]) == 0.0
    assert settling_time(t, np.zeros_like(t), 0.0) is None


def test_a_sensed_attitude_offset_is_not_a_slew_and_a_true_slew_has_its_own_band() -> None:
    """The planar attitude's band is 2 % of the true attitude's move: a bias of 4 mrad in the
    sensed theta(0) with no rotation commanded is no slew (no settling, no overshoot); a 1 rad
    slew theta = 1 - exp(-t / tau) settles into 20 mrad at tau ln 50."""
    from types import SimpleNamespace

    from wbc_mujoco.plants.planar.metrics import attitude_metrics

    t = np.arange(0.0, 10.0 + DT / 2, DT)
    still = np.zeros((t.size, 3))
    biased = SimpleNamespace(
        time_s=t,
        position=np.column_stack([still[:, :2], 0.004 * np.exp(-t)]),
        reference=still,
        truth={"bus_qpos": still},
    )
    a = attitude_metrics(biased)
    assert a.overshoot_pct is None and a.settling_time_s is None
    tau = 0.4
    theta = 1.0 - np.exp(-t / tau)
    path = np.column_stack([still[:, :2], theta])
    reference = np.column_stack([still[:, :2], np.ones_like(t)])
    slew = SimpleNamespace(time_s=t, position=path, reference=reference, truth={"bus_qpos": path})
    assert attitude_metrics(slew).settling_time_s == pytest.approx(tau * math.log(50), abs=2 * DT)  # type: ignore[arg-type]
