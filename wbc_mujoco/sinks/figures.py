"""PNG figures of runs, in the spirit of the paper's: a sink that consumes Trajectories.

* a spacecraft run (Figs. 9-15): x and y displacement of the bus and both tips with the
  reference, the attitude with its reference, the path in the plane (Fig. 13), the input
  forces (Fig. 10) and torque (Fig. 12), the tips' deflection from the rigid motion (the
  residual vibration, bus axes); with thrusters or a wheel, the thrust by force direction
  and the wheel's speed and momentum (``hardware_drawing.py``);
* a chain run (Figs. 1, 7): displacement of the actuator and every mass with the
  reference, the actuator force and the interface force f0;
* a family of chain runs that differ in one parameter (Figs. 3, 5, 6): ``family_figures.py``.

Displacements are from each point's own starting position, as in the paper's plots.
No round-off is drawn as signal: a panel of metres, radians, newtons or newton metres whose
whole range is below RESOLUTION (1e-9 of each) is drawn on that span and says so.
Matplotlib's object API draws on the Agg canvas (no pyplot, no global state, no display);
every file is written atomically.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Final

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.io import atomic_write
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.hardware_drawing import has_hardware, thrust_panel, wheel_panel
from wbc_mujoco.sinks.palette import LABELS, hex_colour
from wbc_mujoco.sinks.window import manoeuvre_window, unit_for

if TYPE_CHECKING:
    from wbc_mujoco.plants.base import PlantKind

__all__ = [
    "RESOLUTION",
    "chain_figure",
    "deflection_panel",
    "draw_hardware",
    "figure_size_px",
    "grid_figure",
    "suptitle",
    "hardware_rows",
    "hold_resolution",
    "planar_deflection",
    "spacecraft_figure",
    "write_run_figure",
]

DPI: Final = 100
WIDTH_IN: Final = 12.0
PANEL_HEIGHT_IN: Final = 3.0
# grid_figure's margins (inches): left of each axes its tick labels and y label, right a gap,
# above its title, below its tick labels and time label, and above the first row the title
GRID_IN: Final = {"left": 1.0, "right": 0.2, "title": 0.3, "below": 0.55, "suptitle": 0.3}
LEGEND_BESIDE_IN: Final = 1.4  # a legend beside its panel (the path's)
TWIN_AXIS_IN: Final = 0.75  # a twin y axis' tick labels and label (the wheel's momentum)
MAX_POINTS: Final = 4000  # per line; the runs have up to 120 001 samples
DIVERGED_CLIP: Final = 3.0  # diverging lines are cut off at this multiple of the reference step
WINDOW_BAND: Final = 0.005
WINDOW_MARGIN: Final = 1.5
REFERENCE_STYLE: Final = {"color": hex_colour("reference"), "linestyle": "--", "linewidth": 1.6, "zorder": 1}
# One palette with the recording (sinks/palette.py). Lines that often coincide (the bus and
# its tips in a translation) are drawn widest first, so that each still shows: a wide bus,
# a narrower left tip, a thin dashed right tip on top.
POINT_STYLE: Final = {
    "bus": {"color": hex_colour("bus"), "linewidth": 3.0, "zorder": 2},
    "tip_left": {"color": hex_colour("tip_left"), "linewidth": 1.8, "zorder": 3},
    "tip_right": {"color": hex_colour("tip_right"), "linewidth": 1.1, "linestyle": (0, (4, 2)), "zorder": 4},
}
# A quantity whose whole range is below this is round-off, not signal (a force or torque:
# the controllers' response to round-off in the state, ~1e-12 N m in a pure translation).
RESOLUTION: Final = {"m": 1e-9, "rad": 1e-9, "N": 1e-9, "N m": 1e-9}
BUS_AXES: Final = ("x_b", "y_b", "z_b")
COMPONENT_STYLE: Final = ("-", (0, (4, 2)), ":")  # a vector's x, y, z component, one colour per point


def figure_size_px(rows: int) -> tuple[int, int]:
    """(width, height) in pixels of a figure with that many panel rows."""
    return round(WIDTH_IN * DPI), round(rows * PANEL_HEIGHT_IN * DPI)


def _new_figure(rows: int, cols: int) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(WIDTH_IN, rows * PANEL_HEIGHT_IN), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.array(fig.subplots(rows, cols, squeeze=False))
    return fig, axes


def grid_figure(
    rows: list[list[str]], spatial: frozenset[str] = frozenset(), beside: dict[str, float] | None = None
) -> tuple[Figure, dict[str, Axes]]:
    """A figure of named panels, row by row in two columns; a row of one panel spans both.

    The axes are placed on fixed margins (GRID_IN), not by constrained layout: our panels'
    decorations are alike (a title above, the time axis below, tick labels of at most eight
    characters), and the layout engine's passes over every tick label took a third of the
    figure's time. ``beside`` gives a panel more room on its right (inches) for a legend
    beside it or a twin axis. The axes are made in reading order (``fig.axes`` lists them
    so); ``spatial`` names the panels with a 3-D projection.
    """
    beside = beside or {}
    height = len(rows) * PANEL_HEIGHT_IN
    fig = Figure(figsize=(WIDTH_IN, height), dpi=DPI)
    FigureCanvasAgg(fig)
    row_in = (height - GRID_IN["suptitle"]) / len(rows)
    axes: dict[str, Axes] = {}
    for r, row in enumerate(rows):
        top = height - GRID_IN["suptitle"] - r * row_in - GRID_IN["title"]
        bottom = height - GRID_IN["suptitle"] - (r + 1) * row_in + GRID_IN["below"]
        width = WIDTH_IN / len(row)
        for c, name in enumerate(row):
            left = c * width + GRID_IN["left"]
            right = (c + 1) * width - GRID_IN["right"] - beside.get(name, 0.0)
            rect = (left / WIDTH_IN, bottom / height, (right - left) / WIDTH_IN, (top - bottom) / height)
            axes[name] = fig.add_axes(rect, projection="3d" if name in spatial else None)
    return fig, axes


def suptitle(fig: Figure, title: str) -> None:
    """The figure's title, in the room grid_figure leaves above the first row."""
    if title:
        fig.suptitle(title, fontsize=11, y=1.0 - 0.06 / fig.get_figheight(), va="top")


