"""A reaction wheel for the planar attitude loop: its parameters and its motor drive.

The rotor is a body inside the bus, centred on the bus centre, on a hinge about z (built
by the plant kind, ``plants/planar/build.py``); a motor on that hinge applies torque
``tau`` to the rotor and ``-tau`` to the bus. With the wheel alone acting the total
angular momentum about z is conserved,

    H = I_bus theta' + I_w (theta' + phi') + (panels)   (phi: the hinge angle, relative),

so a rigid bus slews by ``I_bus dtheta = -I_w dpsi``, ``psi = theta + phi`` the rotor's
absolute angle (``I_bus``: the bus body without its rotor).

The drive takes the torque the controller wants *on the bus*, M_z, and sets the motor
torque ``tau = -M_z`` clipped to ``max_torque_nm``. Speed limit: at or beyond
``max_speed_rad_per_s`` (relative to the bus, as its tachometer reads it) the motor gives
no torque in the direction that would spin the wheel faster; the other direction stays
available. It reads the speed once per control period, so the wheel can pass the limit by
at most one period's acceleration, ``max_torque (1/I_w + 1/I_bus) T``.

Default figures: a microsatellite wheel of I_w = 1.364e-3 kg m^2, 0.9 kg, 0.1 N m and
7000 rpm (733 rad/s, about 1.0 N m s of momentum): the 1 N m s / 0.1 N m class of wheel
that a 50 kg bus carries.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np

from wbc_mujoco.config.checks import check_at_most, check_choice, check_positive
from wbc_mujoco.errors import Problems, UsageError
from wbc_mujoco.sensing.observation import Observation

if TYPE_CHECKING:
    from wbc_mujoco.sim.plant import Plant

__all__ = ["LAYOUTS", "PYRAMID_CANT_DEG", "RPM_TO_RAD_PER_S", "WheelActuator", "WheelParams", "speed_limited"]

RPM_TO_RAD_PER_S: Final = 2 * math.pi / 60


LAYOUTS: Final = ("pyramid", "orthogonal")  # a six-DOF bus's wheel sets (actuators/wheel_set.py)
PYRAMID_CANT_DEG: Final = math.degrees(math.acos(1.0 / math.sqrt(3.0)))  # 54.7356: equal capacity on x, y, z


@dataclass(frozen=True)
class WheelParams:
    """A reaction wheel (the ``[actuators.wheel]`` table): one about the bus z axis of a
    planar bus, or each wheel of a six-DOF bus's set.

    Attributes:
        inertia_kgm2: rotor inertia about its spin axis I_w.
        mass_kg: rotor mass; part of the bus mass m0 (the bus body keeps m0 - mass_kg).
        max_torque_nm: motor torque limit.
        max_speed_rad_per_s: speed limit relative to the bus.
        layout: a six-DOF bus's set: ``pyramid`` (four wheels, the default) or
            ``orthogonal`` (three, along the bus axes); None on a planar bus (one wheel).
        cant_angle_deg: the pyramid's spin axes from the bus z axis [deg]; None: 54.74,
            arccos(1 / sqrt 3), the equal-capacity pyramid.
    """

    inertia_kgm2: float = 1.364e-3
    mass_kg: float = 0.9
    max_torque_nm: float = 0.1
    max_speed_rad_per_s: float = 7000 * RPM_TO_RAD_PER_S
    layout: str | None = None
    cant_angle_deg: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("inertia_kgm2", "mass_kg", "max_torque_nm", "max_speed_rad_per_s"):
            p.check(check_positive, name, getattr(self, name))
        if self.layout is not None:
            p.check(check_choice, "layout", self.layout, LAYOUTS)
        if self.cant_angle_deg is not None and p.check(check_positive, "cant_angle_deg", self.cant_angle_deg):
            p.check(check_at_most, "cant_angle_deg", self.cant_angle_deg, 85.0)
        p.raise_if_any()

    @property
    def max_momentum_nms(self) -> float:
        """Momentum relative to the bus at the speed limit [N m s]."""
        return self.inertia_kgm2 * self.max_speed_rad_per_s


def speed_limited(tau: np.ndarray, speed_rad_per_s: np.ndarray, limit_rad_per_s: float) -> np.ndarray:
    """The motor torques with those cut to zero that would spin a rotor at or beyond its speed
    limit (relative to the bus) faster still; the other direction stays available."""
    faster = ((speed_rad_per_s >= limit_rad_per_s) & (tau > 0)) | ((speed_rad_per_s <= -limit_rad_per_s) & (tau < 0))
    return np.where(faster, 0.0, tau)


class WheelActuator:
    """Bus-torque command (column ``column`` of the command) -> the wheel motor's ctrl.

    Args:
        params: the wheel.
        motor: the MuJoCo actuator that drives the rotor hinge.
        joint: the rotor hinge.
        bus_joint: the bus's hinge (for the rotor's absolute rate).
        column: the command entry that is the bus torque.
    """

    exact_work: Final = True  # a gear-1 motor on a hinge, held over the period

    def __init__(self, params: WheelParams, motor: str, joint: str, bus_joint: str, column: int = 2) -> None:
        self.params, self.motor, self.joint, self.bus_joint, self.column = params, motor, joint, bus_joint, column
        self.torque_columns = (column,)  # the command entries bus_torque() gives
        self._ctrl: np.ndarray | None = None

    def bind(self, plant: Plant) -> None:
        """The motor's ctrl column and the live rotor and bus rates (the tachometer)."""
        model = plant.model
        self._ctrl = plant.ctrl
        self._col = model.actuator(self.motor).id
        self._spin = int(model.joint(self.joint).dofadr[0])
        self._bus = int(model.joint(self.bus_joint).dofadr[0])
        self._qvel = plant.qvel
        self.nsim = plant.nsim
        self.reset()

    def reset(self, seeds: np.ndarray | None = None) -> None:
        self.limited = np.zeros(self.nsim) if self._ctrl is not None else np.zeros(0)
        self.torque = np.zeros_like(self.limited)

    @property
    def speed_rad_per_s(self) -> np.ndarray:
        """(B,) the rotor's speed relative to the bus (the tachometer), now."""
        return self._qvel[:, self._spin]

    def momentum_nms(self) -> np.ndarray:
        """(B,) the rotor's absolute spin momentum I_w (theta' + phi') [N m s], now."""
        return self.params.inertia_kgm2 * (self._qvel[:, self._bus] + self._qvel[:, self._spin])

    def motor_torque(self, bus_torque_nm: np.ndarray, speed_rad_per_s: np.ndarray) -> np.ndarray:
        """(B,) motor torque on the rotor [N m] for wanted (B,) bus torques at these speeds."""
        limit_t, limit_w = self.params.max_torque_nm, self.params.max_speed_rad_per_s
        tau = np.clip(-np.asarray(bus_torque_nm, dtype=float), -limit_t, limit_t)
        return speed_limited(tau, speed_rad_per_s, limit_w)

    def channels(self) -> dict[str, Callable[[], np.ndarray]]:
        """Ground truth: wheel speed and momentum now, and whether last period's torque was cut."""
        return {
            "wheel_speed_rad_s": lambda: self.speed_rad_per_s,
            "wheel_momentum_nms": self.momentum_nms,
            "wheel_limited": lambda: self.limited,
        }

    def drive(self, command: np.ndarray, obs: Observation | None, period_steps: int) -> Iterator[int]:
        if self._ctrl is None:
            raise UsageError("bind() the wheel to a plant first")
        wanted = command[:, self.column]
        tau = self.motor_torque(wanted, self.speed_rad_per_s)
        self.limited = (tau != -wanted).astype(float)
        self.torque = tau
        self._ctrl[:, self._col] = tau
        yield period_steps

    def delivered(self) -> np.ndarray | None:
        return None  # the reader takes the bus torque from the motor's actuatorfrc sensor

    def bus_torque(self) -> np.ndarray:
        """(B, 1) the torque on the bus over the last period [N m] (minus the motor's)."""
        return -self.torque[:, None]
