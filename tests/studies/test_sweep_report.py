"""Sweep figures and summaries read right (issue 18): a grid is a map over its axes with
the runs that diverged, are unstable or had not settled marked; a Monte Carlo keeps its
histogram (whole runs on the axis) and a scatter per dispersed parameter."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import FIG09
from matplotlib.image import AxesImage

from wbc_mujoco.config.sweep import Sweep, load_sweep
from wbc_mujoco.studies.sweep import METRIC_COLUMNS
from wbc_mujoco.studies.sweep_report import status, summarize_sweep, summary_markdown, sweep_figure


def _sweep(tmp_path: Path, body: str) -> Sweep:
    path = tmp_path / "s.toml"
    path.write_text(f'base = "{FIG09}"\n{body}', encoding="utf-8")
    return load_sweep(path)


def _rows(sweep: Sweep, kinds: list[str]) -> list[dict[str, Any]]:
    """Made-up table rows (no simulation): run i has status kinds[i] and settles in 1 + i s."""
    rows = []
    for i, (values, kind) in enumerate(zip(sweep.values, kinds, strict=True)):
        settled = kind == "settled"
        row = {"run": i, **values, "diverged": kind == "diverged", "stable": kind not in ("diverged", "unstable")}
        row.update(settled=settled, max_growth_rate_per_s=-0.5 if row["stable"] else 2.0)
        row.update({m: (1.0 + i if settled else None) for m in METRIC_COLUMNS})
        rows.append(row)
    return rows


GRID2 = '[grid]\n"controller.k0x_n_per_m" = [500.0, 1000.0]\n"controller.k0y_n_per_m" = [500.0, 1000.0, 2000.0]\n'


def test_a_two_parameter_grid_is_a_heat_map_with_its_failures_marked(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path, GRID2)
    kinds = ["settled", "diverged", "settled", "unstable", "unsettled", "settled"]
    rows = _rows(sweep, kinds)
    assert [status(r) for r in rows] == kinds
    fig = sweep_figure(sweep, rows)
    ax = fig.axes[0]
    (image,) = [a for a in ax.get_children() if isinstance(a, AxesImage)]
    grid = np.asarray(image.get_array(), dtype=float)
    assert grid.shape == (2, 3)  # k0x down, k0y across, the last varying fastest
    np.testing.assert_array_equal(grid[0], [1.0, np.nan, 3.0])
    np.testing.assert_array_equal(grid[1], [np.nan, np.nan, 6.0])
    texts = {(round(t.get_position()[0]), round(t.get_position()[1])): t.get_text() for t in ax.texts}
    assert texts[(1, 0)] == "diverged" and texts[(0, 1)] == "unstable" and texts[(1, 1)] == "unsettled"
    assert ax.get_xlabel() == "controller.k0y_n_per_m" and ax.get_ylabel() == "controller.k0x_n_per_m"


def test_a_grid_of_three_parameters_is_small_multiples(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path, GRID2 + '"spacecraft.bus.mass_kg" = [40.0, 50.0, 60.0]\n')
    fig = sweep_figure(sweep, _rows(sweep, ["settled"] * sweep.n_runs))
    maps = [a for a in fig.axes if any(isinstance(c, AxesImage) for c in a.get_children())]
    assert [a.get_title() for a in maps] == [f"spacecraft.bus.mass_kg = {m:g}" for m in (40, 50, 60)]


def test_a_one_parameter_grid_is_lines_over_it_with_failures_marked(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path, '[grid]\n"controller.k0x_n_per_m" = [100.0, 1000.0, 10000.0, 1e9]\n')
    fig = sweep_figure(sweep, _rows(sweep, ["settled", "settled", "unsettled", "diverged"]))
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"  # the values span seven decades
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "diverged (1)" in labels and "unsettled (1)" in labels


def test_a_montecarlo_keeps_the_histogram_and_a_scatter_per_parameter(tmp_path: Path) -> None:
    body = (
        "[montecarlo]\nruns = 40\nseed = 3\n[montecarlo.parameters]\n"
        '"spacecraft.bus.mass_kg" = { distribution = "uniform", relative = 0.1 }\n'
        '"controller.k0x_n_per_m" = { distribution = "uniform", relative = 0.2 }\n'
    )
    sweep = _sweep(tmp_path, body)
    rows = _rows(sweep, ["settled"] * 38 + ["unsettled", "diverged"])
    mass = np.array([r["spacecraft.bus.mass_kg"] for r in rows])
    for r, m in zip(rows, mass, strict=True):  # settling grows with the bus mass: r close to +1
        if r["settling_time_s"] is not None:
            r["settling_time_s"] = 2.0 + 0.1 * m
    fig = sweep_figure(sweep, rows)
    hist, *scatters = [a for a in fig.axes if a.get_visible()]
    assert hist.get_ylabel() == "runs"
    assert all(float(t).is_integer() for t in hist.get_yticks())  # whole runs
    assert len(scatters) == 2
    assert scatters[0].get_title() == "bus.mass_kg: r = +1.00"
    k0 = np.array([r["controller.k0x_n_per_m"] for r in rows])[:38]
    settle = np.array([r["settling_time_s"] for r in rows[:38]])
    assert scatters[1].get_title() == f"k0x_n_per_m: r = {np.corrcoef(k0, settle)[0, 1]:+.2f}"


def test_the_summary_has_the_torque_peak_the_growth_rate_and_for_a_grid_a_run_table(tmp_path: Path) -> None:
    sweep = _sweep(tmp_path, GRID2)
    rows = _rows(sweep, ["settled", "diverged", "settled", "unstable", "unsettled", "settled"])
    summary = summarize_sweep(sweep, rows)
    assert summary["metrics"]["torque_peak_nm"]["max"] == 6.0
    assert summary["metrics"]["max_growth_rate_per_s"]["max"] == pytest.approx(2.0)
    assert summary["unstable_runs"] == [1, 3]
    text = summary_markdown(summary, "settling.png", rows)
    assert "| torque_peak_nm |" in text and "| max_growth_rate_per_s |" in text
    table = text.split("## Runs", 1)[1].strip().splitlines()
    assert len(table) == 2 + len(rows)
    assert table[3].split(" | ")[3] == "diverged"
    # the loop's word beside the status, from its growth rate: -0.5 1/s stable, +2 1/s unstable
    assert table[2].split(" | ")[4] == "stable" and table[5].split(" | ")[4] == "unstable"
