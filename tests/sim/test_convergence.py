"""Discrete converges to continuous, for every controller type: at each scenario's own step,
halving it changes every metric (peaks, overshoots, settling and rise times, impulses) and
the largest growth rate by less than 0.5 %, or by less than a stated noise floor where the
value itself is at the level of the numerics (the bus's nanometre final error, a growth
rate below the analysis' 1e-6 1/s, a settling time that can only move by a sample).

Force WBC on the satellite (Fig. 9) and on a chain (Fig. 5), classic WBC with the ideal
actuator (Fig. 1) and with the PID sub-controller (every Fig. 3 case, stable or not).
"""

from __future__ import annotations

import dataclasses

import pytest
from conftest import SCENARIOS, fastest_engine, run

from wbc_mujoco.analysis.convergence import RULE_RELATIVE, step_convergence
from wbc_mujoco.config.scenario import Scenario, load_scenario, scenario_files
from wbc_mujoco.plants.planar.metrics import spacecraft_metrics
from wbc_mujoco.sim.trajectory import Trajectory

RELATIVE = RULE_RELATIVE
FLOOR = {"final_error_m": 1e-6, "settling_time_s": 1e-3, "overshoot_pct": 0.01, "final_error_rad": 1e-6}
# Shorter horizons where the metrics the rule is about are over by then (the final errors are
# then left out: they would be the values at that horizon, not the scenario's):
# An unstable case runs as its file says: it diverges, has no metrics, and its growth rate is
# what the rule is about.
HORIZON_S = {
    "fig01_ideal_actuator": 9.0,  # settled by 4.8 s (every point)
    "fig05_force_wbc_k0_50": 25.0,  # settled by 13 s
    "fig03": 9.0,  # settled by 5.6 s
}
CHAINS = [
    "fig01_ideal_actuator",
    "fig05_force_wbc_k0_50",
    *sorted(p.stem for p in scenario_files(SCENARIOS) if p.stem.startswith("fig03_")),
]


@pytest.mark.slow
def test_halving_the_step_changes_metrics_by_less_than_half_a_percent(fig09: Scenario, fig09_run: Trajectory) -> None:
    half = dataclasses.replace(fig09, simulation=dataclasses.replace(fig09.simulation, timestep_s=5e-4))
    coarse, fine = spacecraft_metrics(fig09_run).as_dict(), spacecraft_metrics(run(half)).as_dict()
    checked = 0
    for point in ("bus", "tip_left", "tip_right", "attitude"):
        for key, floor in FLOOR.items():
            if key not in coarse[point] or coarse[point][key] is None:
                continue
            a, b = coarse[point][key], fine[point][key]
            assert abs(a - b) <= max(RELATIVE * abs(b), floor), f"{point}.{key}: {a} vs {b}"
            checked += 1
    for key in ("force_peak_n", "torque_peak_nm", "force_impulse_ns"):
        assert coarse[key] == pytest.approx(fine[key], rel=RELATIVE), key
    assert checked >= 10


def _horizon(scenario: Scenario) -> float | None:
    if scenario.expect.outcome == "unstable":
        return None
    return HORIZON_S.get(scenario.id, HORIZON_S["fig03"])


@pytest.mark.slow
@pytest.mark.parametrize("name", CHAINS)
def test_every_chain_controller_is_converged_at_its_step(name: str) -> None:
    """Ideal-actuator, PID and force WBC chains: the rule at the step the file runs at."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    dt = scenario.simulation.timestep_s
    result = step_convergence(scenario, (dt, dt / 2), horizon_s=_horizon(scenario), engine=fastest_engine())
    failing = [f"{c.metric}: {c.values}" for c in result.changes if not c.holds]
    assert not failing, failing
    names = {c.metric for c in result.changes}
    if scenario.expect.outcome == "unstable":
        assert all(result.diverged) and names == {"max_growth_rate_per_s"}  # no metrics from a diverged run
        return
    assert not any(result.diverged)
    for required in ("m2.overshoot_pct", "m2.settling_time_s", "f0_peak_n", "max_growth_rate_per_s"):
        assert required in names, required  # the rule speaks of peaks, overshoot, settling and growth
    if scenario.plant.ideal_actuator:  # type: ignore[union-attr]
        assert "force_peak_n" not in names  # no motor: its force is f0 (f0_peak_n)
    else:
        assert "force_peak_n" in names


@pytest.mark.slow
def test_the_growth_rate_of_an_unstable_pid_chain_converges_from_above() -> None:
    """Fig. 3, m0 = 5 kg: the growth rate falls monotonically as the step shrinks (the ZOH and
    the backward difference are first order), and at the file's step halving moves it by less
    than 0.5 %, while from 2 ms it moves it by about 0.9 % (and from the old 5 ms by 2.2 %)."""
    scenario = load_scenario(SCENARIOS / "fig03_pid_subcontroller_m0_5.toml")
    dt = scenario.simulation.timestep_s
    steps = (4 * dt, 2 * dt, dt, dt / 2)
    growth = step_convergence(scenario, steps, horizon_s=3.0, engine=fastest_engine()).changes[-1]
    assert growth.metric == "max_growth_rate_per_s"
    values = growth.values
    assert all(a > b > 0 for a, b in zip(values, values[1:], strict=False))  # type: ignore[operator]
    changes = growth.relative()
    assert changes[-1] < RELATIVE < changes[0]  # type: ignore[operator]
    ratios = [a / b for a, b in zip(changes, changes[1:], strict=False)]  # type: ignore[operator]
    assert all(r == pytest.approx(2.0, rel=0.15) for r in ratios)  # first order: each halving halves the change
