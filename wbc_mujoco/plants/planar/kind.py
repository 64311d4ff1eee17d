"""The planar spacecraft of the paper's Sec. 3 (Fig. 8) as a plant kind (``kind = "spacecraft"``).

A bus on slide x, slide y and hinge z joints, with lattice panels of point masses and
springs; sensing at the bus only (pose, applied force and torque, load cells on the root
springs); ideal force/torque motors on the bus joints by default.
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
from wbc_mujoco.actuators.wheel import WheelActuator, WheelParams
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.controllers.rigid_motion import RigidMotion
from wbc_mujoco.controllers.rigid_pd import RigidBody
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.appendages.planar_sensors import MountedSensors, has_mounts
from wbc_mujoco.plants.base import Channel, PlantKind
from wbc_mujoco.plants.hardware import check_timing, sensor_noise_model
from wbc_mujoco.plants.mjcf import compile_model, configure
from wbc_mujoco.plants.planar import batch, drawing, table
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.build import build_spacecraft, thruster_set
from wbc_mujoco.plants.planar.controllers import CONTROLLERS
from wbc_mujoco.plants.planar.lattice import mass_names, tip_indices
from wbc_mujoco.plants.planar.metrics import SpacecraftMetrics, spacecraft_metrics
from wbc_mujoco.plants.planar.params import SpacecraftParams
from wbc_mujoco.plants.planar.resolved import resolved_spacecraft
from wbc_mujoco.plants.planar.rigid import rigid_body, rigid_motion
from wbc_mujoco.plants.planar.sanity import planar_sanity
from wbc_mujoco.plants.planar.sensors import SpacecraftSensors
from wbc_mujoco.plants.planar.targets import rigid_target, tip_positions
from wbc_mujoco.sensing.noise import SensorNoiseModel
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["KIND", "PlanarSpacecraft"]


class PlanarSpacecraft(PlantKind):
    """The planar spacecraft kind (see ``plants/base.PlantKind`` for the protocol)."""

    name: Final = "spacecraft"
    extra_tables: Final = table.EXTRA_TABLES  # [actuators], [sensors] (hardware_table.py)
    table: Final = table.TABLE
    axes: Final = ("x", "y", "theta")
    angular_axes: Final = ("theta",)
    controllers: Final = CONTROLLERS
    layout: Final = Layout(3, moment_bus=True)
    drawing: Final = "planar"

    def parse(self, doc: dict[str, Any], extra: dict[str, Any] | None = None) -> SpacecraftParams:
        return table.parse_spacecraft(doc, extra)

    def check(self, params: SpacecraftParams, controller: Any) -> list[ParameterError]:
        """The LQR oracle cannot be designed with a reaction wheel: the angular momentum the
        wheel and the bus exchange is conserved, a mode no full-state gain can stabilise."""
        if isinstance(controller, CONTROLLERS["lqr_oracle"]) and params.actuators.torque == "wheel":
            return [
                ParameterError(
                    "controller.type",
                    "lqr_oracle",
                    'cannot be designed with actuators.torque = "wheel" (the momentum the wheel '
                    "and the bus exchange is conserved: a mode no full-state gain stabilises)",
                )
            ]
        return []

    def check_simulation(self, params: SpacecraftParams, sim: SimulationParams) -> list[ParameterError]:
        """Rules that join the hardware and the [simulation] table (the control period)."""
        return check_timing(params.actuators, params.sensors, sim.control_period_s)

    def parameter_names(self, params: SpacecraftParams) -> list[str]:
        return table.parameter_names(params)

    def get_parameter(self, params: SpacecraftParams, name: str) -> Any:
        return table.get_parameter(params, name)

    def with_parameters(self, params: SpacecraftParams, values: dict[str, Any]) -> SpacecraftParams:
        return table.with_parameters(params, values)

    def model_name(self, params: SpacecraftParams) -> str:
        return params.name

    def build(self, params: SpacecraftParams) -> mjcf.RootElement:
        return build_spacecraft(params)

    def compile(self, params: SpacecraftParams, sim: SimulationParams) -> mujoco.MjModel:
        return configure(compile_model(build_spacecraft(params)), sim)

    def reader(self, model: mujoco.MjModel) -> SpacecraftSensors:
        """The root springs' load cells, and the mounts' where an appendage sits on one."""
        return MountedSensors(model) if has_mounts(model) else SpacecraftSensors(model)

    def actuator(self, params: SpacecraftParams) -> ActuatorModel:
        """The scenario's actuators (``[actuators]``): the ideal motors by default, else
        saturated motors, body-fixed thrusters, and a reaction wheel for the torque."""
        a = params.actuators
        if a.ideal:
            return IdealMotors()
        wheel = a.torque == "wheel"
        if a.forces == "motors":
            columns = (0, 1) if wheel else None
            motors: ActuatorModel = (
                IdealMotors(columns)
                if a.saturation is None
                else SaturatedMotors(a.saturation, (0, 1), () if wheel else (2,), columns)
            )
            return ForcesAndTorque(motors, self._wheel(a.wheel)) if wheel else motors
        t = a.thrusters
        assert t is not None
        thrusters = ThrusterDrive(
            thruster_set(params),  # type: ignore[arg-type]
            t.modulator(),
            t.knowledge,
            t.thrust_error_bias,
            t.thrust_error_std,
            moment=not wheel,
            priority=t.priority,
        )
        return ForcesAndTorque(thrusters, self._wheel(a.wheel)) if wheel else thrusters

    def analysis_actuator(self, params: SpacecraftParams) -> ActuatorModel:
        """The actuators as the linear analysis sees them at the target, where nothing
        saturates: unlimited motors for what the thrusters or limited motors give (PWM
        as its period average, the nominal thrust), and the wheel itself."""
        a = params.actuators
        if a.torque == "wheel":
            return ForcesAndTorque(IdealMotors((0, 1)), self._wheel(a.wheel))
        return IdealMotors() if a.ideal else IdealMotors((0, 1, 2))

    @staticmethod
    def _wheel(wheel: WheelParams | None) -> WheelActuator:
        assert wheel is not None
        return WheelActuator(wheel, nm.WHEEL_MOTOR, nm.WHEEL_JOINT, nm.BUS_JOINT_THETA)

    def sensors_timed(self, params: SpacecraftParams) -> bool:
        return bool(params.sensors.timed)

    def sensor_model(self, model: mujoco.MjModel, params: SpacecraftParams, period_s: float) -> SensorNoiseModel | None:
        """The ``[sensors]`` imperfections on the named sensors, or None (perfect sensors)
        (``plants/hardware.sensor_noise_model``)."""
        if not params.sensors.specs:
            return None
        roots = SpacecraftSensors(model).root_springs
        return sensor_noise_model(
            model, params.sensors, nm.SENSOR_GROUPS, lambda g: nm.sensor_group(g, roots), period_s
        )

    def truth(
        self, model: mujoco.MjModel, plant: Any, params: SpacecraftParams, masses: list[str] | None = None
    ) -> dict[str, Channel]:
        """Ground truth: what MuJoCo knows and the bus does not (every mass, or ``masses``).

        ``energy_j`` is the mechanical energy; with a reaction wheel, less the rotor's spin
        relative to the bus (momentum it stores on purpose), so that "at rest" means the
        structure is, whatever the wheel holds."""
        masses = mass_names(params) if masses is None else masses
        mass_ids = np.array([model.body(name).id for name in masses])
        bus_dofs = np.array([model.joint(j).dofadr[0] for j in nm.BUS_JOINTS])
        bus_qpos = np.array([model.joint(j).qposadr[0] for j in nm.BUS_JOINTS])
        xpos = plant.bind("xpos")
        passive = plant.bind("qfrc_passive")
        qpos = plant.qpos
        energy = plant.bind("energy")
        out = {
            "mass_xy": lambda: xpos[:, mass_ids, :2],
            "bus_qpos": lambda: qpos[:, bus_qpos],
            "bus_spring_force": lambda: passive[:, bus_dofs],
            "energy_j": lambda: energy.sum(axis=1),
        }
        wheel = params.actuators.wheel if params is not None else None
        if wheel is not None:  # the structure's energy: the rotor's spin relative to the bus is stored on purpose
            qvel, spin, turn = plant.qvel, model.joint(nm.WHEEL_JOINT).dofadr[0], bus_dofs[2]
            i_w = model.body(nm.WHEEL_ROTOR).inertia[2]

            def structure_energy() -> np.ndarray:
                w_bus, w_rel = qvel[:, turn], qvel[:, spin]
                return energy.sum(axis=1) - 0.5 * i_w * ((w_bus + w_rel) ** 2 - w_bus**2)

            out["energy_j"] = structure_energy
        return out

    disturbance_planar: Final = True  # forces in x, y and a torque about z

    def disturbance_targets(self, params: SpacecraftParams) -> dict[str, str]:
        """``bus``, each tip (its outer column's top mass) and every point mass by name."""
        masses = mass_names(params)
        tips = {tip: masses[idx[0]] for tip, idx in tip_indices(params, masses).items()}
        return {"bus": nm.BUS_BODY, **tips, **{m: m for m in masses}}

    def meta(self, params: SpacecraftParams, masses: list[str] | None = None) -> dict[str, Any]:
        names = mass_names(params) if masses is None else masses
        out = {"kind": self.name, "model": params.name, "mass_names": names, "tips": tip_indices(params, names)}
        thrusters = thruster_set(params)
        if thrusters is not None:
            out["thrusters"] = [
                {"name": t.name, "position_m": list(t.position_m), "direction": list(t.direction), "isp_s": t.isp_s}
                for t in thrusters.thrusters
            ]
        if params.actuators.wheel is not None:
            out["wheel"] = dataclasses.asdict(params.actuators.wheel)
        return out

    def target_qpos(self, model: mujoco.MjModel, params: SpacecraftParams, final: np.ndarray) -> np.ndarray:
        """The spacecraft moved rigidly by the final reference (rotation about the bus centre)."""
        qpos = model.qpos0.copy()
        for joint, value in zip(nm.BUS_JOINTS, final, strict=True):
            qpos[model.joint(joint).qposadr[0]] = value
        for app in params.appendages:
            for j in range(1, app.segments + 1):
                for row in nm.ROWS:
                    p0 = model.body(nm.mass_body(app.side, j, row)).pos[:2]
                    for axis, delta in zip(nm.LINEAR_AXES, rigid_target(p0, np.zeros(2), final) - p0, strict=True):
                        qpos[model.joint(nm.mass_joint(app.side, j, row, axis)).qposadr[0]] = delta
        return qpos

    def resolved(self, params: SpacecraftParams, given: Any) -> dict[str, tuple[Any, str]]:
        """Every parameter of the plant, its actuators and sensors, with its source."""
        return resolved_spacecraft(params, given)

    def sanity(self, params: SpacecraftParams, controller: Any) -> list[Any]:
        """Warnings about this spacecraft (see analysis/sanity.py)."""
        return planar_sanity(params, controller)

    def command_at_rest(self, params: SpacecraftParams, final: np.ndarray) -> np.ndarray:
        return np.zeros(len(self.axes))  # no force is needed to hold a free body at rest

    # --- the spacecraft frozen rigid (the baselines' designs, plants/baselines.py) -------
    def rigid_body(self, params: SpacecraftParams) -> RigidBody:
        return rigid_body(params)

    def rigid_motion(self, model: mujoco.MjModel, params: SpacecraftParams) -> RigidMotion:
        return rigid_motion(model, params)

    # --- what the sinks draw (drawing.py) ------------------------------------------------
    def tip_positions(self, traj: Trajectory) -> dict[str, np.ndarray]:
        return tip_positions(traj)

    def compare_trace(self, traj: Trajectory, stride: int) -> dict[str, Any]:
        return drawing.compare_trace(traj, stride)

    def compare_panels(self) -> tuple[tuple[int, int], list[tuple[str, str]]]:
        return drawing.COMPARE_PANELS

    def figure(self, traj: Trajectory, title: str = "") -> Any:
        return drawing.figure(traj, title)

    def recorder(self) -> Callable[..., Any]:
        return drawing.recorder()

    def live_view(self) -> Callable[..., Any]:
        from wbc_mujoco.plants.planar.live import LiveStream  # rerun only when asked

        return LiveStream

    def metrics(self, traj: Trajectory) -> SpacecraftMetrics:
        return spacecraft_metrics(traj)

    def metrics_from_dict(self, d: dict[str, Any]) -> SpacecraftMetrics:
        return SpacecraftMetrics.from_dict(d)

    # --- batches: variants that share one compiled model (sim/batch.py) ---------------
    def batch_structure(self, params: SpacecraftParams) -> SpacecraftParams:
        return batch.structure(params)

    def batch_model_fields(self, model: mujoco.MjModel, params: SpacecraftParams) -> dict[str, np.ndarray]:
        return batch.model_fields(model, params)

    def batch_reader(self, model: mujoco.MjModel, fields: dict[str, np.ndarray]) -> SpacecraftSensors:
        """The reader with each simulation's own load-cell calibration (its root springs)."""
        reader = self.reader(model)
        reader.calibrate(fields["tendon_stiffness"], fields["tendon_damping"])
        return reader

    def recorded_masses(self, params: SpacecraftParams, every_mass: bool) -> list[str]:
        """The masses a batch records: every one, or only the tips' (all the metrics need)."""
        names = mass_names(params)
        return names if every_mass else [names[i] for idx in tip_indices(params, names).values() for i in idx]


KIND: Final = PlanarSpacecraft()
