"""The ORACLE LQR: its Riccati solution, its gain, and the loop it closes on a small
free-floating plant (two masses joined by a spring, pushed on the first), in numpy."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from wbc_mujoco.analysis.stability import close_loop
from wbc_mujoco.controllers.lqr import LqrOracle, dare_residual, lqr_gain, solve_dare
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sensing.oracle import OracleObservation

M1, M2, K_SPRING, C_SPRING = 50.0, 0.2, 7000.0, 0.5  # a bus and one appendage mass (Table 1 scale)
PERIOD_S = 1e-3


def two_mass_plant(damping: float = C_SPRING) -> tuple[np.ndarray, np.ndarray]:
    """Exact ZOH of (x1, x2, v1, v2): m1 x1'' = u - k (x1 - x2) - c (v1 - v2), m2 x2'' = -(...)."""
    ac = np.zeros((4, 4))
    ac[0, 2] = ac[1, 3] = 1.0
    spring = np.array([[-K_SPRING, K_SPRING], [K_SPRING, -K_SPRING]])
    dash = np.array([[-damping, damping], [damping, -damping]])
    minv = np.diag([1 / M1, 1 / M2])
    ac[2:, :2], ac[2:, 2:] = minv @ spring, minv @ dash
    bc = np.array([[0.0], [0.0], [1 / M1], [0.0]])
    aug = np.zeros((5, 5))
    aug[:4, :4], aug[:4, 4:] = ac, bc
    e = scipy.linalg.expm(aug * PERIOD_S)  # [[Phi, Gamma], [0, 1]]: the exact hold
    return e[:4, :4], e[:4, 4:]


Q = np.diag([1e4, 1e4, 1e2, 1e2])  # position errors matter most; the rigid mode is in x1, x2
R = np.array([[1e-4]])


@pytest.mark.parametrize("damping", [C_SPRING, 0.0])
def test_riccati_solution_and_gain(damping: float) -> None:
    phi, gamma = two_mass_plant(damping)
    p = solve_dare(phi, gamma, Q, R)
    # The relative residual is round-off of products of P (|P| ~ 1e7) by Phi, Gamma: 1e-9 is
    # the brief's bound, ~1e3 x the double-precision level of these products.
    assert dare_residual(p, phi, gamma, Q, R) < 1e-9
    reference = scipy.linalg.solve_discrete_are(phi, gamma, Q, R)  # Schur method, independent
    assert np.linalg.norm(p - reference) < 1e-9 * np.linalg.norm(reference)
    k, p2 = lqr_gain(phi, gamma, Q, R)
    assert np.array_equal(p, p2)
    k_ref = np.linalg.solve(R + gamma.T @ reference @ gamma, gamma.T @ reference @ phi)
    assert np.linalg.norm(k - k_ref) < 1e-8 * np.linalg.norm(k_ref)  # condition of R + G'PG ~ 10
    assert np.max(np.abs(np.linalg.eigvals(phi - gamma @ k))) < 1.0  # stabilising


def full_state(qpos: np.ndarray, qvel: np.ndarray) -> OracleObservation:
    """What the ORACLE path hands the controller; the bus-sensor fields are unused here."""
    b = qpos.shape[0]
    zero = np.zeros((b, 1))
    return OracleObservation(zero, zero, zero, None, zero, qpos=qpos, qvel=qvel)


def run(oracle: LqrOracle, phi: np.ndarray, gamma: np.ndarray, x0: np.ndarray, steps: int) -> tuple:
    """Drive the plant through the oracle's own calls; (steps + 1, B, 4) states and (steps, B, 1) commands."""
    xs, us, x = [x0], [], x0
    for k in range(steps):
        u = oracle(k * PERIOD_S, full_state(x[:, :2], x[:, 2:]))
        x = x @ phi.T + u @ gamma.T
        xs.append(x)
        us.append(u)
    return np.array(xs), np.array(us)


