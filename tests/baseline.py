"""The regression baseline: every scenario's JSON metrics and stability figures, recorded
from the code before a refactor, so that a reshaping of the package can be shown to move
no result (``tests/test_scenarios.py`` compares every run against it).

This is not a physics assertion: the physics of each scenario is asserted by its own
outcome test. It only says "the same as before" — to within what each quantity can be
known to on another CPU, so that the guard passes on any machine and still fails when a
result really moves:

* **Trajectory metrics** (``metrics``): ``|new - old| <= TRAJ_REL |old| + floor(unit)``.
  MuJoCo steps bitwise alike on every x86-64 kernel, but the controllers' and the designs'
  numpy/scipy calls (matrix products, the LQR's Riccati solve) go through OpenBLAS, whose
  kernel is picked per CPU (DYNAMIC_ARCH): the same run under the Haswell and the
  Prescott (SSE) kernels, and against the baseline recorded on an Intel Xeon (AVX-512
  kernel), differs by at most 2.2e-8 relative on any metric above its floor and by
  3.4e-10 m / 7.4e-12 rad absolute on small ones (the Fig. 9 LQR oracle, whose Riccati
  gains move by 1e-12; every other smooth scenario moved less; docs "Dependencies" lists
  the runs). ``TRAJ_REL`` = 2e-7 and the floors are 3-10x those: a real change of 1e-6 of
  a metric fails (a test shows it), one at round-off does not.
* **Runs sensitive to round-off** (on/off thrusters: a firing flips, another limit cycle
  follows) carry a ``spread`` per metric, measured when the baseline is written
  (``spread``), which is added to that metric's tolerance.
* **Growth rates** within their stated error (``growth_rate_error_per_s``, the
  analysis' own error estimate: the moved equilibrium, the FD step x10, the half step),
  and what follows from a growth rate within the same error (``abs_z`` = exp(sigma T),
  ``damping_ratio`` = -sigma / |s|, ``max_growth_rate_per_s``, frequencies to err / 2 pi).
  The k-th largest of a set of growth rates that each move by at most err moves by at most
  err, so the least-damped list is compared in order; a mode's other fields are compared
  with the new mode nearest in s (growth rate within its error, frequency within
  err / 2 pi), and a mode may be missing from the new list only where it is within its
  error of the list's cut (the modes the analysis cannot tell apart trade places there).
* **FD-noise quantities** are not compared digit by digit: the stated errors themselves
  (round-off of finite differences) only within a factor ``ERROR_FACTOR``, a bus
  visibility below ``VISIBILITY_TOL`` (round-off by the verdict's definition) not at all,
  and a marginal mode near the marginal boundary (|sigma| within a factor 2 of its error)
  may enter or leave the marginal list.
* The **verdict** exactly, counts (states, invariants) exactly, flags exactly (``stable``
  unless the largest growth rate is within its error of the threshold).

A change that moves a result on purpose rewrites the file (``python tests/baseline.py``)
and says so, with before and after, in its commit and note.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

__all__ = ["differences", "floor_of", "load", "metric_differences", "record", "spread", "stability_differences"]

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "tests" / "data" / "scenario_baseline.json"

TRAJ_REL = 2e-7  # relative, for trajectory metrics above their floor (measured: <= 2.2e-8 across kernels)
# Absolute floors by the unit a metric's name ends in: 3-10x the largest FP-path difference
# measured (3.4e-10 m, 7.4e-12 rad, 9e-8 %, 7e-14 J, 9e-7 N on a 351 N peak), far below any
# physical claim (the smallest [expect] tolerance is 1e-4 m).
FLOORS = {
    "_m": 1e-9,
    "_rad": 1e-10,
    "_pct": 1e-6,
    "_j": 1e-12,
    "_s": 1e-9,
    "_n": 1e-8,
    "_ns": 1e-8,
    "_nm": 1e-8,
    "_nms": 1e-8,
}
DEFAULT_FLOOR = 1e-12
ERROR_FACTOR = 10.0  # a stated error (FD round-off) is compared to within this factor
VISIBILITY_REL = 1e-3  # an eigenvector's visibility of a mode that is seen (>= 3e-3) is stable to 1e-9
STABLE_TOL_PER_S = 1e-6  # analysis.modes.STABLE_TOL_PER_S (the `stable` flag's threshold)
VISIBILITY_TOL = 1e-6  # analysis.verdict.VISIBILITY_TOL (below it: round-off)
PROBE_REL = 1e-12  # the round-off-sized perturbation of a plant mass (see spread)
SPREAD_RUNS = 8  # perturbed runs of a run that the probe shows sensitive to round-off
SPREAD_FACTOR = 3.0  # times the largest deviation among them: the metric's tolerance


def record(summary: dict[str, Any]) -> dict[str, Any]:
    """The part of a JSON summary that a refactor must keep: metrics and stability."""
    return {
        "metrics": summary["metrics"],
        "stability": summary["stability"],
        "stable": summary["stable"],
        "verdict": summary["verdict"],
    }


def floor_of(key: str) -> float:
    """The absolute floor of a metric by the unit its name ends in."""
    for suffix, floor in sorted(FLOORS.items(), key=lambda kv: -len(kv[0])):
        if key.endswith(suffix):
            return floor
    return DEFAULT_FLOOR


def _number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def metric_differences(old: Any, new: Any, path: str = "", spread: dict[str, float] | None = None) -> list[str]:
    """Where two trajectory-metric trees differ by more than TRAJ_REL and the unit's floor,
    plus a metric's round-off spread where the record has one (``spread``: keys are the
    metrics' paths below the tree's root, as ``/thrusters/firings``)."""
    return _metric_walk(old, new, path, "", spread or {})


def _metric_walk(old: Any, new: Any, path: str, key: str, spread: dict[str, float]) -> list[str]:
    if isinstance(old, dict) and isinstance(new, dict):
        out = [f"{path}/{k}: missing" for k in old if k not in new]
        out += [f"{path}/{k}: new" for k in new if k not in old]
        for k in old:
            if k in new:
                out += _metric_walk(old[k], new[k], f"{path}/{k}", f"{key}/{k}", spread)
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: {len(old)} items -> {len(new)}"]
        pairs = enumerate(zip(old, new, strict=True))
        return [d for i, (a, b) in pairs for d in _metric_walk(a, b, f"{path}[{i}]", f"{key}[{i}]", spread)]
    if not (_number(old) and _number(new)):
        return [] if old == new else [f"{path}: {old!r} -> {new!r}"]
    if not (math.isfinite(old) and math.isfinite(new)):
        return [] if old == new or (math.isnan(old) and math.isnan(new)) else [f"{path}: {old!r} -> {new!r}"]
    tol = TRAJ_REL * abs(old) + floor_of(key.rsplit("/", 1)[-1]) + spread.get(key, 0.0)
    return [] if abs(new - old) <= tol else [f"{path}: {old!r} -> {new!r}"]


def _s(mode: dict[str, Any]) -> complex:
    return complex(mode["growth_rate_per_s"], 2 * math.pi * mode["frequency_hz"])


def _err(mode: dict[str, Any], fallback: float) -> float:
    e = mode.get("growth_rate_error_per_s")
    return fallback if e is None else float(e)


def _mode_fields(
    old: dict[str, Any], new: dict[str, Any], err: float, period: float, path: str, *, simple: bool = True
) -> list[str]:
    """A matched mode's fields other than its growth rate, each within what err allows (its
    eigenvector's visibility only for a simple eigenvalue: within the error of another, any
    combination of the two is an eigenvector)."""
    out = []
    if abs(new["frequency_hz"] - old["frequency_hz"]) > err / (2 * math.pi) + 1e-9 * abs(old["frequency_hz"]):
        out.append(f"{path}/frequency_hz: {old['frequency_hz']!r} -> {new['frequency_hz']!r} (error {err:.3g} 1/s)")
    if abs(new["abs_z"] - old["abs_z"]) > period * err * max(old["abs_z"], new["abs_z"]) + 1e-12:
        out.append(f"{path}/abs_z: {old['abs_z']!r} -> {new['abs_z']!r}")
    size = max(abs(_s(old)), abs(_s(new)))
    if size > 0 and abs(new["damping_ratio"] - old["damping_ratio"]) > err / size + 1e-12:
        out.append(f"{path}/damping_ratio: {old['damping_ratio']!r} -> {new['damping_ratio']!r}")
    e_old, e_new = old.get("growth_rate_error_per_s"), new.get("growth_rate_error_per_s")
    if (e_old is None) != (e_new is None):
        out.append(f"{path}/growth_rate_error_per_s: {e_old!r} -> {e_new!r}")
    elif e_old is not None and not _within_factor(e_old, e_new):
        out.append(f"{path}/growth_rate_error_per_s: {e_old!r} -> {e_new!r} (more than x{ERROR_FACTOR:g})")
    v_old, v_new = old.get("bus_visibility"), new.get("bus_visibility")
    if not simple:
        return out
    if (v_old is None) != (v_new is None):
        out.append(f"{path}/bus_visibility: {v_old!r} -> {v_new!r}")
    elif v_old is not None and abs(v_new - v_old) > VISIBILITY_REL * abs(v_old) + VISIBILITY_TOL:
        out.append(f"{path}/bus_visibility: {v_old!r} -> {v_new!r}")
    if old.get("bus_sees") != new.get("bus_sees") and max(v_old or 0.0, v_new or 0.0) > 10 * VISIBILITY_TOL:
        out.append(f"{path}/bus_sees: {old.get('bus_sees')!r} -> {new.get('bus_sees')!r}")
    return out


def _within_factor(a: float, b: float) -> bool:
    if a == b:
        return True
    if a <= 0 or b <= 0:
        return max(abs(a), abs(b)) <= DEFAULT_FLOOR
    return 1 / ERROR_FACTOR <= b / a <= ERROR_FACTOR


def _close(a: dict[str, Any], b: dict[str, Any], err: float) -> bool:
    """Growth rates within err and frequencies within err / 2 pi (and round-off of f)."""
    return abs(b["growth_rate_per_s"] - a["growth_rate_per_s"]) <= err + 1e-15 and abs(
        b["frequency_hz"] - a["frequency_hz"]
    ) <= err / (2 * math.pi) + 1e-9 * abs(a["frequency_hz"])


def _pairs(xs: list[dict[str, Any]], ys: list[dict[str, Any]], fallback: float) -> dict[int, int]:
    """One-to-one matching of modes, nearest in s first, each pair within twice its error."""
    candidates = sorted(
        (abs(_s(a) - _s(b)), i, j)
        for i, a in enumerate(xs)
        for j, b in enumerate(ys)
        if _close(a, b, 2 * max(_err(a, fallback), _err(b, fallback)))
    )
    out: dict[int, int] = {}
    taken: set[int] = set()
    for _, i, j in candidates:
        if i not in out and j not in taken:
            out[i] = j
            taken.add(j)
    return out


def _simple(mode: dict[str, Any], others: list[dict[str, Any]], err: float) -> bool:
    """Whether no other listed mode lies within both errors of this one in s."""
    return all(o is mode or abs(_s(o) - _s(mode)) > 2 * (err + _err(o, err)) for o in others)


def _least_damped(old: list, new: list, fallback: float, period: float, path: str) -> list[str]:
    if len(old) != len(new):
        return [f"{path}: {len(old)} items -> {len(new)}"]
    out = []
    for i, (a, b) in enumerate(zip(old, new, strict=True)):  # order statistics: in order
        err = max(_err(a, fallback), _err(b, fallback))
        if abs(b["growth_rate_per_s"] - a["growth_rate_per_s"]) > err:
            out.append(f"{path}[{i}]/growth_rate_per_s: {a['growth_rate_per_s']!r} -> {b['growth_rate_per_s']!r}")
    cut = min((m["growth_rate_per_s"] for m in new), default=math.inf)
    pairs = _pairs(old, new, fallback)
    for i, a in enumerate(old):
        err = _err(a, fallback)
        match = new[pairs[i]] if i in pairs else None
        if match is None:
            if a["growth_rate_per_s"] < cut + 2 * err:
                continue  # within its error of the list's cut: it may have moved just past it
            out.append(f"{path}[{i}]: no mode within its error in the new analysis ({a!r})")
            continue
        simple = _simple(a, old, err)
        out += _mode_fields(a, match, max(err, _err(match, err)), period, f"{path}[{i}]", simple=simple)
    return out


def _clearly_marginal(mode: dict[str, Any], fallback: float) -> bool:
    return abs(mode["growth_rate_per_s"]) <= 0.5 * _err(mode, fallback)


def _marginal(old: list, new: list, fallback: float, period: float, path: str) -> list[str]:
    out = []
    for label, xs, ys in (("lost", old, new), ("gained", new, old)):
        pairs = _pairs(xs, ys, fallback)
        for i, a in enumerate(xs):
            err = _err(a, fallback)
            match = ys[pairs[i]] if i in pairs else None
            if match is None:
                if _clearly_marginal(a, fallback):
                    out.append(f"{path}: {label} a clearly marginal mode ({a!r})")
            elif label == "lost":
                simple = _simple(a, old, err)
                out += _mode_fields(a, match, max(err, _err(match, err)), period, f"{path}[{i}]", simple=simple)
    return out


def stability_differences(old: dict[str, Any] | None, new: dict[str, Any] | None, path: str = "/stability") -> list:
    """Where two stability blocks differ by more than each quantity's stated error."""
    if old is None or new is None:
        return [] if old is new else [f"{path}: {old!r} -> {new!r}"]
    out = [f"{path}/{k}: missing" for k in old if k not in new]
    out += [f"{path}/{k}: new" for k in new if k not in old]
    fallback = float(old.get("growth_rate_error_per_s") or 0.0)
    top = max(fallback, float(new.get("growth_rate_error_per_s") or 0.0))
    period = float(old["period_s"])
    for key in ("invariants_removed", "n_states", "period_s", "verdict"):
        if key in old and old.get(key) != new.get(key):
            out.append(f"{path}/{key}: {old.get(key)!r} -> {new.get(key)!r}")
    if "max_growth_rate_per_s" in old and "max_growth_rate_per_s" in new:
        g_old, g_new = old["max_growth_rate_per_s"], new["max_growth_rate_per_s"]
        if abs(g_new - g_old) > top:
            out.append(f"{path}/max_growth_rate_per_s: {g_old!r} -> {g_new!r} (error {top:.3g})")
        if old["stable"] != new["stable"] and abs(g_old - STABLE_TOL_PER_S) > top:
            out.append(f"{path}/stable: {old['stable']!r} -> {new['stable']!r}")
    e_old, e_new = old.get("growth_rate_error_per_s"), new.get("growth_rate_error_per_s")
    if (e_old is None) != (e_new is None) or (e_old is not None and not _within_factor(e_old, e_new)):
        out.append(f"{path}/growth_rate_error_per_s: {e_old!r} -> {e_new!r}")
    out += _least_damped(old.get("least_damped", []), new.get("least_damped", []), top, period, f"{path}/least_damped")
    if "marginal" in old:
        out += _marginal(old["marginal"], new.get("marginal", []), top, period, f"{path}/marginal")
    return out


