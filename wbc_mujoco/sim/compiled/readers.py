"""Compiled forms of the plant kinds' readers: ``sensordata`` -> the observation vector.

Each is its Python reader's arithmetic, operation for operation and in the same order
(so the same rounding), except one: the spacecraft readers' resultant (``forces @
resultant``, an einsum in six DOF) is summed here term by term in index order, where numpy
hands it to BLAS or its own unrolled loops, whose summation order depends on the CPU's
kernel. The two differ in the last bit of f0 and M0 now and then; the closed loop is
stable, so that round-off stays round-off (the equality test of the two loops bounds it at
1e-9 of each recorded array's range).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wbc_mujoco.plants.base import Reader
from wbc_mujoco.sim.compiled.parts import CHAIN_READER as CHAIN
from wbc_mujoco.sim.compiled.parts import MOUNTED_READER as MOUNTED
from wbc_mujoco.sim.compiled.parts import PLANAR_READER as PLANAR
from wbc_mujoco.sim.compiled.parts import SPACECRAFT6_READER as SPACECRAFT6
from wbc_mujoco.sim.compiled.parts import ObsLayout, Part, Refusal
from wbc_mujoco.sim.compiled.so3 import quat_log, rotate

__all__ = ["CHAIN", "MOUNTED", "PLANAR", "SPACECRAFT6", "read", "reader_part"]


def reader_part(reader: object) -> tuple[Part, ObsLayout]:
    """The compiled form of a kind's reader: its own ``compiled()`` (``plants/base.Reader``;
    exact type: a subclass may read differently)."""
    if not isinstance(reader, Reader):
        raise Refusal(f"the reader {type(reader).__name__} is not a plant kind's reader")
    return reader.compiled()


@njit(nogil=True, cache=True)
def _read_planar(sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    n = i[0]
    g = i[1:]
    stiffness, damping, rest = f[0:n], f[n : 2 * n], f[2 * n : 3 * n]
    resultant = f[3 * n : 9 * n]  # (2n, 3) row-major
    l0 = 0.0
    l1 = 0.0
    l2 = 0.0
    for j in range(n):
        length = sd[g[8 + j]]
        tension = stiffness[j] * (length - rest[j]) + damping[j] * sd[g[8 + n + j]]
        scale = -tension / length
        fx = sd[g[8 + 2 * n + 2 * j]] * scale
        fy = sd[g[8 + 2 * n + 2 * j + 1]] * scale
        rx, ry = 3 * (2 * j), 3 * (2 * j + 1)
        l0 = l0 + fx * resultant[rx] + fy * resultant[ry]
        l1 = l1 + fx * resultant[rx + 1] + fy * resultant[ry + 1]
        l2 = l2 + fx * resultant[rx + 2] + fy * resultant[ry + 2]
    theta = sd[g[2]]
    cos, sin = np.cos(theta), np.sin(theta)
    i0 = cos * l0 - sin * l1
    i1 = sin * l0 + cos * l1
    arm0 = sd[g[0]] - sd[g[6]]
    arm1 = sd[g[1]] - sd[g[7]]
    for a in range(3):
        obs[a] = sd[g[a]]  # x, y, theta
        obs[3 + a] = sd[g[3 + a]]  # applied fx, fy, M
    if g[8 + 4 * n]:  # a reaction wheel: its motor's torque is on the rotor, minus that on the bus
        obs[5] = -obs[5]
    obs[6] = i0
    obs[7] = i1
    obs[8] = l2 + arm0 * i1 - arm1 * i0
    obs[9] = l2
    obs[10] = sd[g[6]]
    obs[11] = sd[g[7]]


@njit(nogil=True, cache=True)
def _read_mounted(sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    """``MountedSensors.read``: the planar reader, then each mount's load cell (the wrench the
    bus exerts on its appendage, bus frame, the torque about the mount's site) added to the
    loads in the bus frame before their rotation and the shift to the mass centre. After the
    planar reader's numbers: i = n mounts, each one's force (x, y) and torque (z) index;
    f = each mount's site (x, y) on the bus."""
    _read_planar(sd, f, i, obs)
    n = i[0]
    m = i[10 + 4 * n]
    force_idx = i[11 + 4 * n : 11 + 4 * n + 2 * m]
    torque_idx = i[11 + 4 * n + 2 * m : 11 + 4 * n + 3 * m]
    at = f[9 * n : 9 * n + 2 * m]
    fx, fy, torque, arms = 0.0, 0.0, 0.0, 0.0
    for j in range(m):
        fx += sd[force_idx[2 * j]]
        fy += sd[force_idx[2 * j + 1]]
        torque += sd[torque_idx[j]]
        arms += at[2 * j] * sd[force_idx[2 * j + 1]] - at[2 * j + 1] * sd[force_idx[2 * j]]
    moment = torque + arms
    cos, sin = np.cos(obs[2]), np.sin(obs[2])
    w0 = cos * fx - sin * fy
    w1 = sin * fx + cos * fy
    arm0, arm1 = obs[0] - obs[10], obs[1] - obs[11]
    obs[6] += w0
    obs[7] += w1
    obs[8] += moment + arm0 * w1 - arm1 * w0
    obs[9] += moment


