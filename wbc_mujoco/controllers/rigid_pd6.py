"""The rigid PD of a six-DOF bus: ``RigidPd`` per world axis, the attitude error on SO(3).

The translation loops are the planar ones (e = r - p along world x, y, z). The attitude
loops use the chart centred on the reference, as the six-DOF force WBC does
(``controllers/force_wbc6.py``): e_att = -(rotation vector of q_ref^-1 q, world axes), exact
at any attitude, so a PD torque M = Kp e + Kd e' about each world axis turns the bus the
short way to the reference. Gains per axis by pole placement on the spacecraft frozen rigid
(mass M and the diagonal of its inertia tensor about the mass centre).
"""

from __future__ import annotations

import numpy as np

from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.controllers.linear import LinearForm, PoseLayout
from wbc_mujoco.controllers.rigid_pd import RigidPd, RigidPdGains
from wbc_mujoco.controllers.so3 import attitude_error_jacobian, attitude_error_world, quat_exp
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.references import Reference
from wbc_mujoco.sensing.observation import Observation

__all__ = ["RigidPd6"]


class RigidPd6(RigidPd):
    """The six-DOF rigid PD (module docstring); batch-first, it never touches MuJoCo."""

    def __init__(self, gains: RigidPdGains, reference: Reference) -> None:
        if len(gains.kp) != 6:
            raise ParameterError("kp", list(gains.kp), "needs six entries (x, y, z, rx, ry, rz)")
        super().__init__(gains, reference)

    def error(self, t: float, obs: Observation) -> np.ndarray:
        if obs.attitude is None:
            raise UsageError("RigidPd6 needs the bus attitude quaternion (Observation.attitude)")
        r = self.reference(t)
        attitude = -attitude_error_world(quat_exp(r[3:]), obs.attitude)  # the reference's chart
        return np.concatenate([r[None, :3] - obs.position[:, :3], attitude], axis=1)

    def linear_form(self, period_s: float, layout: PoseLayout, at: Observation | None = None) -> LinearForm:  # type: ignore[override]
        """The planar form per axis (state z, z'), z = -e: the position rows read the
        measured position, the attitude rows e = -J (q - q_ref) of the measured quaternion
        (``so3.attitude_error_jacobian`` at the final reference, in the hemisphere of ``at``)."""
        check_positive("period_s", period_s)
        n = 6
        g = 1.0 / (self._tau + period_s)
        A, Bz = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, n))
        C, Dz = np.zeros((n, 2 * n)), np.zeros((n, n))
        for i in range(n):
            q, v = 2 * i, 2 * i + 1
            Bz[q, i] = 1.0
            A[v, v] = self._tau * g
            A[v, q] = -g
            Bz[v, i] = g
            C[i, v] = -self._kd[i]
            Dz[i, i] = -self._kp[i]
        near = None if at is None or at.attitude is None else at.attitude[0]
        jacobian = attitude_error_jacobian(quat_exp(self.reference.final[3:]), near)  # (3, 4)
        B, D = np.zeros((2 * n, layout.size)), np.zeros((n, layout.size))
        for i in range(3):
            B[:, layout.position(i)] = Bz[:, i]
            D[:, layout.position(i)] = Dz[:, i]
        B[:, layout.attitude] = Bz[:, 3:] @ jacobian
        D[:, layout.attitude] = Dz[:, 3:] @ jacobian
        return LinearForm(A, B, C, D)
