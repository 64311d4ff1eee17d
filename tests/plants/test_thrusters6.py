"""Thrusters on a six-DOF bus: the twelve-jet box set's geometry, the minimum-propellant
allocation in six dimensions against an independent LP solver, saturation with the moment
first, the drive's momentum per period in MuJoCo against the impulse it books, and the
``[actuators]`` table of a ``spacecraft6`` scenario (clear errors, every combination)."""

from __future__ import annotations

import dataclasses
import itertools

import mujoco
import numpy as np
import pytest
from scipy.optimize import linprog

from wbc_mujoco.actuators.allocation import ThrustAllocator
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.thrusters import ThrusterParams, ThrusterSet, box_thrusters, spatial_rotation
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.hardware import ActuatorsParams, ThrustersParams
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6, bus_half_size_m, thruster_set6
from wbc_mujoco.plants.spacecraft6.kind import KIND
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.plant import SinglePlant

HALF = (0.2, 0.125, 0.04)  # the default six-DOF bus box
SET = box_thrusters(HALF, max_thrust_n=10.0)


def test_box_set_columns_are_the_closed_form():
    """Each jet's column is (u, r x u) by hand: x jets on the y faces give +-M_z with arm
    h_y, y jets on the z faces +-M_x with arm h_z, z jets on the x faces +-M_y with arm h_x."""
    a = SET.bus_matrix()
    assert a.shape == (6, 12) and SET.spatial and SET.force_rows == (0, 1, 2)
    arms = {0: (5, HALF[1]), 1: (3, HALF[2]), 2: (4, HALF[0])}  # force axis -> (moment row, arm)
    for t, col in zip(SET.thrusters, a.T, strict=True):
        force_axis = int(np.flatnonzero(np.array(t.direction))[0])
        row, arm = arms[force_axis]
        expected = np.zeros(6)
        expected[force_axis] = t.direction[force_axis]
        r, u = np.array(t.position_m), np.array(t.direction)
        expected[3:] = [r[1] * u[2] - r[2] * u[1], r[2] * u[0] - r[0] * u[2], r[0] * u[1] - r[1] * u[0]]
        np.testing.assert_allclose(col, expected, atol=1e-15)
        assert abs(abs(col[row]) - arm) < 1e-15 and np.count_nonzero(np.abs(col[3:]) > 1e-15) == 1


def test_box_set_positively_spans_and_one_jet_less_does_not():
    allocator = ThrustAllocator(SET, frame="bus")
    for axis, sign in itertools.product(range(6), (1.0, -1.0)):
        w = np.zeros((1, 6))
        w[0, axis] = sign * 0.1
        out = allocator(w)
        np.testing.assert_allclose(out.achieved, w, atol=1e-12)
    with pytest.raises(ParameterError, match=r"cannot produce -z force, -y moment"):
        ThrusterSet(SET.thrusters[:-1])


def _lp_cost(matrix, f_max, cost, w):
    res = linprog(cost, A_eq=matrix, b_eq=w, bounds=list(zip(np.zeros_like(f_max), f_max, strict=True)))
    assert res.status == 0
    return res.fun


MIXED = ThrusterSet(
    tuple(dataclasses.replace(t, isp_s=50.0 + 5.0 * i, max_thrust_n=5.0 + i) for i, t in enumerate(SET.thrusters))
)  # each jet its own thrust and Isp: the cost then picks among the jets


@pytest.mark.parametrize("jets", [SET, MIXED], ids=["box", "mixed"])
def test_allocation_is_the_minimum_propellant_lp(jets):
    """The enumerated vertices give HiGHS's optimum (an independent solver) on requests
    inside the attainable set, and the request exactly."""
    rng = np.random.default_rng(6)
    allocator = ThrustAllocator(jets, frame="bus")
    assert allocator.enumerated
    a, f_max, cost = jets.bus_matrix(), jets.max_thrust_n, 1.0 / jets.isp_s
    w = a @ (rng.uniform(0.0, 1.0, (40, jets.count)) * f_max * 0.5).T  # attainable by construction
    out = allocator(w.T)
    np.testing.assert_allclose(out.achieved, w.T, atol=1e-9)
    assert not out.saturated.any()
    assert (out.thrust_n >= 0).all() and (out.thrust_n <= f_max + 1e-12).all()
    for b in range(w.shape[1]):
        # an LP optimum to the solver's tolerance (HiGHS's default primal/dual 1e-7)
        assert out.thrust_n[b] @ cost == pytest.approx(_lp_cost(a, f_max, cost, w[:, b]), rel=1e-6, abs=1e-9)


