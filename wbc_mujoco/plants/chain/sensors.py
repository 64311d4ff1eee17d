"""The 1-D chain's reader: named ``sensordata`` -> ``Observation``, batch-first.

f0 comes from a load cell on the first spring: T = k (L - L0) + b dL/dt.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.plants.base import Reader
from wbc_mujoco.plants.chain import naming as nm
from wbc_mujoco.plants.mjcf import sensor_slice
from wbc_mujoco.sensing.observation import Observation

__all__ = ["ChainSensors"]


class ChainSensors(Reader):
    """Reads a 1-D chain's sensors (see ``plants/chain/build.py``)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self._pos = sensor_slice(model, nm.SENSOR_ACTUATOR_POS).start
        has_motor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, nm.SENSOR_APPLIED) >= 0
        self._applied = sensor_slice(model, nm.SENSOR_APPLIED).start if has_motor else None
        self._com = sensor_slice(model, nm.SENSOR_SYSTEM_COM).start
        self._length = sensor_slice(model, nm.spring_length(1)).start
        self._rate = sensor_slice(model, nm.loadcell_rate(nm.spring(1))).start
        tendon = model.tendon(nm.spring(1)).id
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

    def compiled(self) -> tuple[Any, Any]:
        """The compiled form (``sim/compiled/readers._read_chain``)."""
        from wbc_mujoco.sim.compiled.parts import CHAIN_READER, ObsLayout, Part, Refusal

        if type(self) is not ChainSensors:
            raise Refusal(f"the reader {type(self).__name__} has no compiled form")
        applied = -1 if self._applied is None else self._applied
        i = [self._pos, applied, self._com, self._length, self._rate]
        f = [self.stiffness, self.damping, self.rest_length]
        return Part.of(CHAIN_READER, f, i), ObsLayout(1, 1, False)
