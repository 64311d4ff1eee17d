"""The testbed driven from outside, one control period per step: a ``dm_env`` environment
(``WbcEnvironment``) and Gymnasium environments (``WbcGymEnv``, ``WbcVectorEnv`` over the
batch plant), all wrappers of the steppable session (``sim/session.py``).

Importing this package registers the Gymnasium ids ``wbc_mujoco/Spacecraft-v0`` and
``wbc_mujoco/Chain-v0`` when Gymnasium is installed (``pip install "wbc-mujoco[envs]"``):

    import gymnasium as gym
    import wbc_mujoco.envs  # noqa: F401  (or gym.make("wbc_mujoco.envs:wbc_mujoco/Spacecraft-v0"))
    env = gym.make("wbc_mujoco/Spacecraft-v0", horizon_s=5.0)
    envs = gym.make_vec("wbc_mujoco/Spacecraft-v0", num_envs=16, vectorization_mode="vector_entry_point")
"""

from __future__ import annotations

from typing import Final

from wbc_mujoco.envs.dm import WbcEnvironment

__all__ = ["GYM_IDS", "WbcEnvironment", "register_gymnasium"]

GYM_IDS: Final = {"wbc_mujoco/Spacecraft-v0": "spacecraft", "wbc_mujoco/Chain-v0": "chain"}


def register_gymnasium() -> bool:
    """Register ``GYM_IDS`` with Gymnasium (once); False if Gymnasium is not installed."""
    try:
        import gymnasium
    except ImportError:
        return False
    for env_id, kind in GYM_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point="wbc_mujoco.envs.gymnasium_env:WbcGymEnv",
                vector_entry_point="wbc_mujoco.envs.gymnasium_env:WbcVectorEnv",
                kwargs={"kind": kind},
            )
    return True


register_gymnasium()
