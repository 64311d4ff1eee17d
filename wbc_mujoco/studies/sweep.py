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
"""

from __future__ import annotations

import csv
import io
import json
import math
import multiprocessing
import os
import signal
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.analysis.stability import StabilityResult, analyse
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.sweep import Sweep
from wbc_mujoco.errors import ScenarioError
from wbc_mujoco.io import atomic_write_text, write_json
from wbc_mujoco.sim.batch import batch_key, run_batch
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = [
    "METRIC_COLUMNS",
    "STATUS_COLUMNS",
    "SweepOutcome",
    "default_executor",
    "read_table",
    "run_chunk",
    "run_sweep",
    "stop_now",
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
)
# stable / max_growth_rate_per_s: the eigen-analysis of the run's own linearised closed
# loop at its target (stability.analyse, as `wbc-mujoco run` reports it), about 0.07 s a run.
STATUS_COLUMNS: Final = ("diverged", "diverged_at_s", "stable", "max_growth_rate_per_s", "settled")
TABLE_NAME: Final = "results.csv"
MANIFEST_NAME: Final = "sweep.json"
CHUNK_DIR: Final = "chunks"

ChunkDone = Callable[[int, int], None]  # (runs done, runs in the sweep)


def columns(sweep: Sweep) -> list[str]:
    return ["run", *sweep.names, *STATUS_COLUMNS, *METRIC_COLUMNS]


def _row(
    run: int, values: dict[str, Any], traj: Trajectory, stability: StabilityResult | None, kind: Any
) -> dict[str, Any]:
    row: dict[str, Any] = {"run": run, **values}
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
    return row


def run_chunk(sweep: Sweep, runs: Sequence[int], nthread: int = 1) -> list[dict[str, Any]]:
    """The table rows of some runs: one batch per structure among them.

    A module-level function of picklable arguments, so that any executor (a process pool,
    a Dask cluster) can run it.
    """
    scenarios = {run: apply_parameters(sweep.base, sweep.values[run]) for run in runs}
    groups: dict[str, list[int]] = {}
    for run, scenario in scenarios.items():
        groups.setdefault(batch_key(scenario), []).append(run)
    rows: dict[int, dict[str, Any]] = {}
    for members in groups.values():
        trajectories = run_batch([scenarios[r] for r in members], nthread=nthread)
        for run, traj in zip(members, trajectories, strict=True):
            scenario = scenarios[run]
            rows[run] = _row(run, sweep.values[run], traj, analyse(scenario, verdict=False), scenario.plant_kind)
    return [rows[r] for r in sorted(rows)]


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def format_rows(header: Sequence[str], rows: Sequence[dict[str, Any]], with_header: bool) -> str:
    """CSV text; floats as repr (they read back bit for bit), None as an empty cell."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    if with_header:
        writer.writerow(header)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in header])
    return buf.getvalue()


def read_table(path: str | Path) -> list[dict[str, Any]]:
    """A results table back as rows: numbers as float (run as int), flags as bool, empty as None."""
    out = []
    with open(path, newline="", encoding="utf-8") as fh:
        for raw in csv.DictReader(fh):
            row: dict[str, Any] = {}
            for key, text in raw.items():
                if key == "run":
                    row[key] = int(text)
                elif text in ("true", "false"):
                    row[key] = text == "true"
                elif text == "":
                    row[key] = None
                else:
                    row[key] = float(text)
            out.append(row)
    return out


@dataclass(frozen=True)
class SweepOutcome:
    table: Path
    rows: list[dict[str, Any]]
    ran_chunks: int
    skipped_chunks: int


def _check_manifest(out: Path, sweep: Sweep) -> None:
    path = out / MANIFEST_NAME
    manifest = {"sweep": sweep.id, "fingerprint": sweep.fingerprint(), "runs": sweep.n_runs, "columns": columns(sweep)}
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
        return
    write_json(path, manifest)


def chunk_path(out: Path, chunk: int) -> Path:
    return out / CHUNK_DIR / f"chunk_{chunk:05d}.csv"


def _ignore_ctrl_c() -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (it stops the workers itself)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_executor(n_chunks: int, workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool over the cores (spawned: MuJoCo's threads and fork do not mix)."""
    n = workers or os.cpu_count() or 1
    return ProcessPoolExecutor(
        max_workers=max(1, min(n, n_chunks)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_ignore_ctrl_c,
    )


def stop_now(pool: ProcessPoolExecutor) -> None:
    """End a pool at once: queued chunks are cancelled, running ones killed. They have no
    file yet, so a resumed sweep runs them again; finished chunks are already on disk."""
    processes = list(getattr(pool, "_processes", {}).values())  # no public way to stop a running call
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join()


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    executor: Executor | None = None,
    nthread: int = 1,
    progress: ChunkDone | None = None,
    workers: int | None = None,
) -> SweepOutcome:
    """Run every chunk that has no file in out/chunks yet, then merge the table.

    Args:
        sweep: the sweep.
        out: output directory (results.csv, sweep.json, chunks/).
        executor: where chunks run; by default a process pool over the cores (closed here).
        nthread: C threads per batch (1: the executor's workers give the parallelism).
        progress: called with (runs done, runs in all) after each chunk, resumed ones included.
        workers: size of the default process pool (default: the number of cores).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    _check_manifest(out, sweep)
    header = columns(sweep)
    chunks = sweep.chunks()
    pending = [i for i in range(len(chunks)) if not chunk_path(out, i).exists()]
    done_runs = sum(len(chunks[i]) for i in range(len(chunks)) if i not in pending)
    if progress is not None:
        progress(done_runs, sweep.n_runs)
    if pending:
        own = executor is None
        pool = default_executor(len(pending), workers) if executor is None else executor
        futures: dict[Future[list[dict[str, Any]]], int] = {}
        interrupted = False
        try:
            futures = {pool.submit(run_chunk, sweep, list(chunks[i]), nthread): i for i in pending}
            for future in as_completed(futures):
                i = futures[future]
                atomic_write_text(chunk_path(out, i), format_rows(header, future.result(), with_header=True))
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
    text = "".join(
        chunk_path(out, i).read_text(encoding="utf-8").split("\n", 1)[1] for i in range(len(chunks))
    )  # every chunk file starts with the same header
    table = atomic_write_text(out / TABLE_NAME, format_rows(header, [], with_header=True) + text)
    return SweepOutcome(table, read_table(table), ran_chunks=len(pending), skipped_chunks=len(chunks) - len(pending))
