"""The commands of ``wbc-mujoco``: each reads its arguments, wires the modules together and
returns its exit status (``cli/__init__.py`` maps errors to statuses)."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wbc_mujoco.analysis.damped import controlled_record, least_damped_controlled, structurally_damped
from wbc_mujoco.analysis.gain_check import GainCheck, check_gains
from wbc_mujoco.analysis.loops import scenario_loops
from wbc_mujoco.analysis.margins import frequency_response, margins_of
from wbc_mujoco.analysis.participation import describe_modes
from wbc_mujoco.analysis.sanity import scenario_warnings, settling_warning
from wbc_mujoco.analysis.stability import Shared, analyse
from wbc_mujoco.cli import drive
from wbc_mujoco.cli.progress import progress_bar
from wbc_mujoco.cli.status import EXIT_BAD_INPUT, EXIT_DIVERGED, EXIT_OK, EXIT_STALE, EXIT_UNSETTLED, EXIT_UNSTABLE
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.errors import NotSupported, ParameterError, SimulationDiverged
from wbc_mujoco.io import write_json
from wbc_mujoco.plants.files import stale_models, write_models
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sinks.margins_text import margin_lines
from wbc_mujoco.sinks.resolved import format_resolved, resolved
from wbc_mujoco.sinks.summary import format_stability, format_table, summarize
from wbc_mujoco.sinks.verdict_text import is_unsettled, is_unstable, mode_text, verdict_line

__all__ = ["check_output_path", "models", "report", "run", "stability", "sweep"]


def _with_overrides(scenario: Scenario, args: argparse.Namespace) -> Scenario:
    sim_changes = {k: v for k, v in (("timestep_s", args.timestep), ("integrator", args.integrator)) if v is not None}
    try:
        sim = dataclasses.replace(scenario.simulation, **sim_changes) if sim_changes else scenario.simulation
    except ParameterError as err:
        flag = {"timestep_s": "--timestep", "integrator": "--integrator"}.get(err.field, err.field)
        raise ParameterError(flag, err.value, err.allowed) from None
    horizon = scenario.horizon_s if args.horizon is None else args.horizon
    try:
        check_horizon(horizon, sim, scenario.reference)
    except ParameterError as err:
        raise ParameterError("--horizon" if args.horizon is not None else "horizon_s", err.value, err.allowed) from None
    return dataclasses.replace(scenario, simulation=sim, horizon_s=horizon)


def _checked(scenario: Scenario) -> tuple[Scenario, GainCheck | None, Shared]:
    """The scenario with its derived gains checked (lowered where they would not hold), its
    check, and the plant's linearisations for the run's own analysis; the check's lines said."""
    check = check_gains(scenario)
    if check is None:
        return scenario, None, {}
    for level, line in check.lines():
        print(f"{level}: {scenario.source or scenario.id}: {line}", file=sys.stderr)
    return check.scenario, check, check.shared


def _changed(check: GainCheck | None) -> dict[str, float] | None:
    """Controller field -> the design rule's value, for each one the gain check changed."""
    if check is None:
        return None
    return {c.gain: c.derived_value for c in check.lowered} | {k: a for k, (a, _) in check.raised.items()}  # type: ignore[misc]


def _overridden(args: argparse.Namespace) -> frozenset[str]:
    """The dotted names the command line set (``--timestep``, ``--integrator``, ``--horizon``)."""
    flags = (("timestep", "simulation.timestep_s"), ("integrator", "simulation.integrator"), ("horizon", "horizon_s"))
    return frozenset(name for flag, name in flags if getattr(args, flag, None) is not None)


def check_output_path(flag: str, path: Path | None, suffix: str | None = None) -> None:
    """Refuse, before any simulation, an output path that cannot be written (one-line error)."""
    if path is None:
        return
    if suffix is not None and path.suffix.lower() != suffix:
        raise ParameterError(flag, str(path), f"must be a {suffix} file")
    if path.is_dir():
        raise ParameterError(flag, str(path), "is a directory; give a file path")
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ParameterError(flag, str(path), f"cannot be created: {parent} is not a directory")


