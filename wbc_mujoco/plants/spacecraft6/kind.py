"""The six-DOF spacecraft as a plant kind (``kind = "spacecraft6"``).

A bus on a free joint with a full inertia tensor, and double-layer panels whose nodes are
rigid dumbbells on free joints, joined by spatial-tendon springs (``params``, ``lattice``);
sensing at the bus only (pose with the attitude quaternion, applied force and torque, load
cells on the root springs giving f0 and M0 as 3-vectors, each with the ``[sensors]``
imperfections a scenario gives); ideal force/torque motors acting along and about world
axes at the bus centre, saturated motors, or twelve or more body-fixed thrusters with their
modulation, and a reaction-wheel set for the torque (``[actuators]``, as in the plane). Its
coordinates are x, y, z and the rotation vector rx, ry, rz of the attitude (world axes),
which are also the reference's and the command's (force along, torque about, world x, y,
z).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, Final

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.actuators.composite import ForcesAndTorque
from wbc_mujoco.actuators.motors import IdealMotors
from wbc_mujoco.actuators.saturation import SaturatedMotors
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.wheel_set import WheelSetActuator, wheel_axes
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import PoseLayout
from wbc_mujoco.controllers.rigid_pd import RigidBody
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.appendages.mounts import has_mounts
from wbc_mujoco.plants.appendages.spatial_sensors import Mounted6Sensors
from wbc_mujoco.plants.base import Channel, PlantKind
from wbc_mujoco.plants.hardware import check_timing, sensor_noise_model
from wbc_mujoco.plants.mjcf import compile_model, configure
from wbc_mujoco.plants.spacecraft6 import batch, drawing, table
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6, thruster_set6
from wbc_mujoco.plants.spacecraft6.controllers import CONTROLLERS
from wbc_mujoco.plants.spacecraft6.metrics import Spacecraft6Metrics, spacecraft6_metrics
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.plants.spacecraft6.sensors import Spacecraft6Sensors
from wbc_mujoco.plants.spacecraft6.table import EXTRA_TABLES
from wbc_mujoco.plants.spacecraft6.targets import target_qpos
from wbc_mujoco.plants.spacecraft6.truth import point_names, spacecraft6_truth, tip_nodes
from wbc_mujoco.sensing.noise import SensorNoiseModel
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["KIND", "Spacecraft6"]

FORCE_COLUMNS: Final = (0, 1, 2)  # the command's force along world x, y, z ...
TORQUE_COLUMNS: Final = (3, 4, 5)  # ... and its torque about them


class Spacecraft6(PlantKind):
    """The six-DOF spacecraft kind (see ``plants/base.PlantKind`` for the protocol)."""

    name: Final = "spacecraft6"
    table: Final = table.TABLE
    axes: Final = ("x", "y", "z", "rx", "ry", "rz")
    angular_axes: Final = ("rx", "ry", "rz")
    controllers: Final = CONTROLLERS
    layout: Final = PoseLayout()
    drawing: Final = "spatial"
    extra_tables: Final = EXTRA_TABLES  # [actuators], [sensors] (plants/hardware_table.py)

    def parse(self, doc: dict[str, Any], extra: dict[str, Any] | None = None) -> Spacecraft6Params:
        return table.parse_spacecraft6(doc, extra)

    def check(self, params: Spacecraft6Params, controller: Any) -> list[ParameterError]:
        return []

    def check_simulation(self, params: Spacecraft6Params, sim: SimulationParams) -> list[ParameterError]:
        """Rules that join the hardware and the [simulation] table (the control period)."""
        return check_timing(params.actuators, params.sensors, sim.control_period_s)

    def sensors_timed(self, params: Spacecraft6Params) -> bool:
        return bool(params.sensors.timed)

    def sensor_model(
        self, model: mujoco.MjModel, params: Spacecraft6Params, period_s: float
    ) -> SensorNoiseModel | None:
        """The ``[sensors]`` imperfections on the named sensors, or None (perfect sensors).
        Noise on ``bus_quat`` is what a star tracker reports: the reader renormalises it."""
        if not params.sensors.specs:
            return None
        roots = Spacecraft6Sensors(model).root_springs
        return sensor_noise_model(
            model, params.sensors, nm.SENSOR_GROUPS, lambda g: nm.sensor_group(g, roots), period_s
        )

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
        """The root springs' load cells, and the mounts' where an appendage sits on one."""
        return Mounted6Sensors(model) if has_mounts(model) else Spacecraft6Sensors(model)

    def actuator(self, params: Spacecraft6Params) -> ActuatorModel:
        """The scenario's actuators (``[actuators]``): the ideal motors by default, else
        saturated motors, the body-fixed thrusters (``actuators/thruster_drive.py``), and a
        reaction-wheel set for the torque (``actuators/wheel_set.py``)."""
        a = params.actuators
        if a.ideal:
            return IdealMotors()
        wheels = a.torque == "wheel"
        if a.forces == "motors":
            columns = FORCE_COLUMNS if wheels else None
            motors: ActuatorModel = (
                IdealMotors(columns)
                if a.saturation is None
                else SaturatedMotors(a.saturation, FORCE_COLUMNS, () if wheels else TORQUE_COLUMNS, columns)
            )
            return ForcesAndTorque(motors, self._wheels(params)) if wheels else motors
        t = a.thrusters
        assert t is not None
        thrusters = ThrusterDrive(
            thruster_set6(params),  # type: ignore[arg-type]
            t.modulator(),
            t.knowledge,
            t.thrust_error_bias,
            t.thrust_error_std,
            moment=not wheels,
            priority=t.priority,
        )
        return ForcesAndTorque(thrusters, self._wheels(params)) if wheels else thrusters

    def analysis_actuator(self, params: Spacecraft6Params) -> ActuatorModel:
        """The actuators as the linear analysis sees them at the target, where nothing
        saturates: unlimited motors for what the thrusters or limited motors give (PWM as
        its period average, the nominal thrust), and the wheels themselves."""
        a = params.actuators
        if a.torque == "wheel":
            return ForcesAndTorque(IdealMotors(FORCE_COLUMNS), self._wheels(params))
        return IdealMotors() if a.ideal else IdealMotors(FORCE_COLUMNS + TORQUE_COLUMNS)

    @staticmethod
    def _wheels(params: Spacecraft6Params) -> WheelSetActuator:
        wheel = params.actuators.wheel
        assert wheel is not None
        n = len(wheel_axes(wheel))
        motors = tuple(nm.wheel_motor(k) for k in range(n))
        return WheelSetActuator(wheel, motors, tuple(nm.wheel_joint(k) for k in range(n)), nm.BUS_JOINT)

    def truth(
        self, model: mujoco.MjModel, plant: Any, params: Spacecraft6Params, masses: list[str] | None = None
    ) -> dict[str, Channel]:
        """Ground truth: what MuJoCo knows and the bus does not (every node, or ``masses``)."""
        return spacecraft6_truth(model, params, plant.bind, masses)

    def disturbance_targets(self, params: Spacecraft6Params) -> dict[str, str]:
        """``bus``, each tip (its outer column's top node) and every node by name."""
        tips = {tip: nodes[0] for tip, nodes in tip_nodes(params).items()}
        return {"bus": nm.BUS_BODY, **tips, **{n: n for n in point_names(params)}}

    def meta(self, params: Spacecraft6Params, masses: list[str] | None = None) -> dict[str, Any]:
        out = {
            "kind": self.name,
            "model": params.name,
            "node_names": point_names(params) if masses is None else masses,
            "tips": tip_nodes(params),
        }
        thrusters = thruster_set6(params)
        if thrusters is not None:
            out["thrusters"] = [
                {"name": t.name, "position_m": list(t.position_m), "direction": list(t.direction), "isp_s": t.isp_s}
                for t in thrusters.thrusters
            ]
        if params.actuators.torque == "wheel" and params.actuators.wheel is not None:
            out["wheel"] = {
                **dataclasses.asdict(params.actuators.wheel),
                "axes": wheel_axes(params.actuators.wheel).tolist(),
            }
        return out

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
        reader = self.reader(model)
        reader.calibrate(fields["tendon_stiffness"], fields["tendon_damping"])
        return reader

    def recorded_masses(self, params: Spacecraft6Params, every_mass: bool) -> list[str]:
        """The nodes a batch records: every one, or only the tips' (all the metrics need)."""
        return point_names(params) if every_mass else [n for nodes in tip_nodes(params).values() for n in nodes]


KIND: Final = Spacecraft6()
