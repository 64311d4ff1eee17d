"""The compiled closed loop: the session's periods in numba code calling MuJoCo's C API.

An optional engine behind ``run_loop(..., engine="compiled")`` (and the sweeps, the CLI's
``--engine compiled``): the same session, controller and record as the Python loop, which
stays the reference. It needs numba (``pip install "wbc-mujoco[compiled]"``); without it,
or where a piece of the loop has no compiled form, the Python loop runs and the record
says why.

Rooms: ``capi.py`` (MuJoCo's functions for numba), ``kernel.py`` (the loop, the motors'
and kinematic forms), ``wheels.py`` and ``thrusters.py`` (the wheels' and the thrusters'
forms; ``blas.py``: numpy's own BLAS, for the products that must round as numpy's),
``readers.py``, ``controllers.py`` and ``baselines.py`` (the compiled forms, by code),
``sensors.py`` (the sensor model), ``so3.py`` (quaternion maths), ``truth.py`` (the
ground-truth channels as weighted sums of MjData elements), ``loop.py`` (the driver: plan,
segments, the Python health checks between them, the record), ``threads.py`` (many
independent simulations on threads). A new compiled form is a function in ``readers.py``
or ``controllers.py``, a branch in its dispatcher and a case in its ``*_part``; everything
without one is refused by name.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from wbc_mujoco.config.scenario import Scenario
    from wbc_mujoco.controllers.base import Controller
    from wbc_mujoco.sim.loop import LoopRecord, Progress
    from wbc_mujoco.sim.session import Session

__all__ = ["INSTALL_HINT", "refusal", "run_or_refuse", "scenario_refusal", "unavailable"]

INSTALL_HINT = 'pip install "wbc-mujoco[compiled]"'


@cache
def unavailable() -> str | None:
    """Why the compiled engine cannot run here (None: it can)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return f"numba is not installed ({INSTALL_HINT})"
    try:
        from wbc_mujoco.sim.compiled import capi  # noqa: F401  (loads libmujoco for the linker)
    except OSError as err:
        return f"MuJoCo's C library cannot be loaded for compiled code: {err}"
    return None


def refusal(session: Session, controller: Controller) -> str | None:
    """Why this session and controller would not run compiled (None: they would)."""
    reason = unavailable()
    if reason is not None:
        return reason
    from wbc_mujoco.sim.compiled.loop import plan
    from wbc_mujoco.sim.compiled.parts import Refusal

    try:
        plan(session, controller)
    except Refusal as err:
        return str(err)
    return None


def run_or_refuse(session: Session, controller: Controller, progress: Progress | None = None) -> LoopRecord | str:
    """The compiled run's record, or why it could not run (then nothing was run)."""
    reason = unavailable()
    if reason is not None:
        return reason
    from wbc_mujoco.sim.compiled.loop import run_compiled
    from wbc_mujoco.sim.compiled.parts import Refusal

    try:
        return run_compiled(session, controller, progress)
    except Refusal as err:
        return str(err)


def scenario_refusal(scenario: Scenario) -> str | None:
    """Why a scenario's single run would not run compiled (None: it would)."""
    reason = unavailable()
    if reason is not None:
        return reason
    from wbc_mujoco.plants.model_cache import compiled as compiled_model
    from wbc_mujoco.sensing.oracle import is_oracle
    from wbc_mujoco.sim.plant import SinglePlant
    from wbc_mujoco.sim.run import make_session
    from wbc_mujoco.sim.taps import tapped

    kind = scenario.plant_kind
    model = compiled_model(kind, scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    controller = scenario.make_controller()
    session = make_session(
        kind,
        scenario.plant,
        model,
        plant,
        scenario.horizon_s,
        scenario.simulation,
        oracle=is_oracle(controller),
        disturbances=scenario.disturbances,
    )
    return refusal(session, tapped(controller)[0])
