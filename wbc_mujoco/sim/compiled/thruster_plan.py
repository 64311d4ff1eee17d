"""The plan of the compiled thrusters (``thrusters.py``): their numbers, checked.

``thruster_part`` reads a bound ``ThrusterDrive`` (alone, or beside a planar wheel) into the
compiled form's int and float arrays (its header's slots, then the allocator's precomputed
bases, patterns, facets and costs exactly as the Python allocator holds them, the jets'
thrusts, valve constants and the decay of every segment length, computed by the model's
own expression), or refuses what has no compiled form, by name. Before it is trusted, the
compiled allocation is run against the Python allocator on seeded requests: a bit of
difference anywhere (a numpy that sums otherwise) refuses it (once per set of numbers and
process: a sweep's variants of one set are checked once).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.actuators.allocation import ThrustAllocator
from wbc_mujoco.actuators.composite import ForcesAndTorque
from wbc_mujoco.actuators.modulation import PulseWidthModulator, SchmittTrigger
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive, bus_to_world
from wbc_mujoco.actuators.wheel import WheelActuator
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.compiled import thrust_allocation as ta
from wbc_mujoco.sim.compiled import thrust_layout as th
from wbc_mujoco.sim.compiled.blas import gemv_args, numpy_blas
from wbc_mujoco.sim.compiled.parts import Part, Refusal

__all__ = ["CHECKS", "ThrusterPart", "drive_part", "thruster_part"]

CHECKS: Final = 160  # seeded requests the plan checks the compiled allocation on
_CHECKED: set[str] = set()  # the parts (their numbers' digest) checked in this process


@dataclass(frozen=True)
class ThrusterPart:
    """The compiled thrusters: the part, the state's size, the channels it records (name ->
    state elements) and what to copy in after the session's reset (the thrust errors)."""

    part: Part
    size: int
    provided: dict[str, tuple[int, ...]]
    after_reset: Callable[[], None]


class _Pack:
    """Tables appended to the float and int arrays, their offsets written into the header."""

    def __init__(self) -> None:
        self.i: list[int] = [0] * th.HEADER
        self.f: list[float] = []

    def floats(self, slot: int, values: Any) -> None:
        self.i[slot] = len(self.f)
        self.f += [float(v) for v in np.asarray(values, dtype=np.float64).reshape(-1)]

    def ints(self, slot: int, values: Any) -> None:
        self.i[slot] = len(self.i)
        self.i += [int(v) for v in np.asarray(values, dtype=np.int64).reshape(-1)]


def _drive_of(session: Any) -> tuple[ThrusterDrive, WheelActuator | None]:
    actuator = session.actuator
    if type(actuator) is ThrusterDrive:
        return actuator, None
    assert type(actuator) is ForcesAndTorque
    if type(actuator.torque) is not WheelActuator:
        raise Refusal(f"thrusters beside the torque model {type(actuator.torque).__name__} have no compiled form")
    return actuator.forces, actuator.torque  # type: ignore[return-value]


def thruster_part(session: Any, n: int, at: int, wheel: tuple[list[int], list[float]] | None) -> ThrusterPart:
    """The compiled form of the session's thrusters (``ThrusterDrive``, alone or beside a
    planar wheel whose numbers ``wheel`` gives: ``wheels._drive_wheels``'s ai and af), or
    ``Refusal``; ``at`` is where the observation holds the sensed attitude."""
    drive, torque = _drive_of(session)
    if n != drive.size:
        raise Refusal(f"the thrusters take a {drive.size}-axis wrench, the command has {n}")
    if torque is not None and drive.thrusters.spatial:
        raise Refusal("six-DOF thrusters beside a wheel have no compiled form")
    return drive_part(drive, session.period_steps, at, torque, wheel)