def test_simulated_loop_decays_by_the_closed_loop_eigenvalues() -> None:
    phi, gamma = two_mass_plant()
    k, p = lqr_gain(phi, gamma, Q, R)
    oracle = LqrOracle(k, qpos_target=np.zeros(2))
    rng = np.random.default_rng(4)
    x0 = rng.normal(size=(3, 4)) * np.array([0.1, 0.1, 0.01, 0.01])
    steps = 3000
    xs, us = run(oracle, phi, gamma, x0, steps)
    lam, right = np.linalg.eig(phi - gamma @ k)
    left = np.linalg.inv(right)  # rows: left eigenvectors, left @ right = I
    for j in (0, 1000, steps):  # every modal coordinate decays as lam^k, exactly
        assert np.allclose(xs[j] @ left.T, (x0 @ left.T) * lam**j, rtol=0, atol=1e-12)
    # the norm's late decay rate is that of the slowest eigenvalue (log |lam| per step)
    slow = np.max(np.abs(lam))
    rate = np.log(np.linalg.norm(xs[steps]) / np.linalg.norm(xs[steps - 1000])) / 1000
    assert abs(rate - np.log(slow)) < 0.05 * abs(np.log(slow))  # the second mode still adds a little
    # the cost actually paid equals x0' P x0 (what is left after 3000 steps is < 1e-12 of it)
    paid = np.einsum("kbi,ij,kbj->b", xs[:-1], Q, xs[:-1]) + np.einsum("kbi,ij,kbj->b", us, R, us)
    assert np.allclose(paid, np.einsum("bi,ij,bj->b", x0, p, x0), rtol=1e-9, atol=0)
    # and it is the minimum: a gain 1 % off pays more
    xs_off, us_off = run(LqrOracle(1.01 * k, np.zeros(2)), phi, gamma, x0, steps)
    paid_off = np.einsum("kbi,ij,kbj->b", xs_off[:-1], Q, xs_off[:-1]) + np.einsum("kbi,ij,kbj->b", us_off, R, us_off)
    assert np.all(paid_off > paid)


def test_target_and_linear_form() -> None:
    """The loop settles on a translated target (both masses moved by d: an equilibrium, the spring
    unstretched), and its linear form closed with the plant has the eigenvalues of Phi - Gamma K."""
    phi, gamma = two_mass_plant()
    k, _ = lqr_gain(phi, gamma, Q, R)
    d = 0.3
    oracle = LqrOracle(k, qpos_target=np.array([d, d]))
    xs, _ = run(oracle, phi, gamma, np.zeros((1, 4)), 4000)
    assert np.allclose(xs[-1, 0], [d, d, 0, 0], rtol=0, atol=1e-9)
    # plant state (qpos, qvel, held command), as the stability analysis builds it
    phi3 = np.zeros((5, 5))
    phi3[:4, :4] = phi
    gamma3 = np.vstack([gamma, [[1.0]]])
    h = np.eye(4, 5)  # the truth channel reads (qpos, qvel)
    form = oracle.linear_form(PERIOD_S)
    cl = close_loop(phi3, gamma3, h, form.A, form.B, form.C, form.D)
    got = np.sort_complex(np.linalg.eigvals(cl))
    want = np.sort_complex(np.append(np.linalg.eigvals(phi - gamma @ k), 0.0))  # + the held command
    assert np.allclose(got, want, rtol=0, atol=1e-10)


def test_unstabilisable_plant_and_bad_weights_are_refused() -> None:
    phi, gamma = two_mass_plant()
    with pytest.raises(ParameterError, match="stabilisable"):
        solve_dare(phi, np.zeros_like(gamma), Q, R)  # the rigid mode cannot be moved
    with pytest.raises(ParameterError) as info:
        solve_dare(phi, gamma, -Q, np.zeros((1, 1)))
    assert {p.field for p in info.value.problems} == {"q", "r"}
    with pytest.raises(ParameterError, match="gamma"):
        solve_dare(phi, gamma[:3], Q, R)
    with pytest.raises(ParameterError, match="gain"):
        LqrOracle(np.zeros((1, 4)), qpos_target=np.zeros(2), qvel_target=np.zeros(3))
