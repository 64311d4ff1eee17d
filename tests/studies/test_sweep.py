"""Sweeps: batched variants are single runs, tables are exact, resumable and loss-free."""

from __future__ import annotations

import dataclasses
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import FIG09, quick_fig09

from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.sweep import load_sweep
from wbc_mujoco.plants.mjcf import compile_model, configure
from wbc_mujoco.plants.planar.build import build_spacecraft
from wbc_mujoco.plants.planar.metrics import spacecraft_metrics
from wbc_mujoco.sim.batch import batch_key, run_batch
from wbc_mujoco.sim.plant import BatchPlant
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.studies.sweep import chunk_path, read_table, run_chunk, run_sweep

# Relative agreement the issue asks of a batched and a single run of one variant. We see
# bitwise equality: both integrate the same model constants with the same operations.
EQUAL_RTOL = 1e-12

VARIANTS = [
    {},
    {"spacecraft.appendages.left.kx_n_per_m": 8123.45678901234, "spacecraft.bus.mass_kg": 45.5},
    {
        "spacecraft.appendages.right.mass_kg": 0.23,
        "spacecraft.appendages.left.damping_ns_per_m": 0.5,
        "controller.k0x_n_per_m": 1500.0,
    },
    {"spacecraft.bus.inertia_kgm2": 0.31, "spacecraft.appendages.right.kd_n_per_m": 8500.0, "controller.zct": 7.0},
]


def _short(fig09: Scenario, horizon_s: float) -> Scenario:
    return dataclasses.replace(fig09, horizon_s=horizon_s)


def _write(tmp_path: Path, name: str, body: str, base: Path | None = None) -> Path:
    """A sweep file; its base is Fig. 9 with quick ramps unless given (short horizons must outlast it)."""
    path = tmp_path / f"{name}.toml"
    path.write_text(f'base = "{base or quick_fig09(tmp_path)}"\n{body}', encoding="utf-8")
    return path


def test_batched_variants_are_single_runs_of_their_own_models(fig09: Scenario) -> None:
    """Each variant in one Batch gives the trajectory of a fresh single run of that variant."""
    scenarios = [apply_parameters(_short(fig09, 1.0), v) for v in VARIANTS]
    assert len({batch_key(s) for s in scenarios}) == 1  # one batch for all four
    batched = run_batch(scenarios, nthread=2, all_masses=True)
    for scenario, traj in zip(scenarios, batched, strict=True):
        single = run_scenario(scenario).arrays()
        got = traj.arrays()
        assert single.keys() == got.keys()
        for name, expected in single.items():
            assert got[name].shape == expected.shape, name
            scale = np.abs(expected).max()
            assert np.abs(got[name] - expected).max() <= EQUAL_RTOL * scale, name


def test_per_simulation_model_fields_equal_a_compiled_variant(fig09: Scenario) -> None:
    """expand + set_const leave every array of simulation i's model equal to its own compile."""
    from wbc_mujoco.sim.batch import set_variant_models

    scenarios = [apply_parameters(fig09, v) for v in VARIANTS]
    model = configure(compile_model(build_spacecraft(fig09.plant)), fig09.simulation)
    plant = BatchPlant(model, len(scenarios), nthread=1)
    kind = fig09.plant_kind
    set_variant_models(plant.batch, model, [kind.batch_model_fields(model, s.plant) for s in scenarios])
    for i, s in enumerate(scenarios):
        own = configure(compile_model(build_spacecraft(s.plant)), s.simulation)
        batch_model = plant.batch.get_model(i)
        for name in dir(own):
            value = getattr(own, name)
            if not name.startswith("_") and isinstance(value, np.ndarray) and value.dtype.kind in "fiu":
                np.testing.assert_array_equal(getattr(batch_model, name), value, err_msg=f"sim {i}: {name}")


def test_structural_variants_run_in_separate_batches(fig09: Scenario, tmp_path: Path) -> None:
    """Segments change the model's layout: two batches in one chunk, each row its own single run."""
    sweep = load_sweep(
        _write(
            tmp_path,
            "segments",
            'horizon_s = 0.3\n[grid]\n"spacecraft.appendages.left.segments" = [4, 5]\n'
            '"spacecraft.appendages.left.kx_n_per_m" = [6000.0, 7000.0]\n',
        )
    )
    keys = {batch_key(sweep.scenario(r)) for r in range(sweep.n_runs)}
    assert len(keys) == 2
    rows = run_chunk(sweep, range(sweep.n_runs))
    assert [r["run"] for r in rows] == [0, 1, 2, 3]
    for row in rows:
        expected = spacecraft_metrics(run_scenario(sweep.scenario(row["run"]))).as_dict()
        assert row["tip_left_final_error_m"] == expected["tip_left"]["final_error_m"]
        assert row["bus_overshoot_pct"] == expected["bus"]["overshoot_pct"]


