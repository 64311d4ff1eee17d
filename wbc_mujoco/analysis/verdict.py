"""The three-way stability verdict: each growth rate against the error the analysis can state.

A growth rate from the discrete analysis is the continuous loop's up to three errors: the
finite differences (round-off and truncation), the representation of the equilibrium (the
same physics translated or rotated must give the same modes), and the discretisation (the
integrator's own damping, RK4's |R(i w dt)| < 1, and the zero-order hold). So a scenario is
analysed again, physically unchanged (``stability.equivalent_loops``): at its equilibrium
moved (translated along every axis and, for a spacecraft, rotated), with the
finite-difference step x10, and at half the physics step. Each mode of the nominal analysis
is matched to the nearest mode (in s = ln(z) / T) of each, and its stated error is

    error = max(|spread over the moved and FD analyses|, 2 |sigma(dt) - sigma(dt/2)|)

(the second term is the first-order Richardson estimate of sigma(dt) - sigma(0), an upper
bound for any order of convergence when it is monotone; it is left out for modes the step
does not resolve, |s| T > 0.5, which are the sampling's own and have no continuous limit).
Then:

* **unstable**: some mode grows by more than its error (sigma > error);
* **marginal**: none does, but some mode is within its error of |z| = 1 (|sigma| <= error):
  the analysis cannot tell it from an undamped or slowly growing mode;
* **stable** (asymptotically): every mode decays by more than its error.

These three words are the project's whole vocabulary for stability, in the text, the JSON,
the report, the sweep tables and ``compare`` (``stability_word``). An analysis that was not
judged (sweeps and comparisons skip the three extra analyses) is given the same words from
its largest growth rate against ``STABLE_TOL_PER_S`` (1e-6 1/s): above it unstable, within
it of zero marginal, below it stable.

Whether the bus sees a mode: ``bus_visibility`` is the largest |H_j v| / (|H_j| |v|) over
the controller's measurement rows H_j, v the mode's plant eigenvector, taken from the
analysis with the larger FD step (less round-off). Round-off in H grows as 1/FD step, so a
mode the measurements see only through round-off loses visibility when the step grows:
``bus_sees`` is true when the visibility exceeds ``VISIBILITY_TOL`` and keeps at least half
its nominal value with the FD step x10 (a mode not loaded onto the bus by symmetry falls by
10-100x; a seen one keeps its value to 1 %).

This is the one place the verdict is decided (``judge``); ``stability.analyse`` calls it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S, Mode, StabilityResult, modes_of

__all__ = [
    "MARGINAL",
    "STABLE",
    "UNSTABLE",
    "VERDICTS",
    "VISIBILITY_TOL",
    "LoopMatrix",
    "classify",
    "judge",
    "match_errors",
    "stability_word",
    "visibility",
]

STABLE: Final = "stable"  # asymptotically: every mode decays by more than its error
MARGINAL: Final = "marginal"
UNSTABLE: Final = "unstable"
VERDICTS: Final = (STABLE, MARGINAL, UNSTABLE)
RICHARDSON: Final = 2.0  # sigma(dt) - sigma(0) ~ 2 (sigma(dt) - sigma(dt/2)) for first order
RESOLVED: Final = 0.5  # |s| T below this: a mode the step resolves (it has a continuous limit)
VISIBILITY_TOL: Final = 1e-6  # seen modes here are >= 3e-3; round-off gives 1e-9..1e-4
VISIBILITY_KEPT: Final = 0.5  # a seen mode keeps this fraction of its visibility with the FD step x10


@dataclass(frozen=True)
class LoopMatrix:
    """A closed loop's transition matrix with what the verdict needs to read it.

    Attributes:
        matrix: (n, n) on (x_k, xi_(k-1)), x the plant's state (tangent space).
        period_s: the control period T.
        measurement: (n_y, n_x) H, the controller's measurements of the plant state.
    """

    matrix: np.ndarray
    period_s: float
    measurement: np.ndarray


def _s(mode: Mode) -> complex:
    return complex(mode.growth_rate_per_s, 2 * math.pi * mode.frequency_hz)


def match_errors(nominal: Sequence[Mode], variants: Sequence[Sequence[Mode]]) -> list[float]:
    """Per nominal mode, the largest |sigma - sigma'| over the variants, sigma' of the
    nearest variant mode in s (each variant mode matched at most once, nearest pairs first;
    a mode a variant has no partner for gets nothing from that variant)."""
    spread = [0.0] * len(nominal)
    s_nominal = np.array([_s(m) for m in nominal], dtype=complex)
    for variant in variants:
        if not nominal or not variant:
            continue
        s_variant = np.array([_s(m) for m in variant], dtype=complex)
        distance = np.abs(s_nominal[:, None] - s_variant[None, :])
        order = np.argsort(distance, axis=None, kind="stable")  # nearest first, ties in (i, j) order
        used_i = np.zeros(len(nominal), dtype=bool)
        used_j = np.zeros(len(variant), dtype=bool)
        left = min(len(nominal), len(variant))
        for flat in order:
            i, j = divmod(int(flat), len(variant))
            if used_i[i] or used_j[j]:
                continue
            used_i[i] = used_j[j] = True
            spread[i] = max(spread[i], abs(nominal[i].growth_rate_per_s - variant[j].growth_rate_per_s))
            left -= 1
            if not left:
                break
    return spread


def visibility(
    loop: LoopMatrix, modes: Sequence[Mode], eig: tuple[np.ndarray, np.ndarray] | None = None
) -> list[float]:
    """Per mode, max_j |H_j v| / (|H_j| |v|) for the plant part v of the loop's eigenvector
    nearest the mode's eigenvalue (1 for a mode of the controller's own states, which the
    controller holds itself). ``eig``: the loop matrix's ``np.linalg.eig``, if already made."""
    z, vectors = np.linalg.eig(loop.matrix) if eig is None else eig
    h = loop.measurement
    nx = h.shape[1]
    rows = np.linalg.norm(h, axis=1)
    keep = rows > 0
    out = []
    for mode in modes:
        v = vectors[:, int(np.argmin(np.abs(z - mode.eigenvalue)))]
        vx = v[:nx]
        size = float(np.linalg.norm(vx))
        if size < 1e-12 * float(np.linalg.norm(v)):
            out.append(1.0)
            continue
        seen = np.abs(h[keep] @ vx) / (rows[keep] * size)
        out.append(float(seen.max(initial=0.0)))
    return out


