"""The testbed as Gymnasium environments: one step is one control period.

``WbcGymEnv`` is one simulation (registered as ``wbc_mujoco/Spacecraft-v0`` and
``wbc_mujoco/Chain-v0``); ``WbcVectorEnv`` is many, stepped in one ``mujoco.batch.Batch``
(the batch plant of ``sim/batch.py``), a ``gymnasium.vector.VectorEnv`` for sweeps of
policies. Both come from the same session as ``wbc-mujoco run`` (``envs/core.py``).

Observation: a ``Dict`` of float64 ``Box`` es, one per sensed channel (``sensing/channels.py``),
each holding any finite value.
Action: a float32 ``Box`` in [-1, 1]^n, mapped linearly onto the command bounds
(``low + (a + 1)/2 (high - low)``: ±1000 N, ±100 N m by default). ``terminated`` is a
divergence (``info["divergence_reason"]`` says what), ``truncated`` the horizon. ``reset(seed=)``
seeds the sensor models' streams (perfect sensors today, so every reset is the same state).

The vector environment cannot reset one simulation of the batch alone, so its autoreset
mode is ``DISABLED``: every episode is the same length; a simulation that diverges is
terminated and then stepped with a zero command, reward 0, until ``reset()`` (all of them).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, Final

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from wbc_mujoco.config.checks import check_count
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.envs.actions import batch_of, check_seed
from wbc_mujoco.envs.core import RewardSpec, Stepper, load
from wbc_mujoco.errors import UsageError

__all__ = ["DEFAULT_SCENARIOS", "MAX_ENVS", "WbcGymEnv", "WbcVectorEnv", "default_scenario"]

MAX_ENVS: Final = 100_000  # simulations in one batch: far more than memory allows for a lattice

_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_SCENARIOS: Final = {
    "spacecraft": "scenarios/fig09_xy_translation.toml",
    "chain": "scenarios/fig07_force_wbc_components.toml",
}


def default_scenario(kind: str) -> Path:
    """The scenario a registered id runs unless ``scenario=`` is given (the repository's)."""
    path = _ROOT / DEFAULT_SCENARIOS[kind]
    if not path.is_file():
        raise UsageError(f"{path} is not here (an installed wheel has no scenarios/): pass scenario=PATH")
    return path


def _spaces(core: Stepper) -> tuple[spaces.Dict, spaces.Box]:
    big = np.finfo(np.float64).max  # any finite value: the sensors have no range limits (yet)
    obs = spaces.Dict({c.name: spaces.Box(-big, big, (c.size,), np.float64) for c in core.layout.channels})
    return obs, spaces.Box(-1.0, 1.0, (core.command.size,), np.float32)


def _make_core(
    scenarios: Sequence[Scenario | str | Path],
    horizon_s: float | None,
    reward: dict[str, Any] | None,
    command_limit: Sequence[float] | float | None,
    nthread: int = 1,
) -> Stepper:
    loaded = [load(s, horizon_s) for s in scenarios]
    return Stepper(loaded, RewardSpec(**(reward or {})), command_limit, nthread)


def _command(core: Stepper, action: np.ndarray) -> np.ndarray:
    a = np.clip(batch_of(action, core.nsim, core.command.size), -1.0, 1.0)
    return core.low + 0.5 * (a + 1.0) * (core.high - core.low)


class WbcGymEnv(gym.Env):
    """One simulation of a scenario (see the module docstring).

    Args:
        scenario: a scenario file or ``Scenario`` (default: the kind's ``DEFAULT_SCENARIOS``).
        kind: which default scenario, when none is given.
        horizon_s: episode length (default: the scenario's).
        reward: ``RewardSpec`` fields (``name``, ``tracking_weight``, ...).
        command_limit: |command| bound per axis where the model sets none (N, N m).
    """

    metadata: Final = {"render_modes": []}

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        *,
        kind: str = "spacecraft",
        horizon_s: float | None = None,
        reward: dict[str, Any] | None = None,
        command_limit: Sequence[float] | float | None = None,
    ) -> None:
        self._core = _make_core([scenario or default_scenario(kind)], horizon_s, reward, command_limit)
        self.observation_space, self.action_space = _spaces(self._core)

    def _obs(self) -> dict[str, np.ndarray]:
        return self._core.layout.arrays(self._core.obs, 0)

    def command(self, action: np.ndarray) -> np.ndarray:
        """(n,) the command an action asks for (N, N m)."""
        return _command(self._core, action)[0]

    def action(self, command: np.ndarray) -> np.ndarray:
        """The action that asks for a command (the inverse of ``command``)."""
        core = self._core
        return (2.0 * (np.asarray(command) - core.low) / (core.high - core.low) - 1.0).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[dict, dict]:
        seeds = check_seed(seed)  # the package's one line, before Gymnasium's own seeding sees it
        super().reset(seed=None if seeds is None else int(seeds[0]))  # Gymnasium takes a Python int only
        self._core.reset(seeds)
        return self._obs(), self._core.info(0)

    def step(self, action: np.ndarray) -> tuple[dict, float, bool, bool, dict]:
        _, reward = self._core.step(_command(self._core, action))
        terminated = bool(self._core.terminated[0])
        truncated = self._core.truncated and not terminated
        return self._obs(), float(reward[0]), terminated, truncated, self._core.info(0)


