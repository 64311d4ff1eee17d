"""Named ``sensordata`` -> typed observations, for one simulation or a batch.

The readers look every sensor up by name once and then slice a ``(batch, nsensordata)``
array. They are the only place that turns raw sensor values into physical quantities.

The interface load of the spacecraft comes from a load-cell model of each root spring:
its length L and rate dL/dt give the tension T = k (L - L0) + b dL/dt, and the position
of its far end in the attachment frame gives the line of action. The force the bus
applies to the appendage through that spring is -T u (u: unit vector from the bus end to
the far end, rotated to world axes by the sensed bus angle). Calibration (k, b, L0) and
the attachment points on the bus are model constants, read once.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from wbc_mujoco import naming as nm


def sensor_slice(model: mujoco.MjModel, name: str) -> slice:
    """The slice of ``sensordata`` that holds the named sensor."""
    sensor = model.sensor(name)
    adr, dim = int(sensor.adr[0]), int(sensor.dim[0])
    return slice(adr, adr + dim)


@dataclass(frozen=True)
class Observation:
    """What the bus-mounted sensors report, batch-first.

    Attributes:
        position: (B, n) bus coordinates q0: (x [m], y [m], theta [rad]), or (x,) for a chain.
        applied: (B, n) force [N] / torque [N m] the actuators applied over the last
            control period (zero before the first command).
        interface: (B, n) the load the bus applies to the flexible system, f0 (and M0 for
            theta). For the spacecraft M0 is taken about the system mass centre.
        interface_moment_bus: (B,) M0 about the bus centre instead (spacecraft only).
        system_com: (B, 2) system mass centre [m] (spacecraft), or (B, 1) for a chain.
    """

    position: np.ndarray
    applied: np.ndarray
    interface: np.ndarray
    interface_moment_bus: np.ndarray | None
    system_com: np.ndarray


class SpacecraftSensors:
    """Reads a planar spacecraft's sensors (see ``build.build_spacecraft``)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self._bus_pos = sensor_slice(model, nm.SENSOR_BUS_POS)
        self._theta = sensor_slice(model, nm.SENSOR_BUS_THETA).start
        self._applied = np.array([sensor_slice(model, nm.sensor_applied(a)).start for a in nm.ACTUATORS])
        self._com = sensor_slice(model, nm.SENSOR_SYSTEM_COM)
        springs, attach_sites = [], []
        for side in nm.SIDES:
            for row in nm.ROWS:
                for name, near_row in (
                    (nm.spring_horizontal(side, 1, row), row),
                    (nm.spring_diagonal(side, 1, "up" if row == "bottom" else "down"), row),
                ):
                    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, name) >= 0:
                        springs.append(name)
                        attach_sites.append(nm.attach_site(side, near_row))
        self.root_springs: tuple[str, ...] = tuple(springs)
        self._length = np.array([sensor_slice(model, nm.loadcell_length(s)).start for s in springs], dtype=int)
        self._rate = np.array([sensor_slice(model, nm.loadcell_rate(s)).start for s in springs], dtype=int)
        vec = np.array([sensor_slice(model, nm.loadcell_vector(s)).start for s in springs], dtype=int)
        self._vector = np.stack([vec, vec + 1], axis=-1)  # x, y of each far end (attachment frame)
        tendon_ids = [model.tendon(s).id for s in springs]
        self._tendon_ids = np.array(tendon_ids, dtype=int)
        self.stiffness = model.tendon_stiffness[tendon_ids].copy()
        self.damping = model.tendon_damping[tendon_ids].copy()
        self.rest_length = model.tendon_lengthspring[tendon_ids, 0].copy()
        site_ids = [model.site(s).id for s in attach_sites]
        self.attach_local = model.site_pos[site_ids, :2].copy()  # in the bus frame [m]
        # One gather per read: bus x, y, theta, applied (3), com x, y, lengths, rates, vectors.
        n = len(springs)
        self._gather = np.concatenate(
            [
                [self._bus_pos.start, self._bus_pos.start + 1, self._theta],
                self._applied,
                [self._com.start, self._com.start + 1],
                self._length,
                self._rate,
                self._vector.ravel(),
            ]
        )
        self._n = n
        # (2n, 3) map from the bus-frame spring forces (x0, y0, x1, y1, ...) to the
        # bus-frame resultant (fx, fy) and its moment about the bus centre.
        resultant = np.zeros((2 * n, 3))
        resultant[0::2, 0] = 1.0
        resultant[1::2, 1] = 1.0
        resultant[0::2, 2] = -self.attach_local[:, 1]
        resultant[1::2, 2] = self.attach_local[:, 0]
        self._resultant = resultant

    def calibrate(self, tendon_stiffness: np.ndarray, tendon_damping: np.ndarray) -> None:
        """Per-simulation load-cell calibration for a batch whose springs differ.

        Args:
            tendon_stiffness: (B, ntendon) each simulation's tendon stiffness (N/m).
            tendon_damping: (B, ntendon) each simulation's tendon damping (N s/m).
        """
        self.stiffness = np.array(tendon_stiffness[:, self._tendon_ids])
        self.damping = np.array(tendon_damping[:, self._tendon_ids])

    def read(self, sensordata: np.ndarray) -> Observation:
        """Typed observation from a (B, nsensordata) array.

        The sum over springs is done in the bus frame, where the attachment points are
        constants; a planar cross product does not change under a common rotation, so
        the moment about the bus centre needs no rotation at all. The far-end vector of a
        straight spring is as long as the spring, so u = vector / length.
        """
        n = self._n
        g = sensordata[:, self._gather]
        length = g[:, 8 : 8 + n]
        tension = self.stiffness * (length - self.rest_length) + self.damping * g[:, 8 + n : 8 + 2 * n]
        scale = -tension / length  # (B, n): force on the far end = scale * vector
        forces = (g[:, 8 + 2 * n :].reshape(-1, n, 2) * scale[:, :, None]).reshape(-1, 2 * n)
        local = forces @ self._resultant  # (B, 3): fx, fy (bus frame), M0 about bus centre
        theta = g[:, 2]
        cos, sin = np.cos(theta), np.sin(theta)
        interface = np.empty((g.shape[0], 3))
        interface[:, 0] = cos * local[:, 0] - sin * local[:, 1]
        interface[:, 1] = sin * local[:, 0] + cos * local[:, 1]
        arm = g[:, 0:2] - g[:, 6:8]  # bus centre relative to the system mass centre
        interface[:, 2] = local[:, 2] + arm[:, 0] * interface[:, 1] - arm[:, 1] * interface[:, 0]
        return Observation(
            position=g[:, 0:3],
            applied=g[:, 3:6],
            interface=interface,
            interface_moment_bus=local[:, 2],
            system_com=g[:, 6:8],
        )


