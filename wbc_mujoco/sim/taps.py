"""Taps: wrappers that keep what a controller computed, for the record, without changing it."""

from __future__ import annotations

import dataclasses

import numpy as np

from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["WaveTap", "tapped"]


class WaveTap:
    """Runs a wave-based controller and keeps the waves it computed each control period.

    The controller stays pure: it only exposes its own last waves (``wave_parts()``: a, b,
    c, each (B, n), fresh arrays); this wrapper keeps them after each call, as the loop
    records the command, and stacks them once at the end.
    """

    def __init__(self, controller: Controller) -> None:
        self.controller = controller
        self.rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.stacked: np.ndarray | None = None  # (N, B, 3, n), from a loop that computed them all at once

    @staticmethod
    def wraps(controller: Controller) -> bool:
        return callable(getattr(controller, "wave_parts", None))

    def reset(self) -> None:
        self.controller.reset()
        self.rows = []
        self.stacked = None

    def keep(self, waves: np.ndarray) -> None:
        """The (N, B, 3, n) waves of a whole run at once (the compiled loop computes them)."""
        self.stacked = waves

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        u = self.controller(t, obs)
        self.rows.append(self.controller.wave_parts())  # type: ignore[attr-defined]
        return u

    def attach(self, traj: Trajectory, i: int = 0) -> Trajectory:
        """traj (simulation i of the batch) with its waves, (N, 3, n): one row per command."""
        if self.stacked is not None:
            if not len(self.stacked):
                return traj
            return dataclasses.replace(traj, waves=self.stacked[: len(traj.command), i].copy())
        if not self.rows:
            return traj
        rows = self.rows[: len(traj.command)]
        return dataclasses.replace(traj, waves=np.array([[a[i], b[i], c[i]] for a, b, c in rows]))


def tapped(controller: Controller) -> tuple[Controller, WaveTap | None]:
    """(what the loop should call, the tap if the controller exposes waves)."""
    if WaveTap.wraps(controller):
        tap = WaveTap(controller)
        return tap, tap
    return controller, None
