"""PNG figure of a six-DOF spacecraft run (drawing layout ``spatial``), in the spirit of the
paper's Figs. 9-12: the x, y and z displacement of the bus and both tips with the reference,
the attitude as a rotation vector with its reference and the error angle, the tips'
deflection out of the panel plane, the paths in 3-D, and the input forces and torques.

Displacements are from each point's own starting position, as in the paper's plots; the
deflection is the tip's offset from where the rigid spacecraft (the bus pose) would carry
its rest position, along the bus's z axis (``recording3d.tip_deflection``).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from wbc_mujoco.controllers.so3 import attitude_error_world, quat_exp
from wbc_mujoco.plants.spacecraft6.recording import tip_deflection
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import REFERENCE_STYLE, _finish, _mark_divergence, _new_figure, _stride, _window_s

__all__ = ["spatial_figure"]


def _points(traj: Trajectory) -> dict[str, np.ndarray]:
    return {"bus": traj.truth["bus_qpos"][:, :3], **{tip: traj.truth[tip] for tip in traj.meta["tips"]}}


def spatial_figure(traj: Trajectory, title: str = "") -> Figure:
    """Eight panels: x, y, z, attitude, deflection, the paths in 3-D, forces, torques."""
    fig, axes = _new_figure(4, 2)
    s = _stride(len(traj.time_s))
    t = traj.time_s[::s]
    tc = traj.time_s[: len(traj.command)][::s]
    points = _points(traj)
    timed = []
    for i, axis in enumerate("xyz"):
        ax = axes[i // 2, i % 2]
        for name, p in points.items():
            ax.plot(t, (p[:, i] - p[0, i])[::s], label=name.replace("_", " "), linewidth=1.2)
        ax.plot(t, traj.reference[::s, i], label=f"reference {axis}", **REFERENCE_STYLE)
        _mark_divergence(ax, traj)
        _finish(ax, f"{axis} displacement (m)", f"{axis} displacement: bus and tips")
        timed.append(ax)
    ax = axes[1, 1]
    q = traj.truth["bus_qpos"][:, 3:7]
    for i, axis in enumerate(("rx", "ry", "rz")):
        ax.plot(t, 1e3 * traj.position[::s, 3 + i], label=f"bus {axis}", linewidth=1.2)
        ax.plot(t, 1e3 * traj.reference[::s, 3 + i], **{**REFERENCE_STYLE, "label": f"reference {axis}"})
    error = np.linalg.norm(attitude_error_world(quat_exp(traj.reference[:, 3:]), q), axis=1)
    ax.plot(t, 1e3 * error[::s], label="error angle", linewidth=1.0, color="tab:red")
    _mark_divergence(ax, traj)
    _finish(ax, "attitude (mrad)", "attitude: rotation vector (world axes) and error angle")
    timed.append(ax)
    ax = axes[2, 0]
    for tip in traj.meta["tips"]:
        ax.plot(t, 1e3 * tip_deflection(traj, tip)[::s], label=tip.replace("_", " "), linewidth=1.2)
    _finish(ax, "deflection (mm)", "tip deflection out of the panel plane")
    timed.append(ax)
    axes[2, 1].remove()
    ax3 = fig.add_subplot(4, 2, 6, projection="3d")
    for name, p in points.items():
        ax3.plot(p[::s, 0], p[::s, 1], p[::s, 2], label=name.replace("_", " "), linewidth=1.2)
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title("paths in 3-D", fontsize=10)
    ax3.legend(fontsize=8, loc="best")
    for row, (part, label, unit) in enumerate(((slice(0, 3), "f_c", "N"), (slice(3, 6), "M_c", "N m"))):
        ax = axes[3, row]
        for i, axis in enumerate("xyz"):
            ax.plot(tc, traj.command[::s, part][:, i], label=f"{label}{axis}", linewidth=1.2)
        _finish(ax, f"input {'force' if row == 0 else 'torque'} ({unit})", f"input {label} on the bus (world axes)")
        timed.append(ax)
    end = _window_s(traj, list(points.values()))
    for ax in timed:
        ax.set_xlim(0.0, end)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig
