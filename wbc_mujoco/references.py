"""Reference signals r(t): ramps per axis and piecewise-linear paths through waypoints.

Every signal is a pure function of time that accepts a float or an array of times.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from wbc_mujoco.errors import ParameterError
from wbc_mujoco.params import check_finite, check_non_negative, check_positive


class Signal(Protocol):
    def __call__(self, t: float | np.ndarray) -> float | np.ndarray: ...

    @property
    def final_value(self) -> float: ...


@dataclass(frozen=True)
class Constant:
    """r(t) = value."""

    value: float = 0.0

    def __post_init__(self) -> None:
        check_finite("value", self.value)

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        if isinstance(t, float):  # the per-period path: no numpy call
            return self.value
        return np.full(np.shape(t), self.value) if np.ndim(t) else self.value

    @property
    def final_value(self) -> float:
        return self.value


@dataclass(frozen=True)
class Ramp:
    """Rises linearly from 0 at ``start_s`` to ``amplitude`` at ``start_s + duration_s``.

    Attributes:
        amplitude: final value (m or rad).
        start_s: when the ramp begins.
        duration_s: rise time; 0 gives a step at start_s.
    """

    amplitude: float
    start_s: float = 0.0
    duration_s: float = 1.0

    def __post_init__(self) -> None:
        check_finite("amplitude", self.amplitude)
        check_non_negative("start_s", self.start_s)
        check_non_negative("duration_s", self.duration_s)

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        if not isinstance(t, float) and np.ndim(t):
            if self.duration_s == 0.0:
                return np.where(np.asarray(t) >= self.start_s, self.amplitude, 0.0)
            return self.amplitude * np.clip((np.asarray(t, dtype=float) - self.start_s) / self.duration_s, 0.0, 1.0)
        # scalar path, called every control period: plain floats are several times faster
        if t < self.start_s:
            return 0.0
        if self.duration_s == 0.0 or t >= self.start_s + self.duration_s:
            return float(self.amplitude)
        return self.amplitude * ((t - self.start_s) / self.duration_s)

    @property
    def final_value(self) -> float:
        return self.amplitude


@dataclass(frozen=True)
class PiecewiseLinear:
    """Linear interpolation through (time, value) knots; constant before and after.

    Attributes:
        times_s: strictly increasing knot times.
        values: value at each knot.
    """

    times_s: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "times_s", tuple(float(t) for t in self.times_s))
        object.__setattr__(self, "values", tuple(float(v) for v in self.values))
        if len(self.times_s) < 2 or len(self.times_s) != len(self.values):
            raise ParameterError("times_s", list(self.times_s), "needs at least two knots, one time per value")
        for i, v in enumerate(self.values):
            check_finite(f"values[{i}]", v)
        for i, t in enumerate(self.times_s):
            check_non_negative(f"times_s[{i}]", t)
        if any(b <= a for a, b in zip(self.times_s, self.times_s[1:], strict=False)):
            raise ParameterError("times_s", list(self.times_s), "must be strictly increasing")

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        out = np.interp(t, self.times_s, self.values)
        return out if np.ndim(t) else float(out)

    @property
    def final_value(self) -> float:
        return self.values[-1]


def path_through_waypoints(
    waypoints: list[tuple[float, float]], leg_duration_s: float, start_s: float = 0.0
) -> tuple[PiecewiseLinear, PiecewiseLinear]:
    """x(t), y(t) that visit planar waypoints in order, each leg taking leg_duration_s.

    Args:
        waypoints: (x, y) in metres; the first is where the path starts.
        leg_duration_s: time from one waypoint to the next.
        start_s: when the path leaves the first waypoint.
    """
    check_positive("leg_duration_s", leg_duration_s)
    if len(waypoints) < 2:
        raise ParameterError("waypoints", waypoints, "needs at least two (x, y) points")
    times = tuple(start_s + i * leg_duration_s for i in range(len(waypoints)))
    xs = tuple(float(p[0]) for p in waypoints)
    ys = tuple(float(p[1]) for p in waypoints)
    return PiecewiseLinear(times, xs), PiecewiseLinear(times, ys)


@dataclass(frozen=True)
class Reference:
    """References for several axes, e.g. (x, y, theta) or (x,)."""

    axes: tuple[Signal, ...]

    def __call__(self, t: float) -> np.ndarray:
        """(n_axes,) reference at time t."""
        return np.array([float(s(t)) for s in self.axes])

    def sample(self, t: np.ndarray) -> np.ndarray:
        """(len(t), n_axes) reference at many times."""
        return np.column_stack([np.broadcast_to(s(t), np.shape(t)) for s in self.axes])

    @property
    def final(self) -> np.ndarray:
        return np.array([s.final_value for s in self.axes])
