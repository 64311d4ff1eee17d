"""The linearisation's perturbed periods stepped together in C (``mujoco.rollout``).

``linearise.LinearisedPlant`` differences one control period of MuJoCo's own step around
the equilibrium: 2 (2 nv + n_delay) perturbed states, each loaded, its held command set by
the actuator model, and stepped through the period. Stepping each in a Python loop costs
more than the physics; here Python only *prepares* each perturbed state (loads it, runs
the actuator model's drive to record the engine inputs it writes for every physics step:
``ctrl``, applied forces, mocap poses, the ``mjSTATE_USER`` part of the state) and then
``mujoco.rollout.rollout`` steps them all at once, open loop, in C threads, with
``mj_step`` itself (RK4 included: ``mjd_transitionFD`` refuses it). A period with a
computation delay whose ctrl changes within it (D = n T + d, d > 0) is rolled out in two
parts, the second part's inputs recorded at each state the first part reached, as the
session does.

The recorded inputs are exactly those of the Python path when the actuator model writes
each segment's inputs from the state at the start of the segment (every model here: the
ideal and limited motors, the kinematic ramp, the wheel, PWM and thrusters) and the model
has no constraint rows (``qacc_warmstart`` is not carried between the parts). Both are
checked: two periods (the nominal one and one with every coordinate and command moved) are
also stepped by the Python path, and a rollout that is not bitwise the same, or a model
with active constraints, is refused by name (``Refused``); the linearisation then falls
back to the Python path (``LinearisedPlant.path`` says which, ``path_note`` why).

The measurement map (H) is the same in both paths: the perturbed states are loaded and
their sensors computed one by one (``mj_forward``), and the kind's reader reads them all
in one batch.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Final

import mujoco
import mujoco.rollout
import numpy as np

from wbc_mujoco.errors import WbcError

if TYPE_CHECKING:
    from wbc_mujoco.analysis.linearise import LinearisedPlant

__all__ = ["INPUTS", "PHYSICS", "Refused", "Rollout", "threads"]

PHYSICS: Final = mujoco.mjtState.mjSTATE_FULLPHYSICS  # what a period starts from
INPUTS: Final = mujoco.mjtState.mjSTATE_USER  # what an actuator model may write: ctrl, forces, mocap
CHECK_STEP: Final = 1e3  # the checked moved period: every coordinate by this many FD steps


class Refused(WbcError):
    """The rollout cannot stand for the Python path here (the reason names what)."""


_pools: dict[int, mujoco.rollout.Rollout] = {}


def _pool(nthread: int) -> mujoco.rollout.Rollout:
    """This process's rollout thread pool of nthread threads (started once: a pool costs
    ~10 ms to start, a Fig. 9 rollout ~20 ms); one thread rolls out on the calling thread."""
    if nthread not in _pools:
        _pools[nthread] = mujoco.rollout.Rollout(nthread=0 if nthread <= 1 else nthread)
    return _pools[nthread]


def threads() -> int:
    """C threads for a rollout: the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