def drive_part(
    drive: ThrusterDrive,
    steps: int,
    at: int,
    torque: WheelActuator | None = None,
    wheel: tuple[list[int], list[float]] | None = None,
) -> ThrusterPart:
    """``thruster_part`` of a bound drive, for periods of ``steps`` physics steps."""
    allocator = drive.allocator
    ilp64, why = numpy_blas()
    if why is not None:
        raise Refusal(f"{why}: the thrusters' allocation has no compiled form")
    if type(allocator) is not ThrustAllocator or allocator.frame != "world":
        raise Refusal("a thruster allocator other than the world-frame ThrustAllocator has no compiled form")
    if not allocator.enumerated:
        raise Refusal(f"{drive.thrusters.count} thrusters are allocated by HiGHS, one LP per request: no compiled form")
    if drive.nsim != 1:
        raise Refusal("the compiled thrusters drive one simulation")
    modulator = drive.modulator
    pack = _Pack()
    mode = th.MOD_NONE
    if type(modulator) is PulseWidthModulator:
        mode = th.MOD_PWM
        if modulator.min_on_steps > steps:
            raise Refusal("a minimum on-time longer than the control period has no compiled form (Python says why)")
        if not np.array_equal(modulator.max_thrust_n, drive.thrusters.max_thrust_n):
            raise Refusal("a modulator of other thrusts than the set's has no compiled form")
    elif type(modulator) is SchmittTrigger:
        mode = th.MOD_SCHMITT
    elif modulator is not None:
        raise Refusal(f"the modulator {type(modulator).__name__} has no compiled form")
    nthr, d = drive.thrusters.count, drive.size
    k, npat = allocator._basis.shape[0], allocator._offset.shape[1]
    pwm = modulator.params if mode == th.MOD_PWM else None  # type: ignore[union-attr]
    lagged = drive.tau_s > 0
    head = {
        th.A_N: nthr, th.A_D: d, th.A_K: k, th.A_P: npat, th.A_F: allocator.normals.shape[0], th.A_MOD: mode,
        th.A_MOMENT: int(drive.moment), th.A_PRIORITY: int(allocator.priority == "direction"),
        th.A_MEASURED: int(drive.knowledge == "measured"), th.A_CARRY: int(bool(pwm and pwm.carry_remainder)),
        th.A_CENTRED: int(bool(pwm and pwm.alignment == "centred")),
        th.A_MIN_ON: modulator.min_on_steps if mode == th.MOD_PWM else 0,  # type: ignore[union-attr]
        th.A_SPATIAL: int(drive.thrusters.spatial), th.A_ATTITUDE: at, th.A_WHEEL: int(torque is not None),
        th.A_WHEEL_COL: torque.column if torque is not None else 0,
        th.A_WHEEL_CTRL: torque._col if torque is not None else 0, th.A_LAGGED: int(lagged.any()),
        th.A_ILP64: int(bool(ilp64)),
    }  # fmt: skip
    for slot, value in head.items():
        pack.i[slot] = int(value)
    normals_order, normals_lda, normals = gemv_args(allocator.normals.T)
    matrix_order, matrix_lda, matrix = gemv_args(allocator.matrix.T)
    pack.i[th.A_N_ORDER], pack.i[th.A_N_LDA], pack.i[th.A_M_ORDER], pack.i[th.A_M_LDA] = (
        normals_order, normals_lda, matrix_order, matrix_lda,
    )  # fmt: skip
    pack.ints(th.A_IDS, drive.ids)
    pack.ints(th.A_BASIS, allocator._basis)
    pack.ints(th.A_REST, allocator._rest)
    pack.ints(th.A_FORCE, [int(i in allocator.force_rows) for i in range(d)])
    pack.ints(th.A_WAI, wheel[0] if wheel is not None else [0])
    pack.floats(th.A_NORMALS, normals)
    pack.floats(th.A_OFFSETS, allocator.offsets)
    pack.floats(th.A_MATRIX, matrix)
    pack.floats(th.A_INV, allocator._inverse)
    pack.floats(th.A_OFF, allocator._offset)
    pack.floats(th.A_OFFT, allocator._offset_t)
    pack.floats(th.A_HALF, allocator._half)
    pack.floats(th.A_LIMIT, allocator._limit)
    pack.floats(th.A_BCOST, allocator._basis_cost)
    pack.floats(th.A_CCOST, allocator._const_cost)
    pack.floats(th.A_RESTF, allocator._rest_f)
    pack.floats(th.A_MAX, drive.thrusters.max_thrust_n)
    pack.floats(th.A_SCALE, np.ones(nthr))  # the thrust errors: copied in after each reset
    pack.floats(th.A_TAU, drive.tau_s)
    decay = np.zeros((steps + 1, nthr))  # ThrusterDrive._segment's decay of a segment of so many steps
    for count in range(1, steps + 1):
        duration = count * drive.timestep_s
        decay[count] = np.exp(-duration / np.where(lagged, drive.tau_s, 1.0))
    pack.floats(th.A_DECAY, decay)
    pack.floats(th.A_WAF, wheel[1] if wheel is not None else [0.0])
    on_off = (modulator.params.on_fraction, modulator.params.off_fraction) if mode == th.MOD_SCHMITT else (0.0, 0.0)  # type: ignore[union-attr]
    pack.floats(th.A_SCALARS, [drive.timestep_s, *on_off])
    part = Part.of(th.THRUSTERS, pack.f, pack.i)
    scale_at = int(part.i[th.A_SCALE])

    def after_reset() -> None:
        part.f[scale_at : scale_at + nthr] = drive.scale[0]

    o = th.S_ARRAYS
    provided = {name: tuple(range(o + j * nthr, o + (j + 1) * nthr)) for j, name in enumerate(th.CHANNELS[:4])}
    provided["thrust_undelivered"] = tuple(range(o + 4 * nthr, o + 4 * nthr + d))
    if torque is not None:
        provided |= {"wheel_limited": (th.S_LIMITED,), "energy_j": (th.S_ENERGY,)}
    digest = hashlib.sha256(part.i.tobytes() + part.f.tobytes()).hexdigest()  # the same numbers: checked once
    if digest not in _CHECKED:
        _check_allocation(drive, part, at)
        _CHECKED.add(digest)
    return ThrusterPart(part, th.state_size(nthr, d), provided, after_reset)


