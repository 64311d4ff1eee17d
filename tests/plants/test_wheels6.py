"""A reaction-wheel set on the six-DOF bus: the pyramid's geometry, the minimum-norm
allocation and its limits, the conservation of the spacecraft's angular momentum when only
the wheels act (the truth channels counting the rotors), the reader's applied torque, and
the ``[actuators.wheel]`` table's checks on this kind."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.actuators.wheel_set import WheelSetActuator, rotors_inertia, wheel_axes
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.hardware import ActuatorsParams
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6
from wbc_mujoco.plants.spacecraft6.kind import KIND
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.plants.spacecraft6.truth import spacecraft6_truth
from wbc_mujoco.sim.plant import SinglePlant

WHEEL = WheelParams()  # 1.364e-3 kg m^2, 0.1 N m, 733 rad/s


def _spacecraft(wheel: WheelParams = WHEEL) -> Spacecraft6Params:
    return Spacecraft6Params(actuators=ActuatorsParams(forces="motors", torque="wheel", wheel=wheel))


def test_pyramid_has_equal_capacity_about_every_axis():
    """At the cant angle arccos(1/sqrt 3) the four axes give A A^T = (4/3) I; the
    orthogonal set is the identity; the rotors' tensor is the thin discs' sum."""
    a = wheel_axes(WHEEL)
    assert a.shape == (4, 3)
    np.testing.assert_allclose(a.T @ a, 4.0 / 3.0 * np.eye(3), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(a, axis=1), 1.0, atol=1e-15)
    assert np.allclose(wheel_axes(dataclasses.replace(WHEEL, layout="orthogonal")), np.eye(3))
    # each disc about the bus centre: I_w / 2 (E - a a^T) + I_w a a^T = I_w / 2 (E + a a^T); the
    # four: 2 I_w E + I_w / 2 (4/3) E = (8/3) I_w E, isotropic
    i_w = WHEEL.inertia_kgm2
    np.testing.assert_allclose(rotors_inertia(WHEEL), (8.0 / 3.0) * i_w * np.eye(3), rtol=1e-14, atol=1e-18)


def _bound():
    params = _spacecraft()
    model = compile_model(build_spacecraft6(params))
    plant = SinglePlant(model)
    actuator = KIND.actuator(params)
    actuator.bind(plant)
    wheels = actuator.torque  # ForcesAndTorque(IdealMotors(forces), WheelSetActuator)
    assert isinstance(wheels, WheelSetActuator)
    return params, model, plant, actuator, wheels


def test_allocation_is_the_minimum_norm_solution_within_the_limits():
    _, _, _, _, wheels = _bound()
    rng = np.random.default_rng(4)
    null = np.array([1.0, -1.0, 1.0, -1.0]) / 2.0  # A n = 0 for the pyramid at azimuths 0, 90, 180, 270
    np.testing.assert_allclose(wheels.axes.T @ null, 0.0, atol=1e-15)
    wanted = rng.uniform(-0.05, 0.05, (20, 3))  # within every wheel's 0.1 N m
    tau = wheels.motor_torques(wanted, np.zeros((20, 4)))
    np.testing.assert_allclose(-tau @ wheels.axes, wanted, atol=1e-15)  # exactly the bus torque asked
    np.testing.assert_allclose(tau @ null, 0.0, atol=1e-15)  # no momentum wasted in the null space
    # beyond the limit: scaled as a whole (the torque's direction kept), the largest wheel at the limit
    big = np.array([[2.0, -1.0, 0.5]])
    tau = wheels.motor_torques(big, np.zeros((1, 4)))
    assert np.abs(tau).max() == pytest.approx(WHEEL.max_torque_nm, rel=1e-12)
    achieved = -tau @ wheels.axes
    np.testing.assert_allclose(np.cross(achieved[0], big[0]), 0.0, atol=1e-15)
    assert achieved[0] @ big[0] > 0
    # a wheel at its speed limit gives no torque that spins it faster; the others keep theirs
    speeds = np.zeros((1, 4))
    free = wheels.motor_torques(wanted[:1], speeds)[0]
    k = int(np.argmax(free))
    speeds[0, k] = WHEEL.max_speed_rad_per_s
    held = wheels.motor_torques(wanted[:1], speeds)[0]
    assert held[k] == 0.0 and np.array_equal(np.delete(held, k), np.delete(free, k))


def test_wheels_alone_keep_the_spacecraft_angular_momentum():
    """Only the wheel motors act (a torque command held for 0.5 s): the bus and panels turn,
    the wheels spin up, and the whole spacecraft's angular momentum about its mass centre
    (rotors included, the truth channel) stays at zero to round-off of the wheels' own
    (RK4 at 1 ms keeps it to 1e-9 of I_w omega), its linear momentum at zero."""
    params, model, plant, actuator, wheels = _bound()
    truth = spacecraft6_truth(model, params, plant.bind, momenta=True)
    reader = KIND.reader(model)
    command = np.array([[0.0, 0.0, 0.0, 0.04, -0.03, 0.05]])
    mujoco.mj_forward(model, plant.data)
    for _ in range(50):
        obs = reader.read(plant.data.sensordata[None, :])
        for steps in actuator.drive(command, obs, 10):
            plant.advance(steps)
    spin = float(np.abs(wheels.momentum_nms()).max())
    assert spin > 1e-3  # the wheels did spin up (0.05 N m for 0.5 s: ~0.01 N m s)
    mujoco.mj_forward(model, plant.data)
    np.testing.assert_allclose(truth["angular_momentum"]()[0], 0.0, atol=1e-9 * spin)
    np.testing.assert_allclose(truth["linear_momentum"]()[0], 0.0, atol=1e-12)
    turned = 2 * math.acos(min(1.0, abs(float(plant.data.qpos[3]))))
    assert turned > 1e-4  # and the bus turned the other way


def test_the_reader_reports_the_wheels_torque_on_the_bus():
    """applied[3:6] is -R sum tau_i a_i from the motors' actuatorfrc sensors, world axes by
    the attitude read with it: the torques the drive wrote, to round-off, and the command to
    the O(1e-5) rad the bus turned since the allocation's attitude."""
    params, model, plant, actuator, wheels = _bound()
    reader = KIND.reader(model)
    np.testing.assert_allclose(reader.wheel_axes, wheels.axes, atol=1e-15)  # read back from the model
    command = np.array([[0.0, 0.0, 0.0, 0.03, 0.02, -0.01]])
    plant.sense()
    for _ in range(5):
        obs = reader.read(plant.data.sensordata[None, :])
        for steps in actuator.drive(command, obs, 10):
            plant.advance(steps)
    plant.sense()
    after = reader.read(plant.data.sensordata[None, :])
    from wbc_mujoco.controllers.so3 import quat_rotate

    expected = quat_rotate(after.attitude[0], -wheels.torque[0] @ wheels.axes)
    np.testing.assert_allclose(after.applied[0, 3:], expected, atol=1e-15)
    np.testing.assert_allclose(after.applied[0, 3:], command[0, 3:], atol=1e-4 * 0.03)  # the bus turned a little


