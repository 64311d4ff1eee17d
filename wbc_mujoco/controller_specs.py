"""The ``[controller]`` table of a scenario: one frozen spec per controller type.

A spec holds what the file says (every field optional, defaults from the paper or the
core issue) and makes the controller for a given plant. Impedances left out follow the
paper's rules (Sec. 2.2 and 3.1).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Protocol

from wbc_mujoco.controllers import Controller
from wbc_mujoco.controllers.classic_wbc import IdealWbc, PidGains, PidWbc
from wbc_mujoco.controllers.force_wbc import MOMENT_AXES, ZC_FACTOR, ForceWbc, ForceWbcGains
from wbc_mujoco.errors import Problems
from wbc_mujoco.params import BusParams, ChainParams, check_bool, check_choice, check_non_negative, check_positive
from wbc_mujoco.references import Reference


def _optional_positive(name: str, value: float | None) -> None:
    if value is not None:
        check_positive(name, value)


class ControllerSpec(Protocol):
    def make(self, plant: BusParams | ChainParams, reference: Reference) -> Controller: ...


@dataclass(frozen=True)
class PlanarForceWbcSpec:
    """Force WBC of a planar spacecraft (Eqs. 12-15); defaults are the core issue's.

    Z0 follows Sec. 3.1 from the *design* lattice values (Table 1 unless set), so changing
    the spacecraft does not silently re-tune the controller; zc*/z0* set impedances directly.
    """

    k0x_n_per_m: float = 1000.0
    k0y_n_per_m: float = 1000.0
    kt_nm_per_rad: float = 500.0
    moment_axis: str = "system_com"
    use_interface: bool = True
    design_kx_n_per_m: float = 7000.0
    design_ky_n_per_m: float = 8000.0
    design_kd_n_per_m: float = 10000.0
    design_mass_kg: float = 0.2
    thrust_moment_in_torque_integral: bool = False
    zcx: float | None = None
    zcy: float | None = None
    zct: float | None = None
    z0x: float | None = None
    z0y: float | None = None
    z0t: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("zcx", "zcy", "zct", "z0x", "z0y", "z0t"):
            p.check(_optional_positive, name, getattr(self, name))
        for name in (
            "k0x_n_per_m",
            "k0y_n_per_m",
            "kt_nm_per_rad",
            "design_kx_n_per_m",
            "design_ky_n_per_m",
            "design_kd_n_per_m",
            "design_mass_kg",
        ):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_bool, "use_interface", self.use_interface)
        p.check(check_bool, "thrust_moment_in_torque_integral", self.thrust_moment_in_torque_integral)
        p.check(check_choice, "moment_axis", self.moment_axis, MOMENT_AXES)
        p.raise_if_any()
        self.gains(BusParams())  # validates the rest

    def gains(self, bus: BusParams) -> ForceWbcGains:
        base = ForceWbcGains.planar(
            bus,
            self.k0x_n_per_m,
            self.k0y_n_per_m,
            self.kt_nm_per_rad,
            self.design_kx_n_per_m,
            self.design_ky_n_per_m,
            self.design_kd_n_per_m,
            self.design_mass_kg,
            use_interface=self.use_interface,
            moment_axis=self.moment_axis,
            thrust_moment_in_torque_integral=self.thrust_moment_in_torque_integral,
        )
        zc = tuple(o if o is not None else z for o, z in zip((self.zcx, self.zcy, self.zct), base.zc, strict=True))
        z0 = tuple(o if o is not None else z for o, z in zip((self.z0x, self.z0y, self.z0t), base.z0, strict=True))
        return dataclasses.replace(base, zc=zc, z0=z0)

    def make(self, plant: BusParams | ChainParams, reference: Reference) -> Controller:
        assert isinstance(plant, BusParams)
        return ForceWbc(self.gains(plant), reference)


def _chain_z0(chain: ChainParams) -> float:
    """Z = sqrt(k1 m1): the first spring and first mass (Eq. 8)."""
    return math.sqrt(chain.stiffnesses_n_per_m[0] * chain.masses_kg[0])


@dataclass(frozen=True)
class ChainForceWbcSpec:
    """Force WBC of a 1-D chain (Eqs. 9-11): Zc = 0.5 sqrt(k0 m0), Z0 = sqrt(k1 m1) by default."""

    k0_n_per_m: float = 50.0
    zc_ns_per_m: float | None = None
    z0_ns_per_m: float | None = None
    use_interface: bool = True

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "k0_n_per_m", self.k0_n_per_m)
        p.check(_optional_positive, "zc_ns_per_m", self.zc_ns_per_m)
        p.check(_optional_positive, "z0_ns_per_m", self.z0_ns_per_m)
        p.check(check_bool, "use_interface", self.use_interface)
        p.raise_if_any()

    def gains(self, chain: ChainParams) -> ForceWbcGains:
        zc = self.zc_ns_per_m or ZC_FACTOR * math.sqrt(self.k0_n_per_m * chain.actuator_mass_kg)
        z0 = self.z0_ns_per_m or _chain_z0(chain)
        return ForceWbcGains(k0=(self.k0_n_per_m,), zc=(zc,), z0=(z0,), use_interface=self.use_interface)

    def make(self, plant: BusParams | ChainParams, reference: Reference) -> Controller:
        assert isinstance(plant, ChainParams)
        return ForceWbc(self.gains(plant), reference)


@dataclass(frozen=True)
class IdealWbcSpec:
    """Classic WBC with an ideal actuator (Fig. 1, Eqs. 2-3, 7-8); Z = sqrt(k1 m1) by default."""

    z_ns_per_m: float | None = None

    def __post_init__(self) -> None:
        _optional_positive("z_ns_per_m", self.z_ns_per_m)

    def make(self, plant: BusParams | ChainParams, reference: Reference) -> Controller:
        assert isinstance(plant, ChainParams)
        return IdealWbc(self.z_ns_per_m or _chain_z0(plant), reference)


@dataclass(frozen=True)
class PidWbcSpec:
    """Classic WBC with a PID sub-controller on an actuator of mass m0 (Sec. 2.1, Fig. 3).

    The PID is tuned "for the actuator on its own": a closed-loop triple pole at
    omega_rad_s for a free mass tuning_mass_kg (Kp = 3 m w^2, Ki = m w^3, Kd = 3 m w).
    kp, ki, kd, if given, replace the tuned values.
    """

    z_ns_per_m: float | None = None
    tuning_mass_kg: float = 1.0
    omega_rad_s: float = 10.0
    kp: float | None = None
    ki: float | None = None
    kd: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        p.check(_optional_positive, "z_ns_per_m", self.z_ns_per_m)
        p.check(check_positive, "tuning_mass_kg", self.tuning_mass_kg)
        p.check(check_positive, "omega_rad_s", self.omega_rad_s)
        for name in ("kp", "ki", "kd"):
            if getattr(self, name) is not None:
                p.check(check_non_negative, name, getattr(self, name))
        p.raise_if_any()
        self.pid()  # validates the rest

    def pid(self) -> PidGains:
        tuned = PidGains.triple_pole(self.tuning_mass_kg, self.omega_rad_s)
        return PidGains(
            kp=tuned.kp if self.kp is None else self.kp,
            ki=tuned.ki if self.ki is None else self.ki,
            kd=tuned.kd if self.kd is None else self.kd,
        )

    def make(self, plant: BusParams | ChainParams, reference: Reference) -> Controller:
        assert isinstance(plant, ChainParams)
        return PidWbc(self.z_ns_per_m or _chain_z0(plant), self.pid(), reference)


SPACECRAFT_CONTROLLERS: dict[str, type] = {"force_wbc": PlanarForceWbcSpec}
CHAIN_CONTROLLERS: dict[str, type] = {"force_wbc": ChainForceWbcSpec, "ideal_wbc": IdealWbcSpec, "pid_wbc": PidWbcSpec}
