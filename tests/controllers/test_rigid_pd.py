"""The rigid-body PD against the theory of its own design, on a sampled rigid body.

The plant is the rigid spacecraft written in numpy, one double integrator m q'' = u per
axis (m = M, M, J), discretised exactly under a zero-order hold, in the state the
stability analysis uses: (qpos, qvel, held command).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from wbc_mujoco.analysis.stability import close_loop
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.controllers.rigid_pd import RigidBody, RigidPd, RigidPdGains, rigid_body_about_com
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Constant, Ramp, Reference
from wbc_mujoco.sensing.observation import Observation

BODY = RigidBody(mass_kg=54.0, inertia_kgm2=3.07)  # Table 1 frozen rigid (see docs/baselines.md)
WN = (2.0, 3.0, 5.0)  # rad/s per axis
ZETA = (0.7, 0.5, 0.9)
LAYOUT = Layout(3, moment_bus=True)


def zoh_rigid_plant(masses: tuple[float, ...], period_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Gamma, H of the exact ZOH double integrators on (q, v, held u); y = LAYOUT vector."""
    n, T = len(masses), period_s
    inv_m = np.diag(1.0 / np.array(masses))
    phi = np.zeros((3 * n, 3 * n))
    phi[:n, :n] = np.eye(n)
    phi[:n, n : 2 * n] = T * np.eye(n)
    phi[n : 2 * n, n : 2 * n] = np.eye(n)
    gamma = np.vstack([0.5 * T**2 * inv_m, T * inv_m, np.eye(n)])  # q += T^2/2m u, v += T/m u, held = u
    h = np.zeros((LAYOUT.size, 3 * n))
    h[:n, :n] = np.eye(n)  # position
    h[n : 2 * n, 2 * n :] = np.eye(n)  # applied = the held command; no interface load on a rigid body
    return phi, gamma, h


def design_poles() -> np.ndarray:
    """(3,) the upper continuous design pole per axis, wn (-zeta + j sqrt(1 - zeta^2))."""
    wn, z = np.array(WN), np.array(ZETA)
    return wn * (-z + 1j * np.sqrt(1 - z**2))


def first_order_shift(s: np.ndarray, kp: np.ndarray, kd: np.ndarray, m: np.ndarray) -> np.ndarray:
    """delta1 of ln(z)/T = s + delta1 T + O(T^2): the hold and the backward difference each lag
    T/2, so m l^2 + Kp (1 - l T/2) + Kd l (1 - l T) = 0 to first order; perturbing about s gives
    delta1 (2 m s + Kd) = Kp s / 2 + Kd s^2."""
    return s * (kp / 2 + kd * s) / (2 * m * s + kd)


def closed_loop(pd: RigidPd, period_s: float) -> np.ndarray:
    phi, gamma, h = zoh_rigid_plant(BODY.axis_inertias, period_s)
    form = pd.linear_form(period_s, LAYOUT)
    return close_loop(phi, gamma, h, form.A, form.B, form.C, form.D)


def make_pd(**kwargs: object) -> RigidPd:
    gains = RigidPdGains.pole_placement(BODY, WN, ZETA, **kwargs)
    return RigidPd(gains, Reference((Constant(0.0), Constant(0.0), Constant(0.0))))


def test_pole_placement_puts_the_continuous_poles_where_asked() -> None:
    gains = RigidPdGains.pole_placement(BODY, WN, ZETA)
    for m, kp, kd, s in zip(BODY.axis_inertias, gains.kp, gains.kd, design_poles(), strict=True):
        roots = np.roots([m, kd, kp])
        assert np.min(np.abs(roots - s)) < 1e-12 * abs(s)  # a quadratic's roots: round-off only


def axis_eigenvalues(cl: np.ndarray, i: int) -> np.ndarray:
    """Eigenvalues of axis i alone: the loop is decoupled, so its block is exact, and poles of
    different axes that happen to lie close cannot be mistaken for one another."""
    plant = [i, 3 + i, 6 + i]  # q_i, v_i, held u_i
    ctrl = [9 + 2 * i, 10 + 2 * i]  # the PD's (q, q') of axis i
    idx = plant + ctrl
    return np.linalg.eigvals(cl[np.ix_(idx, idx)])


