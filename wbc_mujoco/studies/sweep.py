"""Run a sweep: chunks of runs on any ``concurrent.futures.Executor``, written as they finish.

The runs of a sweep are cut into fixed chunks of consecutive run indices. A chunk is the
unit of work (one task on the executor; inside it one ``mujoco.batch.Batch`` per
structure, see ``batch_run``), of output (``chunks/chunk_NNNNN.csv``, written atomically
when it finishes) and of resumption: started again on the same output directory, a sweep
runs only the chunks that have no file yet. The chunks are fixed by the sweep file, and a
run's result does not depend on which process ran its chunk, so an interrupted and
resumed sweep ends with byte for byte the table of an uninterrupted one.

A run that diverges is a row with ``diverged = true``, the time it was detected and empty
metrics; the other runs of its batch go on.

The table is CSV or Parquet (``table_format``, ``studies/tables.py``). The loop runs in
Python or compiled (``engine``, see ``sim/batch.run_batch``). Each run's eigen-analysis
(``stable``, ``max_growth_rate_per_s``) is made from its batch's compiled model (no model
is compiled per run) and shared between runs whose plants are the same (a sweep over
controller gains linearises the plant once); a sweep file may switch it off
(``analysis = false``). ``run_chunk_timed`` reports where a chunk's time went.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.analysis.gain_check import check_derived, derived_gains
from wbc_mujoco.analysis.pointing import SUMMARY_KEYS, pointing_summary, run_pointing
from wbc_mujoco.analysis.stability import StabilityResult
from wbc_mujoco.analysis.variants import variant_analyses
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.sweep import Sweep
from wbc_mujoco.errors import ParameterError, ScenarioError
from wbc_mujoco.io import write_json
from wbc_mujoco.sim.batch import batch_key, run_batch
from wbc_mujoco.sim.loop import check_engine
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.studies.pool import default_executor, single_threaded_blas, stop_now
from wbc_mujoco.studies.tables import (
    SUFFIXES,
    TABLE_FORMATS,
    format_rows,
    merge_chunks,
    read_table,
    schema,
    write_chunk,
)

__all__ = [
    "METRIC_COLUMNS",
    "STATUS_COLUMNS",
    "TIMING_KEYS",
    "SweepOutcome",
    "format_rows",
    "read_table",
    "run_chunk",
    "run_chunk_timed",
    "run_sweep",
    "started_engine",
]

POINTS: Final = ("bus", "tip_left", "tip_right")
# (column, unit) of every metric in the table; see metrics.py for the definitions.
METRIC_COLUMNS: Final = (
    "settling_time_s",  # the run's: the latest 2 % settling time of the bus and the tips (run_settling_time)
    *(f"{p}_settling_time_s" for p in POINTS),
    *(f"{p}_final_error_m" for p in POINTS),
    *(f"{p}_overshoot_pct" for p in POINTS),
    *(f"{p}_residual_m" for p in POINTS),
    "attitude_final_error_rad",
    "attitude_peak_deviation_rad",
    "force_peak_n",
    "torque_peak_nm",
    "energy_final_j",
    "propellant_kg",  # thrusters only: sum of impulse / (Isp g0)
    # the ECSS pointing after the reference's end (analysis/pointing.pointing_summary): the
    # worst APE and 1 s RPE of the translation (m) and attitude (rad) axes, the jitter's peak
    *SUMMARY_KEYS,
)
# stable / max_growth_rate_per_s: the eigen-analysis of the run's own linearised closed
# loop at its target (stability.analyse, as `wbc-mujoco run` reports it); empty with
# `analysis = false` in the sweep file.
# gain_check: where the run's gains are derived from its plant, what the check before flying
# did to them (analysis/gain_check.py: held, lowered, raised or unstable; unchecked with
# `analysis = false`); empty where the file gives them.
STATUS_COLUMNS: Final = ("diverged", "diverged_at_s", "stable", "max_growth_rate_per_s", "settled", "gain_check")
TABLE_STEM: Final = "results"
MANIFEST_NAME: Final = "sweep.json"
CHUNK_DIR: Final = "chunks"
# where a chunk's time goes (seconds, summed over the chunks a sweep ran)
TIMING_KEYS: Final = ("simulate_s", "analysis_s", "metrics_s")

ChunkDone = Callable[[int, int], None]  # (runs done, runs in the sweep)


def columns(sweep: Sweep) -> list[str]:
    return ["run", *sweep.names, *STATUS_COLUMNS, *METRIC_COLUMNS]


def _row(
    run: int,
    values: dict[str, Any],
    traj: Trajectory,
    stability: StabilityResult | None,
    scenario: Scenario,
    check: str | None,
) -> dict[str, Any]:
    kind = scenario.plant_kind
    row: dict[str, Any] = {"run": run, **values, "gain_check": check}
    if stability is not None:
        row.update(stable=stability.stable, max_growth_rate_per_s=stability.max_growth_rate_per_s)
    if traj.diverged:
        row.update(diverged=True, diverged_at_s=traj.diverged_at_s, settled=False)
        row.update(dict.fromkeys(METRIC_COLUMNS))
        return row
    typed = kind.metrics(traj)
    m = typed.as_dict()
    settling = typed.settling_time_s
    row.update(diverged=False, diverged_at_s=None, settled=settling is not None)
    row["settling_time_s"] = settling
    for p in POINTS:
        for key in ("settling_time_s", "final_error_m", "overshoot_pct", "residual_m"):
            row[f"{p}_{key}"] = m[p][key] if p in m else None
    row["attitude_final_error_rad"] = m["attitude"]["final_error_rad"]
    row["attitude_peak_deviation_rad"] = m["attitude"]["peak_deviation_rad"]
    for key in ("force_peak_n", "torque_peak_nm", "energy_final_j"):
        row[key] = m[key]
    row["propellant_kg"] = m["thrusters"]["propellant_kg"] if "thrusters" in m else None
    row.update(pointing_summary(run_pointing(scenario, traj, stability)))
    return row


def run_chunk_timed(
    sweep: Sweep, runs: Sequence[int], nthread: int = 1, engine: str = "python"
) -> tuple[list[dict[str, Any]], dict[str, float]]:
    """The table rows of some runs (one batch per structure among them), and where the
    time went (``TIMING_KEYS``, seconds).

    A module-level function of picklable arguments, so that any executor (a process pool,
    a Dask cluster) can run it.
    """
    timings = dict.fromkeys(TIMING_KEYS, 0.0)
    scenarios, checks = {}, {}
    for run in runs:  # derived gains checked (and lowered where they would not hold) as `run` does
        variant = apply_parameters(sweep.base, sweep.values[run])
        if not sweep.analysis:  # no eigen-analysis asked for: flown as derived, and the column says so
            scenarios[run], checks[run] = variant, "unchecked" if derived_gains(variant) else None
            continue
        start = time.perf_counter()
        scenarios[run], check = check_derived(variant)
        checks[run] = None if check is None else check.outcome
        timings["analysis_s"] += time.perf_counter() - start
    groups: dict[str, list[int]] = {}
    for run, scenario in scenarios.items():
        groups.setdefault(batch_key(scenario), []).append(run)
    rows: dict[int, dict[str, Any]] = {}
    for members in groups.values():
        variants = [scenarios[r] for r in members]
        start = time.perf_counter()
        trajectories = run_batch(variants, nthread=nthread, engine=engine)
        timings["simulate_s"] += time.perf_counter() - start
        stabilities: list[StabilityResult | None] = [None] * len(variants)
        if sweep.analysis:
            start = time.perf_counter()
            stabilities = variant_analyses(variants)
            timings["analysis_s"] += time.perf_counter() - start
        start = time.perf_counter()
        for run, traj, stability in zip(members, trajectories, stabilities, strict=True):
            rows[run] = _row(run, sweep.values[run], traj, stability, scenarios[run], checks[run])
        timings["metrics_s"] += time.perf_counter() - start
    return [rows[r] for r in sorted(rows)], timings


def run_chunk(sweep: Sweep, runs: Sequence[int], nthread: int = 1, engine: str = "python") -> list[dict[str, Any]]:
    """The table rows of some runs (``run_chunk_timed`` without the timings)."""
    return run_chunk_timed(sweep, runs, nthread, engine)[0]


@dataclass(frozen=True)
class SweepOutcome:
    table: Path
    rows: list[dict[str, Any]]
    ran_chunks: int
    skipped_chunks: int
    timings: dict[str, float] = field(default_factory=dict)  # TIMING_KEYS over the chunks run now


def _check_manifest(out: Path, sweep: Sweep, engine: str, table_format: str) -> None:
    """A directory holds one sweep, run one way: what decides its table's bytes must match."""
    path = out / MANIFEST_NAME
    manifest = {
        "sweep": sweep.id,
        "fingerprint": sweep.fingerprint(),
        "runs": sweep.n_runs,
        "columns": columns(sweep),
        "engine": engine,
        "table_format": table_format,
    }
    if path.exists():
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            old = None
        if not isinstance(old, dict) or (old.get("fingerprint"), old.get("columns")) != (
            manifest["fingerprint"],
            manifest["columns"],
        ):
            raise ScenarioError(
                f"{out}: holds the results of another sweep (or of another version of this one); "
                "use another --out directory or remove this one"
            )
        for key, default in (("engine", "python"), ("table_format", "csv")):
            if old.get(key, default) != manifest[key]:
                raise ScenarioError(
                    f"{out}: this sweep was started with {key} {old.get(key, default)!r}; "
                    f"resume it the same way, or use another --out directory"
                )
        return
    write_json(path, manifest)