def test_bus_body_keeps_m0_less_the_rotors():
    params = _spacecraft()
    model = compile_model(build_spacecraft6(params))
    bus = model.body("bus")
    rotors = [model.body(f"wheel_{k}_rotor") for k in range(4)]
    total = bus.mass[0] + sum(r.mass[0] for r in rotors)
    assert total == pytest.approx(params.bus.mass_kg, rel=1e-14)


@pytest.mark.parametrize(
    ("wheel", "field"),
    [
        ({"mass_kg": 13.0}, "actuators.wheel.mass_kg"),  # four of them outweigh the 50 kg bus
        ({"inertia_kgm2": 0.2}, "actuators.wheel.inertia_kgm2"),  # the rotors outweigh the bus's tensor
        ({"layout": "hexagon"}, "actuators.wheel.layout"),
        ({"cant_angle_deg": 90.0}, "actuators.wheel.cant_angle_deg"),
    ],
)
def test_bad_wheel_sets_are_one_clear_line(wheel, field):
    from wbc_mujoco.plants.spacecraft6.table import parse_spacecraft6

    with pytest.raises(ParameterError) as err:
        parse_spacecraft6({}, {"actuators": {"forces": "motors", "torque": "wheel", "wheel": wheel}})
    assert any(p.field == field for p in err.value.problems), err.value


def test_a_planar_bus_refuses_a_wheel_layout():
    from wbc_mujoco.plants.planar.table import parse_spacecraft

    with pytest.raises(ParameterError, match=r"actuators.wheel.layout = 'pyramid': a planar bus has one wheel"):
        parse_spacecraft({}, {"actuators": {"torque": "wheel", "wheel": {"layout": "pyramid"}}})
