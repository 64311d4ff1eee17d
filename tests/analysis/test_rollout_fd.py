"""The linearisation stepped in C (``analysis/rollout_fd.py``) against the reference: the
perturbed periods one by one in Python, each measurement read on its own (the algorithm as
it stood before the rollout, written out again here).

Both paths call ``mj_step`` on the same states with the same inputs, so the transition
matrices are expected bitwise equal (checked to 1e-12 relative: the bound on what a
different but equally valid order of the reader's sums could change); the eigenvalues are
then checked against the verdict's own stated error of each growth rate, which is what
"the same eigenvalues" means for an analysis that states its error.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.analysis.modes import modes_of
from wbc_mujoco.analysis.rollout_fd import Refused
from wbc_mujoco.analysis.stability import analyse, close_loop, scenario_plant
from wbc_mujoco.analysis.verdict import match_errors
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sensing.oracle import is_oracle

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
MATRIX_TOL = 1e-12  # relative to each matrix's largest entry


def reference_jacobians(plant: LinearisedPlant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Gamma, H column by column: each perturbed period stepped by ``_step`` and each
    measurement read on its own (``measure``), every column differenced (a delay state the
    period does not use differences to exactly zero)."""
    x0, u0, step = plant.x0, plant.u0, plant.fd_step
    n, nq, nu = x0.size, 2 * plant.nv, plant.nu
    phi, h = np.zeros((n, n)), np.empty((plant.layout.size, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = step
        phi[:nq, j] = plant._difference(plant._step(x0 + e, u0), plant._step(x0 - e, u0)) / (2 * step)
        h[:, j] = (plant.measure(x0 + e) - plant.measure(x0 - e)) / (2 * step)
    for i in range(1, plant.lag + 1):
        phi[nq + i * nu : nq + (i + 1) * nu, nq + (i - 1) * nu : nq + i * nu] = np.eye(nu)
    gamma = np.zeros((n, nu))
    for j in range(nu):
        e = np.zeros(nu)
        e[j] = step
        if plant.lag == 0:
            gamma[:nq, j] = plant._difference(plant._step(x0, u0 + e), plant._step(x0, u0 - e)) / (2 * step)
        gamma[nq + j, j] = ((u0 + e) - (u0 - e))[j] / (2 * step)  # the held command <- u
    return phi, gamma, h


def delayed_chain() -> Scenario:
    """Fig. 1's chain with a 4-step period and a 6-step delay: lag 1, split 2 (the two-part
    rollout), on the kinematic ramp actuator."""
    s = load_scenario(SCENARIOS / "fig01_ideal_actuator.toml")
    sim = dataclasses.replace(s.simulation, control_period_steps=4, computation_delay_steps=6)
    return dataclasses.replace(s, simulation=sim)


CASES = {
    "chain": lambda: load_scenario(SCENARIOS / "fig01_ideal_actuator.toml"),
    "chain_delay_split": delayed_chain,
    "planar": lambda: load_scenario(SCENARIOS / "fig09_xy_translation.toml"),
    "six_dof": lambda: load_scenario(SCENARIOS / "fig09_3d.toml"),
    "hardware_delay": lambda: load_scenario(SCENARIOS / "fig09_flight_like.toml"),
    "wheel": lambda: load_scenario(SCENARIOS / "fig11_reaction_wheel.toml"),
    "oracle": lambda: load_scenario(SCENARIOS / "fig09_lqr_oracle.toml"),
}


@pytest.mark.parametrize("case", ["chain", "chain_delay_split", "planar", "hardware_delay", "wheel", "oracle"])
@pytest.mark.slow
def test_the_rollout_gives_the_reference_matrices(case: str) -> None:
    scenario = CASES[case]()
    oracle = is_oracle(scenario.make_controller())
    fast = scenario_plant(scenario, oracle=oracle)
    got = fast.jacobians()
    assert fast.path == "rollout", fast.path_note
    expected = reference_jacobians(scenario_plant(scenario, oracle=oracle))
    for name, a, b in zip(("Phi", "Gamma", "H"), got, expected, strict=True):
        scale = max(float(np.abs(b).max()), 1.0)
        assert np.abs(a - b).max() <= MATRIX_TOL * scale, name


@pytest.mark.parametrize("case", ["chain", "planar", "six_dof", "hardware_delay"])
@pytest.mark.slow
def test_the_eigenvalues_agree_within_the_verdicts_stated_error(case: str) -> None:
    """Every growth rate of the new analysis is the reference loop's to within the error the
    verdict states for it (with a floor of 1e-12 1/s for modes stated exact)."""
    scenario = CASES[case]()
    controller = scenario.make_controller()
    cache.clear()
    result = analyse(scenario, controller=controller)
    assert result is not None and result.judged
    plant = scenario_plant(scenario, oracle=is_oracle(controller))
    phi, gamma, h = reference_jacobians(plant)
    form = controller.linear_form(scenario.simulation.control_period_s, plant.layout, plant.measure_observation())
    reference = modes_of(close_loop(phi, gamma, h, form.A, form.B, form.C, form.D), result.period_s)
    spread = match_errors(result.judged, [reference.live_modes()])
    for mode, diff in zip(result.judged, spread, strict=True):
        assert diff <= max(mode.growth_rate_error_per_s, 1e-12), (mode, diff)  # type: ignore[type-var]


class _ReadsMidPeriod:
    """Ideal motors whose second half-period force depends on the velocity reached at half
    period: inputs a recorded schedule cannot hold, so the rollout must be refused."""

    exact_work = False

    def bind(self, plant: object) -> None:
        self._ctrl, self._qvel = plant.ctrl, plant.qvel  # type: ignore[attr-defined]

    def reset(self, seeds: np.ndarray | None = None) -> None:
        pass

    def drive(self, command: np.ndarray, obs: object, period_steps: int) -> Iterator[int]:
        self._ctrl[:] = command
        yield period_steps // 2
        self._ctrl[:] = command - 50.0 * self._qvel[:, : command.shape[1]]
        yield period_steps - period_steps // 2

    def delivered(self) -> None:
        return None


def test_an_actuator_that_reads_the_state_within_the_period_is_refused_by_name() -> None:
    """The nominal period rolled out differs from mj_step's: ``auto`` falls back to the Python
    path and says why; ``rollout`` asked for explicitly raises."""
    scenario = load_scenario(SCENARIOS / "fig09_xy_translation.toml")
    sim = dataclasses.replace(scenario.simulation, control_period_steps=4)
    scenario = dataclasses.replace(scenario, simulation=sim)

    def plant(path: str) -> LinearisedPlant:
        p = scenario_plant(scenario)
        return LinearisedPlant(
            p.model, p.read, p.layout, p.qpos_eq, p.u0, 4, _ReadsMidPeriod(), fd_step=p.fd_step, path=path
        )

    auto = plant("auto")
    got = auto.jacobians()
    assert auto.path == "python" and "_ReadsMidPeriod" in (auto.path_note or "")
    expected = reference_jacobians(plant("python"))
    assert all(np.array_equal(a, b) for a, b in zip(got, expected, strict=True))
    with pytest.raises(Refused, match="_ReadsMidPeriod"):
        plant("rollout").jacobians()
    with pytest.raises(ParameterError, match="path"):
        plant("fast")
