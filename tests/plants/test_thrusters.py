"""Body-fixed thrusters in MuJoCo: the site transmission, the momentum balance against the
integral of the fired thrusts every step (small model and the Table 1 spacecraft), the
first-order valve lag, and the default set at the corners of the bus box."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from planar_bus import (
    ANCHOR_ARM_M,
    BUS_INERTIA_KGM2,
    BUS_MASS_KG,
    TIMESTEP_S,
    TIP_STIFFNESS_N_PER_M,
    compile_root,
    momentum,
    planar_bus,
)

from wbc_mujoco.actuators.thrusters import corner_thrusters, rotation
from wbc_mujoco.plants.hardware import ActuatorsParams, ThrustersParams
from wbc_mujoco.plants.mjcf import BUS_HALF_WIDTH_M, add_thrusters, compile_model
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.build import build_spacecraft, thruster_set
from wbc_mujoco.plants.planar.params import BusParams, SpacecraftParams

STEPS = 400
THRUSTERS = corner_thrusters(BUS_HALF_WIDTH_M, 0.125)


def test_default_set_sits_at_the_corners_of_the_bus_box():
    params = SpacecraftParams(
        bus=BusParams(bar_height_m=0.3, attach_offset_x_m=0.1),
        actuators=ActuatorsParams(forces="thrusters", torque="thrusters", thrusters=ThrustersParams(max_thrust_n=4.0)),
    )
    model = compile_model(build_spacecraft(params))
    box = model.geom("bus_geom").size[:2]  # the box the builder draws: (offset + half width, bar / 2)
    thrusters = thruster_set(params)
    assert thrusters is not None and thrusters.count == 8
    for t in thrusters.thrusters:
        np.testing.assert_allclose(np.abs(model.site(nm.thruster_site(t.name)).pos[:2]), box, rtol=1e-15)
        assert t.max_thrust_n == 4.0
        # every force points into the box: against the corner's sign on its own axis
        axis = 0 if t.direction[1] == 0 else 1
        assert t.direction[axis] * t.position_m[axis] < 0
    # the set positively spans the plane: opposite faces push both ways on x and y, and both senses of moment
    matrix = thrusters.bus_matrix()
    for row in range(3):
        assert (matrix[row] > 0).any() and (matrix[row] < 0).any()


def test_site_gear_is_force_and_torque_in_the_site_frame():
    """MuJoCo 4.0.1: a site actuator applies ctrl*gear[:3] as a force and ctrl*gear[3:] as a
    torque in the site frame; a one-entry gear (the default) pushes along site x."""
    xml = """<mujoco><compiler angle="radian"/><worldbody><body><freejoint/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/><site name="s" pos="0.1 0.2 0" euler="0 0 0.7"/>
      </body></worldbody><actuator><motor site="s"/><motor site="s" gear="0 0 0 0 0 1"/></actuator></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    np.testing.assert_array_equal(model.actuator_gear[0], [1, 0, 0, 0, 0, 0])
    c, s = np.cos(0.7), np.sin(0.7)
    for actuator, force, torque in ((0, [c, s, 0], np.cross([0.1, 0.2, 0], [c, s, 0])), (1, [0, 0, 0], [0, 0, 1])):
        data.ctrl[:] = 0
        data.ctrl[actuator] = 1.0
        mujoco.mj_forward(model, data)
        # free joint: world force, then torque about the body origin (body frame = world here)
        np.testing.assert_allclose(data.qfrc_actuator, [*force, *torque], atol=1e-15)  # exact trigonometry


def _world_wrench(thrust: np.ndarray, theta: float, bus_xy: np.ndarray, matrix: np.ndarray):
    """World force (2,) and moment about the origin of the thrusts at one instant."""
    f_bus = rotation(np.array([theta]))[0] @ (matrix @ thrust)
    force = f_bus[:2]
    return force, f_bus[2] + bus_xy[0] * force[1] - bus_xy[1] * force[0]