def _write_sinks(sinks: list[tuple[str, Path, Callable[[], object]]], debug: bool) -> int:
    """Write each output; one that fails is reported in one line and the others still go.

    Returns the number of outputs that failed. With ``debug`` the first failure raises.
    """
    failed = 0
    for flag, path, write in sinks:
        try:
            write()
        except KeyboardInterrupt:
            raise
        except Exception as err:  # noqa: BLE001 - any failure of one sink must spare the others
            if debug:
                raise
            failed += 1
            cause = err.strerror if isinstance(err, OSError) and err.strerror else str(err) or type(err).__name__
            print(f"error: {flag} {path}: not written: {type(err).__name__}: {cause}", file=sys.stderr)
    return failed


def run(args: argparse.Namespace) -> int:
    scenario = _with_overrides(load_scenario(args.scenario), args)
    check_output_path("--json", args.json)
    check_output_path("--rrd", args.rrd, ".rrd")
    check_output_path("--plot", args.plot, ".png")
    if args.rrd_every is not None:
        if args.rrd is None:
            raise ParameterError("--rrd-every", args.rrd_every, "needs --rrd PATH")
        if args.rrd_every < 1:
            raise ParameterError("--rrd-every", args.rrd_every, "must be a whole number of control periods >= 1")
    write_rrd: Any = None
    if args.rrd:
        try:
            write_rrd = scenario.plant_kind.recorder()
        except NotSupported as err:
            raise ParameterError("--rrd", str(args.rrd), str(err)) from None
    # an external controller is not the scenario's: the eigen-analysis of the latter says nothing about it
    external = getattr(args, "controller", None)
    check: GainCheck | None = None
    shared: Shared = {}
    if not external:
        scenario, check, shared = _checked(scenario)
    flown = resolved(
        scenario,
        lowered=_changed(check),
        overrides=_overridden(args),
    )
    if getattr(args, "show_config", False):
        print(f"{scenario.id}: the configuration flown (value [source: file, default, derived, inherited])")
        print("\n".join(format_resolved(flown)))
        return EXIT_OK
    analysis = None if external else analyse(scenario, shared=shared)
    modes = None if analysis is None else describe_modes(scenario, analysis)
    controlled = None if analysis is None else least_damped_controlled(scenario, shared=shared)
    own = settling_warning(scenario, controlled) if analysis is not None else []
    warnings = [w.line() for w in (*scenario_warnings(scenario), *own)]
    for line in warnings:
        print(f"warning: {scenario.source or scenario.id}: {line}", file=sys.stderr)
    progress = progress_bar(args, scenario.id)
    start = time.perf_counter()
    diverged: SimulationDiverged | None = None
    extra, lines = {}, []
    try:
        if drive.requested(args):  # --controller, --realtime, --live
            traj, extra, lines = drive.run_driven(scenario, args, progress)
            traj.raise_if_diverged()
        else:
            traj = run_scenario(scenario, progress=progress, engine=args.engine)
    except SimulationDiverged as err:
        diverged, traj = err, err.trajectory  # type: ignore[assignment]
    wall = time.perf_counter() - start
    if traj.meta.get("engine_note"):
        print(f"note: {scenario.id}: ran the Python loop: {traj.meta['engine_note']}", file=sys.stderr)
    damped = None if analysis is None else structurally_damped(scenario)
    summary = summarize(scenario, traj, analysis, wall, warnings, modes, controlled_record(controlled), damped)
    summary["run"].update(extra)
    if check is not None:
        summary["gain_check"] = check.as_dict()
    summary["resolved"] = flown
    for name, count in traj.warnings.items():
        print(f"warning: {scenario.id}: MuJoCo raised {name} {count} time(s)", file=sys.stderr)
    sinks: list[tuple[str, Path, Callable[[], object]]] = []
    if args.json:  # a diverged run's summary says when and what failed, and holds no metrics
        sinks.append(("--json", args.json, lambda: write_json(args.json, summary)))
    if args.plot:  # recordings and figures show a diverged run up to its divergence

        def plot() -> None:
            from wbc_mujoco.sinks.figures import write_run_figure  # imported only when asked: matplotlib is heavy

            write_run_figure(scenario, traj, args.plot)

        sinks.append(("--plot", args.plot, plot))
    if args.rrd:

        def record() -> None:
            from wbc_mujoco.sinks.recording import DEFAULT_EVERY  # imported only when asked: rerun is heavy

            every = DEFAULT_EVERY if args.rrd_every is None else args.rrd_every
            write_rrd(traj, scenario.plant, args.rrd, every=every, scenario=scenario)

        sinks.append(("--rrd", args.rrd, record))
    if not traj.time_s.size:  # diverged at its first sample: no figure or recording to draw
        for flag, path, _ in [s for s in sinks if s[0] != "--json"]:
            print(f"error: {flag} {path}: not written: the run diverged at its first sample", file=sys.stderr)
        sinks = [s for s in sinks if s[0] == "--json"]
    failed = _write_sinks(sinks, args.debug)
    table = format_table(summary)
    print(
        table.replace("(the controller has no linear form)", "(an external controller)") if args.controller else table
    )
    for line in lines:
        print(f"  {line}")
    if diverged is not None:
        print(f"error: {scenario.id}: {diverged} [{diverged.quantity}]", file=sys.stderr)
        return EXIT_DIVERGED
    if failed:
        return EXIT_BAD_INPUT
    if args.fail_on_unstable and is_unstable(summary["stability"]):
        return EXIT_UNSTABLE
    return EXIT_UNSETTLED if args.fail_on_unsettled and is_unsettled(summary["metrics"]) else EXIT_OK


