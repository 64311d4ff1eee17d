"""The summary of a sweep: percentiles of each metric, the fractions that settled and
diverged, as text for the terminal, as Markdown (with a per-run table for a grid), and a
figure (matplotlib's object API on Agg, the palette of ``sinks/palette.py``):

* a grid is drawn as a map over its axes: lines over the one parameter, a heat map over
  two, small multiples of heat maps (one per value of the others) beyond; every run that
  diverged, is unstable by the eigen-analysis, or had not settled is marked as such;
* a Monte Carlo as a histogram of the settling time and a scatter of it against each
  dispersed parameter, with the correlation coefficient.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Final

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm, Normalize
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from wbc_mujoco.analysis.verdict import stability_word
from wbc_mujoco.config.sweep import Sweep
from wbc_mujoco.io import atomic_write, atomic_write_text
from wbc_mujoco.sinks.palette import hex_colour
from wbc_mujoco.studies.sweep import METRIC_COLUMNS

PERCENTILES: Final = (5, 50, 95)
SUMMARY_METRICS: Final = (
    "settling_time_s",
    "bus_settling_time_s",
    "tip_left_settling_time_s",
    "tip_right_settling_time_s",
    "bus_final_error_m",
    "tip_left_final_error_m",
    "tip_right_final_error_m",
    "bus_overshoot_pct",
    "tip_left_residual_m",
    "tip_right_residual_m",
    "attitude_final_error_rad",
    "force_peak_n",
    "torque_peak_nm",
    "energy_final_j",
    "max_growth_rate_per_s",
    "propellant_kg",
)
SUMMARISED: Final = (*METRIC_COLUMNS, "max_growth_rate_per_s")
TABLE_COLUMNS: Final = ("settling_time_s", "force_peak_n", "torque_peak_nm", "max_growth_rate_per_s")
MAX_TABLE_ROWS: Final = 200  # a grid's per-run table in summary.md (the CSV has them all)
MAX_PANELS: Final = 12  # small multiples drawn for a grid of more than two parameters
PANEL_IN: Final = 3.4
FIGURE_DPI: Final = 110
MARKS: Final = {"diverged": ("X", "diverged"), "unstable": ("s", "unstable"), "unsettled": ("^", "unsettled")}


def metric_values(rows: list[dict[str, Any]], name: str) -> np.ndarray:
    """The finite values of a metric over the runs that have it."""
    values = [r.get(name) for r in rows]
    return np.array([v for v in values if isinstance(v, float) and math.isfinite(v)])


def summarize_sweep(sweep: Sweep, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Counts, fractions and percentiles: of each metric over the runs that did not diverge,
    of the growth rate over every run (the eigen-analysis does not depend on the simulation)."""
    n = len(rows)
    metrics = {}
    for name in SUMMARISED:
        v = metric_values(rows, name)
        if v.size:
            metrics[name] = {
                "n": int(v.size),
                **{f"p{p}": float(np.percentile(v, p)) for p in PERCENTILES},
                "min": float(v.min()),
                "max": float(v.max()),
            }
    return {
        "sweep": sweep.id,
        "title": sweep.title,
        "mode": sweep.mode,
        "runs": n,
        "horizon_s": sweep.base.horizon_s,
        "parameters": list(sweep.names),
        "seed": sweep.seed,
        "stable_fraction": sum(bool(r.get("stable")) for r in rows) / n if n else 0.0,
        "settled_fraction": sum(bool(r.get("settled")) for r in rows) / n if n else 0.0,
        "diverged_fraction": sum(bool(r.get("diverged")) for r in rows) / n if n else 0.0,
        "diverged_runs": [r["run"] for r in rows if r.get("diverged")],
        "unstable_runs": [r["run"] for r in rows if r.get("stable") is False],
        "metrics": metrics,
    }


def _g(x: float) -> str:
    return f"{x:.4g}"


