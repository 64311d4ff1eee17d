"""The planar spacecraft's reader: named ``sensordata`` -> ``Observation``, batch-first.

The reader looks every sensor up by name once and then slices a ``(batch, nsensordata)``
array. It is the only place that turns this kind's raw sensor values into physical
quantities.

The interface load comes from a load-cell model of each root spring: its length L and rate
dL/dt give the tension T = k (L - L0) + b dL/dt, and the position of its far end in the
attachment frame gives the line of action. The force the bus applies to the appendage
through that spring is -T u (u: unit vector from the bus end to the far end, rotated to
world axes by the sensed bus angle). Calibration (k, b, L0) and the attachment points on
the bus are model constants, read once.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.plants.base import Reader
from wbc_mujoco.plants.mjcf import sensor_slice
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.sensing.observation import Observation

__all__ = ["SpacecraftSensors"]


class SpacecraftSensors(Reader):
    """Reads a planar spacecraft's sensors (see ``build.build_spacecraft``)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self._bus_pos = sensor_slice(model, nm.SENSOR_BUS_POS)
        self._theta = sensor_slice(model, nm.SENSOR_BUS_THETA).start
        self._applied = np.array([sensor_slice(model, nm.sensor_applied(a)).start for a in nm.ACTUATORS])
        self.wheel = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, nm.SENSOR_WHEEL_TORQUE) >= 0
        if self.wheel:
            self._applied[2] = sensor_slice(model, nm.SENSOR_WHEEL_TORQUE).start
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
        far = g[:, 8 + 2 * n :].reshape(len(g), n, 2)  # explicit sizes: n = 0 (a bare bus) reshapes too
        forces = (far * scale[:, :, None]).reshape(len(g), 2 * n)
        local = forces @ self._resultant  # (B, 3): fx, fy (bus frame), M0 about bus centre
        theta = g[:, 2]
        cos, sin = np.cos(theta), np.sin(theta)
        interface = np.empty((g.shape[0], 3))
        interface[:, 0] = cos * local[:, 0] - sin * local[:, 1]
        interface[:, 1] = sin * local[:, 0] + cos * local[:, 1]
        arm = g[:, 0:2] - g[:, 6:8]  # bus centre relative to the system mass centre
        interface[:, 2] = local[:, 2] + arm[:, 0] * interface[:, 1] - arm[:, 1] * interface[:, 0]
        applied = g[:, 3:6]
        if self.wheel:
            applied[:, 2] = -applied[:, 2]  # the wheel's torque on the bus
        return Observation(
            position=g[:, 0:3],
            applied=applied,
            interface=interface,
            interface_moment_bus=local[:, 2],
            system_com=g[:, 6:8],
        )

    def compiled(self) -> tuple[Any, Any]:
        """The compiled form (``sim/compiled/readers._read_planar``): the reader's own lookups,
        taken as they are (its gather is the one it slices with)."""
        from wbc_mujoco.sim.compiled.parts import PLANAR_READER, Refusal

        if type(self) is not SpacecraftSensors:
            raise Refusal(f"the reader {type(self).__name__} has no compiled form")
        return self._compiled_as(PLANAR_READER, [], [])

    def _compiled_as(self, code: int, more_f: Any, more_i: Any) -> tuple[Any, Any]:
        """The planar reader's part under ``code``, with a subclass's numbers appended."""
        from wbc_mujoco.sim.compiled.parts import ObsLayout, Part, single_calibration

        gather = np.asarray(self._gather, dtype=np.int64)
        stiffness = single_calibration(self.stiffness, "stiffness")
        damping = single_calibration(self.damping, "damping")
        rest = single_calibration(self.rest_length, "rest length")
        resultant = np.asarray(self._resultant, dtype=np.float64)
        f = np.concatenate([stiffness, damping, rest, resultant.ravel(), np.asarray(more_f, dtype=np.float64)])
        ints = np.concatenate([[self._n], gather, [int(self.wheel)], np.asarray(more_i, dtype=np.int64)])
        return Part.of(code, f, ints), ObsLayout(3, 2, True)
