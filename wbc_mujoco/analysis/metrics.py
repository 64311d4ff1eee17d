"""Outcome metrics of a manoeuvre, for any plant kind: errors, settling, overshoot,
residual vibration, rise time and tracking. Each kind's typed metrics (``plants/*/metrics.py``)
are built from these.

Definitions (for a point p with start p0 and target p*, over samples t_0..T):

* Delta = |p* - p0|; final error |p(T) - p*|.
* settling time: the first t after which |p - p*| <= band holds until T, with at least the
  dwell left (``analysis/settling.py``: the band is 2 % of the manoeuvre's largest move, the
  same for every point, given by the kind; the run's settling time is the latest over the
  points and the attitude, ``settling.run_settling``).
* overshoot % = 100 max(0, max_t ((p - p0) . (p* - p0)) / Delta^2 - 1).
* residual: max over [T - 5 s, T] of |p - mean p| (the whole run if shorter).
* rise time: from 10 % to 90 % of the way to the target along p* - p0.
* tracking: RMS and max of |p - r(t)| while the reference moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np

from wbc_mujoco.analysis.settling import settling_time

__all__ = [
    "RESIDUAL_WINDOW_S",
    "PointMetrics",
    "Tracking",
    "fmt",
    "point_metrics",
    "point_rows",
    "move",
    "residual",
    "rise_time",
    "tracking_error",
]

RESIDUAL_WINDOW_S: Final = 5.0


@dataclass(frozen=True)
class PointMetrics:
    final_error: float
    settling_time_s: float | None
    overshoot_pct: float | None
    residual: float

    @classmethod
    def from_dict(cls, d: dict[str, float | None], unit: str) -> PointMetrics:
        """The inverse of ``as_dict`` (from a JSON summary)."""
        return cls(d[f"final_error_{unit}"], d["settling_time_s"], d["overshoot_pct"], d[f"residual_{unit}"])  # type: ignore[arg-type]

    def as_dict(self, unit: str) -> dict[str, float | None]:
        return {
            f"final_error_{unit}": self.final_error,
            "settling_time_s": self.settling_time_s,
            "overshoot_pct": self.overshoot_pct,
            f"residual_{unit}": self.residual,
        }


def _as_points(p: np.ndarray) -> np.ndarray:
    return p[:, None] if p.ndim == 1 else p


def move(p: np.ndarray, target: np.ndarray) -> float:
    """|p* - p0|: how far a point's path p (N,) or (N, d) is to move to its target (d,)."""
    p = _as_points(p)
    return float(np.linalg.norm(np.atleast_1d(np.asarray(target, dtype=float)) - p[0]))


def residual(time_s: np.ndarray, p: np.ndarray, window_s: float = RESIDUAL_WINDOW_S) -> float:
    """max over the last window_s of |p - mean p| (p: (N,) or (N, d))."""
    p = _as_points(p)
    tail = p[time_s >= time_s[-1] - window_s]
    return float(np.linalg.norm(tail - tail.mean(axis=0), axis=1).max())


def point_metrics(time_s: np.ndarray, p: np.ndarray, target: np.ndarray, *, band: float) -> PointMetrics:
    """Metrics of one point's path p (N,) or (N, d) towards a target (d,), its settling time
    against the manoeuvre's band (``analysis/settling.py``; the unit of p)."""
    p = _as_points(p)
    target = np.atleast_1d(np.asarray(target, dtype=float))
    p0 = p[0]
    delta = float(np.linalg.norm(target - p0))
    error = np.linalg.norm(p - target, axis=1)
    if delta > 0:
        progress = ((p - p0) @ (target - p0)) / delta**2
        overshoot: float | None = 100.0 * max(0.0, float(progress.max()) - 1.0)
    else:
        overshoot = None
    return PointMetrics(
        final_error=float(error[-1]),
        settling_time_s=settling_time(time_s, error, band),
        overshoot_pct=overshoot,
        residual=residual(time_s, p),
    )


def rise_time(
    time_s: np.ndarray, p: np.ndarray, target: np.ndarray, low: float = 0.1, high: float = 0.9
) -> float | None:
    """Time from the first crossing of low to the first crossing of high (fractions of the way)."""
    p = _as_points(p)
    target = np.atleast_1d(np.asarray(target, dtype=float))
    span = target - p[0]
    delta2 = float(span @ span)
    if delta2 == 0:
        return None
    progress = ((p - p[0]) @ span) / delta2
    above_low, above_high = np.flatnonzero(progress >= low), np.flatnonzero(progress >= high)
    if above_low.size == 0 or above_high.size == 0:
        return None
    return float(time_s[above_high[0]] - time_s[above_low[0]])


@dataclass(frozen=True)
class Tracking:
    """RMS and max of |p - r(t)| (m) from the start until the reference stops (until_s)."""

    rms_m: float
    max_m: float
    until_s: float

    def as_dict(self) -> dict[str, float]:
        return {"rms_m": self.rms_m, "max_m": self.max_m, "until_s": self.until_s}


def tracking_error(time_s: np.ndarray, p: np.ndarray, reference: np.ndarray) -> Tracking:
    """RMS and max of |p - r| from the start until the reference stops moving."""
    moving = np.flatnonzero(np.any(reference != reference[-1], axis=1))
    stop = int(moving[-1]) + 1 if moving.size else 0
    error = np.linalg.norm(p[: stop + 1] - reference[: stop + 1], axis=1)
    return Tracking(rms_m=float(np.sqrt(np.mean(error**2))), max_m=float(error.max()), until_s=float(time_s[stop]))


def fmt(value: float | None, scale: float = 1.0, digits: int = 3, unit: str = "") -> str:
    """A metric as the text table shows it ("never" for a time that never came, "-" for none)."""
    if value is None:
        return "never" if unit == "s" else "-"
    shown = value * scale
    text = f"{shown:.{digits}f}"
    if shown != 0 and abs(shown) < 0.5 * 10.0**-digits:  # would print as 0.000: show its size instead
        text = f"{shown:.2e}"
    return f"{text}{(' ' + unit) if unit else ''}"


def point_rows(points: dict[str, PointMetrics], rise: dict[str, float | None] | None = None) -> list[str]:
    """The text table of some points: final error, settling, overshoot, residual (and rise)."""
    head = f"  {'point':<10} {'final error':>12} {'settling 2%':>12} {'overshoot':>10} {'residual':>12}"
    rows = [head + (f" {'rise 10-90%':>12}" if rise is not None else "")]
    for name, p in points.items():
        row = (
            f"  {name:<10} {fmt(p.final_error, 1e3, 3, 'mm'):>12} {fmt(p.settling_time_s, 1, 3, 's'):>12}"
            f" {fmt(p.overshoot_pct, 1, 2, '%'):>10} {fmt(p.residual, 1e3, 4, 'mm'):>12}"
        )
        if rise is not None:
            r = rise.get(name)
            row += f" {fmt(r, 1, 3, 's') if r is not None else '-':>12}"
        rows.append(row)
    return rows
