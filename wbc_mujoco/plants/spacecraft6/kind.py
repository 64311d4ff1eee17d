"""The six-DOF spacecraft as a plant kind (``kind = "spacecraft6"``).

A bus on a free joint with a full inertia tensor, and double-layer panels whose nodes are
rigid dumbbells on free joints, joined by spatial-tendon springs (``params``, ``lattice``);
sensing at the bus only (pose with the attitude quaternion, applied force and torque, load
cells on the root springs giving f0 and M0 as 3-vectors); ideal force/torque motors acting
along and about world axes at the bus centre. Its coordinates are x, y, z and the rotation
vector rx, ry, rz of the attitude (world axes), which are also the reference's and the
command's (force along, torque about, world x, y, z).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.motors import IdealMotors
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import PoseLayout
from wbc_mujoco.controllers.rigid_pd import RigidBody
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.base import Channel, PlantKind
from wbc_mujoco.plants.mjcf import compile_model, configure
from wbc_mujoco.plants.spacecraft6 import batch, drawing, table
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6
from wbc_mujoco.plants.spacecraft6.controllers import CONTROLLERS
from wbc_mujoco.plants.spacecraft6.metrics import Spacecraft6Metrics, spacecraft6_metrics
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.plants.spacecraft6.sensors import Spacecraft6Sensors
from wbc_mujoco.plants.spacecraft6.targets import target_qpos
from wbc_mujoco.plants.spacecraft6.truth import node_names, spacecraft6_truth, tip_nodes
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["KIND", "Spacecraft6"]


class Spacecraft6(PlantKind):
    """The six-DOF spacecraft kind (see ``plants/base.PlantKind`` for the protocol)."""

    name: Final = "spacecraft6"
    table: Final = table.TABLE
    axes: Final = ("x", "y", "z", "rx", "ry", "rz")
    angular_axes: Final = ("rx", "ry", "rz")
    controllers: Final = CONTROLLERS
    layout: Final = PoseLayout()
    drawing: Final = "spatial"

    def parse(self, doc: dict[str, Any]) -> Spacecraft6Params:
        return table.parse_spacecraft6(doc)

    def check(self, params: Spacecraft6Params, controller: Any) -> list[ParameterError]:
        return []

    def parameter_names(self, params: Spacecraft6Params) -> list[str]:
        return table.parameter_names(params)

    def get_parameter(self, params: Spacecraft6Params, name: str) -> Any:
        return table.get_parameter(params, name)

    def with_parameters(self, params: Spacecraft6Params, values: dict[str, Any]) -> Spacecraft6Params:
        return table.with_parameters(params, values)

    def model_name(self, params: Spacecraft6Params) -> str:
        return params.name

    def build(self, params: Spacecraft6Params) -> mjcf.RootElement:
        return build_spacecraft6(params)

    def compile(self, params: Spacecraft6Params, sim: SimulationParams) -> mujoco.MjModel:
        return configure(compile_model(build_spacecraft6(params)), sim)

    def reader(self, model: mujoco.MjModel) -> Spacecraft6Sensors:
        return Spacecraft6Sensors(model)

    def actuator(self, params: Spacecraft6Params) -> IdealMotors:
        return IdealMotors()

    def truth(
        self, model: mujoco.MjModel, plant: Any, params: Spacecraft6Params, masses: list[str] | None = None
    ) -> dict[str, Channel]:
        """Ground truth: what MuJoCo knows and the bus does not (every node, or ``masses``)."""
        return spacecraft6_truth(model, params, plant.bind, masses)

    def meta(self, params: Spacecraft6Params, masses: list[str] | None = None) -> dict[str, Any]:
        return {
            "kind": self.name,
            "model": params.name,
            "node_names": node_names(params) if masses is None else masses,
            "tips": tip_nodes(params),
        }

    def target_qpos(self, model: mujoco.MjModel, params: Spacecraft6Params, final: np.ndarray) -> np.ndarray:
        """The spacecraft moved rigidly by the final reference (rotation about the bus centre)."""
        return target_qpos(model, params, final)

    def command_at_rest(self, params: Spacecraft6Params, final: np.ndarray) -> np.ndarray:
        return np.zeros(len(self.axes))  # no force is needed to hold a free body at rest

    def rigid_body(self, params: Spacecraft6Params) -> RigidBody:
        """M of the spacecraft frozen rigid (the bus and every dumbbell); no scalar inertia
        (a slew is about a general axis of a full tensor): compare's bound is translational."""
        return RigidBody(float(compile_model(build_spacecraft6(params)).body_mass.sum()))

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

    def metrics(self, traj: Trajectory) -> Spacecraft6Metrics:
        return spacecraft6_metrics(traj)

    def metrics_from_dict(self, d: dict[str, Any]) -> Spacecraft6Metrics:
        return Spacecraft6Metrics.from_dict(d)

    # --- batches: variants that share one compiled model (sim/batch.py) ---------------
    def batch_structure(self, params: Spacecraft6Params) -> tuple[Any, ...]:
        return batch.structure(params)

    def batch_model_fields(self, model: mujoco.MjModel, params: Spacecraft6Params) -> dict[str, np.ndarray]:
        return batch.model_fields(model, params)

    def batch_reader(self, model: mujoco.MjModel, fields: dict[str, np.ndarray]) -> Spacecraft6Sensors:
        """The reader with each simulation's own load-cell calibration (its root springs)."""
        reader = Spacecraft6Sensors(model)
        reader.calibrate(fields["tendon_stiffness"], fields["tendon_damping"])
        return reader

    def recorded_masses(self, params: Spacecraft6Params, every_mass: bool) -> list[str]:
        """The nodes a batch records: every one, or only the tips' (all the metrics need)."""
        return node_names(params) if every_mass else [n for nodes in tip_nodes(params).values() for n in nodes]


KIND: Final = Spacecraft6()
