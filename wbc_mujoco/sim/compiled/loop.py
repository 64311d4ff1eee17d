"""The compiled backend of ``run_loop``: the same session, controller and record, the
control periods run by ``kernel.run_segment``.

``plan`` checks that every piece of the session has a compiled form (the plant is one
``SinglePlant``; the sensor model, the kind's reader, the actuator model, the controller,
its reference signals and the truth channels are of types the kernel implements) and
raises ``Refusal`` naming the first that has none; the caller then runs the Python loop.

``run_compiled`` resets the session and the controller as ``run_loop`` does, then runs
the kernel in segments that end where the health monitor looks at MuJoCo's warnings and
the energy balance (every ``WARNING_CHECK_PERIODS`` periods and at the horizon), or at a
sample that fails its per-period test. There the session's own ``HealthMonitor`` judges
the sample, so divergence is detected at the same sample, with the same reason, as in
Python. The kernel writes the samples the monitor keeps for the energy balance (actuator
lengths, held ctrl) into the monitor's own arrays.

The controller and sensor-model objects are not advanced: their state lives in the kernel
during the run (a ``WaveTap`` gets the waves the kernel computed; the sensor model's normals
are drawn before the run, by its own generator in its own blocks, ``compiled/sensors.py``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.actuators.composite import ForcesAndTorque
from wbc_mujoco.actuators.kinematic import KinematicActuator
from wbc_mujoco.actuators.motors import IdealMotors
from wbc_mujoco.actuators.saturation import SaturatedMotors
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.wheel import WheelActuator
from wbc_mujoco.actuators.wheel_set import WheelSetActuator
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.compiled import kernel as kn
from wbc_mujoco.sim.compiled.controllers import LQR_ORACLE, controller_part, lqr_table, reference_table
from wbc_mujoco.sim.compiled.parts import ObsLayout, Part, Refusal
from wbc_mujoco.sim.compiled.readers import reader_part
from wbc_mujoco.sim.compiled.sensors import SensorPart, sensor_part
from wbc_mujoco.sim.compiled.thruster_plan import thruster_part
from wbc_mujoco.sim.compiled.thrusters import THRUSTERS
from wbc_mujoco.sim.compiled.truth import TruthGather, probe_truth
from wbc_mujoco.sim.disturbances import DisturbedPlant
from wbc_mujoco.sim.health import WARNING_CHECK_PERIODS
from wbc_mujoco.sim.loop import PROGRESS_UPDATES, LoopRecord, Progress
from wbc_mujoco.sim.oracle import OracleReader
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.taps import WaveTap

__all__ = ["Plan", "plan", "run_compiled"]


@dataclass
class Plan:
    """Everything the kernel needs, checked (see ``plan``)."""

    controller: Controller  # what to reset (the tap, if there is one)
    tap: WaveTap | None
    layout: ObsLayout
    reader: Part
    control: Part
    state: np.ndarray
    refs: np.ndarray
    actuator: ActuatorForm
    truth: TruthGather
    sensors: SensorPart
    cfg: np.ndarray


@dataclass(frozen=True)
class ActuatorForm:
    """A compiled actuator: its part, its own state vector, the truth channels it records
    there itself (name -> elements) and what it copies from the model after the session's
    reset (the thrusters' thrust errors)."""

    part: Part
    state: np.ndarray
    provided: dict[str, tuple[int, ...]]
    saturation: tuple[np.ndarray, np.ndarray] = (np.zeros(5), np.zeros(2, np.int64))  # off
    after_reset: Callable[[], None] | None = None


def _saturation(motors: SaturatedMotors) -> tuple[np.ndarray, np.ndarray]:
    """``kernel._saturate``'s numbers for the motors' limits (module of actuators/saturation)."""
    p = motors.params
    f_max = np.nan if p.max_force_n is None else p.max_force_n
    t_max = np.nan if p.max_torque_nm is None else p.max_torque_nm
    sat = np.array([1.0, f_max, t_max, float(p.force_mode == "norm"), float(p.report == "commanded")])
    fa, ta = motors.force_axes, motors.torque_axes
    return sat, np.array([fa.size, *fa, ta.size, *ta], dtype=np.int64)


def _motors(model: object, what: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The saturation of ideal or saturated motors (None: unlimited), or ``Refusal``."""
    if type(model) is IdealMotors:
        return None
    if type(model) is SaturatedMotors:
        return _saturation(model)
    raise Refusal(f"the {what} {type(model).__name__} has no compiled form")


def _wheel_numbers(session: Session, torque: object, n: int, force_cols: list[int]) -> tuple[list, list, dict]:
    """``wheels._drive_wheels``'s ai and af for a planar wheel or a six-DOF wheel set beside
    force motors on ``force_cols``, and the rotors' spin axes (joint id -> axis)."""
    model = session.plant.model
    if type(torque) is WheelActuator:
        if n != 3:
            raise Refusal("the planar wheel takes a 3-axis command")
        turn = int(model.joint(torque.bus_joint).dofadr[0])
        rotor = int(model.jnt_bodyid[model.joint(torque.joint).id])
        ints = [len(force_cols), *force_cols, 1, 0, torque.column, turn, torque._col, torque._spin]
        axes = {int(model.joint(torque.joint).id): np.array([0.0, 0.0, 1.0])}
        floats = [torque.params.max_torque_nm, torque.params.max_speed_rad_per_s, model.body_inertia[rotor, 2]]
        return ints, floats, axes
    if type(torque) is WheelSetActuator:
        if n != 6:
            raise Refusal("the wheel set takes a 6-axis command")
        nw = len(torque.axes)
        omega = int(torque._bus_omega[0])
        rotors = [int(model.jnt_bodyid[model.joint(j).id]) for j in torque.joints]
        ints = [len(force_cols), *force_cols, nw, 1, 0, omega, *torque._cols, *torque._spin]
        floats = [torque.params.max_torque_nm, torque.params.max_speed_rad_per_s, *model.body_inertia[rotors, 2]]
        floats += [*torque.axes.reshape(-1), *torque.pinv.reshape(-1)]
        axes = {int(model.joint(j).id): a for j, a in zip(torque.joints, torque.axes, strict=True)}
        return ints, floats, axes
    raise Refusal(f"the torque model {type(torque).__name__} has no compiled form")


def _wheels(session: Session, n: int) -> ActuatorForm:
    """Forces on ideal motor columns beside a planar wheel or a six-DOF wheel set; it
    records ``wheel_limited`` and the kind's ``energy_j`` (the structure's: MuJoCo's less the
    rotors' spin relative to the bus, ``kernel._wheel_energy``), checked against the kind's
    own channel at a state with every rate moving before it is trusted."""
    actuator = session.actuator
    forces, torque = actuator.forces, actuator.torque  # type: ignore[attr-defined]
    saturation = _motors(forces, "force model beside a wheel")
    if forces.columns is None:
        raise Refusal("force motors on every column beside a wheel have no compiled form")
    if saturation is not None and saturation[0][4]:
        raise Refusal("saturated force motors reporting the request beside a wheel have no compiled form")
    ints, floats, axes = _wheel_numbers(session, torque, n, [int(c) for c in forces.columns])
    provided = {"wheel_limited": (0,), "energy_j": (1,)}
    form = ActuatorForm(Part.of(kn.WHEELS, floats, ints), np.zeros(2), provided)
    if saturation is not None:
        form = dataclasses.replace(form, saturation=saturation)
    _check_wheel_energy(session, form, axes)
    return form


def _thrusters(session: Session, n: int, layout: ObsLayout | None) -> ActuatorForm:
    """The thrusters alone, or beside a planar wheel (its energy checked as ``_wheels``'s)."""
    if layout is None:
        raise Refusal("the thrusters' compiled form needs the observation's layout")
    at = 2 if layout.attitude is None else layout.attitude.start  # the sensed angle, or quaternion
    wheel = None
    if type(session.actuator) is ForcesAndTorque:
        ints, floats, axes = _wheel_numbers(session, session.actuator.torque, n, [])
        _check_wheel_energy(session, ActuatorForm(Part.of(kn.WHEELS, floats, ints), np.zeros(2), {}), axes)
        wheel = (ints, floats)
    form = thruster_part(session, n, at, wheel)
    return ActuatorForm(form.part, np.zeros(form.size), form.provided, after_reset=form.after_reset)


def _check_wheel_energy(session: Session, form: ActuatorForm, spin_axes: dict[int, np.ndarray]) -> None:
    """The compiled ``energy_j`` is the kind's channel's (to round-off) at a state where every
    velocity and energy term is a seeded random value, the bodies at the identity attitude
    and the rotors' joint axes their spin axes (``spin_axes``: joint id -> axis); the plant
    is restored bit for bit."""
    channel = session.channels.get("energy_j")
    if channel is None:
        raise Refusal("the kind has no energy_j channel for the wheels' compiled form")
    d = session.plant.data  # type: ignore[attr-defined]
    saved = [d.qvel.copy(), d.energy.copy(), d.xmat.copy(), d.xaxis.copy()]
    try:
        rng = np.random.default_rng(0)
        d.qvel[:] = rng.normal(scale=10.0, size=d.qvel.size)
        d.energy[:] = rng.normal(size=d.energy.size)
        d.xmat[:] = np.eye(3).reshape(-1)
        for joint, axis in spin_axes.items():
            d.xaxis[joint] = axis
        want = float(np.asarray(channel())[0])
        kn._wheel_energy(d.energy, d.qvel, form.part.i, form.part.f, form.state)
        got = float(form.state[1])
    finally:
        d.qvel[:], d.energy[:], d.xmat[:], d.xaxis[:] = saved
        form.state[:] = 0.0
    # round-off is ~1e-16 of these magnitudes (energies of order one, rates of ten rad/s);
    # another formula is off by a rotor's spin energy, I_w w^2 ~ 1e-2 J here
    if not abs(got - want) <= 1e-9 * (1.0 + abs(want)):
        raise Refusal(f"the kind's energy_j ({want!r}) is not the wheels' structure energy ({got!r})")


def _actuator(session: Session, n: int, layout: ObsLayout | None = None) -> ActuatorForm:
    actuator = session.actuator
    if type(actuator) is ThrusterDrive or (
        type(actuator) is ForcesAndTorque and type(actuator.forces) is ThrusterDrive
    ):  # any computation delay: the actuation stream's (thrusters.thruster_period)
        return _thrusters(session, n, layout)
    motors = type(actuator) in (IdealMotors, SaturatedMotors)
    if session.delay_steps and not motors:
        raise Refusal(f"a computation delay with the actuator model {type(actuator).__name__} has no compiled form")
    none = np.zeros(1)
    if motors:
        name = type(actuator).__name__
        if actuator.columns is not None:  # type: ignore[union-attr]
            raise Refusal(f"{name} driving some columns only has no compiled form")
        if session.plant.ctrl.shape[1] != n:
            raise Refusal(f"{name} drives {session.plant.ctrl.shape[1]} ctrl with a {n}-axis command")
        saturation = _motors(actuator, "actuator model")
        form = ActuatorForm(Part.of(kn.IDEAL_MOTORS, [], []), none, {})
        if saturation is None:
            return form
        if saturation[0][4] and session.delay_steps:
            raise Refusal("saturated motors reporting the request under a computation delay have no compiled form")
        return dataclasses.replace(form, saturation=saturation)
    if type(actuator) is KinematicActuator:
        if n != 1:
            raise Refusal("the kinematic actuator takes a 1-axis command")
        code = kn.KINEMATIC if actuator.motion == "hold" else kn.KINEMATIC_RAMP
        return ActuatorForm(Part.of(code, [], [actuator.mocap_index]), none, {})
    if type(actuator) is ForcesAndTorque:
        return _wheels(session, n)
    raise Refusal(f"the actuator model {type(actuator).__name__} has no compiled form")


def plan(session: Session, controller: Controller) -> Plan:
    """The kernel's inputs for this session and controller, or ``Refusal`` with the reason."""
    plant = session.plant
    disturbed = type(plant) is DisturbedPlant
    if disturbed:
        plant = plant.inner  # type: ignore[union-attr]
    if type(plant) is not SinglePlant:
        raise Refusal(f"the plant is a {type(plant).__name__}; the compiled loop runs one SinglePlant each")
    sensors = sensor_part(session)
    read = session.read
    oracle = type(read) is OracleReader
    if oracle:  # the kind's reader with the ground truth appended (sim/oracle.py)
        if read.plant is not plant:  # type: ignore[union-attr]
            raise Refusal("the ORACLE reader reads another plant than the session's")
        read = read.inner  # type: ignore[union-attr]
    reader = getattr(read, "__self__", None)
    if reader is None or getattr(read, "__func__", None) is not getattr(type(reader), "read", None):
        raise Refusal("the session's reader is not a kind's reader object's read method")
    reader_form, layout = reader_part(reader)
    if oracle:
        layout = dataclasses.replace(layout, nstate=plant.model.nq + plant.model.nv)
    tap = controller if isinstance(controller, WaveTap) else None
    inner = tap.controller if tap is not None else controller
    control, state, reference, waves = controller_part(inner, layout)
    if control.code == LQR_ORACLE:  # its target and angle at every period
        refs = lqr_table(inner, session.n_periods, session.period_s)  # type: ignore[arg-type]
    else:
        refs = reference_table(reference, session.n_periods, session.period_s)
    if control.code != LQR_ORACLE and refs.shape[1] != layout.n:
        raise Refusal(f"the reference has {refs.shape[1]} axes, the controller {layout.n}")
    actuator = _actuator(session, layout.n, layout)
    if disturbed and actuator.part.code not in (kn.IDEAL_MOTORS, kn.WHEELS, THRUSTERS):
        raise Refusal(f"disturbances with the actuator model {type(session.actuator).__name__} have no compiled form")
    table_bytes = session.n_periods * session.period_steps * 48 * (len(session.plant.bodies) if disturbed else 0)  # type: ignore[union-attr]
    if table_bytes > MAX_TABLE_BYTES:
        raise Refusal("the disturbances of so long a run are too many steps to tabulate before it")
    truth = probe_truth(plant.data, session.channels, actuator.provided)
    integrator = int(plant.model.opt.integrator)
    energy = int(bool(plant.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY))
    delay = divmod(session.delay_steps, session.period_steps)
    state_at = (layout.state, plant.model.nq, plant.model.nv) if oracle else (0, 0, 0)
    cfg = np.array([layout.n, session.period_steps, integrator, energy, 0, int(waves), *delay, *state_at], np.int64)
    return Plan(controller, tap, layout, reader_form, control, state, refs, actuator, truth, sensors, cfg)


MAX_TABLE_BYTES: Final = 256 * 2**20  # a disturbed run's xfrc table is held at once


def _disturbance_table(plant: DisturbedPlant | None, n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """(the disturbed bodies, (n_steps x bodies x 6) their xfrc_applied at every physics step),
    made by the plant's own ``_write`` as its ``advance`` calls it — at the same steps, in
    the same order, so a random disturbance draws the same numbers — without stepping the
    physics; the plant's disturbances are then reset (as the run's start left them)."""
    if plant is None:
        return np.zeros(0, np.int64), np.zeros(1)
    bodies = np.unique(plant.bodies).astype(np.int64)
    table = np.zeros((n_steps, bodies.size, 6))
    xfrc = plant._xfrc
    k = 0
    while k < n_steps:  # DisturbedPlant.advance's chunks
        plant._write(k)
        until = plant._next_change(k)
        take = 1 if plant._varying(k) else (n_steps - k if math.isinf(until) else min(n_steps - k, int(until) - k))
        table[k : k + take] = xfrc[0, bodies]
        k += take
    plant.reset_disturbances()
    return bodies, table.reshape(-1)


def _observation(row: np.ndarray, layout: ObsLayout) -> Observation:
    """Views of a recorded sample (a row is written once: the next segment rewrites its
    first row with the same values)."""
    return Observation(
        position=row[None, layout.position],
        applied=row[None, layout.applied],
        interface=row[None, layout.interface],
        interface_moment_bus=row[None, layout.moment] if layout.moment_bus else None,
        system_com=row[None, layout.com],
        attitude=None if layout.attitude is None else row[None, layout.attitude],
    )


def run_compiled(session: Session, controller: Controller, progress: Progress | None = None) -> LoopRecord:
    """``run_loop`` with the periods in compiled code (``Refusal`` if a piece has none)."""
    p = plan(session, controller)
    p.controller.reset()
    session.reset()
    health = session.health
    assert health is not None
    disturbed = session.plant if type(session.plant) is DisturbedPlant else None
    plant: SinglePlant = disturbed.inner if disturbed is not None else session.plant  # type: ignore[assignment]
    d, lay, n_periods = plant.data, p.layout, session.n_periods
    bodies, table = _disturbance_table(disturbed, n_periods * session.period_steps)
    n = lay.n
    # every row that is returned is written by the kernel (rows past a divergence are cut)
    obs_rec = np.empty((n_periods + 1, lay.size))
    cmd_rec = np.empty((n_periods, n))
    wave_rec = np.empty((n_periods, 3 * n) if p.cfg[kn.CFG_WAVES] else (1, 3 * n))
    truth_rec = np.empty((n_periods + 1, p.truth.ncol))
    balance = health.balance is not None and health.held is not None
    p.cfg[kn.CFG_BALANCE] = int(balance)
    len_rec = health.balance.lengths[:, 0, :] if balance else np.zeros((1, 1))  # type: ignore[union-attr]
    held_rec = health.held[:, 0, :] if balance else np.zeros((1, 1))  # type: ignore[index]
    astate = p.actuator.state
    astate[:] = 0.0  # as the actuator's reset
    if p.actuator.after_reset is not None:
        p.actuator.after_reset()
    # views of the live values, then the compiled actuator's own state (truth.ACTUATOR_STATE)
    fields = (*(getattr(d, name).reshape(-1) for name in kn.TRUTH_FIELDS), astate)
    live = (d.sensordata, d.ctrl, d.mocap_pos.reshape(-1), d.actuator_length, fields)
    parts: tuple[Any, ...] = (p.reader.code, p.reader.f, p.reader.i, p.control.code, p.control.f, p.control.i)
    act = p.actuator.part
    parts += (p.state, p.refs, act.code, act.i, act.f, astate, *p.actuator.saturation)
    parts += (p.truth.field, p.truth.index, p.truth.weight, p.truth.start)
    noise = p.sensors.start(session.n_periods + 1, d.sensordata.size)  # after session.reset: its seeds
    parts += (*noise, bodies, table, d.xfrc_applied.reshape(-1))
    records = (obs_rec, cmd_rec, wave_rec, truth_rec, len_rec, held_rec)
    m_ptr, d_ptr, limit = plant.model._address, d._address, float(session.divergence_limit)
    every = max(1, n_periods // PROGRESS_UPDATES)
    segment = (m_ptr, d_ptr)
    kn.run_segment(*segment, 0, 0, p.cfg, limit, session.period_s, *live, *parts, *records)  # records sample 0
    k, last = 0, n_periods
    while k < n_periods:
        if health.all_diverged:
            last = k
            break
        k_end = min(n_periods, (k // WARNING_CHECK_PERIODS + 1) * WARNING_CHECK_PERIODS)
        stop = kn.run_segment(*segment, k, k_end, p.cfg, limit, session.period_s, *live, *parts, *records)
        if stop < 0:  # thrusters.thruster_period: no vertex for the request
            raise Refusal(
                f"the thruster allocation of period {-stop - 1} found no feasible vertex (a request on a facet "
                "lost to rounding), which HiGHS solves: the run is the Python loop's"
            )
        obs = _observation(obs_rec[stop], lay)
        session.advanced_to(stop, obs)
        health.check(stop, obs)
        if progress is not None and stop // every > k // every:
            progress(stop / n_periods)
        k = stop
    rows = last + 1
    if p.tap is not None:
        p.tap.keep(wave_rec[:last].reshape(last, 1, 3, n))
    return LoopRecord(
        time_s=np.arange(rows) * session.period_s,
        position=obs_rec[:rows, None, lay.position],
        applied=obs_rec[:rows, None, lay.applied],
        interface=obs_rec[:rows, None, lay.interface],
        interface_moment_bus=obs_rec[:rows, None, lay.moment] if lay.moment_bus else None,
        command=cmd_rec[:last, None, :],
        truth=p.truth.split(truth_rec[:rows]),
        diverged_index=health.diverged_index,
        divergence_reason=health.reasons,
        period_s=session.period_s,
        divergence_quantity=health.quantities,
        warnings=session.warnings(),
        engine="compiled",
    )
