"""Compiled forms of the baselines (issue 14's controllers, ``controllers/``): the rigid PD
(planar, chain and six-DOF), the filter banks around a controller (``Filtered``) and the ORACLE LQR.

As in ``controllers.py`` (whose dispatcher runs them), each is its Python controller's
``__call__`` operation for operation; the sums of a filter bank's and of the LQR's matrix
products are taken in index order, where numpy hands them to BLAS in an order of its own
(a few eps per term: the unit tests bound them at 1e-12 of the command).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wbc_mujoco.controllers.lqr import LqrOracle
from wbc_mujoco.sim.compiled.so3 import quat_exp, quat_log, quat_mul_conj

__all__ = ["lqr_table"]


def lqr_table(controller: LqrOracle, n_periods: int, period_s: float) -> np.ndarray:
    """(n_periods, nx + 1) the oracle's target x*(k T) (its own ``target``) and the angle it
    turns the deviation by (0 where it does not turn), as its ``__call__`` computes them."""
    turns = controller._pairs is not None and controller.reference is not None
    rows = []
    for k in range(n_periods):
        t = k * period_s
        angle = controller._final_angle - float(controller.reference(t)[2]) if turns else 0.0  # type: ignore[misc]
        rows.append(np.concatenate([controller.target(t), [angle]]))
    return np.ascontiguousarray(np.array(rows), dtype=np.float64)


@njit(nogil=True, cache=True)
def _pd_law(t, e, n, f, i, s, u):  # type: ignore[no-untyped-def]
    """``RigidPd.__call__`` from the error e on: the filtered rate, u = Kp e + Kd e', the
    bus torque of a force off the mass centre (planar, ``i[0]``; needs obs, so the caller
    adds it) left out, the limits (``i[1]``); f and s as ``_rigid_pd``'s."""
    tau = f[2 * n]
    called = s[2 * n + 1] != 0.0
    dt = t - s[2 * n]
    for q in range(n):
        if called:
            s[n + q] = (tau * s[n + q] + (e[q] - s[q])) / (tau + dt)
        else:
            s[n + q] = 0.0
        s[q] = e[q]
    s[2 * n] = t
    s[2 * n + 1] = 1.0
    for q in range(n):
        u[q] = f[q] * e[q] + f[n + q] * s[n + q]


@njit(nogil=True, cache=True)
def _pd_limits(n, f, i, u):  # type: ignore[no-untyped-def]
    if i[1]:
        for q in range(n):
            lim = f[2 * n + 3 + q]
            v = -lim if u[q] < -lim else u[q]  # np.clip: maximum, then minimum
            u[q] = lim if v > lim else v


@njit(nogil=True, cache=True)
def _rigid_pd(t, obs, n, f, i, s, r, u):  # type: ignore[no-untyped-def]
    """``RigidPd.__call__``: f = kp (n), kd (n), tau, the mass centre's offset (2), the limits
    (n); i = offset on, limit on; s = e previous (n), rate (n), t previous, called."""
    cx, cy = f[2 * n + 1], f[2 * n + 2]
    e = np.empty(n)
    if i[0]:  # about the mass centre: z = (p + R(theta) c, theta), the reference's likewise
        zr0 = r[0] + (np.cos(r[2]) * cx - np.sin(r[2]) * cy)
        zr1 = r[1] + (np.sin(r[2]) * cx + np.cos(r[2]) * cy)
        cos, sin = np.cos(obs[2]), np.sin(obs[2])
        zq0 = obs[0] + (cos * cx - sin * cy)
        zq1 = obs[1] + (sin * cx + cos * cy)
        e[0], e[1], e[2] = zr0 - zq0, zr1 - zq1, r[2] - obs[2]
    else:
        for q in range(n):
            e[q] = r[q] - obs[q]
    _pd_law(t, e, n, f, i, s, u)
    if i[0]:  # tau_bus = tau_c + a x F
        cos, sin = np.cos(obs[2]), np.sin(obs[2])
        a0, a1 = cos * cx - sin * cy, sin * cx + cos * cy
        u[2] += a0 * u[1] - a1 * u[0]
    _pd_limits(n, f, i, u)