def classify(modes: Sequence[Mode]) -> str:
    """The verdict of modes that carry their errors (see the module docstring)."""
    errors = [m.growth_rate_error_per_s for m in modes]
    if any(e is None for e in errors):
        raise ValueError("classify needs every mode's growth_rate_error_per_s")
    if any(m.growth_rate_per_s > e for m, e in zip(modes, errors, strict=True)):  # type: ignore[operator]
        return UNSTABLE
    if any(abs(m.growth_rate_per_s) <= e for m, e in zip(modes, errors, strict=True)):  # type: ignore[operator]
        return MARGINAL
    return STABLE


def stability_word(verdict: str | None, max_growth_rate_per_s: float | None) -> str | None:
    """stable / marginal / unstable: the judged verdict, else (an analysis not judged) the
    largest growth rate against ``STABLE_TOL_PER_S``; None where there is no analysis."""
    if verdict is not None:
        return verdict
    if max_growth_rate_per_s is None:
        return None
    if max_growth_rate_per_s > STABLE_TOL_PER_S:
        return UNSTABLE
    return MARGINAL if max_growth_rate_per_s >= -STABLE_TOL_PER_S else STABLE


def _with_visibility(
    modes: Sequence[Mode], nominal: LoopMatrix, coarse_fd: LoopMatrix, eigs: tuple[Any, Any]
) -> list[Mode]:
    fine, coarse = visibility(nominal, modes, eigs[0]), visibility(coarse_fd, modes, eigs[1])
    return [
        dataclasses.replace(m, bus_visibility=c, bus_sees=c > VISIBILITY_TOL and c >= VISIBILITY_KEPT * f)
        for m, f, c in zip(modes, fine, coarse, strict=True)
    ]


def judge(loop: LoopMatrix, moved: LoopMatrix, coarse_fd: LoopMatrix, half_step: LoopMatrix | None) -> StabilityResult:
    """The analysis of a loop with every mode's error, the verdict and the visibility of the
    least-damped and the marginal modes.

    Args:
        loop: the nominal closed loop (its numbers are reported as they are).
        moved: the same loop at its equilibrium moved (translated, rotated).
        coarse_fd: the same loop with the FD step x10.
        half_step: the loop at half the physics step (None: no discretisation term).
    """
    result = modes_of(loop.matrix, loop.period_s)
    modes = result.live_modes()
    equivalent = [modes_of(v.matrix, v.period_s).live_modes() for v in (moved, coarse_fd)]
    spread = match_errors(modes, equivalent)
    if half_step is not None:
        step = match_errors(modes, [modes_of(half_step.matrix, half_step.period_s).live_modes()])
        spread = [
            max(a, RICHARDSON * b) if abs(_s(m)) * loop.period_s < RESOLVED else a
            for m, a, b in zip(modes, spread, step, strict=True)
        ]
    judged = [dataclasses.replace(m, growth_rate_error_per_s=e) for m, e in zip(modes, spread, strict=True)]
    marginal = [m for m in judged if abs(m.growth_rate_per_s) <= m.growth_rate_error_per_s]  # type: ignore[operator]
    least = judged[: len(result.least_damped)]
    eigs = (np.linalg.eig(loop.matrix), np.linalg.eig(coarse_fd.matrix))  # once for both lists
    return dataclasses.replace(
        result,
        verdict=classify(judged),
        growth_rate_error_per_s=judged[0].growth_rate_error_per_s if judged else None,
        least_damped=tuple(_with_visibility(least, loop, coarse_fd, eigs)),
        marginal=tuple(_with_visibility(marginal, loop, coarse_fd, eigs)),
        judged=tuple(judged),
    )
