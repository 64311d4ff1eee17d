"""The kinematic (ideal) actuator of Fig. 1 against the momentum argument of Eq. 8, and the
linearisation against the stepping it describes.

Eq. 8 at rest: x0 = r - (1/Z) int f0 dt, and the chain's momentum is int f0 dt (f0 is the only
force on it), zero at rest: so x0 -> r exactly. What the controller integrates is the
trapezoid of f0 over the samples; the final error is (trapezoid - momentum) / Z plus what
still rings at the horizon.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import SCENARIOS, fastest_engine

from wbc_mujoco.actuators.kinematic import KinematicActuator
from wbc_mujoco.analysis.stability import scenario_plant
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.chain.kind import Chain
from wbc_mujoco.plants.chain.metrics import chain_metrics
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import run_scenario

K1, R, Z = 10.0, 1.0, math.sqrt(10.0)  # Fig. 1: k1 = 10 N/m, 1 m move, Z = sqrt(k1 m1)
HORIZON_S = 60.0  # the slowest mode (-0.335 1/s) leaves 2 % x e^(-0.335 x 56) ~ 1e-10 m by then


def _fig01(dt: float, horizon_s: float = HORIZON_S) -> Scenario:
    base = load_scenario(SCENARIOS / "fig01_ideal_actuator.toml")
    sim = dataclasses.replace(base.simulation, timestep_s=dt)
    return dataclasses.replace(base, horizon_s=horizon_s, simulation=sim)


@pytest.mark.parametrize("dt", [1e-3, 2e-3])
def test_the_ideal_actuator_ends_at_the_reference(dt: float) -> None:
    """Moving continuously within the period, the actuator's f0 is continuous, its trapezoid
    is the momentum to O(dt^2) end terms that vanish at rest: every point ends within 1e-6 m
    (what remains is the physical transient at 60 s, ~1e-10 m, the same at both steps)."""
    m = chain_metrics(run_scenario(_fig01(dt), engine=fastest_engine())).as_dict()
    for point in ("actuator", "m1", "m2"):
        assert m[point]["final_error_m"] < 1e-6, point
    assert abs(m["f0_impulse_ns"]) < 1e-6 * Z  # x0 error = int f0 dt / Z
    assert m["actuator"]["final_error_m"] == pytest.approx(abs(m["f0_impulse_ns"]) / Z, rel=1e-2, abs=1e-12)


def test_the_error_does_not_halve_with_the_step() -> None:
    """A bias would halve with dt; the residual transient does not depend on it to first order."""
    errors = [
        chain_metrics(run_scenario(_fig01(dt), engine=fastest_engine())).points["actuator"].final_error
        for dt in (2e-3, 1e-3)
    ]
    assert errors[0] / errors[1] == pytest.approx(1.0, abs=0.3)


@pytest.mark.slow
def test_a_jumping_actuator_has_the_first_order_bias(monkeypatch: pytest.MonkeyPatch) -> None:
    """motion = "hold" (jump to c_k at t_k): f0 jumps by k1 (c_k - c_(k-1)) at every sample and
    the trapezoid misses half of each: int f0 dt is off by dt k1 r / 2, and x0 by dt k1 r / (2 Z)
    (1.58 mm at 1 ms), first order in the step. The transient adds ~1e-10 m."""
    monkeypatch.setattr(Chain, "actuator", lambda self, params: KinematicActuator(motion="hold"))
    for dt in (1e-3, 2e-3):
        m = chain_metrics(run_scenario(_fig01(dt))).as_dict()
        assert m["actuator"]["final_error_m"] == pytest.approx(dt * K1 * R / (2 * Z), rel=0.01)


def test_the_linearisation_steps_a_period_as_the_session_does() -> None:
    """One period from a perturbed state (the held command: where the actuator was left) under
    a new command, stepped by the session's plant (split stepping, one yield per physics step)
    and predicted by the analysis' Phi x + Gamma u: the chain is linear, so they agree to the
    differences' accuracy (1e-9 of the perturbation), two physics steps per period included."""
    base = load_scenario(SCENARIOS / "fig01_ideal_actuator.toml")
    for steps in (1, 2):
        sc = dataclasses.replace(base, simulation=dataclasses.replace(base.simulation, control_period_steps=steps))
        lp = scenario_plant(sc)
        phi, gamma, _ = lp.jacobians()
        plant = SinglePlant(lp.model)
        actuator = KinematicActuator()
        actuator.bind(plant)
        rng = np.random.default_rng(steps)
        x = rng.normal(size=phi.shape[0]) * 1e-3
        du = rng.normal(size=1) * 1e-3
        nv = lp.model.nv
        plant.data.qpos[:] = lp.qpos_eq + x[:nv]
        plant.data.qvel[:] = x[nv : 2 * nv]
        plant.data.mocap_pos[0, 0] = lp.u0[0] + x[-1]
        plant.sense()
        for n in actuator.drive((lp.u0 + du)[None, :], None, steps):  # type: ignore[arg-type]
            plant.advance(n)
        got = np.concatenate([plant.data.qpos - lp.qpos_eq, plant.data.qvel])
        want = (phi @ x + gamma @ du)[: 2 * nv]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(x).max())
        assert plant.data.mocap_pos[0, 0] == lp.u0[0] + du[0]  # it ends the period at the command


def test_the_ramp_places_each_step_at_its_mean_position() -> None:
    """From 0 to 1 over 4 physics steps: 1/8, 3/8, 5/8, 7/8, then 1 for the sensors."""
    plant = SinglePlant(_fig01(1e-3).plant_kind.compile(_fig01(1e-3).plant, _fig01(1e-3).simulation))
    actuator = KinematicActuator()
    actuator.bind(plant)
    seen = []
    for n in actuator.drive(np.ones((1, 1)), None, 4):  # type: ignore[arg-type]
        seen.append((n, float(plant.data.mocap_pos[0, 0])))
    assert seen == [(1, 0.125), (1, 0.375), (1, 0.625), (1, 0.875)]
    assert plant.data.mocap_pos[0, 0] == 1.0
    with pytest.raises(ParameterError, match="motion"):
        KinematicActuator(motion="teleport")
