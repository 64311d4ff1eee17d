"""Input shapers on a MuJoCo mode: a mass on a spring whose far end is placed by the ideal
(kinematic) actuator, x'' = w^2 (x0 - x), x0 the shaped reference (ramped over each step by the ideal actuator).

The exact-solution tests (test_shaping.py) check the formulas; these check that they hold
in the simulator to the integrator's accuracy. At 1 Hz the impulses (0, 0.5 s, 1 s) fall on
the steps, so nothing is lost to the sampling and what is left is RK4's own phase error,
of order (w T)^4 w t: 1e-11 of the step at 1 ms, falling 16-fold when T halves.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.shaping import Shaper, shape_reference, zv, zvd
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.references import Ramp, Reference
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.run import simulate

OMEGA = 2 * math.pi  # the mode: 1 Hz
STEP_M = 0.1
CHAIN = ChainParams(
    name="one_mode", actuator_mass_kg=1.0, masses_kg=(1.0,), stiffnesses_n_per_m=(OMEGA**2,), actuator="ideal"
)


class Follow:
    """Places the actuator on the (shaped) reference: open loop."""

    def __init__(self, reference: Reference) -> None:
        self.reference = reference

    def reset(self) -> None:
        pass

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        return self.reference(t)[None, :]


def residual_ratio(shaper: Shaper | None, timestep_s: float) -> float:
    """Residual amplitude of the mass about its target, over the step, after the shaper ends."""
    reference = Reference((Ramp(STEP_M, 0.0, 0.0),))
    shaped = reference if shaper is None else shape_reference(reference, shaper)
    end = 0.0 if shaper is None else shaper.duration_s
    horizon = end + 3.0
    sim = SimulationParams(timestep_s=timestep_s)
    traj = simulate(plant_kind("chain"), CHAIN, Follow(shaped), shaped, horizon, sim)
    x = traj.truth["mass_x"][:, 0] - CHAIN.rest_x_m[0]
    after = traj.time_s >= end + 1.0  # two whole periods after the last impulse
    return float(np.abs(x[after] - STEP_M).max() / STEP_M)


def test_unshaped_step_rings_at_its_own_size() -> None:
    assert residual_ratio(None, 1e-3) == pytest.approx(1.0, abs=1e-2)  # undamped: the step's amplitude


def test_tuned_zv_leaves_no_residual_to_the_integrators_accuracy() -> None:
    """Tuned to the mode: the residual is RK4's error, below 1e-9 of the step and fourth
    order in T (2^4 = 16 when T halves; 12-20 allows the next term)."""
    coarse, fine = residual_ratio(zv(OMEGA), 1e-3), residual_ratio(zv(OMEGA), 5e-4)
    assert coarse < 1e-9
    assert 12 < coarse / fine < 20


def test_tuned_zvd_cancels_even_the_integrators_error() -> None:
    """ZVD's second zero also cancels the first-order effect of a frequency error, RK4's
    included: round-off only (1e-12 of the step), at both steps."""
    assert residual_ratio(zvd(OMEGA), 1e-3) < 1e-12
    assert residual_ratio(zvd(OMEGA), 5e-4) < 1e-12


@pytest.mark.parametrize(("design", "power"), [(zv, 1), (zvd, 2)])
def test_mistuned_shaper_follows_the_closed_form(design, power: int) -> None:  # type: ignore[no-untyped-def]
    """Designed for wn = w / 0.8: the residual is |cos(pi w / 2 wn)| (ZV), its square (ZVD).

    The ideal actuator ramps over each period (actuators/kinematic.py): within a step it
    stands at the mean of the last two commands, so each impulse of the shaper arrives as
    two half-impulses one step T apart, whose residual is |cos(w T / 2)| of one impulse's;
    and the ringing is delayed by T / 2, so its 1 Hz peaks fall half a step from the 0.5 ms
    samples, where the sampled maximum is another cos(w T / 2) of the peak. The impulses
    (0.4 s apart) land on the steps, so beyond these two exact factors only RK4's error is
    left (measured 1e-11 relative; allowed 1e-9 absolute)."""
    ratio, step = 0.8, 5e-4
    expected = abs(math.cos(math.pi * ratio / 2)) ** power * math.cos(OMEGA * step / 2) ** 2
    assert residual_ratio(design(OMEGA / ratio), step) == pytest.approx(expected, abs=1e-9)
