"""Named ``sensordata`` of the 6-DOF spacecraft -> ``Observation``, for one model or a batch.

The interface load comes from a load-cell model of each root spring, as in the planar
reader: its length L and rate dL/dt give the tension T = k (L - L0) + b dL/dt, and the
position of its far end in the attachment frame (the bus frame) gives the line of action
u = vector / L (a two-site tendon is straight, so the vector is as long as the spring).
The bus pushes the far end with -T u. Summed in the bus frame, where the attachment points
r_i are constants, f0 = sum(-T_i u_i) and M0 = sum(r_i x -T_i u_i) about the bus centre;
both are rotated to world axes by the *sensed* bus quaternion, and the moment about the
system mass centre is M0 + (p_bus - p_com) x f0. Calibration (k, b, L0) and the r_i are
model constants, read once. MuJoCo is only touched through the model object's accessors.

With reaction wheels, the applied torque is theirs: each motor's actuatorfrc tau_i acts on
its rotor and -tau_i a_i on the bus (a_i its spin axis, bus frame, a model constant), so
the bus torque is -R sum tau_i a_i in world axes, by the *sensed* attitude.

The observation (``sensing.Observation``, every vector in world axes):
    position              (B, 6) bus centre x, y, z [m], then the rotation vector of the
                          sensed attitude [rad] (angle in [0, pi]);
    attitude              (B, 4) the sensed quaternion, wxyz (renormalised where the
                          ``[sensors.bus_quat]`` noise took it off the unit sphere);
    applied               (B, 6) force [N] and torque [N m] applied over the last period;
    interface             (B, 6) f0 [N] and M0 about the system mass centre [N m];
    interface_moment_bus  (B, 3) M0 about the bus centre [N m];
    system_com            (B, 3) the system mass centre [m] (an oracle, as in the plane).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.controllers.so3 import cross, quat_log, quat_rotate
from wbc_mujoco.plants.base import Reader
from wbc_mujoco.plants.mjcf import sensor_slice
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.sensing.observation import Observation

__all__ = ["QUAT_UNIT_TOLERANCE", "Spacecraft6Sensors"]

QUAT_UNIT_TOLERANCE = 1e-12  # MuJoCo's framequat is unit to ~1e-16; a noisy one is renormalised


def _root_springs(model: mujoco.MjModel) -> list[tuple[str, str]]:
    """(spring, attachment site) of every root spring, in tendon order (those with load cells)."""
    out = []
    for i in range(model.ntendon):
        name = model.tendon(i).name
        try:
            model.sensor(nm.loadcell_vector(name))
        except KeyError:
            continue
        site_a = int(model.wrap_objid[model.tendon_adr[i]])  # the first site of the tendon
        out.append((name, model.site(site_a).name))
    return out


def _wheels(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """(the wheel motors' actuatorfrc addresses, (n, 3) their spin axes in bus axes)."""
    addresses, axes = [], []
    k = 0
    while True:
        try:
            sensor = model.sensor(nm.wheel_torque_sensor(k))
        except KeyError:
            break
        joint = model.joint(nm.wheel_joint(k))
        axis = np.zeros(3)
        mujoco.mju_rotVecQuat(axis, model.jnt_axis[joint.id], model.body_quat[joint.bodyid[0]])
        addresses.append(int(sensor.adr[0]))
        axes.append(axis)
        k += 1
    return np.array(addresses, dtype=int), np.array(axes, dtype=float).reshape(-1, 3)


class Spacecraft6Sensors(Reader):
    """Reads a 6-DOF spacecraft's sensors (see ``build.build_spacecraft6``).

    Attributes:
        root_springs: names of the load-cell springs.
        stiffness, damping, rest_length: (n,) or, after ``calibrate``, (B, n) calibration.
        attach_local: (n, 3) attachment point of each root spring in bus axes [m].
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        pos, quat = sensor_slice(model, nm.SENSOR_BUS_POS), sensor_slice(model, nm.SENSOR_BUS_QUAT)
        self._pos = np.arange(pos.start, pos.stop)
        self._quat = np.arange(quat.start, quat.stop)
        self._applied = np.array([sensor_slice(model, nm.sensor_applied(a)).start for a in nm.ACTUATORS])
        com = sensor_slice(model, nm.SENSOR_SYSTEM_COM)
        self._com = np.arange(com.start, com.stop)
        self._wheel_torque, self.wheel_axes = _wheels(model)
        pairs = _root_springs(model)
        self.root_springs: tuple[str, ...] = tuple(s for s, _ in pairs)
        self._length = np.array([sensor_slice(model, nm.loadcell_length(s)).start for s, _ in pairs], dtype=int)
        self._rate = np.array([sensor_slice(model, nm.loadcell_rate(s)).start for s, _ in pairs], dtype=int)
        vec = np.array([sensor_slice(model, nm.loadcell_vector(s)).start for s, _ in pairs], dtype=int)
        self._vector = vec[:, None] + np.arange(3)  # (n, 3): x, y, z of each far end, bus frame
        self._tendon_ids = np.array([model.tendon(s).id for s, _ in pairs], dtype=int)
        self.stiffness = model.tendon_stiffness[self._tendon_ids].copy()
        self.damping = model.tendon_damping[self._tendon_ids].copy()
        self.rest_length = model.tendon_lengthspring[self._tendon_ids, 0].copy()
        self.attach_local = model.site_pos[[model.site(a).id for _, a in pairs]].copy()
        # (3n, 6): the far-end forces (x0, y0, z0, x1, ...) in bus axes -> their resultant
        # and its moment about the bus centre, sum F_i and sum r_i x F_i = sum [r_i]x F_i.
        n = len(pairs)
        resultant = np.zeros((n, 3, 6))
        resultant[:, :, :3] = np.eye(3)
        for i, (x, y, z) in enumerate(self.attach_local):
            resultant[i, :, 3:] = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]).T
        self._resultant = resultant.reshape(3 * n, 6)

    def calibrate(self, tendon_stiffness: np.ndarray, tendon_damping: np.ndarray) -> None:
        """Per-simulation calibration for a batch whose springs differ.

        Args:
            tendon_stiffness: (B, ntendon) each simulation's tendon stiffness [N/m].
            tendon_damping: (B, ntendon) each simulation's tendon damping [N s/m].
        """
        self.stiffness = np.array(tendon_stiffness[:, self._tendon_ids])
        self.damping = np.array(tendon_damping[:, self._tendon_ids])

    def local_load(self, sensordata: np.ndarray) -> np.ndarray:
        """(B, 6) f0 and M0 about the bus centre, in bus axes, from the root springs."""
        length = sensordata[:, self._length]
        tension = self.stiffness * (length - self.rest_length) + self.damping * sensordata[:, self._rate]
        far_end = sensordata[:, self._vector]  # (B, n, 3)
        forces = far_end * (-tension / length)[:, :, None]  # on each far end, bus axes
        # einsum, not BLAS: each row is then bitwise the same whatever the batch size (a
        # matmul's blocking depends on it)
        return np.einsum("bk,kj->bj", forces.reshape(len(forces), -1), self._resultant)

    def read(self, sensordata: np.ndarray) -> Observation:
        """Typed observation from a (B, nsensordata) array."""
        local = self.local_load(sensordata)
        quaternion = sensordata[:, self._quat]
        norm = np.linalg.norm(quaternion, axis=1, keepdims=True)
        if (np.abs(norm - 1.0) > QUAT_UNIT_TOLERANCE).any():  # a star tracker's noisy reading
            quaternion = quaternion / norm
        position = sensordata[:, self._pos]
        com = sensordata[:, self._com]
        force, moment = quat_rotate(quaternion[:, None, :], local.reshape(-1, 2, 3)).transpose(1, 0, 2)
        applied = sensordata[:, self._applied]
        if self._wheel_torque.size:
            on_bus = -np.einsum("bk,kj->bj", sensordata[:, self._wheel_torque], self.wheel_axes)  # bus frame
            applied = applied.copy()
            applied[:, 3:] += quat_rotate(quaternion, on_bus)
        return Observation(
            position=np.concatenate([position, quat_log(quaternion)], axis=1),
            applied=applied,
            interface=np.concatenate([force, moment + cross(position - com, force)], axis=1),
            interface_moment_bus=moment,
            system_com=com,
            attitude=quaternion,
        )

    def compiled(self) -> tuple[Any, Any]:
        """The compiled form (``sim/compiled/readers._read_spacecraft6``): the reader's own
        lookups and calibration, as it reads with them."""
        from wbc_mujoco.sim.compiled.parts import Refusal

        if type(self) is not Spacecraft6Sensors:
            raise Refusal(f"the reader {type(self).__name__} has no compiled form")
        return self._compiled_with(np.zeros((0, 6), dtype=int), np.zeros((0, 6)))

    def _compiled_with(self, mounts: np.ndarray, mount_resultant: np.ndarray) -> tuple[Any, Any]:
        """The compiled part, with the mounts' load cells (m, 6) gathers and their (6m, 6)
        resultant appended (none: the lattice alone)."""
        from wbc_mujoco.sim.compiled.parts import SPACECRAFT6_READER, ObsLayout, Part, single_calibration

        n, nw = len(self.root_springs), len(self._wheel_torque)
        stiffness = single_calibration(self.stiffness, "stiffness")
        damping = single_calibration(self.damping, "damping")
        rest = single_calibration(self.rest_length, "rest length")
        gather = [self._pos, self._quat, self._applied, self._com, self._length, self._rate]
        gather += [self._vector.reshape(-1), self._wheel_torque, [len(mounts)], mounts.reshape(-1)]
        f = [[QUAT_UNIT_TOLERANCE], stiffness, damping, rest, self._resultant.reshape(-1), self.wheel_axes.reshape(-1)]
        f.append(mount_resultant.reshape(-1))
        i = np.concatenate([[n, nw], *(np.asarray(a, dtype=np.int64).reshape(-1) for a in gather)])
        return Part.of(SPACECRAFT6_READER, np.concatenate(f), i), ObsLayout(6, 3, True, nmoment=3, nattitude=4)
