"""``wbc-mujoco compare``: the issue's JSON layout, the bound and the quantiles against
independent computations, each robustness run the nominal design flown on its dispersed
plant (single runs and the planar Batch alike), and the command end to end."""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS, png_size, quick_fig09

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.pointing import SUMMARY_KEYS
from wbc_mujoco.analysis.settling import SETTLING_FRACTION
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.cli import EXIT_OK, main
from wbc_mujoco.config.compare import Compare, load_compare
from wbc_mujoco.sim.run import simulate
from wbc_mujoco.studies.compare import (
    P95_MIN_RUNS,
    compare_json,
    compare_metrics,
    p95_is_max,
    run_compare,
    run_nominal,
    run_robustness,
)

CHAIN = f"""base = "{SCENARIOS / "fig05_force_wbc_k0_50.toml"}"
horizon_s = 30.0
[controllers.force_wbc]
type = "force_wbc"
k0_n_per_m = 50.0
[controllers.pd_notch]
type = "rigid_pd"
natural_frequency_rad_s = 0.5
filter = "notch"
[controllers.lqr]
type = "lqr_oracle"
position_m = 0.5
velocity_m_per_s = 0.01
force_n = 1.0
[robustness]
runs = 3
seed = 4
[robustness.parameters]
"chain.stiffnesses_n_per_m[0]" = {{ distribution = "uniform", relative = 0.3 }}
"chain.masses_kg[1]" = {{ distribution = "uniform", relative = 0.2 }}
"""
METRIC_KEYS = {
    "settling_time_s",
    "settling_after_reference_s",
    "stability",
    "residual_m",
    "force_peak_n",
    "force_impulse_ns",
    "torque_peak_nm",
    "attitude_error_rad",
    "stable",
}


@pytest.fixture(scope="module")
def chain_compare(tmp_path_factory: pytest.TempPathFactory) -> Compare:
    path = tmp_path_factory.mktemp("compare") / "chain.toml"
    path.write_text(CHAIN, encoding="utf-8")
    return load_compare(path)


@pytest.fixture(scope="module")
def chain_outcome(chain_compare: Compare):  # type: ignore[no-untyped-def]
    with ThreadPoolExecutor(max_workers=1) as pool:
        return run_compare(chain_compare, executor=pool)


@pytest.mark.slow
@pytest.mark.xdist_group("chain_compare")  # the module fixture, flown once on one worker
def test_the_json_has_exactly_the_issues_layout(chain_outcome) -> None:  # type: ignore[no-untyped-def]
    report = json.loads(json.dumps(compare_json(chain_outcome)))
    assert set(report) == {
        "scenario",
        "controllers",
        "time_optimal_s",
        "reference_end_s",
        "bound_s",
        "robustness",
        "margins",
        "pointing",
    }
    assert list(report["margins"]) == list(report["controllers"])
    assert list(report["pointing"]) == list(report["controllers"])
    for name, p in report["pointing"].items():  # the chain has one translation axis, no attitude
        assert set(p) == set(SUMMARY_KEYS), name
        assert p["pointing_ape_m"] > 0 and p["pointing_ape_rad"] is None and p["jitter_peak_hz"] is None, name
    for name, worst in report["margins"].items():  # every controller here has a linear form
        assert worst["delay_s"] > 0 and worst["modulus_db"] >= 0, name
    assert report["scenario"] == "fig05_force_wbc_k0_50"
    assert list(report["controllers"]) == ["force_wbc", "pd_notch", "lqr"]
    for metrics in report["controllers"].values():
        assert set(metrics) == METRIC_KEYS
    for summary in report["robustness"].values():
        assert set(summary) == {"runs", "p95_is_max", "settling_time_s", "stable_fraction", "residual_m"}
        assert set(summary["settling_time_s"]) == set(summary["residual_m"]) == {"p50", "p95", "max"}


@pytest.mark.slow  # the chain compare fixture: 8 s
@pytest.mark.xdist_group("chain_compare")  # the module fixture, flown once on one worker
def test_the_bound_is_the_rigid_closed_form(chain_outcome) -> None:  # type: ignore[no-untyped-def]
    """2 sqrt(d M / F): d = 1 m, M = m0 + m1 + m2 = 52 kg, F the WBC run's own peak (1e-12)."""
    report = compare_json(chain_outcome)
    force = report["controllers"]["force_wbc"]["force_peak_n"]
    assert report["time_optimal_s"] == pytest.approx(2 * math.sqrt(1.0 * 52.0 / force), rel=1e-12)
    assert report["reference_end_s"] == 2.0  # the base's 1 m ramp over 2 s
    assert report["bound_s"] == max(report["time_optimal_s"], 2.0)


