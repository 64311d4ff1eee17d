"""Closed-loop claims of the spacecraft-grade models against theory.

* Saturation (the paper's Sec. 2.3): force WBC integrates the force *achieved*, so under a
  10 N limit it still comes to rest at the target; fed the *requested* force instead it
  winds up and comes to rest off target by exactly the withheld impulse over Zc (its
  invariant q0 = r - Ic/Zc + I0/Z0 at rest, with the true momentum zero). A rigid PD has
  nothing to wind up and settles too.
* PWM: as the control period shrinks the pulse-modulated loop converges to the loop whose
  thrusters hold the allocated thrust (first order: a leading pulse's impulse centroid
  lags by (T - t_on)/2).
* Thrust known as commanded: a common scale error leaves WBC's rest point alone (at rest
  the true impulse is zero, and so is the nominal one, 1/(1 + e) of it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import FIG09, SCENARIOS, fastest_engine

from wbc_mujoco.actuators.saturation import saturate
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import load_scenario, parse_scenario
from wbc_mujoco.config.schema import read_toml
from wbc_mujoco.plants.planar.metrics import spacecraft_metrics
from wbc_mujoco.sim.run import run_scenario

LIMIT_N, LIMIT_NM = 10.0, 1.0
TOLERANCE_M = 0.005


def _saturated(controller: dict | None = None, report: str = "achieved", horizon_s: float = 30.0):
    doc = read_toml(FIG09, "scenario")
    doc["horizon_s"] = horizon_s
    doc["actuators"] = {"saturation": {"max_force_n": LIMIT_N, "max_torque_nm": LIMIT_NM, "report": report}}
    if controller is not None:
        doc["controller"] = controller
    return parse_scenario(doc, "fig09_saturated")


@pytest.mark.slow
def test_saturated_wbc_comes_to_rest_at_its_target_and_winds_up_on_the_request():
    achieved = run_scenario(_saturated(), engine=fastest_engine())
    m = spacecraft_metrics(achieved)
    assert np.abs(achieved.command[:, :2]).max() > 5 * LIMIT_N  # it asked for far more than it got
    for name, point in m.points.items():
        assert point.final_error < TOLERANCE_M and point.settling_time_s is not None, name
    scenario = _saturated(report="commanded")
    wound = run_scenario(scenario, engine=fastest_engine())
    gains = scenario.make_controller().gains  # type: ignore[attr-defined]
    period = wound.period_s
    # the impulse the limit withheld, which this controller believes it delivered
    axes = np.array([0, 1]), np.array([2])
    withheld = (wound.command - saturate(wound.command, scenario.plant.actuators.saturation, *axes)).sum(
        axis=0
    ) * period
    offset = -withheld[:2] / np.array(gains.zc[:2])
    final = wound.truth["bus_qpos"][-1, :2] - wound.reference[-1, :2]
    assert np.linalg.norm(offset) > 50 * TOLERANCE_M  # a large effect
    # at rest I0 = integral f0 dt is the panels' momentum, zero; RK4's trapezoid of f0 leaves ~1e-9 of it
    np.testing.assert_allclose(final, offset, rtol=1e-3, atol=1e-5)


@pytest.mark.slow
def test_saturated_rigid_pd_settles_too():
    """A PD has no integrator: under the same limit it settles, without WBC's wave terms."""
    pd = {"type": "rigid_pd", "natural_frequency_rad_s": 3.0, "attitude_frequency_rad_s": 3.0, "damping_ratio": 1.0}
    traj = run_scenario(_saturated(pd))
    assert np.abs(traj.command[:, :2]).max() > 5 * LIMIT_N
    for name, point in spacecraft_metrics(traj).points.items():
        assert point.final_error < TOLERANCE_M and point.settling_time_s is not None, name


@pytest.mark.slow
def test_pwm_converges_to_the_throttled_loop_as_the_period_shrinks():
    """Fig. 9 on the corner thrusters (fig09_thrusters, no minimum on-time) at periods 32 ->
    4 ms: the largest difference of the bus and tip paths between the PWM loop and the
    throttled loop falls at least 10x over the three halvings. The attitude has a floor set
    by the step's quantum (one 1 ms step of a 10 N jet is the smallest pulse: at 4 ms a
    quarter of full thrust), which only a smaller step removes; it is not asserted here."""
    base = apply_parameters(
        load_scenario(SCENARIOS / "fig09_thrusters.toml"), {"horizon_s": 8.0, "actuators.thrusters.min_on_time_s": 0.0}
    )
    errors = []
    for steps in (32, 16, 8, 4):
        s = dataclasses.replace(base, simulation=dataclasses.replace(base.simulation, control_period_steps=steps))
        pwm, held = run_scenario(s), run_scenario(apply_parameters(s, {"actuators.thrusters.modulation": "throttled"}))
        bus = np.abs(pwm.truth["bus_qpos"][:, :2] - held.truth["bus_qpos"][:, :2]).max()
        tips = np.abs(pwm.truth["mass_xy"] - held.truth["mass_xy"]).max()
        errors.append((bus, tips))
    errors = np.array(errors)
    assert (errors[-1] < errors[0] / 10).all(), errors
    assert (errors[1:] < errors[:-1]).all(), errors  # every halving brings it closer


@pytest.mark.slow
def test_a_common_thrust_scale_error_leaves_the_rest_point_alone():
    base = apply_parameters(
        load_scenario(SCENARIOS / "fig09_thrusters.toml"),
        {
            "actuators.thrusters.modulation": "throttled",
            "actuators.thrusters.knowledge": "commanded",
            "horizon_s": 25.0,
        },
    )
    for bias in (0.0, 0.1):
        traj = run_scenario(apply_parameters(base, {"actuators.thrusters.thrust_error_bias": bias}))
        for name, point in spacecraft_metrics(traj).points.items():
            assert point.final_error < 1e-3, (bias, name)  # within a millimetre, 10 % too strong or not
