"""A set of reaction wheels for a six-DOF bus: its geometry, allocation and motor drive.

Each wheel i spins about a fixed unit axis ``a_i`` (bus frame) on a hinge at the bus
centre (built by ``plants/spacecraft6/build.py``); its motor applies ``tau_i`` to the rotor
and ``-tau_i a_i`` to the bus. With only the wheels acting, the spacecraft's angular
momentum about its mass centre is conserved: the bus turns by trading momentum with them.

**Layouts** (``WheelParams.layout``): ``pyramid`` (the default), four wheels whose axes lean
by the cant angle beta from the bus z axis, at azimuths 0, 90, 180 and 270 deg,
``a_k = (sin beta cos psi_k, sin beta sin psi_k, cos beta)``; at beta = arccos(1/sqrt 3) =
54.74 deg, ``A A^T = (4/3) I``: the same torque and momentum capacity about every axis,
and any one wheel may fail with the other three still spanning the space. ``orthogonal``:
three wheels along the bus x, y and z axes (``A = I``).

**Allocation**: the controller's torque command is in world axes (the ideal motors'); it
is turned into the bus frame with the *sensed* attitude, ``M_b = R^T M``, and the wheel
torques are the minimum-norm solution of ``-A tau = M_b``, ``tau = -A^+ M_b`` with ``A^+ =
A^T (A A^T)^-1`` (for a pyramid the momentum's null-space direction (1, -1, 1, -1) / 2 is
left alone). Where a wheel would exceed ``max_torque_nm`` the whole vector is scaled down
(keeping the torque's direction); a wheel at its speed limit gives no torque that would
spin it faster (as the planar wheel, ``actuators/wheel.py``), the others keep theirs.

The bus torque the spacecraft *knows* it delivered, ``-R A tau`` with the allocation's
sensed attitude, is what ``bus_torque()`` reports (world axes, held over the period).

The linear analysis drives the actuators without an observation (``analysis/linearise``):
the set then takes the bus attitude from the plant's state. At the analysed equilibrium
the torque command is zero, so the sensed and the true attitude give the same
linearisation (they differ in ``dR u``, second order there).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Final

import numpy as np

from wbc_mujoco.actuators.thrusters import spatial_rotation
from wbc_mujoco.actuators.wheel import PYRAMID_CANT_DEG, WheelParams, speed_limited
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.sensing.observation import Observation

if TYPE_CHECKING:
    from wbc_mujoco.sim.plant import Plant

__all__ = ["TORQUE_COLUMNS", "WheelSetActuator", "rotors_inertia", "wheel_axes"]

TORQUE_COLUMNS: Final = (3, 4, 5)  # the six-DOF command's torque about world x, y, z


def wheel_axes(params: WheelParams) -> np.ndarray:
    """(n, 3) the spin axes of the set, bus frame (module docstring)."""
    if (params.layout or "pyramid") == "orthogonal":
        return np.eye(3)
    beta = math.radians(PYRAMID_CANT_DEG if params.cant_angle_deg is None else params.cant_angle_deg)
    psi = np.radians([0.0, 90.0, 180.0, 270.0])
    return np.stack([np.sin(beta) * np.cos(psi), np.sin(beta) * np.sin(psi), np.full(4, np.cos(beta))], axis=1)


def rotors_inertia(params: WheelParams) -> np.ndarray:
    """(3, 3) the set's rotors' inertia about the bus centre, bus axes: each a thin disc,
    I_w / 2 across its spin axis and I_w along it."""
    i_w = params.inertia_kgm2
    return sum(
        (i_w / 2.0 * (np.eye(3) - np.outer(a, a)) + i_w * np.outer(a, a) for a in wheel_axes(params)), np.zeros((3, 3))
    )


class WheelSetActuator:
    """World torque command (columns 3-5 of the six-DOF command) -> the wheel motors' ctrl.

    Args:
        params: each wheel's figures and the layout.
        motors: the MuJoCo actuators that drive the rotor hinges, one per axis.
        joints: the rotor hinges, in the same order.
        bus_joint: the bus's free joint (its angular velocity, bus axes, for the rotors'
            absolute rates).
    """

    exact_work: Final = True  # gear-1 motors on hinges, held over the period
    torque_columns: Final = TORQUE_COLUMNS

    def __init__(self, params: WheelParams, motors: tuple[str, ...], joints: tuple[str, ...], bus_joint: str) -> None:
        self.params = params
        self.axes = wheel_axes(params)
        if len(motors) != len(self.axes) or len(joints) != len(self.axes):
            raise ParameterError("motors", motors, f"one motor and one hinge per wheel ({len(self.axes)})")
        self.motors, self.joints, self.bus_joint = motors, joints, bus_joint
        matrix = self.axes.T  # (3, n): torque on the rotors -> their sum of axis torques
        self.pinv = matrix.T @ np.linalg.inv(matrix @ matrix.T)  # (n, 3): A^+
        self._ctrl: np.ndarray | None = None

    def bind(self, plant: Plant) -> None:
        """The motors' ctrl columns and the live rotor and bus rates (the tachometers)."""
        model = plant.model
        self._ctrl = plant.ctrl
        self._cols = np.array([model.actuator(m).id for m in self.motors], dtype=int)
        self._spin = np.array([int(model.joint(j).dofadr[0]) for j in self.joints], dtype=int)
        bus = int(model.joint(self.bus_joint).dofadr[0])
        self._bus_omega = np.arange(bus + 3, bus + 6)  # the free joint's angular velocity, bus axes
        self._qvel = plant.qvel
        self._qpos = plant.qpos
        bus_q = int(model.joint(self.bus_joint).qposadr[0])
        self._bus_quat = np.arange(bus_q + 3, bus_q + 7)
        self.nsim = plant.nsim
        self.reset()

    def reset(self, seeds: np.ndarray | None = None) -> None:
        n = self.nsim if self._ctrl is not None else 0
        self.limited = np.zeros(n)
        self.torque = np.zeros((n, len(self.axes)))
        self._known = np.zeros((n, 3))

    @property
    def speed_rad_per_s(self) -> np.ndarray:
        """(B, n) each rotor's speed relative to the bus (its tachometer), now."""
        return self._qvel[:, self._spin]

    def momentum_nms(self) -> np.ndarray:
        """(B, n) each rotor's absolute spin momentum I_w (a_i . omega_bus + phi_i') [N m s]."""
        omega = self._qvel[:, self._bus_omega]  # bus axes
        return self.params.inertia_kgm2 * (omega @ self.axes.T + self.speed_rad_per_s)

    def motor_torques(self, bus_torque_b: np.ndarray, speed_rad_per_s: np.ndarray) -> np.ndarray:
        """(B, n) motor torques on the rotors [N m] for wanted (B, 3) bus torques, bus frame."""
        tau = -np.asarray(bus_torque_b, dtype=float) @ self.pinv.T  # -A^+ M_b
        peak = np.abs(tau).max(axis=1, initial=0.0)
        limit_t, limit_w = self.params.max_torque_nm, self.params.max_speed_rad_per_s
        tau = tau * np.minimum(1.0, limit_t / np.where(peak > 0, peak, 1.0))[:, None]
        return speed_limited(tau, speed_rad_per_s, limit_w)

    def channels(self) -> dict[str, Callable[[], np.ndarray]]:
        """Ground truth: each wheel's speed and momentum now, and whether last period's torque was cut."""
        return {
            "wheel_speed_rad_s": lambda: self.speed_rad_per_s,
            "wheel_momentum_nms": self.momentum_nms,
            "wheel_limited": lambda: self.limited,
        }

    def drive(self, command: np.ndarray, obs: Observation | None, period_steps: int) -> Iterator[int]:
        if self._ctrl is None:
            raise UsageError("bind() the wheel set to a plant first")
        attitude = self._qpos[:, self._bus_quat] if obs is None or obs.attitude is None else obs.attitude
        rotation = spatial_rotation(attitude)[:, :3, :3]  # bus -> world (the analysis: the state's)
        wanted_w = np.asarray(command, dtype=float)[:, list(self.torque_columns)]
        wanted_b = np.einsum("bji,bj->bi", rotation, wanted_w)  # R^T M
        tau = self.motor_torques(wanted_b, self.speed_rad_per_s)
        achieved_b = -tau @ self.axes  # -A tau, bus frame
        self.limited = (
            np.abs(achieved_b - wanted_b).max(axis=1) > 1e-12 * (1.0 + np.abs(wanted_b).max(axis=1))
        ).astype(float)
        self.torque = tau
        self._known = np.einsum("bij,bj->bi", rotation, achieved_b)
        self._ctrl[:, self._cols] = tau
        yield period_steps

    def delivered(self) -> np.ndarray | None:
        return None  # the reader takes the bus torque from the motors' actuatorfrc sensors

    def bus_torque(self) -> np.ndarray:
        """(B, 3) the torque on the bus over the last period, world axes, by the sensed attitude [N m]."""
        return self._known
