"""The compiled thrusters (``sim/compiled/thrusters.py``) are ``ThrusterDrive``, bit for bit.

First the allocation on its own, on thousands of seeded requests per set (the default
planar and six-DOF sets, whose symmetry makes vertices of equal cost common, and skewed
sets of uneven jets, where no sum is exact): the thrusts and the shortfall are the Python
allocator's, bitwise, the ties among them included (the argmin takes the first vertex of
least cost, so a cost rounded otherwise in its last bit would pick another). Then a drive
period by period (every modulator and alignment, the carry, the minimum on-time, valve
lag, thrust errors, both knowledges, both priorities, the moment left to a wheel): the
segments, the true ctrl of each, the books and the known wrench. Then whole runs of the
quick Fig. 9 manoeuvre on the jets (a delay that is not a whole number of periods among
them), and the one case the compiled form hands back: a request no vertex answers.
Expected values come from the Python code, the reference.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from conftest import quick_fig09
from engines import bitwise, run_differences

from wbc_mujoco.actuators.allocation import ThrustAllocator
from wbc_mujoco.actuators.modulation import PwmParams, SchmittParams
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive, bus_to_world
from wbc_mujoco.actuators.thrusters import ThrusterParams, ThrusterSet, box_thrusters, corner_thrusters
from wbc_mujoco.config.scenario import parse_scenario
from wbc_mujoco.config.schema import read_toml
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.loop import run_loop
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import make_session, run_scenario

pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")

from wbc_mujoco.sim.compiled import thrusters as ct  # noqa: E402
from wbc_mujoco.sim.compiled.thruster_plan import drive_part  # noqa: E402


def _skewed(base: ThrusterSet, seed: int) -> ThrusterSet:
    """The set with every jet moved, tilted and given its own thrust and Isp: dense
    geometry, no exact products."""
    rng = np.random.default_rng(seed)
    jets = []
    for t in base.thrusters:
        position = np.array(t.position_m) + rng.normal(scale=0.05, size=len(t.position_m))
        direction = np.array(t.direction) + rng.normal(scale=0.2, size=len(t.direction))
        direction /= np.linalg.norm(direction)
        thrust, isp = float(t.max_thrust_n) * rng.uniform(0.5, 1.5), 65.0 * rng.uniform(0.8, 1.2)
        jets.append(ThrusterParams(t.name, tuple(position), tuple(direction), thrust, 0.0, isp))
    return ThrusterSet(tuple(jets))


def _bound(drive: ThrusterDrive, timestep_s: float = 1e-3) -> ThrusterDrive:
    """The drive bound to a free body whose motors bear the jets' names (what ``bind`` reads)."""
    motors = "".join(f'<motor name="{name}" site="s" gear="1 0 0 0 0 0"/>' for name in drive.thrusters.names)
    xml = (
        f'<mujoco><option timestep="{timestep_s}"/><worldbody><body><freejoint/><geom size="0.1" mass="1"/>'
        f'<site name="s"/></body></worldbody><actuator>{motors}</actuator></mujoco>'
    )
    drive.bind(SinglePlant(mujoco.MjModel.from_xml_string(xml)))
    return drive


def _obs(drive: ThrusterDrive, rng: np.random.Generator, at: int) -> tuple[Observation, np.ndarray]:
    """A random sensed attitude as the Observation and as the kernel's vector (``at``)."""
    d = drive.size
    vector = np.zeros(at + 4)
    if drive.thrusters.spatial:
        q = rng.normal(size=4)
        vector[at : at + 4] = q / np.linalg.norm(q) * (1.0 + rng.normal(scale=1e-6))  # a noisy tracker's
        return Observation(*(np.zeros((1, d)),) * 3, None, np.zeros((1, 3)), attitude=vector[None, at : at + 4]), vector
    vector[at] = rng.uniform(-4.0, 4.0)
    position = np.array([[0.0, 0.0, vector[at]]])
    return Observation(position, np.zeros((1, 3)), np.zeros((1, 3)), None, np.zeros((1, 2))), vector


