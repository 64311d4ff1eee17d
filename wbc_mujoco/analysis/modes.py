"""The modes of a closed-loop transition matrix, and the result of a stability analysis.

Eigenvalues z of the one-period transition matrix give growth rates ln|z| / T and
frequencies arg(z) / (2 pi T). Eigenvalues at z = 1 to round-off are the exact invariants
of the loop (total momentum minus the integral of the thrust, and the equilibria they
select); they are counted and left out of the growth rate. Some of them form Jordan
blocks (an invariant that moves an equilibrium that moves another): a block of size k
perturbed by the finite differences' error e splits into k eigenvalues on a circle of
radius ~ e^(1/k) about 1 (e ~ 1e-17 gives 3e-6 for k = 3, beyond ``INVARIANT_TOL`` at a
25 ms period), whose mean stays 1 to O(e), the trace being linear in the perturbation. So
a cluster of three or more eigenvalues on one such circle (radii within
``JORDAN_RADIUS_SPREAD`` of each other, all within ``JORDAN_RADIUS`` of 1) whose mean is
within ``INVARIANT_TOL`` of 1 is counted with the invariants too. A genuine slow mode is a
single real eigenvalue or a conjugate pair, whose mean is off 1 by its decay: it stays.
``stable`` is docs/numerics.md's: no remaining growth rate above ``STABLE_TOL_PER_S``. The
three-way ``verdict``, with each mode's stated error and whether the bus sees it, is added
by ``analysis.verdict``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

__all__ = [
    "DEADBEAT_TOL",
    "INVARIANT_TOL",
    "JORDAN_RADIUS",
    "JORDAN_RADIUS_SPREAD",
    "N_LEAST_DAMPED",
    "STABLE_TOL_PER_S",
    "Mode",
    "StabilityResult",
    "modes_of",
]

INVARIANT_TOL: Final = 1e-7  # |z - 1| below this is an exact invariant (FD error is ~1e-10)
JORDAN_RADIUS: Final = 1e-5  # a split Jordan block at z = 1 lies within this (module docstring)
JORDAN_RADIUS_SPREAD: Final = 1e-2  # its eigenvalues' distances to 1 agree to this (relative)
STABLE_TOL_PER_S: Final = 1e-6  # a growth rate below this is not growth (e-folding > 11 days)
DEADBEAT_TOL: Final = 1e-12  # |z| below this: states that vanish in one step (no growth rate)
N_LEAST_DAMPED: Final = 6


@dataclass(frozen=True)
class Mode:
    """One closed-loop eigenvalue (complex pairs reported once, with frequency >= 0).

    Attributes:
        eigenvalue: z.
        growth_rate_per_s: ln|z| / T.
        frequency_hz: |arg z| / (2 pi T).
        damping_ratio: -Re(s) / |s| of s = ln(z) / T (None at s = 0).
        growth_rate_error_per_s: the stated error of the growth rate (``analysis.verdict``:
            its spread over physically equivalent analyses); None if not estimated.
        bus_visibility: how strongly the controller's measurements see the mode, in [0, 1]
            (``analysis.verdict``); None if not estimated.
        bus_sees: whether they see it beyond the finite differences' round-off (None if
            not estimated).
    """

    eigenvalue: complex
    growth_rate_per_s: float
    frequency_hz: float
    damping_ratio: float | None
    growth_rate_error_per_s: float | None = None
    bus_visibility: float | None = None
    bus_sees: bool | None = None

    def as_dict(self) -> dict[str, Any]:
        out = {
            "growth_rate_per_s": self.growth_rate_per_s,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "abs_z": abs(self.eigenvalue),
        }
        if self.growth_rate_error_per_s is not None:
            out["growth_rate_error_per_s"] = self.growth_rate_error_per_s
        if self.bus_visibility is not None:
            out["bus_visibility"] = self.bus_visibility
            out["bus_sees"] = self.bus_sees
        return out


@dataclass(frozen=True)
class StabilityResult:
    """Eigen-analysis of the closed loop.

    Attributes:
        period_s: control period T of the discrete loop.
        eigenvalues: every closed-loop eigenvalue z.
        invariants: how many eigenvalues sit at z = 1 (exact invariants, removed).
        max_growth_rate_per_s: largest ln|z| / T over the rest.
        stable: max growth rate below STABLE_TOL_PER_S (docs/numerics.md's ``stable``).
        least_damped: the modes with the largest growth rates.
        verdict: ``analysis.verdict.VERDICTS`` (None if not judged): (asymptotically)
            stable, marginal or unstable, each growth rate against its stated error.
        growth_rate_error_per_s: the stated error of the largest growth rate (None if not
            judged).
        marginal: the modes whose growth rate is within its error of zero (|z| = 1).
        judged: every live mode with its stated error, the least damped first (empty if
            not judged).
    """

    period_s: float
    eigenvalues: np.ndarray
    invariants: int
    max_growth_rate_per_s: float
    stable: bool
    least_damped: tuple[Mode, ...]
    verdict: str | None = None
    growth_rate_error_per_s: float | None = None
    marginal: tuple[Mode, ...] = ()
    judged: tuple[Mode, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "stable": self.stable,
            "max_growth_rate_per_s": self.max_growth_rate_per_s,
            "invariants_removed": self.invariants,
            "n_states": int(self.eigenvalues.size),
            "period_s": self.period_s,
            "least_damped": [m.as_dict() for m in self.least_damped],
        }
        if self.verdict is not None:
            out["verdict"] = self.verdict
            out["growth_rate_error_per_s"] = self.growth_rate_error_per_s
            out["marginal"] = [m.as_dict() for m in self.marginal]
        return out

    def live_modes(self) -> list[Mode]:
        """Every mode that is neither an invariant nor deadbeat, the least damped first
        (with their stated errors where the result was judged)."""
        return list(self.judged) if self.judged else _modes(self.eigenvalues, self.period_s)


def _mode(z: complex, period_s: float) -> Mode:
    s = complex(np.log(z)) / period_s  # continuous-time equivalent
    return Mode(
        eigenvalue=z,
        growth_rate_per_s=s.real,
        frequency_hz=abs(s.imag) / (2 * math.pi),
        damping_ratio=-s.real / abs(s) if abs(s) > 0 else None,
    )


def _jordan_split(z: np.ndarray, invariant: np.ndarray) -> np.ndarray:
    """Where z holds the eigenvalues of a Jordan block at 1 split by round-off (module
    docstring): clusters of >= 3 on one circle about 1, of mean 1."""
    radius = np.abs(z - 1.0)
    near = np.flatnonzero(~invariant & (radius < JORDAN_RADIUS))
    found = np.zeros(z.shape, dtype=bool)
    if near.size < 3:
        return found
    near = near[np.argsort(radius[near], kind="stable")]
    clusters, start = [], 0
    for i in range(1, near.size + 1):
        if i == near.size or radius[near[i]] > radius[near[i - 1]] * (1.0 + JORDAN_RADIUS_SPREAD):
            clusters.append(near[start:i])
            start = i
    for members in clusters:
        if members.size >= 3 and abs(complex(z[members].mean()) - 1.0) < INVARIANT_TOL:
            found[members] = True
    return found


def _live(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    invariant = np.abs(z - 1.0) < INVARIANT_TOL
    invariant |= _jordan_split(z, invariant)
    return invariant, ~invariant & (np.abs(z) > DEADBEAT_TOL)


def _modes(z: np.ndarray, period_s: float) -> list[Mode]:
    _, live = _live(z)
    return sorted(
        (_mode(complex(v), period_s) for v in z[live] if v.imag >= 0), key=lambda m: m.growth_rate_per_s, reverse=True
    )


def modes_of(matrix: np.ndarray, period_s: float) -> StabilityResult:
    """Growth rates of a closed-loop transition matrix, invariants removed (no verdict)."""
    z = np.linalg.eigvals(matrix)
    invariant, _ = _live(z)
    modes = _modes(z, period_s)
    top = max((m.growth_rate_per_s for m in modes), default=-math.inf)
    return StabilityResult(
        period_s=period_s,
        eigenvalues=z,
        invariants=int(invariant.sum()),
        max_growth_rate_per_s=top,
        stable=bool(top < STABLE_TOL_PER_S),
        least_damped=tuple(modes[:N_LEAST_DAMPED]),
    )