@pytest.mark.slow  # the chain compare fixture: 8 s
@pytest.mark.xdist_group("chain_compare")  # the module fixture, flown once on one worker
def test_quantiles_are_the_empirical_ones(chain_outcome) -> None:  # type: ignore[no-untyped-def]
    """Inverted CDF: the p-th quantile of n sorted values is the ceil(p n / 100)-th."""
    report = compare_json(chain_outcome)
    for name, rows in chain_outcome.robustness.items():
        for key in ("settling_time_s", "residual_m"):
            values = sorted(math.inf if r[key] is None else r[key] for r in rows)
            for label, p in (("p50", 50), ("p95", 95), ("max", 100)):
                v = values[math.ceil(p * len(values) / 100) - 1]
                assert report["robustness"][name][key][label] == (None if math.isinf(v) else v)
            assert report["robustness"][name]["p95_is_max"]  # 3 runs: the p95 is the largest
            assert report["robustness"][name][key]["p95"] == report["robustness"][name][key]["max"]
        assert report["robustness"][name]["stable_fraction"] == sum(r["stable"] for r in rows) / len(rows)


@pytest.mark.slow
@pytest.mark.xdist_group("chain_compare")  # the module fixture, flown once on one worker
def test_nominal_rows_are_single_runs(chain_compare: Compare, chain_outcome) -> None:  # type: ignore[no-untyped-def]
    for name in chain_compare.names:
        scenario = chain_compare.scenario(name)
        controller = scenario.make_controller()
        traj = simulate(
            scenario.plant_kind, scenario.plant, controller, scenario.reference, scenario.horizon_s, scenario.simulation
        )
        assert chain_outcome.nominal[name]["metrics"] == compare_metrics(
            scenario.plant_kind, traj, analyse(scenario, verdict=False, controller=controller), scenario.reference.end_s
        )


@pytest.mark.slow  # the chain compare fixture: 8 s
@pytest.mark.xdist_group("chain_compare")  # the module fixture, flown once on one worker
def test_robustness_flies_the_nominal_design(chain_compare: Compare, chain_outcome) -> None:  # type: ignore[no-untyped-def]
    """Run 0 of the notched PD: the design made on the nominal chain, flown on the dispersed
    one; a design made on the dispersed chain itself (its notch moved with the mode) flies
    differently, so the test would see a study that re-designed per plant."""
    name = "pd_notch"
    variant = chain_compare.variant(name, 0)
    nominal = chain_compare.scenario(name).make_controller()
    traj = simulate(
        variant.plant_kind, variant.plant, nominal, variant.reference, variant.horizon_s, variant.simulation
    )
    row = compare_metrics(variant.plant_kind, traj, analyse(variant, verdict=False, controller=nominal))
    got = chain_outcome.robustness[name][0]
    assert (got["settling_time_s"], got["residual_m"], got["stable"]) == (
        row["settling_time_s"],
        row["residual_m"],
        row["stable"],
    )
    redesigned = variant.make_controller()
    other = simulate(
        variant.plant_kind, variant.plant, redesigned, variant.reference, variant.horizon_s, variant.simulation
    )
    assert compare_metrics(variant.plant_kind, other, None)["residual_m"] != row["residual_m"]