def differences(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """Where a scenario's record moved beyond what each quantity can be known to, as
    'path: old -> new' lines (empty: the same results)."""
    out = [f"/{k}: missing" for k in old if k not in new and k != "spread"]
    out += [f"/{k}: new" for k in new if k not in old]
    out += metric_differences(old.get("metrics"), new.get("metrics"), "/metrics", old.get("spread"))
    out += stability_differences(old.get("stability"), new.get("stability"))
    if old.get("verdict") != new.get("verdict"):
        out.append(f"/verdict: {old.get('verdict')!r} -> {new.get('verdict')!r}")
    stab = old.get("stability") or {}
    near = abs(float(stab.get("max_growth_rate_per_s", 0.0)) - STABLE_TOL_PER_S) <= float(
        stab.get("growth_rate_error_per_s") or 0.0
    )
    if old.get("stable") != new.get("stable") and not near:
        out.append(f"/stable: {old.get('stable')!r} -> {new.get('stable')!r}")
    return out


def load() -> dict[str, Any]:
    return json.loads(BASELINE.read_text(encoding="utf-8"))


def _probe_parameter(scenario: Any) -> str:
    """A plant mass every kind has (the bus's, or the chain's actuator mass): the knob a
    round-off-sized perturbation is put on."""
    from wbc_mujoco.config.parameters import parameter_names

    return next(n for n in parameter_names(scenario) if n.endswith("mass_kg") and not n.startswith("controller."))


def _leaves(tree: Any, path: str = "") -> dict[str, float]:
    if isinstance(tree, dict):
        return {k: v for key, sub in tree.items() for k, v in _leaves(sub, f"{path}/{key}").items()}
    return {path: float(tree)} if _number(tree) and math.isfinite(tree) else {}


def spread(scenario: Any, nominal: dict[str, Any], metrics_of: Any) -> dict[str, float]:
    """What each trajectory metric can be known to where the run is sensitive to round-off.

    A run with on/off actuation (pulse-modulated thrusters, a Schmitt trigger) is not a
    continuous function of its inputs: a perturbation at round-off (a plant mass moved by
    1e-12 relative, the size of a BLAS kernel's rounding difference) flips a firing, and
    the limit cycle it then settles into is another one. Such a run's metrics are known
    only to the spread of that cycle: if the probe moves any metric beyond the smooth
    tolerance, ``SPREAD_RUNS`` more perturbed runs give each metric's largest deviation from
    the nominal, and ``SPREAD_FACTOR`` times it becomes that metric's tolerance (measured:
    the Prescott kernel's deviation was at most 1.84x the largest of six such deviations).
    A smooth run gives an empty dict (and costs one extra run).
    """
    from wbc_mujoco.config.parameters import apply_parameters, get_parameter

    name = _probe_parameter(scenario)
    base = float(get_parameter(scenario, name))

    def perturbed(k: int) -> dict[str, Any]:
        return metrics_of(apply_parameters(scenario, {name: base * (1 + k * PROBE_REL)}))

    first = perturbed(1)
    if not metric_differences(nominal, first):
        return {}
    runs = [first] + [perturbed(k if k % 2 else -k) for k in range(2, SPREAD_RUNS + 1)]
    ref = _leaves(nominal)
    out: dict[str, float] = {}
    for run in runs:
        for key, value in _leaves(run).items():
            if key in ref:
                out[key] = max(out.get(key, 0.0), abs(value - ref[key]))
    return {k: SPREAD_FACTOR * v for k, v in sorted(out.items()) if v > 0}


def main() -> int:
    sys.path.insert(0, str(ROOT))
    from wbc_mujoco.analysis.stability import analyse
    from wbc_mujoco.config.scenario import load_scenario, scenario_files
    from wbc_mujoco.sim.run import run_scenario
    from wbc_mujoco.sinks.summary import summarize

    def metrics_of(scenario: Any) -> dict[str, Any] | None:
        traj = run_scenario(scenario, allow_divergence=True)
        return None if traj.diverged else json.loads(json.dumps(scenario.plant_kind.metrics(traj).as_dict()))

    # python tests/baseline.py [TARGET [SCENARIO_ID ...]]: with ids, only those entries are (re)written
    only = set(sys.argv[2:])
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else BASELINE
    out = json.loads(target.read_text(encoding="utf-8")) if only and target.exists() else {}
    for path in scenario_files(ROOT / "scenarios"):
        scenario = load_scenario(path)
        if only and scenario.id not in only:
            continue
        traj = run_scenario(scenario, allow_divergence=True)
        entry = record(json.loads(json.dumps(summarize(scenario, traj, analyse(scenario), 0.0))))
        known = {} if entry["metrics"] is None else spread(scenario, entry["metrics"], metrics_of)
        if known:
            entry["spread"] = known
        out[scenario.id] = entry
        note = f" (sensitive to round-off: {len(known)} metrics with a spread)" if known else ""
        print(scenario.id + note, file=sys.stderr)
    tmp = target.with_suffix(".tmp")
    tmp.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    tmp.replace(target)
    print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
