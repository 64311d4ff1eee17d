"""What the dm_env and Gymnasium environments share: a scenario's session, one control
period per action, the command bounds and the reward.

The session is the one ``wbc-mujoco run`` steps (``sim/run.make_session``; for several
variants ``sim/batch.batch_session``): the same plant, sensor model, reader, actuator model
and health checks. The agent takes the place of the scenario's controller and sees what it
would see, the bus's sensors (``sensing/channels.py``); ground truth is used only for the
reward.

Reward ``tracking_and_vibration`` (the default), per control period T, after the step to
t_k+1:

    r_k = -T (w_track |q0(t_k+1) - r(t_k+1)|^2 + w_vib V(t_k+1))

q0 the sensed bus coordinates, r the reference, V the elastic energy stored in the springs
(J: MuJoCo's potential energy, no gravity in these models), w_track in 1/(m^2 s) (1/(rad^2 s)
for an angle, the same number) and w_vib in 1/(J s); so the return is a right Riemann sum of
-integral (w_track |e|^2 + w_vib V) dt, nearly independent of the control period. Reward
``tracking`` is the same with w_vib = 0. The step at which a simulation diverges gives
``-divergence_penalty`` instead, and ends its episode (terminated); the horizon truncates it.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.checks import check_choice, check_non_negative, check_positive
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.envs.actions import batch_of, check_seed
from wbc_mujoco.errors import ParameterError, Problems, UsageError
from wbc_mujoco.sensing.channels import Channel, ChannelLayout, command_channel, observation_layout
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import make_session

__all__ = ["DEFAULT_COMMAND_LIMITS", "REWARDS", "RewardSpec", "Stepper", "load"]

REWARDS: Final = ("tracking_and_vibration", "tracking")
# The paper's motors are unbounded; an agent needs bounds, so where the model sets no
# ctrlrange these are the bounds, by the command's unit (the Fig. 9 WBC peaks at 66 N).
DEFAULT_COMMAND_LIMITS: Final = {"N": 1000.0, "N m": 100.0, "m": 10.0, "rad": math.pi}


def load(scenario: str | Path | Scenario, horizon_s: float | None = None) -> Scenario:
    """A scenario (a file or a loaded one), with its horizon replaced if asked (checked)."""
    if not isinstance(scenario, (Scenario, str, os.PathLike)):
        raise ParameterError("scenario", scenario, "must be a scenario file's path or a loaded Scenario")
    loaded = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    if horizon_s is None:
        return loaded
    check_horizon(horizon_s, loaded.simulation, loaded.reference)
    return dataclasses.replace(loaded, horizon_s=float(horizon_s))


@dataclass(frozen=True)
class RewardSpec:
    """The reward (see the module docstring).

    Attributes:
        name: ``tracking_and_vibration`` or ``tracking``.
        tracking_weight: w_track, 1/(m^2 s) (1/(rad^2 s) for angles).
        vibration_weight: w_vib, 1/(J s).
        divergence_penalty: the reward of the step at which the run diverges (>= 0, negated).
    """

    name: str = "tracking_and_vibration"
    tracking_weight: float = 1.0
    vibration_weight: float = 1.0
    divergence_penalty: float = 100.0

    def __post_init__(self) -> None:
        problems = Problems()
        problems.check(check_choice, "reward", self.name, REWARDS)
        problems.check(check_non_negative, "tracking_weight", self.tracking_weight)
        problems.check(check_non_negative, "vibration_weight", self.vibration_weight)
        problems.check(check_non_negative, "divergence_penalty", self.divergence_penalty)
        problems.raise_if_any()


def _limits(channel: Channel, limit: Sequence[float] | float | None) -> np.ndarray:
    if limit is None:
        return np.array([DEFAULT_COMMAND_LIMITS[u] for u in channel.units])
    try:
        array = np.asarray(limit, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError("command_limit", limit, "must be a number > 0 or one per axis") from None
    values = np.broadcast_to(array, (channel.size,)) if array.ndim == 0 else array.reshape(-1)
    if len(values) != channel.size:
        raise ParameterError("command_limit", list(values), f"needs one value per axis ({channel.size})")
    problems = Problems()
    for i, v in enumerate(values):
        problems.check(check_positive, f"command_limit[{i}]", float(v))
    problems.raise_if_any()
    return np.array(values, dtype=float)


class Stepper:
    """One scenario's session (B = 1) or its variants' (B > 1), driven one period at a time.

    Args:
        scenarios: one scenario, or variants of one structure (``sim/batch.batch_key``).
        reward: the reward.
        command_limit: |command| bound per axis where the model sets no ctrlrange.
        nthread: C threads of a batch.
    """

    def __init__(
        self,
        scenarios: Sequence[Scenario],
        reward: RewardSpec | None = None,
        command_limit: Sequence[float] | float | None = None,
        nthread: int = 1,
    ) -> None:
        if not scenarios:
            raise ParameterError("scenarios", [], "needs at least one scenario")
        base = scenarios[0]
        self.scenario = base
        self.reward_spec = reward or RewardSpec()
        kind = base.plant_kind
        if len(scenarios) == 1:
            model = kind.compile(base.plant, base.simulation)
            plant: Any = SinglePlant(model)
            self.session = make_session(kind, base.plant, model, plant, base.horizon_s, base.simulation)
        else:
            from wbc_mujoco.sim.batch import batch_session

            self.session, _ = batch_session(scenarios, nthread)
            model, plant = self.session.plant.model, self.session.plant
        self.nsim = plant.nsim
        self.reference = base.reference
        self.axes = kind.axes
        self.period_s = self.session.period_s
        self.n_periods = self.session.n_periods
        self.command = kind.command_channel(base.plant)
        self.high = _limits(self.command, command_limit)
        self.low = -self.high
        if model.nu == self.command.size and self.command == command_channel(self.axes):  # forces: the motors' range
            limited = model.actuator_ctrllimited.astype(bool)
            self.low = np.where(limited, model.actuator_ctrlrange[:, 0], self.low)
            self.high = np.where(limited, model.actuator_ctrlrange[:, 1], self.high)
        self._energy = plant.bind("energy")  # (B, 2): potential, kinetic
        self.obs = self.session.reset()
        self.layout: ChannelLayout = observation_layout(self.axes, self.obs)
        self.terminated = np.zeros(self.nsim, dtype=bool)

    @property
    def time_s(self) -> float:
        return self.session.time_s

    @property
    def truncated(self) -> bool:
        """The horizon is reached."""
        return self.session.k >= self.n_periods

    def reset(self, seed: int | Sequence[int] | None = None) -> Observation:
        self.obs = self.session.reset(check_seed(seed, self.nsim))
        self.terminated = np.zeros(self.nsim, dtype=bool)
        return self.obs

    def clip(self, command: np.ndarray) -> np.ndarray:
        """(B, n) the command within the bounds (finite; NaN is refused)."""
        command = batch_of(command, self.nsim, self.command.size, "command")
        return np.clip(command, self.low, self.high)

    def step(self, command: np.ndarray) -> tuple[Observation, np.ndarray]:
        """One control period; the next observation and the (B,) rewards.

        Simulations that diverged earlier keep stepping beside the others with a zero
        command (a batch moves in lockstep); their rewards are 0.
        """
        if self.truncated:
            raise UsageError("the episode is over (horizon reached); call reset()")
        command = self.clip(command)
        command[self.terminated] = 0.0
        was = self.terminated.copy()
        with np.errstate(over="ignore", invalid="ignore"):
            self.obs = self.session.step(command)
            health = self.session.health
            assert health is not None
            self.terminated = health.diverged_index >= 0
            reward = self._reward(self.obs)
        reward[self.terminated & ~was] = -self.reward_spec.divergence_penalty
        reward[was] = 0.0
        return self.obs, reward

    def _reward(self, obs: Observation) -> np.ndarray:
        spec = self.reward_spec
        error = obs.position - self.reference(self.time_s)
        cost = spec.tracking_weight * (error * error).sum(axis=1)
        if spec.name == "tracking_and_vibration":
            cost = cost + spec.vibration_weight * self._energy[:, 0]
        return -self.period_s * cost

    def info(self, i: int = 0) -> dict[str, Any]:
        """The info channel of simulation i: time, reference, and why it ended, if it did."""
        health = self.session.health
        assert health is not None
        return {
            "time_s": self.time_s,
            "reference": self.reference(self.time_s),
            "diverged": bool(self.terminated[i]),
            "divergence_reason": health.reasons[i],
            "divergence_quantity": health.quantities[i],
        }