def test_the_planar_batch_is_the_single_runs(tmp_path: Path) -> None:
    """Two dispersed satellites in one Batch, under the nominal notched PD: the rows a single
    run of each gives. The physics is bitwise the single path; the filter's (B, n) products
    may round differently in a batch (BLAS), so 1e-9 relative. Each run's growth rate is its
    variant's own analysis, the model compiled afresh (no cache): bitwise, since the batch's
    model holding a variant's fields equals that variant's compile in every field."""
    base = quick_fig09(tmp_path)
    path = tmp_path / "c.toml"
    path.write_text(
        f'base = "{base}"\nhorizon_s = 1.0\n[controllers.pd]\ntype = "rigid_pd"\nfilter = "notch"\n'
        "[robustness]\nruns = 2\nseed = 3\n[robustness.parameters]\n"
        '"spacecraft.appendages.left.kx_n_per_m" = { distribution = "uniform", relative = 0.3 }\n',
        encoding="utf-8",
    )
    spec = load_compare(path)
    rows = run_robustness(spec, "pd", [0, 1])
    nominal = spec.scenario("pd").make_controller()
    for run, row in zip((0, 1), rows, strict=True):
        v = spec.variant("pd", run)
        traj = simulate(v.plant_kind, v.plant, nominal, v.reference, v.horizon_s, v.simulation)
        with cache.disabled():
            own = analyse(v, verdict=False, controller=nominal)
        assert own is not None and row["growth_per_s"] == own.max_growth_rate_per_s
        single = compare_metrics(v.plant_kind, traj, own)
        assert row["stable"] == single["stable"]
        for key in ("settling_time_s", "residual_m"):
            assert (row[key] is None) == (single[key] is None)
            if single[key] is not None:
                assert row[key] == pytest.approx(single[key], rel=1e-9)


@pytest.mark.slow
def test_the_command_end_to_end(chain_compare: Compare, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """One worker process: the table, the JSON (the same numbers as the study) and the figure."""
    small = tmp_path / "small.toml"
    small.write_text(
        CHAIN.replace("runs = 3", "runs = 1").replace("horizon_s = 30.0", "horizon_s = 20.0"), encoding="utf-8"
    )
    out, png = tmp_path / "out" / "c.json", tmp_path / "out" / "c.png"
    args = ["compare", str(small), "--json", str(out), "--plot", str(png), "--workers", "1", "--no-progress"]
    assert main(args) == EXIT_OK
    report = json.loads(out.read_text())
    assert set(report["controllers"]) == {"force_wbc", "pd_notch", "lqr"}
    assert png_size(png) == (1200, 560)  # 12 in x 2 panels of 2.8 in, at 100 dpi
    text = capsys.readouterr().out
    assert "rigid time-optimal with the peak |f| of force_wbc" in text and "robustness" in text
    bound = report["time_optimal_s"]
    assert f"{bound:.3g} s" in text and f"bound for the manoeuvre flown: {report['bound_s']:.3g} s" in text
    assert np.isfinite(bound)
    assert "p95 =max: over 1 runs" in text  # one run: its p95 is its only value


def test_p95_is_marked_the_maximum_exactly_when_it_is() -> None:
    """numpy's inverted-CDF p95 of n distinct values is the largest for n < 20, not beyond."""
    for n in range(1, 60):
        largest = np.percentile(np.arange(n, dtype=float), 95, method="inverted_cdf") == n - 1
        assert p95_is_max(n) == bool(largest), n
    assert not p95_is_max(P95_MIN_RUNS) and p95_is_max(P95_MIN_RUNS - 1)


def test_the_bound_is_for_the_reference_flown(tmp_path: Path) -> None:
    """The chain's 1 m move as a 20 s ramp: the rigid bang-bang bound (about 4.5 s with the WBC's
    peak) says nothing of a manoeuvre whose command takes 20 s; the bound for it is the
    reference's end, and the WBC, which follows the reference, is not inside the 2 % band
    before the reference is (at 98 % of its ramp)."""
    slow = tmp_path / "slow.toml"
    text = (SCENARIOS / "fig05_force_wbc_k0_50.toml").read_text(encoding="utf-8")
    slow.write_text(text.replace("duration_s = 2.0", "duration_s = 20.0"), encoding="utf-8")
    path = tmp_path / "c.toml"
    path.write_text(
        f'base = "{slow}"\nhorizon_s = 60.0\n[controllers.force_wbc]\ntype = "force_wbc"\nk0_n_per_m = 50.0\n',
        encoding="utf-8",
    )
    spec = load_compare(path)
    nominal = run_nominal(spec, "force_wbc")
    from wbc_mujoco.studies.compare import CompareOutcome

    report = compare_json(CompareOutcome(spec, {"force_wbc": nominal}, {"force_wbc": []}))
    assert report["reference_end_s"] == 20.0
    assert report["time_optimal_s"] < 20.0 and report["bound_s"] == 20.0
    m = nominal["metrics"]
    assert m["settling_time_s"] >= (1 - SETTLING_FRACTION) * 20.0
    assert m["settling_after_reference_s"] == pytest.approx(max(0.0, m["settling_time_s"] - 20.0), abs=1e-12)
