"""The dm_env environment: dm_env's own conformance mixin, and the physics behind it (the
in-process controller through the environment reproduces ``run_scenario``; the reward is the
integral it says it is; divergence ends the episode at the time theory predicts)."""

from __future__ import annotations

import dataclasses
import math
import unittest

import dm_env
import numpy as np
import pytest
from conftest import SCENARIOS, quick_fig09
from dm_env import test_utils

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.envs import WbcEnvironment
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.planar.lattice import spacecraft_springs
from wbc_mujoco.plants.planar.rerun_scene import spring_tensions
from wbc_mujoco.sim.run import run_scenario

CHAIN = SCENARIOS / "fig07_force_wbc_components.toml"
CHAIN_HORIZON_S = 2.5  # the reference ends at 2 s; 500 periods of 5 ms


class ChainConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """dm_env's checks, with an action sequence long enough to end episodes (500 periods)."""

    def make_object_under_test(self) -> WbcEnvironment:
        return WbcEnvironment(CHAIN, horizon_s=CHAIN_HORIZON_S)

    def make_action_sequence(self):  # type: ignore[no-untyped-def]
        for _ in range(600):  # past the horizon: LAST, then FIRST
            yield np.zeros(1)


class SpacecraftConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    def make_object_under_test(self) -> WbcEnvironment:
        return WbcEnvironment(SCENARIOS / "fig09_xy_translation.toml", horizon_s=2.5)


def _drive(env: WbcEnvironment, controller) -> tuple[list[dm_env.TimeStep], np.ndarray]:  # type: ignore[no-untyped-def]
    """Run one episode with an in-process controller fed the environment's observations."""
    layout = env._core.layout
    controller.reset()
    ts, steps, commands = env.reset(), [], []
    k = 0
    while not ts.last():
        vector = np.concatenate([ts.observation[name] for name in layout.names])
        u = controller(k * env._core.period_s, layout.unflatten(vector))[0]
        commands.append(u)
        ts = env.step(u)
        steps.append(ts)
        k += 1
    return steps, np.array(commands)


def test_the_scenarios_own_controller_through_the_environment_is_the_cli_run(tmp_path):
    """Same session, same observations: the trajectory is bitwise ``run_scenario``'s
    (the force WBC peaks at 66 N, far inside the 1000 N bound, so nothing is clipped)."""
    scenario = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.5)
    env = WbcEnvironment(scenario)
    steps, commands = _drive(env, scenario.make_controller())
    traj = run_scenario(scenario)
    assert len(steps) == len(traj.command) == 500
    np.testing.assert_array_equal(commands, traj.command)
    np.testing.assert_array_equal(np.array([s.observation["position"] for s in steps]), traj.position[1:])
    np.testing.assert_array_equal(np.array([s.observation["interface"] for s in steps]), traj.interface[1:])
    assert steps[-1].step_type is dm_env.StepType.LAST and steps[-1].discount == 1.0  # a truncation
    assert env.info()["horizon_reached"] and not env.info()["diverged"]


def test_the_return_is_the_integral_of_tracking_error_and_spring_energy(tmp_path):
    """Return = -sum_k T (|q0 - r|^2 + V)(t_k+1), V = sum T_s^2 / (2 k_s) over the springs,
    their tensions from the lattice geometry of the recorded masses (not MuJoCo's energy).
    Both sides use the same samples, so they agree to rounding (1e-9 relative)."""
    scenario = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.5)
    env = WbcEnvironment(scenario, vibration_weight=3.0, tracking_weight=2.0)
    steps, _ = _drive(env, scenario.make_controller())
    traj = run_scenario(scenario)
    rows = np.arange(1, len(traj.time_s))
    _, tension = spring_tensions(scenario.plant, traj, rows)
    stiffness = np.array([s.stiffness_n_per_m for s in spacecraft_springs(scenario.plant)])
    energy = (tension**2 / (2 * stiffness)).sum(axis=1)
    assert energy.max() > 1e-4  # the springs do store energy during the manoeuvre
    error = traj.position[rows] - traj.reference[rows]
    expected = -0.001 * (2.0 * (error**2).sum(axis=1) + 3.0 * energy)
    rewards = np.array([s.reward for s in steps])
    np.testing.assert_allclose(rewards, expected, rtol=1e-9, atol=1e-15)


