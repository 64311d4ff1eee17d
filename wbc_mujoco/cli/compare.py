"""``wbc-mujoco compare FILE``: every controller of a compare file side by side, its table
on stdout, the issue's JSON layout with ``--json`` and the overlay figure with ``--plot``.
With a ``[contest]`` (``studies/contest.py``) the contest's table follows the untuned one,
the JSON gains its ``contest`` and the figure draws the contest's designs."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from wbc_mujoco.cli.commands import check_output_path
from wbc_mujoco.cli.progress import progress_bar
from wbc_mujoco.cli.status import EXIT_OK
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.io import write_json
from wbc_mujoco.sinks.margins_text import worst_text

__all__ = ["compare", "format_compare"]


def _num(value: float | None, scale: float = 1.0, digits: int = 3) -> str:
    return "-" if value is None else f"{value * scale:.{digits}g}"


def _time(value: float | None) -> str:
    return "never" if value is None else f"{value:.3g}"


def format_compare(
    report: dict[str, Any], title: str, bound_from: str | None, worst: dict[str, float | None] | None = None
) -> str:
    """The terminal table of a compare JSON (``studies.compare.compare_json``), with each
    controller's worst growth rate over the Monte Carlo when given."""
    end = report["reference_end_s"]
    head = (
        f"  {'controller':<14} {'settling s':>10} {'after ref s':>11} {'residual mm':>11} {'|f| peak N':>10}"
        f" {'impulse Ns':>10} {'M peak Nm':>9} {'att. mrad':>9} {'stability':>9}"
    )
    lines = [f"{report['scenario']}: {title}", head]
    for name, m in report["controllers"].items():
        word = m["stability"] or "-"
        lines.append(
            f"  {name:<14} {_time(m['settling_time_s']):>10} {_time(m['settling_after_reference_s']):>11}"
            f" {_num(m['residual_m'], 1e3):>11} {_num(m['force_peak_n']):>10} {_num(m['force_impulse_ns']):>10}"
            f" {_num(m['torque_peak_nm']):>9} {_num(m['attitude_error_rad'], 1e3):>9}"
            f" {word.upper() if word in ('unstable', 'diverged') else word:>9}"
        )
    lines.append(
        f"  settling: the run's (docs/settling_and_verdicts.md); after ref: from the reference's end at {end:g} s"
    )
    rigid, bound = report["time_optimal_s"], report["bound_s"]
    if rigid is not None:
        later = "the reference's end" if bound > rigid else "the rigid bound"
        lines.append(
            f"  bound for the manoeuvre flown: {bound:.3g} s ({later}; rigid time-optimal with the peak |f| of "
            f"{bound_from}: {rigid:.3g} s, the reference ends at {end:g} s)"
        )
    margins = report.get("margins") or {}
    if any(margins.values()):
        lines.append("  worst loop margins (gain dB / phase deg / delay ms / sensitivity peak dB):")
        for name, m in margins.items():
            lines.append(f"  {name:<14} {worst_text(m)}" + ("" if m else " (no linear form)"))
    pointing = report.get("pointing") or {}
    if any(v and any(x is not None for x in v.values()) for v in pointing.values()):
        lines.append("  pointing after the reference's end (worst axis: APE, RPE over 1 s; jitter peak):")
        for name, p in pointing.items():
            lines.append(f"  {name:<14} {_pointing_text(p)}")
    from wbc_mujoco.studies.compare import METRIC_KEYS  # here: the study's imports are heavy for every command

    columns = {*METRIC_KEYS, "stable", "stability"}  # the table's own; any other number of a row is its hardware's
    hardware = {name: {k: v for k, v in m.items() if k not in columns} for name, m in report["controllers"].items()}
    if any(hardware.values()):
        lines.append("  hardware and disturbances (from each run's metrics):")
        for name, extra in hardware.items():
            shown = ", ".join(f"{k} {_num(v)}" for k, v in extra.items() if isinstance(v, (int, float)))
            lines.append(f"  {name:<14} {shown or '-'}")
    lines += _robustness_lines(report["robustness"], worst)
    return "\n".join(lines)


def _pointing_text(p: dict[str, Any] | None) -> str:
    """One controller's pointing numbers: mm and mrad, the peak in Hz ('-' where none)."""
    if not p:
        return "-"
    parts = []
    for unit, scale, shown in (("m", 1e3, "mm"), ("rad", 1e3, "mrad")):
        ape, rpe = p.get(f"pointing_ape_{unit}"), p.get(f"pointing_rpe_1s_{unit}")
        if ape is not None:
            parts.append(f"APE {_num(ape, scale)} {shown}, RPE {_num(rpe, scale)} {shown}")
    if p.get("jitter_peak_hz") is not None:
        parts.append(f"jitter peak {p['jitter_peak_hz']:.3g} Hz")
    return "; ".join(parts) or "-"


def _robustness_lines(robustness: dict[str, Any], worst: dict[str, float | None] | None) -> list[str]:
    """The Monte Carlo's rows (none without one)."""
    if not robustness:
        return []
    lines = [
        f"  robustness (designed on nominal):  {'settling s p50 / p95 / max':>28}  {'stable':>7}"
        f"  {'residual mm p50 / p95 / max':>28}  worst growth 1/s"
    ]
    few = [r["runs"] for r in robustness.values() if r["p95_is_max"]]
    for name, r in robustness.items():
        s, res = r["settling_time_s"], r["residual_m"]
        p95 = "=max" if r["p95_is_max"] else None
        lines.append(
            f"  {name:<33} {_time(s['p50']):>8} / {p95 or _time(s['p95']):>6} / {_time(s['max']):>6}"
            f"  {100 * r['stable_fraction']:6.1f}%  {_num(res['p50'], 1e3):>8} / {p95 or _num(res['p95'], 1e3):>6}"
            f" / {_num(res['max'], 1e3):>6}  {_num((worst or {}).get(name)):>8}"
        )
    if few:
        lines.append(
            f"  p95 =max: over {min(few)} runs the 95th percentile is the largest run (it needs at least 20 runs)"
        )
    return lines