def _request(drive: ThrusterDrive, rng: np.random.Generator) -> np.ndarray:
    """Random, pure-axis (ties), vertex (on/off jets: degenerate) and zero requests, from well
    inside the attainable set to far beyond it."""
    d, f_max = drive.size, drive.thrusters.max_thrust_n
    reach = float(np.abs(drive.matrix).sum(axis=1).max() * f_max.max())
    kind = rng.integers(0, 5)
    size = reach * float(rng.choice([1e-3, 0.05, 0.3, 1.0, 4.0]))
    if kind == 0:
        return size * rng.choice([-1.0, 1.0]) * np.eye(d)[rng.integers(0, d)]
    if kind == 1:
        return drive.matrix @ (f_max * rng.integers(0, 2, size=f_max.size))
    if kind == 2:
        return np.zeros(d) if rng.random() < 0.1 else np.round(rng.normal(scale=size, size=d), 1)
    return rng.normal(scale=size, size=d)


def _ties(allocator: ThrustAllocator, w_bus: np.ndarray) -> bool:
    """Whether the least cost of the request is taken by more than one feasible vertex."""
    target, _ = allocator.attainable(w_bus[None, :])
    solved = np.einsum("kij,bj->ikb", allocator._inverse, target)
    ok = np.ones(allocator._offset.shape[:2] + (1,), dtype=bool)
    for i in range(allocator.size):
        ok &= np.abs(solved[i][:, None, :] - allocator._offset_t[i] - allocator._half[i]) <= allocator._limit[i]
    cost = np.einsum("ki,ikb->kb", allocator._basis_cost, solved)[:, None, :] + allocator._const_cost[:, :, None]
    cost = np.where(ok, cost, np.inf).reshape(-1)
    return bool(np.isfinite(cost.min()) and (cost == cost.min()).sum() > 1)


SETS = {
    "corner": (lambda: corner_thrusters(0.25, 0.125), 3000),
    "corner_skewed": (lambda: _skewed(corner_thrusters(0.25, 0.125), 1), 3000),
    "box": (lambda: box_thrusters((0.25, 0.125, 0.2)), 2000),
    "box_skewed": (lambda: _skewed(box_thrusters((0.25, 0.125, 0.2)), 2), 300),  # 924 bases x 64 patterns
}


@pytest.mark.parametrize("priority", ["moment", "direction"])
@pytest.mark.parametrize("name", list(SETS))
def test_the_compiled_allocation_is_the_python_allocation(name: str, priority: str) -> None:
    """Each request at a random sensed attitude: the thrusts and the shortfall bitwise the
    Python allocator's (B = 1, as the loop calls it), among them requests whose least cost
    several vertices share (counted: the default sets' pure axes and vertex wrenches are
    full of them); the moment left to a wheel on every third. A request the compiled form
    finds no vertex for is one the Python allocator sends to HiGHS, and rare."""
    make, count = SETS[name]
    drive = _bound(ThrusterDrive(make(), priority=priority))
    at = 24 if drive.thrusters.spatial else 2
    part = drive_part(drive, 25, at)
    rng = np.random.default_rng(11)
    d, nthr = drive.size, drive.thrusters.count
    rot, thrust, undelivered = np.empty(d * d), np.empty(nthr), np.empty(d)
    tied = lost = 0
    for j in range(count):
        drive.moment = j % 3 != 0
        obs, vector = _obs(drive, rng, at)
        command = _request(drive, rng)[None, :]
        to_world = bus_to_world(obs, drive.thrusters.spatial)
        expected = drive.allocate(command, obs, to_world)
        wrench = command[0].copy()
        if not drive.moment:
            wrench[drive.moment_rows] = 0.0
        ct._to_world(vector, part.part.i, rot)
        np.testing.assert_array_equal(rot.reshape(d, d), to_world[0])
        if not ct._allocate(wrench, rot, part.part.i, part.part.f, thrust, undelivered):
            lost += 1
            continue
        np.testing.assert_array_equal(thrust, expected.thrust_n[0], err_msg=f"request {j}: {command[0]}")
        np.testing.assert_array_equal(undelivered, expected.undelivered[0], err_msg=f"request {j}")
        tied += _ties(drive.allocator, np.einsum("bji,bj->bi", to_world, wrench[None, :])[0])
    assert lost <= count // 100
    if not name.endswith("skewed"):
        assert tied >= count // 20, tied  # the ties were exercised (corner: 2 in 3, box: 1 in 15)


