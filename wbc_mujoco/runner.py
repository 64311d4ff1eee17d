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

# MuJoCo's warnings, by index. The bad-state ones end a run (on them MuJoCo resets the state
# or zeroes the control silently); the others are reported with the run, never dropped.
WARNING_NAMES: Final = tuple(
    sorted(
        (n for n in dir(mujoco.mjtWarning) if n.startswith("mjWARN_")), key=lambda n: int(getattr(mujoco.mjtWarning, n))
    )
)
_FATAL_WARNINGS: Final = np.array(
    [
        int(w)
        for w in (
            mujoco.mjtWarning.mjWARN_BADQPOS,
            mujoco.mjtWarning.mjWARN_BADQVEL,
            mujoco.mjtWarning.mjWARN_BADQACC,
            mujoco.mjtWarning.mjWARN_BADCTRL,
        )
    ]
)
WARNING_CHECK_PERIODS: Final = 50  # MuJoCo resets a bad state, so check well before it could recur
PROGRESS_UPDATES: Final = 100
# Energy balance: E(t) - E(0) - W(t), W the actuators' work, may not exceed this fraction
# of the run's energy scale (max of E and of the work done, in absolute value). RK4 keeps
# the balance to ~1e-9 on the paper's cases and Euler within ~1 %, so 5 % is never reached
# by a sound run, while a numerically unstable mode (RK4 beyond omega dt = 2.83) grows by
# orders of magnitude per step and crosses it within a few steps.
ENERGY_BALANCE_TOLERANCE: Final = 0.05
ENERGY_FLOOR_J: Final = 1e-6  # below this nothing is judged (a run starting at rest)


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
            divergence_quantity=self.divergence_quantity[i] if self.divergence_quantity else "",
            warnings=dict(self.warnings[i]) if self.warnings else {},
        )


def warning_counts(plant: Plant) -> np.ndarray:
    """(B, number of warning kinds): how often MuJoCo raised each warning in each sim."""
    batch = getattr(plant, "batch", None)
    if batch is not None:
        return np.array(batch.warning[:, :, 1])
    data = plant.data  # type: ignore[attr-defined]
    return np.array([[data.warning[i].number for i in range(len(WARNING_NAMES))]])


def _warnings_seen(counts: np.ndarray) -> list[dict[str, int]]:
    return [{WARNING_NAMES[j]: int(row[j]) for j in np.flatnonzero(row)} for row in counts]


class _EnergyBalance:
    """Energy E(t) against E(0) plus the actuators' work W(t) = sum u . dL over the periods.

    With the command held over a period the work along the discrete path is exact: the
    actuator force is constant and the transmission (gear 1 on a joint) is linear.
    """

    def __init__(self, plant: Plant, n_samples: int) -> None:
        self.energy = plant.bind("energy")
        self.length = plant.bind("actuator_length")
        self.lengths = np.full((n_samples, *self.length.shape), np.nan)
        self.e0 = self.energy.sum(axis=1).copy()
        self.scale = np.abs(self.e0)
        self.work = np.zeros(plant.nsim)
        self.work_abs = np.zeros(plant.nsim)
        self.done = 0  # samples whose work is already summed

    def record(self, k: int) -> None:
        self.lengths[k] = self.length

    def excess(self, k: int, command: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B,) energy created beyond the actuators' work by sample k, and the (B,) bound."""
        if k > self.done:
            dw = np.einsum("kbi,kbi->kb", command[self.done : k], np.diff(self.lengths[self.done : k + 1], axis=0))
            self.work += dw.sum(axis=0)
            self.work_abs += np.abs(dw).sum(axis=0)
            self.done = k
        e = self.energy.sum(axis=1)
        self.scale = np.maximum(np.maximum(self.scale, np.abs(e)), self.work_abs)
        return e - self.e0 - self.work, ENERGY_BALANCE_TOLERANCE * self.scale + ENERGY_FLOOR_J


def _divergence(obs: Observation, limit: float) -> tuple[np.ndarray, np.ndarray]:
    """(B,) non-finite flags and (B,) out-of-range flags."""
    values = np.concatenate([obs.position, obs.interface], axis=1)
    nonfinite = ~np.isfinite(values).all(axis=1)
    out_of_range = (np.abs(obs.position) > limit).any(axis=1)
    return nonfinite, out_of_range


def _diagnose(
    i: int,
    obs: Observation,
    limit: float,
    names: tuple[str, ...],
    nonfinite: bool,
    out_of_range: bool,
    fatal: np.ndarray | None,
    excess: tuple[np.ndarray, np.ndarray] | None,
) -> tuple[str, str]:
    """(quantity, reason) of sim i's divergence, in words."""
    if nonfinite:
        return "sensordata", "a sensor reading is not finite (NaN or inf)"
    if out_of_range:
        j = int(np.argmax(np.abs(obs.position[i])))
        name = names[j] if j < len(names) else f"coordinate {j}"
        return (
            f"bus {name}",
            f"bus {name} = {obs.position[i, j]:.4g} is beyond the divergence limit {limit:g} (m or rad)",
        )
    if fatal is not None and fatal[i].any():
        which = ", ".join(WARNING_NAMES[j] for j in _FATAL_WARNINGS[fatal[i]])
        return "mujoco", f"MuJoCo reported a bad state ({which})"
    assert excess is not None
    created, bound = excess[0][i], excess[1][i]
    return (
        "energy",
        f"energy grew {created:.4g} J beyond the actuators' work (bound {bound:.3g} J): the integration is unstable",
    )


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
    coordinate_names: tuple[str, ...] = ("x", "y", "theta"),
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
            e.g. a mocap coordinate for a kinematic actuator). The energy balance is
            checked only when the command is the actuators' force (no command_out) and
            the model computes its energy.
        coordinate_names: names of the bus coordinates, for divergence messages.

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
    quantities = [""] * nsim
    every = max(1, n_periods // PROGRESS_UPDATES)
    ctrl = plant.ctrl if command_out is None else command_out
    command = np.full((n_periods, *ctrl.shape), np.nan)
    energy_enabled = bool(plant.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY)
    balance = _EnergyBalance(plant, n_samples) if command_out is None and energy_enabled else None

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
        if balance is not None:
            balance.record(k)

        checked = k % WARNING_CHECK_PERIODS == 0 or k == n_periods
        # fast path: max |q| < limit is False for NaN too, and a sum is finite only if every
        # term is (an overflowing sum of finite terms just takes the exact path below)
        healthy = np.abs(obs.position).max() < divergence_limit and math.isfinite(obs.interface.sum())
        if not healthy or checked:
            nonfinite, out_of_range = _divergence(obs, divergence_limit)
            fatal = warning_counts(plant)[:, _FATAL_WARNINGS] > 0 if checked else None
            excess = balance.excess(k, command) if balance is not None and checked else None
            bad = nonfinite | out_of_range
            if fatal is not None:
                bad |= fatal.any(axis=1)
            if excess is not None:
                bad |= excess[0] > excess[1]
            for i in np.flatnonzero(bad & (diverged_index < 0)):
                diverged_index[i] = k
                quantities[i], reasons[i] = _diagnose(
                    i, obs, divergence_limit, coordinate_names, nonfinite[i], out_of_range[i], fatal, excess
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
        divergence_quantity=quantities,
        warnings=_warnings_seen(warning_counts(plant)),
    )
