"""The JSON summary of a run and its short text table."""

from __future__ import annotations

from typing import Any

import mujoco

from wbc_mujoco.analysis.stability import StabilityResult
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["format_stability", "format_table", "run_record", "summarize"]


def run_record(scenario: Scenario, traj: Trajectory, wall_time_s: float) -> dict[str, Any]:
    """The summary's ``run``: what ran, how, whether it diverged, and its provenance."""
    return {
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
        "engine": traj.meta.get("engine", "python"),  # the loop that ran it (python, compiled)
    }


def summarize(
    scenario: Scenario, traj: Trajectory, stability: StabilityResult | None, wall_time_s: float
) -> dict[str, Any]:
    """``{"scenario", "stable", "max_growth_rate_per_s", "metrics", "stability", "run"}`` (see the README).

    A run that diverged has ``metrics`` null: numbers from a run cut short would mislead. A
    controller without a linear form has no analysis: ``stable`` and ``stability`` are null.
    """
    return {
        "scenario": scenario.id,
        "stable": None if stability is None else stability.stable,
        "max_growth_rate_per_s": None if stability is None else stability.max_growth_rate_per_s,
        "metrics": None if traj.diverged else scenario.plant_kind.metrics(traj).as_dict(),
        "stability": None if stability is None else stability.as_dict(),
        "run": run_record(scenario, traj, wall_time_s),
    }


def format_stability(st: dict[str, Any] | None) -> list[str]:
    if st is None:
        return ["  closed loop: not analysed (the controller has no linear form)"]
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
    if m is not None:
        lines += plant_kind(run["kind"]).metrics_from_dict(m).lines()
    lines += format_stability(summary["stability"])
    return "\n".join(lines)
