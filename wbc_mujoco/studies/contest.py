"""The contest of a compare file's ``[contest]``: every controller at the same actuator
limits, each one's free gains chosen by the same search for the same objective.

The objective: the least 2 % settling time of the run at the common limits (the one
settling definition, ``analysis/settling.py``: every point, the tips among them, within 2 %
of the manoeuvre's largest move, held for the dwell), subject to every loop keeping a
factor ``MARGIN`` (2, tune's) from instability on both sides. The search, per controller,
on the nominal plant at the limits:

1. tune's loop margins at the file's gains and tune's suggestion (``analysis/tune.py``:
   each loop gain the spec offers, ``spec.tunable``, scaled for the fastest decay of the
   least-damped mode the controller damps, margin 2 on every loop);
2. candidates along the path from the file's gains g to the suggestion's g f: g f^s for
   s in ``STEPS`` (0: the file's own design, 0.5: midway, 1: the suggestion). The decay
   tune maximises is linear and knows nothing of the limits; the path is what the
   simulation below judges;
3. a candidate is feasible when every loop keeps MARGIN on both sides by both measures:
   tune's loop margins found again at that candidate (``tune.margin``, ``keeps_margin``)
   and the frequency-domain gain margin of each loop broken at its actuator command
   (``analysis/margins``: gain margin >= 2, a lower gain margin <= 1/2, stable);
4. every feasible candidate is flown over the horizon at the limits; the design is the
   feasible one of least settling time (a run that does not settle, or diverges, counts
   as infinitely slow), the earlier in ``STEPS`` on a tie, so the file's own design is kept
   unless another is faster. No feasible candidate: the file's design is flown, marked
   ``feasible: false``.

Then the chosen designs are flown as a compare file's controllers are (``studies/compare``:
the nominal run, its margins and, with ``[robustness]``, the Monte Carlo of those designs,
each at the limits), beside the untuned table (the file's designs on the base's own
actuators, nominal only).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis import tune as tn
from wbc_mujoco.analysis.margins import LoopMargins, scenario_margins
from wbc_mujoco.config.compare import Compare
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.studies.compare import CompareOutcome, compare_json, run_compare
from wbc_mujoco.studies.pool import default_executor, single_threaded_blas, stop_now

__all__ = [
    "MARGIN",
    "STEPS",
    "ContestOutcome",
    "contest_json",
    "design_controller",
    "frequency_margins_kept",
    "limited",
    "run_contest",
]

MARGIN: Final = tn.MARGIN  # every loop this factor from instability, both sides
STEPS: Final = {"untuned": 0.0, "midway": 0.5, "suggestion": 1.0}  # g f^s along the path to tune's suggestion
OBJECTIVE: Final = "settling_time_s"

Progress = Callable[[float], None]


def limited(compare: Compare) -> Compare:
    """The compare file with the contest's limits on the base (and no contest)."""
    assert compare.contest is not None
    return dataclasses.replace(compare, base=compare.contest.limited(compare.base), contest=None)


def frequency_margins_kept(margins: dict[str, LoopMargins] | None) -> bool:
    """Every loop broken at its actuator is stable with gain margin >= MARGIN (none: no
    phase crossover, infinite) and a lower gain margin <= 1 / MARGIN (none: not conditional)."""
    if not margins:
        return False
    return all(
        m.stable
        and (m.gain_factor is None or m.gain_factor >= MARGIN)
        and (m.lower_gain_factor is None or m.lower_gain_factor <= 1.0 / MARGIN)
        for m in margins.values()
    )


def _extreme(values: list[float | None], pick: Callable[..., float]) -> float | None:
    found = [v for v in values if v is not None]
    return pick(found) if found else None


def _fly(scenario: Scenario, engine: str) -> dict[str, Any]:
    """One run at the limits: its settling time and the peak delivered force and torque."""
    traj = run_scenario(scenario, allow_divergence=True, engine=engine)
    kind = scenario.plant_kind
    linear = [i for i, axis in enumerate(kind.axes) if axis not in kind.angular_axes]
    angular = [i for i, axis in enumerate(kind.axes) if axis in kind.angular_axes]
    applied = np.asarray(traj.applied)
    settling = None if traj.diverged else kind.metrics(traj).settling_time_s
    return {
        "settling_time_s": settling,
        "diverged": bool(traj.diverged),
        "applied_force_axis_peak_n": float(np.abs(applied[:, linear]).max(initial=0.0)),
        "applied_force_peak_n": float(np.linalg.norm(applied[:, linear], axis=1).max(initial=0.0)),
        "applied_torque_peak_nm": float(np.abs(applied[:, angular]).max(initial=0.0)) if angular else None,
    }


