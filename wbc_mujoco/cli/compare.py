"""``wbc-mujoco compare FILE``: every controller of a compare file side by side, its table
on stdout, the issue's JSON layout with ``--json`` and the overlay figure with ``--plot``."""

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
    from wbc_mujoco.studies.compare import METRIC_KEYS  # here: the study's imports are heavy for every command

    columns = {*METRIC_KEYS, "stable", "stability"}  # the table's own; any other number of a row is its hardware's
    hardware = {name: {k: v for k, v in m.items() if k not in columns} for name, m in report["controllers"].items()}
    if any(hardware.values()):
        lines.append("  hardware and disturbances (from each run's metrics):")
        for name, extra in hardware.items():
            shown = ", ".join(f"{k} {_num(v)}" for k, v in extra.items() if isinstance(v, (int, float)))
            lines.append(f"  {name:<14} {shown or '-'}")
    if report["robustness"]:
        lines.append(
            f"  robustness (designed on nominal):  {'settling s p50 / p95 / max':>28}  {'stable':>7}"
            f"  {'residual mm p50 / p95 / max':>28}  worst growth 1/s"
        )
        few = [r["runs"] for r in report["robustness"].values() if r["p95_is_max"]]
        for name, r in report["robustness"].items():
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
    return "\n".join(lines)


def compare(args: argparse.Namespace) -> int:
    from wbc_mujoco.config.compare import load_compare
    from wbc_mujoco.studies.compare import compare_json, run_compare, with_checked_gains

    spec = load_compare(args.compare)
    check_output_path("--json", args.json)
    check_output_path("--plot", args.plot, ".png")
    if args.workers is not None and args.workers < 1:
        raise ParameterError("--workers", args.workers, "must be an integer >= 1")
    spec, said = with_checked_gains(spec)
    for name, level, line in said:
        print(f"{level}: {spec.id}.{name}: {line}", file=sys.stderr)
    runs = len(spec.names) * (1 + (spec.robustness.runs if spec.robustness else 0))
    bar = progress_bar(args, f"{spec.id} ({runs} runs)")
    start = time.perf_counter()
    outcome = run_compare(spec, workers=args.workers, progress=bar, engine=args.engine)
    wall = time.perf_counter() - start
    report = compare_json(outcome)
    if args.json:
        write_json(args.json, report)
    if args.plot:
        from wbc_mujoco.sinks.compare_figure import write_overlay  # matplotlib only when asked

        write_overlay(outcome.nominal, f"{spec.id}: {spec.title}", args.plot)
    print(format_compare(report, spec.title, spec.bound_from, outcome.worst_growth_per_s()))
    outputs = ", ".join(f"{flag} {path}" for flag, path in (("json", args.json), ("figure", args.plot)) if path)
    print(f"  {runs} runs in {wall:.1f} s wall" + (f"; {outputs}" if outputs else ""))
    return EXIT_OK