def format_summary(summary: dict[str, Any]) -> str:
    lines = [
        f"{summary['sweep']}: {summary['title']}",
        f"  {summary['runs']} runs ({summary['mode']}), horizon {summary['horizon_s']:g} s; "
        f"stable {100 * summary['stable_fraction']:.1f} %, settled {100 * summary['settled_fraction']:.1f} %, "
        f"diverged {100 * summary['diverged_fraction']:.1f} %",
        f"  {'metric':<30} {'p5':>11} {'p50':>11} {'p95':>11} {'max':>11}",
    ]
    for name in SUMMARY_METRICS:
        m = summary["metrics"].get(name)
        if m:
            lines.append(f"  {name:<30} {_g(m['p5']):>11} {_g(m['p50']):>11} {_g(m['p95']):>11} {_g(m['max']):>11}")
    return "\n".join(lines)


def summary_markdown(summary: dict[str, Any], figure: str | None, rows: list[dict[str, Any]] | None = None) -> str:
    lines = [
        f"# Sweep {summary['sweep']}",
        "",
        summary["title"],
        "",
        f"{summary['runs']} runs ({summary['mode']}"
        + (f", seed {summary['seed']}" if summary["seed"] is not None else "")
        + f"), horizon {summary['horizon_s']:g} s, parameters: "
        + ", ".join(f"`{p}`" for p in summary["parameters"]),
        "",
        f"Stable (eigen-analysis of each run's closed loop): **{100 * summary['stable_fraction']:.1f} %**; "
        f"settled (bus and both tips within 2 % by the end): **{100 * summary['settled_fraction']:.1f} %**; "
        f"diverged: **{100 * summary['diverged_fraction']:.1f} %**.",
        "",
        "| metric | p5 | p50 | p95 | max | runs |",
        "|---|---|---|---|---|---|",
    ]
    for name in SUMMARY_METRICS:
        m = summary["metrics"].get(name)
        if m:
            lines.append(f"| {name} | {_g(m['p5'])} | {_g(m['p50'])} | {_g(m['p95'])} | {_g(m['max'])} | {m['n']} |")
    if figure:
        lines += ["", f"![{summary['sweep']}]({figure})"]
    if rows is not None:
        lines += ["", *run_table(summary["parameters"], rows)]
    return "\n".join(lines) + "\n"


def status(row: dict[str, Any]) -> str:
    """``diverged``, ``unstable`` (by the eigen-analysis), ``unsettled`` or ``settled``."""
    if row.get("diverged"):
        return "diverged"
    if row.get("stable") is False:
        return "unstable"
    return "settled" if row.get("settled") else "unsettled"


def run_table(names: list[str], rows: list[dict[str, Any]]) -> list[str]:
    """Markdown lines: one row per run (at most MAX_TABLE_ROWS) with its status, its loop's
    stability in the one vocabulary (``verdict.stability_word`` of its largest growth rate: a
    sweep does not judge) and key metrics."""
    head = ["run", *names, "status", "stability", *TABLE_COLUMNS]
    out = ["## Runs", "", "| " + " | ".join(f"`{h}`" if "." in h else h for h in head) + " |"]
    out.append("|" + "---|" * len(head))
    for r in rows[:MAX_TABLE_ROWS]:
        cells = [str(r["run"]), *(_g(r[n]) if isinstance(r.get(n), float) else str(r.get(n)) for n in names)]
        cells.append(status(r))
        growth = r.get("max_growth_rate_per_s")
        cells.append(stability_word(None, growth if isinstance(growth, float) else None) or "-")
        cells += [_g(r[c]) if isinstance(r.get(c), float) else "" for c in TABLE_COLUMNS]
        out.append("| " + " | ".join(cells) + " |")
    if len(rows) > MAX_TABLE_ROWS:
        out.append(f"\n({len(rows) - MAX_TABLE_ROWS} more runs in results.csv)")
    return out


def _number(value: Any) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else math.nan


def _values(rows: list[dict[str, Any]], name: str) -> np.ndarray:
    """(runs,) float values of a column, NaN where a run has none."""
    return np.array([_number(r.get(name)) for r in rows], dtype=float)


def _axis_scale(ax: Axes, values: np.ndarray, axis: str = "x") -> None:
    """Logarithmic when positive values span more than a decade."""
    v = values[np.isfinite(values)]
    if v.size and v.min() > 0 and v.max() / v.min() > 10:
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log")


