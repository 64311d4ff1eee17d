"""Metrics of the spacecraft-grade actuators, where a run has them (the JSON summary's
``metrics.thrusters`` and ``metrics.wheel``), from the truth channels the actuator models
record (``actuators/thruster_drive.py``, ``actuators/wheel.py``) and the run's meta."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from wbc_mujoco.actuators.thrusters import propellant_mass_kg
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["ThrusterMetrics", "WheelMetrics", "hardware_dict", "hardware_parts", "thruster_metrics", "wheel_metrics"]


@dataclass(frozen=True)
class ThrusterMetrics:
    """What the thrusters did over the run.

    Attributes:
        impulse_ns: total true impulse of every thruster [N s].
        propellant_kg: propellant used, sum of impulse_i / (Isp_i g0) [kg].
        firings: valve openings, all thrusters.
        on_time_s: commanded valve-open time, all thrusters [s].
        undelivered_peak_n: largest force the allocation could not deliver, |(f_x, f_y)|
            (|f| on a six-DOF bus) of the request minus the attainable [N].
    """

    impulse_ns: float
    propellant_kg: float
    firings: int
    on_time_s: float
    undelivered_peak_n: float

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def line(self) -> str:
        return (
            f"  thrusters: impulse {self.impulse_ns:.4g} N s, propellant {self.propellant_kg * 1e3:.4g} g,"
            f" {self.firings} firings, on {self.on_time_s:.4g} s, undelivered peak {self.undelivered_peak_n:.4g} N"
        )


@dataclass(frozen=True)
class WheelMetrics:
    """What the reaction wheel (or a six-DOF bus's set) did over the run.

    Attributes:
        speed_peak_rad_s: largest |speed| relative to the bus [rad/s] (of any wheel).
        momentum_final_nms: the rotor's absolute spin momentum at the end [N m s]; of a set,
            the most loaded wheel's (the largest in magnitude, with its sign).
        saturated_s: time the motors could not give the torque asked (torque or speed limit) [s].
    """

    speed_peak_rad_s: float
    momentum_final_nms: float
    saturated_s: float

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def line(self) -> str:
        return (
            f"  wheel: peak speed {self.speed_peak_rad_s:.4g} rad/s,"
            f" final momentum {self.momentum_final_nms:.4g} N m s, saturated {self.saturated_s:.4g} s"
        )


def thruster_metrics(traj: Trajectory) -> ThrusterMetrics | None:
    """The thrusters' metrics, or None for a run without thrusters."""
    if "thruster_impulse_ns" not in traj.truth:
        return None
    impulse = traj.truth["thruster_impulse_ns"][-1]
    isp = np.array([t["isp_s"] for t in traj.meta["thrusters"]])
    forces = len(traj.meta["thrusters"][0]["position_m"])  # 2 in the plane, 3 in 6-DOF
    undelivered = np.linalg.norm(traj.truth["thrust_undelivered"][:, :forces], axis=1)
    return ThrusterMetrics(
        impulse_ns=float(impulse.sum()),
        propellant_kg=float(propellant_mass_kg(impulse, isp).sum()),
        firings=int(round(float(traj.truth["thruster_firings"][-1].sum()))),
        on_time_s=float(traj.truth["thruster_on_s"][-1].sum()),
        undelivered_peak_n=float(undelivered.max(initial=0.0)),
    )


def _most_loaded(momentum: np.ndarray) -> float:
    """The one wheel's momentum, or a set's largest in magnitude (with its sign)."""
    flat = momentum.reshape(-1)
    return float(flat[int(np.argmax(np.abs(flat)))])


def wheel_metrics(traj: Trajectory) -> WheelMetrics | None:
    """The wheel's metrics, or None for a run without a wheel."""
    if "wheel_speed_rad_s" not in traj.truth:
        return None
    return WheelMetrics(
        speed_peak_rad_s=float(np.abs(traj.truth["wheel_speed_rad_s"]).max()),
        momentum_final_nms=_most_loaded(np.asarray(traj.truth["wheel_momentum_nms"][-1], dtype=float)),
        saturated_s=float(traj.truth["wheel_limited"][1:].sum() * traj.period_s),
    )


def hardware_dict(thrusters: ThrusterMetrics | None, wheel: WheelMetrics | None) -> dict[str, dict[str, Any]]:
    """The JSON's ``thrusters`` and ``wheel`` entries, those the run has."""
    out = {}
    if thrusters is not None:
        out["thrusters"] = thrusters.as_dict()
    if wheel is not None:
        out["wheel"] = wheel.as_dict()
    return out


def hardware_parts(d: dict[str, Any]) -> dict[str, Any]:
    """The ``thrusters`` and ``wheel`` arguments of a kind's metrics from its ``as_dict()``."""
    return {
        "thrusters": ThrusterMetrics(**d["thrusters"]) if "thrusters" in d else None,
        "wheel": WheelMetrics(**d["wheel"]) if "wheel" in d else None,
    }
