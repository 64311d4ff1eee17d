"""The comparison study: every controller of a compare file on the same plant and manoeuvre,
the rigid time-optimal bound, and each design's robustness to model error.

Per controller (``compare_metrics``; the JSON's ``controllers.NAME``):

* settling_time_s: the run's settling time (``analysis/settling.py``: every point within 2 %
  of the manoeuvre's largest move, the attitude within 2 % of its slew, held for the dwell),
  None if it did not settle within the horizon or the run diverged;
* settling_after_reference_s: the same counted from the end of the reference (its last
  ramp's end): the time the controller itself takes once the command stops moving;
* residual_m: the residual vibration after the move, the largest over those points of
  max |p - mean p| over the last 5 s of the run (``analysis/metrics.residual``);
* force_peak_n, force_impulse_ns, torque_peak_nm: of the commanded |f| and |M_c|;
* attitude_error_rad: the final attitude error (None for a chain);
* stable: the linearised closed loop at the target is not unstable (``analysis/stability``)
  and the run did not diverge;
* stability: the one vocabulary (``verdict.stability_word``): stable, marginal or unstable
  (from the largest growth rate: the comparison does not judge), or diverged.

time_optimal_s: the least rest-to-rest time of the plant frozen rigid moved along the
straight line to the target by bang-bang force of the peak |f| the ``bound_from`` run used,
2 sqrt(d M / F) (``controllers/time_optimal.py``); for a slew also 2 sqrt(|dtheta| J / tau)
with its peak torque, the larger of the two. No controller with that force can beat it.
The peak is what the actuators can deliver of the commanded one: on thrusters or saturated
motors at most their capability along the line (``actuators/capability.py``), not the
519 N a controller may ask of 20 N-per-axis jets.
reference_end_s: when the reference flown reaches its final value; bound_s: the bound for
the manoeuvre as flown, the later of the two: a controller that follows the reference is
not at rest at the target before the reference is (a 20 s ramp cannot be finished in 2 s).

Quantiles: ``runs`` and ``p95_is_max``: with fewer than ``P95_MIN_RUNS`` (20) runs the
inverted-CDF p95, the ceil(0.95 n)-th smallest, is the largest, and is marked so.
* what each ``[[disturbances]]`` did (``analysis/rejection.py``): ``{name}_peak_m``,
  ``{name}_offset_m``, ``{name}_recovery_s``, ...;
* and what the run's hardware did, from its metrics whatever the kind
  (``Metrics.hardware()``, each group's fields prefixed by its name): ``thrusters_propellant_kg``,
  ``thrusters_firings``, ``wheel_momentum_final_nms``, ``wheel_saturated_s``, ...
  (d, the distance of the bound, is along the kind's linear axes; a six-DOF kind gives no
  scalar J: its bound is the translation's).

Robustness: each controller is designed once, on the nominal plant, and flown on every
dispersed plant of the Monte Carlo (planar spacecraft: in one ``mujoco.batch.Batch`` per
chunk, ``sim/batch.run_batch``; a chain: run by run), each run with its own eigen-analysis
of that nominal design on that plant. Quantiles are empirical (inverted CDF, no
interpolation) over all runs, a run that never settles (or diverged) counting as infinite
time, or residual if it diverged; an infinite quantile is null in the JSON.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.actuators.capability import capability
from wbc_mujoco.analysis.margins import scenario_margins, worst
from wbc_mujoco.analysis.pointing import pointing_summary, run_pointing
from wbc_mujoco.analysis.rejection import rejection
from wbc_mujoco.analysis.stability import StabilityResult, analyse
from wbc_mujoco.analysis.variants import variant_analyses
from wbc_mujoco.analysis.verdict import stability_word
from wbc_mujoco.config.compare import Compare
from wbc_mujoco.controllers.time_optimal import rest_to_rest_time_s
from wbc_mujoco.sim.batch import run_batch
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.compare_figure import figure_data
from wbc_mujoco.studies.pool import default_executor, single_threaded_blas, stop_now

__all__ = [
    "CHUNK_RUNS",
    "P95_MIN_RUNS",
    "QUANTILES",
    "CompareOutcome",
    "compare_json",
    "compare_metrics",
    "p95_is_max",
    "run_compare",
    "summarize_runs",
    "time_optimal_s",
]

CHUNK_RUNS: Final = 8  # Monte Carlo runs per task (one Batch)
QUANTILES: Final = {"p50": 50.0, "p95": 95.0, "max": 100.0}
P95_MIN_RUNS: Final = 20  # ceil(0.95 n) < n: below this many runs the p95 is the maximum
FIGURE_POINTS: Final = 2000  # samples kept per line for the overlay figure

Progress = Callable[[float], None]


# the numbers every controller's row has (module docstring); a row's others are its hardware's
METRIC_KEYS: Final = (
    "settling_time_s",
    "settling_after_reference_s",
    "residual_m",
    "force_peak_n",
    "force_impulse_ns",
    "torque_peak_nm",
    "attitude_error_rad",
)


def compare_metrics(
    kind: Any, traj: Trajectory, stability: StabilityResult | None, reference_end_s: float = 0.0
) -> dict[str, Any]:
    """The numbers of one run (see the module docstring); ``reference_end_s``: when the
    reference stops moving."""
    word = None if stability is None else stability_word(stability.verdict, stability.max_growth_rate_per_s)
    stable = word != "unstable" and not traj.diverged
    if traj.diverged:
        return dict.fromkeys(METRIC_KEYS, None) | {"stable": False, "stability": "diverged"}
    metrics = kind.metrics(traj)
    d = metrics.as_dict()
    settling = metrics.settling_time_s
    attitude = d.get("attitude")
    hardware = {f"{group}_{name}": v for group, m in metrics.hardware().items() for name, v in m.items()}
    return {
        "settling_time_s": settling,
        "settling_after_reference_s": None if settling is None else max(0.0, settling - reference_end_s),
        "residual_m": max(d[p]["residual_m"] for p in metrics.furthest),
        "force_peak_n": d.get("force_peak_n"),
        "force_impulse_ns": d.get("force_impulse_ns"),
        "torque_peak_nm": d.get("torque_peak_nm"),
        "attitude_error_rad": None if attitude is None else attitude["final_error_rad"],
        "stable": bool(stable),
        "stability": word,
        **hardware,
    }


def time_optimal_s(compare: Compare, row: dict[str, Any], torque: bool = True) -> float | None:
    """The rigid rest-to-rest bound with the peak force (and torque) of ``row``; None if that
    run has no peak (it diverged) or nothing moves."""
    kind, plant, final = compare.base.plant_kind, compare.base.plant, compare.base.reference.final
    body = kind.rigid_body(plant)
    bounds = []
    linear = [i for i, axis in enumerate(kind.axes) if axis not in kind.angular_axes]
    line = final[linear]
    distance = float(np.linalg.norm(line))
    actuators, n_command = kind.actuator(plant), len(kind.axes)

    def delivered(peak: float, direction: np.ndarray) -> float:  # no more than the actuators can give
        limit = capability(actuators, np.pad(direction, (0, max(0, n_command - direction.size)))[:n_command])
        return peak if limit is None else min(peak, limit)

    force = row.get("force_peak_n")
    if distance > 0 and force:
        bounds.append(rest_to_rest_time_s(distance, body.mass_kg, delivered(force, line / distance)))
    peak_torque = row.get("torque_peak_nm")
    angular = [i for i, axis in enumerate(kind.axes) if axis in kind.angular_axes]
    if torque and len(angular) == 1 and final[angular[0]] != 0 and peak_torque and body.inertia_kgm2 is not None:
        spin = np.zeros(n_command)
        spin[angular[0]] = float(np.sign(final[angular[0]]))
        bounds.append(rest_to_rest_time_s(float(final[angular[0]]), body.inertia_kgm2, delivered(peak_torque, spin)))
    return max(bounds) if bounds else None


REJECTION_KEYS: Final = ("peak_m", "peak_rad", "offset_m", "recovery_s", "residual_m")  # per disturbance, by name


def run_nominal(compare: Compare, name: str, engine: str = "python") -> dict[str, Any]:
    """One controller on the nominal plant: its metrics, its analysis and its figure data.
    A module-level function of picklable arguments (any executor can run it); ``engine``:
    the closed loop's (``sim.loop.run_loop``)."""
    scenario = compare.scenario(name)
    controller = scenario.make_controller()
    traj = run_scenario(scenario, allow_divergence=True, engine=engine, controller=controller)
    stability = analyse(scenario, verdict=False, controller=controller)
    margins = scenario_margins(scenario, controller, modes=False)
    rejected = rejection(scenario, traj) or {}
    disturbed = {f"{d}_{key}": e[key] for d, e in rejected.items() for key in REJECTION_KEYS if e.get(key) is not None}
    return {
        "name": name,
        "margins": None if margins is None else worst(margins),
        "pointing": pointing_summary(run_pointing(scenario, traj, stability)),
        "metrics": compare_metrics(scenario.plant_kind, traj, stability, scenario.reference.end_s) | disturbed,
        "max_growth_rate_per_s": None if stability is None else stability.max_growth_rate_per_s,
        "diverged_at_s": traj.diverged_at_s,
        "figure": figure_data(traj, FIGURE_POINTS),
    }