def test_cant_jets_and_a_thirteenth_are_solved_by_highs():
    """A general set (canted jets, more than twelve: HiGHS per request) still delivers what
    is attainable at the LP optimum."""
    rng = np.random.default_rng(3)
    extra = ThrusterParams("thr_cant", (0.2, 0.125, 0.04), tuple(np.array([-1.0, -1.0, -1.0]) / np.sqrt(3.0)), 5.0)
    jets = ThrusterSet((*SET.thrusters, extra))
    allocator = ThrustAllocator(jets, frame="bus")
    assert not allocator.enumerated
    a, f_max, cost = jets.bus_matrix(), jets.max_thrust_n, 1.0 / jets.isp_s
    w = a @ (rng.uniform(0.0, 0.5, (5, jets.count)) * f_max).T
    out = allocator(w.T)
    np.testing.assert_allclose(out.achieved, w.T, atol=1e-7)
    for b in range(w.shape[1]):
        assert out.thrust_n[b] @ cost == pytest.approx(_lp_cost(a, f_max, cost, w[:, b]), rel=1e-6)


def test_saturation_keeps_the_moment_first():
    """A force far beyond the jets beside a small moment: the moment is delivered in full and
    the force scaled along its own direction (priority = moment), to the boundary."""
    allocator = ThrustAllocator(SET, frame="bus", priority="moment")
    w = np.array([[500.0, -300.0, 200.0, 0.2, -0.5, 0.7]])
    out = allocator(w)
    assert out.saturated.all()
    np.testing.assert_allclose(out.achieved[0, 3:], w[0, 3:], atol=1e-9)
    force = out.achieved[0, :3]
    scale = np.linalg.norm(force) / np.linalg.norm(w[0, :3])
    np.testing.assert_allclose(force, scale * w[0, :3], rtol=1e-9)
    # at the boundary: a slightly larger force is out of reach
    bigger = np.concatenate([force * 1.001, w[0, 3:]])[None, :]
    assert allocator.scale(bigger)[0] < 1.0


def test_world_requests_turn_with_the_attitude():
    """A world-frame request is allocated in the bus frame by the sensed quaternion, and the
    achieved wrench is reported back in world axes."""
    angle, axis = 0.7, np.array([1.0, 2.0, 2.0]) / 3.0
    q = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])[None, :]
    r = spatial_rotation(q)
    quat_matrix = np.zeros(9)
    mujoco.mju_quat2Mat(quat_matrix, q[0])
    np.testing.assert_allclose(r[0, :3, :3], quat_matrix.reshape(3, 3), atol=1e-15)  # MuJoCo's own rotation
    w = np.array([[2.0, -1.0, 3.0, 0.1, 0.2, -0.1]])
    out = ThrustAllocator(SET)(w, to_world=r)
    np.testing.assert_allclose(out.achieved, w, atol=1e-12)
    body = out.thrust_n @ SET.bus_matrix().T
    np.testing.assert_allclose(r[0] @ body[0], w[0], atol=1e-12)


def _spacecraft(**thrusters):
    return Spacecraft6Params(
        actuators=ActuatorsParams(forces="thrusters", torque="thrusters", thrusters=ThrustersParams(**thrusters))
    )


def test_drive_books_the_momentum_mujoco_gives():
    """Throttled jets on the whole spacecraft in MuJoCo: over each period the system's
    linear momentum grows by the impulse the drive reports delivered (world axes), and its
    angular momentum about the mass centre by the moment about it. The bus turns by
    O(1e-4) rad in a period from rest and the mass centre moves by ~1e-5 m, which bounds
    the error (tolerance 2e-3 relative)."""
    params = _spacecraft(modulation="throttled")
    model = compile_model(build_spacecraft6(params))
    plant = SinglePlant(model)
    drive = KIND.actuator(params)
    drive.bind(plant)
    drive.reset(np.array([0]))
    reader = KIND.reader(model)
    data = plant.data
    total_mass = float(model.body_mass.sum())
    command = np.array([[4.0, -3.0, 2.0, 0.1, -0.3, 0.2]])  # world N, N m: inside the set
    steps_per_period = 25
    mujoco.mj_forward(model, data)
    for _ in range(3):
        mujoco.mj_subtreeVel(model, data)
        p0, h0 = data.subtree_linvel[0] * total_mass, data.subtree_angmom[0].copy()
        obs = reader.read(data.sensordata[None, :])
        com = data.subtree_com[0].copy()
        bus = obs.position[0, :3]
        for steps in drive.drive(command, obs, steps_per_period):
            for _ in range(steps):
                mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)
        mujoco.mj_subtreeVel(model, data)
        period = steps_per_period * model.opt.timestep
        delivered = drive.delivered()[0]
        np.testing.assert_allclose(delivered, command[0], atol=1e-9)  # throttled, exact allocation
        dp = data.subtree_linvel[0] * total_mass - p0
        np.testing.assert_allclose(dp, delivered[:3] * period, rtol=2e-3, atol=1e-9)
        moment_com = delivered[3:] + np.cross(bus - com, delivered[:3])
        np.testing.assert_allclose(data.subtree_angmom[0] - h0, moment_com * period, rtol=2e-3, atol=2e-6)
    assert isinstance(drive, ThrusterDrive)
    assert drive.impulse_ns.sum() > 0


