"""The ``[controller]`` types of a six-DOF spacecraft: frozen specs that make the six-loop
force-WBC controller from the spacecraft's parameters (the paper's design rules, Sec. 3.1,
per axis), and the rigid PD baseline (``RigidPd6Spec``).

The paper gives Z0 for x (kx), y (ky) and theta (kd). Out of the plane it gives none; the
defaults take the springs of the in-plane counterparts: z like x (kx, the springs along the
panel that bend with it), rotations about x and y like theta (kd). Every number is a
scalar field of its own, so a sweep can vary any of them.

Loop gains the file leaves out are derived from the spacecraft by the planar kind's rule
(``PlanarForceWbcSpec``), per axis: k0 = 1000 N/m x M / M_Table1 and kt = 500 N m/rad x
I_axis / J_Table1, with M the spacecraft's mass and I_axis the diagonal of its inertia tensor
about its mass centre (frozen rigid, world axes at rest), both times the bandwidth cap of
the lowest in-plane panel mode ((w1 / w1_Table1)^2 where softer). Table 1 itself gets the
paper's numbers for x, y, z and rz. Then ``wbc-mujoco run`` checks them before flying
(``analysis/gain_check.py``): a 250 kg bus with 0.6 Hz arrays got Table 1's constants before
and its ry loop grew at +0.34 1/s.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.config.checks import check_bool, check_choice, check_non_negative, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.force_wbc import DEFAULT_K0_N_PER_M, DEFAULT_KT_NM_PER_RAD, MOMENT_AXES
from wbc_mujoco.controllers.force_wbc6 import ForceWbc6, ForceWbc6Gains
from wbc_mujoco.controllers.rigid_pd import RigidPdGains
from wbc_mujoco.controllers.rigid_pd6 import RigidPd6
from wbc_mujoco.errors import Problems
from wbc_mujoco.plants import fixed_free
from wbc_mujoco.plants.appendages.structures import first_mode_rad_s
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.planar.controllers import first_panel_mode_rad_s
from wbc_mujoco.plants.planar.lattice import mass_properties
from wbc_mujoco.plants.planar.params import (
    TABLE1_KD_N_PER_M,
    TABLE1_KX_N_PER_M,
    TABLE1_KY_N_PER_M,
    TABLE1_MASS_KG,
    SpacecraftParams,
)
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.plants.specs import ControllerSpec, optional_positive
from wbc_mujoco.references import Reference

__all__ = ["CONTROLLERS", "LOOPS", "ForceWbc6Spec", "RigidPd6Spec"]

LOOPS: Final = ("x", "y", "z", "rx", "ry", "rz")  # force along, then torque about, world x, y, z


@functools.lru_cache(maxsize=32)
def rigid_mass_properties(plant: Spacecraft6Params) -> tuple[float, tuple[float, float, float]]:
    """M and the diagonal of the inertia tensor about the mass centre (world axes, at rest)
    of the spacecraft frozen rigid, from its compiled model: sum over bodies of
    R I_b R^T + m (|r|^2 1 - r r^T), r from the mass centre."""
    model = compile_model(build_spacecraft6(plant))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    m = model.body_mass
    total = float(m.sum())
    com = (m[:, None] * data.xipos).sum(axis=0) / total
    tensor = np.zeros((3, 3))
    for b in range(model.nbody):
        rot = data.ximat[b].reshape(3, 3)
        r = data.xipos[b] - com
        tensor += rot @ np.diag(model.body_inertia[b]) @ rot.T + m[b] * (float(r @ r) * np.eye(3) - np.outer(r, r))
    d = np.diag(tensor)
    return total, (float(d[0]), float(d[1]), float(d[2]))


def _in_plane_first_mode_rad_s(plant: Spacecraft6Params) -> float:
    """The lowest in-plane panel mode by the planar rule's fixed-free chain, and the other
    appendage models' own estimates (``structures.first_mode_rad_s``) (inf: none)."""
    lattices = [
        fixed_free.first_mode_rad_s(min(a.kx_n_per_m, a.ky_n_per_m, a.kd_n_per_m), a.mass_kg, a.segments)
        for a in plant.panels
    ]
    return min([*lattices, *(first_mode_rad_s(s) for s in plant.structures)], default=math.inf)


def derived_loop_gains(plant: Spacecraft6Params) -> dict[str, float]:
    """The six loop gains by the rule of the module docstring (field -> value)."""
    mass, inertia = rigid_mass_properties(plant)
    mass_t1, _, inertia_t1 = mass_properties(SpacecraftParams())
    cap = min(1.0, (_in_plane_first_mode_rad_s(plant) / first_panel_mode_rad_s(SpacecraftParams())) ** 2)
    out = {f"k0{a}_n_per_m": DEFAULT_K0_N_PER_M * mass / mass_t1 * cap for a in "xyz"}
    for a, i in zip("xyz", inertia, strict=True):
        out[f"kt{a}_nm_per_rad"] = DEFAULT_KT_NM_PER_RAD * i / inertia_t1 * cap
    return out


