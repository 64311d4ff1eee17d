"""The design mass-centre axis of force WBC, and the rigid PD it is compared with: by hand,
against MuJoCo's mass centre of the undeformed spacecraft, and their linear forms against
the controllers themselves."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from wbc_mujoco.controllers.force_wbc import ForceWbc, ForceWbcGains
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.controllers.rigid_pd import RigidPd, RigidPdGains
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.planar.build import build_spacecraft
from wbc_mujoco.plants.planar.kind import KIND
from wbc_mujoco.plants.planar.lattice import design_mass_centre, rigid_mass_properties
from wbc_mujoco.plants.planar.params import AppendageParams, BusParams, SpacecraftParams
from wbc_mujoco.references import Constant, Reference
from wbc_mujoco.sensing.observation import Observation

ASYMMETRIC = SpacecraftParams(
    name="asym",
    bus=BusParams(attach_offset_x_m=0.05),
    appendages=(AppendageParams("left", segments=2, mass_kg=0.15), AppendageParams("right", segments=5, mass_kg=0.3)),
)
LAYOUT = Layout(3, moment_bus=True)
ZERO = Reference((Constant(0.0),) * 3)


def _obs(q, applied, f0, m_bus, com=(0.0, 0.0)) -> Observation:
    return Observation(
        position=np.atleast_2d(q).astype(float),
        applied=np.atleast_2d(applied).astype(float),
        interface=np.atleast_2d(f0).astype(float),
        interface_moment_bus=np.atleast_1d(float(m_bus)),
        system_com=np.atleast_2d(com).astype(float),
    )


def test_design_mass_centre_is_mujocos_mass_centre_of_the_undeformed_spacecraft():
    """subtreecom of the world at qpos0 (MuJoCo's own sum over the bodies) is the design point;
    moved rigidly anywhere, the point carried by the bus pose stays on it."""
    model = compile_model(build_spacecraft(ASYMMETRIC))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    c = design_mass_centre(ASYMMETRIC)
    assert abs(c[0]) > 0.01  # an asymmetric spacecraft: its mass centre is off the bus centre
    np.testing.assert_allclose(data.subtree_com[0, :2], c, atol=1e-14)
    mass, inertia = rigid_mass_properties(ASYMMETRIC)
    assert mass == pytest.approx(mujoco.mj_getTotalmass(model), rel=1e-14)
    gains = ForceWbcGains(k0=(1.0,) * 3, zc=(1.0,) * 3, z0=(1.0,) * 3, moment_axis="design_com", design_com_m=c)
    ctl = ForceWbc(gains, ZERO)
    for final in ((0.3, -0.2, 0.7), (-1.0, 2.0, -2.5)):
        data.qpos[:] = KIND.target_qpos(model, ASYMMETRIC, np.array(final))
        mujoco.mj_forward(model, data)
        obs = _obs(final, [0, 0, 0], [0, 0, 0], 0.0)
        np.testing.assert_allclose(ctl.mass_centre(obs)[0], data.subtree_com[0, :2], atol=1e-13)
    # the rigid inertia about the bus centre: the bus's plus m r^2 of every point mass
    assert inertia > ASYMMETRIC.bus.inertia


def test_moment_about_the_design_mass_centre_by_hand():
    """M0 about p = M0_bus + (p_bus - p) x f0, with p = p_bus + R(theta) c."""
    c, theta = (0.1, -0.05), 0.3
    gains = ForceWbcGains(k0=(1.0,) * 3, zc=(1.0,) * 3, z0=(1.0,) * 3, moment_axis="design_com", design_com_m=c)
    load = ForceWbc(gains, ZERO).interface_load(_obs([1.0, 2.0, theta], [0, 0, 0], [2.0, 3.0, 99.0], 0.7))
    arm = -np.array([math.cos(theta) * c[0] - math.sin(theta) * c[1], math.sin(theta) * c[0] + math.cos(theta) * c[1]])
    assert load[0, 2] == pytest.approx(0.7 + arm[0] * 3.0 - arm[1] * 2.0, rel=1e-15)
    np.testing.assert_array_equal(load[0, :2], [2.0, 3.0])


def _linear_run(ctl, form, ys: np.ndarray) -> np.ndarray:
    """Commands of the linear form xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k from rest."""
    xi = np.zeros(form.A.shape[0])
    out = []
    for y in ys:
        xi = form.A @ xi + form.B @ y
        out.append(form.C @ xi + form.D @ y)
    return np.array(out)


@pytest.mark.parametrize("make", ["design_wbc", "rigid_pd"])
def test_linear_forms_are_the_controllers(make):
    """Random small measurement sequences about an operating point at theta0 = 0.4 with no
    load: the controller's commands equal its linear form's to second order in the size of
    the perturbation (the design-axis moment arm turns with theta; the PD is linear)."""
    period, theta0 = 0.01, 0.4
    at = _obs([0.2, -0.1, theta0], [0, 0, 0], [0, 0, 0], 0.0)
    rng = np.random.default_rng(5)
    base = rng.normal(size=(30, LAYOUT.size))
    base[0] = 0.0  # start at the operating point: both begin with no history
    residual = []
    for eps in (1e-3, 1e-4):
        if make == "design_wbc":
            gains = ForceWbcGains(
                k0=(1000.0, 1000.0, 50.0),
                zc=(110.0, 110.0, 2.0),
                z0=(37.0, 40.0, 45.0),
                moment_axis="design_com",
                design_com_m=(0.12, -0.04),
                thrust_moment_in_torque_integral=True,
            )
            ctl = ForceWbc(gains, ZERO)
        else:
            ctl = RigidPd(RigidPdGains(kp=(54.0, 54.0, 3.0), kd=(108.0, 108.0, 6.0)), ZERO)
        form = ctl.linear_form(period, LAYOUT, at)
        ys = eps * base
        ys[:, 2] += theta0  # the operating point's attitude; its position terms are linear anyway
        lin = _linear_run(ctl, form, eps * base)
        got = []
        for k, y in enumerate(ys):
            obs = _obs(y[:3] + np.r_[0.2, -0.1, 0.0], y[3:6], y[6:9], y[9], com=(0.2, -0.1))
            got.append(ctl(k * period, obs)[0])
        # subtract the operating point's own command (the linear form describes deviations)
        ctl.reset()
        rest = np.array(
            [
                ctl(k * period, _obs([0.2, -0.1, theta0], [0, 0, 0], [0, 0, 0], 0.0, com=(0.2, -0.1)))[0]
                for k in range(len(ys))
            ]
        )
        residual.append(np.abs(np.array(got) - rest - lin).max() / eps)
    # linear in eps: the relative residual shrinks with eps (second-order terms only)
    # (or, for the linear PD, rounding: commands of O(1e3 eps) to 1e-16, divided by eps)
    assert residual[1] < residual[0] / 5 or residual[1] < 1e-6, residual
