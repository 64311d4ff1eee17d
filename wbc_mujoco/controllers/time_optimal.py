"""The rigid rest-to-rest time-optimal bound: how fast a force limit lets any controller move
the spacecraft, flexibility ignored (a bound for the comparison, not a controller).

A rigid body of mass M (or inertia J) moved a distance d (or angle) from rest to rest by a
force bounded by |f| <= F: the velocity obeys |v'| <= F / M and starts and ends at 0, so
v(t) <= (F / M) min(t, T - t) and d = int v dt <= F T^2 / (4 M). Hence

    T >= T* = 2 sqrt(|d| M / F),

reached only by bang-bang: +F for T*/2, then -F for T*/2 (sign of d). Its path is
x(t) = (F / 2M) t^2 up to T*/2, then d - (F / 2M) (T* - t)^2.

The same bang-bang leaves a mode of frequency w with residual ~ |1 - 2 e^(j w T*/2) +
e^(j w T*)| = 4 sin^2(w T* / 4): no vibration when T*/2 is a whole number of its periods.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc_mujoco.config.checks import check_finite, check_non_negative, check_positive
from wbc_mujoco.errors import Problems

__all__ = ["BangBang", "reachable_distance", "rest_to_rest_time_s"]


def _check(mass_kg: float, peak_force_n: float) -> Problems:
    p = Problems()
    p.check(check_positive, "mass_kg", mass_kg)
    p.check(check_positive, "peak_force_n", peak_force_n)
    return p


def rest_to_rest_time_s(distance: float, mass_kg: float, peak_force_n: float) -> float:
    """T* = 2 sqrt(|d| M / F): the least time to move d from rest to rest with |f| <= F.

    Args:
        distance: d in m (or rad, with mass_kg an inertia in kg m^2 and the force a torque in N m).
        mass_kg: M (or J).
        peak_force_n: F (or the peak torque).
    """
    p = _check(mass_kg, peak_force_n)
    p.check(check_finite, "distance", distance)
    p.raise_if_any()
    return 2.0 * math.sqrt(abs(distance) * mass_kg / peak_force_n)


def reachable_distance(duration_s: float, mass_kg: float, peak_force_n: float) -> float:
    """F T^2 / (4 M): the farthest rest-to-rest move in duration_s (the inverse of T*)."""
    p = _check(mass_kg, peak_force_n)
    p.check(check_non_negative, "duration_s", duration_s)
    p.raise_if_any()
    return peak_force_n * duration_s**2 / (4.0 * mass_kg)


@dataclass(frozen=True)
class BangBang:
    """The time-optimal move as a ``references.Signal`` (its position path), with its force.

    Attributes:
        distance: d (m or rad).
        mass_kg: M (or J).
        peak_force_n: F (or the peak torque).
        start_s: when the move starts.
    """

    distance: float
    mass_kg: float
    peak_force_n: float
    start_s: float = 0.0

    def __post_init__(self) -> None:
        p = _check(self.mass_kg, self.peak_force_n)
        p.check(check_finite, "distance", self.distance)
        p.check(check_non_negative, "start_s", self.start_s)
        p.raise_if_any()

    @property
    def duration_s(self) -> float:
        return rest_to_rest_time_s(self.distance, self.mass_kg, self.peak_force_n)

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    @property
    def final_value(self) -> float:
        return float(self.distance)

    def force(self, t: float | np.ndarray) -> float | np.ndarray:
        """The bang-bang force (N or N m): +-F sign(d) over each half, 0 outside."""
        tau = np.asarray(t, dtype=float) - self.start_s
        half = self.duration_s / 2
        f = math.copysign(self.peak_force_n, self.distance) if self.distance else 0.0
        out = np.where((tau >= 0) & (tau < half), f, np.where((tau >= half) & (tau < 2 * half), -f, 0.0))
        return out if np.ndim(t) else float(out)

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        """The position (m or rad) along the path: constant before and after the move."""
        tau = np.clip(np.asarray(t, dtype=float) - self.start_s, 0.0, self.duration_s)
        a = math.copysign(self.peak_force_n / self.mass_kg, self.distance) if self.distance else 0.0
        rest = self.duration_s - tau
        out = np.where(tau <= self.duration_s / 2, 0.5 * a * tau**2, self.distance - 0.5 * a * rest**2)
        return out if np.ndim(t) else float(out)
