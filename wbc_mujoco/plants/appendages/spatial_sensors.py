"""The six-DOF reader with the mounts' load cells (``structures.py``) added to the interface load.

A mount's ``force``/``torque`` sensors give the wrench the bus exerts on its appendage in
the mount's frame, which is the bus frame (the mount is fixed to the bus, unrotated), the
torque about the mount's site r. About the bus centre it is (F, tau + r x F); each mount's
is added to the root springs' (``Spacecraft6Sensors.local_load``) in the bus frame, before
the rotation to world axes by the sensed attitude and the shift to the mass centre, as the
springs' are. The planar form is ``planar_sensors.MountedSensors``; the compiled one is
``sim/compiled/readers._read_spacecraft6`` with the mounts' wrenches appended.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.plants.appendages.mounts import mount_layout, mounted_sides
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.sensors import Spacecraft6Sensors

__all__ = ["Mounted6Sensors"]


class Mounted6Sensors(Spacecraft6Sensors):
    """``Spacecraft6Sensors`` plus the mounts' load cells."""

    def __init__(self, model: mujoco.MjModel) -> None:
        super().__init__(model)
        self.mounts = mounted_sides(model, nm.SIDES)
        force, torque, at = mount_layout(model, self.mounts)
        # (m, 6): each mount's force x, y, z then torque x, y, z
        self._mount = np.concatenate([force[:, None] + np.arange(3), torque[:, None] + np.arange(3)], axis=1)
        # (6m, 6): [F_i, tau_i] -> (sum F_i, sum tau_i + r_i x F_i) about the bus centre
        resultant = np.zeros((len(self.mounts), 6, 6))
        for i, (x, y, z) in enumerate(at):
            resultant[i, :3, :3] = np.eye(3)
            resultant[i, :3, 3:] = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]).T
            resultant[i, 3:, 3:] = np.eye(3)
        self._mount_resultant = resultant.reshape(-1, 6)

    def local_load(self, sensordata: np.ndarray) -> np.ndarray:
        """(B, 6) the root springs' f0 and M0 (bus centre, bus axes) plus the mounts'."""
        wrenches = sensordata[:, self._mount.reshape(-1)]  # (B, 6m)
        return super().local_load(sensordata) + np.einsum("bk,kj->bj", wrenches, self._mount_resultant)

    def compiled(self) -> tuple[Any, Any]:
        """The six-DOF reader's compiled form with the mounts' load cells
        (``sim/compiled/readers._read_spacecraft6``)."""
        from wbc_mujoco.sim.compiled.parts import Refusal

        if type(self) is not Mounted6Sensors:
            raise Refusal(f"the reader {type(self).__name__} has no compiled form")
        return self._compiled_with(self._mount, self._mount_resultant)
