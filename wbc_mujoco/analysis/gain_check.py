"""The gains a run is about to fly, checked by the eigen-analysis before it flies them.

Gains the file leaves out are derived from the plant (the controller spec's design rule,
``derived_gains``). A rule is a rule of thumb: on a plant nobody tuned for it can give a
loop that grows (a 250 kg bus with 0.6 Hz arrays got an attitude gain 15 times too high).
So before a run flies derived gains, each loop's upper gain margin is found by ``tune``'s
bisection (``tune.margin``: the gain scaled by f, the others fixed, up to the factor where
the closed loop turns unstable), and a derived loop that is unstable, or whose margin is
below ``tune.MARGIN`` (2), is lowered to the margin's stable end / ``MARGIN``; the margins
are then found again with the new gains, until every derived loop holds (``ROUNDS`` at
most, one loop per round: an unstable loop first, since no other can be judged while one
grows). Gains the file gives are flown as given; if the closed loop with them grows, the
warning carries ``tune``'s suggestion.

Lowering a gain cannot help every loop: the paper's rule for the returning-wave impedance
of the attitude loop, Z0t = sqrt(kd m) (Sec. 3.1), is a translational impedance (N s/m
where the loop needs N m s/rad), far too small for long panels (a 1000 kg bus with two
10 m, 5 kg panels at 0.05 Hz: a real pole at +1.8 1/s whatever the gains). Where the derived
gains cannot be made stable and the file gives no Z0 for a loop, that loop's derived Z0 is
raised (the paper: "their values are not crucial"): each not-given Z0 is tried alone on the
grid ``Z0_FACTORS``; the one that lowers the growth rate most is raised to the smallest
factor that gets within ``Z0_PLATEAU`` of what the largest factor gets, one grid step
beyond it as a margin; then the gains are checked again at the raised Z0, which is kept
only if the loop then holds (and said on one line).

The plant is linearised once (the gains change the controller's part only); the run's own
stability report reuses the same linearisation (``Shared``), so a run with derived gains
costs one eigen-analysis per factor tried, not one linearisation each.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Final

from wbc_mujoco.analysis import tune as tn
from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.analysis.sanity import step_unstable
from wbc_mujoco.analysis.stability import Shared, analysable
from wbc_mujoco.config.scenario import Scenario

__all__ = ["ROUNDS", "Z0_FACTORS", "GainCheck", "LoopCheck", "check_derived", "check_gains", "derived_gains"]

ROUNDS: Final = 8  # loops lowered one at a time, the margins found again after each
Z0_FACTORS: Final = tuple(10.0 ** (k / 2) for k in range(1, 7))  # sqrt 10 .. 1000: a derived Z0 raised
Z0_PLATEAU: Final = 0.01  # raised until within this fraction of the fall the largest factor gives


@dataclass(frozen=True)
class LoopCheck:
    """One loop's gain as flown and its margins there.

    Attributes:
        gain: the controller field (``kt_nm_per_rad``).
        value: the gain flown.
        source: ``file``, ``default`` (the spec's) or ``derived`` (from the plant).
        derived_value: what the design rule gave, where the check lowered it (else None).
        upper_factor: the gain factor at which the loop turns unstable, the others at their
            flown values, where it was searched (``tune.margin``: a loop that failed the
            check); None where it was not (or none up to ``tune.RANGE``).
        upper_factor_at_least: ``tune.MARGIN`` where the loop was found stable up to it
            (not searched further), else None.
        stable: the closed loop is stable at the flown gains.
    """

    gain: str
    value: float
    source: str
    derived_value: float | None
    upper_factor: float | None
    upper_factor_at_least: float | None
    stable: bool

    @property
    def holds(self) -> bool | None:
        """Stable with a gain margin of at least ``tune.MARGIN`` (None: a given gain, whose
        margin is not searched)."""
        if self.source != "derived":
            return None
        return self.stable and self.upper_factor_at_least is not None

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self) | {"holds": self.holds}


@dataclass(frozen=True)
class GainCheck:
    """The gains checked before a run (``check_gains``).

    Attributes:
        scenario: the scenario to fly: the given one, with any lowered derived gain set.
        loops: each loop as flown.
        growth_per_s: the largest growth rate of the closed loop as flown (1/s).
        suggestion: tune's suggested gains where given gains leave the loop unstable.
        shared: the plant's linearisations (for the run's own analysis).
        raised: impedance field -> (the design rule's value, the value flown) for each
            derived Z0 the check raised (module docstring).
        step_wdt: omega dt of the plant's stiffest mode where it is beyond RK4's stability
            limit: the gains were not judged (the step is the cause), else None.
    """

    scenario: Scenario
    loops: tuple[LoopCheck, ...]
    growth_per_s: float
    suggestion: dict[str, float] | None = None
    shared: Shared = field(default_factory=dict, repr=False, compare=False)
    raised: dict[str, tuple[float, float]] = field(default_factory=dict)
    step_wdt: float | None = None

    @property
    def gains(self) -> dict[str, float]:
        """Each loop's gain as flown."""
        return {c.gain: c.value for c in self.loops}

    @property
    def lowered(self) -> tuple[LoopCheck, ...]:
        return tuple(c for c in self.loops if c.derived_value is not None)

    @property
    def stable(self) -> bool:
        return self.growth_per_s < STABLE_TOL_PER_S

    def lines(self) -> list[tuple[str, str]]:
        """(``note`` or ``warning``, the line) to say before the run: one line where derived
        gains were lowered, one where the loop as flown grows; none where all is well."""
        out = []
        if self.raised:
            moves = "; ".join(f"{k} {a:.4g} -> {b:.4g} (x{b / a:.3g})" for k, (a, b) in self.raised.items())
            out.append(
                (
                    "note",
                    "derived returning-wave impedance raised: lowering the gains could not make the loop "
                    f"stable with the design rule's sqrt(k m): {moves}",
                )
            )
        if self.lowered:
            moves = "; ".join(
                f"{c.gain} {c.derived_value:.4g} -> {c.value:.4g} (x{c.value / c.derived_value:.3g})"  # type: ignore[operator]
                for c in self.lowered
            )
            out.append(("note", f"derived gains lowered to keep a gain margin of {tn.MARGIN:g} on every loop: {moves}"))
        if self.step_wdt is not None:
            out.append(
                (
                    "warning",
                    f"controller: gains not checked: the plant's stiffest mode is beyond RK4 at this step "
                    f"(omega dt = {self.step_wdt:.3g}), so the loop grows (+{self.growth_per_s:.4g} 1/s) whatever "
                    "the gains; see the simulation.timestep_s warning",
                )
            )
            return out
        if not self.stable:
            derived = [c.gain for c in self.loops if c.source == "derived"]
            given = [c for c in self.loops if c.source != "derived"]
            what = ", ".join(f"{c.gain} = {c.value:.4g}" for c in given) or "these gains"
            flown = {c.gain: c.value for c in self.loops}
            hint = (
                "; tune suggests " + ", ".join(f"{k} = {v:.4g}" for k, v in self.suggestion.items())
                if self.suggestion is not None and self.suggestion != flown
                else "; give the gains in [controller]"
            )
            why = (
                f"the derived {', '.join(derived)} could not be made stable by lowering them"
                if derived
                else f"the closed loop with {what} is UNSTABLE"
            )
            out.append(
                (
                    "warning",
                    f"controller: {why} (growth {self.growth_per_s:+.4g} 1/s); flown as it is{hint} (wbc-mujoco tune)",
                )
            )
        return out

    @property
    def outcome(self) -> str:
        """One word for tables: ``held`` (as derived), ``lowered``, ``raised`` (a Z0 raised,
        gains perhaps lowered too) or ``unstable`` (flown as it is, warned)."""
        if self.step_wdt is not None:
            return "step"
        if not self.stable:
            return "unstable"
        return "raised" if self.raised else ("lowered" if self.lowered else "held")

    def as_dict(self) -> dict[str, Any]:
        return {
            "margin_required": tn.MARGIN,
            "stable": self.stable,
            "max_growth_rate_per_s": self.growth_per_s,
            "loops": [c.as_dict() for c in self.loops],
            "lowered": [c.gain for c in self.lowered],
            "suggestion": self.suggestion,
            "raised": {k: {"derived": a, "flown": b} for k, (a, b) in self.raised.items()},
            "step_omega_dt": self.step_wdt,
        }


def derived_gains(scenario: Scenario) -> tuple[str, ...]:
    """The loop gains the spec derives from the plant (none where it offers no such rule)."""
    return tuple(scenario.controller.derived_gains(scenario.plant))


def _stable_up_to_margin(scenario: Scenario, gains: dict[str, float], name: str, at_one: bool, shared: Shared) -> bool:
    """Stable at f = 1 and at tune's grid points up to MARGIN (sqrt 2, 2): what ``tune.margin``
    walks first, without searching further (the common case costs two eigen-analyses a loop)."""
    if not at_one:
        return False
    n = round(math.log(tn.MARGIN) / math.log(tn.STEP))
    return all(
        tn.growth_rate(scenario, {**gains, name: gains[name] * tn.STEP**k}, shared) < STABLE_TOL_PER_S
        for k in range(1, n + 1)
    )


def _lowered_factor(m: tn.LoopMargin) -> float | None:
    """The factor that gives this loop MARGIN below its upper limit without going under its
    lower limit / MARGIN (the stable interval's centre where it is narrower); None: none."""
    if m.upper is None:  # no upper limit: a lower gain cannot help
        return None
    hi = m.upper[0] / tn.MARGIN
    if m.lower is not None and m.lower[1] * tn.MARGIN > hi:
        return math.sqrt(m.lower[1] * m.upper[0])
    return min(1.0, hi) if m.stable_at_one else hi


def _joint_factor(scenario: Scenario, gains: dict[str, float], names: tuple[str, ...], shared: Shared) -> float | None:
    """The factor on every derived gain together that keeps MARGIN below where the closed
    loop turns stable, down tune's grid (1/sqrt 2, 1/2, ...) to 1 / RANGE and bisected to
    ``tune.TOLERANCE``; None: none in the range."""

    def stable(f: float) -> bool:
        return tn.growth_rate(scenario, {**gains, **{g: gains[g] * f for g in names}}, shared) < STABLE_TOL_PER_S

    unstable = 1.0
    for k in range(1, round(math.log(tn.RANGE) / math.log(tn.STEP)) + 1):
        f = tn.STEP**-k
        if stable(f):
            while unstable / f > 1.0 + tn.TOLERANCE:
                mid = math.sqrt(f * unstable)
                f, unstable = (mid, unstable) if stable(mid) else (f, mid)
            return f / tn.MARGIN
        unstable = f
    return None


def check_gains(scenario: Scenario, shared: Shared | None = None) -> GainCheck | None:
    """The gains the run flies, checked (module docstring); None for a controller the
    analysis cannot judge (no linear form, timed sensors) or that offers no gains.

    Where derived gains cannot be made stable by lowering them, a derived Z0 is raised
    (module docstring) and the gains are checked again there."""
    shared = {} if shared is None else shared
    if analysable(scenario) and tn.loop_gains(scenario) and (wdt := step_unstable(scenario)) is not None:
        return _unjudged(scenario, shared, wdt)  # no gain helps: the step does
    check = _check(scenario, shared)
    if check is None or check.stable:
        return check
    if derived_gains(scenario):
        raised = _raised_impedance(scenario, tn.loop_gains(scenario) or {}, shared)
        if raised is not None:
            name, (derived, flown) = raised
            again = _check(tn.with_gains(scenario, {name: flown}), shared)
            if again is not None and again.stable:
                return dataclasses.replace(again, raised={name: (derived, flown)})
    # no better: flown as it is (the design rule's Z0 kept), with tune's suggestion in the warning
    full = [tn.margin(check.scenario, dict(check.gains), g, full=False, shared=shared) for g in check.gains]
    return dataclasses.replace(check, suggestion=tn.suggest(check.scenario, full, shared=shared).gains)


def check_derived(scenario: Scenario, shared: Shared | None = None) -> tuple[Scenario, GainCheck | None]:
    """The scenario to fly and its check, for the studies that fly many (sweeps, compare):
    checked only where the spec derives gains from the plant (given gains are flown as given
    and the run command warns about them), else the scenario as it is and None."""
    if not derived_gains(scenario):
        return scenario, None
    check = check_gains(scenario, shared)
    return (scenario, None) if check is None else (check.scenario, check)


def _unjudged(scenario: Scenario, shared: Shared, wdt: float) -> GainCheck:
    """The gains as the file and the rule give them, unchanged: the plant's stiffest mode is
    beyond the integrator's stability at this step, so the loop grows whatever the gains and
    lowering them would only hide the cause (the sanity warning names the step to use)."""
    gains = tn.loop_gains(scenario) or {}
    growth = tn.growth_rate(scenario, gains, shared)
    derived = derived_gains(scenario)
    loops = tuple(
        LoopCheck(
            gain=g,
            value=v,
            source="derived" if g in derived else ("file" if f"controller.{g}" in scenario.given else "default"),
            derived_value=None,
            upper_factor=None,
            upper_factor_at_least=None,
            stable=growth < STABLE_TOL_PER_S,
        )
        for g, v in gains.items()
    )
    return GainCheck(scenario, loops, growth, None, shared, step_wdt=wdt)


def _raised_impedance(
    scenario: Scenario, gains: dict[str, float], shared: Shared
) -> tuple[str, tuple[float, float]] | None:
    """The derived Z0 to raise and (its value, the raised value), or None where raising none
    of them lowers the growth rate (module docstring)."""
    base = tn.growth_rate(scenario, gains, shared)
    best: tuple[float, str, list[float]] | None = None
    for name, value in scenario.controller.derived_impedances(scenario.plant).items():
        rates = [tn.growth_rate(scenario, {**gains, name: value * f}, shared) for f in Z0_FACTORS]
        if rates[-1] < base and (best is None or rates[-1] < best[0]):
            best = (rates[-1], name, rates)
    if best is None:
        return None
    end, name, rates = best
    k = next(i for i, r in enumerate(rates) if r - end <= Z0_PLATEAU * (base - end))
    value = scenario.controller.derived_impedances(scenario.plant)[name]
    return name, (value, value * Z0_FACTORS[min(k + 1, len(Z0_FACTORS) - 1)])


def _check(scenario: Scenario, shared: Shared) -> GainCheck | None:
    """``check_gains`` without raising an impedance or suggesting gains.

    Each derived loop is first checked at f = sqrt 2 and 2 only; one that fails there has
    its margin bisected (``tune.margin``) and is lowered. Given loops are not searched: the
    closed loop as given is analysed once (the run's own analysis reuses its linearisation)."""
    gains = tn.loop_gains(scenario)
    if not gains or not analysable(scenario):
        return None
    derived = derived_gains(scenario)
    first = dict(gains)
    searched: dict[str, tn.LoopMargin] = {}
    holds: dict[str, bool] = {}
    growth = math.inf
    for _ in range(ROUNDS + 1):
        growth = tn.growth_rate(scenario, gains, shared)
        at_one = growth < STABLE_TOL_PER_S
        holds = {g: _stable_up_to_margin(scenario, gains, g, at_one, shared) for g in derived}  # given: as given
        searched = {g: tn.margin(scenario, gains, g, full=False, shared=shared) for g in derived if not holds[g]}
        short = sorted(searched, key=lambda g: searched[g].stable_at_one)  # an unstable loop first
        factors = {g: _lowered_factor(searched[g]) for g in short}
        name = next((g for g in short if (f := factors[g]) is not None and f < 1.0), None)
        if name is not None:
            gains[name] *= factors[name]  # type: ignore[operator]
            growth = math.nan  # not yet analysed at these gains
            continue
        joint = None if at_one or not short else _joint_factor(scenario, gains, derived, shared)
        if joint is None:
            break  # all hold, or no lower gain helps: flown, and said
        for g in derived:  # several loops grow at once: no one of them alone can be judged
            gains[g] *= joint
        growth = math.nan
    lowered = {g: gains[g] for g in derived if gains[g] != first[g]}
    flown = tn.with_gains(scenario, lowered) if lowered else scenario
    if math.isnan(growth):  # the rounds ran out just after a change
        growth = tn.growth_rate(scenario, gains, shared)
    loops = tuple(
        LoopCheck(
            gain=g,
            value=gains[g],
            source="derived" if g in derived else ("file" if f"controller.{g}" in scenario.given else "default"),
            derived_value=first[g] if gains[g] != first[g] else None,
            upper_factor=searched[g].upper_factor if g in searched else None,
            upper_factor_at_least=tn.MARGIN if holds.get(g) else None,
            stable=growth < STABLE_TOL_PER_S,
        )
        for g in gains
    )
    return GainCheck(flown, loops, growth, None, shared)