@njit(nogil=True, cache=True)
def _rigid_pd6(t, obs, f, i, s, r, u):  # type: ignore[no-untyped-def]
    """``RigidPd6.__call__``: e = (r_p - p, -log(q q_ref*)) (``attitude_error_world`` in the
    reference's chart, negated), then the planar law on six axes (f, i, s as ``_rigid_pd``'s
    with n = 6; obs is the six-DOF layout, the attitude quaternion at 24:28)."""
    n = 6
    rw, rx, ry, rz = quat_exp(r[3], r[4], r[5])
    ew, ex, ey, ez = quat_mul_conj(obs[24], obs[25], obs[26], obs[27], rw, rx, ry, rz)
    e0, e1, e2 = quat_log(ew, ex, ey, ez)
    e = np.empty(n)
    for q in range(3):
        e[q] = r[q] - obs[q]
    e[3], e[4], e[5] = -e0, -e1, -e2
    _pd_law(t, e, n, f, i, s, u)
    _pd_limits(n, f, i, u)


@njit(nogil=True, cache=True)
def _run_bank(bank, xi, start, x, y):  # type: ignore[no-untyped-def]
    """One call of ``FilterBank`` on x (n): xi <- A xi + B x, y = C xi + D x; the first call
    (xi[0] == 0: the flag) starts from the steady state S x. bank = ns, A, B, C, D, S."""
    ns = int(bank[0])
    n = x.size
    a = bank[1 : 1 + ns * ns]
    b = bank[1 + ns * ns : 1 + ns * ns + ns * n]
    c = bank[1 + ns * ns + ns * n : 1 + ns * ns + 2 * ns * n]
    d = bank[1 + ns * ns + 2 * ns * n : 1 + ns * ns + 2 * ns * n + n * n]
    steady = bank[1 + ns * ns + 2 * ns * n + n * n : 1 + 2 * ns * ns + 3 * ns * n + n * n]
    state = xi[start + 1 : start + 1 + ns]
    if xi[start] == 0.0:
        for j in range(ns):
            v = 0.0
            for q in range(n):
                v += steady[j * n + q] * x[q]
            state[j] = v
        xi[start] = 1.0
    new = np.empty(ns)
    for j in range(ns):
        v = 0.0
        for k in range(ns):
            v += state[k] * a[j * ns + k]
        for q in range(n):
            v += x[q] * b[j * n + q]
        new[j] = v
    for j in range(ns):
        state[j] = new[j]
    for q in range(n):
        v = 0.0
        for k in range(ns):
            v += state[k] * c[q * ns + k]
        for p in range(n):
            v += x[p] * d[q * n + p]
        y[q] = v


@njit(nogil=True, cache=True)
def _lqr_oracle(obs, n, f, i, r, u):  # type: ignore[no-untyped-def]
    """``LqrOracle.__call__``: u = u* - K (x - x*), the deviation turned into the final frame
    and the force back where the body still turns (r: x* then the angle, ``lqr_table``)."""
    at, nx, npairs = i[0], i[1], i[2]
    pairs = i[3 : 3 + 2 * npairs]
    f0, f1 = i[3 + 2 * npairs], i[4 + 2 * npairs]
    gain, target = f[: n * nx], f[n * nx : n * nx + n]
    angle = r[nx]
    x = np.empty(nx)
    for j in range(nx):
        x[j] = obs[at + j] - r[j]
    if angle == 0.0:
        for q in range(n):
            v = 0.0
            for j in range(nx):
                v += x[j] * gain[q * nx + j]
            u[q] = target[q] - v
        return
    c, s = np.cos(angle), np.sin(angle)
    turned = x.copy()
    for p in range(npairs):
        a, b = pairs[2 * p], pairs[2 * p + 1]
        turned[a] = c * x[a] - s * x[b]
        turned[b] = s * x[a] + c * x[b]
    back = np.empty(n)
    for q in range(n):
        v = 0.0
        for j in range(nx):
            v += -turned[j] * gain[q * nx + j]
        back[q] = v
    c, s = np.cos(-angle), np.sin(-angle)
    for q in range(n):
        u[q] = back[q]
    u[f0] = c * back[f0] - s * back[f1]
    u[f1] = s * back[f0] + c * back[f1]
    for q in range(n):
        u[q] = target[q] + u[q]
