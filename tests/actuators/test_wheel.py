"""Reaction wheel in MuJoCo: angular momentum conserved with the wheel alone acting (a
rigid bus, and the Table 1 spacecraft with its panels), the slew the wheel's momentum
predicts, the drive's torque and speed limits, and its sensors."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from planar_bus import BUS_INERTIA_KGM2, compile_root, momentum, planar_bus

from wbc_mujoco.actuators.wheel import WheelActuator, WheelParams
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.hardware import ActuatorsParams
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.build import add_reaction_wheel, build_spacecraft
from wbc_mujoco.plants.planar.params import SpacecraftParams
from wbc_mujoco.sim.plant import SinglePlant

PERIOD_STEPS = 10


def _wheel(params: WheelParams) -> WheelActuator:
    return WheelActuator(params, nm.WHEEL_MOTOR, nm.WHEEL_JOINT, nm.BUS_JOINT_THETA, column=0)


def _run(model, params: WheelParams, bus_torque, periods: int):
    """The drive alone, through its actuator model: each period read, then drive."""
    plant = SinglePlant(model)
    wheel = _wheel(params)
    wheel.bind(plant)
    wheel.reset()
    data = plant.data
    spin = model.joint(nm.WHEEL_JOINT).dofadr[0]
    adr = {
        q: model.sensor(n).adr[0] for q, n in (("speed", nm.SENSOR_WHEEL_SPEED), ("momentum", nm.SENSOR_WHEEL_MOMENTUM))
    }
    rows = []
    for k in range(periods):
        plant.sense()
        mujoco.mj_forward(model, data)  # the momentum sensor is an acceleration-stage one
        rows.append((data.qpos[2], data.qpos[spin], data.qvel[2], data.qvel[spin], momentum(model, data)[1]))
        assert data.sensordata[adr["speed"]] == data.qvel[spin] == wheel.speed_rad_per_s[0]
        assert data.sensordata[adr["momentum"] + 2] == pytest.approx(wheel.momentum_nms()[0], rel=1e-12, abs=1e-15)
        for steps in wheel.drive(np.array([[bus_torque(k)]]), None, PERIOD_STEPS):
            plant.advance(steps)
    return np.array(rows)


def _bare(params: WheelParams):
    root, bus = planar_bus(with_tip=False)
    add_reaction_wheel(root, bus, params)
    return compile_root(root)[0]


def test_wheel_alone_conserves_momentum_and_slews_the_bus_by_its_momentum():
    """A bang-bang slew profile (+0.05, -0.05, 0 N m on the bus). The mass matrix is constant
    (rotor centred on the bus centre) and the torque piecewise constant, so RK4 integrates
    each step exactly: conservation and the slew relation hold to rounding, ~1e-16 per step
    on numbers of order 1 (1e-12 allows ~10^4 steps of accumulation)."""
    params = WheelParams()
    rows = _run(_bare(params), params, lambda k: 0.05 if k < 30 else (-0.05 if k < 60 else 0.0), 90)
    theta, phi = rows[:, 0], rows[:, 1]
    np.testing.assert_allclose(rows[:, 4], 0.0, atol=1e-12 * params.max_momentum_nms)
    i_w = params.inertia_kgm2
    np.testing.assert_allclose((BUS_INERTIA_KGM2 + i_w) * theta, -i_w * phi, rtol=0, atol=1e-12)
    # the motor acts between bus and rotor: I_bus theta'' = M; +M for t_half then -M: theta = (M/I_bus) t_half^2
    t_half = 30 * PERIOD_STEPS * 1e-3
    assert theta[-1] == pytest.approx(0.05 / BUS_INERTIA_KGM2 * t_half**2, rel=1e-9)
    assert abs(rows[-1, 2]) < 1e-12  # at rest again


def test_wheel_alone_conserves_momentum_with_the_panels():
    """Table 1 with a wheel: bus + panels + rotor keep zero angular momentum about the origin
    while the wheel slews the bus against the panels' flexing, to RK4's accuracy on the
    lattice (its springs are internal and central: they cancel, up to O(h^5) per step)."""
    params = SpacecraftParams(name="w", actuators=ActuatorsParams(torque="wheel"))
    model = compile_model(build_spacecraft(params))
    assert model.body(nm.BUS_BODY).mass[0] == pytest.approx(50.0 - 0.9)  # the rotor is part of m0
    wheel = params.actuators.wheel
    rows = _run(model, wheel, lambda k: 0.08 * np.sin(0.02 * k), 300)
    h = rows[:, 4]
    scale = wheel.max_torque_nm * 300 * PERIOD_STEPS * 1e-3  # the largest momentum the rotor could take
    np.testing.assert_allclose(h, 0.0, atol=1e-10 * scale)
    assert np.ptp(rows[:, 0]) > 0.01  # the bus did turn


def test_speed_limit_holds_and_the_other_direction_stays_available():
    params = WheelParams(max_speed_rad_per_s=20.0)
    rows = _run(_bare(params), params, lambda k: -1.0 if k < 60 else 1.0, 80)  # asks for more than 0.1 N m
    speed = rows[:, 3]
    overshoot = params.max_torque_nm * (1 / params.inertia_kgm2 + 1 / BUS_INERTIA_KGM2) * PERIOD_STEPS * 1e-3
    assert speed.max() <= params.max_speed_rad_per_s + overshoot  # at most one period's acceleration past it
    reached = np.flatnonzero(speed >= params.max_speed_rad_per_s)[0]
    assert reached < 60
    assert np.ptp(speed[reached:60]) == 0.0  # no torque at the limit: the speed stays exactly
    assert (np.diff(speed[60:]) < 0).all()  # spinning it down is still allowed
    np.testing.assert_allclose(rows[:, 4], 0.0, atol=1e-12)


def test_drive_limits_torque():
    wheel = _wheel(WheelParams(max_torque_nm=0.1, max_speed_rad_per_s=100.0))
    tau = wheel.motor_torque(np.array([0.05, -0.5, 0.5, -0.5, 0.5]), np.array([0.0, 0.0, 0.0, 100.0, -100.0]))
    np.testing.assert_array_equal(tau, [-0.05, 0.1, -0.1, 0.0, 0.0])
    np.testing.assert_array_equal(wheel.motor_torque(np.array([0.5]), np.array([100.0])), [-0.1])  # slows it


def test_bad_wheel_parameters_are_all_reported():
    with pytest.raises(ParameterError) as err:
        WheelParams(inertia_kgm2=0.0, max_torque_nm=-1.0)
    assert {p.field for p in err.value.problems} == {"inertia_kgm2", "max_torque_nm"}
