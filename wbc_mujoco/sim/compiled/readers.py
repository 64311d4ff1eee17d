"""Compiled forms of the plant kinds' readers: ``sensordata`` -> the observation vector.

Each is its Python reader's arithmetic, operation for operation and in the same order
(so the same rounding), except one: the planar reader's resultant ``forces @ resultant``
is summed here term by term in index order, where numpy's matmul hands it to BLAS, whose
summation order depends on the CPU's kernel. The two differ in the last bit of f0 and M0
now and then; the closed loop is stable, so that round-off stays round-off (the equality
test of the two loops bounds it at 1e-9 of each recorded array's range).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wbc_mujoco.plants.base import Reader
from wbc_mujoco.sim.compiled.parts import CHAIN_READER as CHAIN
from wbc_mujoco.sim.compiled.parts import PLANAR_READER as PLANAR
from wbc_mujoco.sim.compiled.parts import ObsLayout, Part, Refusal

__all__ = ["CHAIN", "PLANAR", "read", "reader_part"]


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
    resultant = f[3 * n :]  # (2n, 3) row-major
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
    obs[6] = i0
    obs[7] = i1
    obs[8] = l2 + arm0 * i1 - arm1 * i0
    obs[9] = l2
    obs[10] = sd[g[6]]
    obs[11] = sd[g[7]]


@njit(nogil=True, cache=True)
def _read_chain(sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    stretch = sd[i[3]] - f[2]
    obs[0] = sd[i[0]]
    obs[1] = sd[i[1]] if i[1] >= 0 else 0.0
    obs[2] = -(f[0] * stretch + f[1] * sd[i[4]])
    obs[3] = 0.0
    obs[4] = sd[i[2]]


@njit(nogil=True, cache=True)
def read(code: int, sd: np.ndarray, f: np.ndarray, i: np.ndarray, obs: np.ndarray) -> None:
    """Fill the observation vector from sensordata with reader ``code``."""
    if code == PLANAR:
        _read_planar(sd, f, i, obs)
    else:
        _read_chain(sd, f, i, obs)
