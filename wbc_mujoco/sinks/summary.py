"""The JSON summary of a run and its short text table."""

from __future__ import annotations

from typing import Any

import mujoco

from wbc_mujoco.analysis.pointing import pointing_lines, run_pointing
from wbc_mujoco.analysis.rejection import rejection, rejection_lines
from wbc_mujoco.analysis.stability import StabilityResult
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.verdict_text import (
    TRANSIENT_NOTE,
    described_mode,
    is_unstable,
    marginal_reason,
    mode_text,
    verdict_line,
    verdict_word,
)

__all__ = ["controller_record", "format_stability", "format_table", "run_record", "summarize"]


def run_record(scenario: Scenario, traj: Trajectory, wall_time_s: float) -> dict[str, Any]:
    """The summary's ``run``: what ran, how, whether it diverged, and its provenance."""
    return {
        "title": scenario.title,
        "kind": scenario.kind,
        "horizon_s": scenario.horizon_s,
        # a run that diverged at its first sample recorded none: it simulated nothing
        "simulated_s": float(traj.time_s[-1]) if traj.time_s.size else 0.0,
        "timestep_s": scenario.simulation.timestep_s,
        "integrator": scenario.simulation.integrator,
        "control_period_s": traj.period_s,
        "computation_delay_s": scenario.simulation.computation_delay_s,
        "seed": scenario.simulation.seed,
        "diverged": traj.diverged,
        "diverged_at_s": traj.diverged_at_s,
        "divergence_reason": traj.divergence_reason or None,
        "divergence_quantity": traj.divergence_quantity or None,
        "mujoco_warnings": traj.warnings,
        "trajectory_sha256": traj.digest(),
        "wall_time_s": wall_time_s,
        "mujoco_version": mujoco.__version__,
        "engine": traj.meta.get("engine", "python"),  # the loop that ran it (python, compiled)
        "engine_note": traj.meta.get("engine_note") or None,  # why the Python loop ran where compiled was asked
    }


def controller_record(scenario: Scenario) -> dict[str, Any]:
    """The summary's ``controller``: its type and the gains and impedances it used."""
    spec = scenario.controller
    name = next((k for k, v in scenario.plant_kind.controllers.items() if isinstance(spec, v)), type(spec).__name__)
    describe = getattr(spec, "describe", None)
    return {"type": name, **(describe(scenario.plant) if describe is not None else {})}


def summarize(
    scenario: Scenario,
    traj: Trajectory,
    stability: StabilityResult | None,
    wall_time_s: float,
    warnings: list[str] | None = None,
    modes: list[dict[str, Any]] | None = None,
    controlled: dict[str, Any] | None = None,
    structurally_damped: bool | None = None,
) -> dict[str, Any]:
    """``{"scenario", "stable", "verdict", "settled", "verdict_line", "marginal_reason",
    "max_growth_rate_per_s", "metrics", "stability", "modes", "least_damped_controlled",
    "structurally_damped", "controller", "pointing", "run"}`` (docs/json_summary.md,
    docs/settling_and_verdicts.md; ``pointing``: the ECSS indices after the manoeuvre,
    ``analysis.pointing``, outside the regression baseline's record like ``modes``;
    ``disturbances``: each one's rejection, ``analysis.rejection``, None without them).

    ``verdict`` is the one word (stable, marginal, unstable); ``settled`` whether the run
    settled within its horizon (``analysis/settling.py``; null where it diverged);
    ``verdict_line`` the last line ``wbc-mujoco run`` prints, without its ``verdict: ``;
    ``marginal_reason`` the words of a marginal verdict (null otherwise).

    ``modes`` are the reported modes with the coordinates taking part
    (``analysis.participation.describe_modes``); a block of their own beside ``stability``,
    which stays the regression baseline's record (``tests/baseline.py``); ``controlled`` is
    the least-damped mode the controller damps (``analysis.damped.controlled_record``).

    A run that diverged has ``metrics`` null: numbers from a run cut short would mislead. A
    controller without a linear form has no analysis: ``stable``, ``verdict`` and
    ``stability`` are null.
    """
    st = None if stability is None else stability.as_dict()
    metrics = None if traj.diverged else scenario.plant_kind.metrics(traj).as_dict()
    run = {**run_record(scenario, traj, wall_time_s), "warnings": list(warnings or [])}
    word = verdict_word(st)
    reason = marginal_reason(st, modes, structurally_damped) if st is not None and word == "marginal" else ""
    line = verdict_line(st, modes, run, metrics=metrics, controlled=controlled, structurally_damped=structurally_damped)
    return {
        "scenario": scenario.id,
        "stable": None if stability is None else stability.stable,
        "verdict": word,
        "settled": None if metrics is None else metrics["settled"],
        "verdict_line": line.removeprefix("verdict: "),
        "marginal_reason": reason or None,
        "max_growth_rate_per_s": None if stability is None else stability.max_growth_rate_per_s,
        "metrics": metrics,
        "stability": st,
        "modes": modes,
        "least_damped_controlled": controlled,
        "structurally_damped": structurally_damped,
        "controller": controller_record(scenario),
        "pointing": run_pointing(scenario, traj, stability),
        "disturbances": rejection(scenario, traj),
        "run": run,
    }


