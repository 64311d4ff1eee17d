"""The thruster actuator model end to end in MuJoCo: allocation, PWM segments through
drive(), the momentum per period, the books (impulse, propellant, on-time, firings)
against the thrust sensors, thrust errors from the seed, what is known as commanded or as
measured, and the valve lag's closed form against MuJoCo's filter."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
from planar_bus import TIMESTEP_S, compile_root, momentum, planar_bus

from wbc_mujoco.actuators.modulation import PwmParams
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.thrusters import G0_M_PER_S2, corner_thrusters, propellant_mass_kg
from wbc_mujoco.plants.mjcf import add_thrusters
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.sim.plant import SinglePlant

COMMAND = np.array([[6.0, -4.0, 0.8]])  # world f_x, f_y [N], M_z [N m]: inside the 8 x 10 N set
PERIOD_STEPS = 20


def _setup(tau_s: float = 0.0, **drive):
    thrusters = corner_thrusters(0.04, 0.125, response_time_s=tau_s)
    root, bus = planar_bus(with_tip=True)
    add_thrusters(root, bus, thrusters)
    model, _ = compile_root(root)
    plant = SinglePlant(model)
    model_ = ThrusterDrive(thrusters, **drive)
    model_.bind(plant)
    model_.reset(np.array([11]))
    sensors = [model.sensor(nm.thrust_sensor(n)).adr[0] for n in thrusters.names]
    return thrusters, plant, model_, sensors


def _period(plant, drive, sensors):
    """One control period through drive(); the momentum change, the impulse the thrust
    sensors saw (per thruster) and the largest attitude change within the period."""
    model, data = plant.model, plant.data
    p0, _ = momentum(model, data)
    theta0, dtheta, seen = data.qpos[2], 0.0, np.zeros(len(sensors))
    obs = SimpleNamespace(position=np.array([[data.qpos[0], data.qpos[1], data.qpos[2]]]))
    total = 0
    for steps in drive.drive(COMMAND, obs, PERIOD_STEPS):
        for _ in range(steps):
            mujoco.mj_step(model, data)
            seen += data.sensordata[sensors] * TIMESTEP_S  # thrust at a step's start = over the step
            dtheta = max(dtheta, abs(data.qpos[2] - theta0))
        total += steps
    assert total == PERIOD_STEPS
    return momentum(model, data)[0] - p0, seen, dtheta


def test_throttled_thrusters_deliver_the_command_and_the_momentum():
    thrusters, plant, drive, sensors = _setup(modulation=None)
    period_s = PERIOD_STEPS * TIMESTEP_S
    for _ in range(10):
        dp, seen, dtheta = _period(plant, drive, sensors)
        np.testing.assert_allclose(drive.delivered(), COMMAND, atol=1e-9)  # exact allocation
        np.testing.assert_allclose(drive.undelivered, 0.0, atol=1e-9)
        # the world force turns with the bus during the period: |R(theta) - R(theta0)| <= |dtheta|
        assert np.abs(dp - COMMAND[0, :2] * period_s).max() <= np.abs(seen).sum() * dtheta + 1e-12
    assert plant.data.qpos[2] > 0.005  # the bus did turn


def test_pwm_segments_drive_mujoco_and_the_books_add_up():
    thrusters, plant, drive, sensors = _setup(modulation=PwmParams(min_on_time_s=0.002))
    period_s = PERIOD_STEPS * TIMESTEP_S
    seen_total = np.zeros(thrusters.count)
    for _ in range(10):
        dp, seen, dtheta = _period(plant, drive, sensors)
        seen_total += seen
        np.testing.assert_allclose(seen, drive.thrust_n[0] * period_s, rtol=0, atol=1e-15)  # ideal valves
        assert np.abs(dp - drive.delivered()[0, :2] * period_s).max() <= np.abs(seen).sum() * dtheta + 1e-12
    np.testing.assert_allclose(drive.impulse_ns[0], seen_total, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(drive.on_s[0], seen_total / thrusters.max_thrust_n, rtol=1e-12, atol=1e-15)
    # leading-edge pulses of a constant command: a valve that fires every period opens every period
    fired = seen_total > 0
    assert (drive.firings[0][fired] >= 1).all() and not drive.firings[0][~fired].any()
    propellant = propellant_mass_kg(drive.impulse_ns[0], thrusters.isp_s)
    np.testing.assert_allclose(propellant, seen_total / (thrusters.isp_s * G0_M_PER_S2), rtol=1e-14)


def test_thrust_errors_come_from_the_seed_and_stay_hidden_when_known_as_commanded():
    kw = {"modulation": None, "thrust_error_bias": 0.02, "thrust_error_std": 0.05}
    _, plant_m, measured, sensors = _setup(knowledge="measured", **kw)
    _, plant_c, commanded, _ = _setup(knowledge="commanded", **kw)
    np.testing.assert_array_equal(measured.scale, commanded.scale)  # the same seed, the same thrusters
    again = ThrusterDrive(corner_thrusters(0.04, 0.125), **kw)
    again.bind(plant_m)
    again.reset(np.array([11]))
    np.testing.assert_array_equal(again.scale, measured.scale)
    assert np.abs(measured.scale - 1.02).max() > 0.01  # they do differ from one another
    period_s = PERIOD_STEPS * TIMESTEP_S
    _, seen, _ = _period(plant_m, measured, sensors)
    _period(plant_c, commanded, sensors)
    np.testing.assert_allclose(seen, measured.thrust_n[0] * period_s, rtol=1e-14)  # the truth, both ways
    np.testing.assert_allclose(commanded.delivered(), COMMAND, atol=1e-9)  # it believes the command went out
    true_wrench = (seen / period_s) @ measured.matrix.T  # bus frame; the bus barely turned from 0
    np.testing.assert_allclose(measured.delivered()[0], true_wrench, atol=1e-9)


def test_valve_lag_books_follow_mujocos_filter():
    """With a 15 ms valve the period's true impulse (closed form of the first-order filter)
    equals what the thrust sensors saw, to RK4's local error (h/tau)^5/120 per step."""
    tau = 0.015
    thrusters, plant, drive, sensors = _setup(tau_s=tau, modulation=PwmParams(min_on_time_s=0.002))
    period_s = PERIOD_STEPS * TIMESTEP_S
    for _ in range(6):
        _, seen, _ = _period(plant, drive, sensors)
        # the sensor holds the thrust at each step's start (left rectangle), the closed form the
        # exact integral: they differ by at most (F/tau) h^2 / 2 per step
        bound = thrusters.max_thrust_n / tau * TIMESTEP_S**2 / 2 * PERIOD_STEPS
        assert (np.abs(seen - drive.thrust_n[0] * period_s) <= bound).all()
    mujoco.mj_forward(plant.model, plant.data)
    act = plant.data.act[[plant.model.actuator(n).actadr[0] for n in thrusters.names]]
    z = TIMESTEP_S / tau
    np.testing.assert_allclose(drive._filter[0], act, atol=thrusters.max_thrust_n[0] * 6 * PERIOD_STEPS * z**5 / 120)


def test_propellant_of_a_known_impulse():
    # 65 s x 9.80665 m/s^2 = 637.43225 m/s exhaust speed: that many N s use one kilogram
    assert propellant_mass_kg(637.43225, 65.0) == pytest.approx(1.0, rel=1e-15)
