"""PNG figure of a six-DOF spacecraft run (drawing layout ``spatial``), in the spirit of the
paper's Figs. 9-12: the x, y and z displacement of the bus and both tips with the reference,
the attitude as a rotation vector with its reference and the error angle, the tips'
deflection from the rigid motion, the paths in 3-D, the input forces and torques, and the
thrust by force direction and the wheels where the run has them.

Displacements are from each point's own starting position, as in the paper's plots; the
deflection is the tip's offset from where the rigid spacecraft (the bus pose) would carry
its starting position, in bus axes (its z component is ``recording.tip_deflection``). A
panel whose whole range is round-off (below ``figures.RESOLUTION``) is drawn on that span
and says so; the 3-D paths are drawn to one scale on all three axes.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from wbc_mujoco.controllers.so3 import attitude_error_world, quat_conj, quat_exp, quat_rotate
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import (
    LABELS,
    LEGEND_BESIDE_IN,
    POINT_STYLE,
    REFERENCE_STYLE,
    RESOLUTION,
    TWIN_AXIS_IN,
    _finish,
    _mark_divergence,
    _stride,
    _window_s,
    deflection_panel,
    draw_hardware,
    grid_figure,
    hardware_rows,
    hold_resolution,
    suptitle,
)
from wbc_mujoco.sinks.palette import hex_colour
from wbc_mujoco.sinks.window import unit_for

__all__ = ["spatial_deflection", "spatial_figure"]


def _points(traj: Trajectory) -> dict[str, np.ndarray]:
    return {"bus": traj.truth["bus_qpos"][:, :3], **{tip: traj.truth[tip] for tip in traj.meta["tips"]}}


def spatial_deflection(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N+1, 3) deflection of each tip in bus axes: its position less where the rigid
    spacecraft, moved as the bus moved, would carry its starting position."""
    bus = traj.truth["bus_qpos"]
    q = bus[:, 3:7]
    out = {}
    for tip in traj.meta["tips"]:
        rigid = bus[:, :3] + quat_rotate(q, traj.truth[tip][0] - bus[0, :3])
        out[tip] = quat_rotate(quat_conj(q), traj.truth[tip] - rigid)
    return out


def _label(name: str) -> str:
    return LABELS.get(name, name.replace("_", " "))


def spatial_figure(traj: Trajectory, title: str = "") -> Figure:
    """Eight panels: x, y, z, attitude, deflection, the paths in 3-D, forces, torques (and
    the thrust and wheel panels when the run has them)."""
    rows = [["x", "y"], ["z", "attitude"], ["deflection", "paths"], ["forces", "torques"]]
    beside = {"paths": LEGEND_BESIDE_IN - 0.4, "wheel": TWIN_AXIS_IN}
    fig, axes = grid_figure([*rows, *hardware_rows(traj, [])], spatial=frozenset({"paths"}), beside=beside)
    s = _stride(len(traj.time_s))
    t = traj.time_s[::s]
    tc = traj.time_s[: len(traj.command)][::s]
    points = _points(traj)
    timed = []
    for i, axis in enumerate("xyz"):
        ax = axes[axis]
        for name, p in points.items():
            ax.plot(t, (p[:, i] - p[0, i])[::s], label=_label(name), **POINT_STYLE.get(name, {"linewidth": 1.2}))
        ax.plot(t, traj.reference[::s, i], label=f"reference {axis}", **REFERENCE_STYLE)
        _mark_divergence(ax, traj)
        _finish(ax, f"{axis} displacement (m)", f"{axis} displacement: bus and tips")
        hold_resolution(ax, 1.0, "m")
        timed.append(ax)
    ax = axes["attitude"]
    q = traj.truth["bus_qpos"][:, 3:7]
    error = np.linalg.norm(attitude_error_world(quat_exp(traj.reference[:, 3:]), q), axis=1)
    peak = float(max(np.abs(traj.position[:, 3:6]).max(), np.abs(traj.reference[:, 3:6]).max(), error.max()))
    factor, unit = unit_for(max(peak, RESOLUTION["rad"]), "rad")
    for i, axis in enumerate(("rx", "ry", "rz")):  # components that coincide (a slew about (1, 2, 2)): widest first
        style = {"color": hex_colour("xyz"[i]), "linewidth": (2.6, 1.8, 1.1)[i], "zorder": 2 + i}
        ax.plot(t, factor * traj.position[::s, 3 + i], label=f"bus {axis}", **style)
        ax.plot(t, factor * traj.reference[::s, 3 + i], **{**REFERENCE_STYLE, "label": f"reference {axis}"})
    ax.plot(t, factor * error[::s], label="error angle", linewidth=1.0, color=hex_colour("diverged"), linestyle=":")
    _mark_divergence(ax, traj)
    _finish(ax, f"attitude ({unit})", "attitude: rotation vector (world axes) and error angle")
    ax.legend(fontsize=8, loc="best", framealpha=0.85, ncol=2)
    hold_resolution(ax, factor, "rad")
    timed.append(ax)
    deflection_panel(axes["deflection"], t, spatial_deflection(traj), s)
    timed.append(axes["deflection"])
    ax3 = axes["paths"]
    for name, p in points.items():
        style = POINT_STYLE.get(name, {})
        ax3.plot(p[::s, 0], p[::s, 1], p[::s, 2], label=_label(name), color=style.get("color"), linewidth=1.4)
    ax3.set_aspect("equal", adjustable="datalim")  # one scale: a path flat to round-off is drawn flat
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title("paths in 3-D (one scale on all axes)", fontsize=10)
    ax3.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.0)
    inputs = (("forces", slice(0, 3), "f_c", "force", "N"), ("torques", slice(3, 6), "M_c", "torque", "N m"))
    for name, part, label, quantity, unit in inputs:
        ax = axes[name]
        for i, axis in enumerate("xyz"):
            ax.plot(tc, traj.command[::s, part][:, i], label=f"{label}{axis}", linewidth=1.2, color=hex_colour(axis))
        _finish(ax, f"input {quantity} ({unit})", f"input {label} on the bus (world axes)")
        hold_resolution(ax, 1.0, unit)
        timed.append(ax)
    timed += draw_hardware(axes, traj, s)
    end = _window_s(traj, list(points.values()))
    for ax in timed:
        ax.set_xlim(0.0, end)
    suptitle(fig, title)
    return fig
