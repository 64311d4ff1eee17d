"""The benchmark figures of docs/benchmarks.md, measured in one run on the Table 1 model (Fig. 9).

    python benchmarks/run.py [--json PATH] [--montecarlo-runs N] [--repeats R]

Keys (the issue's, all ratios from this one run):

* ``bare_step_us``: bare ``mj_step`` (RK4, 1 ms) called from compiled code with nothing in
  between, µs per step: the engine's floor on one core (``bare_step_python_us``: the same
  called from a Python loop);
* ``closed_loop_step_us`` / ``closed_loop_ratio``: the Fig. 9 closed loop in the compiled
  engine (sense, load-cell read, force WBC, ideal motors, record with ground truth, the
  health checks) per step, and over the floor (``closed_loop_python_*``: the Python loop);
* ``batch_step_us_per_variant_{N}t`` for N = 1 .. cores: 64 dispersed Fig. 9 variants (what
  a sweep chunk runs, its setup included) on N threads of the compiled engine, µs per
  simulated step per variant; ``batch_fraction_of_floor`` = bare / (N x that) at N = cores
  (``batch_fraction_of_floor_{N}t`` at each N); ``mujoco_batch_*``: the same variants in one
  ``mujoco.batch.Batch`` with the Python loop, for comparison; ``open_loop_*``: the same
  number of simulations stepped open loop in C threads (what N threads give now, on a
  shared machine), and ``batch_fraction_of_open_loop_{N}t`` the closed loop's share of it;
* ``montecarlo_1000_wall_s``: ``scenarios/sweeps/fig09_montecarlo.toml`` (1000 runs x 10 s)
  through ``run_sweep`` with the compiled engine and the default process pool;
  ``montecarlo_floor_ratio`` = wall / (runs x steps x bare / cores); ``analysis_share``: the
  eigen-analysis' share of the chunks' time (``montecarlo_timings_s`` has them all);
* ``dask_scaling``: the throughput of ``--dask-runs`` Monte Carlo runs on a Dask
  ``LocalCluster`` of N = cores single-threaded workers over N x that of one worker;
* ``analysis_s``, ``tune_s``, ``compare_floor_ratio``, ``fig01_run_s``, ``logging_ratio``
  and their companions: the interactive figures (``benchmarks/interactive.py``, its
  docstring), measured after the above with the same floor (``--no-interactive`` skips them);
* ``cores``, and the machine's load average before and after.

Timings interleave their cases and take medians over repeats: a shared machine moves
absolute numbers by up to 2x from one minute to the next, ratios much less.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

import mujoco  # noqa: E402
import mujoco.batch  # noqa: E402

from wbc_mujoco.config.scenario import load_scenario  # noqa: E402
from wbc_mujoco.config.sweep import load_sweep  # noqa: E402
from wbc_mujoco.io import write_json  # noqa: E402
from wbc_mujoco.sim.batch import run_batch  # noqa: E402
from wbc_mujoco.sim.compiled import unavailable  # noqa: E402
from wbc_mujoco.sim.loop import run_loop  # noqa: E402
from wbc_mujoco.sim.plant import SinglePlant  # noqa: E402
from wbc_mujoco.sim.run import make_session  # noqa: E402
from wbc_mujoco.sim.taps import tapped  # noqa: E402
from wbc_mujoco.studies.sweep import run_sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG09 = ROOT / "scenarios" / "fig09_xy_translation.toml"
MONTECARLO = ROOT / "scenarios" / "sweeps" / "fig09_montecarlo.toml"
BATCH_SIZE = 64


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def interleaved(cases: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    """Median of each case's returned figure; the cases take turns against machine noise."""
    samples: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(repeats):
        for name, fn in cases.items():
            samples[name].append(fn())
    return {name: statistics.median(v) for name, v in samples.items()}


def dask_throughput(sweep: object, workers: int) -> float:
    """Runs per second of a sweep on a LocalCluster of single-threaded worker processes
    (the cluster's start-up is not counted)."""
    import logging

    from distributed import Client, LocalCluster

    from wbc_mujoco.studies.pool import single_threaded_blas

    logging.getLogger("distributed").setLevel(logging.ERROR)  # the in-process scheduler's chatter
    with (
        single_threaded_blas(),  # as the default process pool's workers
        LocalCluster(
            n_workers=workers, threads_per_worker=1, dashboard_address=None, silence_logs=logging.ERROR
        ) as cluster,
        Client(cluster) as client,
        tempfile.TemporaryDirectory() as tmp,
    ):
        start = time.perf_counter()
        run_sweep(sweep, Path(tmp) / "mc", executor=client.get_executor(), engine="compiled")  # type: ignore[arg-type]
        return sweep.n_runs / (time.perf_counter() - start)  # type: ignore[attr-defined]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, metavar="PATH", help="also write the figures here")
    parser.add_argument("--montecarlo-runs", type=int, default=1000, metavar="N", help="0 skips the Monte Carlo")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=5000, help="steps per timing of the single-run cases")
    parser.add_argument("--batch-horizon", type=float, default=1.0, help="simulated s per batch timing")
    parser.add_argument("--dask-runs", type=int, default=64, metavar="N", help="0 skips the Dask scaling")
    parser.add_argument(
        "--interactive", action=argparse.BooleanOptionalAction, default=True, help="analysis, tune, ..."
    )
    args = parser.parse_args()
    sys.stdout.reconfigure(line_buffering=True)  # type: ignore[attr-defined]  # progress as it goes, into a log too
    missing = unavailable()
    if missing is not None:
        raise SystemExit(f"benchmarks/run.py measures the compiled engine: {missing}")
    from wbc_mujoco.sim.compiled.capi import step_many

    load_before = os.getloadavg()
    cores = os.cpu_count() or 1
    fig09 = load_scenario(FIG09)
    model = fig09.plant_kind.compile(fig09.plant, fig09.simulation)
    n = args.steps
    horizon_s = n * fig09.simulation.timestep_s

    def bare() -> float:
        data = mujoco.MjData(model)
        start = time.perf_counter()
        step_many(model._address, data._address, n)
        return (time.perf_counter() - start) / n * 1e6

    def bare_python() -> float:
        data = mujoco.MjData(model)
        start = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        return (time.perf_counter() - start) / n * 1e6

    def closed_loop(engine: str) -> Callable[[], float]:
        """The loop of a Fig. 9 run on an already compiled model (what run_loop does: for the
        compiled engine its plan, truth probe and reference table included)."""

        def case() -> float:
            plant = SinglePlant(model)
            session = make_session(fig09.plant_kind, fig09.plant, model, plant, horizon_s, fig09.simulation)
            driven, _ = tapped(fig09.make_controller())
            start = time.perf_counter()
            record = run_loop(session, driven, engine=engine)
            elapsed = time.perf_counter() - start
            assert record.engine == engine and len(record.command) == n, record.engine_note
            return elapsed / n * 1e6

        return case

    sweep = load_sweep(MONTECARLO)
    variants = [dataclasses.replace(sweep.scenario(i), horizon_s=args.batch_horizon) for i in range(BATCH_SIZE)]
    batch_steps = round(args.batch_horizon / fig09.simulation.timestep_s)

    def batched(threads: int, engine: str) -> Callable[[], float]:
        def case() -> float:
            start = time.perf_counter()
            run_batch(variants, nthread=threads, engine=engine)
            return (time.perf_counter() - start) / (batch_steps * BATCH_SIZE) * 1e6

        return case

    def open_loop(threads: int) -> Callable[[], float]:
        """The same number of simulations stepped open loop in C threads (``Batch.step``, no
        sensors, no controller, no Python per step): what N threads give on this machine now."""

        def case() -> float:
            batch = mujoco.batch.Batch(model, BATCH_SIZE, threads, persistent=True)
            start = time.perf_counter()
            batch.step(nstep=batch_steps)
            return (time.perf_counter() - start) / (batch_steps * BATCH_SIZE) * 1e6

        return case

    closed_loop("compiled")()  # load (or compile) the kernel before timing anything
    print(
        f"Table 1 model (nv {model.nv}, {model.ntendon} springs), RK4 1 ms; mujoco {mujoco.__version__}; "
        f"{cpu_name()}, {cores} cores, load average {load_before[0]:.1f}; medians of {args.repeats}"
    )
    threads = list(range(1, cores + 1))
    cases: dict[str, Callable[[], float]] = {
        "bare": bare,
        "bare_python": bare_python,
        "closed": closed_loop("compiled"),
        "closed_python": closed_loop("python"),
    }
    for t in threads:
        cases[f"batch{t}"] = batched(t, "compiled")
        cases[f"mjbatch{t}"] = batched(t, "python")
        cases[f"open{t}"] = open_loop(t)
    m = interleaved(cases, repeats=args.repeats)
    top = threads[-1]
    results: dict[str, object] = {
        "bare_step_us": m["bare"],
        "closed_loop_step_us": m["closed"],
        "closed_loop_ratio": m["closed"] / m["bare"],
        **{f"batch_step_us_per_variant_{t}t": m[f"batch{t}"] for t in threads},
        "batch_fraction_of_floor": m["bare"] / (top * m[f"batch{top}"]),
        **{f"batch_fraction_of_floor_{t}t": m["bare"] / (t * m[f"batch{t}"]) for t in threads},
        "bare_step_python_us": m["bare_python"],
        "closed_loop_python_step_us": m["closed_python"],
        "closed_loop_python_ratio": m["closed_python"] / m["bare"],
        **{f"mujoco_batch_step_us_per_variant_{t}t": m[f"mjbatch{t}"] for t in threads},
        **{f"mujoco_batch_fraction_of_floor_{t}t": m["bare"] / (t * m[f"mjbatch{t}"]) for t in threads},
        **{f"open_loop_step_us_per_variant_{t}t": m[f"open{t}"] for t in threads},
        **{f"batch_fraction_of_open_loop_{t}t": m[f"open{t}"] / m[f"batch{t}"] for t in threads},
        "cores": cores,
    }
    rows = [
        ("bare mj_step, from compiled code (the floor)", m["bare"], ""),
        ("bare mj_step, from a Python loop", m["bare_python"], f"{m['bare_python'] / m['bare']:.2f} x floor"),
        ("closed loop, compiled engine", m["closed"], f"{m['closed'] / m['bare']:.2f} x floor"),
        ("closed loop, Python engine", m["closed_python"], f"{m['closed_python'] / m['bare']:.2f} x floor"),
    ]
    for t in threads:
        rows.append((f"{BATCH_SIZE} variants, {t} thread(s), compiled", m[f"batch{t}"], ""))
        rows[-1] = (*rows[-1][:2], f"{results[f'batch_fraction_of_floor_{t}t']:.2f} of the {t}-thread floor")
        frac = results[f"mujoco_batch_fraction_of_floor_{t}t"]
        rows.append((f"{BATCH_SIZE} variants, {t} thread(s), mujoco.batch", m[f"mjbatch{t}"], f"{frac:.2f} of it"))
        frac = results[f"batch_fraction_of_open_loop_{t}t"]
        note = f"compiled closed loop reaches {frac:.2f} of it"
        rows.append((f"{BATCH_SIZE} sims open loop in C, {t} thread(s)", m[f"open{t}"], note))
    for label, us, note in rows:
        print(f"  {label:<46} {us:8.1f} us/step  {note}")

    if args.montecarlo_runs > 0:
        runs = min(args.montecarlo_runs, sweep.n_runs)
        subset = dataclasses.replace(sweep, values=sweep.values[:runs])
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            outcome = run_sweep(subset, Path(tmp) / "mc", engine="compiled")
            wall = time.perf_counter() - start
        steps = round(sweep.base.horizon_s / sweep.base.simulation.timestep_s)
        spent = outcome.timings
        results[f"montecarlo_{runs}_wall_s"] = wall
        results["montecarlo_floor_ratio"] = wall / (runs * steps * m["bare"] * 1e-6 / cores)
        results["analysis_share"] = spent["analysis_s"] / sum(spent.values())
        results["montecarlo_timings_s"] = spent
        results["montecarlo_runs"], results["montecarlo_horizon_s"] = runs, sweep.base.horizon_s
        settled = sum(bool(r["settled"]) for r in outcome.rows)
        print(
            f"  Monte Carlo of Fig. 9: {runs} runs x {sweep.base.horizon_s:g} s in {wall:.1f} s wall "
            f"({cores} worker processes, compiled), {settled} settled; "
            f"{results['montecarlo_floor_ratio']:.2f} x the floor; eigen-analysis "
            f"{100 * results['analysis_share']:.1f} % of the chunks' time"  # type: ignore[operator]
        )
    if args.dask_runs > 0:
        subset = dataclasses.replace(sweep, values=sweep.values[: args.dask_runs], chunk_size=8)
        per_s = {workers: dask_throughput(subset, workers) for workers in (1, cores)}
        results["dask_scaling"] = per_s[cores] / (cores * per_s[1])
        results["dask_runs_per_s"] = {f"{w}_workers": v for w, v in per_s.items()}
        print(
            f"  Dask LocalCluster, {subset.n_runs} runs: {per_s[1]:.2f} runs/s on 1 worker, {per_s[cores]:.2f} on "
            f"{cores}: {results['dask_scaling']:.2f} of {cores} x one worker"
        )
    if args.interactive:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from interactive import measure

        figures = measure(args.repeats, bare_us=m["bare"])
        results.update(figures)
        for key in ("analysis_s", "analysis_reference_s", "tune_s", "compare_floor_ratio", "fig01_run_s"):
            print(f"  {key:<46} {figures[key]:8.3f}")
        print(f"  {'logging_ratio ((run + recording) / run)':<46} {figures['logging_ratio']:8.3f}")
    results["load_average"] = {"before": load_before, "after": os.getloadavg()}
    results["machine"] = {"cpu": cpu_name(), "python": platform.python_version(), "mujoco": mujoco.__version__}
    results["conditions"] = {
        "model": "Table 1 (43 DOF, 50 springs), RK4, 1 ms",
        "repeats": args.repeats,
        "single_run_steps": n,
        "batch_size": BATCH_SIZE,
        "batch_horizon_s": args.batch_horizon,
    }
    if args.json:
        write_json(args.json, results)
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
