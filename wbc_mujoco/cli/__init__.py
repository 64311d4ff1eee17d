"""``wbc-mujoco``: the command line. It only wires the modules together.

Exit status: 0 success, 1 stale model files under ``models --check``, 2 bad input (one
line per problem on stderr; an output that cannot be written counts too: the other outputs
of the run and its metrics table are still written), 3 the simulation diverged (reported
with its time and the quantity that failed), 4 the external controller (``run
--controller``) failed: it did not connect or answer in time, or broke the protocol; the
partial run is reported and nothing is written, 5 ``view`` found no display, 6 the analysis
calls the closed loop unstable and ``--fail-on-unstable`` was given (``run``, ``stability``,
``sweep``: any of its runs; a marginal loop exits 0; ``tune``: its suggestion does not
settle), 7 the run did not settle within its horizon and ``--fail-on-unsettled`` was given
(``run``; ``docs/settling_and_verdicts.md``), 130 interrupted (Ctrl-C). ``--debug`` shows the
traceback instead of the one-line message.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from wbc_mujoco.analysis.blas import one_thread
from wbc_mujoco.cli import commands, drive, viewer
from wbc_mujoco.cli import compare as compare_command
from wbc_mujoco.cli import modes as modes_command
from wbc_mujoco.cli import tune as tune_command
from wbc_mujoco.cli.commands import check_output_path
from wbc_mujoco.cli.flags import check_flags
from wbc_mujoco.cli.progress import add_progress
from wbc_mujoco.cli.status import (
    EXIT_BAD_INPUT,
    EXIT_CONTROLLER,
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    EXIT_NO_DISPLAY,
    EXIT_OK,
    EXIT_STALE,
    EXIT_UNSETTLED,
    EXIT_UNSTABLE,
)
from wbc_mujoco.config.simulation import INTEGRATORS
from wbc_mujoco.errors import SimulationDiverged, WbcError
from wbc_mujoco.remote.server import ControllerError
from wbc_mujoco.sim.loop import ENGINES
from wbc_mujoco.studies.tables import TABLE_FORMATS

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_CONTROLLER",
    "EXIT_DIVERGED",
    "EXIT_INTERRUPTED",
    "EXIT_NO_DISPLAY",
    "EXIT_OK",
    "EXIT_STALE",
    "EXIT_UNSETTLED",
    "EXIT_UNSTABLE",
    "build_parser",
    "check_output_path",
    "main",
]


ENGINE_HELP = (
    "the closed loop compiled (default: numba, the extra [compiled]; bitwise the Python loop where it runs, "
    "and the Python loop, saying why on one line, where numba is missing or a piece of the loop has no "
    "compiled form) or python (the reference loop)"
)


class _ArgumentParser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as for every other bad input
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _fail_on_unstable(parser: argparse.ArgumentParser, what: str = "the closed loop") -> None:
    parser.add_argument(
        "--fail-on-unstable",
        action="store_true",
        help=f"exit {EXIT_UNSTABLE} when the analysis calls {what} unstable (marginal exits 0)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _ArgumentParser(prog="wbc-mujoco", description="Wave-based control of flexible spacecraft in MuJoCo.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_ArgumentParser)

    run = sub.add_parser("run", help="run one scenario headless and print its metrics")
    run.add_argument("scenario", type=Path, help="scenario file, e.g. scenarios/fig09_xy_translation.toml")
    run.add_argument("--json", type=Path, metavar="PATH", help="write the JSON summary here (atomically)")
    run.add_argument("--rrd", type=Path, metavar="PATH", help="write a Rerun recording (.rrd) here (atomically)")
    run.add_argument(
        "--rrd-every",
        type=int,
        metavar="N",
        help="log every N-th control period in the recording (default 1; the scene is drawn at 50 fps)",
    )
    run.add_argument("--plot", type=Path, metavar="PATH", help="write a figure of the run (.png) here (atomically)")
    run.add_argument("--timestep", type=float, metavar="S", help="override simulation.timestep_s")
    run.add_argument("--integrator", choices=INTEGRATORS, help="override simulation.integrator")
    run.add_argument("--horizon", type=float, metavar="S", help="override horizon_s")
    run.add_argument("--engine", choices=ENGINES, default="compiled", help=ENGINE_HELP)
    run.add_argument(
        "--show-config",
        action="store_true",
        help="print every effective parameter and its source (file, default, derived, inherited) and stop",
    )
    _fail_on_unstable(run)
    run.add_argument(
        "--fail-on-unsettled",
        action="store_true",
        help=f"exit {EXIT_UNSETTLED} when the run does not settle within its horizon (docs/settling_and_verdicts.md)",
    )
    add_progress(run)
    drive.add_arguments(run)
    run.set_defaults(func=commands.run)

    view = sub.add_parser("view", help="run a scenario in MuJoCo's viewer (needs a display; exit 5 without one)")
    view.add_argument("scenario", type=Path)
    view.add_argument("--horizon", type=float, metavar="S", help="override horizon_s")
    view.add_argument("--speed", type=float, default=1.0, metavar="X", help="simulated seconds per wall second")
    view.set_defaults(func=viewer.view)

    stability = sub.add_parser("stability", help="eigen-analysis of a scenario's closed loop at its target")
    stability.add_argument("scenario", type=Path)
    stability.add_argument("--json", type=Path, metavar="PATH", help="write the analysis here (atomically)")
    stability.add_argument(
        "--plot", type=Path, metavar="PATH", help="write the Bode and Nichols charts of every loop (.png) here"
    )
    _fail_on_unstable(stability)
    add_progress(stability)
    stability.set_defaults(func=commands.stability)

    tune = sub.add_parser("tune", help="gain margins of each loop and a suggested gain set, confirmed by simulation")
    tune.add_argument("scenario", type=Path)
    tune.add_argument(
        "--json", type=Path, metavar="PATH", help="write the margins and the suggestion here (atomically)"
    )
    tune.add_argument("--plot", type=Path, metavar="PATH", help="write growth rate against each gain (.png) here")
    add_progress(tune)
    tune.set_defaults(func=tune_command.tune)

    report = sub.add_parser("report", help="run every scenario and write a Markdown report")
    report.add_argument("--scenarios", type=Path, default=Path("scenarios"), help="scenario directory")
    report.add_argument("--out", type=Path, default=Path("out/report.md"), help="report file (Markdown)")
    report.add_argument(
        "--figures",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="draw the figures into figures/ beside the report and embed them (default: on)",
    )
    add_progress(report)
    report.set_defaults(func=commands.report)

    sweep = sub.add_parser("sweep", help="run a parameter sweep or Monte Carlo file (resumable) -> table + summary")
    sweep.add_argument("sweep", type=Path, help="sweep file, e.g. scenarios/sweeps/fig09_montecarlo.toml")
    sweep.add_argument("--out", type=Path, metavar="DIR", help="output directory (default out/SWEEP_ID)")
    sweep.add_argument(
        "--dask", metavar="SCHEDULER_ADDRESS", help="send chunks to a Dask cluster, e.g. tcp://host:8786"
    )
    sweep.add_argument("--dask-timeout", type=float, default=30.0, metavar="S", help=argparse.SUPPRESS)
    sweep.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: the cores)")
    sweep.add_argument("--threads", type=int, metavar="T", help="threads per batch (default 1)")
    sweep.add_argument(
        "--engine",
        choices=ENGINES,
        default=None,
        help=ENGINE_HELP + "; a resumed sweep keeps the engine it started with",
    )
    sweep.add_argument(
        "--table-format", choices=TABLE_FORMATS, default="csv", help="results table: csv (default) or parquet"
    )
    _fail_on_unstable(sweep, "a run of the sweep")
    add_progress(sweep)
    sweep.set_defaults(func=commands.sweep)

    compare = sub.add_parser(
        "compare", help="fly every controller of a compare file on one manoeuvre (and its Monte Carlo) -> one table"
    )
    compare.add_argument("compare", type=Path, help="compare file, e.g. scenarios/compare/fig09.toml")
    compare.add_argument("--json", type=Path, metavar="PATH", help="write the comparison as JSON here (atomically)")
    compare.add_argument("--plot", type=Path, metavar="PATH", help="write the overlay figure (.png) here (atomically)")
    compare.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: the cores)")
    compare.add_argument("--engine", choices=ENGINES, default="compiled", help=ENGINE_HELP)
    add_progress(compare)
    compare.set_defaults(func=compare_command.compare)

    modes = modes_command.add_parser(sub)

    models = sub.add_parser("models", help="regenerate models/*.xml from the scenarios (or --check them)")
    models.add_argument("--check", action="store_true", help="exit 1 if a committed model file is stale")
    models.add_argument("--scenarios", type=Path, default=Path("scenarios"), help="scenario directory")
    models.add_argument("--models", type=Path, default=Path("models"), help="model directory")
    models.set_defaults(func=commands.models)
    for command in (run, view, stability, tune, report, compare, modes, models):  # accepted after the command too
        command.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help="show tracebacks instead of one-line errors"
        )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        check_flags(args)
        with one_thread():  # every command's matrices are small (analysis/blas.py)
            return int(args.func(args))
    except KeyboardInterrupt:
        if args.debug:
            raise
        # outputs are written by rename, so nothing half-written is left behind
        print("\ninterrupted (Ctrl-C): stopped; no partial output written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except SimulationDiverged as err:
        if args.debug:
            raise
        print(f"error: {err} [{err.quantity}]", file=sys.stderr)
        return EXIT_DIVERGED
    except ControllerError as err:  # the external controller failed: a partial run, nothing written
        if args.debug:
            raise
        for line in err.lines():
            print(f"error: {line}", file=sys.stderr)
        return EXIT_CONTROLLER
    except WbcError as err:
        if args.debug:
            raise
        for line in str(err).splitlines() or [type(err).__name__]:
            print(f"error: {line}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): nothing to report
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keeps Python's exit-time flush quiet
        return EXIT_OK
    except OSError as err:  # an output that cannot be written: a full disk, no permission
        if args.debug:
            raise
        where = f"{err.filename}: " if err.filename else ""
        print(f"error: cannot write output: {where}{err.strerror or err}", file=sys.stderr)
        return EXIT_BAD_INPUT
