"""The closed loop, written once for one simulation or a batch: sense -> control -> step.

Each control period the loop makes the sensors current (``Plant.sense``), turns
``sensordata`` into an observation, records it with any ground-truth channels, checks for
divergence, asks the controller for a command and advances the physics. The controller
sees only the observation; ground truth goes to the record, never back into the loop.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.controllers import Controller
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plant import Plant
from wbc_mujoco.references import Reference
from wbc_mujoco.sensors import Observation
from wbc_mujoco.trajectory import Trajectory

Channel = Callable[[], np.ndarray]
Progress = Callable[[float], None]

# MuJoCo's own instability warnings; on bad accelerations it resets the state silently.
_FATAL_WARNINGS: Final = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)
WARNING_CHECK_PERIODS: Final = 50  # MuJoCo resets a bad state, so check well before it could recur
PROGRESS_UPDATES: Final = 100


@dataclass
class LoopRecord:
    """Batch-first record of a run: every array is (samples, B, ...)."""

    time_s: np.ndarray
    position: np.ndarray
    applied: np.ndarray
    interface: np.ndarray
    interface_moment_bus: np.ndarray | None
    command: np.ndarray
    truth: dict[str, np.ndarray]
    diverged_index: np.ndarray  # (B,) sample index at which divergence was detected, -1 if never
    divergence_reason: list[str]
    period_s: float

    def sim(self, i: int, reference: Reference, meta: dict[str, Any]) -> Trajectory:
        """The trajectory of simulation i, cut before the sample where it diverged."""
        stop = int(self.diverged_index[i])
        n = len(self.time_s) if stop < 0 else stop
        time_s = self.time_s[:n]
        truth = {k: v[:n, i] for k, v in self.truth.items()}
        if self.interface_moment_bus is not None:
            truth["interface_moment_bus"] = self.interface_moment_bus[:n, i]
        return Trajectory(
            time_s=time_s,
            position=self.position[:n, i],
            applied=self.applied[:n, i],
            interface=self.interface[:n, i],
            command=self.command[: max(n - 1, 0), i],
            reference=reference.sample(time_s),
            truth=truth,
            meta={**meta, "control_period_s": self.period_s},
            diverged_at_s=None if stop < 0 else float(self.time_s[stop]),
            divergence_reason=self.divergence_reason[i],
        )


def _fatal_warnings(plant: Plant) -> np.ndarray:
    """(B,) True where MuJoCo flagged a bad state."""
    batch = getattr(plant, "batch", None)
    if batch is not None:
        counts = batch.warning
        return (counts[:, [int(w) for w in _FATAL_WARNINGS], 1] > 0).any(axis=1)
    data = plant.data  # type: ignore[attr-defined]
    return np.array([any(data.warning[w].number > 0 for w in _FATAL_WARNINGS)])


def _divergence(obs: Observation, limit: float) -> tuple[np.ndarray, np.ndarray]:
    """(B,) non-finite flags and (B,) out-of-range flags."""
    values = np.concatenate([obs.position, obs.interface], axis=1)
    nonfinite = ~np.isfinite(values).all(axis=1)
    out_of_range = (np.abs(obs.position) > limit).any(axis=1)
    return nonfinite, out_of_range


def run_loop(
    plant: Plant,
    read: Callable[[np.ndarray], Observation],
    controller: Controller,
    n_periods: int,
    period_steps: int,
    period_s: float,
    truth: dict[str, Channel] | None = None,
    divergence_limit: float = 1e3,
    progress: Progress | None = None,
    command_out: np.ndarray | None = None,
) -> LoopRecord:
    """Run the closed loop for n_periods control periods.

    Args:
        plant: the physics, already in its initial state.
        read: sensordata (B, nsensordata) -> Observation.
        controller: maps (t, observation) to a (B, nu) command; reset here.
        n_periods: control periods to run; N + 1 samples are recorded.
        period_steps: physics steps per control period.
        period_s: control period (period_steps * timestep).
        truth: ground-truth channels to record each period, name -> () -> (B, ...).
        divergence_limit: bound on |bus coordinate| (m, rad) beyond which a sim diverged.
        progress: called with the completed fraction, about PROGRESS_UPDATES times.
        command_out: a live (B, n) view the command is written to (default ``plant.ctrl``;
            e.g. a mocap coordinate for a kinematic actuator).

    Returns:
        The record; it ends early when every simulation has diverged.
    """
    if n_periods < 1:
        raise ParameterError("n_periods", n_periods, "must be at least one control period")
    truth = truth or {}
    controller.reset()
    nsim = plant.nsim
    plant.sense()
    obs = read(plant.sensordata)
    n_samples = n_periods + 1

    def alloc(sample: np.ndarray) -> np.ndarray:
        return np.full((n_samples, *np.shape(sample)), np.nan)

    position, applied, interface = alloc(obs.position), alloc(obs.applied), alloc(obs.interface)
    moment_bus = alloc(obs.interface_moment_bus) if obs.interface_moment_bus is not None else None
    truth_arrays = {name: alloc(channel()) for name, channel in truth.items()}
    diverged_index = np.full(nsim, -1)
    reasons = [""] * nsim
    every = max(1, n_periods // PROGRESS_UPDATES)
    ctrl = plant.ctrl if command_out is None else command_out
    command = np.full((n_periods, *ctrl.shape), np.nan)

    last = n_periods
    for k in range(n_samples):
        if k:
            plant.sense()
            obs = read(plant.sensordata)
        t = k * period_s
        position[k], applied[k], interface[k] = obs.position, obs.applied, obs.interface
        if moment_bus is not None:
            moment_bus[k] = obs.interface_moment_bus
        for name, channel in truth.items():
            truth_arrays[name][k] = channel()

        checked = k % WARNING_CHECK_PERIODS == 0 or k == n_periods
        # fast path: max |q| < limit is False for NaN too, and a sum is finite only if every
        # term is (an overflowing sum of finite terms just takes the exact path below)
        healthy = np.abs(obs.position).max() < divergence_limit and math.isfinite(obs.interface.sum())
        if not healthy or checked:
            nonfinite, out_of_range = _divergence(obs, divergence_limit)
            fatal = _fatal_warnings(plant) if checked else np.zeros_like(nonfinite)
            bad = (nonfinite | out_of_range | fatal) & (diverged_index < 0)
            for i in np.flatnonzero(bad):
                diverged_index[i] = k
                reasons[i] = (
                    "a sensor reading is not finite"
                    if nonfinite[i]
                    else f"a bus coordinate exceeded {divergence_limit:g} (m or rad)"
                    if out_of_range[i]
                    else "MuJoCo reported a bad position, velocity or acceleration"
                )
            if (diverged_index >= 0).all():
                last = k
                break
        if k == n_periods:
            break
        u = controller(t, obs)
        ctrl[:] = u
        command[k] = u
        plant.advance(period_steps)
        if progress is not None and (k + 1) % every == 0:
            progress((k + 1) / n_periods)

    n = last + 1
    return LoopRecord(
        time_s=np.arange(n) * period_s,
        position=position[:n],
        applied=applied[:n],
        interface=interface[:n],
        interface_moment_bus=None if moment_bus is None else moment_bus[:n],
        command=command[:last],
        truth={name: arr[:n] for name, arr in truth_arrays.items()},
        diverged_index=diverged_index,
        divergence_reason=reasons,
        period_s=period_s,
    )
