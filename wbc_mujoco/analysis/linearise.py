"""The plant linearised over one control period, by central differences of MuJoCo's own step.

The state is (dq, qvel, held command): dq is a displacement in the tangent space of the
configuration (``mj_integratePos`` from the equilibrium, ``mj_differentiatePos`` back), so
free and ball joints (quaternions) linearise like slides and hinges. For slide and hinge
joints dq is exactly qpos - qpos_eq. The step is differenced with the scenario's
integrator (RK4 included: we difference ``mj_step`` itself rather than use
``mjd_transitionFD``, which refuses RK4), and the measurement map is differenced through
the kind's own reader, so the analysis sees exactly what the controller sees. The held
command is what the actuator model writes: a motor force, or a kinematic position.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Final

import mujoco
import numpy as np

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.oracle import oracle_layout, oracle_reader
from wbc_mujoco.sim.plant import SinglePlant

__all__ = ["FD_STEP", "LinearisedPlant"]

FD_STEP: Final = 1e-6  # central differences: truncation ~1e-12, round-off ~1e-10 (relative)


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
        oracle: also measure the full state (qpos, qvel), as an ORACLE controller reads it
            (``sim/oracle.py``): the layout gets nq + nv ground-truth entries.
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
        oracle: bool = False,
    ) -> None:
        from wbc_mujoco.actuators.motors import IdealMotors

        self.plant = SinglePlant(model)
        self.data = self.plant.data
        self.model, self.read, self.layout = model, read, layout
        if oracle:
            self.read = oracle_reader(read, self.plant)
            self.layout = oracle_layout(layout, model.nq, model.nv)
        self.actuator = actuator if actuator is not None else IdealMotors()
        self.actuator.bind(self.plant)
        self.steps = period_steps
        self.nv, self.nu = model.nv, command_eq.size
        self.qpos_eq = np.asarray(qpos_eq, dtype=float).copy()
        self.u0 = np.asarray(command_eq, dtype=float)
        self.x0 = np.concatenate([np.zeros(self.nv), np.zeros(self.nv), self.u0])  # tangent-space state

    def _qpos(self, dq: np.ndarray) -> np.ndarray:
        qpos = self.qpos_eq.copy()
        mujoco.mj_integratePos(self.model, qpos, dq, 1.0)
        return qpos

    def _load(self, x: np.ndarray) -> None:
        d, nv = self.data, self.nv
        mujoco.mj_resetData(self.model, d)
        d.qpos[:] = self._qpos(x[:nv])
        d.qvel[:] = x[nv : 2 * nv]

    def _hold(self, u: np.ndarray) -> int:
        """Write the held command's inputs; the physics steps it is held for (one segment)."""
        segments = list(self.actuator.drive(u[None, :], None, self.steps))  # type: ignore[arg-type]
        return sum(segments)

    def _step(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) one control period after state x with command u held."""
        self._load(x)
        for _ in range(self._hold(u)):
            mujoco.mj_step(self.model, self.data)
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
        self._hold(x[2 * self.nv :])
        mujoco.mj_forward(self.model, self.data)
        return self.read(self.data.sensordata[None, :])

    def measure(self, x: np.ndarray) -> np.ndarray:
        """The measurement vector y = H x (the layout's flattening of the observation)."""
        return self.layout.vector(self.measure_observation(x))[0]

    def jacobians(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phi, Gamma, H of x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k (x in tangent space).

        The held command is replaced by each new command: its rows of Phi are zero and of
        Gamma the identity (differenced like the rest), and it enters only through H.
        """
        x0, u0 = self.x0, self.u0
        n, nq = x0.size, 2 * self.nv
        phi = np.zeros((n, n))
        h = np.empty((self.layout.size, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = FD_STEP
            phi[:nq, j] = self._difference(self._step(x0 + e, u0), self._step(x0 - e, u0)) / (2 * FD_STEP)
            h[:, j] = (self.measure(x0 + e) - self.measure(x0 - e)) / (2 * FD_STEP)
        gamma = np.zeros((n, self.nu))
        for j in range(self.nu):
            e = np.zeros(self.nu)
            e[j] = FD_STEP
            gamma[:nq, j] = self._difference(self._step(x0, u0 + e), self._step(x0, u0 - e)) / (2 * FD_STEP)
            gamma[nq:, j] = ((u0 + e) - (u0 - e)) / (2 * FD_STEP)
        return phi, gamma, h
