"""``wbc-mujoco view SCENARIO``: the scenario's closed loop in MuJoCo's passive viewer.

The loop is the session and the scenario's controller, as in ``run`` (nothing is recorded),
paced to ``--speed`` simulated seconds per wall second, the window redrawn at about 60 Hz.
Where there is no display (Linux without ``DISPLAY`` or ``WAYLAND_DISPLAY``, or a viewer
that cannot open its window) it prints one line and exits with status 5 (``EXIT_NO_DISPLAY``).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from typing import Final

from wbc_mujoco.cli.status import EXIT_NO_DISPLAY, EXIT_OK
from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import make_session

__all__ = ["FRAME_S", "display_missing", "view"]

FRAME_S: Final = 1.0 / 60.0


def display_missing() -> str | None:
    """Why no window can be opened here, or None."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY and WAYLAND_DISPLAY are unset)"
    return None


def _no_display(why: str) -> int:
    print(
        f"error: wbc-mujoco view needs a display for MuJoCo's viewer: {why}; "
        "use 'wbc-mujoco run SCENARIO --rrd PATH' or '--live rerun+http://HOST:PORT/proxy' instead",
        file=sys.stderr,
    )
    return EXIT_NO_DISPLAY


def view(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    if args.horizon is not None:
        try:
            check_horizon(args.horizon, scenario.simulation, scenario.reference)
        except ParameterError as err:
            raise ParameterError("--horizon", err.value, err.allowed) from None
        scenario = dataclasses.replace(scenario, horizon_s=args.horizon)
    try:
        check_positive("--speed", args.speed)
    except ParameterError:
        raise ParameterError("--speed", args.speed, "must be a number > 0 (simulated s per wall s)") from None
    missing = display_missing()
    if missing:
        return _no_display(missing)
    import mujoco.viewer  # imported only with a display: it loads GLFW

    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    session = make_session(kind, scenario.plant, model, plant, scenario.horizon_s, scenario.simulation)
    controller = scenario.make_controller()
    try:
        handle = mujoco.viewer.launch_passive(model, plant.data)
    except Exception as err:  # noqa: BLE001 - GLFW or OpenGL refused: no usable display
        return _no_display(f"the viewer could not open a window ({type(err).__name__}: {err})")
    with handle:
        controller.reset()
        obs = session.reset()
        start = last_frame = time.perf_counter()
        while handle.is_running() and not session.done:
            with handle.lock():
                obs = session.step(controller(session.time_s, obs))
            now = time.perf_counter()
            if now - last_frame >= FRAME_S:
                handle.sync()
                last_frame = now
            ahead = start + session.time_s / args.speed - time.perf_counter()
            if ahead > 0:
                time.sleep(ahead)
        handle.sync()
    _wait_closed(handle)
    print(f"{scenario.id}: viewed {session.time_s:g} of {scenario.horizon_s:g} s")
    return EXIT_OK


def _wait_closed(handle: object, timeout_s: float = 10.0) -> None:
    """Let the viewer's render thread tear its window down before Python exits: GLFW's
    exit hook running under a live render loop crashes the process (seen with MuJoCo 4.0.1)."""
    import threading

    deadline = time.monotonic() + timeout_s
    for thread in threading.enumerate():
        if thread is not threading.current_thread() and thread.daemon and thread.is_alive():
            thread.join(max(0.0, deadline - time.monotonic()))