class ChainSensors:
    """Reads a 1-D chain's sensors (see ``build.build_chain``)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self._pos = sensor_slice(model, nm.CHAIN_SENSOR_ACTUATOR_POS).start
        has_motor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, nm.CHAIN_SENSOR_APPLIED) >= 0
        self._applied = sensor_slice(model, nm.CHAIN_SENSOR_APPLIED).start if has_motor else None
        self._com = sensor_slice(model, nm.SENSOR_SYSTEM_COM).start
        self._length = sensor_slice(model, nm.chain_sensor_spring_length(1)).start
        self._rate = sensor_slice(model, nm.loadcell_rate(nm.chain_spring(1))).start
        tendon = model.tendon(nm.chain_spring(1)).id
        self.stiffness = float(model.tendon_stiffness[tendon])
        self.damping = float(model.tendon_damping[tendon])
        self.rest_length = float(model.tendon_lengthspring[tendon, 0])

    def read(self, sensordata: np.ndarray) -> Observation:
        """Typed observation; the interface force is positive when spring 1 is compressed
        (the actuator pushes the chain towards +x)."""
        stretch = sensordata[:, self._length] - self.rest_length
        f0 = -(self.stiffness * stretch + self.damping * sensordata[:, self._rate])
        applied = sensordata[:, self._applied] if self._applied is not None else np.zeros_like(f0)
        return Observation(
            position=sensordata[:, self._pos, None],
            applied=applied[:, None],
            interface=f0[:, None],
            interface_moment_bus=None,
            system_com=sensordata[:, self._com, None],
        )
