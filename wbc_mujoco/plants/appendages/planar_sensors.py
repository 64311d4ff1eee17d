"""The planar reader with the mounts' load cells (``structures.py``) added to the interface load.

A mount's ``force``/``torque`` sensors give the wrench the bus exerts on its appendage in
the mount's frame, which is the bus frame (the mount is fixed to the bus, unrotated), the
torque about the mount's site. Its moment about the bus centre adds the arm of the site:
M = tau_z + (p x F)_z. Each mount's wrench is added to the root springs' (the lattice's)
in the bus frame, before the rotation to world axes and the shift to the mass centre, as
``SpacecraftSensors.read`` does for the springs. Its compiled form is the planar one's
with the mounts added (``sim/compiled/readers._read_mounted``).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.plants.appendages.mounts import has_mounts, mount_layout, mounted_sides
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.sensors import SpacecraftSensors
from wbc_mujoco.sensing.observation import Observation

__all__ = ["MountedSensors", "has_mounts"]


class MountedSensors(SpacecraftSensors):
    """``SpacecraftSensors`` plus the mounts' load cells."""

    def __init__(self, model: mujoco.MjModel) -> None:
        super().__init__(model)
        self.mounts = mounted_sides(model, nm.SIDES)
        force, torque, at = mount_layout(model, self.mounts)
        self._mount_force = np.array([[f, f + 1] for f in force], dtype=int).reshape(-1, 2)
        self._mount_torque = np.array([t + 2 for t in torque], dtype=int)
        self._mount_at = np.ascontiguousarray(at[:, :2])

    def read(self, sensordata: np.ndarray) -> Observation:
        obs = super().read(sensordata)
        force = sensordata[:, self._mount_force].sum(axis=1)  # (B, 2) bus frame
        arms = self._mount_at[None, :, 0] * sensordata[:, self._mount_force[:, 1]] - (
            self._mount_at[None, :, 1] * sensordata[:, self._mount_force[:, 0]]
        )
        moment = sensordata[:, self._mount_torque].sum(axis=1) + arms.sum(axis=1)
        theta = obs.position[:, 2]
        cos, sin = np.cos(theta), np.sin(theta)
        world = np.stack([cos * force[:, 0] - sin * force[:, 1], sin * force[:, 0] + cos * force[:, 1]], axis=1)
        arm = obs.position[:, :2] - obs.system_com
        interface = obs.interface.copy()
        interface[:, :2] += world
        interface[:, 2] += moment + arm[:, 0] * world[:, 1] - arm[:, 1] * world[:, 0]
        bus_moment = None if obs.interface_moment_bus is None else obs.interface_moment_bus + moment
        return Observation(
            position=obs.position,
            applied=obs.applied,
            interface=interface,
            interface_moment_bus=bus_moment,
            system_com=obs.system_com,
        )

    def compiled(self) -> tuple[Any, Any]:
        """The planar reader's compiled form with the mounts' load cells
        (``sim/compiled/readers._read_mounted``)."""
        from wbc_mujoco.sim.compiled.parts import MOUNTED_READER, Refusal

        if type(self) is not MountedSensors:
            raise Refusal(f"the reader {type(self).__name__} has no compiled form")
        m = len(self.mounts)
        more_i = [m, *self._mount_force.reshape(-1), *self._mount_torque]
        return self._compiled_as(MOUNTED_READER, self._mount_at.reshape(-1), more_i)