def _mark(ax: Axes, xs: np.ndarray, ys: np.ndarray, kinds: list[str], size: float = 60.0) -> None:
    """Markers for the runs that have no settling time, by why."""
    for kind, (marker, label) in MARKS.items():
        pick = np.array([k == kind for k in kinds])
        if pick.any():
            n = int(pick.sum())
            ax.scatter(xs[pick], ys[pick], marker=marker, s=size, color=hex_colour("diverged"), label=f"{label} ({n})")


def _lines(fig: Figure, sweep: Sweep, rows: list[dict[str, Any]]) -> None:
    """A one-parameter grid: the settling time, the peak force and the worst final error of the
    bus and the tips (log scale: where the runs stop settling) over the parameter."""
    name = sweep.names[0]
    x = _values(rows, name)
    kinds = [status(r) for r in rows]
    worst = np.array(
        [
            max((_number(r.get(f"{p}_final_error_m")) for p in ("bus", "tip_left", "tip_right")), default=math.nan)
            for r in rows
        ]
    )
    for ax, metric, label, colour in zip(
        fig.subplots(1, 3, squeeze=False)[0],
        ("settling_time_s", "force_peak_n", "worst_final_error_m"),
        ("settling time, furthest point (s)", "peak input force (N)", "worst final error, bus and tips (m)"),
        ("bus", "x", "tip_right"),
        strict=True,
    ):
        y = worst if metric == "worst_final_error_m" else _values(rows, metric)
        if metric == "worst_final_error_m" and np.isfinite(y).any() and np.nanmin(y) > 0:
            ax.set_yscale("log")
        ax.plot(x, y, marker="o", color=hex_colour(colour), label=metric)
        floor = np.nanmin(y) if np.isfinite(y).any() else 0.0
        _mark(
            ax,
            x[~np.isfinite(y)],
            np.full(int((~np.isfinite(y)).sum()), floor),
            [k for k, v in zip(kinds, y, strict=True) if not np.isfinite(v)],
        )
        _axis_scale(ax, x)
        ax.set_xlabel(name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")


def _heat(ax: Axes, sweep: Sweep, rows: list[dict[str, Any]], norm: Normalize) -> Any:
    """A heat map of the settling time over the first two parameters of rows; marked cells."""
    ny, nx = sweep.names[0], sweep.names[1]
    ys = sorted({r[ny] for r in rows})
    xs = sorted({r[nx] for r in rows})
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        i, j = ys.index(r[ny]), xs.index(r[nx])
        grid[i, j] = r["settling_time_s"] if isinstance(r.get("settling_time_s"), float) else np.nan
        kind = status(r)
        if kind != "settled":
            ax.text(j, i, MARKS[kind][1], ha="center", va="center", fontsize=7, color=hex_colour("diverged"))
        elif len(xs) * len(ys) <= 100:
            ink = "black" if norm(grid[i, j]) > 0.6 else "white"  # readable on viridis' light and dark ends
            ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", fontsize=7, color=ink)
    ax.set_facecolor("#DDDDDD")  # cells without a settling time
    image = ax.imshow(grid, origin="lower", cmap="viridis", norm=norm, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], fontsize=8)
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys], fontsize=8)
    ax.set_xlabel(nx)
    ax.set_ylabel(ny)
    return image


def _maps(fig: Figure, sweep: Sweep, rows: list[dict[str, Any]]) -> None:
    """Two parameters: one heat map; more: one per combination of the others (small multiples)."""
    settle = _values(rows, "settling_time_s")
    finite = settle[np.isfinite(settle)]
    low, high = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    norm = LogNorm(low, high) if low > 0 and high / low > 10 else Normalize(low, high)
    rest = sweep.names[2:]
    groups: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(tuple(r[n] for n in rest), []).append(r)
    keys = list(groups)[:MAX_PANELS]
    cols = min(len(keys), 3)
    axes = fig.subplots(math.ceil(len(keys) / cols), cols, squeeze=False)
    for ax, key in zip(axes.flat, keys, strict=False):
        image = _heat(ax, sweep, groups[key], norm)
        if rest:
            ax.set_title(", ".join(f"{n} = {v:g}" for n, v in zip(rest, key, strict=True)), fontsize=8)
    for ax in list(axes.flat)[len(keys) :]:
        ax.set_visible(False)
    fig.colorbar(image, ax=axes, label="settling time, furthest point (s)")
    if len(groups) > MAX_PANELS:
        fig.text(0.01, 0.01, f"first {MAX_PANELS} of {len(groups)} panels", fontsize=8)


