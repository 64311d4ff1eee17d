"""Sweep tables: Parquet is as exact, atomic and resumable as CSV, and holds the same rows;
the engine and the format of a started sweep are kept; the eigen-analysis of a sweep is
each run's own, made without compiling a model per run, and can be switched off."""

from __future__ import annotations

import dataclasses
import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from conftest import quick_fig09

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.sweep import load_sweep
from wbc_mujoco.errors import ScenarioError
from wbc_mujoco.studies.sweep import chunk_path, run_chunk_timed, run_sweep
from wbc_mujoco.studies.tables import read_table, schema, write_chunk

GRID = """
horizon_s = 0.3
chunk_size = 2
[grid]
"controller.k0x_n_per_m" = [800.0, 1000.0, 1200.0]
"spacecraft.appendages.left.segments" = [4, 5]
"""

MONTECARLO = """
horizon_s = 0.3
chunk_size = 3
[montecarlo]
runs = 3
seed = 11
[montecarlo.parameters]
"spacecraft.bus.mass_kg" = { distribution = "uniform", relative = 0.1 }
"spacecraft.appendages.left.mass_kg" = { distribution = "uniform", relative = 0.1 }
"spacecraft.appendages.right.kd_n_per_m" = { distribution = "uniform", relative = 0.1 }
"""


def _sweep(tmp_path: Path, body: str, name: str = "s") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(f'base = "{quick_fig09(tmp_path)}"\n{body}', encoding="utf-8")
    return path


def _run(sweep, out: Path, **options):  # type: ignore[no-untyped-def]
    with ThreadPoolExecutor(max_workers=1) as pool:
        return run_sweep(sweep, out, executor=pool, **options)


def test_parquet_round_trips_every_kind_of_cell(tmp_path: Path) -> None:
    """Floats bit for bit (the awkward ones too), ints, flags and empty cells as null."""
    values = [0.1, 1 / 3, 5e-324, -0.0, 1.7976931348623157e308, None]
    header = ["run", "p", "diverged", "x"]
    rows = [{"run": i, "p": 4 + i, "diverged": i % 2 == 0, "x": v} for i, v in enumerate(values)]
    path = write_chunk(tmp_path / "t.parquet", header, rows, schema(header, {"p": [4 + i for i in range(6)]}))
    back = read_table(path)
    assert [r["run"] for r in back] == list(range(6)) and [r["p"] for r in back] == [4, 5, 6, 7, 8, 9]
    assert [r["diverged"] for r in back] == [True, False] * 3
    for got, want in zip((r["x"] for r in back), values, strict=True):
        assert (got is None and want is None) or np.float64(got).tobytes() == np.float64(want).tobytes()


@pytest.mark.slow
def test_a_parquet_sweep_holds_the_csv_sweeps_rows_and_resumes_to_the_same_bytes(tmp_path: Path) -> None:
    sweep = load_sweep(_sweep(tmp_path, GRID))
    csv_rows = _run(sweep, tmp_path / "csv").rows
    whole = _run(sweep, tmp_path / "whole", table_format="parquet")
    assert whole.table.name == "results.parquet"
    assert [type(r["spacecraft.appendages.left.segments"]) for r in whole.rows] == [int] * 6  # typed columns
    for a, b in zip(csv_rows, whole.rows, strict=True):
        assert a.keys() == b.keys()
        for key in a:
            assert a[key] == b[key] or (a[key] is None and b[key] is None), key

    class Stop(Exception):
        pass

    def stop_after_one_chunk(done: int, total: int) -> None:
        if done >= 2:
            raise Stop

    out = tmp_path / "resumed"
    with pytest.raises(Stop):
        _run(sweep, out, table_format="parquet", progress=stop_after_one_chunk)
    written = [chunk_path(out, i, "parquet").exists() for i in range(3)]
    assert written[0] and not all(written) and not (out / "results.parquet").exists()
    resumed = _run(sweep, out, table_format="parquet")
    assert resumed.skipped_chunks == sum(written)
    assert resumed.table.read_bytes() == whole.table.read_bytes()


@pytest.mark.slow
def test_a_started_sweep_resumes_only_the_way_it_was_started(tmp_path: Path) -> None:
    """CSV and Parquet chunks do not mix, nor do the two engines' (they agree to round-off,
    not byte for byte)."""
    sweep = load_sweep(_sweep(tmp_path, GRID))
    out = tmp_path / "out"
    _run(sweep, out)
    assert json.loads((out / "sweep.json").read_text())["table_format"] == "csv"
    with pytest.raises(ScenarioError, match="started with table_format 'csv'"):
        _run(sweep, out, table_format="parquet")
    with pytest.raises(ScenarioError, match="started with engine 'python'"):
        _run(sweep, out, engine="compiled")


def test_each_runs_analysis_is_its_own_without_a_model_compiled_per_run(tmp_path: Path) -> None:
    """Dispersed masses and stiffnesses: each row's analysis equals ``analyse`` of its own
    scenario (which compiles its model) bit for bit; a grid over a gain on one plant shares
    one linearisation and still gives every run's own result."""
    for body in (MONTECARLO, 'horizon_s = 0.3\n[grid]\n"controller.k0y_n_per_m" = [700.0, 1300.0]\n'):
        sweep = load_sweep(_sweep(tmp_path, body, name="a"))
        rows, timings = run_chunk_timed(sweep, range(sweep.n_runs))
        assert timings["analysis_s"] > 0 and timings["simulate_s"] > 0
        for row in rows:
            own = analyse(sweep.scenario(row["run"]))
            assert own is not None
            assert row["stable"] == own.stable and row["max_growth_rate_per_s"] == own.max_growth_rate_per_s


def test_the_analysis_can_be_switched_off(tmp_path: Path) -> None:
    sweep = load_sweep(_sweep(tmp_path, "analysis = false\n" + GRID))
    assert not sweep.analysis
    on = load_sweep(_sweep(tmp_path, GRID, name="on"))
    assert sweep.fingerprint() != on.fingerprint()  # a table without the analysis is another table
    rows, timings = run_chunk_timed(sweep, range(2))
    assert timings["analysis_s"] == 0.0
    assert all(r.get("stable") is None and r.get("max_growth_rate_per_s") is None for r in rows)
    assert all(r["settled"] is not None for r in rows)


def test_a_compiled_sweep_gives_the_python_sweeps_table(tmp_path: Path) -> None:
    pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")
    sweep = load_sweep(_sweep(tmp_path, MONTECARLO))
    python = _run(sweep, tmp_path / "py")
    fast = _run(sweep, tmp_path / "fast", engine="compiled")
    assert fast.table.read_bytes() == python.table.read_bytes()  # bitwise equal runs, equal tables
    assert dataclasses.asdict(sweep.base)["horizon_s"] == 0.3
