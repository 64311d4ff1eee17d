"""What an actuator model can deliver: the largest steady command along a direction.

``capability(model, direction)`` is the largest ``s`` for which ``s * direction`` (a unit
vector of the command's axes, bus frame: (f_x, f_y, M_z) for a planar bus, (f, M) for a
six-DOF one) is delivered in
full, or None where the model sets no limit (the ideal motors). It is what a time-optimal
bound needs: a rigid body moved by bang-bang force along a line can use at most this force
(``studies/compare.py``), whatever peak the controller commanded.

* thrusters (``ThrusterDrive``): the attainable zonotope's support along the direction,
  from its facets (``ThrustAllocator.scale``), at nominal thrust; with the moment left to
  a wheel, only the force part counts;
* saturated motors: the box (``axis``) or disc (``norm``) of the force limit, the torque's;
* ``ForcesAndTorque``: the force model for the force part, the torque model (a wheel's
  ``max_torque_nm``) for the torque part, the smaller of the two.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from wbc_mujoco.actuators.composite import ForcesAndTorque
from wbc_mujoco.actuators.saturation import SaturatedMotors
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.wheel import WheelActuator
from wbc_mujoco.actuators.wheel_set import WheelSetActuator

__all__ = ["capability"]


def _smaller(*values: float | None) -> float | None:
    known = [v for v in values if v is not None]
    return min(known) if known else None


def _saturated(model: SaturatedMotors, d: np.ndarray) -> float | None:
    p = model.params
    force, torque = d[model.force_axes], d[model.torque_axes]
    limits: list[float | None] = []
    if p.max_force_n is not None and np.any(force):
        reach = np.abs(force).max() if p.force_mode == "axis" else np.linalg.norm(force)
        limits.append(p.max_force_n / float(reach))
    if p.max_torque_nm is not None and np.any(torque):
        limits.append(p.max_torque_nm / float(np.abs(torque).max()))
    return _smaller(*limits)


def _thrusters(model: ThrusterDrive, d: np.ndarray) -> float | None:
    wrench = np.array(d[: model.size], dtype=float)
    if not model.moment:
        wrench[model.moment_rows] = 0.0
    if not wrench.any():
        return None
    top = float(model.thrusters.max_thrust_n.sum())  # no wrench of the set is longer than this
    return float(model.allocator.scale(wrench[None, :] * top)[0]) * top


def capability(model: Any, direction: np.ndarray) -> float | None:
    """The largest s with ``s * direction`` delivered in full (module docstring); None: no limit.

    Args:
        model: an actuator model.
        direction: (n_command,) unit vector in the command's axes, bus frame.
    """
    d = np.asarray(direction, dtype=float)
    if isinstance(model, ThrusterDrive):
        return _thrusters(model, d)
    if isinstance(model, SaturatedMotors):
        return _saturated(model, d)
    if isinstance(model, ForcesAndTorque):
        force, torque = d.copy(), np.zeros_like(d)
        columns = list(model.torque.torque_columns)
        force[columns], torque[columns] = 0.0, d[columns]
        return _smaller(
            capability(model.forces, force) if force.any() else None,
            capability(model.torque, torque) if torque.any() else None,
        )
    if isinstance(model, WheelActuator) and d[model.column]:
        return model.params.max_torque_nm / abs(float(d[model.column]))
    if isinstance(model, WheelSetActuator) and np.any(d[list(model.torque_columns)]):
        # bus frame = world frame for a capability; the torque pseudo-inverse's largest wheel share
        tau = np.abs(model.pinv @ d[list(model.torque_columns)]).max()
        return model.params.max_torque_nm / float(tau)
    return None
