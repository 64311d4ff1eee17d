"""``wbc-mujoco report``: every scenario of a folder run and analysed, beside the paper's claims.

Writes a Markdown report (and a JSON twin) with, per scenario, the core metrics, the
stability verdict and each testable claim of the paper marked *holds* / *does not hold*,
plus the thresholds the paper talks about (the PID mass ratio where instability starts,
the k0 beyond which force WBC goes unstable) found by bisection on the eigen-analysis.
What the report knows of each case — its claims, its thresholds, the tables it belongs
to — is data in the scenario files (``[paper]``, ``[paper.threshold]``), not code; a
section whose scenarios are not in the folder is left out (``report_render.py``).

Scenarios are taken in natural order (``fig05_force_wbc_k0_50`` before ``..._k0_100``). A
run that diverged has no metrics (numbers from a run cut short would mislead): the report
says when and why it diverged.
"""

from __future__ import annotations

import dataclasses
import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Final

from wbc_mujoco.analysis.stability import StabilityResult, analyse
from wbc_mujoco.analysis.verdict import stability_word
from wbc_mujoco.config.claims import DEFAULT_TARGET_TOLERANCE_M, Threshold
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario, scenario_files
from wbc_mujoco.io import atomic_write_text, write_json
from wbc_mujoco.plants.base import Metrics
from wbc_mujoco.sim.loop import Progress
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.studies.report_render import render

__all__ = [
    "Row",
    "Verdict",
    "compute_thresholds",
    "natural_key",
    "render",
    "run_all",
    "threshold",
    "verdicts",
    "write_report",
]

TARGET_TOLERANCE_M: Final = DEFAULT_TARGET_TOLERANCE_M
BISECTION_STEPS: Final = 30
FIGURES_DIR: Final = "figures"


@dataclass(frozen=True)
class Verdict:
    """One testable claim of the paper against our result."""

    claim: str
    paper: str
    ours: str
    holds: bool


@dataclass(frozen=True)
class Row:
    """One scenario's run and analysis. ``metrics`` is None for a run that diverged."""

    scenario: Scenario
    metrics: Metrics | None
    stability: StabilityResult
    diverged_at_s: float | None
    divergence: str
    wall_time_s: float
    verdicts: tuple[Verdict, ...]


def natural_key(name: str) -> list[tuple[int, str]]:
    """Sort key that compares the numbers inside a name as numbers (k0_50 before k0_100)."""
    return [(0, part) if not part.isdigit() else (1, f"{int(part):020d}") for part in re.split(r"(\d+)", name)]


def _settles(metrics: Metrics, names: list[str]) -> bool:
    points = metrics.points  # type: ignore[attr-defined]
    return all(points[n].final_error <= TARGET_TOLERANCE_M and points[n].settling_time_s is not None for n in names)


def verdicts(
    scenario: Scenario, metrics: Metrics | None, stability: StabilityResult, diverged: bool
) -> tuple[Verdict, ...]:
    """Each testable claim of the scenario's [paper] table against our results (a run that
    diverged settles nowhere: its settling claims do not hold, from no numbers)."""
    claim = scenario.paper
    out = []
    ours_stable = stability.stable and not diverged
    if claim.stable is not None:
        judged = f"{stability.verdict}, " if stability.verdict else ""
        out.append(
            Verdict(
                "stable",
                str(claim.stable).lower(),
                f"{str(ours_stable).lower()} ({judged}max growth {stability.max_growth_rate_per_s:+.3g} 1/s)",
                ours_stable == claim.stable,
            )
        )
    points = None if metrics is None or diverged else metrics.points  # type: ignore[attr-defined]
    if claim.settles is not None:
        if points is None:
            out.append(Verdict("settles at target", str(claim.settles).lower(), "false (diverged)", not claim.settles))
        else:
            worst = max(p.final_error for p in points.values())
            settled = _settles(metrics, list(points))  # type: ignore[arg-type]
            text = f"{str(settled).lower()} (largest final error {worst * 1e3:.3g} mm)"
            out.append(Verdict("settles at target", str(claim.settles).lower(), text, settled == claim.settles))
    if claim.settling_time_max_s is not None:
        bound = f"{claim.settling_time_max_s:g} s"
        if points is None:
            out.append(Verdict("furthest points settle within", bound, "never (diverged)", False))
        else:
            times = [points[n].settling_time_s for n in metrics.furthest]  # type: ignore[union-attr]
            worst_t = math.inf if any(t is None for t in times) else max(times)
            text = f"{worst_t:.3g} s ({', '.join(metrics.furthest)})"  # type: ignore[union-attr]
            out.append(Verdict("furthest points settle within", bound, text, worst_t <= claim.settling_time_max_s))
    attitude = None if points is None else getattr(metrics, "attitude", None)
    if claim.attitude_error_max_rad is not None and attitude is not None:
        err = abs(attitude.final_error_rad)
        out.append(
            Verdict(
                "final attitude error below",
                f"{claim.attitude_error_max_rad:g} rad",
                f"{err:.3g} rad",
                err <= claim.attitude_error_max_rad,
            )
        )
    return tuple(out)


