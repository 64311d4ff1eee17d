"""One closed-loop run of a scenario, from rest: the glue between the plant kind, the
session, the controller and the loop."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import mujoco

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.simulation import SimulationParams, n_periods
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.base import PlantKind
from wbc_mujoco.plants.model_cache import compiled as compiled_model
from wbc_mujoco.references import Reference
from wbc_mujoco.sensing.oracle import is_oracle
from wbc_mujoco.sim.loop import Progress, run_loop
from wbc_mujoco.sim.oracle import oracle_reader
from wbc_mujoco.sim.plant import Plant, SinglePlant
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.taps import tapped
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["Wrap", "make_session", "run_meta", "run_scenario", "simulate"]

Wrap = Callable[[Controller, Session], Controller]


def run_meta(kind: PlantKind, sim: SimulationParams, plant_meta: dict[str, Any], **extra: Any) -> dict[str, Any]:
    """The provenance every trajectory carries: step, integrator, period, the kind's names."""
    out = {
        "timestep_s": sim.timestep_s,
        "integrator": sim.integrator,
        "control_period_steps": sim.control_period_steps,
        **plant_meta,
        **extra,
    }
    if sim.computation_delay_steps:
        out["computation_delay_steps"] = sim.computation_delay_steps
    return out


def make_session(
    kind: PlantKind,
    params: Any,
    model: mujoco.MjModel,
    plant: Plant,
    horizon_s: float,
    sim: SimulationParams,
    truth: dict[str, Any] | None = None,
    reader: Any = None,
    seeds: Sequence[int] | None = None,
    oracle: bool = False,
    disturbances: tuple[Any, ...] = (),
) -> Session:
    """The session of a plant of this kind: its reader, the scenario's actuators and sensor
    model (the kind's hooks ``actuator`` and, if it has one, ``sensor_model``), its truth,
    the computation delay, and each simulation's seed (default: the scenario's).

    ``oracle``: the observations also carry the plant's full state (``sim/oracle.py``), for
    a controller that declares ``oracle = True``; off for every other controller.
    ``disturbances``: the scenario's ``[[disturbances]]``: the plant is wrapped to feel them
    (``sim/disturbances.DisturbedPlant``), and the energy balance is not checked.
    """
    reader = reader if reader is not None else kind.reader(model)
    seeds = [sim.seed] * plant.nsim if seeds is None else seeds
    if disturbances:
        from wbc_mujoco.sim.disturbances import DisturbedPlant

        targets = kind.disturbance_targets(params)
        bodies = [model.body(targets[d.at]).id for d in disturbances]
        plant = DisturbedPlant(plant, disturbances, bodies, seeds)  # type: ignore[assignment]
    return Session(
        plant,
        oracle_reader(reader.read, plant) if oracle else reader.read,
        kind.actuator(params),
        n_periods=n_periods(horizon_s, sim),
        period_steps=sim.control_period_steps,
        period_s=sim.control_period_s,
        divergence_limit=sim.divergence_limit,
        coordinate_names=kind.axes,
        sensors=kind.sensor_model(model, params, sim.control_period_s),
        truth=truth if truth is not None else kind.truth(model, plant, params),
        delay_steps=sim.computation_delay_steps,
        seeds=seeds,
        command_size=len(kind.axes),
        energy_balance=not disturbances,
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
    engine: str = "python",
    wrap: Wrap | None = None,
    disturbances: tuple[Any, ...] = (),
) -> Trajectory:
    """Build the plant, run the closed loop from rest, return its trajectory.

    ``engine``: ``python`` or ``compiled`` (see ``sim/loop.run_loop``; a ``wrap`` runs in
    Python). ``wrap(controller, session)`` may put something around the controller that the
    loop calls instead (pacing to the wall clock, a live stream); it must not change commands.
    """
    sim = sim or SimulationParams()
    model = compiled_model(kind, params, sim)
    plant = SinglePlant(model)
    session = make_session(
        kind, params, model, plant, horizon_s, sim, oracle=is_oracle(controller), disturbances=disturbances
    )
    driven, tap = tapped(controller if wrap is None else wrap(controller, session))
    record = run_loop(session, driven, progress=progress, engine=engine)
    traj = record.sim(0, reference, run_meta(kind, sim, kind.meta(params), **(meta or {})))
    return traj if tap is None else tap.attach(traj)


def run_scenario(
    scenario: Scenario,
    progress: Progress | None = None,
    allow_divergence: bool = False,
    engine: str = "python",
    *,
    controller: Controller | None = None,
    wrap: Wrap | None = None,
) -> Trajectory:
    """Run a loaded ``Scenario`` from rest (``engine``: see ``sim/loop.run_loop``), with its
    own controller, or ``controller``: e.g. one over a socket; ``wrap`` as in ``simulate``.

    Raises:
        SimulationDiverged: the run diverged (time, quantity, and the trajectory up to
            then), unless allow_divergence, which returns that trajectory instead.
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError("scenario", scenario, "must be a loaded Scenario (wbc_mujoco.load_scenario(path))")
    traj = simulate(
        scenario.plant_kind,
        scenario.plant,
        scenario.make_controller() if controller is None else controller,
        scenario.reference,
        scenario.horizon_s,
        scenario.simulation,
        progress=progress,
        meta={"scenario": scenario.id},
        engine=engine,
        wrap=wrap,
        disturbances=scenario.disturbances,
    )
    return traj if allow_divergence else traj.raise_if_diverged()
