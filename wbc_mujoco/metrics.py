"""Outcome metrics of a manoeuvre: errors, settling, overshoot, residual vibration, effort.

Definitions (for a point p with start p0 and target p*, over samples t_0..T):

* target: where the point would be if the whole spacecraft were moved rigidly by the final
  reference (translation, then rotation about the initial bus centre); Delta = |p* - p0|.
* final error |p(T) - p*|.
* 2 % settling time: the first t after which |p - p*| <= 0.02 Delta holds until T
  (None if it does not hold at T, or if Delta = 0).
* overshoot % = 100 max(0, max_t ((p - p0) . (p* - p0)) / Delta^2 - 1).
* residual: max over [T - 5 s, T] of |p - mean p| (the whole run if shorter).
* rise time (chains): from 10 % to 90 % of the way to the target along p* - p0.
* tracking (spacecraft): RMS and max of |bus - r(t)| while the reference moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.trajectory import Trajectory

SETTLING_FRACTION: Final = 0.02
RESIDUAL_WINDOW_S: Final = 5.0


@dataclass(frozen=True)
class PointMetrics:
    final_error: float
    settling_time_s: float | None
    overshoot_pct: float | None
    residual: float

    def as_dict(self, unit: str) -> dict[str, float | None]:
        return {
            f"final_error_{unit}": self.final_error,
            "settling_time_s": self.settling_time_s,
            "overshoot_pct": self.overshoot_pct,
            f"residual_{unit}": self.residual,
        }


def _as_points(p: np.ndarray) -> np.ndarray:
    return p[:, None] if p.ndim == 1 else p


def settling_time(time_s: np.ndarray, error: np.ndarray, band: float) -> float | None:
    """First time after which error <= band holds to the end, or None."""
    if band <= 0 or error[-1] > band:
        return None
    outside = np.flatnonzero(error > band)
    return float(time_s[0]) if outside.size == 0 else float(time_s[outside[-1] + 1])


def residual(time_s: np.ndarray, p: np.ndarray, window_s: float = RESIDUAL_WINDOW_S) -> float:
    """max over the last window_s of |p - mean p| (p: (N,) or (N, d))."""
    p = _as_points(p)
    tail = p[time_s >= time_s[-1] - window_s]
    return float(np.linalg.norm(tail - tail.mean(axis=0), axis=1).max())


def point_metrics(time_s: np.ndarray, p: np.ndarray, target: np.ndarray) -> PointMetrics:
    """Metrics of one point's path p (N,) or (N, d) towards a target (d,)."""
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
        settling_time_s=settling_time(time_s, error, SETTLING_FRACTION * delta),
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


def tracking_error(time_s: np.ndarray, p: np.ndarray, reference: np.ndarray) -> dict[str, float]:
    """RMS and max of |p - r| from the start until the reference stops moving."""
    moving = np.flatnonzero(np.any(reference != reference[-1], axis=1))
    stop = int(moving[-1]) + 1 if moving.size else 0
    error = np.linalg.norm(p[: stop + 1] - reference[: stop + 1], axis=1)
    return {"rms_m": float(np.sqrt(np.mean(error**2))), "max_m": float(error.max()), "until_s": float(time_s[stop])}


def rigid_target(p0: np.ndarray, bus0: np.ndarray, final_ref: np.ndarray) -> np.ndarray:
    """Where points p0 (..., 2) go if the spacecraft moves rigidly by (x, y, theta).

    The translation is the final reference; the rotation is about the initial bus centre.
    """
    c, s = math.cos(final_ref[2]), math.sin(final_ref[2])
    rel = p0 - bus0
    rotated = np.stack([c * rel[..., 0] - s * rel[..., 1], s * rel[..., 0] + c * rel[..., 1]], axis=-1)
    return bus0 + final_ref[:2] + rotated