def _montecarlo(fig: Figure, sweep: Sweep, rows: list[dict[str, Any]]) -> None:
    """The histogram of the settling time and its scatter against each dispersed parameter."""
    n = 1 + len(sweep.names)
    cols = min(n, 4)
    axes = fig.subplots(math.ceil(n / cols), cols, squeeze=False).flat
    settle = _values(rows, "settling_time_s")
    ok = np.isfinite(settle)
    ax = axes[0]
    ax.hist(settle[ok], bins=min(40, max(5, int(math.sqrt(max(int(ok.sum()), 1))))), color=hex_colour("bus"))
    ax.set_xlabel("settling time, furthest point (s)")
    ax.set_ylabel("runs")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title(f"{len(rows)} runs, {int(ok.sum())} settled", fontsize=9)
    kinds = [status(r) for r in rows]
    top = float(settle[ok].max()) if ok.any() else 1.0
    for k, (ax, name) in enumerate(zip(axes[1:], sweep.names, strict=False)):
        x = _values(rows, name)
        ax.scatter(x[ok], settle[ok], s=6, color=hex_colour("bus"))
        both = ok & np.isfinite(x)
        r = float(np.corrcoef(x[both], settle[both])[0, 1]) if both.sum() > 2 and np.ptp(x[both]) > 0 else math.nan
        missing = [kind for kind, good in zip(kinds, ok, strict=True) if not good]
        _mark(ax, x[~ok], np.full(int((~ok).sum()), 1.02 * top), missing, size=14.0)  # above the settled ones
        ax.set_title(f"{name.split('.', 1)[-1]}: r = {r:+.2f}", fontsize=8)
        ax.set_xlabel(name, fontsize=7)
        ax.set_ylabel("settling time (s)")
        if k == 0 and (~ok).any():
            ax.legend(fontsize=7, loc="best")
    for ax in list(axes)[n:]:
        ax.set_visible(False)


def sweep_figure(sweep: Sweep, rows: list[dict[str, Any]]) -> Figure:
    """The figure of the module docstring for a grid or a Monte Carlo."""
    if sweep.mode == "grid" and len(sweep.names) == 1:
        shape = (1, 2)
    elif sweep.mode == "grid":
        k = min(MAX_PANELS, math.prod(len({r[n] for r in rows}) for n in sweep.names[2:]) or 1)
        shape = (math.ceil(k / 3), min(k, 3) + 0.4)
    else:
        n = 1 + len(sweep.names)
        shape = (math.ceil(n / 4), min(n, 4))
    fig = Figure(figsize=(PANEL_IN * shape[1], 0.85 * PANEL_IN * shape[0] + 0.5), layout="constrained")
    FigureCanvasAgg(fig)
    if sweep.mode == "grid" and len(sweep.names) == 1:
        _lines(fig, sweep, rows)
    elif sweep.mode == "grid":
        _maps(fig, sweep, rows)
    else:
        _montecarlo(fig, sweep, rows)
    fig.suptitle(sweep.title, fontsize=10)
    return fig


def write_figure(path: str | Path, sweep: Sweep, rows: list[dict[str, Any]]) -> Path:
    """The sweep's figure as a PNG, written atomically."""
    fig = sweep_figure(sweep, rows)
    return atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=FIGURE_DPI, format="png"))


def write_report(out: str | Path, sweep: Sweep, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """summary.md, summary.json and settling.png in out; returns the summary."""
    from wbc_mujoco.io import write_json

    out = Path(out)
    summary = summarize_sweep(sweep, rows)
    figure = write_figure(out / "settling.png", sweep, rows)
    table = rows if sweep.mode == "grid" else None
    atomic_write_text(out / "summary.md", summary_markdown(summary, figure.name, table))
    write_json(out / "summary.json", summary)
    return summary
