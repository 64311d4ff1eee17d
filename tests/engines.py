"""Comparing two runs of one scenario array by array: the two engines of the closed loop.

The issue's bound is 1e-9 of each recorded array's range. The engines do the same IEEE
operations in the same order (the compiled forms are written that way), so we expect them
to be bitwise equal, and they are on this machine; the bound is what may be asked of the
one place where the order is not ours to fix: the planar reader's 16-term sum, which numpy
hands to BLAS (its order depends on the CPU kernel), against the compiled in-order sum.
A round-off difference there stays round-off: the loop is stable (or, for the unstable
cases, grows from the same initial error at the same rate, far below 1e-9 of the range).
"""

from __future__ import annotations

import numpy as np

from wbc_mujoco.sim.trajectory import Trajectory

RANGE_TOL = 1e-9


def run_differences(a: Trajectory, b: Trajectory, tol: float = RANGE_TOL) -> list[str]:
    """Where two runs differ beyond tol of each array's range (and in their divergence)."""
    out = []
    for field in ("diverged_at_s", "divergence_reason", "divergence_quantity", "warnings"):
        if getattr(a, field) != getattr(b, field):
            out.append(f"{field}: {getattr(a, field)!r} != {getattr(b, field)!r}")
    x, y = a.arrays(), b.arrays()
    if x.keys() != y.keys():
        return [*out, f"arrays: {sorted(x)} != {sorted(y)}"]
    for name, expected in x.items():
        got = y[name]
        if got.shape != expected.shape:
            out.append(f"{name}: shape {expected.shape} != {got.shape}")
            continue
        if np.array_equal(got, expected, equal_nan=True) or not expected.size:
            continue
        span = float(np.nanmax(expected) - np.nanmin(expected))
        diff = float(np.nanmax(np.abs(got - expected)))
        if not diff <= tol * span or not np.array_equal(np.isnan(got), np.isnan(expected)):
            out.append(f"{name}: max difference {diff:.3g} > {tol:g} of its range {span:.3g}")
    return out


def bitwise(a: Trajectory, b: Trajectory) -> bool:
    x, y = a.arrays(), b.arrays()
    return x.keys() == y.keys() and all(np.array_equal(x[k], y[k], equal_nan=True) for k in x)
