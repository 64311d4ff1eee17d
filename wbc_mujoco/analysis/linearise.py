"""The plant linearised over one control period, by central differences of MuJoCo's own step.

The state is (dq, qvel, held command): dq is a displacement in the tangent space of the
configuration (``mj_integratePos`` from the equilibrium, ``mj_differentiatePos`` back), so
free and ball joints (quaternions) linearise like slides and hinges. For slide and hinge
joints dq is exactly qpos - qpos_eq. The step is differenced with the scenario's
integrator (RK4 included: we difference ``mj_step`` itself rather than use
``mjd_transitionFD``, which refuses RK4), and the measurement map is differenced through
the kind's own reader, so the analysis sees exactly what the controller sees. The held
command is what the actuator model writes: a motor force, or a kinematic position.

A period is stepped the way the session steps it: the actuator model starts from the held
command of the state (the last period's command: a motor's ``ctrl``, or where a kinematic
actuator was left) and writes the engine's inputs for each segment it yields, each
segment stepped with ``mj_step`` (which recomputes every stage, as the session's plant does
after an input moved). A model whose motion within the period depends on where it starts
(the kinematic ramp) therefore gives the held command a column in Phi.

A computation delay D = n T + d steps (``sim/session.py``) adds its delay states: the
state holds the n + 1 last commands P = (u_(k-1), ..., u_(k-n-1)); over period k the ctrl
is P_n for the first d steps and u_(k-n) (P_(n-1), or the new command when n = 0) for the
rest; the applied-force sensors read the last substep's, P_n at the next sample; and P
shifts by one each period. With D = 0 this is the held command of above, unchanged.

The perturbed periods are stepped together in C (``rollout_fd.py``: ``mujoco.rollout``, the
same ``mj_step`` on the same states and inputs, checked bitwise on the nominal period) or,
where that is refused or ``path="python"`` is asked for, one by one in Python (the
reference); ``path`` says which ran and ``path_note`` why Python did. The measurement map
is differenced from the sensors of every perturbed state read by the kind's reader in one batch.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Final

import mujoco
import numpy as np

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.oracle import oracle_layout, oracle_reader
from wbc_mujoco.sim.plant import SinglePlant

__all__ = ["FD_STEP", "PATHS", "LinearisedPlant"]

FD_STEP: Final = 1e-6  # central differences: truncation ~1e-12, round-off ~1e-10 (relative)
PATHS: Final = ("auto", "rollout", "python")  # auto: the rollout where it is not refused


class LinearisedPlant:
    """Central differences of one control period and of the measurement map.

    Args:
        model: the plant, already configured (step size, integrator).
        read: sensordata (B, n) -> Observation, the controller's view.
        layout: how observations flatten into measurement vectors.
        qpos_eq: the equilibrium configuration.
        command_eq: the held command at equilibrium (n_command,).
        period_steps: physics steps per control period.
        actuator: the actuator model that turns a held command into the engine's inputs.
        delay_steps: computation delay between sensing and actuation, in physics steps.
        fd_step: the central-difference step (tangent-space units: m, rad, m/s, ...).
        oracle: also measure the full state (qpos, qvel), as an ORACLE controller reads it
            (``sim/oracle.py``): the layout gets nq + nv ground-truth entries.
        path: how the perturbed periods are stepped (``PATHS``; module docstring).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        read: Callable[[np.ndarray], Observation],
        layout: Layout,
        qpos_eq: np.ndarray,
        command_eq: np.ndarray,
        period_steps: int = 1,
        actuator: ActuatorModel | None = None,
        delay_steps: int = 0,
        fd_step: float = FD_STEP,
        oracle: bool = False,
        path: str = "auto",
    ) -> None:
        from wbc_mujoco.actuators.motors import IdealMotors

        if path not in PATHS:
            raise ParameterError("path", path, f"must be one of {', '.join(PATHS)}")
        self.plant = SinglePlant(model)
        self.data = self.plant.data
        self.model, self.read, self.layout = model, read, layout
        self._read_batch = read
        self.oracle = oracle
        if oracle:
            self.read = oracle_reader(read, self.plant)
            self.layout = oracle_layout(layout, model.nq, model.nv)
        self.actuator = actuator if actuator is not None else IdealMotors()
        self.actuator.bind(self.plant)
        self.steps = period_steps
        self.fd_step = fd_step
        self.nv, self.nu = model.nv, command_eq.size
        self.qpos_eq = np.asarray(qpos_eq, dtype=float).copy()
        self.u0 = np.asarray(command_eq, dtype=float)
        self.lag, self.split = divmod(int(delay_steps), period_steps)  # n whole periods, d steps
        pipeline = np.tile(self.u0, self.lag + 1)  # P_0 .. P_n, each the held command
        self.x0 = np.concatenate([np.zeros(self.nv), np.zeros(self.nv), pipeline])  # tangent-space state
        self.asked = path
        self.path: str = "python"  # which path stepped the periods (set by jacobians)
        self.path_note: str | None = None  # why the Python path ran where the rollout was not asked off

    def _qpos(self, dq: np.ndarray) -> np.ndarray:
        qpos = self.qpos_eq.copy()
        mujoco.mj_integratePos(self.model, qpos, dq, 1.0)
        return qpos

    def _load(self, x: np.ndarray) -> None:
        d, nv = self.data, self.nv
        mujoco.mj_resetData(self.model, d)
        d.qpos[:] = self._qpos(x[:nv])
        d.qvel[:] = x[nv : 2 * nv]

    def _hold(self, u: np.ndarray) -> None:
        """Leave the engine's inputs as a period that commanded u leaves them (the actuator
        model's drive run to its end without stepping)."""
        for _ in self.actuator.drive(u[None, :], None, self.steps):  # type: ignore[arg-type]
            pass

    def _pipeline(self, x: np.ndarray, i: int) -> np.ndarray:
        """P_i of state x: the command of i + 1 periods ago."""
        start = 2 * self.nv + i * self.nu
        return x[start : start + self.nu]

    def _run(self, u: np.ndarray, steps: int) -> None:
        self._hold(u)
        for _ in range(steps):
            mujoco.mj_step(self.model, self.data)

    def _step(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) one control period after state x with command u (module docstring)."""
        self._load(x)
        if self.lag == 0 and self.split == 0:
            self._hold(self._pipeline(x, 0))  # where the last period left the inputs
            for steps in self.actuator.drive(u[None, :], None, self.steps):  # type: ignore[arg-type]
                for _ in range(steps):
                    mujoco.mj_step(self.model, self.data)
        else:
            if self.split:
                self._run(self._pipeline(x, self.lag), self.split)
            self._run(u if self.lag == 0 else self._pipeline(x, self.lag - 1), self.steps - self.split)
        return self.data.qpos.copy(), self.data.qvel.copy()

    def _difference(self, plus: tuple[np.ndarray, np.ndarray], minus: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
        """(x+ - x-) in the tangent space: dq from mj_differentiatePos, then qvel."""
        dq = np.empty(self.nv)
        mujoco.mj_differentiatePos(self.model, dq, 1.0, minus[0], plus[0])
        return np.concatenate([dq, plus[1] - minus[1]])

    def measure_observation(self, x: np.ndarray | None = None) -> Observation:
        """What the sensors report at state x (default: the equilibrium)."""
        x = self.x0 if x is None else x
        self._load(x)
        self._hold(self._pipeline(x, self.lag))  # the command of the last substep before this sample
        mujoco.mj_forward(self.model, self.data)
        return self.read(self.data.sensordata[None, :])

    def measure(self, x: np.ndarray) -> np.ndarray:
        """The measurement vector y = H x (the layout's flattening of the observation)."""
        return self.layout.vector(self.measure_observation(x))[0]

    def measure_many(self, xs: np.ndarray) -> np.ndarray:
        """(B, layout.size) the measurement vectors of (B, n) states, read in one batch."""
        m, d = self.model, self.data
        sensors = np.empty((len(xs), m.nsensordata))
        state = _State(np.empty((len(xs), m.nq)), np.empty((len(xs), m.nv)))
        for b, x in enumerate(xs):
            self._load(x)
            self._hold(self._pipeline(x, self.lag))  # the command of the last substep before this sample
            mujoco.mj_forward(m, d)
            sensors[b], state.qpos[b], state.qvel[b] = d.sensordata, d.qpos, d.qvel
        read = oracle_reader(self._read_batch, state) if self.oracle else self._read_batch
        return self.layout.vector(read(sensors))

    def _periods(self, xs: np.ndarray, us: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, nq) qpos and (B, nv) qvel one period after (B, n) states with (B, n_command)
        commands: rolled out in C, or one by one in Python (module docstring)."""
        from wbc_mujoco.analysis.rollout_fd import Refused, Rollout

        if self.asked != "python":
            try:
                out = Rollout(self).checked(xs, us)
            except Refused as why:
                if self.asked == "rollout":
                    raise
                self.path_note = str(why)
            else:
                self.path, self.path_note = "rollout", None
                return out
        self.path = "python"
        ends = [self._step(x, u) for x, u in zip(xs, us, strict=True)]
        return np.array([e[0] for e in ends]), np.array([e[1] for e in ends])

    def jacobians(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phi, Gamma, H of x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k (x in tangent space).

        The held command is replaced by each new command: its rows of Phi are zero and of
        Gamma the identity (differenced like the rest), and it enters only through H.
        """
        x0, u0, h_step = self.x0, self.u0, self.fd_step
        n, nq = x0.size, 2 * self.nv
        acting = list(range(nq))  # the columns that move the physics over one period
        for i in (self.lag, self.lag - 1):
            if i >= 0 and (i == self.lag - 1 or self.split or self.lag == 0):
                acting += [c for c in range(nq + i * self.nu, nq + (i + 1) * self.nu) if c not in acting]
        acting.sort()
        eye = np.eye(n) * h_step
        # the perturbed periods: +-e_j for each acting column, then +-e_j of the command (no lag)
        xs = [x0 + eye[j] for j in acting] + [x0 - eye[j] for j in acting]
        us = [u0] * len(xs)
        if self.lag == 0:
            du = np.eye(self.nu) * h_step
            xs += [x0] * (2 * self.nu)
            us += [u0 + du[j] for j in range(self.nu)] + [u0 - du[j] for j in range(self.nu)]
        qpos, qvel = self._periods(np.array(xs), np.array(us))
        na = len(acting)

        def central(a: int, b: int) -> np.ndarray:
            return self._difference((qpos[a], qvel[a]), (qpos[b], qvel[b])) / (2 * h_step)

        phi = np.zeros((n, n))
        for c, j in enumerate(acting):
            phi[:nq, j] = central(c, na + c)
        ys = self.measure_many(np.concatenate([x0 + eye, x0 - eye]))
        h = ((ys[:n] - ys[n:]) / (2 * h_step)).T
        for i in range(1, self.lag + 1):  # P_i <- P_(i-1)
            rows, cols = nq + i * self.nu, nq + (i - 1) * self.nu
            phi[rows : rows + self.nu, cols : cols + self.nu] = np.eye(self.nu)
        gamma = np.zeros((n, self.nu))
        for j in range(self.nu):
            if self.lag == 0:
                gamma[:nq, j] = central(2 * na + j, 2 * na + self.nu + j)
            gamma[nq + j, j] = ((u0[j] + h_step) - (u0[j] - h_step)) / (2 * h_step)  # P_0 <- u
        return phi, gamma, h


class _State:
    """Stacked (B, nq) qpos and (B, nv) qvel, read as an ORACLE reader reads a plant."""

    def __init__(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        self.qpos, self.qvel = qpos, qvel