def run_robustness(compare: Compare, name: str, runs: Sequence[int], engine: str = "python") -> list[dict[str, Any]]:
    """The nominal design of one controller flown on some dispersed plants: per run its
    settling time, residual and stability. Module-level and picklable, like ``run_nominal``."""
    controller = compare.scenario(name).make_controller()  # designed once, on the nominal plant
    variants = [compare.variant(name, run) for run in runs]
    kind = compare.base.plant_kind
    if kind.batches:
        trajectories = run_batch(variants, controller=controller, engine=engine)
        stabilities = variant_analyses(variants, controller)
    else:
        trajectories = [run_scenario(v, allow_divergence=True, engine=engine, controller=controller) for v in variants]
        stabilities = [analyse(v, verdict=False, controller=controller) for v in variants]
    out = []
    for run, variant, traj, stability in zip(runs, variants, trajectories, stabilities, strict=True):
        row = compare_metrics(kind, traj, stability, variant.reference.end_s)
        growth = None if stability is None else stability.max_growth_rate_per_s
        out.append(
            {"run": run, **{k: row[k] for k in ("settling_time_s", "residual_m", "stable")}, "growth_per_s": growth}
        )
    return out


def _quantiles(values: list[float]) -> dict[str, float | None]:
    arr = np.array(values, dtype=float)
    out: dict[str, float | None] = {}
    for key, q in QUANTILES.items():
        v = float(np.percentile(arr, q, method="inverted_cdf"))
        out[key] = v if math.isfinite(v) else None
    return out


