"""The JSON summary of a run and its short text table."""

from __future__ import annotations

from typing import Any

import mujoco

from wbc_mujoco.metrics import spacecraft_metrics
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.trajectory import Trajectory


def summarize(scenario: Scenario, traj: Trajectory, wall_time_s: float) -> dict[str, Any]:
    """``{"scenario", "stable", "metrics", "run"}``; the layout is documented in the README."""
    return {
        "scenario": scenario.id,
        "stable": not traj.diverged,
        "metrics": spacecraft_metrics(traj),
        "run": {
            "title": scenario.title,
            "horizon_s": scenario.horizon_s,
            "simulated_s": float(traj.time_s[-1]),
            "timestep_s": scenario.simulation.timestep_s,
            "integrator": scenario.simulation.integrator,
            "control_period_s": traj.period_s,
            "diverged_at_s": traj.diverged_at_s,
            "divergence_reason": traj.divergence_reason or None,
            "wall_time_s": wall_time_s,
            "mujoco_version": mujoco.__version__,
        },
    }


def _fmt(value: float | None, scale: float = 1.0, digits: int = 3, unit: str = "") -> str:
    if value is None:
        return "never" if unit == "s" else "-"
    return f"{value * scale:.{digits}f}{(' ' + unit) if unit else ''}"


def format_table(summary: dict[str, Any]) -> str:
    """A few lines for the terminal."""
    m, run = summary["metrics"], summary["run"]
    lines = [
        f"{summary['scenario']}: {run['title']}",
        f"  {run['integrator']}, dt {run['timestep_s'] * 1e3:g} ms, {run['simulated_s']:g} s simulated"
        f" in {run['wall_time_s']:.1f} s wall",
    ]
    if not summary["stable"]:
        lines.append(f"  DIVERGED at t = {run['diverged_at_s']:.4f} s: {run['divergence_reason']}")
    lines.append(f"  {'point':<10} {'final error':>12} {'settling 2%':>12} {'overshoot':>10} {'residual':>12}")
    for name in ("bus", "tip_left", "tip_right"):
        if name in m:
            p = m[name]
            lines.append(
                f"  {name:<10} {_fmt(p['final_error_m'], 1e3, 3, 'mm'):>12} {_fmt(p['settling_time_s'], 1, 3, 's'):>12}"
                f" {_fmt(p['overshoot_pct'], 1, 2, '%'):>10} {_fmt(p['residual_m'], 1e3, 4, 'mm'):>12}"
            )
    a = m["attitude"]
    lines.append(
        f"  {'attitude':<10} {_fmt(a['final_error_rad'], 1e3, 3, 'mrad'):>12}"
        f" {_fmt(a['settling_time_s'], 1, 3, 's') if a['overshoot_pct'] is not None else '-':>12}"
        f" {_fmt(a['overshoot_pct'], 1, 2, '%'):>10} {_fmt(a['residual_rad'], 1e3, 4, 'mrad'):>12}"
        f"   peak |theta - ref| {_fmt(a['peak_deviation_rad'], 1e3, 3, 'mrad')}"
    )
    lines.append(
        f"  force peak {m['force_peak_n']:.2f} N, impulse {m['force_impulse_ns']:.2f} N s;"
        f" torque peak {m['torque_peak_nm']:.4g} N m, impulse {m['torque_impulse_nms']:.4g} N m s;"
        f" final energy {m['energy_final_j']:.3g} J"
    )
    return "\n".join(lines)