def _resolution_text(value: float, unit: str) -> str:
    mantissa, exponent = f"{value:.0e}".split("e")
    return f"{mantissa}e{int(exponent)} {unit}"


def hold_resolution(ax: Axes, factor: float, unit: str) -> bool:
    """Keep round-off from filling a panel: when every line drawn on ax (in data units, the
    quantity in ``unit`` times ``factor``) spans less than RESOLUTION[unit], draw it on that
    span, centred on the lines, and say so on the panel. Whether it did."""
    floor = RESOLUTION[unit] * factor
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines() if line.get_transform() is ax.transData]
    y = np.concatenate(ys) if ys else np.empty(0)
    y = y[np.isfinite(y)]
    if not y.size or float(y.max() - y.min()) >= floor:
        return False
    mid = 0.5 * float(y.max() + y.min())
    ax.set_ylim(mid - 0.5 * floor, mid + 0.5 * floor)
    ax.text(
        0.5,
        0.8,
        f"all below the {_resolution_text(RESOLUTION[unit], unit)} resolution: round-off, drawn on that span",
        transform=ax.transAxes,
        ha="center",
        fontsize=9,
        color=hex_colour("reference"),
    )
    return True


def deflection_panel(ax: Axes, t: np.ndarray, deflection: dict[str, np.ndarray], stride: int) -> None:
    """Each tip's deflection from where the rigid spacecraft (the bus pose) carries its rest
    position, in bus axes: one colour per tip, one line style per axis, in m, mm or um by
    magnitude, floored at the resolution."""
    peak = max((float(np.abs(d).max()) for d in deflection.values() if d.size), default=0.0)
    factor, unit = unit_for(max(peak, RESOLUTION["m"]), "m")
    for name, d in deflection.items():
        style = POINT_STYLE.get(name, {})  # its colour, and coinciding tips widest first
        for i in range(d.shape[1]):
            ax.plot(
                t,
                factor * d[::stride, i],
                label=f"{LABELS.get(name, name)}, {BUS_AXES[i]}",
                color=style.get("color"),
                linewidth=min(2.0, style.get("linewidth", 1.2)),
                zorder=style.get("zorder", 2),
                linestyle=COMPONENT_STYLE[i],
            )
    _finish(ax, f"deflection ({unit})", "tip deflection from the rigid motion (bus axes)")
    if len(ax.get_lines()) > 3:
        ax.legend(fontsize=8, loc="best", framealpha=0.85, ncol=2)
    hold_resolution(ax, factor, "m")


def _save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise ParameterError("path", str(path), "must be a .png file")
    return atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=DPI))


def _active_end_s(t: np.ndarray, paths: list[np.ndarray], floor_s: float = 0.0) -> float:
    """End of the time axis: the motion with some margin, not the long quiet tail.

    The last time any path is further than WINDOW_BAND of its travel from its final value,
    times WINDOW_MARGIN, and at least floor_s.
    """
    last = floor_s
    for p in paths:
        p = p.reshape(len(t), -1)
        travel = float(np.linalg.norm(p - p[0], axis=1).max())
        away = np.flatnonzero(np.linalg.norm(p - p[-1], axis=1) > WINDOW_BAND * travel)
        if away.size:
            last = max(last, WINDOW_MARGIN * float(t[away[-1]]))
    return float(min(t[-1], max(last, t[1] if len(t) > 1 else 1.0)))