def p95_is_max(runs: int) -> bool:
    """The inverted-CDF p95 of this many values is their largest (fewer than ``P95_MIN_RUNS``)."""
    return math.ceil(0.95 * runs) >= runs


def summarize_runs(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """``{"runs", "p95_is_max", "settling_time_s": {p50, p95, max}, "stable_fraction",
    "residual_m": {p50, p95, max}}``."""
    inf = math.inf
    settling = [inf if r["settling_time_s"] is None else r["settling_time_s"] for r in rows]
    residual = [inf if r["residual_m"] is None else r["residual_m"] for r in rows]
    return {
        "runs": len(rows),
        "p95_is_max": p95_is_max(len(rows)),
        "settling_time_s": _quantiles(settling),
        "stable_fraction": sum(bool(r["stable"]) for r in rows) / len(rows),
        "residual_m": _quantiles(residual),
    }


@dataclass
class CompareOutcome:
    """Everything a compare run found.

    Attributes:
        compare: the compare file.
        nominal: name -> ``run_nominal``'s result, in file order.
        robustness: name -> the per-run rows (empty without a [robustness] table).
    """

    compare: Compare
    nominal: dict[str, dict[str, Any]]
    robustness: dict[str, list[dict[str, Any]]]

    def worst_growth_per_s(self) -> dict[str, float | None]:
        """Per controller, the largest closed-loop growth rate over the Monte Carlo (1/s)."""
        out: dict[str, float | None] = {}
        for name, rows in self.robustness.items():
            rates = [r["growth_per_s"] for r in rows if r["growth_per_s"] is not None]
            out[name] = max(rates) if rates else None
        return out

    @property
    def time_optimal_s(self) -> float | None:
        name = self.compare.bound_from
        return None if name is None else time_optimal_s(self.compare, self.nominal[name]["metrics"])

    @property
    def reference_end_s(self) -> float:
        """When the reference flown reaches its final value (s)."""
        return float(self.compare.base.reference.end_s)

    @property
    def bound_s(self) -> float | None:
        """The bound for the manoeuvre as flown: the later of the rigid bound and the reference's end."""
        rigid = self.time_optimal_s
        return None if rigid is None else max(rigid, self.reference_end_s)


def compare_json(outcome: CompareOutcome) -> dict[str, Any]:
    """scenario, controllers, time_optimal_s, reference_end_s, bound_s, robustness; margins:
    each controller's worst loop margins (``analysis.margins.worst``; None: no linear form);
    and pointing: each controller's pointing after the reference's end in a few numbers
    (``analysis.pointing.pointing_summary``: worst APE and 1 s RPE per unit, the jitter peak)."""
    return {
        "scenario": outcome.compare.base.id,
        "controllers": {name: r["metrics"] for name, r in outcome.nominal.items()},
        "time_optimal_s": outcome.time_optimal_s,
        "reference_end_s": outcome.reference_end_s,
        "bound_s": outcome.bound_s,
        "robustness": {name: summarize_runs(rows) for name, rows in outcome.robustness.items() if rows},
        "margins": {name: r.get("margins") for name, r in outcome.nominal.items()},
        "pointing": {name: r.get("pointing") for name, r in outcome.nominal.items()},
    }


def with_checked_gains(compare: Compare) -> tuple[Compare, list[tuple[str, str, str]]]:
    """The compare file with each controller's derived gains checked on the nominal plant as
    ``run`` checks them (``analysis/gain_check.py``: lowered, or a Z0 raised, where they
    would not hold), and (controller, level, line) of what the checks said. Controllers
    whose gains the file gives are flown as given."""
    from wbc_mujoco.analysis.gain_check import check_derived

    controllers, said = [], []
    for name in compare.names:
        flown, check = check_derived(compare.scenario(name))
        controllers.append((name, flown.controller))
        said += [(name, level, line) for level, line in (check.lines() if check is not None else [])]
    return dataclasses.replace(compare, controllers=tuple(controllers)), said


def _tasks(compare: Compare) -> list[tuple[str, str, list[int]]]:
    """(what, controller, runs) of every unit of work: one nominal run per controller, then
    the Monte Carlo in chunks of CHUNK_RUNS."""
    tasks = [("nominal", name, [0]) for name in compare.names]
    if compare.robustness is not None:
        runs = list(range(compare.robustness.runs))
        for name in compare.names:
            tasks += [("robustness", name, runs[i : i + CHUNK_RUNS]) for i in range(0, len(runs), CHUNK_RUNS)]
    return tasks


def run_compare(
    compare: Compare,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
    engine: str = "python",
) -> CompareOutcome:
    """Run every controller, nominal and dispersed, on an executor (default: a process pool
    over the cores, closed here; Ctrl-C stops it at once).

    Args:
        compare: the compare file.
        executor: where the tasks run.
        workers: size of the default pool.
        progress: called with the fraction of runs done (each run weighs its simulated time).
        engine: the closed loop's (``sim.loop.run_loop``; ``compiled`` falls back to python,
            run by run, where a piece has no compiled form).
    """
    tasks = _tasks(compare)
    total = sum(len(runs) for _, _, runs in tasks)
    nominal: dict[str, dict[str, Any]] = {}
    robustness: dict[str, list[dict[str, Any]]] = {name: [] for name in compare.names}
    own = executor is None
    blas = single_threaded_blas(own)  # the workers' environment: they inherit it when they start
    blas.__enter__()
    pool = default_executor(len(tasks), workers) if executor is None else executor
    futures: dict[Future[Any], tuple[str, str, list[int]]] = {}
    done, interrupted = 0, False
    if progress is not None:
        progress(0.0)
    try:
        for task in tasks:
            what, name, runs = task
            call = (run_nominal, compare, name) if what == "nominal" else (run_robustness, compare, name, runs)
            futures[pool.submit(*call, engine)] = task
        for future in as_completed(futures):
            what, name, runs = futures[future]
            if what == "nominal":
                nominal[name] = future.result()
            else:
                robustness[name] += future.result()
            done += len(runs)
            if progress is not None:
                progress(done / total)
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        for future in futures:
            future.cancel()
        if own and interrupted and isinstance(pool, ProcessPoolExecutor):
            stop_now(pool)
        elif own:
            pool.shutdown(wait=True, cancel_futures=True)
        blas.__exit__(None, None, None)
    for name in robustness:
        robustness[name].sort(key=lambda r: r["run"])
    return CompareOutcome(compare, {name: nominal[name] for name in compare.names}, robustness)
