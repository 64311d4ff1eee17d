"""The overlay figure of a comparison: the furthest point's displacement and the commanded
force of every controller on one manoeuvre, drawn over each other (PNG, atomically).

the traces and panels are the kind's (``PlantKind.compare_trace``, ``compare_panels``):

* a planar spacecraft: x and y displacement of its furthest tip (the one whose rest
  position is farthest from the bus), the attitude, f_cx, f_cy and the torque M_c;
* a six-DOF spacecraft: x, y, z of its furthest tip, the attitude angle, the six commands;
* a chain: the last mass's displacement and the actuator force.

``figure_data`` (numpy only) keeps what the figure needs of a run, decimated, so that a
worker process can send it back cheaply; matplotlib is imported only to draw.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Final

import numpy as np

from wbc_mujoco.io import atomic_write
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["figure_data", "overlay_figure", "write_overlay"]

DPI: Final = 100
WIDTH_IN: Final = 12.0
PANEL_HEIGHT_IN: Final = 2.8
REFERENCE_STYLE: Final = {"color": "black", "linestyle": "--", "linewidth": 1.0}
MIN_WINDOW_S: Final = 5.0


def figure_data(traj: Trajectory, points: int) -> dict[str, Any]:
    """The furthest point's displacement (N, d), where the reference would put it (N, d: its
    rigid target along r(t)), the attitude and the commands, every ``ceil(N / points)``-th sample."""
    s = max(1, math.ceil(len(traj.time_s) / points))
    t = traj.time_s[::s]
    out: dict[str, Any] = {"kind": traj.meta["kind"], "time_s": t, "diverged_at_s": traj.diverged_at_s}
    out["command_time_s"] = traj.time_s[: len(traj.command)][::s]
    out["command"] = traj.command[::s]
    return out | plant_kind(traj.meta["kind"]).compare_trace(traj, s)


def _window_s(results: dict[str, dict[str, Any]], end_s: float) -> float:
    """Up to 1.5 x the latest settling time (at least twice the reference, MIN_WINDOW_S)."""
    settled = [r["metrics"]["settling_time_s"] for r in results.values() if r["metrics"]["settling_time_s"]]
    moving = 0.0
    for r in results.values():
        ref = r["figure"]["reference"]
        changing = np.flatnonzero(np.any(ref != ref[-1], axis=1))
        if changing.size:
            moving = max(moving, float(r["figure"]["time_s"][changing[-1]]))
    return min(end_s, max(MIN_WINDOW_S, 2 * moving, 1.5 * max(settled, default=0.0)))


def _series(d: dict[str, Any], what: str) -> tuple[np.ndarray, np.ndarray]:
    if what.startswith("point"):
        return d["time_s"], d["point"][:, int(what[-1])]
    if what.startswith("command"):
        return d["command_time_s"], d["command"][:, int(what[-1])]
    return d["time_s"], 1e3 * d["theta"]


def _limits(what: str, results: dict[str, dict[str, Any]], end_s: float) -> tuple[float, float] | None:
    """The y range of the stable runs (and the reference) up to end_s, with a margin."""
    spans = []
    for r in results.values():
        if r["metrics"]["stable"]:
            t, y = _series(r["figure"], what)
            spans.append(y[t <= end_s])
    if not spans:
        return None
    low, high = min(float(v.min()) for v in spans), max(float(v.max()) for v in spans)
    margin = 0.15 * max(high - low, 1e-12)
    return low - margin, high + margin


def _cut(t: np.ndarray, y: np.ndarray, limits: tuple[float, float] | None) -> tuple[np.ndarray, np.ndarray]:
    """An unstable run up to where it first leaves the stable runs' range (then it only grows)."""
    if limits is None:
        return t, y
    out = np.flatnonzero((y < limits[0]) | (y > limits[1]))
    stop = int(out[0]) + 1 if out.size else len(y)
    return t[:stop], y[:stop]


def overlay_figure(results: dict[str, dict[str, Any]], title: str) -> Any:
    """The figure (a matplotlib Figure) of ``run_nominal`` results, name -> result."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    first = next(iter(results.values()))["figure"]
    (rows, cols), layout = plant_kind(first["kind"]).compare_panels()
    fig = Figure(figsize=(WIDTH_IN, rows * PANEL_HEIGHT_IN), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.array(fig.subplots(rows, cols, squeeze=False))
    cells = zip(axes.flat, layout, strict=False)
    panels: list[tuple[Any, str, str]] = [(ax, what, label) for ax, (what, label) in cells]
    for ax in axes.flat[len(layout) :]:
        ax.set_visible(False)
    end = _window_s(results, float(first["time_s"][-1]))
    for ax, what, label in panels:
        limits = _limits(what, results, end)
        for name, r in results.items():
            t, y = _series(r["figure"], what)
            if r["metrics"]["stable"]:
                ax.plot(t, y, label=name, linewidth=1.1)
            else:
                ax.plot(*_cut(t, y, limits), label=f"{name} (unstable)", linewidth=0.9, linestyle=":")
        if limits is not None:
            ax.set_ylim(*limits)
        if what.startswith("point"):
            ax.plot(first["time_s"], first["reference"][:, int(what[-1])], label="reference", **REFERENCE_STYLE)
        if what == "theta":
            ax.plot(first["time_s"], 1e3 * first["theta_reference"], label="reference", **REFERENCE_STYLE)
        ax.set_ylabel(label)
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.3)
        ax.set_title(f"{first['label']}: {label}" if what.startswith("point") else label, fontsize=10)
    axes.flat[0].legend(fontsize=7, loc="best")
    for ax, _, _ in panels:
        ax.set_xlim(0.0, end)
    fig.suptitle(title, fontsize=11)
    return fig


def write_overlay(results: dict[str, dict[str, Any]], title: str, path: str | Path) -> Path:
    """Draw and write the overlay figure as a PNG, atomically."""
    fig = overlay_figure(results, title)
    return atomic_write(Path(path), lambda tmp: fig.savefig(tmp, format="png", dpi=DPI))
