"""The ORACLE path: the plant's full state handed to a controller that declares ``oracle = True``.

Every other controller sees what the kind's reader makes of the (sensor-modelled) bus
sensors. An ORACLE controller (the full-state LQR bound) sees that observation plus the
ground truth qpos and qvel, read from the physics at the same instant
(``sensing.oracle.OracleObservation``). It is wired here, in the simulation, and nowhere
else: the controller still never touches MuJoCo, and the label travels with the type.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sensing.oracle import OracleObservation, is_oracle

__all__ = ["OracleReader", "oracle_layout", "oracle_reader", "reader_for"]

Read = Callable[[np.ndarray], Observation]


class OracleReader:
    """read, with the plant's current qpos and qvel attached (copies, (B, nq) and (B, nv)).

    Args:
        read: the kind's reader, (B, nsensordata) -> Observation.
        plant: anything with live (B, nq) ``qpos`` and (B, nv) ``qvel`` arrays
            (``sim.plant.SinglePlant``, ``BatchPlant``).
    """

    _names = tuple(f.name for f in dataclasses.fields(Observation))

    def __init__(self, read: Read, plant: Any) -> None:
        self.inner, self.plant = read, plant

    def __call__(self, sensordata: np.ndarray) -> Observation:
        obs = self.inner(sensordata)
        fields = {name: getattr(obs, name) for name in self._names}
        return OracleObservation(**fields, qpos=np.array(self.plant.qpos), qvel=np.array(self.plant.qvel))


def oracle_reader(read: Read, plant: Any) -> Read:
    """The kind's reader with the plant's full state attached (``OracleReader``)."""
    return OracleReader(read, plant)


def reader_for(controller: object, read: Read, plant: Any) -> Read:
    """The reader a controller gets: the ORACLE one if it declares ``oracle = True``."""
    return oracle_reader(read, plant) if is_oracle(controller) else read


def oracle_layout(layout: Layout, nq: int, nv: int) -> Layout:
    """The layout with the ground-truth state (qpos, qvel) appended."""
    return dataclasses.replace(layout, full_state=nq + nv)