class WbcVectorEnv(VectorEnv):
    """Many simulations of a scenario, or variants of one structure, in one Batch.

    Args:
        scenario: the scenario (copied ``num_envs`` times), unless ``variants`` are given.
        num_envs: how many copies.
        variants: scenarios of one structure (``sim/batch.batch_key``), one per sub-env.
        kind: as for ``WbcGymEnv``.
        horizon_s: as for ``WbcGymEnv``.
        reward: as for ``WbcGymEnv``.
        command_limit: as for ``WbcGymEnv``.
        nthread: C threads that step the batch.
    """

    metadata: Final = {"render_modes": [], "autoreset_mode": AutoresetMode.DISABLED}

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        num_envs: int = 1,
        *,
        variants: Sequence[Scenario] | None = None,
        kind: str = "spacecraft",
        horizon_s: float | None = None,
        reward: dict[str, Any] | None = None,
        command_limit: Sequence[float] | float | None = None,
        nthread: int = 1,
    ) -> None:
        if variants is None:
            check_count("num_envs", num_envs, 1, MAX_ENVS)
            base = load(scenario or default_scenario(kind))
            variants = [base] * num_envs
        self._core = _make_core(list(variants), horizon_s, reward, command_limit, nthread)
        self.num_envs = self._core.nsim
        self.single_observation_space, self.single_action_space = _spaces(self._core)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def _obs(self) -> dict[str, np.ndarray]:
        return self._core.layout.arrays(self._core.obs)

    def _info(self) -> dict[str, Any]:
        core = self._core
        health = core.session.health
        assert health is not None
        return {
            "time_s": np.full(self.num_envs, core.time_s),
            "diverged": core.terminated.copy(),
            "divergence_reason": np.array(health.reasons, dtype=object),
        }

    def reset(self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None) -> tuple[dict, dict]:
        mask = (options or {}).get("reset_mask")
        if mask is not None and not np.all(mask):
            raise UsageError("the simulations of a batch are reset together: reset_mask must be all True")
        seeds = check_seed(seed, self.num_envs)  # one for all, or a list of one per simulation
        super().reset(seed=None if seeds is None else int(seeds[0]))  # Gymnasium takes a Python int only
        self._core.reset(seeds)
        return self._obs(), self._info()

    def step(self, actions: np.ndarray) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray, dict]:
        _, reward = self._core.step(_command(self._core, actions))
        terminated = self._core.terminated.copy()
        truncated = np.full(self.num_envs, self._core.truncated) & ~terminated
        return self._obs(), reward, terminated, truncated, self._info()
