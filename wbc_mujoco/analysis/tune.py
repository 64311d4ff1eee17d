"""Gain margins of each loop and a suggested gain set, by bisection on the eigen-analysis.

The loops are the gains the controller spec offers for scaling (``spec.tunable(plant)``:
k0x, k0y, kt of the planar force WBC; k0 of the chain's; the six k0/kt of the six-DOF one;
the natural frequencies of the rigid PD), each at the value the scenario gives or the
design rule derives. Scaling a gain keeps the rest of the design rule: Zc follows k0
(Zc = 0.5 sqrt(k0 m0)) unless the file sets it; the PD's Kp and Kd follow wn.

* **Margins.** One gain is scaled by a factor f, the others fixed; the loop is unstable
  where the largest growth rate of ``analyse(..., verdict=False)`` reaches
  ``STABLE_TOL_PER_S`` (the documented ``stable``, docs/numerics.md). f runs over the grid sqrt(2)^k in
  [1/RANGE, RANGE]; each change of stability next to the stable interval that holds f = 1
  (or, where f = 1 is unstable, the stable interval nearest it) is bisected geometrically
  until its bracket is ``TOLERANCE`` (2 %) wide. The upper margin is where the loop turns
  unstable above, the lower where it does below (None: none within the range).
* **Suggestion.** Each loop in turn (one pass, the others at their choice so far; a loop
  unstable at f = 1 first, since no other loop can be judged while it is) takes the grid
  factor, within [1/SPAN, SPAN] and margin ``MARGIN`` of both its limits, that gives the
  fastest decay of the least-damped mode the controller damps and the bus moves with
  (``damped.least_damped_controlled``), by at least ``IMPROVEMENT`` (1 %) over the
  scenario's own gain (a loop that does not limit the decay keeps its gain). The margins
  are then found again at the suggestion, every loop with the others at their suggested
  values; a loop short of ``MARGIN`` is moved inside by the shortfall and the check
  repeated (``CHECKS`` times).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Final

from wbc_mujoco.analysis.damped import least_damped_controlled
from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.analysis.stability import NOMINAL_KEY, Shared, analyse
from wbc_mujoco.config.scenario import Scenario

__all__ = [
    "MARGIN",
    "RANGE",
    "SHARED_KEY",
    "SPAN",
    "TOLERANCE",
    "LoopMargin",
    "Suggestion",
    "decay",
    "growth_rate",
    "keeps_margin",
    "loop_gains",
    "tunable_controllers",
    "margin",
    "suggest",
    "with_gains",
]

STEP: Final = math.sqrt(2.0)  # the grid of factors
RANGE: Final = 64.0  # factors searched: 1/64 .. 64
TOLERANCE: Final = 0.02  # a margin's bracket: hi / lo <= 1.02
MARGIN: Final = 2.0  # the suggestion keeps every loop this factor from instability
SPAN: Final = 8.0  # the suggestion stays within this factor of the scenario's gains
CHECKS: Final = 3
IMPROVEMENT: Final = 0.01  # a gain moves from the scenario's only for a decay this much faster

Tick = Callable[[], None]
SHARED_KEY: Final = NOMINAL_KEY  # the plant at its target: the same for every gain set


@dataclass(frozen=True)
class LoopMargin:
    """The margins of one loop's gain, the others fixed.

    Attributes:
        gain: the spec's field (``kt_nm_per_rad``).
        value: its value at f = 1.
        upper: (stable, unstable) factors bracketing the upper limit; None: stable up to RANGE.
        lower: (unstable, stable) factors bracketing the lower limit; None: stable down to 1/RANGE.
        stable_at_one: the loop is stable at f = 1.
        points: (factor, largest growth rate in 1/s) of every analysis made, by factor.
    """

    gain: str
    value: float
    upper: tuple[float, float] | None
    lower: tuple[float, float] | None
    stable_at_one: bool
    points: tuple[tuple[float, float], ...] = field(default=(), repr=False)

    @property
    def upper_factor(self) -> float | None:
        return None if self.upper is None else math.sqrt(self.upper[0] * self.upper[1])

    @property
    def lower_factor(self) -> float | None:
        return None if self.lower is None else math.sqrt(self.lower[0] * self.lower[1])

    def as_dict(self) -> dict[str, Any]:
        return {
            "gain": self.gain,
            "value": self.value,
            "stable_at_nominal": self.stable_at_one,
            "upper_factor": self.upper_factor,
            "upper_bracket": self.upper,
            "lower_factor": self.lower_factor,
            "lower_bracket": self.lower,
            "points": [list(p) for p in self.points],
        }


@dataclass(frozen=True)
class Suggestion:
    """A suggested gain set, its decay and its margins re-found there."""

    gains: dict[str, float]
    factors: dict[str, float]
    decay_per_s: float
    margins: tuple[LoopMargin, ...]
    reached: bool  # every loop has MARGIN on both sides

    def as_dict(self) -> dict[str, Any]:
        return {
            "gains": self.gains,
            "factors": self.factors,
            "least_damped_controlled_growth_per_s": self.decay_per_s,
            "predicted_settling_s": _finite(predicted_settling_s_of(self.decay_per_s)),
            "margin_reached": self.reached,
            "margins": [{k: v for k, v in m.as_dict().items() if k != "points"} for m in self.margins],
        }


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def predicted_settling_s_of(growth: float) -> float:
    return math.log(50.0) / -growth if growth < 0 else math.inf


def loop_gains(scenario: Scenario) -> dict[str, float] | None:
    """The gains tune may scale (field -> value on this plant); None if the spec offers none."""
    return scenario.controller.tunable(scenario.plant)


def tunable_controllers() -> list[str]:
    """``type (kind = "...")`` of every registered controller spec that offers gains to scale."""
    from wbc_mujoco.plants import KINDS, plant_kind
    from wbc_mujoco.plants.specs import ControllerSpec

    return [
        f'{name} (kind = "{kind}")'
        for kind in KINDS
        for name, spec in plant_kind(kind).controllers.items()
        if spec.tunable is not ControllerSpec.tunable  # the spec gives its own loop gains
    ]


def with_gains(scenario: Scenario, gains: dict[str, float]) -> Scenario:
    """The scenario with these controller fields set (validated by the spec)."""
    return dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, **gains))


def growth_rate(scenario: Scenario, gains: dict[str, float], shared: Shared | None = None) -> float:
    """The largest growth rate (1/s) of the closed loop with these gains (one analysis;
    ``shared``: the plant's linearisation, made once for every gain set, ``SHARED_KEY``)."""
    result = analyse(with_gains(scenario, gains), verdict=False, shared=shared, key=SHARED_KEY)
    assert result is not None, "tune needs a controller with a linear form"
    return result.max_growth_rate_per_s


def decay(scenario: Scenario, gains: dict[str, float], shared: Shared | None = None) -> float:
    """The growth rate of the least-damped mode the controller damps (inf: none decays)."""
    mode = least_damped_controlled(with_gains(scenario, gains), shared=shared)
    return math.inf if mode is None or mode.growth_rate_per_s >= 0 else mode.growth_rate_per_s


def _bisect(stable: float, unstable: float, classify: Callable[[float], bool]) -> tuple[float, float]:
    """Geometric bisection of [stable, unstable] (either order) to TOLERANCE: (stable, unstable)."""
    while max(stable, unstable) / min(stable, unstable) > 1.0 + TOLERANCE:
        mid = math.sqrt(stable * unstable)
        if classify(mid):
            stable = mid
        else:
            unstable = mid
    return stable, unstable


def margin(
    scenario: Scenario,
    gains: dict[str, float],
    name: str,
    full: bool = True,
    tick: Tick | None = None,
    shared: Shared | None = None,
) -> LoopMargin:
    """The margins of gain ``name`` with the others at ``gains`` (module docstring).

    Args:
        full: analyse the whole grid (the figure's curve); otherwise only as far as the first
            change of stability on each side.
        tick: called after every analysis (progress).
        shared: linearisations already made (the gains change the controller only, so the
            plant is linearised once; ``analysis.stability.closed_loop``).
    """
    points: dict[float, float] = {}

    def stable(f: float) -> bool:
        if f not in points:
            points[f] = growth_rate(scenario, {**gains, name: gains[name] * f}, shared)
            if tick is not None:
                tick()
        return points[f] < STABLE_TOL_PER_S

    n = round(math.log(RANGE) / math.log(STEP))
    grid = [STEP**k for k in range(-n, n + 1)]
    if full:
        for f in grid:
            stable(f)
    centre: int | None = n
    if not stable(1.0):  # the stable grid point nearest f = 1 (the lower one on a tie)
        centre = next((k for k in sorted(range(len(grid)), key=lambda k: (abs(k - n), k)) if stable(grid[k])), None)
        if centre is None:
            return LoopMargin(name, gains[name], None, None, False, tuple(sorted(points.items())))
    upper = lower = None
    for k in range(centre + 1, len(grid)):
        if not stable(grid[k]):
            upper = _bisect(grid[k - 1], grid[k], stable)
            break
    for k in range(centre - 1, -1, -1):
        if not stable(grid[k]):
            s, u = _bisect(grid[k + 1], grid[k], stable)
            lower = (u, s)
            break
    return LoopMargin(name, gains[name], upper, lower, stable(1.0), tuple(sorted(points.items())))


def _allowed(m: LoopMargin) -> tuple[float, float]:
    """The factors (relative to m's f = 1) that keep MARGIN from both limits, within SPAN."""
    hi = SPAN if m.upper is None else min(SPAN, m.upper[0] / MARGIN)
    lo = 1.0 / SPAN if m.lower is None else max(1.0 / SPAN, m.lower[1] * MARGIN)
    return lo, hi


def suggest(
    scenario: Scenario, margins: list[LoopMargin], tick: Tick | None = None, shared: Shared | None = None
) -> Suggestion:
    """The suggested gains (module docstring), starting from the margins at f = 1."""
    gains = {m.gain: m.value for m in margins}
    best = decay(scenario, gains, shared)
    # a loop unstable at f = 1 with a stable interval first: the others cannot be judged before it is
    for m in sorted(margins, key=lambda m: m.stable_at_one or (m.upper is None and m.lower is None)):
        lo, hi = _allowed(m)
        if lo > hi:  # the stable interval is narrower than 2 MARGIN: its geometric centre
            candidates = [math.sqrt(lo * hi)]
        else:
            n = round(math.log(SPAN) / math.log(STEP))
            candidates = [STEP**k for k in range(-n, n + 1) if lo <= STEP**k <= hi] or [math.sqrt(lo * hi)]
        choice = gains[m.gain]
        if not lo <= 1.0 <= hi:  # f = 1 is not allowed: the best candidate, whatever it gives
            best = math.inf
        for f in sorted(candidates, key=lambda f: abs(math.log(f))):  # the nearest to 1 first
            trial = {**gains, m.gain: m.value * f}
            rate = decay(scenario, trial, shared)
            if tick is not None:
                tick()
            if rate < best - IMPROVEMENT * abs(best) or (math.isinf(best) and math.isfinite(rate)):
                best, choice = rate, m.value * f
        gains[m.gain] = choice
    checked: tuple[LoopMargin, ...] = ()
    reached = False
    for _ in range(CHECKS):
        checked = tuple(margin(scenario, gains, m.gain, full=False, tick=tick, shared=shared) for m in margins)
        short = {c.gain: c for c in checked if not keeps_margin(c)}
        if not short:
            reached = True
            break
        for name, c in short.items():
            lo, hi = _allowed(c)
            gains[name] *= min(max(1.0, lo), hi) if c.stable_at_one else math.sqrt(lo * hi)
    rate = decay(scenario, gains, shared)
    factors = {m.gain: gains[m.gain] / m.value for m in margins}
    return Suggestion(gains, factors, rate, checked, reached)


def keeps_margin(m: LoopMargin) -> bool:
    """The loop is stable at its gain and keeps MARGIN from instability on both sides."""
    return (
        m.stable_at_one
        and (m.upper is None or m.upper[0] >= MARGIN)
        and (m.lower is None or m.lower[1] <= 1.0 / MARGIN)
    )
