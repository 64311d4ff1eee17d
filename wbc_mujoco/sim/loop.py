"""The closed loop, written once for one simulation or a batch: a session and a controller.

Each control period the controller gets the time and the observation the session reports,
and its command goes back into the session, which applies it through the actuator model,
advances the physics, senses and checks (``session.py``). The loop records every sample
with the ground-truth channels; ground truth goes to the record, never back into the loop.

Two engines run it. ``python`` (this API's default, and the reference) is the loop below.
``compiled`` runs the same session and controller in numba-compiled code that calls
MuJoCo's C API directly (``sim/compiled``), where every piece has a compiled form; where
one has none (or numba is not installed) it runs the Python loop and the record says why
(``LoopRecord.engine_note``, and ``engine_note`` in the trajectory's meta). The command
line's ``run``, ``sweep`` and ``compare`` ask for ``compiled`` unless told ``--engine python``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Reference
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["ENGINES", "PROGRESS_UPDATES", "LoopRecord", "Progress", "check_engine", "run_loop"]

Progress = Callable[[float], None]
PROGRESS_UPDATES: Final = 100
ENGINES: Final = ("python", "compiled")


def check_engine(engine: str, field: str = "engine") -> str:
    if engine not in ENGINES:
        raise ParameterError(field, engine, f"must be one of {', '.join(ENGINES)}")
    return engine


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
    divergence_quantity: list[str] | None = None
    warnings: list[dict[str, int]] | None = None  # per sim, MuJoCo warnings seen (name -> count)
    engine: str = "python"  # which loop ran it (ENGINES)
    engine_note: str = ""  # why the compiled loop was asked for and not used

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
            meta={**meta, "control_period_s": self.period_s, "engine": self.engine}
            | ({"engine_note": self.engine_note} if self.engine_note else {}),
            diverged_at_s=None if stop < 0 else float(self.time_s[stop]),
            divergence_reason=self.divergence_reason[i],
            divergence_quantity=self.divergence_quantity[i] if self.divergence_quantity else "",
            warnings=dict(self.warnings[i]) if self.warnings else {},
        )


def run_loop(
    session: Session, controller: Controller, progress: Progress | None = None, engine: str = "python"
) -> LoopRecord:
    """Run the closed loop over the session's horizon.

    Args:
        session: the plant side, in its initial state (reset here).
        controller: maps (t, observation) to a (B, n) command; reset here.
        progress: called with the completed fraction, about PROGRESS_UPDATES times.
        engine: ``python``, or ``compiled`` (falls back to python, saying why, where a
            piece of the loop has no compiled form).

    Returns:
        The record; it ends early when every simulation has diverged.
    """
    if check_engine(engine) == "compiled":
        from wbc_mujoco.sim.compiled import run_or_refuse

        outcome = run_or_refuse(session, controller, progress)
        if isinstance(outcome, LoopRecord):
            return outcome
        record = _python_loop(session, controller, progress)
        record.engine_note = outcome
        return record
    return _python_loop(session, controller, progress)


def _python_loop(session: Session, controller: Controller, progress: Progress | None) -> LoopRecord:
    controller.reset()
    obs = session.reset()
    n_periods, period_s = session.n_periods, session.period_s
    n_samples = n_periods + 1

    def alloc(sample: np.ndarray) -> np.ndarray:
        return np.full((n_samples, *np.shape(sample)), np.nan)

    position, applied, interface = alloc(obs.position), alloc(obs.applied), alloc(obs.interface)
    moment_bus = alloc(obs.interface_moment_bus) if obs.interface_moment_bus is not None else None
    channels = session.channels
    truth = {name: alloc(channel()) for name, channel in channels.items()}
    every = max(1, n_periods // PROGRESS_UPDATES)
    command: np.ndarray | None = None

    def record(k: int) -> None:
        position[k], applied[k], interface[k] = obs.position, obs.applied, obs.interface
        if moment_bus is not None:
            moment_bus[k] = obs.interface_moment_bus
        for name, channel in channels.items():
            truth[name][k] = channel()

    record(0)
    last = n_periods
    for k in range(n_periods):
        if session.all_diverged:
            last = k
            break
        u = controller(k * period_s, obs)
        if command is None:
            command = np.full((n_periods, *np.shape(u)), np.nan)
        command[k] = u
        obs = session.step(u)
        record(k + 1)
        if progress is not None and (k + 1) % every == 0:
            progress((k + 1) / n_periods)

    health = session.health
    assert health is not None
    n = last + 1
    return LoopRecord(
        time_s=np.arange(n) * period_s,
        position=position[:n],
        applied=applied[:n],
        interface=interface[:n],
        interface_moment_bus=None if moment_bus is None else moment_bus[:n],
        command=(command if command is not None else np.zeros((0, *obs.applied.shape)))[:last],
        truth={name: arr[:n] for name, arr in truth.items()},
        diverged_index=health.diverged_index,
        divergence_reason=health.reasons,
        period_s=period_s,
        divergence_quantity=health.quantities,
        warnings=session.warnings(),
    )