def design_controller(compare: Compare, name: str, engine: str = "python") -> dict[str, Any]:
    """The contest's search for one controller (module docstring) on ``compare`` (already at
    the limits, ``limited``): the chosen spec and every candidate's figures. Module-level and
    picklable, like ``studies.compare.run_nominal``."""
    scenario = compare.scenario(name)
    gains = tn.loop_gains(scenario)
    assert gains, f"{name}: the compare file's check lets only controllers with loop gains into a contest"
    shared: dict[Any, Any] = {}  # the plant linearised once: the gains change only the controller
    margins = [tn.margin(scenario, gains, g, full=False, shared=shared) for g in gains]
    suggestion = tn.suggest(scenario, margins, shared=shared)
    candidates: list[dict[str, Any]] = []
    seen: list[dict[str, float]] = []
    for label, step in STEPS.items():
        trial = {g: gains[g] * suggestion.factors[g] ** step for g in gains}
        if any(all(math.isclose(trial[g], s[g], rel_tol=1e-12) for g in gains) for s in seen):
            continue  # the suggestion kept this loop's gains: the same design again
        seen.append(trial)
        at = tn.with_gains(scenario, trial)
        loops = margins if step == 0.0 else [tn.margin(scenario, trial, g, full=False, shared=shared) for g in gains]
        frequency = scenario_margins(at, modes=False)
        feasible = all(tn.keeps_margin(m) for m in loops) and frequency_margins_kept(frequency)
        factors = frequency.values() if frequency else []
        candidate = {
            "name": label,
            "step": step,
            "gains": trial,
            "feasible": feasible,
            "loop_margins": [
                {
                    "gain": m.gain,
                    "stable": m.stable_at_one,
                    "upper_factor": m.upper_factor,
                    "lower_factor": m.lower_factor,
                }
                for m in loops
            ],
            "gain_margin_factor": _extreme([m.gain_factor for m in factors], min),
            "lower_gain_margin_factor": _extreme([m.lower_gain_factor for m in factors], max),
            "flown": feasible,
            **(_fly(at, engine) if feasible else {}),
        }
        candidates.append(candidate)

    def slowness(c: dict[str, Any]) -> float:
        t = c.get("settling_time_s")
        return math.inf if t is None else float(t)

    kept = [c for c in candidates if c["feasible"]]
    chosen = min(kept, key=slowness) if kept else candidates[0]  # min keeps the first of a tie
    spec = tn.with_gains(scenario, chosen["gains"]).controller
    return {
        "name": name,
        "spec": spec,
        "feasible": bool(kept),
        "chosen": chosen["name"],
        "gains": chosen["gains"],
        "untuned_gains": gains,
        "factors": {g: chosen["gains"][g] / gains[g] for g in gains},
        "suggestion_reached": suggestion.reached,
        "candidates": candidates,
    }


@dataclass
class ContestOutcome:
    """What a contest found.

    Attributes:
        untuned: the file's designs on the base's own actuators, nominal only.
        designs: name -> ``design_controller``'s result, in file order.
        tuned: the chosen designs at the limits, nominal and (with [robustness]) dispersed.
    """

    compare: Compare
    untuned: CompareOutcome
    designs: dict[str, dict[str, Any]]
    tuned: CompareOutcome


def _phase(progress: Progress | None, lo: float, hi: float) -> Progress | None:
    return None if progress is None else (lambda f: progress(lo + (hi - lo) * f))


def run_contest(
    compare: Compare,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
    engine: str = "python",
) -> ContestOutcome:
    """The untuned table, the search for every controller and the chosen designs flown
    (``run_compare``'s arguments; one pool for the three, closed here if made here)."""
    assert compare.contest is not None
    untuned_file = dataclasses.replace(compare, robustness=None, contest=None)
    at_limits = limited(compare)
    own = executor is None
    blas = single_threaded_blas(own)
    blas.__enter__()
    pool = default_executor(4 * len(compare.names), workers) if executor is None else executor
    interrupted = False
    try:
        untuned = run_compare(untuned_file, executor=pool, progress=_phase(progress, 0.0, 0.2), engine=engine)
        futures = {name: pool.submit(design_controller, at_limits, name, engine) for name in compare.names}
        designs = {}
        for i, (name, future) in enumerate(futures.items()):
            designs[name] = future.result()
            if progress is not None:
                progress(0.2 + 0.3 * (i + 1) / len(futures))
        tuned_file = dataclasses.replace(at_limits, controllers=tuple((n, designs[n]["spec"]) for n in compare.names))
        tuned = run_compare(tuned_file, executor=pool, progress=_phase(progress, 0.5, 1.0), engine=engine)
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        if own and interrupted and isinstance(pool, ProcessPoolExecutor):
            stop_now(pool)
        elif own:
            pool.shutdown(wait=True, cancel_futures=True)
        blas.__exit__(None, None, None)
    return ContestOutcome(compare, untuned, designs, tuned)


def contest_json(outcome: ContestOutcome) -> dict[str, Any]:
    """The compare JSON of the untuned designs (``compare_json``; no robustness) with
    ``contest``: limits, margin, objective, steps, controllers (the chosen designs' metrics
    at the limits), designs (per controller: feasible, chosen, gains, untuned_gains,
    factors, suggestion_reached, candidates), margins, time_optimal_s, bound_s, robustness
    (of the chosen designs)."""
    tuned = compare_json(outcome.tuned)
    designs = {name: {k: v for k, v in d.items() if k not in ("name", "spec")} for name, d in outcome.designs.items()}
    assert outcome.compare.contest is not None
    return compare_json(outcome.untuned) | {
        "contest": {
            "limits": outcome.compare.contest.as_dict(outcome.compare.base),
            "margin": MARGIN,
            "objective": OBJECTIVE,
            "steps": dict(STEPS),
            "controllers": tuned["controllers"],
            "designs": designs,
            "margins": tuned["margins"],
            "time_optimal_s": tuned["time_optimal_s"],
            "bound_s": tuned["bound_s"],
            "robustness": tuned["robustness"],
        }
    }
