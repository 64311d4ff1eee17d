"""Typed metrics of a 1-D chain run (the JSON summary's ``metrics``).

Points: the actuator and every mass, each against its rest position moved by the final
reference, with its rise time, and settling against 2 % of the largest move (a chain has no
attitude: ``analysis/settling.py``); the interface force f0, the force the actuator exerts on the
chain through the first spring, for every actuator (the kinematic one included): int f0 dt
(the chain's momentum, zero at rest), its peak |f0| and int |f0| dt; the peak and impulse of
the motor's commanded force (none for the kinematic actuator, which has no motor: its
command is a position); the final and peak energy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbc_mujoco.analysis.metrics import PointMetrics, move, point_metrics, point_rows, rise_time
from wbc_mujoco.analysis.settling import Settling, band_of, run_settling
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["ChainMetrics", "chain_metrics"]


@dataclass(frozen=True)
class ChainMetrics:
    """Everything ``wbc-mujoco run`` reports of a chain run.

    Attributes:
        points: ``actuator``, ``m1``, ``m2``, ... against their targets.
        rise_time_s: 10-90 % rise time of each point (None if it never gets there).
        f0_impulse_ns: int f0 dt at the end (trapezoidal over the samples).
        f0_peak_n, f0_abs_impulse_ns: max |f0| over the samples and int |f0| dt (trapezoidal):
            the force the actuator, motor or kinematic, exerts on the chain.
        force_peak_n, force_impulse_ns: of |the motor's commanded force| (None for the
            ideal actuator, which has no motor).
        energy_final_j, energy_peak_j: mechanical energy at the end, and its peak.
        settling: the run's settling against 2 % of the largest move.
    """

    points: dict[str, PointMetrics]
    rise_time_s: dict[str, float | None]
    f0_impulse_ns: float
    f0_peak_n: float
    f0_abs_impulse_ns: float
    force_peak_n: float | None
    force_impulse_ns: float | None
    energy_final_j: float
    energy_peak_j: float
    settling: Settling

    def hardware(self) -> dict[str, dict[str, Any]]:
        """A chain has no hardware models: nothing."""
        return {}

    @property
    def furthest(self) -> list[str]:
        """The last mass of the chain."""
        return list(self.points)[-1:]

    @property
    def settling_time_s(self) -> float | None:
        """The run's settling time: the latest over the actuator and every mass."""
        return self.settling.time_s

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name, p in self.points.items():
            out[name] = {**p.as_dict("m"), "rise_time_s": self.rise_time_s[name]}
        out.update(
            settling_time_s=self.settling_time_s,
            f0_impulse_ns=self.f0_impulse_ns,
            f0_peak_n=self.f0_peak_n,
            f0_abs_impulse_ns=self.f0_abs_impulse_ns,
            force_peak_n=self.force_peak_n,
            force_impulse_ns=self.force_impulse_ns,
            energy_final_j=self.energy_final_j,
            energy_peak_j=self.energy_peak_j,
        )
        out.update(self.settling.as_dict())
        return out

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ChainMetrics:
        names = [k for k, v in d.items() if isinstance(v, dict)]
        return cls(
            points={n: PointMetrics.from_dict(d[n], "m") for n in names},
            rise_time_s={n: d[n]["rise_time_s"] for n in names},
            f0_impulse_ns=d["f0_impulse_ns"],
            f0_peak_n=d["f0_peak_n"],
            f0_abs_impulse_ns=d["f0_abs_impulse_ns"],
            force_peak_n=d["force_peak_n"],
            force_impulse_ns=d["force_impulse_ns"],
            energy_final_j=d["energy_final_j"],
            energy_peak_j=d["energy_peak_j"],
            settling=Settling.from_dict(d),
        )

    def lines(self) -> list[str]:
        """The text table of ``wbc-mujoco run``."""
        force = (
            ""
            if self.force_peak_n is None
            else f"force peak {self.force_peak_n:.3f} N, impulse {self.force_impulse_ns:.3f} N s; "
        )
        return [
            *point_rows(self.points, self.rise_time_s),
            self.settling.line("every point"),
            f"  {force}f0 on the chain: peak {self.f0_peak_n:.3f} N, int |f0| dt {self.f0_abs_impulse_ns:.3f} N s,"
            f" int f0 dt {self.f0_impulse_ns:+.3g} N s; final energy {self.energy_final_j:.3g} J",
        ]


def chain_metrics(traj: Trajectory) -> ChainMetrics:
    """Metrics of a 1-D chain run: the actuator and every mass, the f0 impulse, effort."""
    t = traj.time_s
    r_final = float(traj.reference[-1, 0])
    rest = [0.0, *traj.meta["rest_x"]]
    paths = {
        "actuator": traj.truth["actuator_x"],
        **{f"m{i + 1}": traj.truth["mass_x"][:, i] for i in range(traj.truth["mass_x"].shape[1])},
    }
    targets = {name: np.array([x_rest + r_final]) for name, x_rest in zip(paths, rest, strict=True)}
    band = band_of(move(p, targets[name]) for name, p in paths.items())
    points = {name: point_metrics(t, p, targets[name], band=band) for name, p in paths.items()}
    rise = {name: rise_time(t, p, targets[name]) for name, p in paths.items()}
    f0 = traj.interface[:, 0]
    trapezoid = 0.5 * traj.period_s
    force_peak = force_impulse = None
    if not traj.meta.get("ideal_actuator"):
        force = np.abs(traj.command[:, 0])
        force_peak = float(force.max(initial=0.0))
        force_impulse = float(force.sum() * traj.period_s)
    return ChainMetrics(
        points=points,
        rise_time_s=rise,
        f0_impulse_ns=float(np.sum(0.5 * (f0[1:] + f0[:-1])) * traj.period_s),
        f0_peak_n=float(np.abs(f0).max(initial=0.0)),
        f0_abs_impulse_ns=float(np.sum(np.abs(f0[1:]) + np.abs(f0[:-1])) * trapezoid),
        force_peak_n=force_peak,
        force_impulse_ns=force_impulse,
        energy_final_j=float(traj.truth["energy_j"][-1]),
        energy_peak_j=float(traj.truth["energy_j"].max()),
        settling=run_settling([p.settling_time_s for p in points.values()], band_m=band, band_rad=None, time_s=t),
    )