def stability(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    check_output_path("--json", args.json)
    check_output_path("--plot", args.plot, ".png")
    scenario, _, shared = _checked(scenario)  # the gains run would fly
    analysis = analyse(scenario, shared=shared, progress=progress_bar(args, f"stability {scenario.id}"))
    if analysis is None:
        raise ParameterError("controller.type", type(scenario.controller).__name__, "has no linear form to analyse")
    loops = scenario_loops(scenario)
    margins = {name: m.as_dict() for name, m in margins_of(loops).items()}
    controlled = least_damped_controlled(scenario, shared=shared)
    for w in (*scenario_warnings(scenario), *settling_warning(scenario, controlled)):
        print(f"warning: {scenario.source or scenario.id}: {w.line()}", file=sys.stderr)
    result = analysis.as_dict()
    modes = describe_modes(scenario, analysis)
    damped = controlled_record(controlled)
    own_damping = structurally_damped(scenario)
    if args.json:
        record = {"scenario": scenario.id, **result, "modes": modes, "least_damped_controlled": damped}
        record["verdict_line"] = verdict_line(result, modes, structurally_damped=own_damping).removeprefix("verdict: ")
        write_json(args.json, {**record, "margins": margins, "structurally_damped": own_damping})
    if args.plot:
        from wbc_mujoco.sinks.margins_figure import write_margins_figure  # matplotlib only when asked

        responses = {name: frequency_response(loops, i) for i, name in enumerate(loops.names)}
        write_margins_figure(scenario.id, responses, margins, args.plot)
    print(f"{scenario.id}: {scenario.title}" if scenario.title != scenario.id else scenario.id)
    print("\n".join(format_stability(result, modes, damped)))
    print(f"  least-damped modes (control period {result['period_s'] * 1e3:g} ms):")
    for mode in modes[: len(result["least_damped"])]:
        zeta = "-" if mode["damping_ratio"] is None else f"{mode['damping_ratio']:.3g}"
        seen = {True: "bus sees it", False: "bus cannot see it", None: ""}[mode.get("bus_sees")]
        print(
            f"    {mode['frequency_hz']:9.4f} Hz   growth {mode['growth_rate_per_s']:+.5g} 1/s   damping ratio {zeta}"
            f"   {seen}{mode_text(mode)}"
        )
    print("\n".join(margin_lines(margins)))
    print(verdict_line(result, modes, structurally_damped=own_damping))
    return EXIT_UNSTABLE if args.fail_on_unstable and is_unstable(result) else EXIT_OK


def report(args: argparse.Namespace) -> int:
    from wbc_mujoco.studies.report import write_report

    bar = progress_bar(args, "report")
    quiet = bar is not None or args.progress is False  # a bar, or --no-progress: no line per case

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    path = write_report(args.scenarios, args.out, progress=bar, figures=args.figures, log=None if quiet else log)
    print(f"wrote {path}")
    return EXIT_OK


def sweep(args: argparse.Namespace) -> int:
    from wbc_mujoco.config.sweep import load_sweep
    from wbc_mujoco.studies.sweep import run_sweep, started_engine  # imported only when asked: matplotlib, dask
    from wbc_mujoco.studies.sweep_report import format_summary, write_report

    sweep = load_sweep(args.sweep)
    for flag, value in (("--workers", args.workers), ("--threads", args.threads)):
        if value is not None and value < 1:
            raise ParameterError(flag, value, "must be an integer >= 1")
    out = args.out if args.out is not None else Path("out") / sweep.id
    bar = progress_bar(args, f"{sweep.id} ({sweep.n_runs} runs)")
    executor, client = None, None
    if args.dask:
        try:
            from distributed import Client
        except ImportError:
            raise ParameterError("--dask", args.dask, 'needs Dask: pip install "wbc-mujoco[cluster]"') from None
        try:
            client = Client(args.dask, timeout=args.dask_timeout)
        except OSError as err:
            raise ParameterError("--dask", args.dask, f"no Dask scheduler answered there ({err})") from None
        executor = client.get_executor()
    engine = args.engine or started_engine(out) or "compiled"
    if engine == "compiled":
        from wbc_mujoco.sim.compiled import scenario_refusal

        note = scenario_refusal(sweep.base)
        if note is not None:
            print(f"note: {sweep.id}: the runs use the Python loop: {note}", file=sys.stderr)
    start = time.perf_counter()
    try:
        outcome = run_sweep(
            sweep,
            out,
            executor=executor,
            nthread=args.threads or 1,
            workers=args.workers,
            progress=None if bar is None else lambda done, total: bar(done / total),
            engine=engine,
            table_format=args.table_format,
        )
    finally:
        if client is not None:
            client.close()
    wall = time.perf_counter() - start
    summary = write_report(out, sweep, outcome.rows)
    print(format_summary(summary))
    print(
        f"  {outcome.ran_chunks} chunks run, {outcome.skipped_chunks} already done, {wall:.1f} s wall; "
        f"table {outcome.table}, summary {out / 'summary.md'}, figure {out / 'settling.png'}"
    )
    unstable = [r["run"] for r in outcome.rows if r.get("stable") is False]
    if unstable:
        shown = ", ".join(str(r) for r in unstable[:10]) + (", ..." if len(unstable) > 10 else "")
        print(f"verdict: {len(unstable)} of {len(outcome.rows)} runs UNSTABLE (runs {shown})")
    return EXIT_UNSTABLE if args.fail_on_unstable and unstable else EXIT_OK


def models(args: argparse.Namespace) -> int:
    if args.check:
        stale = stale_models(args.scenarios, args.models)
        for path in stale:
            print(f"stale: {path} (run: wbc-mujoco models)", file=sys.stderr)
        if not stale:
            print(f"models up to date in {args.models}")
        return EXIT_STALE if stale else EXIT_OK
    for path in write_models(args.scenarios, args.models):
        print(f"wrote {path}")
    return EXIT_OK
