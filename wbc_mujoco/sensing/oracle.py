"""ORACLE observations: the bus sensors' observation plus the plant's full state.

A real spacecraft cannot sense the position and velocity of every panel mass; a
controller that reads ``qpos``/``qvel`` is a bound on what feedback could do, never a
controller that could fly. It gets them only through this type, which the simulation
fills from ground truth (``sim/oracle.py``) for a controller that declares
``oracle = True``; every other controller gets a plain ``Observation``.

This module imports no MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbc_mujoco.sensing.observation import Observation

__all__ = ["OracleObservation", "is_oracle"]


@dataclass(frozen=True)
class OracleObservation(Observation):
    """What the bus sensors report, plus the ground-truth state (ORACLE).

    Attributes:
        qpos: (B, nq) every generalised position (m, rad), MuJoCo's order.
        qvel: (B, nv) every generalised velocity (m/s, rad/s).
    """

    qpos: np.ndarray = field(kw_only=True)
    qvel: np.ndarray = field(kw_only=True)


def is_oracle(controller: object) -> bool:
    """Whether a controller reads the ground-truth state (declares ``oracle = True``)."""
    return bool(getattr(controller, "oracle", False))
