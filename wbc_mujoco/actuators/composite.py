"""Two actuator models side by side: one for the forces, one for the torque.

A reaction wheel holds the attitude while the ideal motors or the thrusters move the bus:
each part writes its own ctrl columns, and their segment streams are merged (a segment
ends wherever either part's does), so PWM thrusters and a held wheel torque share one
period. ``delivered()`` is the force part's with the torque part's bus torque added (the
thrusters' own moment, known as measured or as commanded, plus the wheel's); when the
force part leaves it to the sensors (None), so does the whole.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.sensing.observation import Observation

if TYPE_CHECKING:
    from wbc_mujoco.sim.plant import Plant

__all__ = ["ForcesAndTorque", "merge"]


def merge(drives: list[Iterator[int]]) -> Iterator[int]:
    """Yield step counts at every boundary of any of the drives (each advanced in turn, so
    that each writes its inputs before the steps it holds them for)."""
    left = [next(d) for d in drives]
    while any(left):
        steps = min(n for n in left if n > 0)
        yield steps
        for i, d in enumerate(drives):
            if left[i]:
                left[i] -= steps
                if left[i] == 0:
                    left[i] = next(d, 0)  # 0: that drive is done (its books are closed)


class ForcesAndTorque:
    """Forces from one actuator model, the torque from another (see the module docstring).

    Args:
        forces: writes the force columns (ideal motors on x, y or thrusters without moment).
        torque: writes the torque (a ``WheelActuator``); needs ``bus_torque()``.
    """

    def __init__(self, forces: ActuatorModel, torque: Any) -> None:
        self.forces, self.torque = forces, torque
        self.exact_work = bool(forces.exact_work and torque.exact_work)

    def bind(self, plant: Plant) -> None:
        self.forces.bind(plant)
        self.torque.bind(plant)

    def reset(self, seeds: np.ndarray | None = None) -> None:
        self.forces.reset(seeds)
        self.torque.reset(seeds)

    def channels(self) -> dict[str, Callable[[], np.ndarray]]:
        out: dict[str, Callable[[], np.ndarray]] = {}
        for part in (self.forces, self.torque):
            out.update(getattr(part, "channels", dict)())
        return out

    def drive(self, command: np.ndarray, obs: Observation, period_steps: int) -> Iterator[int]:
        return merge([self.forces.drive(command, obs, period_steps), self.torque.drive(command, obs, period_steps)])

    def delivered(self) -> np.ndarray | None:
        forces = self.forces.delivered()
        if forces is None:
            return None
        out = np.array(forces, copy=True)
        out[:, list(self.torque.torque_columns)] += self.torque.bus_torque()
        return out
