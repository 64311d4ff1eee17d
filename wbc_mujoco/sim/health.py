"""The health of a run: divergence detection and the energy balance, checked as it goes.

Every control period: a non-finite sensor reading, or a bus coordinate beyond the
divergence limit. Every ``WARNING_CHECK_PERIODS`` periods (and at the last sample):
MuJoCo's bad-state warnings, on which it silently resets the state or zeroes the control,
and the energy balance E(t) - E(0) - W(t) <= 5 % of the run's energy scale, W the
actuators' work. A simulation that fails is marked with the sample, the quantity and the
reason; the others of a batch go on.
"""

from __future__ import annotations

import math
from typing import Final

import mujoco
import numpy as np

from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.plant import Plant

__all__ = [
    "ENERGY_BALANCE_TOLERANCE",
    "ENERGY_FLOOR_J",
    "WARNING_CHECK_PERIODS",
    "WARNING_NAMES",
    "EnergyBalance",
    "HealthMonitor",
    "warnings_seen",
]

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
# Energy balance: E(t) - E(0) - W(t), W the actuators' work, may not exceed this fraction
# of the run's energy scale (max of E and of the work done, in absolute value). RK4 keeps
# the balance to ~1e-9 on the paper's cases and Euler within ~1 %, so 5 % is never reached
# by a sound run, while a numerically unstable mode (RK4 beyond omega dt = 2.83) grows by
# orders of magnitude per step and crosses it within a few steps.
ENERGY_BALANCE_TOLERANCE: Final = 0.05
ENERGY_FLOOR_J: Final = 1e-6  # below this nothing is judged (a run starting at rest)


def warnings_seen(counts: np.ndarray) -> list[dict[str, int]]:
    return [{WARNING_NAMES[j]: int(row[j]) for j in np.flatnonzero(row)} for row in counts]


class EnergyBalance:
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
            lengths = self.lengths[self.done : k + 1]
            dw = np.einsum("kbi,kbi->kb", command[self.done : k], lengths[1:] - lengths[:-1])  # np.diff's own operation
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


class HealthMonitor:
    """Checks each sample of a run (see the module docstring) and keeps what it found.

    Args:
        plant: the physics (its warnings, energy and actuator lengths are read live).
        n_periods: control periods in the run (N + 1 samples).
        divergence_limit: bound on |bus coordinate| (m, rad).
        coordinate_names: names of the bus coordinates, for the messages.
        energy: check the energy balance (the command is a motor force held over each
            period, and the model computes its energy).
    """

    def __init__(
        self, plant: Plant, n_periods: int, divergence_limit: float, coordinate_names: tuple[str, ...], energy: bool
    ) -> None:
        self.plant = plant
        self.n_periods = n_periods
        self.limit = divergence_limit
        self.names = coordinate_names
        nsim = plant.nsim
        self.diverged_index = np.full(nsim, -1)
        self._clear = np.zeros(nsim, dtype=bool)
        self.reasons = [""] * nsim
        self.quantities = [""] * nsim
        self.balance = EnergyBalance(plant, n_periods + 1) if energy else None
        self.held = np.full((n_periods, *plant.ctrl.shape), np.nan) if energy else None

    @property
    def all_diverged(self) -> bool:
        return bool((self.diverged_index >= 0).all())

    def hold(self, k: int, ctrl: np.ndarray) -> None:
        """The ctrl held over period k (for the actuators' work)."""
        if self.held is not None:
            self.held[k] = ctrl

    def check(self, k: int, obs: Observation) -> None:
        """Check sample k (taken after the plant was sensed at t_k)."""
        if self.balance is not None:
            self.balance.record(k)
        checked = k % WARNING_CHECK_PERIODS == 0 or k == self.n_periods
        # fast path: max |q| < limit is False for NaN too, and a sum is finite only if every
        # term is (an overflowing sum of finite terms just takes the exact path below)
        healthy = np.abs(obs.position).max() < self.limit and math.isfinite(obs.interface.sum())
        if healthy and not checked:
            return
        # healthy: no reading is non-finite or out of range in any simulation (the fast
        # path's test is over all of them), only the warnings and the energy can say more
        nonfinite, out_of_range = (self._clear, self._clear) if healthy else _divergence(obs, self.limit)
        fatal = self.plant.warning_counts()[:, _FATAL_WARNINGS] > 0 if checked else None
        excess = self.balance.excess(k, self.held) if self.balance is not None and checked else None
        bad = nonfinite | out_of_range
        if fatal is not None:
            bad |= fatal.any(axis=1)
        if excess is not None:
            bad |= excess[0] > excess[1]
        if not bad.any():
            return
        for i in np.flatnonzero(bad & (self.diverged_index < 0)):
            self.diverged_index[i] = k
            self.quantities[i], self.reasons[i] = _diagnose(
                i, obs, self.limit, self.names, nonfinite[i], out_of_range[i], fatal, excess
            )
