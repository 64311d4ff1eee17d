"""The spacecraft-grade actuators and sensors of a spacecraft (planar or six-DOF): the
``[actuators]`` and ``[sensors]`` tables as frozen, validated dataclasses. Everything is off by default
(the paper's ideal motors and perfect sensors), so every paper scenario stays as it is.

    [actuators]              forces = "motors" | "thrusters"; torque = "motors" | "thrusters" | "wheel"
    [actuators.saturation]   limits of the ideal motors (actuators/saturation.py)
    [actuators.thrusters]    the thruster set, its modulation, knowledge and thrust errors
    [[actuators.thrusters.set]]  an explicit set (default: eight at the bus corners)
    [actuators.wheel]        a reaction wheel (actuators/wheel.py); on a six-DOF bus each
                             wheel of the set (actuators/wheel_set.py)
    [sensors]                noise_scale; [sensors.NAME] per sensor or sensor group
                             (each kind's naming.py SENSOR_GROUPS), sensing/noise.py fields
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Final

from wbc_mujoco.actuators.allocation import PRIORITIES
from wbc_mujoco.actuators.modulation import ALIGNMENTS, PwmParams, SchmittParams
from wbc_mujoco.actuators.saturation import SaturationParams
from wbc_mujoco.actuators.thruster_drive import KNOWLEDGE, thrust_error_problems
from wbc_mujoco.actuators.thrusters import DEFAULT_MAX_THRUST_N, NITROGEN_ISP_S, ThrusterParams, ThrusterSet
from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.config.checks import check_bool, check_choice, check_finite, check_non_negative, check_positive
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.sensing.delay import whole_periods
from wbc_mujoco.sensing.noise import SensorNoiseModel, SensorNoiseParams

__all__ = [
    "FORCE_SOURCES",
    "MODULATIONS",
    "TORQUE_SOURCES",
    "ActuatorsParams",
    "SensorsParams",
    "ThrustersParams",
    "check_timing",
    "jet_dimension_problems",
    "sensor_noise_model",
]

FORCE_SOURCES: Final = ("motors", "thrusters")
TORQUE_SOURCES: Final = ("motors", "thrusters", "wheel")
MODULATIONS: Final = ("pwm", "schmitt", "throttled")


@dataclass(frozen=True)
class ThrustersParams:
    """Body-fixed thrusters (the ``[actuators.thrusters]`` table).

    Attributes:
        max_thrust_n, isp_s, response_time_s: each thruster's nominal thrust [N], specific
            impulse [s] and valve time constant [s]: the corner set's, and every jet's of an
            explicit ``set`` that does not give its own (``jets``).
        modulation: ``pwm`` (pulse width within the period), ``schmitt`` (hysteresis
            on/off for whole periods) or ``throttled`` (the allocated thrust, held).
        min_on_time_s, carry_remainder, alignment: the PWM's (actuators/modulation.py).
        schmitt_on_fraction, schmitt_off_fraction: the Schmitt trigger's thresholds.
        knowledge: what the controller integrates as applied: ``measured`` (the true
            average thrust) or ``commanded`` (commanded on-time x nominal thrust).
        thrust_error_bias: every thruster's true thrust is off by this fraction.
        thrust_error_std: and each by its own normal draw of this standard deviation
            (per run, from its seed), truncated where the thrust would be negative; at
            most 1 + thrust_error_bias.
        priority: at saturation, the allocation keeps the ``moment`` first (what an
            attitude control system does) or the whole wrench's ``direction``.
        set: an explicit thruster set; empty: eight at the corners of the bus box.
    """

    max_thrust_n: float = DEFAULT_MAX_THRUST_N
    isp_s: float = NITROGEN_ISP_S
    response_time_s: float = 0.0
    modulation: str = "pwm"
    min_on_time_s: float = 0.0
    carry_remainder: bool = True
    alignment: str = "leading"
    schmitt_on_fraction: float = 0.25
    schmitt_off_fraction: float = 0.15
    knowledge: str = "measured"
    thrust_error_bias: float = 0.0
    thrust_error_std: float = 0.0
    priority: str = "moment"
    set: tuple[ThrusterParams, ...] = ()

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "max_thrust_n", self.max_thrust_n)
        p.check(check_positive, "isp_s", self.isp_s)
        p.check(check_non_negative, "response_time_s", self.response_time_s)
        p.check(check_choice, "modulation", self.modulation, MODULATIONS)
        p.check(check_choice, "alignment", self.alignment, ALIGNMENTS)
        p.check(check_bool, "carry_remainder", self.carry_remainder)
        p.check(check_choice, "knowledge", self.knowledge, KNOWLEDGE)
        bias_ok = p.check(check_finite, "thrust_error_bias", self.thrust_error_bias)
        if p.check(check_non_negative, "thrust_error_std", self.thrust_error_std) and bias_ok:
            for err in thrust_error_problems(self.thrust_error_bias, self.thrust_error_std):
                p.add(err)
        p.check(check_choice, "priority", self.priority, PRIORITIES)
        try:
            self.modulator()
        except ParameterError as err:  # SchmittParams names its fields without the prefix
            for e in err.problems:
                name = f"schmitt_{e.field}" if e.field in ("on_fraction", "off_fraction") else e.field
                p.add(ParameterError(name, e.value, e.allowed))
        if not isinstance(self.set, tuple) or not all(isinstance(t, ThrusterParams) for t in self.set):
            p.add(ParameterError("set", self.set, "must be a tuple of ThrusterParams"))
        elif self.set:  # distinct names, positively spanning f_x, f_y, M_z; named as the file's "set"
            try:
                ThrusterSet(self.jets())
            except ParameterError as err:
                for e in err.problems:
                    p.add(ParameterError("set" if e.field == "thrusters" else f"set.{e.field}", e.value, e.allowed))
        p.raise_if_any()

    def jets(self) -> tuple[ThrusterParams, ...]:
        """The explicit set as flown: each jet's own fields, the group's where it gives none."""
        return tuple(t.inheriting(self.max_thrust_n, self.response_time_s, self.isp_s) for t in self.set)

    def modulator(self) -> PwmParams | SchmittParams | None:
        """The modulation's parameters (None: throttled)."""
        if self.modulation == "pwm":
            return PwmParams(self.min_on_time_s, self.carry_remainder, self.alignment)
        if self.modulation == "schmitt":
            return SchmittParams(self.schmitt_on_fraction, self.schmitt_off_fraction)
        return None