@njit(nogil=True, cache=True)
def _read_chain(sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    stretch = sd[i[3]] - f[2]
    obs[0] = sd[i[0]]
    obs[1] = sd[i[1]] if i[1] >= 0 else 0.0
    obs[2] = -(f[0] * stretch + f[1] * sd[i[4]])
    obs[3] = 0.0
    obs[4] = sd[i[2]]


@njit(nogil=True, cache=True)
def _read_spacecraft6(sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    """``Spacecraft6Sensors.read`` (its ``compiled`` gives the layout of i and f)."""
    n, nw, unit_tolerance = i[0], i[1], f[0]
    g = i[2:]  # pos 0:3, quat 3:7, applied 7:13, com 13:16, then length, rate, vector, wheels, mounts
    stiffness, damping, rest = f[1 : 1 + n], f[1 + n : 1 + 2 * n], f[1 + 2 * n : 1 + 3 * n]
    resultant = f[1 + 3 * n : 1 + 3 * n + 18 * n]  # (3n, 6) row-major
    axes = f[1 + 21 * n : 1 + 21 * n + 3 * nw]  # (nw, 3) row-major
    m = g[16 + 5 * n + nw]  # mounts (plants/appendages/spatial_sensors.py): force, torque each
    mounts, mount_resultant = g[17 + 5 * n + nw :], f[1 + 21 * n + 3 * nw :]  # (m, 6); (6m, 6) row-major
    local = np.zeros(6)
    for j in range(n):
        length = sd[g[16 + j]]
        tension = stiffness[j] * (length - rest[j]) + damping[j] * sd[g[16 + n + j]]
        scale = -tension / length
        for a in range(3):
            force = sd[g[16 + 2 * n + 3 * j + a]] * scale
            row = 6 * (3 * j + a)
            for c in range(6):
                local[c] += force * resultant[row + c]
    if m:  # the springs' sum plus the mounts' sum, as the Python reader adds them
        extra = np.zeros(6)
        for k in range(6 * m):
            value = sd[mounts[k]]
            for c in range(6):
                extra[c] += value * mount_resultant[6 * k + c]
        for c in range(6):
            local[c] += extra[c]
    w, x, y, z = sd[g[3]], sd[g[4]], sd[g[5]], sd[g[6]]
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    if abs(norm - 1.0) > unit_tolerance:  # a star tracker's noisy reading
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
    fx, fy, fz = rotate(w, x, y, z, local[0], local[1], local[2])
    mx, my, mz = rotate(w, x, y, z, local[3], local[4], local[5])
    for a in range(6):
        obs[6 + a] = sd[g[7 + a]]  # applied force, torque
    if nw:
        bx, by, bz = 0.0, 0.0, 0.0
        for k in range(nw):
            tau = sd[g[16 + 5 * n + k]]
            bx += tau * axes[3 * k]
            by += tau * axes[3 * k + 1]
            bz += tau * axes[3 * k + 2]
        tx, ty, tz = rotate(w, x, y, z, -bx, -by, -bz)
        obs[9] += tx
        obs[10] += ty
        obs[11] += tz
    rx, ry, rz = quat_log(w, x, y, z)
    px, py, pz = sd[g[0]], sd[g[1]], sd[g[2]]
    cx, cy, cz = sd[g[13]], sd[g[14]], sd[g[15]]
    ax, ay, az = px - cx, py - cy, pz - cz  # bus centre relative to the system mass centre
    obs[0], obs[1], obs[2], obs[3], obs[4], obs[5] = px, py, pz, rx, ry, rz
    obs[12], obs[13], obs[14] = fx, fy, fz
    obs[15] = mx + (ay * fz - az * fy)
    obs[16] = my + (az * fx - ax * fz)
    obs[17] = mz + (ax * fy - ay * fx)
    obs[18], obs[19], obs[20] = mx, my, mz
    obs[21], obs[22], obs[23] = cx, cy, cz
    obs[24], obs[25], obs[26], obs[27] = w, x, y, z


@njit(nogil=True, cache=True)
def read(code: int, sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    """Fill the observation vector from sensordata with reader ``code``."""
    if code == PLANAR:
        _read_planar(sd, f, i, obs)
    elif code == SPACECRAFT6:
        _read_spacecraft6(sd, f, i, obs)
    elif code == MOUNTED:
        _read_mounted(sd, f, i, obs)
    else:
        _read_chain(sd, f, i, obs)
