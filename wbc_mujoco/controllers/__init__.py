"""Controllers: pure maps from (time, observation) to an actuator command.

A controller keeps its own state (integrals, previous samples), has ``reset()``, works on
arrays with a leading batch dimension and never steps or reads MuJoCo.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from wbc_mujoco.sensors import Observation


class Controller(Protocol):
    def reset(self) -> None: ...

    def __call__(self, t: float, obs: Observation) -> np.ndarray: ...


class ZeroController:
    """Commands nothing: free dynamics with the actuators off."""

    def reset(self) -> None:
        pass

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        return np.zeros_like(obs.applied)