class Rollout:
    """The perturbed periods of one ``LinearisedPlant``, prepared in Python, stepped in C.

    Args:
        plant: the linearisation (its model, data, actuator model and delay split).
        nthread: C threads (default: ``threads()``).
    """

    def __init__(self, plant: LinearisedPlant, nthread: int | None = None) -> None:
        self.plant = plant
        m = plant.model
        self.nthread = threads() if nthread is None else nthread
        self._datas = [mujoco.MjData(m) for _ in range(self.nthread)]
        self.nstate = mujoco.mj_stateSize(m, PHYSICS)
        self.ninput = mujoco.mj_stateSize(m, INPUTS)
        time_size = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_TIME)
        self._qpos = slice(time_size, time_size + m.nq)
        self._qvel = slice(time_size + m.nq, time_size + m.nq + m.nv)

    def _get(self, spec: int, size: int) -> np.ndarray:
        out = np.empty(size)
        mujoco.mj_getState(self.plant.model, self.plant.data, out, spec)
        return out

    def _roll(self, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """(B, nstate) the states after rolling out (B, nstep, ninput) inputs from states."""
        m = self.plant.model
        state, _ = _pool(self.nthread).rollout(
            m,
            self._datas,
            states,
            controls,
            control_spec=INPUTS,
            initial_warmstart=np.zeros((len(states), m.nv)),
        )
        return state[:, -1, :]

    def _held(self, u: np.ndarray, steps: int) -> list[np.ndarray]:
        """The inputs a held command leaves (its drive run to its end), for each of steps."""
        self.plant._hold(u)
        return [self._get(INPUTS, self.ninput)] * steps

    def periods(self, xs: np.ndarray, us: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) one control period after each (x, u): (B, nq) and (B, nv), stepped
        as ``LinearisedPlant._step`` steps them.

        Args:
            xs: (B, n) tangent-space states (``LinearisedPlant.x0`` perturbed).
            us: (B, n_command) the commands of the period.
        """
        p = self.plant
        starts = np.empty((len(xs), self.nstate))
        inputs: list[list[np.ndarray]] = []
        for b, (x, u) in enumerate(zip(xs, us, strict=True)):
            p._load(x)
            starts[b] = self._get(PHYSICS, self.nstate)
            rows: list[np.ndarray] = []
            if p.lag == 0 and p.split == 0:
                p._hold(p._pipeline(x, 0))  # where the last period left the inputs
                for steps in p.actuator.drive(u[None, :], None, p.steps):  # type: ignore[arg-type]
                    rows.extend([self._get(INPUTS, self.ninput)] * steps)
            elif p.split:
                rows = self._held(p._pipeline(x, p.lag), p.split)
            else:
                rows = self._held(u if p.lag == 0 else p._pipeline(x, p.lag - 1), p.steps)
            inputs.append(rows)
        if p.split:  # the second part's inputs are set at the state the first part reached
            middle = self._roll(starts, np.array(inputs))
            inputs = []
            for b, (x, u) in enumerate(zip(xs, us, strict=True)):
                p._load(x)
                p._hold(p._pipeline(x, p.lag))  # the first part's inputs, then its end state
                mujoco.mj_setState(p.model, p.data, middle[b], PHYSICS)
                inputs.append(self._held(u if p.lag == 0 else p._pipeline(x, p.lag - 1), p.steps - p.split))
            starts = middle
        end = self._roll(starts, np.array(inputs))
        return end[:, self._qpos], end[:, self._qvel]

    def checked(self, xs: np.ndarray, us: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``periods(xs, us)``, refused (``Refused``) where the rollout would not be the
        Python path: the model has constraint rows at the equilibrium, or one of two check
        periods rolled out with them (the nominal one, and one with every coordinate and
        command moved: at rest nothing moves within the period, which would hide inputs
        that depend on the motion) differs bitwise from ``LinearisedPlant._step``'s."""
        p = self.plant
        p._load(p.x0)
        mujoco.mj_forward(p.model, p.data)
        if p.data.nefc:
            raise Refused(f"the model has {p.data.nefc} constraint rows at the equilibrium (warmstart not carried)")
        check_x = np.array([p.x0, p.x0 + CHECK_STEP * p.fd_step])
        check_u = np.array([p.u0, p.u0 + CHECK_STEP * p.fd_step])
        qpos, qvel = self.periods(np.concatenate([xs, check_x]), np.concatenate([us, check_u]))
        for b, (x, u) in enumerate(zip(check_x, check_u, strict=True), start=len(xs)):
            ref_qpos, ref_qvel = p._step(x, u)
            if not (np.array_equal(qpos[b], ref_qpos) and np.array_equal(qvel[b], ref_qvel)):
                name = type(p.actuator).__name__
                raise Refused(f"a rolled-out period differs from mj_step's (actuator model {name})")
        return qpos[: len(xs)], qvel[: len(xs)]