def _limits_text(limits: dict[str, Any]) -> str:
    if limits["thrusters_max_thrust_n"] is not None:
        return f"the base's thrusters, {limits['thrusters_max_thrust_n']:g} N each"
    per = "per axis" if limits["force_mode"] == "axis" else "of the vector"
    parts = [] if limits["max_force_n"] is None else [f"|f| <= {limits['max_force_n']:g} N {per}"]
    parts += [] if limits["max_torque_nm"] is None else [f"|M| <= {limits['max_torque_nm']:g} N m"]
    return ", ".join(parts) + ("" if limits["source"] == "contest" else " (the base's)")


def format_contest(report: dict[str, Any], bound_from: str | None, worst: dict[str, float | None] | None) -> str:
    """The contest's table (``studies.contest.contest_json``'s ``contest``) beside the
    untuned one: each controller's chosen design at the common limits, its gains, and its
    Monte Carlo."""
    c, untuned = report["contest"], report["controllers"]
    lines = [
        f"  contest: every controller at {_limits_text(c['limits'])}; its loop gains by one search: the least "
        f"settling with every loop's gain margin >= {c['margin']:g} (tune's and the frequency-domain)",
        f"  {'controller':<14} {'settling s':>10} {'untuned s':>9} {'at limits s':>11} {'residual mm':>11}"
        f" {'|f| cmd N':>9} {'|f| dlv N':>9} {'GM x':>7} {'design':>10}  gains",
    ]
    for name, m in c["controllers"].items():
        d = c["designs"][name]
        chosen = next(k for k in d["candidates"] if k["name"] == d["chosen"])
        first = d["candidates"][0]
        gm = chosen["gain_margin_factor"]
        gains = ", ".join(f"{g} {v:.4g} ({d['factors'][g]:.3g}x)" for g, v in d["gains"].items())
        word = d["chosen"] if d["feasible"] else "INFEASIBLE"
        lines.append(
            f"  {name:<14} {_time(m['settling_time_s']):>10} {_time(untuned[name]['settling_time_s']):>9}"
            f" {_time(first.get('settling_time_s')) if first['flown'] else 'infeas.':>11}"
            f" {_num(m['residual_m'], 1e3):>11} {_num(m['force_peak_n']):>9}"
            f" {_num(chosen.get('applied_force_axis_peak_n')):>9} {'inf' if gm is None else f'{gm:.3g}':>7}"
            f" {word:>10}  {gains}"
        )
    lines.append(
        "  untuned s: the file's design on the base's actuators (the table above); at limits s: the same design "
        "at the contest's limits; |f| cmd / dlv: the peak commanded |f| and the peak delivered force per axis"
    )
    rigid, bound = c["time_optimal_s"], c["bound_s"]
    if rigid is not None:
        lines.append(
            f"  bound at the limits: {bound:.3g} s (rigid time-optimal with the peak |f| {bound_from} delivers: "
            f"{rigid:.3g} s; the reference ends at {report['reference_end_s']:g} s)"
        )
    if c["robustness"]:
        lines.append("  the contest's designs on the dispersed plants, at the limits:")
        lines += _robustness_lines(c["robustness"], worst)
    return "\n".join(lines)


def compare(args: argparse.Namespace) -> int:
    from wbc_mujoco.config.compare import load_compare
    from wbc_mujoco.studies.compare import compare_json, run_compare, with_checked_gains
    from wbc_mujoco.studies.contest import contest_json, run_contest

    spec = load_compare(args.compare)
    check_output_path("--json", args.json)
    check_output_path("--plot", args.plot, ".png")
    if args.workers is not None and args.workers < 1:
        raise ParameterError("--workers", args.workers, "must be an integer >= 1")
    spec, said = with_checked_gains(spec)
    for name, level, line in said:
        print(f"{level}: {spec.id}.{name}: {line}", file=sys.stderr)
    runs = len(spec.names) * (1 + (spec.robustness.runs if spec.robustness else 0))
    if spec.contest is not None:
        runs += len(spec.names)  # the untuned table's (the search's candidate runs are not counted)
    bar = progress_bar(args, f"{spec.id} ({runs} runs)")
    start = time.perf_counter()
    if spec.contest is None:
        outcome = run_compare(spec, workers=args.workers, progress=bar, engine=args.engine)
        report, worst, nominal, title = compare_json(outcome), outcome.worst_growth_per_s(), outcome.nominal, ""
    else:
        contest = run_contest(spec, workers=args.workers, progress=bar, engine=args.engine)
        report, worst, nominal = contest_json(contest), contest.tuned.worst_growth_per_s(), contest.tuned.nominal
        title = " (contest: the tuned designs at the common limits)"
    wall = time.perf_counter() - start
    if args.json:
        write_json(args.json, report)
    if args.plot:
        from wbc_mujoco.sinks.compare_figure import write_overlay  # matplotlib only when asked

        write_overlay(nominal, f"{spec.id}: {spec.title}{title}", args.plot)
    print(format_compare(report, spec.title, spec.bound_from, worst))
    if spec.contest is not None:
        print(format_contest(report, spec.bound_from, worst))
    outputs = ", ".join(f"{flag} {path}" for flag, path in (("json", args.json), ("figure", args.plot)) if path)
    print(f"  {runs} runs in {wall:.1f} s wall" + (f"; {outputs}" if outputs else ""))
    return EXIT_OK
