"""The Gymnasium environments: Gymnasium's own checker on both registered ids, seeded resets,
the action scaling, and the vector environment over the batch plant against ``run_batch``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import quick_fig09

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import wbc_mujoco.envs  # noqa: E402, F401  (registers the ids)
from wbc_mujoco.config.scenario import load_scenario  # noqa: E402
from wbc_mujoco.envs.gymnasium_env import WbcGymEnv, WbcVectorEnv  # noqa: E402
from wbc_mujoco.errors import UsageError  # noqa: E402
from wbc_mujoco.sim.batch import run_batch  # noqa: E402


@pytest.mark.parametrize(("env_id", "horizon_s"), [("wbc_mujoco/Spacecraft-v0", 2.5), ("wbc_mujoco/Chain-v0", 2.5)])
def test_registered_environments_pass_gymnasiums_checker(env_id, horizon_s):
    env = gym.make(env_id, horizon_s=horizon_s)
    check_env(env.unwrapped)  # warnings are errors in this suite, so a warning fails too
    assert env.unwrapped.spec.id == env_id


def test_seeded_resets_start_from_the_same_state_and_the_episode_ends_at_the_horizon():
    env = gym.make("wbc_mujoco/Chain-v0", horizon_s=2.5)
    first, info = env.reset(seed=3)
    assert info["time_s"] == 0.0
    steps, truncated, terminated = 0, False, False
    while not (truncated or terminated):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        steps += 1
    assert steps == 500 and truncated and not terminated  # 2.5 s of 5 ms periods
    again, _ = env.reset(seed=3)
    for name in first:
        np.testing.assert_array_equal(first[name], again[name])


def test_the_action_maps_linearly_onto_the_command_bounds():
    env = WbcGymEnv(kind="chain", horizon_s=2.5, command_limit=8.0)
    assert env.command(np.array([1.0], np.float32)).tolist() == [8.0]
    assert env.command(np.array([-0.25], np.float32)).tolist() == [-2.0]
    assert env.command(np.array([3.0], np.float32)).tolist() == [8.0]  # outside [-1, 1]: clipped
    np.testing.assert_allclose(env.command(env.action(np.array([5.0]))), [5.0], rtol=1e-7)  # float32 action


def _variants(tmp_path, masses):
    base = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.3)
    kind = base.plant_kind
    return [
        dataclasses.replace(base, id=f"m0_{m}", plant=kind.with_parameters(base.plant, {"spacecraft.bus.mass_kg": m}))
        for m in masses
    ]


def test_the_vector_environment_over_the_batch_is_run_batch(tmp_path):
    """The batched force WBC driven through the vector env reproduces ``run_batch`` bitwise:
    the same batch session, the same observations (three bus masses: per-sim model fields)."""
    variants = _variants(tmp_path, [20.0, 50.0, 80.0])
    envs = WbcVectorEnv(variants=variants)
    spec = variants[0].controller
    controller = spec.batched([v.controller for v in variants], [v.plant for v in variants], variants[0].reference)
    controller.reset()
    obs, _ = envs.reset(seed=0)
    layout = envs._core.layout
    positions, k, done = [], 0, np.zeros(3, bool)
    while not done.all():
        flat = np.concatenate([obs[name] for name in layout.names], axis=1)
        u = controller(k * 0.001, layout.unflatten(flat))
        core = envs._core
        action = 2.0 * (u - core.low) / (core.high - core.low) - 1.0  # float64: the map is exact to rounding
        obs, reward, terminated, truncated, _ = envs.step(action)
        positions.append(obs["position"])
        done = terminated | truncated
        k += 1
    assert reward.shape == (3,) and obs["position"].shape == (3, 3) and not terminated.any()
    trajectories = run_batch(variants)
    for i, traj in enumerate(trajectories):
        np.testing.assert_allclose(np.array(positions)[:, i], traj.position[1:], rtol=0, atol=1e-12)
    with pytest.raises(UsageError, match="horizon"):
        envs.step(np.zeros((3, 3)))


def test_a_diverging_sub_environment_is_terminated_alone(tmp_path):
    """Sim 0 pushed at 1000 N with a 5 cm divergence limit leaves it after ~71 ms (see the
    dm_env test); sim 1 unforced stays at rest: terminated only for sim 0, then reward 0."""
    variants = _variants(tmp_path, [50.0, 50.0])
    variants = [
        dataclasses.replace(v, simulation=dataclasses.replace(v.simulation, divergence_limit=0.05)) for v in variants
    ]
    envs = gym.make_vec(
        "wbc_mujoco/Spacecraft-v0", num_envs=2, vectorization_mode="vector_entry_point", variants=variants
    )
    envs.reset()
    push = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # [-1, 1] -> [-1000, 1000] N
    k = 0
    while k < 100:
        _, reward, terminated, _, info = envs.step(push)
        k += 1
        if terminated[0]:
            break
    assert 71 <= k <= 74 and terminated.tolist() == [True, False]
    assert "divergence limit" in info["divergence_reason"][0] and info["divergence_reason"][1] == ""
    _, reward, terminated, _, _ = envs.step(push)
    assert reward[0] == 0.0 and terminated.tolist() == [True, False]
    with pytest.raises(UsageError, match="reset together"):
        envs.reset(options={"reset_mask": np.array([True, False])})