def tip_positions(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N, 2) path of each appendage tip: the mean of the two masses of its outer column."""
    xy = traj.truth["mass_xy"]
    return {name: xy[:, idx].mean(axis=1) for name, idx in traj.meta["tips"].items()}


def _effort(traj: Trajectory) -> dict[str, float]:
    dt = traj.period_s
    force = np.linalg.norm(traj.command[:, :2], axis=1)
    torque = np.abs(traj.command[:, 2])
    return {
        "force_peak_n": float(force.max(initial=0.0)),
        "force_impulse_ns": float(force.sum() * dt),
        "torque_peak_nm": float(torque.max(initial=0.0)),
        "torque_impulse_nms": float(torque.sum() * dt),
    }


def attitude_metrics(traj: Trajectory) -> dict[str, float | None]:
    t, theta, ref = traj.time_s, traj.position[:, 2], traj.reference[:, 2]
    out: dict[str, float | None] = {
        "final_error_rad": float(theta[-1] - ref[-1]),
        "peak_deviation_rad": float(np.abs(theta - ref).max()),
        "residual_rad": residual(t, theta),
        "settling_time_s": None,
        "overshoot_pct": None,
    }
    if ref[-1] != theta[0]:
        rotation = point_metrics(t, theta, np.array([ref[-1]]))
        out["settling_time_s"] = rotation.settling_time_s
        out["overshoot_pct"] = rotation.overshoot_pct
    return out


def spacecraft_metrics(traj: Trajectory) -> dict[str, Any]:
    """The metrics of the JSON summary for a planar spacecraft run."""
    t = traj.time_s
    bus = traj.truth["bus_qpos"][:, :2]
    bus0 = bus[0]
    final_ref = traj.reference[-1]
    points = {"bus": bus, **tip_positions(traj)}
    out: dict[str, Any] = {}
    for name, p in points.items():
        out[name] = point_metrics(t, p, rigid_target(p[0], bus0, final_ref)).as_dict("m")
    out["attitude"] = attitude_metrics(traj)
    out.update(_effort(traj))
    out["energy_final_j"] = float(traj.truth["energy_j"][-1])
    out["tracking"] = tracking_error(t, bus, traj.reference[:, :2])
    return out


def chain_metrics(traj: Trajectory) -> dict[str, Any]:
    """Metrics of a 1-D chain run: the actuator and every mass, the f0 impulse, effort."""
    t = traj.time_s
    r_final = float(traj.reference[-1, 0])
    rest = [0.0, *traj.meta["rest_x"]]
    paths = {
        "actuator": traj.truth["actuator_x"],
        **{f"m{i + 1}": traj.truth["mass_x"][:, i] for i in range(traj.truth["mass_x"].shape[1])},
    }
    out: dict[str, Any] = {}
    for (name, p), x_rest in zip(paths.items(), rest, strict=True):
        target = np.array([x_rest + r_final])
        entry: dict[str, float | None] = point_metrics(t, p, target).as_dict("m")
        entry["rise_time_s"] = rise_time(t, p, target)
        out[name] = entry
    f0 = traj.interface[:, 0]
    out["f0_impulse_ns"] = float(np.sum(0.5 * (f0[1:] + f0[:-1])) * traj.period_s)
    if traj.meta.get("ideal_actuator"):
        out["force_peak_n"] = out["force_impulse_ns"] = None
    else:
        force = np.abs(traj.command[:, 0])
        out["force_peak_n"] = float(force.max(initial=0.0))
        out["force_impulse_ns"] = float(force.sum() * traj.period_s)
    out["energy_final_j"] = float(traj.truth["energy_j"][-1])
    out["energy_peak_j"] = float(traj.truth["energy_j"].max())
    return out


def run_metrics(traj: Trajectory) -> dict[str, Any]:
    """The metrics for the kind of plant the trajectory comes from."""
    return chain_metrics(traj) if traj.meta.get("kind") == "chain" else spacecraft_metrics(traj)
