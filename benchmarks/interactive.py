"""The interactive figures of issue 27, measured in one run beside the reference way of each.

    python benchmarks/interactive.py [--json PATH] [--repeats R] [--skip-compare] [--skip-tune]

Keys (medians over repeats; each figure's reference taken in the same run, interleaved):

* ``analysis_s``: one eigen-analysis of the 98-state Fig. 9 loop with its verdict (the
  ``stability`` command's work: four loops), from a cold cache (the model compiled once);
  ``analysis_nominal_s``: the nominal loop only (``verdict=False``: what a sweep, a
  bisection or ``compare`` runs), cold; ``analysis_warm_s``: the same plant again with other
  gains (what ``tune`` does 300 times); ``analysis_reference_s`` /
  ``analysis_nominal_reference_s``: the same with the Python path for the perturbed
  periods and no caches (the analysis as it was);
* ``tune_s``: ``wbc-mujoco tune`` on Fig. 9 as a subprocess, wall (its two confirming runs
  included);
* ``compare_floor_ratio``: the first 6 controllers of ``scenarios/compare/fig09.toml`` x 8
  dispersed runs plus their nominal runs, 40 s horizons (``run_compare``, the default
  engine, the default pool), wall over the floor: runs x steps x bare ``mj_step`` / cores
  (``compare_wall_s``, ``compare_floor_s``; ``compare_compiled_controllers``: how many of the
  6 have a compiled form);
* ``fig01_run_s``: ``wbc-mujoco run scenarios/fig01_ideal_actuator.toml`` as a subprocess,
  wall (analysis, interpreter and numba start included); ``fig01_run_python_s`` the same
  with ``--engine python``;
* ``logging_ratio``: (run + Rerun recording) / run for Fig. 9 (``logging_cost.py``'s
  figure: the recording at the default decimation over the compiled run);
* ``load_average``: before and after.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "disable")

import mujoco  # noqa: E402

from wbc_mujoco.analysis import cache  # noqa: E402
from wbc_mujoco.analysis import stability as st  # noqa: E402
from wbc_mujoco.analysis import tune as tn  # noqa: E402
from wbc_mujoco.config.scenario import load_scenario  # noqa: E402
from wbc_mujoco.io import write_json  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG01 = ROOT / "scenarios" / "fig01_ideal_actuator.toml"
FIG09 = ROOT / "scenarios" / "fig09_xy_translation.toml"
COMPARE = ROOT / "scenarios" / "compare" / "fig09.toml"
COMPARE_CONTROLLERS, COMPARE_RUNS, COMPARE_HORIZON_S = 6, 8, 40.0


def _median(fn: Callable[[], float], repeats: int) -> float:
    return statistics.median(fn() for _ in range(repeats))


def _timed(fn: Callable[[], Any]) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def _cli(*args: str) -> float:
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wbc_mujoco.cli", *args], check=False, capture_output=True, env=env)
    return time.perf_counter() - start


def _reference_analysis(scenario: Any, verdict: bool) -> None:
    """The analysis as it was: the Python path for every perturbed period, nothing kept."""
    real = st.LinearisedPlant

    class Python(real):  # type: ignore[misc, valid-type]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **{**kwargs, "path": "python"})

    cache.clear()
    st.LinearisedPlant = Python  # type: ignore[misc]
    try:
        with cache.disabled():
            st.analyse(scenario, verdict=verdict)
    finally:
        st.LinearisedPlant = real  # type: ignore[misc]


def analysis_figures(repeats: int) -> dict[str, float]:
    fig09 = load_scenario(FIG09)
    other = tn.with_gains(fig09, {name: 1.1 * value for name, value in tn.loop_gains(fig09).items()})

    def cold(verdict: bool) -> Callable[[], float]:
        def case() -> float:
            cache.clear()
            return _timed(lambda: st.analyse(fig09, verdict=verdict))

        return case

    def warm() -> float:
        st.analyse(fig09, verdict=False)
        return _timed(lambda: st.analyse(other, verdict=False))

    cases = {
        "analysis_s": cold(True),
        "analysis_reference_s": lambda: _timed(lambda: _reference_analysis(fig09, True)),
        "analysis_nominal_s": cold(False),
        "analysis_nominal_reference_s": lambda: _timed(lambda: _reference_analysis(fig09, False)),
        "analysis_warm_s": warm,
    }
    samples: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for name, fn in cases.items():
            samples[name].append(fn())
    return {k: statistics.median(v) for k, v in samples.items()}


def compare_figures(bare_us: float, cores: int) -> dict[str, Any]:
    from wbc_mujoco.config.compare import load_compare
    from wbc_mujoco.sim.compiled import scenario_refusal
    from wbc_mujoco.studies.compare import run_compare

    spec = load_compare(COMPARE)
    assert spec.robustness is not None
    base = dataclasses.replace(spec.base, horizon_s=COMPARE_HORIZON_S)
    robustness = dataclasses.replace(spec.robustness, runs=COMPARE_RUNS, values=spec.robustness.values[:COMPARE_RUNS])
    spec = dataclasses.replace(
        spec, base=base, controllers=spec.controllers[:COMPARE_CONTROLLERS], robustness=robustness
    )
    compiled = sum(scenario_refusal(spec.scenario(n)) is None for n in spec.names)
    wall = _timed(lambda: run_compare(spec, engine="compiled"))
    runs = len(spec.names) * (1 + COMPARE_RUNS)
    steps = round(COMPARE_HORIZON_S / base.simulation.timestep_s)
    floor = runs * steps * bare_us * 1e-6 / cores
    return {
        "compare_wall_s": wall,
        "compare_floor_s": floor,
        "compare_floor_ratio": wall / floor,
        "compare_runs": runs,
        "compare_compiled_controllers": compiled,
    }


def logging_ratio(repeats: int) -> float:
    from wbc_mujoco.sim.run import run_scenario
    from wbc_mujoco.sinks.recording import DEFAULT_EVERY, write_recording

    fig09 = load_scenario(FIG09)
    run_s, log_s = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            start = time.perf_counter()
            traj = run_scenario(fig09, engine="compiled")
            run_s.append(time.perf_counter() - start)
            start = time.perf_counter()
            write_recording(traj, fig09.plant, Path(tmp) / "r.rrd", every=DEFAULT_EVERY)
            log_s.append(time.perf_counter() - start)
    run, log = statistics.median(run_s), statistics.median(log_s)
    return (run + log) / run


def bare_step_us(repeats: int) -> float:
    from wbc_mujoco.sim.compiled.capi import step_many

    fig09 = load_scenario(FIG09)
    model = fig09.plant_kind.compile(fig09.plant, fig09.simulation)

    def case() -> float:
        data = mujoco.MjData(model)
        return _timed(lambda: step_many(model._address, data._address, 5000)) / 5000 * 1e6

    return _median(case, repeats)


def measure(
    repeats: int = 3, *, tune: bool = True, compare: bool = True, bare_us: float | None = None
) -> dict[str, Any]:
    """Every figure of the module docstring (``bare_us``: the floor, if already measured)."""
    cores = os.cpu_count() or 1
    out: dict[str, Any] = {"interactive_load_average_before": os.getloadavg()}
    bare = bare_us if bare_us is not None else bare_step_us(repeats)
    out.update(analysis_figures(repeats))
    out["fig01_run_s"] = _median(lambda: _cli("run", str(FIG01)), repeats)
    out["fig01_run_python_s"] = _median(lambda: _cli("run", str(FIG01), "--engine", "python"), repeats)
    out["logging_ratio"] = logging_ratio(repeats)
    if tune:
        out["tune_s"] = _cli("tune", str(FIG09))
    if compare:
        out.update(compare_figures(bare, cores))
    out["interactive_bare_step_us"] = bare
    out["interactive_load_average_after"] = os.getloadavg()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, metavar="PATH")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-compare", action="store_true")
    parser.add_argument("--skip-tune", action="store_true")
    args = parser.parse_args()
    results = measure(args.repeats, tune=not args.skip_tune, compare=not args.skip_compare)
    for key, value in results.items():
        print(f"  {key:<34} {value if isinstance(value, tuple) else f'{value:.4g}'}")
    if args.json:
        write_json(args.json, results)


if __name__ == "__main__":
    main()