def _balance(model, data, thrusters, spring_bound, steps: int, seed: int, min_rate: float) -> None:
    """Step with random firing patterns; every step, the momentum change must equal the
    trapezoid of the fired wrench in world axes within the trapezoid's error bound.

    Trapezoid error over one step: h^3/12 |g''| to leading order. For the force g = R(theta)
    F_b, |g''| <= (w^2 + |alpha|) |F|; for the moment about the origin add |a_bus||F| +
    2 |v_bus| w |F| + |r_bus| (w^2 + |alpha|) |F|. RK4's own quadrature of the integral is
    O(h^5), and the internal spring forces cancel in the sums stage by stage (linear
    momentum) or to O(h^5) (angular, central forces). Factor 2: the O(h^4) remainder and the
    bound taken at the step's ends."""
    sensors = [model.sensor(nm.thrust_sensor(n)).adr[0] for n in thrusters.names]
    ids = [model.actuator(n).id for n in thrusters.names]
    matrix = thrusters.bus_matrix()
    rng = np.random.default_rng(seed)
    p_prev, h_prev = momentum(model, data)
    moved = 0.0
    for k in range(steps):
        if k % 20 == 0:  # a new random firing pattern every 20 steps; some thrusters throttled
            data.ctrl[ids] = thrusters.max_thrust_n * rng.integers(0, 2, thrusters.count) * rng.uniform(0.2, 1.0)
        theta0, xy0, v0, w0 = data.qpos[2], data.qpos[:2].copy(), np.hypot(*data.qvel[:2]), abs(data.qvel[2])
        spring0 = spring_bound(model, data)
        mujoco.mj_step(model, data)
        fired = data.sensordata[sensors].copy()  # what MuJoCo applied over the step (computed at its start)
        np.testing.assert_array_equal(fired, data.ctrl[ids])
        f0, m0 = _world_wrench(fired, theta0, xy0, matrix)
        f1, m1 = _world_wrench(fired, data.qpos[2], data.qpos[:2], matrix)
        p, h = momentum(model, data)
        force = np.abs(fired).sum()  # >= |F|
        spring = max(spring0, spring_bound(model, data))  # (force, moment) bounds of the springs on the bus
        alpha = (np.abs(matrix[2]) @ fired + spring[1]) / BUS_INERTIA_KGM2
        acc = (force + spring[0]) / BUS_MASS_KG
        w = max(w0, abs(data.qvel[2]))
        r = max(np.hypot(*xy0), np.hypot(*data.qpos[:2]))
        tol_p = 2 * TIMESTEP_S**3 / 12 * (w**2 + alpha) * force + 1e-14
        tol_h = 2 * TIMESTEP_S**3 / 12 * (acc + 2 * v0 * w + r * (w**2 + alpha)) * force + 1e-14
        assert np.abs((p - p_prev) - TIMESTEP_S / 2 * (f0 + f1)).max() <= tol_p, k
        assert abs((h - h_prev) - TIMESTEP_S / 2 * (m0 + m1)) <= tol_h, k
        p_prev, h_prev = p, h
        moved = max(moved, abs(data.qvel[2]))
    assert moved > min_rate and np.hypot(*data.qvel[:2]) > 0.005  # it did rotate and move


def test_momentum_change_is_the_integral_of_the_fired_thrusts_small_model():
    root, bus = planar_bus(with_tip=True)
    add_thrusters(root, bus, THRUSTERS)
    model, data = compile_root(root)

    def spring(model, data):
        mujoco.mj_fwdPosition(model, data)
        pull = TIP_STIFFNESS_N_PER_M * abs(data.ten_length[0] - model.tendon_lengthspring[0, 0])
        return pull, ANCHOR_ARM_M * pull

    _balance(model, data, THRUSTERS, spring, STEPS, seed=7, min_rate=0.1)


def test_momentum_change_is_the_integral_of_the_fired_thrusts_table1():
    """The same balance on the Table 1 spacecraft with its 43 DOF: the 50 lattice springs are
    internal and drop out; the root springs bound the bus's own acceleration."""
    params = SpacecraftParams(name="t", actuators=ActuatorsParams(forces="thrusters", torque="thrusters"))
    model = compile_model(build_spacecraft(params))
    data = mujoco.MjData(model)
    thrusters = thruster_set(params)
    bus_dofs = [model.joint(j).dofadr[0] for j in nm.BUS_JOINTS]

    def spring(model, data):
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        f = data.qfrc_passive[bus_dofs]
        return float(np.hypot(f[0], f[1])), float(abs(f[2]))

    _balance(model, data, thrusters, spring, 200, seed=8, min_rate=0.02)  # 3 kg m^2 turns slower


@pytest.mark.parametrize("tau_s", [0.005, 0.02])
def test_response_lag_is_first_order_and_keeps_the_impulse(tau_s):
    """A pulse through a first-order valve: thrust F (1 - exp(-t/tau)) then an exponential
    tail; the whole impulse (tail included) equals the commanded F * T_on (unit DC gain)."""
    thrusters = corner_thrusters(BUS_HALF_WIDTH_M, 0.125, response_time_s=tau_s)
    root, bus = planar_bus(with_tip=False)
    add_thrusters(root, bus, thrusters)
    model, data = compile_root(root)
    on_steps, f_max = 10, thrusters.max_thrust_n[0]
    pair = [model.actuator("thr_pp_x").id, model.actuator("thr_pm_x").id]  # the +x face: a pure -x force
    sensor = model.sensor(nm.thrust_sensor("thr_pp_x")).adr[0]
    data.ctrl[pair] = f_max
    z = TIMESTEP_S / tau_s
    for k in range(on_steps):
        mujoco.mj_step(model, data)
        expected = f_max * (1 - np.exp(-k * z))  # sensor: thrust at the start of step k
        # RK4 on x' = (u - x)/tau: per-step relative error z^5/120, summed over k steps
        assert abs(data.sensordata[sensor] - expected) <= f_max * (k * z**5 / 120 + 1e-14)
    data.ctrl[:] = 0
    for _ in range(int(round(40 * tau_s / TIMESTEP_S))):  # exp(-40) = 4e-18 of the tail remains
        mujoco.mj_step(model, data)
    impulse = -momentum(model, data)[0][0]
    commanded = 2 * f_max * on_steps * TIMESTEP_S
    assert abs(data.qvel[2]) < 1e-12  # equal and opposite moments
    # Exact up to rounding: RK4 on x' = (u - x)/tau, p' = x maps a step as x -> R(z) x with
    # R = 1 + z + z^2/2 + z^3/6 + z^4/24 (z = -h/tau) and adds h P(z) x to p, P = 1 + z/2 +
    # z^2/6 + z^3/24; since 1 - R(z) = -z P(z) identically, the summed tail h P x/(1 - R) is
    # tau x exactly. Rounding: ~1000 additions at 1.1e-16 each.
    assert abs(impulse - commanded) <= 2e-13 * commanded
