"""A seeded reset works on every shipped scenario file, in both environments (issue 25:
``reset(seed=3)`` failed on the scenarios with sensor models or thrusters), and a seed is
a seed: two resets with it start from the same observation. One step each, kept short."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.config.schema import file_kind
from wbc_mujoco.envs import WbcEnvironment

gym = pytest.importorskip("gymnasium")

FILES = [
    p
    for p in sorted(SCENARIOS.rglob("*.toml"))
    if file_kind(tomllib.loads(p.read_text(encoding="utf-8"))) == "scenario"
]


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    for name in a:
        assert np.isfinite(a[name]).all()
        np.testing.assert_array_equal(a[name], b[name])


def test_the_shipped_scenarios_are_all_here():
    assert len(FILES) >= 40 and all(p.parent == SCENARIOS for p in FILES)  # compare and sweep files left out


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
@pytest.mark.slow
def test_a_seeded_reset_and_a_step_in_both_environments(path):
    env = WbcEnvironment(path, seed=3)
    first = env.reset()
    assert first.first()
    step = env.step(np.zeros(env.action_spec().shape))
    assert step.mid() or step.last()
    _same(first.observation, env.reset().observation)

    genv = gym.make("wbc_mujoco/Spacecraft-v0", scenario=str(path))
    obs, info = genv.reset(seed=3)
    assert info["time_s"] == 0.0
    _same(obs, first.observation)  # the same session: the same first observation
    genv.step(np.zeros(genv.action_space.shape, dtype=np.float32))
    again, _ = genv.reset(seed=3)
    _same(obs, again)
    genv.close()
