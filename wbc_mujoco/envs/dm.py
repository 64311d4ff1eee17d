"""The testbed as a ``dm_env.Environment``: one step is one control period.

    env = WbcEnvironment("scenarios/fig09_xy_translation.toml", horizon_s=5.0)
    ts = env.reset()
    while not ts.last():
        ts = env.step(policy(ts.observation))

Observations are a dict of what the bus senses, one float64 vector per channel
(``sensing/channels.py``: ``position``, ``applied``, ``interface``, ... with their labels
and units in ``env.channels``), after the sensor model. The action is the actuator
command, a (n_axes,) float64 vector within ``action_spec()`` (N, N m; values beyond the
bounds are clipped, a non-finite one is refused). The reward and its choices are in
``envs/core.py``; the discount is ``discount`` (default 1: a finite horizon). An episode
ends at the horizon (a truncation: ``discount`` is kept) or when the run diverges (a
termination: discount 0); ``env.info()`` says which, and why (the info channel).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import dm_env
import numpy as np
from dm_env import specs

from wbc_mujoco.config.checks import check_number
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.envs.actions import batch_of, check_seed
from wbc_mujoco.envs.core import RewardSpec, Stepper, load

__all__ = ["WbcEnvironment"]


class WbcEnvironment(dm_env.Environment):
    """A scenario as a dm_env environment (see the module docstring).

    Args:
        scenario: a scenario file or a loaded ``Scenario``.
        horizon_s: episode length (default: the scenario's ``horizon_s``), checked as the
            file's is (a whole number of periods, past the reference's end).
        reward: ``tracking_and_vibration`` (default) or ``tracking``.
        tracking_weight: see ``envs/core.RewardSpec``.
        vibration_weight: see ``envs/core.RewardSpec``.
        divergence_penalty: see ``envs/core.RewardSpec``.
        discount: per-step discount in [0, 1].
        command_limit: |command| bound per axis where the model sets none (N, N m).
        seed: the seed of the first reset (for the sensor models' streams).
    """

    def __init__(
        self,
        scenario: str | Path | Scenario,
        *,
        horizon_s: float | None = None,
        reward: str = "tracking_and_vibration",
        tracking_weight: float = 1.0,
        vibration_weight: float = 1.0,
        divergence_penalty: float = 100.0,
        discount: float = 1.0,
        command_limit: Sequence[float] | float | None = None,
        seed: int | None = None,
    ) -> None:
        check_number("discount", discount, 0.0, 1.0)
        check_seed(seed)
        spec = RewardSpec(reward, tracking_weight, vibration_weight, divergence_penalty)
        self._core = Stepper([load(scenario, horizon_s)], spec, command_limit)
        self._discount = float(discount)
        self._seed = seed
        self._fresh = True
        self._last = False

    @property
    def channels(self) -> dict[str, dict[str, Any]]:
        """name -> size, labels, units, description of each observation channel and the command."""
        out = {c.name: c.as_dict() for c in self._core.layout.channels}
        out["command"] = self._core.command.as_dict()
        return out

    @property
    def scenario(self) -> Scenario:
        return self._core.scenario

    def _observation(self) -> dict[str, np.ndarray]:
        return self._core.layout.arrays(self._core.obs, 0)

    def reset(self) -> dm_env.TimeStep:
        self._core.reset(self._seed)
        self._fresh, self._last = False, False
        return dm_env.restart(self._observation())

    def step(self, action: np.ndarray) -> dm_env.TimeStep:
        if self._fresh or self._last:  # dm_env: step() on a fresh or ended episode starts one
            return self.reset()
        _, reward = self._core.step(batch_of(action, 1, self._core.command.size))
        r, obs = float(reward[0]), self._observation()
        if self._core.terminated[0]:
            self._last = True
            return dm_env.termination(r, obs)
        if self._core.truncated:
            self._last = True
            return dm_env.truncation(r, obs, self._discount)
        return dm_env.transition(r, obs, self._discount)

    def info(self) -> dict[str, Any]:
        """Time, reference and, once the episode has ended, why (``diverged``, reason, quantity)."""
        return {**self._core.info(0), "horizon_reached": self._core.truncated}

    def observation_spec(self) -> dict[str, specs.Array]:
        return {c.name: specs.Array((c.size,), np.float64, name=c.name) for c in self._core.layout.channels}

    def action_spec(self) -> specs.BoundedArray:
        core = self._core
        return specs.BoundedArray((core.command.size,), np.float64, core.low, core.high, name="command")

    def reward_spec(self) -> specs.Array:
        return specs.Array((), np.float64, name="reward")

    def discount_spec(self) -> specs.BoundedArray:
        return specs.BoundedArray((), np.float64, 0.0, 1.0, name="discount")
