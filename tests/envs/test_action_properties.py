"""Property-based tests of the environments' actions (issue 25): anything a caller may pass
(arrays of any shape, NaN, inf, 1e300, None, strings, nested lists). The contract: a step
that either runs, with a finite reward and finite observations, or raises the package's
``ParameterError`` in one line naming the action; never numpy's errors, never a NaN."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS
from hostile import FAST, hostile_numbers
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from wbc_mujoco.envs import WbcEnvironment
from wbc_mujoco.errors import ParameterError

gym = pytest.importorskip("gymnasium")
from wbc_mujoco.envs.gymnasium_env import WbcGymEnv  # noqa: E402

CHAIN = SCENARIOS / "fig07_force_wbc_components.toml"
values = st.floats(-2.0, 2.0) | hostile_numbers | st.floats(allow_nan=True, allow_infinity=True)
actions = (
    hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, max_side=3), elements=values)
    | st.lists(values | st.none() | st.text(max_size=2), max_size=3)
    | st.none()
    | st.text(max_size=4)
    | st.lists(st.lists(values, max_size=2), max_size=2)
)


@pytest.fixture(scope="module")
def envs():  # type: ignore[no-untyped-def]
    return WbcEnvironment(CHAIN, horizon_s=2.5), WbcGymEnv(CHAIN, horizon_s=2.5)


def _finite(obs: dict) -> bool:
    return all(np.isfinite(v).all() for v in obs.values())


@FAST
@given(actions)
def test_an_action_runs_finite_or_is_a_one_line_parameter_error(envs, action):
    dm, genv = envs
    dm.reset()
    genv.reset(seed=1)
    try:
        ts = dm.step(action)
    except ParameterError as err:
        assert str(err).startswith("action = ") and "\n" not in str(err)
    else:
        assert np.isfinite(ts.reward) and _finite(ts.observation)
    try:
        obs, reward, *_ = genv.step(action)
    except ParameterError as err:
        assert str(err).startswith("action = ") and "\n" not in str(err)
    else:
        assert np.isfinite(reward) and _finite(obs)
