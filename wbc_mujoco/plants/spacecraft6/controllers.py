"""The ``[controller]`` types of a six-DOF spacecraft: a frozen spec that makes the six-loop
force-WBC controller from the spacecraft's parameters (the paper's design rules, Sec. 3.1,
per axis).

The paper gives Z0 for x (kx), y (ky) and theta (kd). Out of the plane it gives none; the
defaults take the springs of the in-plane counterparts: z like x (kx, the springs along the
panel that bend with it), rotations about x and y like theta (kd). Every number is a
scalar field of its own, so a sweep can vary any of them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

from wbc_mujoco.config.checks import check_bool, check_choice, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.force_wbc import DEFAULT_K0_N_PER_M, DEFAULT_KT_NM_PER_RAD, MOMENT_AXES
from wbc_mujoco.controllers.force_wbc6 import ForceWbc6, ForceWbc6Gains
from wbc_mujoco.errors import Problems
from wbc_mujoco.plants.planar.params import TABLE1_KD_N_PER_M, TABLE1_KX_N_PER_M, TABLE1_KY_N_PER_M, TABLE1_MASS_KG
from wbc_mujoco.plants.spacecraft6.params import Bus6Params, Spacecraft6Params
from wbc_mujoco.plants.specs import ControllerSpec, optional_positive
from wbc_mujoco.references import Reference

__all__ = ["CONTROLLERS", "LOOPS", "ForceWbc6Spec"]

LOOPS: Final = ("x", "y", "z", "rx", "ry", "rz")  # force along, then torque about, world x, y, z


@dataclass(frozen=True)
class ForceWbc6Spec(ControllerSpec):
    """Force WBC of a six-DOF spacecraft (Eqs. 12-15, one loop per world axis).

    Zc follows Sec. 3.1 from the bus (0.5 sqrt(k0 m0), 0.5 sqrt(kt I_axis) with the
    diagonal of the bus inertia tensor); Z0 from the *design* springs and node mass (Table 1
    unless set), so changing the spacecraft does not silently re-tune the controller.
    ``zc{loop}`` / ``z0{loop}`` set impedances directly.
    """

    k0x_n_per_m: float = DEFAULT_K0_N_PER_M
    k0y_n_per_m: float = DEFAULT_K0_N_PER_M
    k0z_n_per_m: float = DEFAULT_K0_N_PER_M
    ktx_nm_per_rad: float = DEFAULT_KT_NM_PER_RAD
    kty_nm_per_rad: float = DEFAULT_KT_NM_PER_RAD
    ktz_nm_per_rad: float = DEFAULT_KT_NM_PER_RAD
    moment_axis: str = "system_com"
    use_interface: bool = True
    design_kx_n_per_m: float = TABLE1_KX_N_PER_M
    design_ky_n_per_m: float = TABLE1_KY_N_PER_M
    design_kz_n_per_m: float = TABLE1_KX_N_PER_M
    design_krx_n_per_m: float = TABLE1_KD_N_PER_M
    design_kry_n_per_m: float = TABLE1_KD_N_PER_M
    design_krz_n_per_m: float = TABLE1_KD_N_PER_M
    design_mass_kg: float = TABLE1_MASS_KG
    zcx: float | None = None
    zcy: float | None = None
    zcz: float | None = None
    zcrx: float | None = None
    zcry: float | None = None
    zcrz: float | None = None
    z0x: float | None = None
    z0y: float | None = None
    z0z: float | None = None
    z0rx: float | None = None
    z0ry: float | None = None
    z0rz: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for loop in LOOPS:
            p.check(optional_positive, f"zc{loop}", getattr(self, f"zc{loop}"))
            p.check(optional_positive, f"z0{loop}", getattr(self, f"z0{loop}"))
        for name in (*self._k0_fields(), *self._design_fields(), "design_mass_kg"):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_bool, "use_interface", self.use_interface)
        p.check(check_choice, "moment_axis", self.moment_axis, MOMENT_AXES)
        p.raise_if_any()

    @staticmethod
    def _k0_fields() -> tuple[str, ...]:
        return (*(f"k0{a}_n_per_m" for a in "xyz"), *(f"kt{a}_nm_per_rad" for a in "xyz"))

    @staticmethod
    def _design_fields() -> tuple[str, ...]:
        return tuple(f"design_k{loop}_n_per_m" for loop in LOOPS)

    def gains(self, bus: Bus6Params) -> ForceWbc6Gains:
        k0 = [getattr(self, f) for f in self._k0_fields()]
        design = [getattr(self, f) for f in self._design_fields()]
        base = ForceWbc6Gains.design(
            bus.mass_kg,
            bus.inertia,
            k0_n_per_m=k0[:3],
            kt_nm_per_rad=k0[3:],
            design_k_n_per_m=design[:3],
            design_krot_n_per_m=design[3:],
            design_mass_kg=self.design_mass_kg,
            use_interface=self.use_interface,
            moment_axis=self.moment_axis,
        )
        zc = tuple(z if (o := getattr(self, f"zc{a}")) is None else o for a, z in zip(LOOPS, base.zc, strict=True))
        z0 = tuple(z if (o := getattr(self, f"z0{a}")) is None else o for a, z in zip(LOOPS, base.z0, strict=True))
        return dataclasses.replace(base, zc=zc, z0=z0)

    def make(
        self, plant: Spacecraft6Params, reference: Reference, simulation: SimulationParams | None = None
    ) -> Controller:
        return ForceWbc6(self.gains(plant.bus), reference)

    def tunable(self, plant: Spacecraft6Params) -> dict[str, float]:
        """The six loop gains ``wbc-mujoco tune`` scales (Zc follows each by the design rule
        unless zc* is given)."""
        return {name: float(getattr(self, name)) for name in self._k0_fields()}

    @classmethod
    def gain_fields(cls) -> tuple[str, ...]:
        """The fields that may differ between the variants of one batch (the numbers)."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.type in ("float", "float | None"))

    def batched(
        self, specs: Sequence[ForceWbc6Spec], plants: Sequence[Spacecraft6Params], reference: Reference
    ) -> Controller:
        """One batch-first controller whose row i is specs[i] on plants[i] (bitwise)."""
        return ForceWbc6.batched([s.gains(p.bus) for s, p in zip(specs, plants, strict=True)], reference)


CONTROLLERS: Final[dict[str, type]] = {"force_wbc": ForceWbc6Spec}