@dataclass(frozen=True)
class ActuatorsParams:
    """Which actuators move the bus (the ``[actuators]`` table); default: the ideal motors.

    Attributes:
        forces: ``motors`` (ideal force motors on the bus joints) or ``thrusters``.
        torque: ``motors``, ``thrusters`` (with forces = thrusters) or ``wheel``.
        saturation: limits of the ideal motors (None: unlimited).
        thrusters: the thrusters, when forces or torque is ``thrusters``.
        wheel: the reaction wheel, when torque is ``wheel``.
    """

    forces: str = "motors"
    torque: str = "motors"
    saturation: SaturationParams | None = None
    thrusters: ThrustersParams | None = None
    wheel: WheelParams | None = None

    def __post_init__(self) -> None:
        p = Problems()
        forces_ok = p.check(check_choice, "forces", self.forces, FORCE_SOURCES)
        torque_ok = p.check(check_choice, "torque", self.torque, TORQUE_SOURCES)
        if forces_ok and torque_ok:
            if self.torque == "thrusters" and self.forces != "thrusters":
                p.add(ParameterError("torque", self.torque, 'thrusters give the torque only with forces = "thrusters"'))
            if self.forces == "thrusters" and self.torque == "motors":
                p.add(ParameterError("torque", self.torque, 'with forces = "thrusters": "thrusters" or "wheel"'))
            if self.uses_thrusters and self.thrusters is None:
                object.__setattr__(self, "thrusters", ThrustersParams())
            if self.torque == "wheel" and self.wheel is None:
                object.__setattr__(self, "wheel", WheelParams())
            if self.thrusters is not None and not self.uses_thrusters:
                p.add(
                    ParameterError(
                        "thrusters",
                        "(table)",
                        'is used only with forces = "thrusters" in [actuators], and torque = "thrusters" or "wheel"',
                    )
                )
            if self.wheel is not None and self.torque != "wheel":
                p.add(ParameterError("wheel", "(table)", 'is used only with torque = "wheel" in [actuators] (add it)'))
            if self.saturation is not None and self.forces != "motors" and self.torque != "motors":
                p.add(ParameterError("saturation", "(table)", "limits the ideal motors; none is in use"))
        p.raise_if_any()

    @property
    def uses_thrusters(self) -> bool:
        return self.forces == "thrusters"

    @property
    def ideal(self) -> bool:
        """The paper's actuators: ideal, unlimited motors on all three axes."""
        return self.forces == "motors" and self.torque == "motors" and self.saturation is None


