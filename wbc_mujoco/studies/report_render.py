"""The Markdown of ``wbc-mujoco report`` (``report.py`` runs the cases; this draws them).

Every section is drawn from the rows it is about and left out when the folder has none of
them: the claims (scenarios with a ``[paper] claim``), the thresholds (``[paper.threshold]``),
the force-WBC families (``table = "chain_sweeps"``) and the moment-axis table
(``table = "moment_axis"``). A run that diverged shows when and why, never numbers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from wbc_mujoco.analysis.stability import StabilityResult
from wbc_mujoco.analysis.verdict import stability_word

if TYPE_CHECKING:
    from wbc_mujoco.studies.report import Row

__all__ = ["claims_cell", "render", "verdict_cell"]


def _mm(x: float | None) -> str:
    return "-" if x is None else f"{x * 1e3:.3g}"


def _s(x: float | None) -> str:
    return "never" if x is None else f"{x:.3g}"


def verdict_cell(st: StabilityResult) -> str:
    """'stable (-0.33 ± 0.0034)', 'marginal (...; N not seen by the bus)', '**unstable** (...)'."""
    name = stability_word(st.verdict, st.max_growth_rate_per_s)
    error = "" if st.growth_rate_error_per_s is None else f" ± {st.growth_rate_error_per_s:.2g}"
    text = f"{name} ({st.max_growth_rate_per_s:+.2g}{error})"
    unseen = [m for m in st.marginal if m.bus_sees is False]
    if unseen:
        text += f", {len(unseen)} of {len(st.marginal)} marginal modes not seen by the bus"
    elif st.marginal:
        text += f", {len(st.marginal)} marginal mode{'s' if len(st.marginal) > 1 else ''}"
    return f"**{text}**" if name == "unstable" else text


def claims_cell(row: Row) -> str:
    """'holds (stable, settles at target)': the verdict and what was checked, or 'n/a'."""
    if not row.verdicts:
        return "n/a"
    failed = [v.claim for v in row.verdicts if not v.holds]
    if failed:
        return f"**does not hold** ({', '.join(failed)})"
    return f"holds ({', '.join(v.claim for v in row.verdicts)})"


def _summary_line(row: Row) -> str:
    sc, m = row.scenario, row.metrics
    stable = verdict_cell(row.stability)
    if m is None:
        when = "-" if row.diverged_at_s is None else f"{row.diverged_at_s:.3g} s"
        cells = f"{stable}; diverged at {when} | - | - | - | - | {claims_cell(row)}"
        return f"| {sc.id} | {sc.paper.figure or '-'} | {cells} |"
    points = m.points  # type: ignore[attr-defined]
    worst = max(p.final_error for p in points.values())
    overshoot = max((p.overshoot_pct or 0.0) for p in points.values())
    att = getattr(m, "attitude", None)
    attitude = f"{att.final_error_rad * 1e3:+.3g}" if att is not None else "-"
    return (
        f"| {sc.id} | {sc.paper.figure or '-'} | {stable} | {worst * 1e3:.3g} | {_s(m.settling_time_s)} | "
        f"{overshoot:.3g} | {attitude} | {claims_cell(row)} |"
    )


def _claims(rows: list[Row]) -> list[str]:
    with_claims = [r for r in rows if r.scenario.paper.claim]
    if not with_claims:
        return []
    lines = ["", "## The paper's claims, case by case", ""]
    for r in with_claims:
        lines.append(f'- **{r.scenario.id}** ({r.scenario.paper.figure}): "{r.scenario.paper.claim}"')
        checked = ", ".join(v.claim for v in r.verdicts) or "nothing (no testable part in [paper])"
        lines.append(f"  - checked: {checked}")
        if r.metrics is None and r.diverged_at_s is not None:
            lines.append(f"  - diverged at {r.diverged_at_s:.4g} s: {r.divergence} (no metrics)")
        for v in r.verdicts:
            mark = "holds" if v.holds else "**does not hold**"
            lines.append(f"  - {v.claim}: paper {v.paper}, ours {v.ours}: {mark}")
    return lines


def _thresholds(rows: list[Row], thresholds: dict[str, float | None]) -> list[str]:
    specs = [(r.scenario.id, r.scenario.paper.threshold) for r in rows if r.scenario.paper.threshold is not None]
    if not specs:
        return []
    lines = ["", "## Thresholds (bisection on the eigen-analysis)", ""]
    for sid, spec in specs:
        moved = ", ".join(spec.parameters)  # type: ignore[union-attr]
        lines.append(
            f"- {spec.line(thresholds.get(spec.name))} "  # type: ignore[union-attr]
            f"(from {sid}: {moved} moved, the closed loop analysed, not simulated)"
        )
    return lines


def _chain_sweeps(rows: list[Row]) -> list[str]:
    members = [r for r in rows if r.scenario.paper.table == "chain_sweeps"]
    if not members:
        return []
    lines = [
        "",
        "## Force WBC: the k0 and m0 sweeps (chain, 1 m over 2 s)",
        "",
        "| scenario | actuator rise 10-90 % s | m2 overshoot % | settling s | peak force N | peak f0 N |",
        "|---|---|---|---|---|---|",
    ]
    for r in members:
        m = r.metrics
        if m is None:
            lines.append(f"| {r.scenario.id} | diverged at {_s(r.diverged_at_s)} s | - | - | - | - |")
            continue
        force = "-" if m.force_peak_n is None else f"{m.force_peak_n:.3g}"  # type: ignore[attr-defined]
        m2 = m.points["m2"]  # type: ignore[attr-defined]
        lines.append(
            f"| {r.scenario.id} | {_s(m.rise_time_s['actuator'])} | {m2.overshoot_pct:.3g} | "  # type: ignore[attr-defined]
            f"{_s(m.settling_time_s)} | {force} | {m.f0_peak_n:.3g} |"  # type: ignore[attr-defined]
        )
    return lines


def _moment_axis(rows: list[Row]) -> list[str]:
    """Final attitude error (mrad) of each case and its variants (``[paper] variant_of``)."""
    members = [r for r in rows if r.scenario.paper.table == "moment_axis"]
    bases = [r for r in members if not r.scenario.paper.variant_of]
    if not bases:
        return []
    columns: list[str] = []
    for r in members:
        if r.scenario.paper.variant and r.scenario.paper.variant not in columns:
            columns.append(r.scenario.paper.variant)
    lines = [
        "",
        "## Moment axis: final attitude error (mrad)",
        "",
        "M0 about the system mass centre (the paper), about the bus centre, and (not in the paper) with the "
        "thrust's moment about the mass centre added to the torque integral.",
        "",
        "| case | " + " | ".join(columns) + " |",
        "|" + "---|" * (len(columns) + 1),
    ]
    for base in bases:
        cells = {base.scenario.paper.variant: base}
        cells.update({r.scenario.paper.variant: r for r in members if r.scenario.paper.variant_of == base.scenario.id})
        text = []
        for c in columns:
            m = cells[c].metrics if c in cells else None
            text.append("-" if m is None else f"{m.attitude.final_error_rad * 1e3:+.4g}")  # type: ignore[attr-defined]
        lines.append(f"| {base.scenario.id} | " + " | ".join(text) + " |")
    return lines


def render(
    rows: list[Row],
    thresholds: dict[str, float | None],
    figures: list[tuple[str, str]] | None = None,
    source: str = "scenarios",
) -> str:
    """The Markdown report; figures are (caption, link relative to the report) pairs."""
    lines = [
        f"# wbc-mujoco report: {len(rows)} scenario{'s' if len(rows) != 1 else ''} from `{source}`",
        "",
        f"Every scenario in `{source}`, run headless and analysed (`wbc-mujoco report`). "
        "Verdict: the eigen-analysis of the linearised closed loop at the target, each growth rate against "
        "its stated error (stable, marginal, unstable), with the largest growth rate and its "
        "error (1/s). Final error: the largest over the bus/actuator and the tips/masses (mm). "
        "Settling: the run's settling time (s): every point within 2 % of the manoeuvre's largest move "
        "and the attitude within 2 % of its slew, held for max(1 s, 10 % of the horizon) before it ends "
        "(docs/settling_and_verdicts.md); never: not settled within the horizon. "
        "Attitude: final attitude error (mrad). "
        "Claims: whether the paper's testable claims hold, and which were checked.",
        "",
        "| scenario | paper | verdict (max growth ± error, 1/s) | final error mm | settling s | overshoot % | "
        "attitude mrad | paper's claims |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [_summary_line(r) for r in rows]
    lines += _claims(rows)
    lines += _thresholds(rows, thresholds)
    lines += _chain_sweeps(rows)
    lines += _moment_axis(rows)
    if figures:
        lines += ["", "## Figures", ""]
        for caption, link in figures:
            lines += [f"### {caption}", "", f"![{caption}]({link})", ""]
    lines += ["", f"Wall time: {sum(r.wall_time_s for r in rows):.0f} s for {len(rows)} scenarios.", ""]
    return "\n".join(lines)
