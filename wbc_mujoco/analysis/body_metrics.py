"""What every spacecraft kind's run metrics share: the points against their rigid targets,
an attitude (the kind's own type), the commanded effort, the final energy and the bus's
tracking of r(t); the run's one settling (``analysis/settling.py``: the points against 2 % of
the largest move, the attitude against 2 % of the slew), the JSON layout and the table's
common lines. The planar (``plants/planar/metrics.py``) and six-DOF (``plants/spacecraft6/metrics.py``)
kinds add their attitude and what else they have.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis.metrics import PointMetrics, Tracking, point_rows
from wbc_mujoco.analysis.settling import Settling
from wbc_mujoco.plants.hardware_metrics import ThrusterMetrics, WheelMetrics, hardware_dict, hardware_parts

__all__ = ["POINTS", "SpacecraftRunMetrics", "effort"]

POINTS: Final = ("bus", "tip_left", "tip_right")


def effort(force: np.ndarray, torque: np.ndarray, period_s: float) -> dict[str, float]:
    """Peak and impulse of the commanded (N,) force and torque magnitudes, held over each period."""
    return {
        "force_peak_n": float(force.max(initial=0.0)),
        "force_impulse_ns": float(force.sum() * period_s),
        "torque_peak_nm": float(torque.max(initial=0.0)),
        "torque_impulse_nms": float(torque.sum() * period_s),
    }


@dataclass(frozen=True)
class SpacecraftRunMetrics:
    """The common part of a spacecraft run's metrics.

    Attributes:
        points: bus, tip_left, tip_right (those the spacecraft has), each against its target (m).
        attitude: the kind's attitude metrics (``as_dict()``; the table line is the kind's).
        force_peak_n, force_impulse_ns: peak and integral of |f_c| commanded.
        torque_peak_nm, torque_impulse_nms: peak and integral of |M_c| commanded.
        energy_final_j: mechanical energy at the end.
        tracking: |bus - r(t)| while the reference moves.
        settling: the run's settling against the manoeuvre's bands (``analysis/settling.py``).
        thrusters: what the thrusters did (None without thrusters; then absent from the JSON).
        wheel: what the reaction wheel or wheel set did (None without one; likewise).
    """

    points: dict[str, PointMetrics]
    attitude: Any
    force_peak_n: float
    force_impulse_ns: float
    torque_peak_nm: float
    torque_impulse_nms: float
    energy_final_j: float
    tracking: Tracking
    settling: Settling
    thrusters: ThrusterMetrics | None = None
    wheel: WheelMetrics | None = None

    def hardware(self) -> dict[str, dict[str, Any]]:
        """What the run's hardware did, by group: the thrusters' and the wheel's, those it has."""
        return hardware_dict(self.thrusters, self.wheel)

    @property
    def furthest(self) -> list[str]:
        """The furthest points (the tips), whose settling the paper's claims are about."""
        return [n for n in self.points if n != "bus"]

    @property
    def settling_time_s(self) -> float | None:
        """The run's settling time: the latest over the bus, the tips and (in a slew) the attitude."""
        return self.settling.time_s

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {name: p.as_dict("m") for name, p in self.points.items()}
        out["attitude"] = self.attitude.as_dict()
        out.update(
            settling_time_s=self.settling_time_s,
            force_peak_n=self.force_peak_n,
            force_impulse_ns=self.force_impulse_ns,
            torque_peak_nm=self.torque_peak_nm,
            torque_impulse_nms=self.torque_impulse_nms,
            energy_final_j=self.energy_final_j,
        )
        out["tracking"] = self.tracking.as_dict()
        out.update(self.settling.as_dict())
        return out | self.hardware()

    @staticmethod
    def common_fields(d: dict[str, Any]) -> dict[str, Any]:
        """The constructor's common arguments from an ``as_dict()`` (the attitude is the kind's)."""
        return {
            "points": {n: PointMetrics.from_dict(d[n], "m") for n in POINTS if n in d},
            "force_peak_n": d["force_peak_n"],
            "force_impulse_ns": d["force_impulse_ns"],
            "torque_peak_nm": d["torque_peak_nm"],
            "torque_impulse_nms": d["torque_impulse_nms"],
            "energy_final_j": d["energy_final_j"],
            "tracking": Tracking(**d["tracking"]),
            "settling": Settling.from_dict(d),
            **hardware_parts(d),
        }

    def table(self, attitude_line: str) -> list[str]:
        """The text table of ``wbc-mujoco run``: the points, the kind's attitude line, the effort,
        the tracking, the settling and what the hardware did."""
        tr = self.tracking
        return [
            *point_rows(self.points),
            attitude_line,
            f"  force peak {self.force_peak_n:.2f} N, impulse {self.force_impulse_ns:.2f} N s;"
            f" torque peak {self.torque_peak_nm:.4g} N m, impulse {self.torque_impulse_nms:.4g} N m s;"
            f" final energy {self.energy_final_j:.3g} J",
            f"  tracking |bus - r| until {tr.until_s:g} s: RMS {tr.rms_m * 1e3:.1f} mm, max {tr.max_m * 1e3:.1f} mm",
            self.settling.line("bus and tips"),
            *(part.line() for part in (self.thrusters, self.wheel) if part is not None),
        ]
