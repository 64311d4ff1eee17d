"""Stepping one MjData or a ``mujoco.batch.Batch`` behind one batch-first interface.

A plant offers live ``(B, ...)`` arrays and two calls, used in this order each control
period (plus ``reset()`` back to the model's initial state, and its warning counts):

``sense()``
    makes every position- and velocity-dependent field and sensor describe the current
    state. Acceleration-stage sensors (``actuatorfrc``) keep the value they had during the
    last substep, i.e. the force that was actually applied over it.
``advance(nstep)``
    applies ``ctrl`` and integrates nstep physics steps.

For one MjData the first substep reuses the stages ``sense()`` computed: it runs only the
actuation and acceleration stages (``mj_forwardSkip`` from the velocity stage) and then
the integrator, which is exactly what ``mj_step`` does internally, so current sensors cost
nothing extra and the trajectory is bitwise that of ``mj_step``. Those stages are reused
only while they still describe the state: not after another ``advance`` (an actuator model
that yields several times per period), and not after a mocap body was moved (a kinematic
actuator), since the mocap position enters the position stage; then ``advance`` is plain
``mj_step``.
"""

from __future__ import annotations

from typing import Protocol

import mujoco
import mujoco.batch
import numpy as np

__all__ = ["BatchPlant", "Plant", "SinglePlant"]

_STAGE_VEL = mujoco.mjtStage.mjSTAGE_VEL


class Plant(Protocol):
    """What the closed loop needs from the physics."""

    model: mujoco.MjModel
    nsim: int
    sensordata: np.ndarray
    ctrl: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray

    def reset(self) -> None: ...

    def sense(self) -> None: ...

    def advance(self, nstep: int) -> None: ...

    def bind(self, name: str) -> np.ndarray: ...

    def warning_counts(self) -> np.ndarray:
        """(B, number of warning kinds): how often MuJoCo raised each warning in each sim."""
        ...


def _integrate(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """The integrator half of mj_step, after the forward pass."""
    integrator = model.opt.integrator
    if integrator == mujoco.mjtIntegrator.mjINT_RK4:
        mujoco.mj_RungeKutta(model, data, 4)
    elif integrator == mujoco.mjtIntegrator.mjINT_EULER:
        mujoco.mj_Euler(model, data)
    else:  # implicit and implicitfast
        mujoco.mj_implicit(model, data)


class SinglePlant:
    """One MjData, seen as a batch of one."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData | None = None) -> None:
        self.model = model
        self.data = data if data is not None else mujoco.MjData(model)
        self.nsim = 1
        self.sensordata = self.data.sensordata[None, :]
        self.ctrl = self.data.ctrl[None, :]
        self.qpos = self.data.qpos[None, :]
        self.qvel = self.data.qvel[None, :]
        self.mocap_pos = self.data.mocap_pos[None, :]
        self._energy = self.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY
        self._stages_current = False  # sense() ran and nothing has moved since
        self._mocap_sensed = self.data.mocap_pos.copy()  # where the mocap bodies were when sensed

    def reset(self) -> None:
        """Back to the model's initial state (qpos0, at rest, t = 0, no warnings)."""
        mujoco.mj_resetData(self.model, self.data)
        self._stages_current = False

    def warning_counts(self) -> np.ndarray:
        return self.data.warning.number[None, :].astype(np.int64)  # a live view of the counts: no loop over them

    def sense(self) -> None:
        m, d = self.model, self.data
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_sensorPos(m, d)
        if self._energy:
            mujoco.mj_energyPos(m, d)
        mujoco.mj_fwdVelocity(m, d)
        mujoco.mj_sensorVel(m, d)
        if self._energy:
            mujoco.mj_energyVel(m, d)
        self._stages_current = True
        if self.model.nmocap:
            self._mocap_sensed[:] = d.mocap_pos

    def advance(self, nstep: int) -> None:
        m, d = self.model, self.data
        if self._stages_current and (not m.nmocap or np.array_equal(self._mocap_sensed, d.mocap_pos)):
            mujoco.mj_forwardSkip(m, d, _STAGE_VEL, 0)
            _integrate(m, d)
            nstep -= 1
        for _ in range(nstep):
            mujoco.mj_step(m, d)
        self._stages_current = False

    def bind(self, name: str) -> np.ndarray:
        """A live (1, ...) view of an MjData field."""
        return getattr(self.data, name)[None, ...]


class BatchPlant:
    """Many simulations of one model on C threads (``mujoco.batch.Batch``)."""

    def __init__(self, model: mujoco.MjModel, nsim: int, nthread: int = 0) -> None:
        self.model = model
        self.batch = mujoco.batch.Batch(model, nsim, nthread, persistent=True)
        self.nsim = nsim
        self.sensordata = self.batch.bind("sensordata")
        self.ctrl = self.batch.bind("ctrl")
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.mocap_pos = self.batch.bind("mocap_pos")
        self._sensed = False

    def reset(self) -> None:
        """Every simulation back to the model's initial state."""
        self.batch.reset(stage=mujoco.mjtStage.mjSTAGE_NONE)
        self._sensed = False

    def warning_counts(self) -> np.ndarray:
        return np.array(self.batch.warning[:, :, 1])

    def sense(self) -> None:
        if not self._sensed:  # before the first step nothing has been computed yet
            self.batch.forward()
            self._sensed = True

    def advance(self, nstep: int) -> None:
        self.batch.step(nstep=nstep, stage=_STAGE_VEL)

    def bind(self, name: str) -> np.ndarray:
        return self.batch.bind(name)