def format_stability(
    st: dict[str, Any] | None, modes: list[dict[str, Any]] | None = None, controlled: dict[str, Any] | None = None
) -> list[str]:
    """The analysis's lines: the closed loop, its three least-damped modes (with the coordinates
    taking part where ``modes`` describes them) and, where judged, the three-way verdict."""
    if st is None:
        return ["  closed loop: not analysed (the controller has no linear form)"]
    word = verdict_word(st)
    shown = "UNSTABLE" if word == "unstable" else word
    lines = [
        f"  closed loop: {shown}, max growth rate {st['max_growth_rate_per_s']:+.4g} 1/s "
        f"({st['n_states']} states, {st['invariants_removed']} exact invariants removed)"
    ]
    for mode in st["least_damped"][:3]:
        described = described_mode(mode, modes)
        lines.append(
            f"    mode {mode['frequency_hz']:8.4f} Hz  growth {mode['growth_rate_per_s']:+.4g}{_judged(mode)}"
            f"{_zeta(mode)}{'' if described is None else mode_text(described)}"
        )
    if controlled is not None:
        settles = controlled.get("predicted_settling_s")
        lines.append(
            f"  least-damped mode the controller damps: {controlled['frequency_hz']:.4g} Hz, growth "
            f"{controlled['growth_rate_per_s']:+.4g} 1/s"
            + (f" (predicted settling {settles:.3g} s: ln 50 / |sigma|)" if settles is not None else " (it grows)")
        )
    if st.get("verdict") is not None:
        lines.append(f"  analysis: {st['verdict']}{_marginal(st['marginal'])}")
    return lines


def _zeta(mode: dict[str, Any]) -> str:
    return "" if mode.get("damping_ratio") is None else f", damping ratio {mode['damping_ratio']:.3g}"


def _numbers(values: Any) -> str:
    return ", ".join(f"{v:.4g}" for v in values) if isinstance(values, list) else f"{values:.4g}"


def _controller_line(c: dict[str, Any]) -> str:
    shown = [f"{k} {_numbers(c[k])}" for k in ("k0", "zc", "z0", "z", "kp", "ki", "kd") if k in c]
    derived = f" (derived from the plant: {', '.join(c['from_plant'])})" if c.get("from_plant") else ""
    units = f" [{c['units']}]" if "units" in c else ""
    return f"  controller {c['type']}: {'; '.join(shown)}{units}{derived}"


def _judged(mode: dict[str, Any]) -> str:
    """' +- error' and whether the bus sees the mode, where the verdict was judged."""
    if mode.get("growth_rate_error_per_s") is None:
        return " 1/s"
    seen = "" if mode.get("bus_sees") is None else ("" if mode["bus_sees"] else ", not seen by the bus")
    return f" +- {mode['growth_rate_error_per_s']:.2g} 1/s{seen}"


def _marginal(modes: list[dict[str, Any]]) -> str:
    """': N modes within their error of |z| = 1 (f1-f2 Hz), K not seen by the bus (...)'."""
    if not modes:
        return ""
    freqs = sorted(m["frequency_hz"] for m in modes)
    span = f"{freqs[0]:.3g} Hz" if len(freqs) == 1 else f"{freqs[0]:.3g}-{freqs[-1]:.3g} Hz"
    unseen = sorted(m["frequency_hz"] for m in modes if m.get("bus_sees") is False)
    text = f": {len(modes)} mode{'s' if len(modes) > 1 else ''} within the error of |z| = 1 ({span})"
    if unseen:
        text += f", {len(unseen)} not seen by the bus ({', '.join(f'{f:.3g}' for f in unseen)} Hz)"
    return text


def format_table(summary: dict[str, Any]) -> str:
    """A few lines for the terminal."""
    m, run = summary["metrics"], summary["run"]
    title = run["title"] if run["title"] != summary["scenario"] else ""
    lines = [
        f"{summary['scenario']}: {title}" if title else summary["scenario"],
        f"  {run['integrator']}, dt {run['timestep_s'] * 1e3:g} ms, {run['simulated_s']:g} s simulated"
        f" in {run['wall_time_s']:.1f} s wall",
    ]
    if run["diverged"]:
        lines.append(f"  DIVERGED at t = {run['diverged_at_s']:.4f} s: {run['divergence_reason']} (no metrics)")
    if m is not None:
        rows = plant_kind(run["kind"]).metrics_from_dict(m).lines()
        lines += [_noted(r) for r in rows] if is_unstable(summary["stability"]) else rows
    lines += pointing_lines(summary.get("pointing"))
    lines += rejection_lines(summary.get("disturbances"))
    if summary.get("controller"):
        lines.append(_controller_line(summary["controller"]))
    lines += format_stability(summary["stability"], summary.get("modes"), summary.get("least_damped_controlled"))
    lines.append(
        verdict_line(
            summary["stability"],
            summary.get("modes"),
            run,
            metrics=m,
            controlled=summary.get("least_damped_controlled"),
            structurally_damped=summary.get("structurally_damped"),
        )
    )
    return "\n".join(lines)


def _noted(row: str) -> str:
    """A metrics row that shows a settling time, with the note that the loop is unstable beside it."""
    return f"{row}  {TRANSIENT_NOTE}" if "settl" in row else row