def test_tracking_reward_leaves_the_springs_out(tmp_path):
    scenario = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.2)
    env = WbcEnvironment(scenario, reward="tracking")
    ts = env.reset()
    ts = env.step(np.zeros(3))
    error = ts.observation["position"] - scenario.reference(0.001)
    assert ts.reward == pytest.approx(-0.001 * float(error @ error), rel=1e-12)


def test_divergence_ends_the_episode_when_a_pushed_bus_leaves_its_box(tmp_path):
    """A constant 1000 N on x, divergence limit 5 cm. Starting at rest with the springs
    relaxed, the bus moves no faster than a free bus, x <= F t^2 / (2 m0), and (early, while
    the springs only pull back) no slower than the whole spacecraft, x >= F t^2 / (2 M); so the
    crossing is between sqrt(2 d m0 / F) = 70.7 ms and sqrt(2 d M / F) = 73.5 ms."""
    scenario = load_scenario(quick_fig09(tmp_path))
    scenario = dataclasses.replace(
        scenario, horizon_s=0.5, simulation=dataclasses.replace(scenario.simulation, divergence_limit=0.05)
    )
    env = WbcEnvironment(scenario, divergence_penalty=7.0)
    env.reset()
    ts, k = None, 0
    while ts is None or not ts.last():
        ts = env.step(np.array([1000.0, 0.0, 0.0]))
        k += 1
    m0, total = 50.0, 50.0 + 2 * 10 * 0.2
    t = k * 0.001
    assert math.sqrt(2 * 0.05 * m0 / 1000) <= t <= math.sqrt(2 * 0.05 * total / 1000) + 0.001
    assert ts.discount == 0.0 and ts.reward == -7.0  # a termination, with the penalty
    info = env.info()
    assert info["diverged"] and info["divergence_quantity"] == "bus x"
    assert "divergence limit" in info["divergence_reason"]
    assert env.step(np.zeros(3)).first()  # dm_env: a step after LAST starts a new episode


def test_commands_beyond_the_bounds_are_clipped_and_nan_is_refused():
    env = WbcEnvironment(CHAIN, horizon_s=CHAIN_HORIZON_S, command_limit=5.0)
    spec = env.action_spec()
    assert spec.minimum.tolist() == [-5.0] and spec.maximum.tolist() == [5.0]
    env.reset()
    ts = env.step(np.array([50.0]))
    assert ts.observation["applied"].tolist() == [5.0]  # the sensed force over that period: the clipped command
    with pytest.raises(ParameterError, match="finite"):  # the package's one line, as for any bad argument
        env.step(np.array([np.nan]))


def test_channels_name_units_and_bad_arguments_are_one_line_errors():
    env = WbcEnvironment(SCENARIOS / "fig09_xy_translation.toml", horizon_s=2.5)
    assert env.channels["position"]["units"] == ["m", "m", "rad"]
    assert env.channels["interface"]["units"] == ["N", "N", "N m"]
    assert env.channels["command"]["units"] == ["N", "N", "N m"]
    assert set(env.observation_spec()) == {"position", "applied", "interface", "interface_moment_bus", "system_com"}
    with pytest.raises(ParameterError, match="discount"):
        WbcEnvironment(CHAIN, discount=1.5)
    with pytest.raises(ParameterError, match="horizon_s"):
        WbcEnvironment(CHAIN, horizon_s=1.0)  # before the reference ends (2 s)
    with pytest.raises(ParameterError) as err:
        WbcEnvironment(CHAIN, horizon_s=CHAIN_HORIZON_S, reward="speed", tracking_weight=-1.0)
    assert {p.field for p in err.value.problems} == {"reward", "tracking_weight"}
    with pytest.raises(ParameterError, match=r"command_limit\[0\]"):
        WbcEnvironment(CHAIN, horizon_s=CHAIN_HORIZON_S, command_limit=[0.0])
