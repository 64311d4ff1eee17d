"""The default step (RK4, 1 ms) is converged for the six-DOF model too: on the three-axis
manoeuvre (translation, a skew slew, out-of-plane bending: everything the planar cases do
not exercise) halving the step changes every metric of the 40 s scenario by less than
0.5 %, or by less than a stated floor where the value itself is at round-off level."""

from __future__ import annotations

import dataclasses

import pytest
from conftest import SCENARIOS, fastest_engine, run_metrics, scenario_run

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario

pytestmark = pytest.mark.slow

RELATIVE = 0.005
# Below these a metric is numerical noise or a sampled time: the bus's nanometre final error
# and 1e-8 m residual, the 1e-6 rad attitude residual, a settling time that moves by one
# control period (1 ms), overshoots of a hundredth of a per cent.
FLOOR = {
    "final_error_m": 1e-6,
    "residual_m": 1e-6,
    "settling_time_s": 1e-3,
    "overshoot_pct": 0.01,
    "final_error_rad": 1e-6,
    "residual_rad": 1e-6,
    "peak_deviation_rad": 1e-6,
}


@pytest.mark.xdist_group("slew_3axis_3d")  # test_scenarios' group: the 1 ms run is flown once
def test_halving_the_step_changes_metrics_by_less_than_half_a_percent() -> None:
    path = SCENARIOS / "slew_3axis_3d.toml"
    base = load_scenario(path)
    half = dataclasses.replace(base, simulation=dataclasses.replace(base.simulation, timestep_s=5e-4))
    coarse, fine = (
        run_metrics(scenario_run(path)),
        base.plant_kind.metrics(run_scenario(half, engine=fastest_engine())).as_dict(),
    )
    checked = 0
    for point in ("bus", "tip_left", "tip_right", "attitude"):
        for key, floor in FLOOR.items():
            if key not in coarse[point] or coarse[point][key] is None:
                continue
            a, b = coarse[point][key], fine[point][key]
            assert abs(a - b) <= max(RELATIVE * abs(b), floor), f"{point}.{key}: {a} vs {b}"
            checked += 1
    for key in ("force_peak_n", "torque_peak_nm", "force_impulse_ns", "torque_impulse_nms"):
        assert coarse[key] == pytest.approx(fine[key], rel=RELATIVE), key
    assert checked >= 15
