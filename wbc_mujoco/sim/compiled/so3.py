"""``controllers/so3.py``'s quaternion maths for compiled code, on scalars.

Each function is its numpy twin's arithmetic, operation for operation and in the same order
(the numpy functions broadcast the very same scalar expressions), so a compiled six-DOF
reader and controller round as the Python ones do: wxyz quaternions, rotation vectors
axis * angle, the log map's series below ``SMALL``.
"""

from __future__ import annotations

import math

from numba import njit

from wbc_mujoco.controllers.so3 import _SMALL as SMALL

__all__ = ["quat_exp", "quat_log", "quat_mul_conj", "rotate"]


@njit(nogil=True, cache=True, inline="always")
def rotate(w, x, y, z, vx, vy, vz):  # type: ignore[no-untyped-def]
    """``quat_rotate``: v + w t + u x t with t = 2 u x v (u the vector part)."""
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
    )


@njit(nogil=True, cache=True, inline="always")
def quat_log(w, x, y, z):  # type: ignore[no-untyped-def]
    """``quat_log``: the rotation vector of q (w >= 0 chosen), series near the identity."""
    sign = -1.0 if w < 0.0 else 1.0
    w, x, y, z = w * sign, x * sign, y * sign, z * sign
    s = math.sqrt(x * x + y * y + z * z)
    if s < SMALL:
        factor = 2.0 / w * (1.0 - s**2 / (3.0 * w**2))
    else:
        factor = 2.0 * math.atan2(s, w) / s
    return factor * x, factor * y, factor * z


@njit(nogil=True, cache=True, inline="always")
def quat_exp(rx, ry, rz):  # type: ignore[no-untyped-def]
    """``quat_exp``: the unit quaternion of a rotation vector, series below ``SMALL``."""
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    half = 0.5 * angle
    if angle < SMALL:
        factor = 0.5 - angle**2 / 48.0
    else:
        factor = math.sin(half) / angle
    return math.cos(half), factor * rx, factor * ry, factor * rz


@njit(nogil=True, cache=True, inline="always")
def quat_mul_conj(pw, px, py, pz, qw, qx, qy, qz):  # type: ignore[no-untyped-def]
    """``quat_mul(p, quat_conj(q))``: the Hamilton product p q*."""
    qx, qy, qz = -qx, -qy, -qz
    return (
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    )
