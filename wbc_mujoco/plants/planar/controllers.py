"""The ``[controller]`` types of a planar spacecraft, each a frozen spec that makes its
controller from the spacecraft's parameters (the paper's design rules, Sec. 3.1)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

from wbc_mujoco.config.checks import check_bool, check_choice, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.force_wbc import (
    DEFAULT_K0_N_PER_M,
    DEFAULT_KT_NM_PER_RAD,
    MOMENT_AXES,
    ForceWbc,
    ForceWbcGains,
)
from wbc_mujoco.errors import Problems
from wbc_mujoco.plants.planar.baselines import PlanarLqrOracleSpec, PlanarPidWbcSpec, PlanarRigidPdSpec
from wbc_mujoco.plants.planar.params import (
    TABLE1_KD_N_PER_M,
    TABLE1_KX_N_PER_M,
    TABLE1_KY_N_PER_M,
    TABLE1_MASS_KG,
    BusParams,
    SpacecraftParams,
)
from wbc_mujoco.plants.specs import optional_positive
from wbc_mujoco.references import Reference

__all__ = ["CONTROLLERS", "PlanarForceWbcSpec"]


@dataclass(frozen=True)
class PlanarForceWbcSpec:
    """Force WBC of a planar spacecraft (Eqs. 12-15); defaults are the core issue's.

    Z0 follows Sec. 3.1 from the *design* lattice values (Table 1 unless set), so changing
    the spacecraft does not silently re-tune the controller; zc*/z0* set impedances directly.
    """

    k0x_n_per_m: float = DEFAULT_K0_N_PER_M
    k0y_n_per_m: float = DEFAULT_K0_N_PER_M
    kt_nm_per_rad: float = DEFAULT_KT_NM_PER_RAD
    moment_axis: str = "system_com"
    use_interface: bool = True
    design_kx_n_per_m: float = TABLE1_KX_N_PER_M
    design_ky_n_per_m: float = TABLE1_KY_N_PER_M
    design_kd_n_per_m: float = TABLE1_KD_N_PER_M
    design_mass_kg: float = TABLE1_MASS_KG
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
            p.check(optional_positive, name, getattr(self, name))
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
            bus.mass_kg,
            bus.inertia,
            k0x_n_per_m=self.k0x_n_per_m,
            k0y_n_per_m=self.k0y_n_per_m,
            kt_nm_per_rad=self.kt_nm_per_rad,
            design_kx_n_per_m=self.design_kx_n_per_m,
            design_ky_n_per_m=self.design_ky_n_per_m,
            design_kd_n_per_m=self.design_kd_n_per_m,
            design_mass_kg=self.design_mass_kg,
            use_interface=self.use_interface,
            moment_axis=self.moment_axis,
            thrust_moment_in_torque_integral=self.thrust_moment_in_torque_integral,
        )
        zc = tuple(o if o is not None else z for o, z in zip((self.zcx, self.zcy, self.zct), base.zc, strict=True))
        z0 = tuple(o if o is not None else z for o, z in zip((self.z0x, self.z0y, self.z0t), base.z0, strict=True))
        return dataclasses.replace(base, zc=zc, z0=z0)

    def make(
        self, plant: SpacecraftParams, reference: Reference, simulation: SimulationParams | None = None
    ) -> Controller:
        return ForceWbc(self.gains(plant.bus), reference)

    @classmethod
    def gain_fields(cls) -> tuple[str, ...]:
        """The fields that may differ between the variants of one batch (the numbers)."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.type in ("float", "float | None"))

    def batched(
        self, specs: Sequence[PlanarForceWbcSpec], plants: Sequence[SpacecraftParams], reference: Reference
    ) -> Controller:
        """One batch-first controller whose row i is specs[i] on plants[i] (bitwise)."""
        return ForceWbc.batched([s.gains(p.bus) for s, p in zip(specs, plants, strict=True)], reference)


# the baselines (plants/planar/baselines.py) beside the paper's controller
CONTROLLERS: Final[dict[str, type]] = {
    "force_wbc": PlanarForceWbcSpec,
    "pid_wbc": PlanarPidWbcSpec,
    "rigid_pd": PlanarRigidPdSpec,
    "lqr_oracle": PlanarLqrOracleSpec,
}