def test_default_set_sits_on_the_bus_box_and_model_has_the_jets():
    params = _spacecraft()
    jets = thruster_set6(params)
    assert jets is not None and jets.count == 12
    model = compile_model(build_spacecraft6(params))
    half = np.array(bus_half_size_m(params))
    for t in jets.thrusters:
        site = model.site(f"{t.name}_site")
        np.testing.assert_allclose(np.abs(site.pos)[np.abs(site.pos) > 0], half[np.abs(site.pos) > 0], rtol=1e-15)
        assert model.actuator(t.name).gear[:3].tolist() == list(t.direction)


@pytest.mark.parametrize(
    ("actuators", "field", "allowed"),
    [
        ({"forces": "thrusters", "torque": "motors"}, "actuators.torque", '"thrusters" or "wheel"'),
        (
            {
                "forces": "thrusters",
                "torque": "thrusters",
                "thrusters": {"set": [{"name": "a", "position_m": [0.1, 0.0], "direction": [-1.0, 0.0]}]},
            },
            "actuators.thrusters",
            "",
        ),
    ],
)
def test_bad_six_dof_hardware_is_one_clear_line(actuators, field, allowed):
    from wbc_mujoco.plants.spacecraft6.table import parse_spacecraft6

    with pytest.raises(ParameterError) as err:
        parse_spacecraft6({}, {"actuators": actuators})
    assert any(p.field.startswith(field) and allowed in p.allowed for p in err.value.problems), err.value


def test_planar_jets_on_a_six_dof_bus_and_spatial_jets_on_a_planar_bus_are_refused():
    from wbc_mujoco.plants.planar.table import parse_spacecraft
    from wbc_mujoco.plants.spacecraft6.table import parse_spacecraft6

    planar_set = [
        {"name": t.name, "position_m": list(t.position_m), "direction": list(t.direction)}
        for t in __import__("wbc_mujoco.actuators.thrusters", fromlist=["corner_thrusters"])
        .corner_thrusters(0.04, 0.125)
        .thrusters
    ]
    spatial_set = [
        {"name": t.name, "position_m": list(t.position_m), "direction": list(t.direction)} for t in SET.thrusters
    ]
    hardware = {"forces": "thrusters", "torque": "thrusters"}
    with pytest.raises(ParameterError, match=r"set\[0\]\.position_m.*six-DOF bus's jets are \(x, y, z\)"):
        parse_spacecraft6({}, {"actuators": {**hardware, "thrusters": {"set": planar_set}}})
    with pytest.raises(ParameterError, match=r"set\[0\]\.position_m.*planar bus's jets are \(x, y\)"):
        parse_spacecraft({}, {"actuators": {**hardware, "thrusters": {"set": spatial_set}}})
    # and the explicit spatial set is flown as given
    sc = parse_spacecraft6({}, {"actuators": {**hardware, "thrusters": {"set": spatial_set}}})
    assert thruster_set6(sc).names == SET.names  # type: ignore[union-attr]


def test_saturated_motors_on_a_six_dof_bus_clip_each_axis():
    from wbc_mujoco.actuators.saturation import SaturatedMotors, SaturationParams

    params = dataclasses.replace(
        Spacecraft6Params(), actuators=ActuatorsParams(saturation=SaturationParams(max_force_n=2.0, max_torque_nm=0.5))
    )
    motors = KIND.actuator(params)
    assert isinstance(motors, SaturatedMotors)
    model = compile_model(build_spacecraft6(params))
    plant = SinglePlant(model)
    motors.bind(plant)
    obs = Observation(np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 3)), np.zeros((1, 3)))
    for _ in motors.drive(np.array([[5.0, -1.0, -3.0, 1.0, -0.2, -0.9]]), obs, 1):
        pass
    np.testing.assert_allclose(plant.ctrl[0], [2.0, -1.0, -2.0, 0.5, -0.2, -0.5])
