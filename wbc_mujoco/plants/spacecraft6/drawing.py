"""What the sinks draw of a six-DOF spacecraft run, given to them through the kind's hooks:
the tips' paths, compare's overlay traces (the furthest tip in x, y, z, the attitude angle,
the six commands), its panels, the figure and the Rerun recording (imported only when
asked: matplotlib and rerun are heavy)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final

import numpy as np

from wbc_mujoco.controllers.so3 import quat_log
from wbc_mujoco.plants.spacecraft6.targets import rigid_target
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["COMPARE_PANELS", "compare_trace", "figure", "recorder", "tip_positions"]

# compare's overlay: a 3 x 4 grid read row by row (the last two cells of rows 2 and 3 empty)
COMPARE_PANELS: Final = (
    (3, 4),
    [
        ("point0", "x displacement (m)"),
        ("point1", "y displacement (m)"),
        ("point2", "z displacement (m)"),
        ("theta", "attitude angle (mrad)"),
        ("command0", "f_cx (N)"),
        ("command1", "f_cy (N)"),
        ("command2", "f_cz (N)"),
        ("command3", "M_cx (N m)"),
        ("command4", "M_cy (N m)"),
        ("command5", "M_cz (N m)"),
    ],
)


def tip_positions(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N, 3) path of each panel's tip (the mean of its outer column's nodes)."""
    return {name: traj.truth[name] for name in traj.meta["tips"]}


def compare_trace(traj: Trajectory, s: int) -> dict[str, Any]:
    """The furthest tip's displacement (x, y, z), its own rigid target along r(t), and the
    bus's rotation angle |log q| against the reference's |r|, every s-th sample."""
    bus = traj.truth["bus_qpos"]
    bus0 = bus[0, :3]
    tips = tip_positions(traj)
    name = max(tips, key=lambda n: float(np.linalg.norm(tips[n][0] - bus0)))
    p = tips[name]
    ref = traj.reference[::s]
    target = np.array([rigid_target(p[0], bus0, r) for r in ref]).reshape(-1, 3)
    angle = np.linalg.norm(quat_log(bus[::s, 3:7]), axis=-1)
    return {
        "point": (p - p[0])[::s],
        "label": name.replace("_", " "),
        "reference": target - p[0],
        "theta": angle,
        "theta_reference": np.linalg.norm(ref[:, 3:6], axis=1),
    }


def figure(traj: Trajectory, title: str = "") -> Any:
    from wbc_mujoco.plants.spacecraft6.figure import spatial_figure  # matplotlib only when asked

    return spatial_figure(traj, title)


def recorder() -> Callable[..., Any]:
    from wbc_mujoco.plants.spacecraft6.recording import write_recording3d  # rerun only when asked

    return write_recording3d