def started_engine(out: Path) -> str | None:
    """The engine the sweep in ``out`` was started with (None: none started there, or unreadable)."""
    try:
        manifest = json.loads((out / MANIFEST_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return manifest.get("engine", "python") if isinstance(manifest, dict) else None


def chunk_path(out: Path, chunk: int, table_format: str = "csv") -> Path:
    return out / CHUNK_DIR / f"chunk_{chunk:05d}{SUFFIXES[table_format]}"


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    executor: Executor | None = None,
    nthread: int = 1,
    progress: ChunkDone | None = None,
    workers: int | None = None,
    engine: str = "python",
    table_format: str = "csv",
) -> SweepOutcome:
    """Run every chunk that has no file in out/chunks yet, then merge the table.

    Args:
        sweep: the sweep.
        out: output directory (results.csv or .parquet, sweep.json, chunks/).
        executor: where chunks run; by default a process pool over the cores (closed here).
        nthread: threads per batch (1: the executor's workers give the parallelism).
        progress: called with (runs done, runs in all) after each chunk, resumed ones included.
        workers: size of the default process pool (default: the number of cores).
        engine: ``python`` or ``compiled`` (``sim/batch.run_batch``); a resume must use
            the same (the two agree to round-off, not bit for bit).
        table_format: ``csv`` or ``parquet`` (``studies/tables.py``).
    """
    check_engine(engine, "--engine")
    if table_format not in TABLE_FORMATS:
        raise ParameterError("--table-format", table_format, f"must be one of {', '.join(TABLE_FORMATS)}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    _check_manifest(out, sweep, engine, table_format)
    header = columns(sweep)
    table_schema = None
    if table_format == "parquet":
        table_schema = schema(header, {name: [v[name] for v in sweep.values] for name in sweep.names})
    chunks = sweep.chunks()
    pending = [i for i in range(len(chunks)) if not chunk_path(out, i, table_format).exists()]
    done_runs = sum(len(chunks[i]) for i in range(len(chunks)) if i not in pending)
    timings = dict.fromkeys(TIMING_KEYS, 0.0)
    if progress is not None:
        progress(done_runs, sweep.n_runs)
    if pending:
        own = executor is None
        with single_threaded_blas(own):  # the workers' environment: they inherit it when they start
            pool = default_executor(len(pending), workers) if executor is None else executor
            futures: dict[Future[tuple[list[dict[str, Any]], dict[str, float]]], int] = {}
            interrupted = False
            try:
                futures = {pool.submit(run_chunk_timed, sweep, list(chunks[i]), nthread, engine): i for i in pending}
                for future in as_completed(futures):
                    i = futures[future]
                    rows, spent = future.result()
                    write_chunk(chunk_path(out, i, table_format), header, rows, table_schema)
                    for key in TIMING_KEYS:
                        timings[key] += spent[key]
                    done_runs += len(chunks[i])
                    if progress is not None:
                        progress(done_runs, sweep.n_runs)
            except KeyboardInterrupt:
                interrupted = True
                raise
            finally:
                for future in futures:
                    future.cancel()
                if own and interrupted and isinstance(pool, ProcessPoolExecutor):
                    stop_now(pool)  # Ctrl-C: do not wait for the running chunks
                elif own:
                    pool.shutdown(wait=True, cancel_futures=True)
    table = merge_chunks(
        [chunk_path(out, i, table_format) for i in range(len(chunks))],
        out / f"{TABLE_STEM}{SUFFIXES[table_format]}",
        header,
        table_schema,
    )
    return SweepOutcome(table, read_table(table), len(pending), len(chunks) - len(pending), timings)