DRIVES = {
    "pwm": ({"modulation": PwmParams()}, {}),
    "pwm_min_on_centred": ({"modulation": PwmParams(0.004, True, "centred")}, {}),
    "pwm_no_carry": ({"modulation": PwmParams(0.002, False)}, {}),
    "schmitt": ({"modulation": SchmittParams(0.3, 0.1)}, {}),
    "throttled": ({"modulation": None}, {}),
    "lag_errors_commanded": (
        {"modulation": PwmParams(0.003), "knowledge": "commanded", "thrust_error_bias": 0.02, "thrust_error_std": 0.05},
        {"response_time_s": 0.004},
    ),
    "direction_no_moment": ({"modulation": PwmParams(), "priority": "direction", "moment": False}, {}),
}


@pytest.mark.parametrize("spatial", [False, True], ids=["planar", "six_dof"])
@pytest.mark.parametrize("name", list(DRIVES))
def test_a_compiled_drive_is_the_thruster_drive(name: str, spatial: bool) -> None:
    """150 periods of random commands at random attitudes through the Python drive and the
    compiled one: each segment's length and true ctrl, the books (thrust, impulse, on-time,
    firings, shortfall) and the known wrench, bitwise."""
    options, jets = DRIVES[name]
    thrusters = box_thrusters((0.25, 0.125, 0.2), **jets) if spatial else corner_thrusters(0.25, 0.125, **jets)
    drive = _bound(ThrusterDrive(thrusters, **options))
    drive.reset(np.array([7]))
    steps, at = 20, 24 if spatial else 2
    part = drive_part(drive, steps, at)
    part.after_reset()
    p = part.part
    d, nthr = drive.size, drive.thrusters.count
    state = np.zeros(part.size)
    ctrl, qvel = np.zeros(drive._ctrl.shape[1]), np.zeros(1)
    rng = np.random.default_rng(5)
    for period in range(150):
        obs, vector = _obs(drive, rng, at)
        command = _request(drive, rng)
        expected = []
        for length in drive.drive(command[None, :], obs, steps):
            expected.append((length, drive._ctrl[0, drive.ids].copy()))
        assert ct._start_drive(command, vector, ctrl, qvel, steps, p.i, p.f, state), period
        got, off = [], 0
        while off < steps:
            end = ct._write_segment(off, ctrl, p.i, p.f, state)
            got.append((end - off, ctrl[drive.ids].copy()))
            off = end
        assert [g[0] for g in got] == [e[0] for e in expected], period
        for (_, a), (_, b) in zip(got, expected, strict=True):
            np.testing.assert_array_equal(a, b)
        books = ct._state(state, nthr, d)
        for value, channel in zip(books[:5], ct.CHANNELS, strict=True):
            np.testing.assert_array_equal(value, drive.channels()[channel]()[0], err_msg=f"{channel}, period {period}")
        np.testing.assert_array_equal(books[5], drive.delivered()[0])


def _doc(tmp_path, **thrusters):  # type: ignore[no-untyped-def]
    doc = read_toml(quick_fig09(tmp_path), "scenario")
    doc["horizon_s"] = 0.6
    doc.setdefault("simulation", {})["control_period_steps"] = 20
    doc["actuators"] = {"forces": "thrusters", "torque": "thrusters", "thrusters": {"max_thrust_n": 10.0, **thrusters}}
    return doc


