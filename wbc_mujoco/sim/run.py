"""One closed-loop run of a scenario, from rest: the glue between the plant kind, the
session, the controller and the loop."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.simulation import SimulationParams, n_periods
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.plants.base import PlantKind
from wbc_mujoco.references import Reference
from wbc_mujoco.sim.loop import Progress, run_loop
from wbc_mujoco.sim.plant import Plant, SinglePlant
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.taps import tapped
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["Wrap", "make_session", "run_meta", "run_scenario", "simulate"]

Wrap = Callable[[Controller, Session], Controller]


def run_meta(kind: PlantKind, sim: SimulationParams, plant_meta: dict[str, Any], **extra: Any) -> dict[str, Any]:
    """The provenance every trajectory carries: step, integrator, period, the kind's names."""
    return {
        "timestep_s": sim.timestep_s,
        "integrator": sim.integrator,
        "control_period_steps": sim.control_period_steps,
        **plant_meta,
        **extra,
    }


def make_session(
    kind: PlantKind,
    params: Any,
    model: mujoco.MjModel,
    plant: Plant,
    horizon_s: float,
    sim: SimulationParams,
    truth: dict[str, Any] | None = None,
    reader: Any = None,
) -> Session:
    """The session of a plant of this kind: its reader, its default actuator, its truth."""
    reader = reader if reader is not None else kind.reader(model)
    return Session(
        plant,
        reader.read,
        kind.actuator(params),
        n_periods=n_periods(horizon_s, sim),
        period_steps=sim.control_period_steps,
        period_s=sim.control_period_s,
        divergence_limit=sim.divergence_limit,
        coordinate_names=kind.axes,
        truth=truth if truth is not None else kind.truth(model, plant, params),
    )


def simulate(
    kind: PlantKind,
    params: Any,
    controller: Controller,
    reference: Reference,
    horizon_s: float,
    sim: SimulationParams | None = None,
    progress: Progress | None = None,
    meta: dict[str, Any] | None = None,
    wrap: Wrap | None = None,
) -> Trajectory:
    """Build the plant, run the closed loop from rest, return its trajectory.

    ``wrap(controller, session)`` may put something around the controller that the loop
    calls instead (pacing to the wall clock, a live stream); it must not change commands.
    """
    sim = sim or SimulationParams()
    model = kind.compile(params, sim)
    plant = SinglePlant(model)
    session = make_session(kind, params, model, plant, horizon_s, sim)
    driven, tap = tapped(controller if wrap is None else wrap(controller, session))
    record = run_loop(session, driven, progress=progress)
    traj = record.sim(0, reference, run_meta(kind, sim, kind.meta(params), **(meta or {})))
    return traj if tap is None else tap.attach(traj)


def run_scenario(
    scenario: Scenario,
    progress: Progress | None = None,
    allow_divergence: bool = False,
    *,
    controller: Controller | None = None,
    wrap: Wrap | None = None,
) -> Trajectory:
    """Run a loaded ``Scenario`` from rest (with its own controller, or ``controller``:
    e.g. one over a socket; ``wrap`` as in ``simulate``).

    Raises:
        SimulationDiverged: the run diverged (time, quantity, and the trajectory up to
            then), unless allow_divergence, which returns that trajectory instead.
    """
    traj = simulate(
        scenario.plant_kind,
        scenario.plant,
        scenario.make_controller() if controller is None else controller,
        scenario.reference,
        scenario.horizon_s,
        scenario.simulation,
        progress=progress,
        meta={"scenario": scenario.id},
        wrap=wrap,
    )
    return traj if allow_divergence else traj.raise_if_diverged()
