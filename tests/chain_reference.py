"""Continuous-time models of the 1-D chain closed loops, written out in numpy from the
paper's equations alone (no MuJoCo, no package code): the independent reference for the
discrete stability analysis."""

from __future__ import annotations

import numpy as np


def _chain_rows(m: list[float], k: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Spring-force rows on positions (x0, x1, x2): f0 = k1 (x0 - x1) and the mass accelerations."""
    f0 = np.array([k[0], -k[0], 0.0])
    acc1 = np.array([k[0], -k[0] - k[1], k[1]]) / m[1]
    acc2 = np.array([0.0, k[1], -k[1]]) / m[2]
    return f0, np.vstack([acc1, acc2])


def force_wbc(
    m0: float,
    k0: float,
    zc: float,
    z0: float,
    use_f0: bool = True,
    m: tuple[float, float] = (1.0, 1.0),
    k: tuple[float, float] = (10.0, 10.0),
) -> np.ndarray:
    """A of d/dt [x0 x1 x2 v0 v1 v2 Ic I0] for Eqs. 9-11 on m0 - k1 - m1 - k2 - m2."""
    f0, acc = _chain_rows([m0, *m], list(k))
    A = np.zeros((8, 8))
    A[0:3, 3:6] = np.eye(3)
    fc = np.zeros(8)  # f_c = k0 (r/2 + (x0 - Ic/Zc + I0/Z0)/2 - x0), r = 0
    fc[0], fc[6], fc[7] = -k0 / 2, -k0 / (2 * zc), (k0 / (2 * z0)) if use_f0 else 0.0
    f0_row = np.zeros(8)
    f0_row[:3] = f0
    A[3] = (fc - f0_row) / m0
    A[4:6, :3] = acc
    A[6], A[7] = fc, f0_row
    return A


def pid_wbc(
    m0: float,
    kp: float,
    ki: float,
    kd: float,
    z: float,
    m: tuple[float, float] = (1.0, 1.0),
    k: tuple[float, float] = (10.0, 10.0),
) -> np.ndarray:
    """A of d/dt [x0 x1 x2 v0 v1 v2 I0 Ie] for classic WBC with a PID sub-controller.

    c = r/2 + (x0 - I0/Z)/2, e = c - x0, u = Kp e + Ki Ie + Kd de/dt,
    de/dt = (v0 - f0/Z)/2 - v0 (r constant).
    """
    f0, acc = _chain_rows([m0, *m], list(k))
    A = np.zeros((8, 8))
    A[0:3, 3:6] = np.eye(3)
    f0_row = np.zeros(8)
    f0_row[:3] = f0
    e = np.zeros(8)
    e[0], e[6] = -0.5, -0.5 / z
    de = np.zeros(8)
    de[3] = -0.5
    de -= 0.5 * f0_row / z
    u = kp * e + kd * de
    u[7] += ki
    A[3] = (u - f0_row) / m0
    A[4:6, :3] = acc
    A[6] = f0_row
    A[7] = e
    return A


def max_growth(A: np.ndarray, tol: float = 1e-9) -> float:
    """Largest real part among the eigenvalues that are not exact zeros (invariants)."""
    ev = np.linalg.eigvals(A)
    return float(ev[np.abs(ev) > tol].real.max())
