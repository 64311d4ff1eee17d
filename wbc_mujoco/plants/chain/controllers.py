"""The ``[controller]`` types of a 1-D chain, each a frozen spec that makes its controller
from the chain's parameters (the paper's design rules: Zc = 0.5 sqrt(k0 m0), Z0 = Z =
sqrt(k1 m1), Sec. 2.2; the PID tuned as a triple pole for the actuator on its own)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

from wbc_mujoco.config.checks import check_bool, check_non_negative, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.classic_wbc import IdealWbc, PidGains, PidWbc
from wbc_mujoco.controllers.force_wbc import ZC_FACTOR, ForceWbc, ForceWbcGains
from wbc_mujoco.errors import Problems
from wbc_mujoco.plants.baselines import LqrOracleSpec, RigidPdSpec
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.plants.specs import ControllerSpec, optional_positive
from wbc_mujoco.references import Reference

__all__ = ["CONTROLLERS", "ChainForceWbcSpec", "ChainLqrOracleSpec", "ChainRigidPdSpec", "IdealWbcSpec", "PidWbcSpec"]


def _chain_z0(chain: ChainParams) -> float:
    """Z = sqrt(k1 m1): the first spring and first mass (Eq. 8)."""
    return math.sqrt(chain.stiffnesses_n_per_m[0] * chain.masses_kg[0])


@dataclass(frozen=True)
class ChainForceWbcSpec(ControllerSpec):
    """Force WBC of a 1-D chain (Eqs. 9-11): Zc = 0.5 sqrt(k0 m0), Z0 = sqrt(k1 m1) by default."""

    k0_n_per_m: float = 50.0
    zc_ns_per_m: float | None = None
    z0_ns_per_m: float | None = None
    use_interface: bool = True

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "k0_n_per_m", self.k0_n_per_m)
        p.check(optional_positive, "zc_ns_per_m", self.zc_ns_per_m)
        p.check(optional_positive, "z0_ns_per_m", self.z0_ns_per_m)
        p.check(check_bool, "use_interface", self.use_interface)
        p.raise_if_any()

    def gains(self, chain: ChainParams) -> ForceWbcGains:
        zc = self.zc_ns_per_m or ZC_FACTOR * math.sqrt(self.k0_n_per_m * chain.actuator_mass_kg)
        z0 = self.z0_ns_per_m or _chain_z0(chain)
        return ForceWbcGains(k0=(self.k0_n_per_m,), zc=(zc,), z0=(z0,), use_interface=self.use_interface)

    def make(self, plant: ChainParams, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        return ForceWbc(self.gains(plant), reference)

    def tunable(self, plant: ChainParams) -> dict[str, float]:
        """The loop gain ``wbc-mujoco tune`` scales (Zc follows k0 unless zc_ns_per_m is given)."""
        return {"k0_n_per_m": self.k0_n_per_m}

    def describe(self, plant: ChainParams) -> dict[str, Any]:
        g = self.gains(plant)
        return {"k0": list(g.k0), "zc": list(g.zc), "z0": list(g.z0), "units": "k0: N/m; zc, z0: N s/m"}


@dataclass(frozen=True)
class IdealWbcSpec(ControllerSpec):
    """Classic WBC with an ideal actuator (Fig. 1, Eqs. 2-3, 7-8); Z = sqrt(k1 m1) by default."""

    z_ns_per_m: float | None = None

    def __post_init__(self) -> None:
        optional_positive("z_ns_per_m", self.z_ns_per_m)

    def make(self, plant: ChainParams, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        return IdealWbc(self.z_ns_per_m or _chain_z0(plant), reference)

    def describe(self, plant: ChainParams) -> dict[str, Any]:
        return {"z": self.z_ns_per_m or _chain_z0(plant), "units": "z: N s/m"}


@dataclass(frozen=True)
class PidWbcSpec(ControllerSpec):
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
        p.check(optional_positive, "z_ns_per_m", self.z_ns_per_m)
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

    def make(self, plant: ChainParams, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        return PidWbc(self.z_ns_per_m or _chain_z0(plant), self.pid(), reference)

    def describe(self, plant: ChainParams) -> dict[str, Any]:
        pid = self.pid()
        return {
            "z": self.z_ns_per_m or _chain_z0(plant),
            "kp": pid.kp,
            "ki": pid.ki,
            "kd": pid.kd,
            "units": "z: N s/m; kp: N/m, ki: N/(m s), kd: N s/m",
        }


def _kind() -> Any:
    from wbc_mujoco.plants.chain.kind import KIND  # the kind imports this module

    return KIND


@dataclass(frozen=True)
class ChainRigidPdSpec(RigidPdSpec):
    """The rigid PD on the actuator's x, tuned for the chain frozen rigid (M = m0 + sum m_i),
    with its optional filter and shaper (``plants/baselines.RigidPdSpec``)."""

    def kind(self) -> Any:
        return _kind()


@dataclass(frozen=True)
class ChainLqrOracleSpec(LqrOracleSpec):
    """The ORACLE LQR of the chain (``plants/baselines.LqrOracleSpec``)."""

    def kind(self) -> Any:
        return _kind()


CONTROLLERS: Final[dict[str, type]] = {
    "force_wbc": ChainForceWbcSpec,
    "ideal_wbc": IdealWbcSpec,
    "pid_wbc": PidWbcSpec,
    "rigid_pd": ChainRigidPdSpec,
    "lqr_oracle": ChainLqrOracleSpec,
}