def _requests(drive: ThrusterDrive, rng: np.random.Generator) -> list[np.ndarray]:
    """Seeded requests: random ones inside, at and well beyond the attainable set, pure axes
    (a pure force or moment: ties of equal cost), the vertices' own wrenches, zero."""
    d, f_max = drive.size, drive.thrusters.max_thrust_n
    reach = float(np.abs(drive.matrix).sum(axis=1).max() * f_max.max())
    out = [np.zeros(d)]
    for axis in range(d):
        for size in (0.05, 0.5, 3.0):
            for sign in (1.0, -1.0):
                out.append(sign * size * reach * np.eye(d)[axis])
    while len(out) < CHECKS:
        size = reach * float(rng.choice([0.02, 0.2, 1.0, 5.0]))
        if rng.random() < 0.25:  # an attainable wrench of on/off jets: a vertex itself
            out.append(drive.matrix @ (f_max * rng.integers(0, 2, size=f_max.size)))
        else:
            out.append(rng.normal(scale=size, size=d))
    return out


def _check_allocation(drive: ThrusterDrive, part: Part, at: int) -> None:
    """The compiled allocation gives the Python allocator's thrusts and shortfall and the
    known wrench of the same thrusts, bitwise, on seeded requests at seeded attitudes
    (``_requests``), or ``Refusal``: numpy built for another machine sums in another order."""
    rng = np.random.default_rng(20261222)
    d, nthr = drive.size, drive.thrusters.count
    obs_vector = np.zeros(at + 4)
    rot, thrust, undelivered, known = np.empty(d * d), np.empty(nthr), np.empty(d), np.empty(d)
    for j, request in enumerate(_requests(drive, rng)):
        if drive.thrusters.spatial:
            q = rng.normal(size=4) if j % 4 else np.array([1.0, 0.0, 0.0, 0.0])
            obs_vector[at : at + 4] = q / np.linalg.norm(q)
            obs = Observation(*(np.zeros((1, d)),) * 3, None, np.zeros((1, 3)), attitude=obs_vector[None, at : at + 4])
        else:
            obs_vector[at] = rng.uniform(-np.pi, np.pi) if j % 4 else 0.0
            position = np.zeros((1, 3))
            position[0, 2] = obs_vector[at]
            obs = Observation(position, np.zeros((1, 3)), np.zeros((1, 3)), None, np.zeros((1, 2)))
        command = request[None, :]
        to_world = bus_to_world(obs, drive.thrusters.spatial)
        expected = drive.allocate(command, obs, to_world)
        ta._to_world(obs_vector, part.i, rot)
        wrench = np.array(command[0])
        if not drive.moment:
            wrench[drive.moment_rows] = 0.0
        if not ta._allocate(wrench, rot, part.i, part.f, thrust, undelivered):
            continue  # the rounding case HiGHS solves, in Python
        average = rng.uniform(0.0, 1.0, size=nthr) * drive.thrusters.max_thrust_n
        ta._known(average, rot, part.i, part.f, known)
        same = (
            np.array_equal(rot.reshape(d, d), to_world[0])
            and np.array_equal(thrust, expected.thrust_n[0])
            and np.array_equal(undelivered, expected.undelivered[0])
            and np.array_equal(known, np.einsum("bij,bj->bi", to_world, average[None, :] @ drive.matrix.T)[0])
        )
        if not same:
            raise Refusal(
                "the compiled thruster allocation does not round as numpy does here (its BLAS or einsum "
                f"sums in another order): request {request.tolist()} differs"
            )
