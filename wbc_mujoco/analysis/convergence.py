"""Step-halving convergence of a scenario's metrics and growth rate (the rule of docs/numerics.md).

The rule: halving the step changes every metric by less than 0.5 %, or by less than the
metric's noise floor where the value itself sits at that floor (a final error that is
round-off, a settling time that can only move by a sample). Each step size is a fresh
run of the scenario with ``simulation.timestep_s`` replaced (the control period follows
it: ``control_period_steps`` is kept), and a fresh eigen-analysis at that step.

Used by ``benchmarks/convergence.py`` (the table) and ``tests/sim/test_convergence.py``
(the rule, for every controller type).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.sim.run import run_scenario

__all__ = ["RULE_RELATIVE", "Change", "Convergence", "flatten", "step_convergence", "with_step"]

RULE_RELATIVE: Final = 0.005
POINT_KEYS: Final = ("settling_time_s", "overshoot_pct", "rise_time_s", "final_error_m", "final_error_rad")
TOP_KEYS: Final = (
    "force_peak_n",
    "force_impulse_ns",
    "torque_peak_nm",
    "torque_impulse_nms",
    "f0_peak_n",
    "f0_abs_impulse_ns",
)
TOP_KEYS_AT_ZERO: Final = ("f0_impulse_ns",)  # int f0 dt of a chain: zero at rest (momentum), so a floor
AT_HORIZON: Final = ("final_error_m", "final_error_rad")
GROWTH: Final = "max_growth_rate_per_s"
FLOOR: Final = {
    "final_error_m": 1e-6,  # m: below this a final error is the numerics' own (Fig. 1: 1e-10 m)
    "final_error_rad": 1e-6,  # rad
    "overshoot_pct": 0.01,  # percentage points
    "f0_impulse_ns": 1e-6,  # N s
    GROWTH: 1e-6,  # 1/s: the stability analysis' STABLE_TOL_PER_S
}


def with_step(scenario: Scenario, timestep_s: float, horizon_s: float | None = None) -> Scenario:
    """The scenario at another physics step (and, if given, another horizon)."""
    sim = dataclasses.replace(scenario.simulation, timestep_s=timestep_s)
    return dataclasses.replace(scenario, simulation=sim, horizon_s=horizon_s or scenario.horizon_s)


def flatten(metrics: dict[str, Any] | None, at_horizon: bool = True) -> dict[str, float | None]:
    """The metrics the rule speaks of, as 'point.key' -> value ({} for a diverged run);
    without ``at_horizon`` those that are values at the horizon (final errors, int f0 dt)
    are left out."""
    out: dict[str, float | None] = {}
    horizon_keys = {*AT_HORIZON, *TOP_KEYS_AT_ZERO}
    for name, value in (metrics or {}).items():
        if isinstance(value, dict):
            keys = [k for k in POINT_KEYS if k in value and (at_horizon or k not in horizon_keys)]
            out.update({f"{name}.{k}": value[k] for k in keys})
        elif value is not None and (name in TOP_KEYS or (name in TOP_KEYS_AT_ZERO and at_horizon)):
            out[name] = value  # (None: not defined for this plant, e.g. the motor force of a kinematic actuator)
    return out


@dataclass(frozen=True)
class Change:
    """One metric at each step size (coarse to fine) and the floor it is judged against.

    Attributes:
        metric: 'point.key', a top-level key, or ``max_growth_rate_per_s``.
        values: the metric at each step (None: not defined there, e.g. never settled).
        floor: an absolute change below this passes whatever its relative size.
    """

    metric: str
    values: tuple[float | None, ...]
    floor: float

    def relative(self) -> list[float | None]:
        """|v_i - v_(i+1)| / |v_(i+1)| for each halving (None where undefined)."""
        out: list[float | None] = []
        for a, b in zip(self.values, self.values[1:], strict=False):
            out.append(None if a is None or b is None or b == 0 else abs(a - b) / abs(b))
        return out

    @property
    def holds(self) -> bool:
        """Every halving moves the metric by < 0.5 % or by less than the floor; a metric
        defined at one step but not the next (settles at one step only) fails."""
        for a, b in zip(self.values, self.values[1:], strict=False):
            if (a is None) != (b is None):
                return False
            if a is not None and b is not None and abs(a - b) > max(RULE_RELATIVE * abs(b), self.floor):
                return False
        return True

    @property
    def at_floor(self) -> bool:
        """Every change is below the floor (the relative size says nothing then)."""
        pairs = zip(self.values, self.values[1:], strict=False)
        return all(a is None or b is None or abs(a - b) <= self.floor for a, b in pairs)


@dataclass(frozen=True)
class Convergence:
    """A scenario's metrics and growth rate at each step size."""

    scenario_id: str
    steps_s: tuple[float, ...]
    diverged: tuple[bool, ...]
    changes: tuple[Change, ...]

    @property
    def holds(self) -> bool:
        return len(set(self.diverged)) == 1 and all(c.holds for c in self.changes)

    def worst(self) -> Change | None:
        """The metric with the largest relative change that is not at its floor."""
        live = [c for c in self.changes if not c.at_floor and any(r is not None for r in c.relative())]
        return max(live, key=lambda c: max(r for r in c.relative() if r is not None), default=None)


def step_convergence(
    scenario: Scenario, steps_s: Sequence[float], horizon_s: float | None = None, engine: str = "python"
) -> Convergence:
    """Run and analyse the scenario at each step size (coarse to fine).

    Args:
        scenario: the base scenario.
        steps_s: physics steps, e.g. (dt, dt/2, dt/4).
        horizon_s: a shorter horizon for the runs (the peaks, overshoots and settling times
            the rule is about come early); the values at the horizon (final errors, int f0
            dt) are then left out, since they are not the scenario's.
        engine: the closed loop's (``sim.loop.run_loop``: the compiled one equals the
            Python one where it has a form of every piece, and falls back where not).
    """
    flats, diverged, growth = [], [], []
    for dt in steps_s:
        sc = with_step(scenario, dt, horizon_s)
        traj = run_scenario(sc, allow_divergence=True, engine=engine)
        diverged.append(traj.diverged)
        metrics = None if traj.diverged else sc.plant_kind.metrics(traj).as_dict()
        flats.append(flatten(metrics, at_horizon=horizon_s is None))
        result = analyse(sc, verdict=False)
        growth.append(None if result is None else result.max_growth_rate_per_s)
    period = steps_s[0] * scenario.simulation.control_period_steps
    keys = list(dict.fromkeys(k for f in flats for k in f))
    changes = [
        Change(k, tuple(f.get(k) for f in flats), period if k.endswith("settling_time_s") else _floor(k)) for k in keys
    ]
    changes.append(Change(GROWTH, tuple(growth), FLOOR[GROWTH]))
    return Convergence(scenario.id, tuple(steps_s), tuple(diverged), tuple(changes))


def _floor(key: str) -> float:
    return FLOOR.get(key.rsplit(".", 1)[-1], 0.0)
