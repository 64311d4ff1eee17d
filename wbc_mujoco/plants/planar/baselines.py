"""The planar spacecraft's baseline ``[controller]`` types: the rigid PD (with its filters and
shapers) and the ORACLE LQR of ``plants/baselines.py``, and the classic WBC with a PID
sub-controller per axis (the paper's Sec. 2.2 idea in 2-D)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from wbc_mujoco.config.checks import check_bool, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.classic_wbc import PidGains, PidWbc
from wbc_mujoco.controllers.force_wbc import Z0_FACTOR
from wbc_mujoco.controllers.rigid_pd import RigidBody
from wbc_mujoco.errors import Problems
from wbc_mujoco.plants.baselines import LqrOracleSpec, RigidPdSpec
from wbc_mujoco.plants.planar.params import (
    TABLE1_KD_N_PER_M,
    TABLE1_KX_N_PER_M,
    TABLE1_KY_N_PER_M,
    TABLE1_MASS_KG,
    SpacecraftParams,
)
from wbc_mujoco.plants.specs import ControllerSpec, optional_positive
from wbc_mujoco.references import Reference

__all__ = ["PlanarLqrOracleSpec", "PlanarPidWbcSpec", "PlanarRigidPdSpec"]


def _kind() -> Any:
    from wbc_mujoco.plants.planar.kind import KIND  # the kind imports this module

    return KIND


@dataclass(frozen=True)
class PlanarRigidPdSpec(RigidPdSpec):
    """The rigid PD on x, y and theta (``plants/baselines.RigidPdSpec``), plus:

    Attributes:
        attitude_frequency_rad_s: wn of the theta axis (default: natural_frequency_rad_s).
        mass_centre: work about the nominal mass centre (``controllers/rigid_pd.py``); false:
            about the bus centre, as if the mass centre were there.
    """

    attitude_frequency_rad_s: float | None = None
    mass_centre: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        p = Problems()
        p.check(optional_positive, "attitude_frequency_rad_s", self.attitude_frequency_rad_s)
        p.check(check_bool, "mass_centre", self.mass_centre)
        p.raise_if_any()

    def kind(self) -> Any:
        return _kind()

    def frequencies(self, n_axes: int) -> tuple[float, ...]:
        wn = self.natural_frequency_rad_s
        return (wn, wn, wn if self.attitude_frequency_rad_s is None else self.attitude_frequency_rad_s)

    def tunable(self, plant: Any) -> dict[str, float]:
        """wn of the translation axes and of the attitude, scaled apart."""
        wn = float(self.natural_frequency_rad_s)
        theta = wn if self.attitude_frequency_rad_s is None else float(self.attitude_frequency_rad_s)
        return {"natural_frequency_rad_s": wn, "attitude_frequency_rad_s": theta}

    def com_offset(self, body: RigidBody) -> tuple[float, float] | None:
        return body.com_offset_m if self.mass_centre else None


@dataclass(frozen=True)
class PlanarLqrOracleSpec(LqrOracleSpec):
    """The ORACLE LQR of the planar spacecraft (``plants/baselines.LqrOracleSpec``)."""

    def kind(self) -> Any:
        return _kind()


@dataclass(frozen=True)
class PlanarPidWbcSpec(ControllerSpec):
    """Classic WBC on each bus axis (Eqs. 3 and 8 per axis, the Sec. 2.2 idea in 2-D): the
    bus follows c = r/2 + b through a PID per axis, tuned for the bus on its own (a
    closed-loop triple pole at omega for a free m0, m0, I0; Kp = 3 m w^2, Ki = m w^3,
    Kd = 3 m w), or for tuning_mass_kg / tuning_inertia_kgm2 if given. Z per axis as the
    force WBC's Z0 (Sec. 3.1): sqrt(kx m), sqrt(ky m), sqrt(kd m) of the design lattice
    (Table 1 unless set), or z* directly.
    """

    omega_rad_s: float = 10.0
    attitude_omega_rad_s: float | None = None
    tuning_mass_kg: float | None = None
    tuning_inertia_kgm2: float | None = None
    design_kx_n_per_m: float = TABLE1_KX_N_PER_M
    design_ky_n_per_m: float = TABLE1_KY_N_PER_M
    design_kd_n_per_m: float = TABLE1_KD_N_PER_M
    design_mass_kg: float = TABLE1_MASS_KG
    zx: float | None = None
    zy: float | None = None
    zt: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("omega_rad_s", "design_kx_n_per_m", "design_ky_n_per_m", "design_kd_n_per_m", "design_mass_kg"):
            p.check(check_positive, name, getattr(self, name))
        for name in ("attitude_omega_rad_s", "tuning_mass_kg", "tuning_inertia_kgm2", "zx", "zy", "zt"):
            p.check(optional_positive, name, getattr(self, name))
        p.raise_if_any()

    def impedances(self) -> tuple[float, float, float]:
        m = self.design_mass_kg
        rule = (
            Z0_FACTOR * math.sqrt(self.design_kx_n_per_m * m),
            Z0_FACTOR * math.sqrt(self.design_ky_n_per_m * m),
            Z0_FACTOR * math.sqrt(self.design_kd_n_per_m * m),
        )
        return tuple(o if o is not None else z for o, z in zip((self.zx, self.zy, self.zt), rule, strict=True))  # type: ignore[return-value]

    def pids(self, plant: SpacecraftParams) -> tuple[PidGains, PidGains, PidGains]:
        w, wt = self.omega_rad_s, self.attitude_omega_rad_s or self.omega_rad_s
        mass = self.tuning_mass_kg or plant.bus.mass_kg
        inertia = self.tuning_inertia_kgm2 or plant.bus.inertia
        return (PidGains.triple_pole(mass, w), PidGains.triple_pole(mass, w), PidGains.triple_pole(inertia, wt))

    def make(
        self, plant: SpacecraftParams, reference: Reference, simulation: SimulationParams | None = None
    ) -> Controller:
        return PidWbc(self.impedances(), self.pids(plant), reference)
