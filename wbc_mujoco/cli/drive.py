"""``wbc-mujoco run`` driven from outside: ``--controller tcp://HOST:PORT`` (an external
controller over the socket, ``remote/``), ``--realtime`` (paced to the wall clock,
``sim/realtime.py``) and ``--live [TARGET]`` (streamed to a Rerun viewer: the kind's
``live_view``, ``plants/planar/live.py``).
Each wraps the same ``run_scenario``; without them ``run`` is exactly as before.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.simulation import n_periods
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import NotSupported, ParameterError
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.loop import Progress
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["add_arguments", "requested", "run_driven", "sample_observation"]


def add_arguments(run: argparse.ArgumentParser) -> None:
    run.add_argument(
        "--controller",
        metavar="tcp://HOST:PORT",
        help="listen there for one external controller and run in lock-step with it (HOST 127.0.0.1 unless "
        "told otherwise; PORT 0: a free port, printed); see docs/controller_protocol.md",
    )
    run.add_argument(
        "--controller-timeout",
        type=float,
        default=30.0,
        metavar="S",
        help="seconds to wait for the controller to connect, and for each of its answers (default 30)",
    )
    run.add_argument("--realtime", action="store_true", help="pace the loop to the wall clock; report deadline misses")
    run.add_argument(
        "--live",
        nargs="?",
        const="spawn",
        metavar="VIEWER",
        help="stream to a Rerun viewer while it runs: a new one (default; needs a display) or a viewer's "
        "rerun+http://HOST:PORT/proxy",
    )


def requested(args: argparse.Namespace) -> bool:
    return bool(getattr(args, "controller", None) or getattr(args, "realtime", False) or getattr(args, "live", None))


def sample_observation(scenario: Scenario) -> Observation:
    """An observation of the scenario's plant at rest (its channels' sizes, for the hello)."""
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    plant.sense()
    return kind.reader(model).read(plant.sensordata)


def _stats_us(values: list[float]) -> dict[str, float]:
    us = np.array(values) * 1e6 if values else np.zeros(1)
    return {"median": float(np.median(us)), "p99": float(np.percentile(us, 99)), "max": float(us.max())}


def run_driven(
    scenario: Scenario, args: argparse.Namespace, progress: Progress | None
) -> tuple[Trajectory, dict[str, Any], list[str]]:
    """Run with the options of this module; (trajectory, what goes into ``run`` of the JSON
    summary, lines to print). A diverged run is returned, not raised.

    Raises:
        ControllerError: the external controller failed (a partial run; nothing is written).
        ParameterError: a bad option (an endpoint, a viewer that cannot be reached).
    """
    from wbc_mujoco.cli.viewer import display_missing
    from wbc_mujoco.sim.realtime import Pacer

    open_live: Any = None
    if args.live:
        try:
            open_live = scenario.plant_kind.live_view()
        except NotSupported as err:
            raise ParameterError("--live", args.live, str(err)) from None
    if args.live == "spawn" and (missing := display_missing()):
        raise ParameterError(
            "--live", "spawn", f"a native viewer needs a display ({missing}); give a viewer's "
            "rerun+http://HOST:PORT/proxy instead, e.g. of '.venv/bin/rerun --serve-web --bind 127.0.0.1'"
        )  # fmt: skip
    extra: dict[str, Any] = {}
    lines: list[str] = []
    server, live, controller, pacer = None, None, None, None
    try:
        if args.live:
            live = open_live(args.live, scenario)
        if args.controller:
            from wbc_mujoco.remote.server import ControllerServer, parse_endpoint

            server = ControllerServer(parse_endpoint(args.controller), args.controller_timeout)
            endpoint = server.listen()
            if not endpoint.loopback:
                print(
                    f"warning: {endpoint} is reachable from other machines: anyone there can drive this run",
                    file=sys.stderr,
                )
            print(
                f"listening on {endpoint} for a controller ({args.controller_timeout:g} s)", file=sys.stderr, flush=True
            )
            periods = n_periods(scenario.horizon_s, scenario.simulation)
            controller = server.accept(scenario, periods, sample_observation(scenario))

        def wrap(inner: Controller, session: Session) -> Controller:
            nonlocal pacer
            if live is not None:
                inner = live.wrap(inner, session)
            if args.realtime:
                inner = pacer = Pacer(inner, session.period_s)
            return inner

        traj = run_scenario(scenario, progress, allow_divergence=True, controller=controller, wrap=wrap)
        if server is not None and controller is not None:
            server.finish("diverged" if traj.diverged else "done", len(traj.command), traj.divergence_reason)
            trips = _stats_us(controller.round_trips_s)
            extra["controller"] = {"endpoint": str(server.endpoint), "round_trip_us": trips}
            lines.append(
                f"controller {server.endpoint}: {len(controller.round_trips_s)} periods, round trip (observation out, "
                f"command in) median {trips['median']:.1f} us, p99 {trips['p99']:.1f} us, max {trips['max']:.0f} us"
            )
        if pacer is not None:
            extra["realtime"] = pacer.report()
            lines.append(Pacer.line(extra["realtime"]))
    finally:
        if server is not None:
            server.close()
        if live is not None:
            live.close()
    return traj, extra, lines