RUNS = {
    "pwm": ({"modulation": "pwm", "min_on_time_s": 0.004}, {}),
    "schmitt_lag": ({"modulation": "schmitt", "response_time_s": 0.003}, {}),
    "throttled_errors": ({"modulation": "throttled", "thrust_error_std": 0.05, "thrust_error_bias": 0.01}, {}),
    "delay_of_a_period_and_a_half": ({"modulation": "pwm", "knowledge": "commanded"}, {"computation_delay_steps": 30}),
    "delay_beside_a_wheel": ({"modulation": "pwm"}, {"computation_delay_steps": 7, "wheel": True}),
    "disturbed_delayed": ({"modulation": "pwm"}, {"computation_delay_steps": 13, "disturbed": True}),
}
KICK = {"name": "kick", "type": "impulse", "at": "tip_right", "force_n": [0.0, -20.0, 0.0], "start_s": 0.2}
RANDOM = {"name": "gusts", "type": "random", "at": "bus", "force_n": [1.0, 0.5, 0.0], "start_s": 0.05}


@pytest.mark.parametrize("name", list(RUNS))
def test_thruster_runs_are_the_python_runs(tmp_path, name: str) -> None:  # type: ignore[no-untyped-def]
    """The quick Fig. 9 manoeuvre on the eight jets, 0.6 s at 20 steps a period: PWM with a
    minimum on-time, the Schmitt trigger with valve lag, throttled jets with thrust errors,
    a computation delay of a period and a half (the stream splits drives at the periods'
    ends), one of 7 steps with the moment on a wheel, and one of 13 steps on a plant kicked
    and buffeted (an impulse on a tip, random forces on the bus): the compiled runs are the
    Python runs, bitwise."""
    thrusters, extra = RUNS[name]
    doc = _doc(tmp_path, **thrusters)
    if "computation_delay_steps" in extra:
        doc["simulation"]["computation_delay_steps"] = extra["computation_delay_steps"]
    if extra.get("wheel"):
        doc["actuators"].update(torque="wheel", wheel={})
    if extra.get("disturbed"):
        doc["disturbances"] = [{**KICK, "duration_s": 0.1}, {**RANDOM, "bandwidth_hz": 40.0}]
    scenario = parse_scenario(doc, f"fig09_{name}")
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert fast.meta["engine"] == "compiled", fast.meta.get("engine_note")
    python = run_scenario(scenario, allow_divergence=True)
    assert np.abs(python.truth["thruster_firings"][-1]).sum() > 0  # the jets fired
    assert not run_differences(python, fast)
    if not extra.get("wheel"):  # beside a wheel its momentum channel is I a + I b against I (a + b)
        assert bitwise(python, fast)


def test_a_request_no_vertex_answers_is_handed_back_to_python(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Where the compiled allocation finds no feasible vertex (here: every vertex made
    infeasible), the Python allocator asks HiGHS: the compiled run stops and the whole run
    is the Python loop's, which says why."""
    scenario = dataclasses.replace(parse_scenario(_doc(tmp_path, modulation="pwm"), "fig09_lost"), horizon_s=0.1)

    def session():  # type: ignore[no-untyped-def]
        kind = scenario.plant_kind
        model = kind.compile(scenario.plant, scenario.simulation)
        s = make_session(kind, scenario.plant, model, SinglePlant(model), scenario.horizon_s, scenario.simulation)
        s.actuator.allocator._limit = -np.ones_like(s.actuator.allocator._limit)  # type: ignore[attr-defined]
        return s

    controller = scenario.make_controller()
    record = run_loop(session(), controller, engine="compiled")
    assert record.engine == "python" and "HiGHS" in record.engine_note, record.engine_note
    reference = run_loop(session(), controller)
    np.testing.assert_array_equal(record.position, reference.position)
    np.testing.assert_array_equal(record.truth["thrust_n"], reference.truth["thrust_n"])
