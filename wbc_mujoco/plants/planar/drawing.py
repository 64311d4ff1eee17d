"""What the sinks draw of a planar spacecraft run, given to them through the kind's hooks:
compare's overlay traces (the furthest tip, the attitude), its panels, the figure and the
Rerun recording and live view (imported only when asked: matplotlib and rerun are heavy)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final

import numpy as np

from wbc_mujoco.plants.planar.targets import tip_positions
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["COMPARE_PANELS", "compare_trace", "figure", "recorder"]

# compare's overlay: a 3 x 2 grid, read row by row
COMPARE_PANELS: Final = (
    (3, 2),
    [
        ("point0", "x displacement (m)"),
        ("point1", "y displacement (m)"),
        ("command0", "f_cx (N)"),
        ("command1", "f_cy (N)"),
        ("theta", "attitude (mrad)"),
        ("command2", "M_c (N m)"),
    ],
)


def compare_trace(traj: Trajectory, s: int) -> dict[str, Any]:
    """x and y displacement of the furthest tip (the one whose rest position is farthest from
    the bus), its own rigid target along r(t), and the attitude, every s-th sample."""
    bus0 = traj.truth["bus_qpos"][0, :2]
    tips = tip_positions(traj)
    name = max(tips, key=lambda n: float(np.linalg.norm(tips[n][0] - bus0)))
    p = tips[name]
    out: dict[str, Any] = {"point": (p - p[0])[::s], "label": name.replace("_", " ")}
    ref = traj.reference[::s]  # the point's own rigid target along the reference
    c, sn = np.cos(ref[:, 2]), np.sin(ref[:, 2])
    rel = p[0] - bus0
    target = np.stack([c * rel[0] - sn * rel[1], sn * rel[0] + c * rel[1]], axis=1) + bus0 + ref[:, :2]
    out["reference"] = target - p[0]
    out["theta"], out["theta_reference"] = traj.truth["bus_qpos"][::s, 2], traj.reference[::s, 2]
    return out


def figure(traj: Trajectory, title: str = "") -> Any:
    from wbc_mujoco.sinks.figures import spacecraft_figure  # matplotlib only when asked

    return spacecraft_figure(traj, title)


def recorder() -> Callable[..., Any]:
    from wbc_mujoco.plants.planar.recording import write_recording  # rerun only when asked

    return write_recording