def _window_s(traj: Trajectory, paths: list[np.ndarray]) -> float:
    """The active window of a run (at least twice the reference's motion); a diverged run whole."""
    t = traj.time_s
    if traj.diverged_at_s is not None:
        return max(float(t[-1]), traj.diverged_at_s)  # up to the mark where it diverged
    if len(t) < 2:
        return float(t[-1])
    ref = traj.reference
    moving = np.flatnonzero(np.any(ref != ref[-1], axis=1))
    return _active_end_s(t, paths, 2.0 * float(t[moving[-1] + 1]) if moving.size else 0.0)


def _stride(n: int) -> int:
    return max(1, math.ceil(n / MAX_POINTS))


def _finish(ax: Axes, ylabel: str, title: str | None = None, xlabel: str = "time (s)", loc: str = "best") -> None:
    """Labels, grid and a legend where it covers the fewest data points (matplotlib's "best")."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc=loc, framealpha=0.85)


def _cut_time(axes: list[Axes], end_s: float, run_end_s: float) -> None:
    """Limit the time axes to 0..end_s, and say so on them when the run goes on past it."""
    for ax in axes:
        ax.set_xlim(0.0, end_s)
        if end_s < run_end_s * (1 - 1e-9):
            ax.set_xlabel(f"time (s), cut at {end_s:.3g} s of {run_end_s:.3g} s")


def _mark_divergence(ax: Axes, traj: Trajectory) -> None:
    if traj.diverged_at_s is not None:
        ax.axvline(traj.diverged_at_s, color="red", linewidth=0.8, linestyle=":", label="diverged")


def scenario_kind(traj: Trajectory) -> PlantKind:
    """The kind a trajectory was flown on (its ``meta["kind"]``)."""
    return plant_kind(traj.meta["kind"])


def planar_deflection(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N+1, 2) deflection of each tip in bus axes: its position less where the rigid
    spacecraft, moved as the bus moved, would carry its starting position."""
    bus = traj.truth["bus_qpos"]
    c, s = np.cos(bus[:, 2]), np.sin(bus[:, 2])
    out = {}
    for name, p in scenario_kind(traj).tip_positions(traj).items():
        rel = p[0] - bus[0, :2]
        rigid = bus[:, :2] + np.stack([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]], axis=1)
        d = p - rigid
        out[name] = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)  # R(theta)^T d
    return out


def hardware_rows(traj: Trajectory, first: list[str]) -> list[list[str]]:
    """The last rows of a spacecraft figure: the panels of ``first``, then the thrust and wheel
    panels the run has, two to a row (a lone panel spans the row)."""
    thrusters, wheel = has_hardware(traj)
    cells = [*first, *(["thrust"] if thrusters else []), *(["wheel"] if wheel else [])]
    if len(cells) == 3:
        return [cells[:1], cells[1:]]
    return [cells] if cells else []


def draw_hardware(axes: dict[str, Axes], traj: Trajectory, stride: int) -> list[Axes]:
    """The thrust and wheel panels, where the figure has them; the axes drawn."""
    drawn = []
    for name, panel in (("thrust", thrust_panel), ("wheel", wheel_panel)):
        if name in axes:
            panel(axes[name], traj, stride)
            drawn.append(axes[name])
    return drawn


def spacecraft_figure(traj: Trajectory, title: str = "") -> Figure:
    """Seven panels: x, y, theta, the planar path, the forces, the torque and the tips'
    deflection (and the thrust and wheel panels when the run has them)."""
    rows = [["x", "y"], ["attitude", "path"], ["forces", "torque"], *hardware_rows(traj, ["deflection"])]
    fig, axes = grid_figure(rows, beside={"path": LEGEND_BESIDE_IN, "wheel": TWIN_AXIS_IN})
    s = _stride(len(traj.time_s))
    t = traj.time_s[::s]
    tc = traj.time_s[: len(traj.command)][::s]
    bus = traj.truth["bus_qpos"]
    points = {"bus": bus[:, :2], **scenario_kind(traj).tip_positions(traj)}
    for i, axis in enumerate(("x", "y")):
        ax = axes[axis]
        for name, p in points.items():
            ax.plot(t, (p[:, i] - p[0, i])[::s], label=LABELS[name], **POINT_STYLE[name])
        ax.plot(t, traj.reference[::s, i], label=f"reference {axis}", **REFERENCE_STYLE)
        _mark_divergence(ax, traj)
        _finish(ax, f"{axis} displacement (m)", f"{axis} displacement: bus and tips")
        hold_resolution(ax, 1.0, "m")
    ax = axes["attitude"]
    peak = float(max(np.abs(bus[:, 2]).max(), np.abs(traj.reference[:, 2]).max()))
    factor, unit = unit_for(max(peak, RESOLUTION["rad"]), "rad")  # a 1 rad slew in rad, a 2 mrad wobble in mrad
    ax.plot(t, factor * bus[::s, 2], label="bus theta", **POINT_STYLE["bus"])
    ax.plot(t, factor * traj.reference[::s, 2], label="reference theta", **REFERENCE_STYLE)
    _mark_divergence(ax, traj)
    _finish(ax, f"attitude ({unit})", "attitude")
    hold_resolution(ax, factor, "rad")
    ax = axes["path"]
    for name, p in points.items():
        ax.plot(p[::s, 0], p[::s, 1], label=LABELS[name], **POINT_STYLE[name])
    r0 = bus[0, :2]
    ax.plot(r0[0] + traj.reference[::s, 0], r0[1] + traj.reference[::s, 1], label="reference path", **REFERENCE_STYLE)
    ax.set_aspect("equal", adjustable="datalim")
    _finish(ax, "y (m)", "path in the plane", xlabel="x (m)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)  # beside: no path under it
    ax = axes["forces"]
    ax.plot(tc, traj.command[::s, 0], label="f_cx", linewidth=1.2, color=hex_colour("x"))
    ax.plot(tc, traj.command[::s, 1], label="f_cy", linewidth=1.2, color=hex_colour("y"))
    _finish(ax, "input force (N)", "input forces on the bus")
    hold_resolution(ax, 1.0, "N")
    ax = axes["torque"]
    ax.plot(tc, traj.command[::s, 2], label="M_c", linewidth=1.2, color=hex_colour("theta"))
    _finish(ax, "input torque (N m)", "input torque on the bus")
    hold_resolution(ax, 1.0, "N m")
    deflection_panel(axes["deflection"], t, planar_deflection(traj), s)
    window = manoeuvre_window(traj)
    timed = [axes[n] for n in ("x", "y", "attitude", "forces", "torque", "deflection")]
    timed += draw_hardware(axes, traj, s)
    _cut_time(timed, window.end_s, window.run_end_s)
    suptitle(fig, title)
    return fig


def _chain_points(traj: Trajectory) -> dict[str, np.ndarray]:
    out = {"actuator": traj.truth["actuator_x"]}
    for i in range(traj.truth["mass_x"].shape[1]):
        out[f"m{i + 1}"] = traj.truth["mass_x"][:, i]
    return out


def _clip_limits(ax: Axes, step: float) -> None:
    if step > 0:
        low, high = ax.get_ylim()
        ax.set_ylim(max(low, -DIVERGED_CLIP * step), min(high, DIVERGED_CLIP * step))


def chain_figure(traj: Trajectory, title: str = "") -> Figure:
    """Two panels: displacements of the actuator and the masses with the reference; forces."""
    fig, axes = _new_figure(2, 1)
    s = _stride(len(traj.time_s))
    t = traj.time_s[::s]
    ax = axes[0, 0]
    for name, p in _chain_points(traj).items():
        ax.plot(t, (p - p[0])[::s], label="x0 (actuator)" if name == "actuator" else name, linewidth=1.2)
    ax.plot(t, traj.reference[::s, 0], label="reference r", **REFERENCE_STYLE)
    _mark_divergence(ax, traj)
    _clip_limits(ax, float(np.abs(traj.reference[:, 0]).max()))
    _finish(ax, "displacement (m)", "displacements")
    ax = axes[1, 0]
    if not traj.meta.get("ideal_actuator"):
        ax.plot(traj.time_s[: len(traj.command)][::s], traj.command[::s, 0], label="f_c (actuator force)")
    ax.plot(t, traj.interface[::s, 0], label="f_0 (interface force)")
    _mark_divergence(ax, traj)
    _finish(ax, "force (N)", "forces")
    _cut_time(list(axes[:, 0]), _window_s(traj, list(_chain_points(traj).values())), float(traj.time_s[-1]))
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def write_run_figure(scenario: Scenario, traj: Trajectory, path: str | Path) -> Path:
    """The figure of one run (spacecraft or chain), written atomically as a PNG."""
    title = f"{scenario.id}: {scenario.title}"
    return _save(scenario.plant_kind.figure(traj, title), path)
