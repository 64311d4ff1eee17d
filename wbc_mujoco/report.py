"""``wbc-mujoco report``: every scenario run and analysed, beside the paper's claims.

Writes a Markdown report (and a JSON twin) with, per scenario, the core metrics, the
stability result and each testable claim of the paper marked *holds* / *does not hold*,
plus the thresholds the paper talks about (the PID mass ratio where instability starts,
the k0 beyond which force WBC goes unstable) found by bisection on the eigen-analysis.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.controller_specs import ChainForceWbcSpec
from wbc_mujoco.io import atomic_write_text, write_json
from wbc_mujoco.metrics import run_metrics
from wbc_mujoco.runner import Progress
from wbc_mujoco.scenario import Scenario, load_scenario, scenario_files
from wbc_mujoco.simulate import run_scenario
from wbc_mujoco.stability import StabilityResult, analyse
from wbc_mujoco.trajectory import Trajectory

TARGET_TOLERANCE_M: Final = 5e-3
BISECTION_STEPS: Final = 30
FIGURES_DIR: Final = "figures"


@dataclass(frozen=True)
class Verdict:
    claim: str
    paper: str
    ours: str
    holds: bool


@dataclass(frozen=True)
class Row:
    scenario: Scenario
    metrics: dict[str, Any]
    stability: StabilityResult
    diverged_at_s: float | None
    wall_time_s: float
    verdicts: tuple[Verdict, ...]


def _points(scenario: Scenario, metrics: dict[str, Any]) -> tuple[list[str], list[str]]:
    """(all points, furthest points) of a run."""
    if scenario.kind == "chain":
        names = [k for k in metrics if isinstance(metrics[k], dict)]
        return names, names[-1:]
    return ["bus", *[k for k in ("tip_left", "tip_right") if k in metrics]], [
        k for k in ("tip_left", "tip_right") if k in metrics
    ]


def _settles(metrics: dict[str, Any], names: list[str]) -> bool:
    return all(
        metrics[n]["final_error_m"] <= TARGET_TOLERANCE_M and metrics[n]["settling_time_s"] is not None for n in names
    )


def verdicts(
    scenario: Scenario, metrics: dict[str, Any], stability: StabilityResult, diverged: bool
) -> tuple[Verdict, ...]:
    """Each testable claim of the scenario's [paper] table against our results."""
    claim = scenario.paper
    names, furthest = _points(scenario, metrics)
    out = []
    ours_stable = stability.stable and not diverged
    if claim.stable is not None:
        out.append(
            Verdict(
                "stable",
                str(claim.stable).lower(),
                f"{str(ours_stable).lower()} (max growth {stability.max_growth_rate_per_s:+.3g} 1/s)",
                ours_stable == claim.stable,
            )
        )
    if claim.settles is not None:
        worst = max(metrics[n]["final_error_m"] for n in names)
        settled = _settles(metrics, names)
        out.append(
            Verdict(
                "settles at target",
                str(claim.settles).lower(),
                f"{str(settled).lower()} (largest final error {worst * 1e3:.3g} mm)",
                settled == claim.settles,
            )
        )
    if claim.settling_time_max_s is not None:
        times = [metrics[n]["settling_time_s"] for n in furthest]
        worst_t = math.inf if any(t is None for t in times) else max(times)
        out.append(
            Verdict(
                "furthest points settle within",
                f"{claim.settling_time_max_s:g} s",
                f"{worst_t:.3g} s",
                worst_t <= claim.settling_time_max_s,
            )
        )
    if claim.attitude_error_max_rad is not None and "attitude" in metrics:
        err = abs(metrics["attitude"]["final_error_rad"])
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
    stable_low = analyse(make(low)).stable
    if stable_low == analyse(make(high)).stable:
        return None
    for _ in range(BISECTION_STEPS):
        mid = math.sqrt(low * high)
        if analyse(make(mid)).stable == stable_low:
            low = mid
        else:
            high = mid
    return math.sqrt(low * high)


def with_actuator_mass(base: Scenario, m0: float) -> Scenario:
    assert base.chain is not None
    return dataclasses.replace(base, chain=dataclasses.replace(base.chain, actuator_mass_kg=m0))


def with_k0(base: Scenario, k0: float) -> Scenario:
    assert isinstance(base.controller, ChainForceWbcSpec)
    return dataclasses.replace(base, controller=dataclasses.replace(base.controller, k0_n_per_m=k0))


