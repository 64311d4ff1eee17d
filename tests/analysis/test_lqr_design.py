"""The ORACLE LQR designed from the plant's own linearisation: its gain is the Riccati
solution's (own residual, and scipy's independent Schur solver), the closed loop it makes
is the one designed (block triangular on the uncontrollable modes), and the simulated
MuJoCo loop evolves by exactly those closed-loop poles."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg

from wbc_mujoco.analysis.lqr_design import LqrDesign, design_lqr, weight_matrices
from wbc_mujoco.analysis.stability import closed_loop_matrix
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.lqr import LqrWeights
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.plants.planar.baselines import PlanarLqrOracleSpec
from wbc_mujoco.plants.planar.params import SpacecraftParams
from wbc_mujoco.references import Constant, Reference
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import make_session

WEIGHTS = LqrWeights(position_m=0.5, velocity_m_per_s=0.01, force_n=1.0)
CHAIN_SIM = SimulationParams(timestep_s=0.005)
TABLE1_SIM = SimulationParams()


def _chain() -> tuple[object, ChainParams, LqrDesign]:
    kind, params = plant_kind("chain"), ChainParams(actuator_mass_kg=50.0)
    return kind, params, design_lqr(kind, params, CHAIN_SIM, Reference((Constant(0.0),)), WEIGHTS)


def _table1() -> tuple[object, SpacecraftParams, LqrDesign]:
    kind, params = plant_kind("spacecraft"), SpacecraftParams()
    return kind, params, design_lqr(kind, params, TABLE1_SIM, Reference((Constant(0.0),) * 3), WEIGHTS)


def test_chain_gain_is_the_riccati_solutions() -> None:
    """A chain: every mode controllable, so the gain is the LQR gain of the whole linearised
    plant, K = (R + G'PG)^-1 G'P Phi, P from scipy's Schur-method DARE (independent of the
    doubling used here). Residual: round-off of products of P (|P| ~ 1e6): 1e-9."""
    kind, params, design = _chain()
    assert design.uncontrollable == 0
    assert design.residual < 1e-9
    model = kind.compile(params, CHAIN_SIM)  # type: ignore[attr-defined]
    q, r = weight_matrices(WEIGHTS, model)
    p = scipy.linalg.solve_discrete_are(design.phi_r, design.gamma_r, q, r)
    k = np.linalg.solve(r + design.gamma_r.T @ p @ design.gamma_r, design.gamma_r.T @ p @ design.phi_r)
    assert np.linalg.norm(design.gain - k) < 1e-7 * np.linalg.norm(k)  # cond(R + G'PG) ~ 1e2
    assert np.max(np.abs(np.linalg.eigvals(design.phi_r - design.gamma_r @ design.gain))) < 1.0


def test_table1_gain_on_the_controllable_modes() -> None:
    """Table 1: 20 states no bus input reaches (10 modes, by the lattice's symmetry; the count
    itself is checked against the independent lattice in test_modes.py). The DARE of the
    rest is solved to its own relative residual: 1e-8 (|P| ~ 4e13 over weakly controllable
    40-75 Hz modes; measured 7e-9). scipy's Schur method reaches only 2e-6 on this problem,
    and its gain agrees with ours to what that leaves (measured 1e-3; allowed 1e-2). The
    closed loop is block triangular: its eigenvalues are those of the designed loop and of
    the untouched modes (1e-9), the designed ones inside the unit circle."""
    from wbc_mujoco.controllers.lqr import dare_residual

    _, _, design = _table1()
    assert design.uncontrollable == 20
    assert design.residual < 1e-8
    p = scipy.linalg.solve_discrete_are(design.phi_s, design.gamma_s, design.q_s, design.r)
    assert design.residual < dare_residual(p, design.phi_s, design.gamma_s, design.q_s, design.r)
    gs = design.gamma_s
    k_ref = np.linalg.solve(design.r + gs.T @ p @ gs, gs.T @ p @ design.phi_s)
    assert np.linalg.norm(design.gain @ design.basis_s - k_ref) < 1e-2 * np.linalg.norm(k_ref)
    full = np.linalg.eigvals(design.phi_r - design.gamma_r @ design.gain)
    k_s = design.gain @ design.basis_s
    designed = np.linalg.eigvals(design.phi_s - design.gamma_s @ k_s)
    assert np.max(np.abs(designed)) < 1.0
    rest = np.sort_complex(full)
    union = np.sort_complex(np.concatenate([designed, _u_block_eigenvalues(design)]))
    assert np.allclose(rest, union, rtol=0, atol=1e-9)


def _u_block_eigenvalues(design: LqrDesign) -> np.ndarray:
    """Eigenvalues of Phi_r on the complement of S (the uncontrollable modes): with the
    orthonormal basis of S completed, the lower-right block of the similar matrix."""
    n = design.phi_r.shape[0]
    q, _ = np.linalg.qr(
        np.hstack([design.basis_s, np.random.default_rng(0).normal(size=(n, n - design.basis_s.shape[1]))])
    )
    t = np.hstack([design.basis_s, q[:, design.basis_s.shape[1] :]])
    similar = np.linalg.solve(t, design.phi_r - design.gamma_r @ design.gain) @ t
    k = design.basis_s.shape[1]
    return np.linalg.eigvals(similar[k:, k:])


def _simulate_from(
    kind: object, params: object, sim: SimulationParams, design: LqrDesign, dx: np.ndarray, steps: int
) -> np.ndarray:
    """(steps + 1, 2 nv) the deviation of the MuJoCo loop's state from the target, started at dx."""
    model = kind.compile(params, sim)  # type: ignore[attr-defined]
    plant = SinglePlant(model)
    nv = model.nv
    plant.data.qpos[:] = model.qpos0 + dx[:nv]
    plant.data.qvel[:] = dx[nv:]
    session = make_session(kind, params, model, plant, (steps + 1) * sim.control_period_s, sim, oracle=True)  # type: ignore[arg-type]
    obs = session.reset()  # the first reset keeps the state it is given
    out = [np.concatenate([obs.qpos[0], obs.qvel[0]]) - np.concatenate([model.qpos0, np.zeros(nv)])]  # type: ignore[attr-defined]
    for k in range(steps):
        obs = session.step(design.oracle(k * sim.control_period_s, obs))
        out.append(np.concatenate([obs.qpos[0], obs.qvel[0]]) - np.concatenate([model.qpos0, np.zeros(nv)]))  # type: ignore[attr-defined]
    return np.array(out)


