"""Set a model up for a run and collect its ground truth: the glue between the builder,
the plant, the sensor reader and the loop, for spacecraft and 1-D chains."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from wbc_mujoco import naming as nm
from wbc_mujoco.build import build_chain, build_spacecraft, compile_model
from wbc_mujoco.controllers import Controller
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.params import ChainParams, SimulationParams, SpacecraftParams
from wbc_mujoco.plant import SinglePlant
from wbc_mujoco.references import Reference
from wbc_mujoco.runner import Channel, Progress, run_loop
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.sensors import ChainSensors, Observation, SpacecraftSensors
from wbc_mujoco.trajectory import Trajectory

_INTEGRATORS = {
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


def configure(model: mujoco.MjModel, sim: SimulationParams) -> mujoco.MjModel:
    """Apply the step size and integrator of sim to a compiled model (in place)."""
    model.opt.timestep = sim.timestep_s
    model.opt.integrator = _INTEGRATORS[sim.integrator]
    return model


def n_periods_for(horizon_s: float, sim: SimulationParams) -> int:
    """Whole control periods in the horizon (the horizon must be a multiple of one)."""
    if not math.isfinite(horizon_s) or horizon_s <= 0:
        raise ParameterError("horizon_s", horizon_s, "must be a finite number > 0")
    n = round(horizon_s / sim.control_period_s)
    if n < 1 or abs(n * sim.control_period_s - horizon_s) > 1e-9 * max(1.0, horizon_s):
        raise ParameterError(
            "horizon_s", horizon_s, f"must be a whole number of control periods ({sim.control_period_s:g} s)"
        )
    return n


def mass_names(params: SpacecraftParams) -> list[str]:
    """Every point-mass body, side by side, column by column, top row first."""
    return [
        nm.mass_body(a.side, j, row) for a in params.appendages for j in range(1, a.segments + 1) for row in nm.ROWS
    ]


def tip_indices(params: SpacecraftParams, masses: list[str]) -> dict[str, list[int]]:
    """Indices into masses of the two masses of each panel's outermost column."""
    return {
        f"tip_{a.side}": [masses.index(nm.mass_body(a.side, a.segments, row)) for row in nm.ROWS]
        for a in params.appendages
    }


def spacecraft_truth(model: mujoco.MjModel, plant: SinglePlant, masses: list[str]) -> dict[str, Channel]:
    """Ground-truth channels of a spacecraft run: what MuJoCo knows and the bus does not."""
    mass_ids = np.array([model.body(name).id for name in masses])
    bus_dofs = np.array([model.joint(j).dofadr[0] for j in nm.BUS_JOINTS])
    bus_qpos = np.array([model.joint(j).qposadr[0] for j in nm.BUS_JOINTS])
    xpos = plant.bind("xpos")
    passive = plant.bind("qfrc_passive")
    qpos = plant.qpos
    energy = plant.bind("energy")
    return {
        "mass_xy": lambda: xpos[:, mass_ids, :2],
        "bus_qpos": lambda: qpos[:, bus_qpos],
        "bus_spring_force": lambda: passive[:, bus_dofs],
        "energy_j": lambda: energy.sum(axis=1),
    }


class WaveTap:
    """Runs a wave-based controller and keeps the waves it computed each control period.

    The controller stays pure: it only exposes its own last waves (``wave_parts()``: a, b,
    c, each (B, n), fresh arrays); this wrapper keeps them after each call, as the loop
    records the command, and stacks them once at the end.
    """

    def __init__(self, controller: Controller) -> None:
        self.controller = controller
        self.rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    @staticmethod
    def wraps(controller: Controller) -> bool:
        return callable(getattr(controller, "wave_parts", None))

    def reset(self) -> None:
        self.controller.reset()
        self.rows = []

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        u = self.controller(t, obs)
        self.rows.append(self.controller.wave_parts())  # type: ignore[attr-defined]
        return u

    def attach(self, traj: Trajectory, i: int = 0) -> Trajectory:
        """traj (simulation i of the batch) with its waves, (N, 3, n): one row per command."""
        if not self.rows:
            return traj
        rows = self.rows[: len(traj.command)]
        return dataclasses.replace(traj, waves=np.array([[a[i], b[i], c[i]] for a, b, c in rows]))


def _run_single(
    model: mujoco.MjModel,
    read: Callable[[np.ndarray], Observation],
    controller: Controller,
    reference: Reference,
    horizon_s: float,
    sim: SimulationParams,
    truth: Callable[[SinglePlant], dict[str, Channel]],
    info: dict[str, Any],
    progress: Progress | None,
    command: Callable[[SinglePlant], np.ndarray] | None = None,
    coordinate_names: tuple[str, ...] = ("x", "y", "theta"),
) -> Trajectory:
    """One closed-loop run of a configured model from rest."""
    n_periods = n_periods_for(horizon_s, sim)
    plant = SinglePlant(model)
    tap = WaveTap(controller) if WaveTap.wraps(controller) else None
    record = run_loop(
        plant,
        read,
        controller if tap is None else tap,
        n_periods,
        sim.control_period_steps,
        sim.control_period_s,
        truth=truth(plant),
        divergence_limit=sim.divergence_limit,
        progress=progress,
        command_out=None if command is None else command(plant),
        coordinate_names=coordinate_names,
    )
    provenance = {
        "timestep_s": sim.timestep_s,
        "integrator": sim.integrator,
        "control_period_steps": sim.control_period_steps,
    }
    traj = record.sim(0, reference, {**provenance, **info})
    return traj if tap is None else tap.attach(traj)


