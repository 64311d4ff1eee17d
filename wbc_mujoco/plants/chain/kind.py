"""The paper's 1-D chains (Figs. 1 and 4) as a plant kind (``kind = "chain"``).

An actuator m0 (a mass on a slide driven by a force motor, or a kinematic body placed
exactly: ``chain.actuator``) and point masses joined by springs along x; sensing at the
actuator only (its position, the force applied, a load cell on the first spring).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, Final

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.actuators.kinematic import KinematicActuator
from wbc_mujoco.actuators.motors import IdealMotors
from wbc_mujoco.config.schema import construct, fields
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.controllers.rigid_motion import RigidMotion
from wbc_mujoco.controllers.rigid_pd import RigidBody
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.base import Channel, PlantKind
from wbc_mujoco.plants.chain import drawing
from wbc_mujoco.plants.chain import naming as nm
from wbc_mujoco.plants.chain.build import build_chain
from wbc_mujoco.plants.chain.controllers import CONTROLLERS, ChainForceWbcSpec, IdealWbcSpec
from wbc_mujoco.plants.chain.metrics import ChainMetrics, chain_metrics
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.plants.chain.sensors import ChainSensors
from wbc_mujoco.plants.mjcf import compile_model, configure
from wbc_mujoco.sensing.channels import Channel as CommandChannel
from wbc_mujoco.sensing.channels import command_channel
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["KIND", "Chain"]

TABLE: Final = "chain"
SCALAR_FIELDS: Final = ("actuator_mass_kg", "gap_m", "damping_ns_per_m")  # what a sweep may vary
ELEMENT_FIELDS: Final = ("masses_kg", "stiffnesses_n_per_m")  # and each element of these, by index


def _split(name: str) -> tuple[str, int | None]:
    """``chain.masses_kg[1]`` -> ("masses_kg", 1); ``chain.gap_m`` -> ("gap_m", None)."""
    field = name.split(".", 1)[1]
    if field.endswith("]") and "[" in field:
        head, index = field[:-1].split("[", 1)
        return head, int(index)
    return field, None


class Chain(PlantKind):
    """The 1-D chain kind (see ``plants/base.PlantKind`` for the protocol)."""

    name: Final = "chain"
    table: Final = TABLE
    axes: Final = ("x",)
    controllers: Final = CONTROLLERS
    layout: Final = Layout(1)
    drawing: Final = "line"

    def parse(self, doc: dict[str, Any]) -> ChainParams:
        return construct(ChainParams, doc, TABLE, fields(ChainParams))

    def check(self, params: ChainParams, controller: Any) -> list[ParameterError]:
        if isinstance(controller, IdealWbcSpec) != params.ideal_actuator:
            return [
                ParameterError(
                    f"{TABLE}.actuator", params.actuator, 'must be "ideal" exactly when controller.type = "ideal_wbc"'
                )
            ]
        return []

    def parameter_names(self, params: ChainParams) -> list[str]:
        """The scalar fields, and each mass and spring by index: ``chain.masses_kg[0]``."""
        names = [f"{TABLE}.{f}" for f in SCALAR_FIELDS]
        for field in ELEMENT_FIELDS:
            names += [f"{TABLE}.{field}[{i}]" for i in range(params.n_masses)]
        return names

    def get_parameter(self, params: ChainParams, name: str) -> Any:
        field, index = _split(name)
        value = getattr(params, field)
        return value if index is None else value[index]

    def with_parameters(self, params: ChainParams, values: dict[str, Any]) -> ChainParams:
        if not values:
            return params
        changes: dict[str, Any] = {}
        for name, value in values.items():
            field, index = _split(name)
            if index is None:
                changes[field] = value
            else:
                element = list(changes.get(field, getattr(params, field)))
                element[index] = value
                changes[field] = tuple(element)
        try:
            return dataclasses.replace(params, **changes)
        except ParameterError as err:
            raise err.within(TABLE) from None

    def model_name(self, params: ChainParams) -> str:
        return params.name

    def build(self, params: ChainParams) -> mjcf.RootElement:
        return build_chain(params)

    def compile(self, params: ChainParams, sim: SimulationParams) -> mujoco.MjModel:
        return configure(compile_model(build_chain(params)), sim)

    def reader(self, model: mujoco.MjModel) -> ChainSensors:
        return ChainSensors(model)

    def actuator(self, params: ChainParams) -> ActuatorModel:
        return KinematicActuator() if params.ideal_actuator else IdealMotors()

    def truth(self, model: mujoco.MjModel, plant: Any, params: ChainParams) -> dict[str, Channel]:
        ids = np.array([model.body(nm.mass_body(i)).id for i in range(1, params.n_masses + 1)])
        actuator = model.body(nm.ACTUATOR_BODY).id
        xpos = plant.bind("xpos")
        energy = plant.bind("energy")
        return {
            "actuator_x": lambda: xpos[:, actuator, 0],
            "mass_x": lambda: xpos[:, ids, 0],
            "energy_j": lambda: energy.sum(axis=1),
        }

    def meta(self, params: ChainParams) -> dict[str, Any]:
        return {
            "kind": self.name,
            "model": params.name,
            "ideal_actuator": params.ideal_actuator,
            "rest_x": params.rest_x_m,
        }

    def target_qpos(self, model: mujoco.MjModel, params: ChainParams, final: np.ndarray) -> np.ndarray:
        qpos = model.qpos0.copy()
        qpos[:] = final[0]  # every slide joint of a chain moves with the actuator
        return qpos

    def command_at_rest(self, params: ChainParams, final: np.ndarray) -> np.ndarray:
        """No force at rest; or the kinematic actuator held at the final reference."""
        return final[:1].copy() if params.ideal_actuator else np.zeros(1)

    # --- the chain frozen rigid (the baselines' designs, plants/baselines.py) ----------
    def rigid_body(self, params: ChainParams) -> RigidBody:
        """The actuator and every mass moving as one: M = m0 + sum m_i (translation only)."""
        return RigidBody(params.actuator_mass_kg + sum(params.masses_kg))

    def rigid_motion(self, model: mujoco.MjModel, params: ChainParams) -> RigidMotion:
        """Every slide of a chain moves with the actuator."""
        points = [[int(model.joint(nm.mass_joint(i)).qposadr[0]), -1] for i in range(1, params.n_masses + 1)]
        return RigidMotion(
            qpos0=model.qpos0.copy(),
            axes=(int(model.joint(nm.ACTUATOR_JOINT).qposadr[0]),),
            points=np.array(points, dtype=int),
            rest_xy=np.zeros((params.n_masses, 2)),
        )

    # --- what the sinks draw (drawing.py) ------------------------------------------------
    def tip_positions(self, traj: Trajectory) -> dict[str, np.ndarray]:
        return drawing.tip_positions(traj)

    def compare_trace(self, traj: Trajectory, stride: int) -> dict[str, Any]:
        return drawing.compare_trace(traj, stride)

    def compare_panels(self) -> tuple[tuple[int, int], list[tuple[str, str]]]:
        return drawing.COMPARE_PANELS

    def figure(self, traj: Trajectory, title: str = "") -> Any:
        return drawing.figure(traj, title)

    def recorder(self) -> Callable[..., Any]:
        return drawing.recorder()

    def family_value(self, params: ChainParams, controller: Any, param: str) -> float | None:
        """m0 of the chain, or k0 of a force-WBC controller (Figs. 3, 5, 6)."""
        if param == "m0":
            return float(params.actuator_mass_kg)
        return float(controller.k0_n_per_m) if isinstance(controller, ChainForceWbcSpec) else None

    def is_ideal_reference(self, params: ChainParams) -> bool:
        return bool(params.ideal_actuator)

    def command_channel(self, params: ChainParams) -> CommandChannel:
        """The actuator's position (m) when it is kinematic, else its force (N)."""
        return command_channel(self.axes, kinematic=params.ideal_actuator)

    def metrics(self, traj: Trajectory) -> ChainMetrics:
        return chain_metrics(traj)

    def metrics_from_dict(self, d: dict[str, Any]) -> ChainMetrics:
        return ChainMetrics.from_dict(d)


KIND: Final = Chain()
