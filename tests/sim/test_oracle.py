"""The ORACLE path: only a controller that declares ``oracle = True`` sees the ground-truth
state, and what it sees is the physics' own state at the sample instant."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.lqr import LqrOracle
from wbc_mujoco.errors import UsageError
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sensing.oracle import OracleObservation
from wbc_mujoco.sim.batch import run_batch
from wbc_mujoco.sim.run import simulate


class Recorder:
    """Pushes the bus along x with a small force and keeps what it was shown."""

    def __init__(self, oracle: bool) -> None:
        self.oracle = oracle
        self.seen: list[Observation] = []

    def reset(self) -> None:
        self.seen = []

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        self.seen.append(obs)
        u = np.zeros_like(obs.applied)
        u[:, 0] = 1.0 if t < 0.05 else 0.0
        return u


def _short(fig09: Scenario) -> Scenario:
    return dataclasses.replace(fig09, horizon_s=0.1)


def test_only_an_oracle_sees_the_state_and_it_is_the_plants(fig09: Scenario) -> None:
    s = _short(fig09)
    kind = s.plant_kind
    plain, oracle = Recorder(oracle=False), Recorder(oracle=True)
    simulate(kind, s.plant, plain, s.reference, s.horizon_s, s.simulation)
    traj = simulate(kind, s.plant, oracle, s.reference, s.horizon_s, s.simulation)
    assert not any(isinstance(o, OracleObservation) for o in plain.seen)
    assert all(isinstance(o, OracleObservation) for o in oracle.seen)
    qpos = np.array([o.qpos[0] for o in oracle.seen])  # type: ignore[attr-defined]
    n = len(qpos)
    # the bus's slides and hinge are its sensed pose; the masses' slides their recorded truth
    assert np.array_equal(qpos[:, :3], traj.truth["bus_qpos"][:n])
    assert np.array_equal(qpos[:, :3], traj.position[:n])
    assert np.abs(qpos[-1, :3]).max() > 0  # it moved, so the comparison means something


def test_a_batch_hands_each_simulation_its_own_state(fig09: Scenario) -> None:
    s = _short(fig09)
    variants = [apply_parameters(s, {"spacecraft.bus.mass_kg": m}) for m in (40.0, 60.0)]
    oracle = Recorder(oracle=True)
    trajectories = run_batch(variants, controller=oracle)
    last = oracle.seen[-1]
    assert last.qpos.shape == (2, 43)  # type: ignore[attr-defined]
    for i, traj in enumerate(trajectories):
        assert np.array_equal(last.qpos[i, :3], traj.truth["bus_qpos"][-2])  # type: ignore[attr-defined]
    assert last.qpos[0, 0] > last.qpos[1, 0]  # the lighter bus went further: the rows are not shared  # type: ignore[attr-defined]


def test_the_lqr_oracle_refuses_plain_observations() -> None:
    oracle = LqrOracle(np.zeros((1, 2)), qpos_target=np.zeros(1))
    plain = Observation(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), None, np.zeros((1, 1)))
    with pytest.raises(UsageError, match="full state"):
        oracle(0.0, plain)