def run_all(
    scenarios_dir: str | Path,
    progress: Progress | None = None,
    on_run: Callable[[Scenario, Trajectory], None] | None = None,
) -> list[Row]:
    """Run and analyse every scenario; on_run(scenario, trajectory) sees each run as it ends."""
    files = scenario_files(scenarios_dir)
    rows = []
    for i, path in enumerate(files):
        scenario = load_scenario(path)
        start = time.perf_counter()
        traj = run_scenario(scenario, allow_divergence=True)
        stability = analyse(scenario)
        metrics = run_metrics(traj)
        if on_run is not None:
            on_run(scenario, traj)
        rows.append(
            Row(
                scenario,
                metrics,
                stability,
                traj.diverged_at_s,
                time.perf_counter() - start,
                verdicts(scenario, metrics, stability, traj.diverged),
            )
        )
        if progress is not None:
            progress((i + 1) / len(files))
    return rows


def _mm(x: float | None) -> str:
    return "-" if x is None else f"{x * 1e3:.3g}"


def _s(x: float | None) -> str:
    return "never" if x is None else f"{x:.3g}"


def _summary_line(row: Row) -> str:
    sc, m = row.scenario, row.metrics
    names, furthest = _points(sc, m)
    worst = max(m[n]["final_error_m"] for n in names)
    settle = [m[n]["settling_time_s"] for n in furthest]
    settle_s = "never" if any(t is None for t in settle) else f"{max(settle):.3g}"
    overshoot = max((m[n]["overshoot_pct"] or 0.0) for n in names)
    attitude = f"{m['attitude']['final_error_rad'] * 1e3:+.3g}" if "attitude" in m else "-"
    st = row.stability
    stable = ("yes" if st.stable else "**no**") + f" ({st.max_growth_rate_per_s:+.2g})"
    if row.diverged_at_s is not None:
        stable += f", diverged at {row.diverged_at_s:.3g} s"
    verdict = "n/a" if not row.verdicts else ("holds" if all(v.holds for v in row.verdicts) else "**does not hold**")
    return (
        f"| {sc.id} | {sc.paper.figure or '-'} | {stable} | {worst * 1e3:.3g} | {settle_s} | {overshoot:.3g} | "
        f"{attitude} | {verdict} |"
    )


