"""tune's margins and suggestion against direct eigen-checks, the report's own bisection and
the simulation."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from conftest import SCENARIOS
from user_spacecraft import UNCAPPED, write_sat120

from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.analysis.tune import MARGIN, TOLERANCE, loop_gains, margin, suggest, with_gains
from wbc_mujoco.analysis.verdict import UNSTABLE
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.studies.report import threshold

CHAIN = SCENARIOS / "fig05_force_wbc_k0_50.toml"


def _growth(scenario, gains) -> float:  # type: ignore[no-untyped-def]
    result = analyse(with_gains(scenario, gains), verdict=False)
    assert result is not None
    return result.max_growth_rate_per_s


def test_the_chain_margin_brackets_a_sign_change_and_agrees_with_the_report() -> None:
    """Fig. 5's chain (k0 = 50 N/m): the bracket is at most TOLERANCE wide, the loop is stable
    at its lower end and unstable at its upper end (direct eigen-checks; the judged verdict
    too), and the report's own bisection on k0 (studies/report.threshold: another grid,
    2^-40 wide) falls inside it."""
    scenario = load_scenario(CHAIN)
    gains = loop_gains(scenario)
    assert gains == {"k0_n_per_m": 50.0}
    m = margin(scenario, gains, "k0_n_per_m", full=False)
    assert m.stable_at_one and m.upper is not None
    lo, hi = m.upper
    assert 1.0 < lo < hi <= lo * (1 + TOLERANCE) * (1 + 1e-12)
    inside, outside = _growth(scenario, {"k0_n_per_m": 50.0 * lo}), _growth(scenario, {"k0_n_per_m": 50.0 * hi})
    assert inside < STABLE_TOL_PER_S < outside
    judged = analyse(with_gains(scenario, {"k0_n_per_m": 50.0 * hi * 1.05}))
    assert judged is not None and judged.verdict == UNSTABLE
    found = threshold(lambda v: with_gains(scenario, {"k0_n_per_m": v}), 50.0, 500.0)
    assert found is not None and 50.0 * lo <= found <= 50.0 * hi


@pytest.mark.slow
def test_the_suggestion_has_margin_two_on_every_loop_and_settles(tmp_path: Path) -> None:
    """The new user's spacecraft with Table 1's bandwidths and no panel cap: its attitude
    loop is unstable at kt = J w_t^2 (the 0.93 Hz mode grows). The suggestion must be stable with
    every gain scaled by 1, sqrt(MARGIN) and MARGIN (direct eigen-checks, not tune's
    own margins), decay faster than nothing, and settle in simulation (a 2 % settling time,
    no divergence)."""
    scenario = load_scenario(write_sat120(tmp_path / "sat.toml", horizon_s=15.0, controller=UNCAPPED))
    gains = loop_gains(scenario)
    assert gains is not None and set(gains) == {"k0x_n_per_m", "k0y_n_per_m", "kt_nm_per_rad"}
    assert _growth(scenario, gains) > 0  # the derived gains: unstable (the theta loop)
    margins = [margin(scenario, gains, g) for g in gains]
    kt = next(m for m in margins if m.gain == "kt_nm_per_rad")
    assert not kt.stable_at_one and kt.upper is not None and kt.upper[1] < 1.0
    s = suggest(scenario, margins)
    assert s.reached and math.isfinite(s.decay_per_s) and s.decay_per_s < 0
    for g in gains:
        for factor in (MARGIN, math.sqrt(MARGIN), 1.0):
            assert _growth(scenario, {**s.gains, g: s.gains[g] * factor}) < STABLE_TOL_PER_S, (g, factor)
    traj = run_scenario(with_gains(scenario, s.gains), allow_divergence=True)
    assert not traj.diverged
    settled = scenario.plant_kind.metrics(traj).settling_time_s
    assert settled is not None and settled < scenario.horizon_s


def test_a_controller_without_gains_to_scale_is_named() -> None:
    """The LQR oracle's gains come from a Riccati design, not loop gains a factor can scale."""
    scenario = load_scenario(SCENARIOS / "fig09_lqr_oracle.toml")
    assert loop_gains(scenario) is None
    assert loop_gains(load_scenario(SCENARIOS / "fig05_rigid_pd_zvd.toml")) == {"natural_frequency_rad_s": 0.5}


@pytest.mark.parametrize("name", ["k0_n_per_m"])
def test_scaling_a_gain_scales_only_that_gain(name: str) -> None:
    """with_gains sets the field itself: the spec's design rule (Zc from k0) follows."""
    scenario = load_scenario(CHAIN)
    moved = with_gains(scenario, {name: 100.0})
    assert moved.controller.k0_n_per_m == 100.0  # type: ignore[attr-defined]
    zc0 = scenario.controller.gains(scenario.plant).zc[0]  # type: ignore[attr-defined]
    zc1 = moved.controller.gains(moved.plant).zc[0]  # type: ignore[attr-defined]
    assert zc1 == pytest.approx(zc0 * math.sqrt(2.0), rel=1e-12)  # Zc = 0.5 sqrt(k0 m0)
