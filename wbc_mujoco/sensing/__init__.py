"""Sensing: the observation a controller sees, and the sensor models in front of it.

Nothing here imports MuJoCo.
"""

from wbc_mujoco.sensing.models import IdentitySensors, SensorModel
from wbc_mujoco.sensing.noise import SensorNoiseModel, SensorNoiseParams
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sensing.oracle import OracleObservation, is_oracle

__all__ = [
    "IdentitySensors",
    "Observation",
    "OracleObservation",
    "SensorModel",
    "SensorNoiseModel",
    "SensorNoiseParams",
    "is_oracle",
]