@dataclass(frozen=True)
class ForceWbc6Spec(ControllerSpec):
    """Force WBC of a six-DOF spacecraft (Eqs. 12-15, one loop per world axis).

    Zc follows Sec. 3.1 from the bus (0.5 sqrt(k0 m0), 0.5 sqrt(kt I_axis) with the
    diagonal of the bus inertia tensor); Z0 from the *design* springs and node mass (Table 1
    unless set), so changing the spacecraft does not silently re-tune the controller.
    ``zc{loop}`` / ``z0{loop}`` set impedances directly.
    """

    k0x_n_per_m: float | None = None  # None: derived from the spacecraft (module docstring)
    k0y_n_per_m: float | None = None
    k0z_n_per_m: float | None = None
    ktx_nm_per_rad: float | None = None
    kty_nm_per_rad: float | None = None
    ktz_nm_per_rad: float | None = None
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
        for name in self._k0_fields():
            p.check(optional_positive, name, getattr(self, name))
        for name in (*self._design_fields(), "design_mass_kg"):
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

    def loop_gains(self, plant: Spacecraft6Params) -> dict[str, float]:
        """The six loop gains on this spacecraft: the file's, else derived (module docstring)."""
        given = {f: getattr(self, f) for f in self._k0_fields()}
        if all(v is not None for v in given.values()):
            return given  # type: ignore[return-value]
        derived = derived_loop_gains(plant)
        return {f: v if v is not None else derived[f] for f, v in given.items()}

    def derived_gains(self, plant: Spacecraft6Params) -> tuple[str, ...]:
        """The loop gains this spec derives from the plant: those not given."""
        return tuple(f for f in self._k0_fields() if getattr(self, f) is None)

    def gains(self, plant: Spacecraft6Params) -> ForceWbc6Gains:
        bus = plant.bus
        k0 = list(self.loop_gains(plant).values())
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
        return ForceWbc6(self.gains(plant), reference)

    def describe(self, plant: Spacecraft6Params) -> dict[str, Any]:
        """The gains and impedances used on this plant, and which gains were derived from it."""
        g = self.gains(plant)
        return {
            "k0": list(g.k0),
            "zc": list(g.zc),
            "z0": list(g.z0),
            "units": "k0: N/m x3, N m/rad x3; zc, z0: N s/m x3, N m s/rad x3 (x, y, z, rx, ry, rz)",
            "moment_axis": g.moment_axis,
            "use_interface": g.use_interface,
            "from_plant": list(self.derived_gains(plant)),
        }

    def tunable(self, plant: Spacecraft6Params) -> dict[str, float]:
        """The six loop gains ``wbc-mujoco tune`` scales (Zc follows each by the design rule
        unless zc* is given)."""
        return {name: float(v) for name, v in self.loop_gains(plant).items()}

    @classmethod
    def gain_fields(cls) -> tuple[str, ...]:
        """The fields that may differ between the variants of one batch (the numbers)."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.type in ("float", "float | None"))

    def batched(
        self, specs: Sequence[ForceWbc6Spec], plants: Sequence[Spacecraft6Params], reference: Reference
    ) -> Controller:
        """One batch-first controller whose row i is specs[i] on plants[i] (bitwise)."""
        return ForceWbc6.batched([s.gains(p) for s, p in zip(specs, plants, strict=True)], reference)


@dataclass(frozen=True)
class RigidPd6Spec(ControllerSpec):
    """The rigid PD of a six-DOF spacecraft (``controllers/rigid_pd6.py``): Kp = m wn^2 and
    Kd = 2 zeta wn m per world axis, m = (M, M, M, Ixx, Iyy, Izz) of the spacecraft frozen
    rigid about its mass centre. The planar PD's filters and shapers are not offered here.

    Attributes:
        natural_frequency_rad_s: closed-loop wn of every loop.
        damping_ratio: closed-loop zeta.
        derivative_filter_s: tau of the derivative's low-pass (0: a plain backward difference).
    """

    natural_frequency_rad_s: float = 2.0
    damping_ratio: float = 0.7
    derivative_filter_s: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "natural_frequency_rad_s", self.natural_frequency_rad_s)
        p.check(check_positive, "damping_ratio", self.damping_ratio)
        p.check(check_non_negative, "derivative_filter_s", self.derivative_filter_s)
        p.raise_if_any()

    def pd_gains(self, plant: Spacecraft6Params) -> RigidPdGains:
        mass, inertia = rigid_mass_properties(plant)
        m = (mass, mass, mass, *inertia)
        wn, zeta = self.natural_frequency_rad_s, self.damping_ratio
        return RigidPdGains(
            kp=tuple(mi * wn**2 for mi in m),
            kd=tuple(2.0 * zeta * wn * mi for mi in m),
            derivative_filter_s=self.derivative_filter_s,
        )

    def make(
        self, plant: Spacecraft6Params, reference: Reference, simulation: SimulationParams | None = None
    ) -> Controller:
        return RigidPd6(self.pd_gains(plant), reference)

    def describe(self, plant: Spacecraft6Params) -> dict[str, Any]:
        g = self.pd_gains(plant)
        return {
            "kp": list(g.kp),
            "kd": list(g.kd),
            "units": "kp: N/m x3, N m/rad x3; kd: N s/m x3, N m s/rad x3 (x, y, z, rx, ry, rz)",
            "natural_frequency_rad_s": self.natural_frequency_rad_s,
            "damping_ratio": self.damping_ratio,
        }

    def tunable(self, plant: Spacecraft6Params) -> dict[str, float]:
        """The gain ``wbc-mujoco tune`` scales: wn (Kp and Kd follow)."""
        return {"natural_frequency_rad_s": float(self.natural_frequency_rad_s)}


CONTROLLERS: Final[dict[str, type]] = {"force_wbc": ForceWbc6Spec, "rigid_pd": RigidPd6Spec}
