"""Typed metrics of a six-DOF spacecraft run (the JSON summary's ``metrics``).

Points: the bus and each panel tip (3-D), against their rigid targets (``targets.py``).
Attitude, on SO(3): the error e(t) = the rotation vector of q_f^-1 q(t) in world axes,
q_f = exp(r_f) the final reference; the final error is reported as an angle |e(T)| and
an axis e(T) / |e(T)|. For a slew (e(0) != 0) the settling time is the first t after which
|e| <= 2 % of the slew angle |e(0)| holds, with the dwell left (``analysis/settling.py``; the
points against 2 % of the largest move of any of them), and the overshoot is 100 max(0, max_t
-e.e(0) / |e(0)|^2): for a slew about a fixed axis these are the planar theta metrics. The
peak deviation is the largest angle between q(t) and the moving reference q_ref(t). Effort:
peak and impulse of |f_c| and |M_c| (3-vectors); the final energy; the bus's tracking of
the position reference.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis.body_metrics import POINTS, SpacecraftRunMetrics, effort
from wbc_mujoco.analysis.metrics import fmt, move, point_metrics, residual, tracking_error
from wbc_mujoco.analysis.settling import band_of, run_settling, settling_time
from wbc_mujoco.controllers.so3 import attitude_error_world, quat_exp
from wbc_mujoco.plants.hardware_metrics import thruster_metrics, wheel_metrics
from wbc_mujoco.plants.spacecraft6.targets import rigid_target
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["POINTS", "Attitude6Metrics", "Spacecraft6Metrics", "spacecraft6_metrics"]

AXIS_FLOOR_RAD: Final = 1e-12  # below this angle the error's axis is round-off: none is reported


@dataclass(frozen=True)
class Attitude6Metrics:
    """The attitude against the final reference (rad); settling and overshoot only for a slew.

    Attributes:
        final_error_rad: the angle of q_f^-1 q(T), >= 0.
        final_error_axis: its axis, a unit vector in world axes (None below 1e-12 rad, where
            the axis would be round-off).
        peak_deviation_rad: the largest angle between q(t) and q_ref(t).
        residual_rad: max over the last 5 s of |e - mean e|.
        settling_time_s, overshoot_pct: see the module docstring.
    """

    final_error_rad: float
    final_error_axis: tuple[float, float, float] | None
    peak_deviation_rad: float
    residual_rad: float
    settling_time_s: float | None
    overshoot_pct: float | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "final_error_rad": self.final_error_rad,
            "final_error_axis": None if self.final_error_axis is None else list(self.final_error_axis),
            "peak_deviation_rad": self.peak_deviation_rad,
            "residual_rad": self.residual_rad,
            "settling_time_s": self.settling_time_s,
            "overshoot_pct": self.overshoot_pct,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Attitude6Metrics:
        axis = d["final_error_axis"]
        return cls(**{**d, "final_error_axis": None if axis is None else tuple(axis)})


@dataclass(frozen=True)
class Spacecraft6Metrics(SpacecraftRunMetrics):
    """Everything ``wbc-mujoco run`` reports of a six-DOF spacecraft run: the common part
    (``analysis/body_metrics.py``; points in 3-D, the force |f_c| and torque |M_c| of the
    3-vectors), its attitude on SO(3) (``Attitude6Metrics``) and what its thrusters and its
    wheel set did (None without them; then absent from the JSON)."""

    attitude: Attitude6Metrics

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Spacecraft6Metrics:
        return cls(**cls.common_fields(d), attitude=Attitude6Metrics.from_dict(d["attitude"]))

    def lines(self) -> list[str]:
        """The text table of ``wbc-mujoco run``."""
        a = self.attitude
        axis = "-" if a.final_error_axis is None else "(" + ", ".join(f"{c:+.3f}" for c in a.final_error_axis) + ")"
        return self.table(
            f"  {'attitude':<10} {fmt(a.final_error_rad, 1e3, 3, 'mrad'):>12}"
            f" {fmt(a.settling_time_s, 1, 3, 's') if a.overshoot_pct is not None else '-':>12}"
            f" {fmt(a.overshoot_pct, 1, 2, '%'):>10} {fmt(a.residual_rad, 1e3, 4, 'mrad'):>12}"
            f"   about axis {axis}; peak angle to the reference {fmt(a.peak_deviation_rad, 1e3, 3, 'mrad')}"
        )


def attitude_metrics(traj: Trajectory) -> Attitude6Metrics:
    t = traj.time_s
    q = traj.truth["bus_qpos"][:, 3:7]
    r = traj.reference[:, 3:6]
    r_f = r[-1]
    error = attitude_error_world(quat_exp(r_f)[None, :], q)  # (N+1, 3) to the final reference
    angle = np.linalg.norm(error, axis=1)
    slew = float(angle[0])  # from the start to the final reference
    settling, overshoot = None, None
    if slew > 0.0:
        settling = settling_time(t, angle, band_of([slew]))
        overshoot = 100.0 * max(0.0, float((error @ -error[0]).max()) / slew**2)
    final = float(angle[-1])
    return Attitude6Metrics(
        final_error_rad=final,
        final_error_axis=None if final < AXIS_FLOOR_RAD else tuple(float(c) for c in error[-1] / final),  # type: ignore[arg-type]
        peak_deviation_rad=float(np.linalg.norm(attitude_error_world(quat_exp(r), q), axis=1).max()),
        residual_rad=residual(t, error),
        settling_time_s=settling,
        overshoot_pct=overshoot,
    )


def spacecraft6_metrics(traj: Trajectory) -> Spacecraft6Metrics:
    """The metrics of a six-DOF spacecraft run."""
    t, dt = traj.time_s, traj.period_s
    bus = traj.truth["bus_qpos"][:, :3]
    bus0 = bus[0]
    final_ref = traj.reference[-1]
    paths = {"bus": bus, **{name: traj.truth[name] for name in POINTS[1:] if name in traj.truth}}
    targets = {name: rigid_target(p[0], bus0, final_ref) for name, p in paths.items()}
    band_m = band_of(move(p, targets[name]) for name, p in paths.items())
    points = {name: point_metrics(t, p, targets[name], band=band_m) for name, p in paths.items()}
    attitude = attitude_metrics(traj)
    slews = attitude.overshoot_pct is not None
    times = [p.settling_time_s for p in points.values()] + ([attitude.settling_time_s] if slews else [])
    start = traj.truth["bus_qpos"][:1, 3:7]
    slew = float(np.linalg.norm(attitude_error_world(quat_exp(final_ref[3:6])[None, :], start)))
    force = np.linalg.norm(traj.command[:, :3], axis=1)
    torque = np.linalg.norm(traj.command[:, 3:6], axis=1)
    return Spacecraft6Metrics(
        points=points,
        attitude=attitude,
        **effort(force, torque, dt),
        energy_final_j=float(traj.truth["energy_j"][-1]),
        tracking=tracking_error(t, bus, traj.reference[:, :3]),
        settling=run_settling(times, band_m=band_m, band_rad=band_of([slew]) if slews else None, time_s=t),
        thrusters=thruster_metrics(traj),
        wheel=wheel_metrics(traj),
    )