MONTECARLO = """
horizon_s = 6.0
chunk_size = 8
[montecarlo]
runs = 16
seed = 7
[montecarlo.parameters]
"spacecraft.appendages.left.kx_n_per_m" = { distribution = "uniform", relative = 0.2 }
"spacecraft.appendages.right.kx_n_per_m" = { distribution = "uniform", relative = 0.2 }
"spacecraft.appendages.left.kd_n_per_m" = { distribution = "uniform", relative = 0.2 }
"spacecraft.appendages.right.kd_n_per_m" = { distribution = "uniform", relative = 0.2 }
"""


@pytest.mark.slow
def test_montecarlo_of_stiffness_settles_and_records_the_draws(fig09: Scenario, tmp_path: Path) -> None:
    """+-20 % on the panel stiffnesses: every run settles in under the paper's 5 s.

    The bus sees the panels only through the root springs, and the loop has no mode near
    instability (the analysis' slowest decay is the un-loaded symmetric mode); Zc depends
    on m0 only and Z0 on the design lattice, so the dispersion detunes only the impedance
    match, which does not make the loop unstable. The table holds exactly the values drawn
    here with the file's seed (numpy Generator, in file order, 15 significant digits).
    """
    sweep = load_sweep(_write(tmp_path, "mc", MONTECARLO, base=FIG09))  # the paper's ramps: its 5 s claim
    with ThreadPoolExecutor(max_workers=1) as pool:
        outcome = run_sweep(sweep, tmp_path / "out", executor=pool)
    rows = outcome.rows
    assert [r["run"] for r in rows] == list(range(16))
    rng = np.random.default_rng(7)
    for name, k in (("left.kx", 7000.0), ("right.kx", 7000.0), ("left.kd", 10000.0), ("right.kd", 10000.0)):
        drawn = rng.uniform(0.8 * k, 1.2 * k, 16)
        column = f"spacecraft.appendages.{name}_n_per_m"
        recorded = np.array([r[column] for r in rows])
        np.testing.assert_array_equal(recorded, [float(f"{d:.15g}") for d in drawn])
        assert np.all(np.abs(recorded / k - 1) <= 0.2)
    assert all(r["settled"] and r["stable"] and not r["diverged"] for r in rows)
    assert max(r["settling_time_s"] for r in rows) < 5.0


RESUME = """
horizon_s = 0.4
chunk_size = 2
[grid]
"controller.k0x_n_per_m" = [800.0, 1000.0, 1200.0]
"spacecraft.bus.mass_kg" = [45.0, 55.0]
"""


class _Interrupt(Exception):
    pass


@pytest.mark.slow
def test_interrupted_sweep_resumes_to_the_same_table(tmp_path: Path) -> None:
    sweep = load_sweep(_write(tmp_path, "resume", RESUME))
    with ThreadPoolExecutor(max_workers=1) as pool:
        whole = run_sweep(sweep, tmp_path / "whole", executor=pool)

    def stop_after_first_chunk(done: int, total: int) -> None:
        if done >= 2:
            raise _Interrupt

    out = tmp_path / "resumed"
    with ThreadPoolExecutor(max_workers=1) as pool, pytest.raises(_Interrupt):
        run_sweep(sweep, out, executor=pool, progress=stop_after_first_chunk)
    written = [chunk_path(out, i).exists() for i in range(3)]
    assert written[0] and not all(written)  # stopped part-way, nothing merged yet
    assert not (out / "results.csv").exists()
    with ThreadPoolExecutor(max_workers=1) as pool:
        resumed = run_sweep(sweep, out, executor=pool)
    assert resumed.skipped_chunks == sum(written) and resumed.ran_chunks == 3 - sum(written)
    assert resumed.table.read_bytes() == whole.table.read_bytes()
    assert len(resumed.rows) == 6


def test_a_diverging_run_is_recorded_and_the_others_complete(fig09: Scenario, tmp_path: Path) -> None:
    """k0 = 1e9 N/m: k0 T^2 / m0 = 20 >> 4, the sampled loop is violently unstable."""
    sweep = load_sweep(
        _write(tmp_path, "diverge", 'horizon_s = 1.0\n[grid]\n"controller.k0x_n_per_m" = [1000.0, 1e9]\n')
    )
    with ThreadPoolExecutor(max_workers=1) as pool:
        rows = run_sweep(sweep, tmp_path / "out", executor=pool).rows
    good, bad = rows
    assert bad["diverged"] is True and 0 < bad["diverged_at_s"] < 1.0
    assert bad["settled"] is False
    assert bad["stable"] is False and bad["max_growth_rate_per_s"] > 1.0  # the analysis sees it too
    assert good["stable"] is True
    assert all(bad[k] is None for k in ("settling_time_s", "bus_final_error_m", "force_peak_n"))
    single = run_scenario(sweep.scenario(1), allow_divergence=True)
    assert single.diverged and single.diverged_at_s == bad["diverged_at_s"]
    assert good["diverged"] is False
    expected = spacecraft_metrics(run_scenario(sweep.scenario(0))).as_dict()
    assert good["bus_final_error_m"] == expected["bus"]["final_error_m"]


