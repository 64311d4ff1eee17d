"""Linear state-space form of a discrete controller, for the closed-loop stability analysis.

At control step k a controller with state xi reads the measurement vector y_k and does

    xi_k = A xi_(k-1) + B y_k
    u_k  = C xi_k + D y_k         (+ reference terms, which do not affect stability)

The measurement vector is the observation flattened in a fixed order (see ``Layout``):
position (n), applied (n), interface (n) and, for the spacecraft, the interface moment
about the bus centre (1). A six-DOF bus has its own order (``PoseLayout``): its attitude
is measured as a quaternion, which a rotation vector cannot linearise everywhere.
For an ORACLE controller (``sensing/oracle.py``) the plant's
full state (qpos, qvel) follows (``full_state`` entries).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc_mujoco.errors import UsageError
from wbc_mujoco.sensing.observation import Observation

__all__ = ["Layout", "LinearForm", "PoseLayout"]


@dataclass(frozen=True)
class Layout:
    """Index map of the measurement vector for n controlled axes.

    Attributes:
        n: controlled axes.
        moment_bus: the vector carries the interface moment about the bus centre.
        full_state: nq + nv ground-truth entries (qpos, then qvel) appended for an ORACLE
            controller; 0 for every controller that reads the bus sensors only.
    """

    n: int
    moment_bus: bool = False
    full_state: int = 0

    @property
    def sensors_size(self) -> int:
        """Entries that come from the bus sensors."""
        return 3 * self.n + (1 if self.moment_bus else 0)

    @property
    def size(self) -> int:
        return self.sensors_size + self.full_state

    def position(self, i: int) -> int:
        return i

    def applied(self, i: int) -> int:
        return self.n + i

    def interface(self, i: int) -> int:
        return 2 * self.n + i

    @property
    def interface_moment_bus(self) -> int:
        if not self.moment_bus:
            raise UsageError("this layout has no bus-centre moment")
        return 3 * self.n

    def state(self, j: int) -> int:
        """Index of ground-truth entry j (qpos first, then qvel) of an ORACLE layout."""
        if not 0 <= j < self.full_state:
            raise UsageError(f"this layout has {self.full_state} ground-truth entries, not entry {j}")
        return self.sensors_size + j

    def vector(self, obs: Observation) -> np.ndarray:
        """(B, size) measurement vectors of an observation."""
        parts = [obs.position, obs.applied, obs.interface]
        if self.moment_bus:
            assert obs.interface_moment_bus is not None
            parts.append(obs.interface_moment_bus[:, None])
        if self.full_state:
            qpos, qvel = getattr(obs, "qpos", None), getattr(obs, "qvel", None)
            if qpos is None or qvel is None:
                raise UsageError("an ORACLE layout needs an OracleObservation (qpos, qvel)")
            parts += [qpos, qvel]
        return np.concatenate(parts, axis=1)


@dataclass(frozen=True)
class PoseLayout:
    """Index map of a six-DOF bus's measurement vector (22 entries): position (3), attitude
    quaternion (4, wxyz), applied force and torque (6), interface force and moment about the
    system mass centre (6), interface moment about the bus centre (3)."""

    @property
    def size(self) -> int:
        return 22

    def position(self, i: int) -> int:
        return i

    @property
    def attitude(self) -> slice:
        return slice(3, 7)

    def applied(self, i: int) -> int:
        return 7 + i

    def interface(self, i: int) -> int:
        return 13 + i

    def interface_moment_bus(self, i: int) -> int:
        return 19 + i

    def vector(self, obs: Observation) -> np.ndarray:
        """(B, 22) measurement vectors of an observation."""
        assert obs.attitude is not None and obs.interface_moment_bus is not None
        parts = [obs.position[:, :3], obs.attitude, obs.applied, obs.interface, obs.interface_moment_bus]
        return np.concatenate(parts, axis=1)


@dataclass(frozen=True)
class LinearForm:
    """xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
