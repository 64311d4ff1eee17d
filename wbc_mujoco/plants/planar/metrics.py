"""Typed metrics of a planar spacecraft run (the JSON summary's ``metrics``).

Points: the bus and each appendage tip, against their rigid targets (``targets.py``);
the attitude against the final reference angle; the effort (peak and impulse of the
commanded force magnitude and torque); the final energy; the bus's tracking of r(t).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbc_mujoco.analysis.body_metrics import POINTS, SpacecraftRunMetrics, effort
from wbc_mujoco.analysis.metrics import fmt, move, point_metrics, residual, tracking_error
from wbc_mujoco.analysis.settling import band_of, run_settling
from wbc_mujoco.plants.hardware_metrics import thruster_metrics, wheel_metrics
from wbc_mujoco.plants.planar.targets import rigid_target, tip_positions
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["POINTS", "AttitudeMetrics", "SpacecraftMetrics", "spacecraft_metrics"]


@dataclass(frozen=True)
class AttitudeMetrics:
    """theta against its final reference (rad); settling and overshoot only for a slew."""

    final_error_rad: float
    peak_deviation_rad: float
    residual_rad: float
    settling_time_s: float | None
    overshoot_pct: float | None

    def as_dict(self) -> dict[str, float | None]:
        return {
            "final_error_rad": self.final_error_rad,
            "peak_deviation_rad": self.peak_deviation_rad,
            "residual_rad": self.residual_rad,
            "settling_time_s": self.settling_time_s,
            "overshoot_pct": self.overshoot_pct,
        }


@dataclass(frozen=True)
class SpacecraftMetrics(SpacecraftRunMetrics):
    """Everything ``wbc-mujoco run`` reports of a planar spacecraft run: the common part
    (``analysis/body_metrics.py``; the force is |(f_cx, f_cy)|, the torque |M_c|; the
    thrusters and the wheel) and

    Attributes:
        attitude: theta against its final reference.
    """

    attitude: AttitudeMetrics

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SpacecraftMetrics:
        return cls(**cls.common_fields(d), attitude=AttitudeMetrics(**d["attitude"]))

    def lines(self) -> list[str]:
        """The text table of ``wbc-mujoco run``."""
        a = self.attitude
        attitude = (
            f"  {'attitude':<10} {fmt(a.final_error_rad, 1e3, 3, 'mrad'):>12}"
            f" {fmt(a.settling_time_s, 1, 3, 's') if a.overshoot_pct is not None else '-':>12}"
            f" {fmt(a.overshoot_pct, 1, 2, '%'):>10} {fmt(a.residual_rad, 1e3, 4, 'mrad'):>12}"
            f"   peak |theta - ref| {fmt(a.peak_deviation_rad, 1e3, 3, 'mrad')}"
        )
        return self.table(attitude)


def slew_rad(traj: Trajectory) -> float:
    """The attitude's move: the final reference angle less the true starting angle (rad)."""
    return float(traj.reference[-1, 2] - traj.truth["bus_qpos"][0, 2])


def attitude_metrics(traj: Trajectory) -> AttitudeMetrics:
    """theta against its final reference; its settling against 2 % of the slew (none without
    one). The slew is the true attitude's move (``slew_rad``): a sensed theta that starts off
    by its noise or bias is not a commanded rotation."""
    t, theta, ref = traj.time_s, traj.position[:, 2], traj.reference[:, 2]
    settling, overshoot = None, None
    slew = slew_rad(traj)
    if slew != 0.0:
        rotation = point_metrics(t, theta, np.array([ref[-1]]), band=band_of([slew]))
        settling, overshoot = rotation.settling_time_s, rotation.overshoot_pct
    return AttitudeMetrics(
        final_error_rad=float(theta[-1] - ref[-1]),
        peak_deviation_rad=float(np.abs(theta - ref).max()),
        residual_rad=residual(t, theta),
        settling_time_s=settling,
        overshoot_pct=overshoot,
    )


def spacecraft_metrics(traj: Trajectory) -> SpacecraftMetrics:
    """The metrics of a planar spacecraft run."""
    t, dt = traj.time_s, traj.period_s
    bus = traj.truth["bus_qpos"][:, :2]
    bus0 = bus[0]
    final_ref = traj.reference[-1]
    paths = {"bus": bus, **tip_positions(traj)}
    targets = {name: rigid_target(p[0], bus0, final_ref) for name, p in paths.items()}
    band_m = band_of(move(p, targets[name]) for name, p in paths.items())
    points = {name: point_metrics(t, p, targets[name], band=band_m) for name, p in paths.items()}
    attitude = attitude_metrics(traj)
    slews = attitude.overshoot_pct is not None
    times = [p.settling_time_s for p in points.values()] + ([attitude.settling_time_s] if slews else [])
    band_rad = band_of([slew_rad(traj)]) if slews else None
    return SpacecraftMetrics(
        points=points,
        attitude=attitude,
        **effort(np.linalg.norm(traj.command[:, :2], axis=1), np.abs(traj.command[:, 2]), dt),
        energy_final_j=float(traj.truth["energy_j"][-1]),
        tracking=tracking_error(t, bus, traj.reference[:, :2]),
        settling=run_settling(times, band_m=band_m, band_rad=band_rad, time_s=t),
        thrusters=thruster_metrics(traj),
        wheel=wheel_metrics(traj),
    )