@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_table(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    sweep = load_sweep(_write(tmp_path, "dask", RESUME))
    with ThreadPoolExecutor(max_workers=1) as pool:
        local = run_sweep(sweep, tmp_path / "local", executor=pool)
    with (
        distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=":0") as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = run_sweep(sweep, tmp_path / "dask", executor=client.get_executor())
    assert remote.table.read_bytes() == local.table.read_bytes()


def test_read_table_round_trips_floats_exactly(tmp_path: Path) -> None:
    from wbc_mujoco.studies.sweep import format_rows

    values = [0.1, 1 / 3, 7123.456789012345, 5e-324, -0.0]
    path = tmp_path / "t.csv"
    path.write_text(
        format_rows(["run", "x", "flag"], [{"run": i, "x": v, "flag": i % 2 == 0} for i, v in enumerate(values)], True)
    )
    rows = read_table(path)
    assert [r["x"] for r in rows] == values and [r["flag"] for r in rows] == [True, False, True, False, True]


def test_same_file_same_runs(tmp_path: Path) -> None:
    path = _write(tmp_path, "mc", MONTECARLO)
    assert load_sweep(path).values == load_sweep(path).values


def test_mujoco_batch_has_the_per_simulation_fields_we_use() -> None:
    fields = mujoco.batch.MODEL_FIELDS
    assert {"body_mass", "body_inertia", "tendon_stiffness", "tendon_damping"} <= set(fields)


SUMMARY = """
horizon_s = 0.4
chunk_size = 2
[grid]
"controller.k0x_n_per_m" = [700.0, 800.0, 1000.0, 1200.0, 1e9]
"""


def _percentile(sorted_values: list[float], p: float) -> float:
    """Linear interpolation between closest ranks (rank p/100 (n - 1)), written out."""
    rank = p / 100 * (len(sorted_values) - 1)
    lo = int(rank)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (rank - lo)


def test_summary_percentiles_and_fractions_are_those_of_the_table(tmp_path: Path) -> None:
    """summary.json recomputed from results.csv alone (the csv module, floats parsed by hand):
    the fractions count the table's flags, each metric's n, min, max and percentiles are those
    of the runs that did not diverge (the k0 = 1e9 run diverges and has empty cells)."""
    import csv
    import json

    from wbc_mujoco.studies.sweep_report import PERCENTILES, write_report

    sweep = load_sweep(_write(tmp_path, "summary", SUMMARY))
    with ThreadPoolExecutor(max_workers=1) as pool:
        outcome = run_sweep(sweep, tmp_path / "out", executor=pool)
    write_report(tmp_path / "out", sweep, outcome.rows)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    with (tmp_path / "out" / "results.csv").open(newline="") as f:
        table = list(csv.DictReader(f))
    n = len(table)
    assert n == 5 and summary["runs"] == n
    for flag in ("stable", "settled", "diverged"):
        assert summary[f"{flag}_fraction"] == sum(r[flag] == "true" for r in table) / n
    assert summary["diverged_runs"] == [int(r["run"]) for r in table if r["diverged"] == "true"] == [4]
    checked = 0
    for name, stats in summary["metrics"].items():
        values = sorted(float(r[name]) for r in table if r[name] != "")
        # the diverged run has no metrics (nor an unsettled one a time); the eigen-analysis is of
        # every run's linearised loop, the diverged one's included (its growth explains it)
        assert stats["n"] == len(values) <= (n if name == "max_growth_rate_per_s" else 4), name
        assert (stats["min"], stats["max"]) == (values[0], values[-1])
        for p in PERCENTILES:
            assert stats[f"p{p}"] == pytest.approx(_percentile(values, p), rel=1e-12, abs=1e-300), (name, p)
        checked += 1
    assert checked >= 10


@pytest.mark.slow
def test_dask_cluster_of_worker_processes_gives_the_local_table(tmp_path: Path) -> None:
    """Chunks pickled to two worker processes (not threads of this one) and back."""
    distributed = pytest.importorskip("distributed")
    sweep = load_sweep(_write(tmp_path, "dask", RESUME))
    with ThreadPoolExecutor(max_workers=1) as pool:
        local = run_sweep(sweep, tmp_path / "local", executor=pool)
    with (
        distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1, dashboard_address=":0") as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = run_sweep(sweep, tmp_path / "dask", executor=client.get_executor())
        workers = client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values()) - {__import__("os").getpid()}) == 2  # two processes, neither this one
    assert remote.table.read_bytes() == local.table.read_bytes()
