"""The JSON summary of a run and its short text table."""

from __future__ import annotations

from typing import Any

import mujoco

from wbc_mujoco.metrics import run_metrics
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.stability import StabilityResult
from wbc_mujoco.trajectory import Trajectory


def summarize(scenario: Scenario, traj: Trajectory, stability: StabilityResult, wall_time_s: float) -> dict[str, Any]:
    """``{"scenario", "stable", "max_growth_rate_per_s", "metrics", "stability", "run"}`` (see the README).

    A run that diverged has ``metrics`` null: numbers from a run cut short would mislead.
    """
    return {
        "scenario": scenario.id,
        "stable": stability.stable,
        "max_growth_rate_per_s": stability.max_growth_rate_per_s,
        "metrics": None if traj.diverged else run_metrics(traj),
        "stability": stability.as_dict(),
        "run": {
            "title": scenario.title,
            "kind": scenario.kind,
            "horizon_s": scenario.horizon_s,
            "simulated_s": float(traj.time_s[-1]),
            "timestep_s": scenario.simulation.timestep_s,
            "integrator": scenario.simulation.integrator,
            "control_period_s": traj.period_s,
            "diverged": traj.diverged,
            "diverged_at_s": traj.diverged_at_s,
            "divergence_reason": traj.divergence_reason or None,
            "divergence_quantity": traj.divergence_quantity or None,
            "mujoco_warnings": traj.warnings,
            "trajectory_sha256": traj.digest(),
            "wall_time_s": wall_time_s,
            "mujoco_version": mujoco.__version__,
        },
    }


def _fmt(value: float | None, scale: float = 1.0, digits: int = 3, unit: str = "") -> str:
    if value is None:
        return "never" if unit == "s" else "-"
    return f"{value * scale:.{digits}f}{(' ' + unit) if unit else ''}"


def _point_rows(m: dict[str, Any], names: list[str], rise: bool) -> list[str]:
    head = f"  {'point':<10} {'final error':>12} {'settling 2%':>12} {'overshoot':>10} {'residual':>12}"
    rows = [head + (f" {'rise 10-90%':>12}" if rise else "")]
    for name in names:
        p = m[name]
        row = (
            f"  {name:<10} {_fmt(p['final_error_m'], 1e3, 3, 'mm'):>12} {_fmt(p['settling_time_s'], 1, 3, 's'):>12}"
            f" {_fmt(p['overshoot_pct'], 1, 2, '%'):>10} {_fmt(p['residual_m'], 1e3, 4, 'mm'):>12}"
        )
        if rise:
            row += f" {_fmt(p['rise_time_s'], 1, 3, 's') if p['rise_time_s'] is not None else '-':>12}"
        rows.append(row)
    return rows


def format_stability(st: dict[str, Any]) -> list[str]:
    verdict = "stable" if st["stable"] else "UNSTABLE"
    lines = [
        f"  closed loop: {verdict}, max growth rate {st['max_growth_rate_per_s']:+.4g} 1/s "
        f"({st['n_states']} states, {st['invariants_removed']} exact invariants removed)"
    ]
    for mode in st["least_damped"][:3]:
        lines.append(f"    mode {mode['frequency_hz']:8.4f} Hz  growth {mode['growth_rate_per_s']:+.4g} 1/s")
    return lines


def format_table(summary: dict[str, Any]) -> str:
    """A few lines for the terminal."""
    m, run = summary["metrics"], summary["run"]
    lines = [
        f"{summary['scenario']}: {run['title']}",
        f"  {run['integrator']}, dt {run['timestep_s'] * 1e3:g} ms, {run['simulated_s']:g} s simulated"
        f" in {run['wall_time_s']:.1f} s wall",
    ]
    if run["diverged"]:
        lines.append(f"  DIVERGED at t = {run['diverged_at_s']:.4f} s: {run['divergence_reason']} (no metrics)")
    if m is None:
        pass
    elif run["kind"] == "chain":
        names = [k for k in m if isinstance(m[k], dict)]
        lines += _point_rows(m, names, rise=True)
        force = (
            ""
            if m["force_peak_n"] is None
            else f"force peak {m['force_peak_n']:.3f} N, impulse {m['force_impulse_ns']:.3f} N s; "
        )
        lines.append(f"  {force}int f0 dt {m['f0_impulse_ns']:+.3g} N s; final energy {m['energy_final_j']:.3g} J")
    else:
        lines += _point_rows(m, [n for n in ("bus", "tip_left", "tip_right") if n in m], rise=False)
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
        tr = m["tracking"]
        lines.append(
            f"  tracking |bus - r| until {tr['until_s']:g} s: RMS {tr['rms_m'] * 1e3:.1f} mm, "
            f"max {tr['max_m'] * 1e3:.1f} mm"
        )
    lines += format_stability(summary["stability"])
    return "\n".join(lines)