# (start size, tolerance on the modal coordinates over 400 steps, of the largest at the start):
# the chain's 1-D springs are linear, its A exact to 1e-10, cond(V) 11: measured 2e-9. A lattice
# spring turned by d stretches by d^2 / 2l (nonlinear to d / l) and a 1 m structure rounds its
# forces at 1e-15 m/s a step, so 1e-8 m balances the two; what is left is A's own finite-
# difference error, 1e-9 of the stiff lattice's entries, times k = 400 steps and cond(V) = 5.5e3:
# measured 2.5e-6 whatever the start's size (1e-9 to 3e-8 m).
SIMULATED = {"chain": (1e-6, 1e-7), "table1": (1e-8, 1e-5)}


@pytest.mark.parametrize("which", ["chain", "table1"])
def test_simulated_loop_moves_by_the_designed_poles(which: str) -> None:
    """Started off its target, the MuJoCo loop with the oracle's own calls: every modal
    coordinate of the designed closed loop A = Phi_r - Gamma_r K evolves as lambda^k, so the
    simulated loop's poles are the design's."""
    kind, params, design = _chain() if which == "chain" else _table1()
    sim = CHAIN_SIM if which == "chain" else TABLE1_SIM
    size, tolerance = SIMULATED[which]
    n = design.phi_r.shape[0]
    dx = size * np.random.default_rng(7).normal(size=n)
    steps = 400
    traj = _simulate_from(kind, params, sim, design, dx, steps)
    lam, v = np.linalg.eig(design.phi_r - design.gamma_r @ design.gain)
    w = np.linalg.inv(v)
    start = w @ traj[0]
    scale = np.abs(start).max()
    for k in (1, 100, steps):
        assert np.allclose(w @ traj[k], start * lam**k, rtol=0, atol=tolerance * scale)


def test_the_stability_analysis_sees_the_designed_loop(fig09: Scenario) -> None:
    """Closed through the ORACLE layout (the ground truth appended to the measurement), the
    analysis finds eig(Phi_r - Gamma_r K) and, for the held command, zeros (1e-8: two
    independent finite-difference linearisations of the same plant)."""
    hold = Reference((Constant(0.0),) * 3)
    scenario = dataclasses.replace(fig09, controller=PlanarLqrOracleSpec(**dataclasses.asdict(WEIGHTS)), reference=hold)
    _, _, design = _table1()
    matrix, _ = closed_loop_matrix(scenario, design.oracle)
    analysed = np.linalg.eigvals(matrix)
    expected = np.concatenate([np.linalg.eigvals(design.phi_r - design.gamma_r @ design.gain), np.zeros(3)])
    assert np.allclose(np.sort_complex(analysed), np.sort_complex(expected), rtol=0, atol=1e-8)
