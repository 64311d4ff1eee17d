"""Rigid motions of a plant, MuJoCo-free: where every coordinate is when the whole plant has
moved rigidly by a reference (x, y, theta) or (x,), and how fast, for a controller that
tracks the reference with the full state (the ORACLE LQR). A plant kind builds it from its
model (``kind.rigid_motion``); the tests hold it equal to the kind's ``target_qpos``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["RigidMotion", "rotate_pairs"]


@dataclass(frozen=True)
class RigidMotion:
    """Where every coordinate is when the plant has moved rigidly by r = (x, y, theta) or (x,).

    The MuJoCo-free counterpart of a plant kind's ``target_qpos`` (the kind builds it and
    the tests hold the two equal), for plants of slide and hinge joints (qpos = dq).

    Attributes:
        qpos0: (nq,) the rest configuration.
        axes: index of each reference axis's own coordinate (bus x, y, theta; chain x).
        points: (P, 2) indices of the x and y slides of each point mass (y = -1: none).
        rest_xy: (P, 2) each point's rest position relative to the bus centre (m).
    """

    qpos0: np.ndarray
    axes: tuple[int, ...]
    points: np.ndarray
    rest_xy: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "qpos0", np.asarray(self.qpos0, dtype=float))
        object.__setattr__(self, "points", np.asarray(self.points, dtype=int).reshape(-1, 2))
        object.__setattr__(self, "rest_xy", np.asarray(self.rest_xy, dtype=float).reshape(-1, 2))
        object.__setattr__(self, "_axes", np.array(self.axes, dtype=int))

    @property
    def planar(self) -> bool:
        """(x, y, theta): the body also turns, about the bus centre."""
        return len(self.axes) == 3

    def qpos(self, r: np.ndarray) -> np.ndarray:
        """(nq,) the configuration moved rigidly by r (rotation about the initial bus centre)."""
        out = self.qpos0.copy()
        out[self._axes] += r  # type: ignore[attr-defined]
        px = self.points[:, 0]
        if not self.planar:
            out[px] += r[0]
            return out
        c, s = math.cos(r[2]), math.sin(r[2])
        p = self.rest_xy
        out[px] += (c - 1.0) * p[:, 0] - s * p[:, 1] + r[0]
        out[self.points[:, 1]] += s * p[:, 0] + (c - 1.0) * p[:, 1] + r[1]
        return out

    def velocity(self, r: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """(nv,) d/dt qpos(r(t)) for r(t) = r, r'(t) = rate (slides and hinges: nv = nq)."""
        out = np.zeros_like(self.qpos0)
        out[self._axes] = rate  # type: ignore[attr-defined]
        px = self.points[:, 0]
        if not self.planar:
            out[px] = rate[0]
            return out
        c, s = math.cos(r[2]), math.sin(r[2])
        p = self.rest_xy
        out[px] = rate[0] - rate[2] * (s * p[:, 0] + c * p[:, 1])
        out[self.points[:, 1]] = rate[1] + rate[2] * (c * p[:, 0] - s * p[:, 1])
        return out

    @property
    def pairs(self) -> np.ndarray:
        """(K, 2) the (x, y) coordinate pairs that turn with the body: the bus, then each point."""
        if not self.planar:
            return np.zeros((0, 2), dtype=int)
        return np.vstack([[self.axes[0], self.axes[1]], self.points]).astype(int)


def rotate_pairs(v: np.ndarray, pairs: np.ndarray, angle: float) -> np.ndarray:
    """v (B, n) with each (x, y) column pair turned by angle (a copy)."""
    out = v.copy()
    c, s = math.cos(angle), math.sin(angle)
    x, y = v[:, pairs[:, 0]], v[:, pairs[:, 1]]
    out[:, pairs[:, 0]] = c * x - s * y
    out[:, pairs[:, 1]] = s * x + c * y
    return out