def simulate_spacecraft(
    params: SpacecraftParams,
    controller: Controller,
    reference: Reference,
    horizon_s: float,
    sim: SimulationParams | None = None,
    progress: Progress | None = None,
    meta: dict[str, Any] | None = None,
) -> Trajectory:
    """Build the spacecraft, run the closed loop from rest, return its trajectory."""
    sim = sim or SimulationParams()
    model = configure(compile_model(build_spacecraft(params)), sim)
    names = mass_names(params)
    info = {
        "kind": "spacecraft",
        "model": params.name,
        "mass_names": names,
        "tips": tip_indices(params, names),
        **(meta or {}),
    }
    return _run_single(
        model,
        SpacecraftSensors(model).read,
        controller,
        reference,
        horizon_s,
        sim,
        lambda plant: spacecraft_truth(model, plant, names),
        info,
        progress,
    )


def chain_model(params: ChainParams, ideal_actuator: bool, sim: SimulationParams) -> mujoco.MjModel:
    return configure(compile_model(build_chain(params, ideal_actuator=ideal_actuator)), sim)


def chain_command_view(plant: SinglePlant, ideal_actuator: bool) -> np.ndarray:
    """Where a chain controller's (B, 1) command goes: the motor, or the mocap actuator's x."""
    return plant.mocap_pos[:, 0, 0:1] if ideal_actuator else plant.ctrl


def chain_truth(model: mujoco.MjModel, plant: SinglePlant, n_masses: int) -> dict[str, Channel]:
    ids = np.array([model.body(nm.chain_mass(i)).id for i in range(1, n_masses + 1)])
    actuator = model.body(nm.CHAIN_ACTUATOR_BODY).id
    xpos = plant.bind("xpos")
    energy = plant.bind("energy")
    return {
        "actuator_x": lambda: xpos[:, actuator, 0],
        "mass_x": lambda: xpos[:, ids, 0],
        "energy_j": lambda: energy.sum(axis=1),
    }


def simulate_chain(
    params: ChainParams,
    controller: Controller,
    reference: Reference,
    horizon_s: float,
    sim: SimulationParams | None = None,
    ideal_actuator: bool = False,
    progress: Progress | None = None,
    meta: dict[str, Any] | None = None,
) -> Trajectory:
    """Build a 1-D chain, run the closed loop from rest, return its trajectory.

    With ``ideal_actuator`` the command is the actuator position (a mocap body placed
    there); otherwise it is the force on the actuator mass.
    """
    sim = sim or SimulationParams()
    model = chain_model(params, ideal_actuator, sim)
    info = {
        "kind": "chain",
        "model": params.name,
        "ideal_actuator": ideal_actuator,
        "rest_x": [i * params.gap_m for i in range(1, len(params.masses_kg) + 1)],
        **(meta or {}),
    }
    return _run_single(
        model,
        ChainSensors(model).read,
        controller,
        reference,
        horizon_s,
        sim,
        lambda plant: chain_truth(model, plant, len(params.masses_kg)),
        info,
        progress,
        command=lambda plant: chain_command_view(plant, ideal_actuator),
        coordinate_names=("x",),
    )


def run_scenario(scenario: Scenario, progress: Progress | None = None, allow_divergence: bool = False) -> Trajectory:
    """Run a loaded ``Scenario`` (spacecraft or chain) from rest.

    Raises:
        SimulationDiverged: the run diverged (time, quantity, and the trajectory up to
            then), unless allow_divergence, which returns that trajectory instead.
    """
    traj = _run_scenario(scenario, progress)
    return traj if allow_divergence else traj.raise_if_diverged()


def _run_scenario(scenario: Scenario, progress: Progress | None) -> Trajectory:
    meta = {"scenario": scenario.id}
    if scenario.spacecraft is not None:
        return simulate_spacecraft(
            scenario.spacecraft,
            scenario.make_controller(),
            scenario.reference,
            scenario.horizon_s,
            scenario.simulation,
            progress=progress,
            meta=meta,
        )
    assert scenario.chain is not None
    return simulate_chain(
        scenario.chain,
        scenario.make_controller(),
        scenario.reference,
        scenario.horizon_s,
        scenario.simulation,
        ideal_actuator=scenario.actuator == "ideal",
        progress=progress,
        meta=meta,
    )
