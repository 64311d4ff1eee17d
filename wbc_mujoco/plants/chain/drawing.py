"""What the sinks draw of a chain run, given to them through the kind's hooks: compare's
overlay trace (the last mass), its panels and the figure (matplotlib only when asked)."""

from __future__ import annotations

from typing import Any, Final

import numpy as np

from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["COMPARE_PANELS", "compare_trace", "figure", "recorder", "tip_positions"]

COMPARE_PANELS: Final = ((2, 1), [("point0", "displacement (m)"), ("command0", "actuator force (N)")])


def tip_positions(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N, 1) path of the chain's furthest point, its last mass."""
    return {"last_mass": traj.truth["mass_x"][:, -1:]}


def compare_trace(traj: Trajectory, s: int) -> dict[str, Any]:
    """The last mass's displacement and the reference, every s-th sample."""
    x = traj.truth["mass_x"][:, -1]
    return {"point": (x - x[0])[::s, None], "label": "last mass", "reference": traj.reference[::s, :1]}


def figure(traj: Trajectory, title: str = "") -> Any:
    from wbc_mujoco.sinks.figures import chain_figure  # matplotlib only when asked

    return chain_figure(traj, title)


def recorder() -> Any:
    """The chain's Rerun recording writer (``recording.write_chain_recording``; rerun only when asked)."""
    from wbc_mujoco.plants.chain.recording import write_chain_recording

    return write_chain_recording
