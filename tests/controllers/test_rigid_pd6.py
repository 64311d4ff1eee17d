"""The six-DOF rigid PD (``controllers/rigid_pd6.py``): its linear form is the controller's
own first-order behaviour at the final reference (the chart on SO(3) included), and on a
spacecraft soft enough to be rigid at its bandwidth the analysed closed loop has the pole
pair it was placed at, wn (-zeta +- j sqrt(1 - zeta^2))."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.controllers.linear import PoseLayout
from wbc_mujoco.controllers.so3 import quat_exp, quat_log, quat_mul
from wbc_mujoco.plants.spacecraft6.controllers import RigidPd6Spec, rigid_mass_properties
from wbc_mujoco.sensing.observation import Observation

PERIOD = 0.001


def _obs(position: np.ndarray, attitude: np.ndarray) -> Observation:
    return Observation(
        position=np.concatenate([position, quat_log(attitude)])[None, :],
        applied=np.zeros((1, 6)),
        interface=np.zeros((1, 6)),
        interface_moment_bus=np.zeros((1, 3)),
        system_com=np.zeros((1, 3)),
        attitude=attitude[None, :],
    )


def test_linear_form_is_the_controllers_first_order_behaviour():
    """Two samples of small perturbations about the final reference (position and attitude,
    with a derivative filter): the nonlinear command and the linear form's agree to O(d^2)
    (d = 1e-6: the second-order terms are 1e-6 of the first-order ones; 1e-4 allows them)."""
    scenario = load_scenario(SCENARIOS / "slew_3axis_3d.toml")
    spec = RigidPd6Spec(natural_frequency_rad_s=1.5, derivative_filter_s=0.01)
    pd = spec.make(scenario.plant, scenario.reference)
    final = scenario.reference.final
    q_ref = quat_exp(final[3:])
    t_end = scenario.horizon_s - 1.0  # the reference is at rest there
    rng = np.random.default_rng(7)
    layout = PoseLayout()
    form = pd.linear_form(PERIOD, layout, _obs(final[:3], q_ref))
    at = layout.vector(_obs(final[:3], q_ref))[0]
    xi = None
    for k in range(2):
        d = 1e-6
        q = quat_mul(q_ref, quat_exp(rng.normal(0.0, d, 3)))
        obs = _obs(final[:3] + rng.normal(0.0, d, 3), q)
        u = pd(t_end + k * PERIOD, obs)[0]
        y = layout.vector(obs)[0] - at
        scale = float(np.max(spec.pd_gains(scenario.plant).kp)) * d
        if xi is None:  # the first call: the controller's rate starts at zero, so u = Kp e = D y
            np.testing.assert_allclose(u, form.D @ y, atol=1e-4 * scale)
            xi = np.zeros(12)
            xi[0::2] = (form.B @ y)[0::2]  # (z, z') per axis: z = the coordinates, z' = 0
        else:
            xi = form.A @ xi + form.B @ y
            np.testing.assert_allclose(u, form.C @ xi + form.D @ y, atol=1e-4 * scale)


def test_the_analysed_loop_has_the_placed_poles():
    """wn = 0.1 rad/s, far below the panels' 1.7 Hz: the spacecraft is rigid at the loop's
    bandwidth, so each loop's pole pair is wn (-zeta +- j sqrt(1 - zeta^2)) of the frozen
    rigid body (the backward-difference rate at 1 ms moves it by O(wn T) = 1e-4; the panels'
    coupling at (wn / w1)^2 ~ 1e-4: 1e-2 relative allows both). Fig. 9's symmetric spacecraft
    in 3-D: its inertia tensor is diagonal in world axes, so the six loops decouple (with a
    full tensor the PD's diagonal design couples the rotation loops and moves their poles)."""
    scenario = load_scenario(SCENARIOS / "fig09_3d.toml")
    wn, zeta = 0.1, 0.7
    scenario = dataclasses.replace(scenario, controller=RigidPd6Spec(natural_frequency_rad_s=wn, damping_ratio=zeta))
    result = analyse(scenario, verdict=False)
    z = np.asarray(result.eigenvalues)
    s = np.log(z[np.abs(z) > 1e-12]) / result.period_s
    target = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    near = s[np.abs(s - target) < 0.05 * wn]
    assert near.size >= 6, near  # one pair per loop (x, y, z, rx, ry, rz)
    np.testing.assert_allclose(near.real, target.real, rtol=1e-2)
    np.testing.assert_allclose(np.abs(near.imag), target.imag, rtol=1e-2)
    mass, inertia = rigid_mass_properties(scenario.plant)
    kp = RigidPd6Spec(natural_frequency_rad_s=wn).pd_gains(scenario.plant).kp
    assert kp == pytest.approx((mass * wn**2,) * 3 + tuple(i * wn**2 for i in inertia), rel=1e-15)