def test_discrete_poles_are_exp_sT_shifted_by_the_first_order_term() -> None:
    """ln(z)/T = s + delta1 T + R(T): the shift is first order, delta1 is the derived one
    (R(T) is second order: it quarters when T halves; a wrong delta1 leaves R first order),
    and the derivative adds one fast pole at zeta wn T (the small root of the cubic
    z (z-1)^2 + T^2/2m (z+1)(Kp z + Kd (z-1)/T) = 0) and two exact zeros (copied q, held u)."""
    pd = make_pd()
    s = design_poles()
    shift = first_order_shift(s, np.array(pd.gains.kp), np.array(pd.gains.kd), np.array(BODY.axis_inertias))
    for i in range(3):
        remainders = []
        for period_s in (2e-3, 1e-3):
            z = axis_eigenvalues(closed_loop(pd, period_s), i)
            zi = z[np.argmin(np.abs(z - np.exp(s[i] * period_s)))]
            lam = np.log(zi) / period_s
            # O(T): the pole moves by |delta1| T (1.05: room for the O(T^2) rest, at wn T <= 1e-2)
            assert abs(lam - s[i]) < 1.05 * abs(shift[i]) * period_s
            remainders.append(abs(lam - s[i] - shift[i] * period_s))
            rest = np.sort(np.abs(z[np.abs(z - 1) > 0.5]))
            assert rest.size == 3 and np.all(rest[:2] < 1e-12)  # exact zeros, up to round-off
            # the cubic is z^3 + (a + b - 2) z^2 + (1 + b) z - a, a = zeta wn T, b = (wn T)^2 / 2:
            # its small root is a + 2 a^2 + O(T^3) (coefficients of the T^3 rest below 10)
            a = ZETA[i] * WN[i] * period_s
            assert abs(rest[2] - a - 2 * a**2) < 10 * (WN[i] * period_s) ** 3
        assert 3.6 < remainders[0] / remainders[1] < 4.4  # second order: 4 + O(T)


def test_filtered_derivative_converges_to_the_continuous_third_order_loop() -> None:
    """With tau > 0 the continuous loop is tau m s^3 + m s^2 + (Kd + Kp tau) s + Kp = 0; the
    discrete poles approach exp(s T) of all three roots, the error halving with T. (theta at
    zeta = 0.5 here: at 0.9 two real roots nearly coincide and the first-order term grows.)"""
    tau = 0.02
    gains = RigidPdGains.pole_placement(BODY, WN, (0.7, 0.5, 0.5), derivative_filter_s=tau)
    pd = RigidPd(gains, Reference((Constant(0.0), Constant(0.0), Constant(0.0))))
    for i, (m, kp, kd) in enumerate(zip(BODY.axis_inertias, pd.gains.kp, pd.gains.kd, strict=True)):
        errors = []
        for period_s in (2e-3, 1e-3):
            z = axis_eigenvalues(closed_loop(pd, period_s), i)
            err = 0.0
            for s in np.roots([tau * m, m, kd + kp * tau, kp]):
                zi = z[np.argmin(np.abs(z - np.exp(s * period_s)))]
                err = max(err, abs(np.log(zi) / period_s - s) / abs(s))
            errors.append(err)
        # backward Euler moves the filter pole -1/tau by T/(2 tau) of itself (ln(1 + T/tau)/T);
        # the loop couples it to the others: allow T/tau (5 % at T = 1e-3)
        assert errors[1] < 1e-3 / tau
        assert 1.8 < errors[0] / errors[1] < 2.2  # first-order convergence (2 + O(T))