@dataclass(frozen=True)
class SensorsParams:
    """Sensor imperfections (the ``[sensors]`` table); default: perfect sensors.

    Attributes:
        noise_scale: multiplies every white noise, bias and bias drift below (the noise
            sweep's one knob); quantisation, ranges and timing stay.
        specs: (sensor or group name, its imperfections) pairs, in file order; a sensor's
            own entry overrides its group's.
    """

    noise_scale: float = 1.0
    specs: tuple[tuple[str, SensorNoiseParams], ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_non_negative, "noise_scale", self.noise_scale)
        if not isinstance(self.specs, tuple) or not all(
            isinstance(s, tuple) and len(s) == 2 and isinstance(s[1], SensorNoiseParams) for s in self.specs
        ):
            p.add(ParameterError("specs", self.specs, "must be (name, SensorNoiseParams) pairs"))
        p.raise_if_any()

    @property
    def active(self) -> bool:
        return any(s.changes_values or s.timed for _, s in self.specs)

    @property
    def timed(self) -> bool:
        """Whether any sensor samples slower than the control period or is delayed."""
        return any(s.timed for _, s in self.specs)

    def spec(self, name: str) -> SensorNoiseParams | None:
        return dict(self.specs).get(name)


def check_timing(actuators: ActuatorsParams, sensors: SensorsParams, period_s: float) -> list[ParameterError]:
    """What the control period decides: each sensor's sample interval and delay are whole
    periods, and a PWM minimum on-time fits in the period."""
    found: list[ParameterError] = []
    for name, spec in sensors.specs:
        for field_name in ("sample_interval_s", "delay_s"):
            try:
                whole_periods(field_name, getattr(spec, field_name), period_s)
            except ParameterError as err:
                found.append(err.within(f"sensors.{name}"))
    t = actuators.thrusters
    if actuators.uses_thrusters and t is not None and t.modulation == "pwm" and t.min_on_time_s > period_s * (1 + 1e-9):
        found.append(
            ParameterError(
                "actuators.thrusters.min_on_time_s", t.min_on_time_s, f"must fit in the control period ({period_s:g} s)"
            )
        )
    return found


def jet_dimension_problems(actuators: ActuatorsParams, spatial: bool) -> list[ParameterError]:
    """An explicit thruster set must be the bus's kind: (x, y) jets on a planar bus,
    (x, y, z) jets on a six-DOF one."""
    t = actuators.thrusters
    if t is None or not actuators.uses_thrusters or not t.set:
        return []
    want, shape = (3, "(x, y, z)") if spatial else (2, "(x, y)")
    kind = "a six-DOF" if spatial else "a planar"
    return [
        ParameterError(
            f"actuators.thrusters.set[{i}].position_m", list(jet.position_m), f"{kind} bus's jets are {shape}"
        )
        for i, jet in enumerate(t.set)
        if len(jet.position_m) != want
    ]


def sensor_noise_model(
    model: Any,
    sensors: SensorsParams,
    groups: tuple[str, ...],
    members: Callable[[str], tuple[str, ...]],
    period_s: float,
) -> SensorNoiseModel | None:
    """The ``[sensors]`` imperfections on the named sensors of a compiled model, or None
    (perfect sensors). A group's figures apply to each of its sensors (``members``), a
    sensor's own table overrides its group's; white noise, bias and drift are scaled by
    ``noise_scale``."""
    if not sensors.specs:
        return None
    from wbc_mujoco.plants.mjcf import sensor_slice

    scale = sensors.noise_scale
    per_sensor: dict[str, SensorNoiseParams] = {}
    for name, spec in sorted(sensors.specs, key=lambda item: item[0] not in groups):
        scaled = dataclasses.replace(
            spec,
            white_std=spec.white_std * scale,
            bias=spec.bias * scale,
            bias_walk_std_per_sqrt_s=spec.bias_walk_std_per_sqrt_s * scale,
        )
        per_sensor.update(dict.fromkeys(members(name) if name in groups else (name,), scaled))
    slices = {name: sensor_slice(model, name) for name in per_sensor}
    return SensorNoiseModel(slices, per_sensor, period_s)