def render(rows: list[Row], thresholds: dict[str, float | None], figures: list[tuple[str, str]] | None = None) -> str:
    """The Markdown report; figures are (caption, link relative to the report) pairs."""
    lines = [
        "# wbc-mujoco: the paper's cases",
        "",
        "Every scenario in `scenarios/`, run headless and analysed (`wbc-mujoco report`). "
        "Stable: eigen-analysis of the linearised closed loop at the target (max growth rate, 1/s). "
        "Final error: the largest over the bus/actuator and the tips/masses (mm). "
        "Settling: 2 % settling time of the furthest points (s). Attitude: final attitude error (mrad).",
        "",
        "| scenario | paper | stable (max growth 1/s) | final error mm | settling s | overshoot % | "
        "attitude mrad | paper's claim |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [_summary_line(r) for r in rows]
    lines += ["", "## The paper's claims, case by case", ""]
    for r in rows:
        if not r.scenario.paper.claim:
            continue
        lines.append(f'- **{r.scenario.id}** ({r.scenario.paper.figure}): "{r.scenario.paper.claim}"')
        for v in r.verdicts:
            mark = "holds" if v.holds else "**does not hold**"
            lines.append(f"  - {v.claim}: paper {v.paper}, ours {v.ours}: {mark}")
    lines += ["", "## Thresholds (bisection on the eigen-analysis)", ""]
    pid = thresholds.get("pid_m0_kg")
    lines.append(
        "- Classic WBC with the PID tuned for a 1 kg actuator (Fig. 3): unstable above "
        f"m0 = {pid:.3g} kg (mass ratio m0/m1 = {pid:.3g})"
        if pid
        else "- Classic WBC with the fixed-tuning PID (Fig. 3): no stability change found for m0 in [1, 100] kg"
    )
    retuned = thresholds.get("pid_retuned_m0_kg")
    lines.append(
        "- The same with the PID re-tuned for m0: "
        + (f"unstable above m0 = {retuned:.3g} kg" if retuned else "stable for every m0 in [1, 100] kg")
    )
    k0 = thresholds.get("force_wbc_k0_n_per_m")
    lines.append(
        "- Force WBC, m0 = 50 kg, Zc = 0.5 sqrt(k0 m0), Z0 = sqrt(k1 m1) (Fig. 5): "
        + (f"unstable above k0 = {k0:.4g} N/m" if k0 else "stable for every k0 in [10, 500] N/m")
    )
    lines += [
        "",
        "## Force WBC: the k0 and m0 sweeps (chain, 1 m over 2 s)",
        "",
        "| scenario | actuator rise 10-90 % s | m2 overshoot % | m2 settling s | peak force N |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        if r.scenario.id.startswith(("fig05", "fig06", "fig07", "fig01")):
            m = r.metrics
            force = "-" if m["force_peak_n"] is None else f"{m['force_peak_n']:.3g}"
            lines.append(
                f"| {r.scenario.id} | {_s(m['actuator']['rise_time_s'])} | {m['m2']['overshoot_pct']:.3g} | "
                f"{_s(m['m2']['settling_time_s'])} | {force} |"
            )
    lines += [
        "",
        "## Moment axis: final attitude error (mrad)",
        "",
        "M0 about the system mass centre (the paper), about the bus centre, and (not in the paper) with the "
        "thrust's moment about the mass centre added to the torque integral.",
        "",
        "| case | M0 about mass centre | M0 about bus centre | + thrust moment in the torque integral |",
        "|---|---|---|---|",
    ]
    by_id = {r.scenario.id: r for r in rows}
    for r in rows:
        twins = [by_id.get(f"{r.scenario.id}{suffix}") for suffix in ("_bus_axis", "_com_torque")]
        if any(twins):
            cells = [f"{t.metrics['attitude']['final_error_rad'] * 1e3:+.4g}" if t else "-" for t in (r, *twins)]
            lines.append(f"| {r.scenario.id} | " + " | ".join(cells) + " |")
    if figures:
        lines += ["", "## Figures", ""]
        for caption, link in figures:
            lines += [f"### {caption}", "", f"![{caption}]({link})", ""]
    lines += ["", f"Wall time: {sum(r.wall_time_s for r in rows):.0f} s for {len(rows)} scenarios.", ""]
    return "\n".join(lines)


def compute_thresholds(rows: list[Row]) -> dict[str, float | None]:
    by_id = {r.scenario.id: r.scenario for r in rows}
    out: dict[str, float | None] = {}
    if "fig03_pid_subcontroller_m0_1" in by_id:
        base = by_id["fig03_pid_subcontroller_m0_1"]
        out["pid_m0_kg"] = threshold(lambda m: with_actuator_mass(base, m), 1.0, 100.0)
    if "fig03_pid_retuned_m0_1" in by_id:
        base = by_id["fig03_pid_retuned_m0_1"]

        def retuned(m: float) -> Scenario:
            spec = dataclasses.replace(base.controller, tuning_mass_kg=m)  # type: ignore[type-var]
            return dataclasses.replace(with_actuator_mass(base, m), controller=spec)

        out["pid_retuned_m0_kg"] = threshold(retuned, 1.0, 100.0)
    if "fig05_force_wbc_k0_10" in by_id:
        base = by_id["fig05_force_wbc_k0_10"]
        out["force_wbc_k0_n_per_m"] = threshold(lambda k: with_k0(base, k), 10.0, 500.0)
    return out


def write_report(
    scenarios_dir: str | Path, out: str | Path, progress: Progress | None = None, figures: bool = True
) -> Path:
    """Run every scenario, write ``out`` (Markdown) and ``out`` with ``.json`` beside it.

    With ``figures`` the PNG figures go to ``figures/`` beside ``out`` and are embedded.
    """
    out = Path(out)
    collector = None
    if figures:
        from wbc_mujoco.figures import ReportFigures  # matplotlib only when figures are asked for

        collector = ReportFigures(out.parent / FIGURES_DIR)
    rows = run_all(scenarios_dir, progress, on_run=None if collector is None else collector.add)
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
                    "max_growth_rate_per_s": r.stability.max_growth_rate_per_s,
                    "diverged_at_s": r.diverged_at_s,
                    "metrics": r.metrics,
                    "claims": [dataclasses.asdict(v) for v in r.verdicts],
                }
                for r in rows
            ],
            "figures": [{"caption": caption, "path": link} for caption, link in links],
        },
    )
    return atomic_write_text(out, render(rows, thresholds, links))