def threshold(make: Callable[[float], Scenario], low: float, high: float) -> float | None:
    """The parameter value in [low, high] where the closed loop turns unstable (bisection on
    the eigen-analysis), or None if it is stable at low and high alike or unstable at both."""
    stable_low = analyse(make(low), verdict=False).stable  # type: ignore[union-attr]
    if stable_low == analyse(make(high), verdict=False).stable:  # type: ignore[union-attr]
        return None
    for _ in range(BISECTION_STEPS):
        mid = math.sqrt(low * high)
        if analyse(make(mid), verdict=False).stable == stable_low:  # type: ignore[union-attr]
            low = mid
        else:
            high = mid
    return math.sqrt(low * high)


def moved(base: Scenario, spec: Threshold, value: float) -> Scenario:
    """base with every parameter of the threshold set to value."""
    return apply_parameters(base, dict.fromkeys(spec.parameters, value))


def _case_line(i: int, n: int, row: Row) -> str:
    st = row.stability
    state = f"{stability_word(st.verdict, st.max_growth_rate_per_s)}, max growth {st.max_growth_rate_per_s:+.3g} 1/s"
    if row.diverged_at_s is not None:
        state += f", diverged at {row.diverged_at_s:.4g} s"
    return f"report [{i}/{n}] {row.scenario.id}: {state} ({row.wall_time_s:.1f} s)"


def run_all(
    scenarios_dir: str | Path,
    progress: Progress | None = None,
    on_run: Callable[[Scenario, Trajectory], None] | None = None,
    log: Callable[[str], None] | None = None,
) -> list[Row]:
    """Run and analyse every scenario (natural order); on_run(scenario, trajectory) sees each
    run as it ends, log gets one line per case."""
    files = sorted(scenario_files(scenarios_dir), key=lambda p: natural_key(p.stem))
    rows = []
    for i, path in enumerate(files):
        scenario = load_scenario(path)
        start = time.perf_counter()
        traj = run_scenario(scenario, allow_divergence=True)
        stability = analyse(scenario)
        assert stability is not None, f"{scenario.id}: the report needs controllers with a linear form"
        metrics = None if traj.diverged else scenario.plant_kind.metrics(traj)
        if on_run is not None:
            on_run(scenario, traj)
        why = f"{traj.divergence_reason} [{traj.divergence_quantity}]" if traj.diverged else ""
        row = Row(
            scenario,
            metrics,
            stability,
            traj.diverged_at_s,
            why,
            time.perf_counter() - start,
            verdicts(scenario, metrics, stability, traj.diverged),
        )
        rows.append(row)
        if progress is not None:
            progress((i + 1) / len(files))
        if log is not None:
            log(_case_line(i + 1, len(files), row))
    return rows


def compute_thresholds(rows: list[Row]) -> dict[str, float | None]:
    """Each ``[paper.threshold]`` of the scenarios, by bisection from that scenario."""
    out: dict[str, float | None] = {}
    for r in rows:
        spec = r.scenario.paper.threshold
        if spec is not None:
            base = r.scenario
            out[spec.name] = threshold(lambda v, base=base, spec=spec: moved(base, spec, v), spec.low, spec.high)
    return out


def write_report(
    scenarios_dir: str | Path,
    out: str | Path,
    progress: Progress | None = None,
    figures: bool = True,
    log: Callable[[str], None] | None = None,
) -> Path:
    """Run every scenario, write ``out`` (Markdown) and ``out`` with ``.json`` beside it.

    With ``figures`` the PNG figures go to ``figures/`` beside ``out`` and are embedded.
    """
    out = Path(out)
    collector = None
    if figures:
        from wbc_mujoco.sinks.family_figures import ReportFigures  # matplotlib only when figures are asked for

        collector = ReportFigures(out.parent / FIGURES_DIR)
    rows = run_all(scenarios_dir, progress, on_run=None if collector is None else collector.add, log=log)
    written = collector.finish() if collector is not None else []
    links = [(caption, path.relative_to(out.parent).as_posix()) for caption, path in written]
    thresholds = compute_thresholds(rows)
    write_json(
        out.with_suffix(".json"),
        {
            "thresholds": thresholds,
            "scenarios": [
                {
                    "scenario": r.scenario.id,
                    "stable": r.stability.stable,
                    "verdict": r.stability.verdict,
                    "max_growth_rate_per_s": r.stability.max_growth_rate_per_s,
                    "growth_rate_error_per_s": r.stability.growth_rate_error_per_s,
                    "diverged_at_s": r.diverged_at_s,
                    "divergence": r.divergence or None,
                    "metrics": None if r.metrics is None else r.metrics.as_dict(),
                    "claims": [dataclasses.asdict(v) for v in r.verdicts],
                }
                for r in rows
            ],
            "figures": [{"caption": caption, "path": link} for caption, link in links],
        },
    )
    return atomic_write_text(out, render(rows, thresholds, links, Path(scenarios_dir).as_posix()))
