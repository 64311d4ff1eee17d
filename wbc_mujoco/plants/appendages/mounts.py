"""Where a compiled model's mount load cells (``structures.py``) are: the sides that carry an
appendage on a mount, the addresses of their ``force``/``torque`` sensors and the mounts'
positions in the bus frame. Shared by the planar and the six-DOF readers."""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from wbc_mujoco.plants.appendages.structures import mount_body, mount_sensors
from wbc_mujoco.plants.mjcf import sensor_slice

__all__ = ["SIDES", "has_mounts", "mount_layout", "mounted_sides"]

SIDES = ("left", "right")  # both kinds' sides


def mounted_sides(model: mujoco.MjModel, sides: Sequence[str]) -> tuple[str, ...]:
    """The sides (in the order given) whose appendage sits on a mount with a load cell."""
    return tuple(s for s in sides if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, mount_sensors(s)[0]) >= 0)


def has_mounts(model: mujoco.MjModel) -> bool:
    """Whether a model carries an appendage on a mount (a non-lattice model), either kind."""
    return bool(mounted_sides(model, SIDES))


def mount_layout(model: mujoco.MjModel, sides: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(force, torque, at): each mount's force and torque sensor's first address (m,) and its
    position in the bus frame (m, 3) [m]."""
    force = np.array([sensor_slice(model, mount_sensors(s)[0]).start for s in sides], dtype=int)
    torque = np.array([sensor_slice(model, mount_sensors(s)[1]).start for s in sides], dtype=int)
    at = np.array([model.body(mount_body(s)).pos for s in sides], dtype=float).reshape(-1, 3)
    return force, torque, at