def simulate(pd: RigidPd, period_s: float, q0: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Run the controller's own __call__ on the numpy plant; (steps, B, 3) positions and commands."""
    phi, gamma, _ = zoh_rigid_plant(BODY.axis_inertias, period_s)
    batch = q0.shape[0]
    x = np.concatenate([q0, np.zeros((batch, 6))], axis=1)
    qs, us = [], []
    pd.reset()
    for k in range(steps):
        obs = Observation(x[:, :3], x[:, 6:], np.zeros((batch, 3)), np.zeros(batch), np.zeros((batch, 2)))
        u = pd(k * period_s, obs)
        qs.append(x[:, :3].copy())
        us.append(u)
        x = x @ phi.T + u @ gamma.T
    return np.array(qs), np.array(us)


def test_runtime_law_is_its_linear_form() -> None:
    """The simulated offset response equals the closed-loop matrix's prediction, both from
    the same start (x_0, xi_(-1) = (q_0, 0): no previous sample, e' = 0)."""
    period_s, steps = 1e-2, 300
    pd = make_pd(derivative_filter_s=0.01)
    q0 = np.array([[1.0, -0.5, 0.2]])
    qs, _ = simulate(pd, period_s, q0, steps)
    cl = closed_loop(pd, period_s)
    state = np.zeros(cl.shape[0])
    state[:3] = q0[0]
    state[9::2] = q0[0]  # xi_(-1): q per axis (interleaved q, q'), q' = 0
    for k in range(steps):
        assert np.allclose(state[:3], qs[k, 0], rtol=0, atol=1e-12)  # round-off of 300 products
        state = cl @ state


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_offset_response_follows_the_design_poles(axis: int) -> None:
    """q(t) = -e^(-zeta wn t) (cos wd t + zeta / sqrt(1-zeta^2) sin wd t) for q(0) = -1 at rest
    and r = 0; the sampled loop departs from it by O(T): the error halves with T."""
    wn, z = WN[axis], ZETA[axis]
    wd = wn * math.sqrt(1 - z**2)
    pd = make_pd()
    m = BODY.axis_inertias[axis]
    delta1 = abs(first_order_shift(design_poles()[axis], pd.gains.kp[axis], pd.gains.kd[axis], m))
    errs = []
    for period_s in (2e-3, 1e-3):
        steps = int(round(8 / (z * wn) / period_s))  # eight time constants
        q0 = np.zeros((1, 3))
        q0[0, axis] = -1.0
        qs, _ = simulate(pd, period_s, q0, steps)
        t = np.arange(steps) * period_s
        exact = -np.exp(-z * wn * t) * (np.cos(wd * t) + z / math.sqrt(1 - z**2) * np.sin(wd * t))
        errs.append(np.max(np.abs(qs[:, 0, axis] - exact)))
    # The mode, of amplitude 1/sqrt(1-zeta^2), moves by t |delta1| T e^(-zeta wn t), at most
    # |delta1| T / (e zeta wn); its residue moves by as much again (same order): factor 2.
    assert errs[0] < 2 * delta1 * 2e-3 / (math.e * z * wn * math.sqrt(1 - z**2))
    assert 1.8 < errs[0] / errs[1] < 2.2


def test_ramp_is_tracked_with_zero_steady_error() -> None:
    """Type 2 (two integrators in the plant) and r' differenced like q: the error of a ramp
    dies out. A derivative of the measurement alone (no r') would leave Kd a / Kp per axis."""
    period_s, slope = 1e-2, 0.1
    gains = RigidPdGains.pole_placement(BODY, WN, ZETA)
    ref = Reference(tuple(Ramp(slope * 100.0, 0.0, 100.0) for _ in range(3)))
    pd = RigidPd(gains, ref)
    qs, _ = simulate(pd, period_s, np.zeros((1, 3)), 3000)
    err = ref.sample(np.arange(3000) * period_s)[-1] - qs[-1, 0]
    # after 30 s the slowest transient, e^(-zeta wn t) with zeta wn = 1.4 /s, is e^-42
    assert np.all(np.abs(err) < 1e-9)
    assert min(gains.kd[i] * slope / gains.kp[i] for i in range(3)) > 1e-3  # what the test would catch


def test_saturation_clips_each_axis_and_batch_rows_are_independent() -> None:
    limit = (5.0, 5.0, 0.5)
    pd = make_pd(max_command=limit)
    q0 = np.array([[1.0, -2.0, 0.3], [0.0, 0.0, 0.0]])
    _, us = simulate(pd, 1e-2, q0, 200)
    assert np.all(np.abs(us) <= np.array(limit))
    assert np.any(np.abs(us[:, 0]) == np.array(limit))  # the limit is reached, so it is exercised
    assert np.all(us[:, 1] == 0.0)  # a row at rest on target stays there, whatever the other does
    single, _ = simulate(pd, 1e-2, q0[:1], 200)
    batch, _ = simulate(pd, 1e-2, q0, 200)
    assert np.allclose(single[:, 0], batch[:, 0], rtol=0, atol=1e-14)  # BLAS may round a batch differently
    assert np.array_equal(batch, simulate(pd, 1e-2, q0, 200)[0])  # reset() forgets everything: bit for bit


def test_rigid_body_about_com_is_the_reduced_mass_for_two_points() -> None:
    m1, m2, d = 3.0, 5.0, 2.0
    body = rigid_body_about_com(np.array([m1, m2]), np.array([[0.7, 1.0], [0.7 + d, 1.0]]), np.array([0.1, 0.2]))
    assert body.mass_kg == m1 + m2
    assert body.inertia_kgm2 == pytest.approx(0.3 + m1 * m2 / (m1 + m2) * d**2, rel=1e-14)


def test_bad_gains_report_every_problem() -> None:
    with pytest.raises(ParameterError) as info:
        RigidPdGains(kp=(1.0, -1.0, 1.0), kd=(1.0, 1.0), derivative_filter_s=-1.0)
    assert {p.field for p in info.value.problems} == {"kp[1]", "kd", "derivative_filter_s"}
    with pytest.raises(ParameterError, match="reference"):
        RigidPd(RigidPdGains.pole_placement(BODY, 1.0), Reference((Constant(0.0),)))


def offset_rigid_plant(
    mass: float, inertia: float, offset: tuple[float, float], theta: float, period_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Gamma, H of a planar rigid body whose mass centre sits at R(theta) c from the bus
    centre, pushed at the bus centre (force) and turned by a torque, linearised at rest at
    attitude theta, discretised exactly (ZOH) on (q, v, held u) with q the bus pose.

    Written from Newton-Euler alone: M (p_bus + R(theta) c)'' = F and J theta'' = tau + (p_bus -
    p_com) x F, i.e. tau - a x F with a = R(theta) c; linearised, p_bus'' = F / M - R'(theta) c theta''.
    """
    a = np.array(
        [
            math.cos(theta) * offset[0] - math.sin(theta) * offset[1],
            math.sin(theta) * offset[0] + math.cos(theta) * offset[1],
        ]
    )
    da = np.array([-a[1], a[0]])  # R'(theta) c
    acc = np.zeros((3, 3))  # accelerations of (x, y, theta) per unit (F_x, F_y, tau)
    acc[2] = np.array([a[1], -a[0], 1.0]) / inertia  # (tau - a x F) / J, a x F = a_x F_y - a_y F_x
    acc[:2] = np.eye(2, 3) / mass - np.outer(da, acc[2])
    cont = np.zeros((9, 9))
    cont[0:3, 3:6] = np.eye(3)
    cont[3:6, 6:9] = acc
    e = scipy.linalg.expm(cont * period_s)  # the held command is constant over the period
    phi = np.zeros((9, 9))
    phi[:6, :6] = e[:6, :6]
    gamma = np.vstack([e[:6, 6:9], np.eye(3)])
    h = np.zeros((LAYOUT.size, 9))
    h[:3, :3] = np.eye(3)
    h[3:6, 6:9] = np.eye(3)
    return phi, gamma, h


@pytest.mark.parametrize("theta", [0.0, 0.7])
def test_about_an_offset_mass_centre_the_loop_has_the_poles_of_its_tuning(theta: float) -> None:
    """A body whose mass centre is 0.3 m off the bus centre, under the PD about that centre:
    the closed loop has exactly the eigenvalues of the same PD on a body with no offset
    (decoupled double integrators, checked against theory above). Round-off of the 15 x 15
    eigenproblem: 1e-9. Without the a x F torque the loop would be coupled and move them."""
    offset, period_s = (0.3, -0.1), 1e-3
    body = RigidBody(mass_kg=BODY.mass_kg, inertia_kgm2=BODY.inertia_kgm2, com_offset_m=offset)
    gains = RigidPdGains.pole_placement(body, WN, ZETA)
    ref0 = Reference((Constant(0.0), Constant(0.0), Constant(theta)))
    pd = RigidPd(gains, ref0, com_offset_m=offset)
    at = Observation(np.array([[0.0, 0.0, theta]]), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1), np.zeros((1, 2)))
    form = pd.linear_form(period_s, LAYOUT, at)
    with_offset = np.linalg.eigvals(
        close_loop(
            *offset_rigid_plant(BODY.mass_kg, BODY.inertia_kgm2, offset, theta, period_s),
            form.A,
            form.B,
            form.C,
            form.D,
        )
    )
    plain = RigidPd(RigidPdGains.pole_placement(BODY, WN, ZETA), ref0)
    zero = plain.linear_form(period_s, LAYOUT)
    without = np.linalg.eigvals(
        close_loop(
            *offset_rigid_plant(BODY.mass_kg, BODY.inertia_kgm2, (0.0, 0.0), theta, period_s),
            zero.A,
            zero.B,
            zero.C,
            zero.D,
        )
    )
    assert np.allclose(np.sort_complex(with_offset), np.sort_complex(without), rtol=0, atol=1e-9)
    naive = RigidPd(gains, ref0).linear_form(period_s, LAYOUT)  # the same gains, about the bus centre
    coupled = np.linalg.eigvals(
        close_loop(
            *offset_rigid_plant(BODY.mass_kg, BODY.inertia_kgm2, offset, theta, period_s),
            naive.A,
            naive.B,
            naive.C,
            naive.D,
        )
    )
    assert np.max(np.abs(np.sort_complex(coupled) - np.sort_complex(without))) > 1e-4  # what the test would catch


def test_offset_law_runs_as_its_linear_form() -> None:
    """Small motions about rest: the controller's own calls (rotations and cross products
    included) against its linear form, on the offset body. Second-order terms of a 1e-6
    motion: 1e-12 relative; 1e-9 allowed for 400 steps of round-off."""
    offset, period_s, theta = (0.3, -0.1), 1e-3, 0.0
    body = RigidBody(mass_kg=BODY.mass_kg, inertia_kgm2=BODY.inertia_kgm2, com_offset_m=offset)
    pd = RigidPd(RigidPdGains.pole_placement(body, WN, ZETA), Reference((Constant(0.0),) * 3), com_offset_m=offset)
    phi, gamma, h = offset_rigid_plant(BODY.mass_kg, BODY.inertia_kgm2, offset, theta, period_s)
    at = Observation(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1), np.zeros((1, 2)))
    form = pd.linear_form(period_s, LAYOUT, at)
    cl = close_loop(phi, gamma, h, form.A, form.B, form.C, form.D)
    x = np.zeros(9)
    x[:3] = [1e-6, -2e-6, 3e-6]
    state = np.concatenate([x, np.zeros(6)])
    xi = np.zeros(6)
    xi[0::2] = pd._maps(at)[0] @ x[:3]  # xi_(-1) = (z, z' = 0) per axis, z = T_in q
    state[9:] = xi
    pd.reset()
    worst = 0.0
    for k in range(400):
        obs = Observation(x[None, :3], x[None, 6:], np.zeros((1, 3)), np.zeros(1), np.zeros((1, 2)))
        u = pd(k * period_s, obs)[0]
        worst = max(worst, float(np.abs(x[:3] - state[:3]).max()))
        x = phi @ x + gamma @ u
        state = cl @ state
    # e = z_r - z subtracts the 0.3 m offset from itself: 1e-16 m per sample, through the
    # backward difference (1/T) and 400 steps: 1e-12 m; the motion's own 2nd order: 1e-12 m
    assert worst < 1e-11
