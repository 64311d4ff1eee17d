"""The public Python API (the environments, ``run_scenario``, ``Session``) raises the
package's own exceptions for wrong shapes, types and seeds, each with one line naming the
argument, never numpy's or Gymnasium's errors (issue 25)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.config.checks import MAX_SEED
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.envs import WbcEnvironment
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import make_session, run_scenario

gym = pytest.importorskip("gymnasium")
from wbc_mujoco.envs.gymnasium_env import WbcGymEnv, WbcVectorEnv  # noqa: E402

CHAIN = SCENARIOS / "fig07_force_wbc_components.toml"  # one command axis, the cheapest plant
FIG09 = SCENARIOS / "fig09_xy_translation.toml"
BAD_ACTIONS = [None, "abc", b"1", [1.0, 2.0], np.zeros((2, 2)), [np.nan], [np.inf], [-np.inf], {"a": 1}, object()]
BAD_SEEDS = [2**64, MAX_SEED + 1, -1, "3", 1.5, True, [1, 2], None.__class__]


def _one_line(err: pytest.ExceptionInfo, name: str) -> None:
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{name} = "), text


@pytest.fixture(scope="module")
def dm():  # type: ignore[no-untyped-def]
    env = WbcEnvironment(CHAIN, horizon_s=2.5)
    env.reset()
    return env


@pytest.fixture(scope="module")
def gym_env():  # type: ignore[no-untyped-def]
    env = WbcGymEnv(CHAIN, horizon_s=2.5)
    env.reset()
    return env


@pytest.mark.parametrize("action", BAD_ACTIONS, ids=lambda a: type(a).__name__ if type(a) is object else repr(a))
def test_a_bad_action_is_a_parameter_error_in_both_environments(dm, gym_env, action):
    with pytest.raises(ParameterError) as caught:
        dm.step(action)
    _one_line(caught, "action")
    with pytest.raises(ParameterError) as caught:
        gym_env.step(action)
    _one_line(caught, "action")


def test_a_huge_finite_action_is_clipped_to_the_bounds(dm, gym_env):
    ts = dm.step(np.array([1e300]))
    assert np.isfinite(ts.reward) and ts.observation["applied"].tolist() == [dm.action_spec().maximum[0]]
    obs, reward, *_ = gym_env.step(np.array([1e300], dtype=np.float64))
    assert np.isfinite(reward) and all(np.isfinite(v).all() for v in obs.values())


@pytest.mark.parametrize("seed", BAD_SEEDS, ids=repr)
def test_a_bad_seed_is_a_parameter_error(gym_env, seed):
    with pytest.raises(ParameterError) as caught:
        gym_env.reset(seed=seed)
    _one_line(caught, "seed")
    with pytest.raises(ParameterError) as caught:
        WbcEnvironment(CHAIN, horizon_s=2.5, seed=seed)
    _one_line(caught, "seed")


@pytest.mark.parametrize("seed", [0, MAX_SEED, np.int64(7), np.array(7), [7]], ids=repr)
def test_any_integer_seed_in_range_resets(gym_env, seed):
    gym_env.reset(seed=seed)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: WbcEnvironment(123), "scenario"),
        (lambda: WbcGymEnv(5.0), "scenario"),
        (lambda: WbcEnvironment(CHAIN, command_limit="x"), "command_limit"),
        (lambda: WbcEnvironment(CHAIN, horizon_s="5"), "horizon_s"),
        (lambda: WbcEnvironment(CHAIN, horizon_s=1e300), "horizon_s"),
        (lambda: WbcEnvironment(CHAIN, discount=float("nan")), "discount"),
        (lambda: WbcVectorEnv(FIG09, num_envs="4"), "num_envs"),
        (lambda: WbcVectorEnv(FIG09, num_envs=2.5), "num_envs"),
        (lambda: run_scenario(str(CHAIN)), "scenario"),
    ],
    ids=["dm scenario int", "gym scenario float", "limit str", "horizon str", "horizon 1e300", "discount nan",
         "num_envs str", "num_envs float", "run_scenario path"],
)  # fmt: skip
def test_a_bad_argument_is_a_parameter_error_naming_it(make, name):
    with pytest.raises(ParameterError) as caught:
        make()
    _one_line(caught, name)


def test_the_vector_environment_takes_one_seed_or_one_per_simulation():
    env = WbcVectorEnv(FIG09, num_envs=2, horizon_s=2.5)
    env.reset(seed=[1, 2])
    with pytest.raises(ParameterError, match=r"needs one seed per simulation \(2\)"):
        env.reset(seed=[1])
    with pytest.raises(ParameterError) as caught:
        env.step(np.zeros(3))  # one simulation's action for two
    _one_line(caught, "action")


def test_a_session_refuses_a_command_of_the_wrong_shape_and_lets_nan_reach_its_health_check():
    scenario = load_scenario(CHAIN)
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    session = make_session(kind, scenario.plant, model, SinglePlant(model), 2.5, scenario.simulation)
    session.reset()
    for command in (None, "1", np.zeros((1, 3)), np.zeros((2, 1))):
        with pytest.raises(ParameterError) as caught:
            session.step(command)
        _one_line(caught, "command")
    with pytest.raises(ParameterError) as caught:
        session.reset(2**64)
    _one_line(caught, "seed")
    session.step(np.array([[np.nan]]))  # a diverging controller's NaN reaches MuJoCo and its health check
    assert any("CTRL" in name for name in session.warnings()[0])  # the bad-control warning that ends a run
