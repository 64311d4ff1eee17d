"""The compiled reaction wheels: a planar wheel or a six-DOF wheel set driven from the
torque command (``actuators/wheel.py``, ``actuators/wheel_set.py``), and the structure's
energy of a kind with rotors. The kernel runs them beside the force motors (``WHEELS``) and
the thruster form beside its jets (``thrusters.py``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["_drive_wheels", "_speed_limited", "_wheel_energy"]


@njit(nogil=True, cache=True)
def _speed_limited(tau, speed, limit):  # type: ignore[no-untyped-def]
    """``wheel.speed_limited``: no torque that spins a rotor at or past its limit faster."""
    if (speed >= limit and tau > 0) or (speed <= -limit and tau < 0):
        return 0.0
    return tau


@njit(nogil=True, cache=True)
def _drive_wheels(u, forces, obs, ctrl, qvel, ai, af, astate):  # type: ignore[no-untyped-def]
    """The forces to their motors, the torque command to the wheels' motors, as
    ``WheelActuator.drive`` (planar) and ``WheelSetActuator.drive`` (six DOF) compute it;
    astate[0] is ``wheel_limited``.

    ai: n_force, the force columns, n_wheels, six (0/1), the planar torque column, the bus's
    turning dof (planar) or first angular dof (six DOF), each wheel's ctrl column and spin
    dof; af: max torque, max speed, each rotor's spin inertia, then (six DOF) the spin axes
    (n, 3) and A^+ (n, 3), bus frame, row-major. The six-DOF bus attitude is the sensed
    one, the observation's quaternion (obs[24:28])."""
    nf = ai[0]
    for j in range(nf):  # the force motors' (saturated) command
        ctrl[ai[1 + j]] = forces[ai[1 + j]]
    nw, six, column = ai[1 + nf], ai[2 + nf], ai[3 + nf]
    cols, spin = ai[5 + nf : 5 + nf + nw], ai[5 + nf + nw : 5 + nf + 2 * nw]
    limit_t, limit_w = af[0], af[1]
    if not six:
        wanted = u[column]
        tau = -wanted
        tau = -limit_t if tau < -limit_t else tau  # np.clip: maximum, then minimum
        tau = limit_t if tau > limit_t else tau
        tau = _speed_limited(tau, qvel[spin[0]], limit_w)
        astate[0] = 1.0 if tau != -wanted else 0.0
        ctrl[cols[0]] = tau
        return
    axes, pinv = af[2 + nw : 2 + 4 * nw], af[2 + 4 * nw : 2 + 7 * nw]
    w, x, y, z = obs[24], obs[25], obs[26], obs[27]
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    r = np.empty((3, 3))  # thrusters.spatial_rotation: bus -> world
    r[0, 0], r[0, 1], r[0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    r[1, 0], r[1, 1], r[1, 2] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    r[2, 0], r[2, 1], r[2, 2] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    wanted_b = np.zeros(3)
    for i in range(3):  # R^T M
        for j in range(3):
            wanted_b[i] += r[j, i] * u[3 + j]
    tau = np.zeros(nw)
    peak = 0.0
    for i in range(nw):  # -A^+ M_b
        for j in range(3):
            tau[i] += -wanted_b[j] * pinv[3 * i + j]
        peak = max(peak, abs(tau[i]))
    scale = min(1.0, limit_t / (peak if peak > 0 else 1.0))
    for i in range(nw):
        tau[i] = _speed_limited(tau[i] * scale, qvel[spin[i]], limit_w)
    worst, largest = 0.0, 0.0
    for j in range(3):  # -A tau against the wanted torque
        achieved = 0.0
        for i in range(nw):
            achieved += -tau[i] * axes[3 * i + j]
        worst = max(worst, abs(achieved - wanted_b[j]))
        largest = max(largest, abs(wanted_b[j]))
    astate[0] = 1.0 if worst > 1e-12 * (1.0 + largest) else 0.0
    for i in range(nw):
        ctrl[cols[i]] = tau[i]


@njit(nogil=True, cache=True)
def _wheel_energy(energy, qvel, ai, af, astate):  # type: ignore[no-untyped-def]
    """astate[1]: the structure's energy, ``energy_j`` of a kind with rotors: MuJoCo's
    energy less each rotor's spin relative to the bus, 1/2 I_w ((a . w + phi')^2 - (a . w)^2)
    (a . w: the bus's rate about the spin axis; planar: theta')."""
    nf = ai[0]
    nw, six, bus = ai[1 + nf], ai[2 + nf], ai[4 + nf]
    spin = ai[5 + nf + nw : 5 + nf + 2 * nw]
    inertia, axes = af[2 : 2 + nw], af[2 + nw : 2 + 4 * nw]
    stored = 0.0
    for i in range(nw):
        if six:
            along = 0.0
            for j in range(3):
                along += axes[3 * i + j] * qvel[bus + j]
        else:
            along = qvel[bus]
        stored += inertia[i] * ((along + qvel[spin[i]]) ** 2 - along**2)
    astate[1] = (energy[0] + energy[1]) - 0.5 * stored
