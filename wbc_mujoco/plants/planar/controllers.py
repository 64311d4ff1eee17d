"""The ``[controller]`` types of a planar spacecraft, each a frozen spec that makes its
controller from the spacecraft's parameters (the paper's design rules, Sec. 3.1)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Final

from wbc_mujoco.config.checks import check_bool, check_choice
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.force_wbc import (
    DEFAULT_K0_N_PER_M,
    DEFAULT_KT_NM_PER_RAD,
    MOMENT_AXES,
    ForceWbc,
    ForceWbcGains,
)
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants import fixed_free
from wbc_mujoco.plants.appendages.structures import first_mode_rad_s, lumped_design
from wbc_mujoco.plants.planar.baselines import PlanarLqrOracleSpec, PlanarPidWbcSpec, PlanarRigidPdSpec
from wbc_mujoco.plants.planar.lattice import design_mass_centre, mass_properties
from wbc_mujoco.plants.planar.params import SpacecraftParams
from wbc_mujoco.plants.specs import ControllerSpec, optional_positive
from wbc_mujoco.references import Reference

__all__ = ["CONTROLLERS", "DerivedGains", "PlanarForceWbcSpec", "bandwidth_cap", "first_panel_mode_rad_s"]

_GAINS: Final = ("k0x_n_per_m", "k0y_n_per_m", "kt_nm_per_rad")
_DESIGN: Final = ("design_kx_n_per_m", "design_ky_n_per_m", "design_kd_n_per_m", "design_mass_kg")


def _mean(values: Iterable[float]) -> float:
    """The mean; nan with no lattice panel to take it over (the field must then be given)."""
    values = list(values)
    return sum(values) / len(values) if values else math.nan


def _table1_mass_properties() -> tuple[float, float]:
    """Total mass and inertia about the mass centre of Table 1, where the paper's tuning
    (k0 = 1000 N/m, kt = 500 N m/rad) was made (derived from Table 1, not typed in)."""
    mass, _, inertia = mass_properties(SpacecraftParams())
    return mass, inertia


def first_panel_mode_rad_s(plant: SpacecraftParams) -> float:
    """An estimate of the lowest panel mode (rad/s): each panel as a uniform fixed-free chain
    of its segments, each of its mass m on its softest spring k, whose first mode is exactly
    w1 = 2 sqrt(k / m) sin(pi / (2 (2n + 1))); the other appendage models' own estimates
    (``structures.first_mode_rad_s``); the lowest over the panels (inf: none)."""
    lattices = [
        fixed_free.first_mode_rad_s(min(a.kx_n_per_m, a.ky_n_per_m, a.kd_n_per_m), a.mass_kg, a.segments)
        for a in plant.appendages
    ]
    return min([*lattices, *(first_mode_rad_s(s) for s in plant.structures)], default=math.inf)


def bandwidth_cap(plant: SpacecraftParams) -> float:
    """The factor (<= 1) on the derived gains that keeps each rigid-body bandwidth as far
    below the plant's lowest panel mode as Table 1's is below its own: (w1 / w1_Table1)^2
    where the plant's panels are softer (heavier, longer) than Table 1's, else 1."""
    ratio = first_panel_mode_rad_s(plant) / first_panel_mode_rad_s(SpacecraftParams())
    return min(1.0, ratio**2)


@dataclass(frozen=True)
class DerivedGains:
    """The gains a planar force-WBC spec resolves to on one spacecraft, and where each came
    from: ``"file"`` (given), ``"plant"`` (derived by the rule of PlanarForceWbcSpec) or
    ``"table1"`` (the design lattice left at Table 1 although the plant differs: a warning)."""

    gains: ForceWbcGains
    sources: dict[str, str]
    values: dict[str, float] = dataclasses.field(default_factory=dict)  # the gains and design values used


@dataclass(frozen=True)
class PlanarForceWbcSpec(ControllerSpec):
    """Force WBC of a planar spacecraft (Eqs. 12-15).

    Every number may be left out; it is then derived from the spacecraft itself (the rule
    below), so that a new spacecraft gets gains that fit it:

    * k0x = k0y = M w_x^2 and kt = J w_t^2, with M the total mass and J the total inertia
      about the mass centre of the undeformed spacecraft, and w_x, w_t the rigid-body
      bandwidths of the paper's tuning of Table 1 (k0 = 1000 N/m on M = 54 kg, kt =
      500 N m/rad on J = 3.07 kg m^2: w_x = 4.30 rad/s = 0.685 Hz, w_t = 12.8 rad/s =
      2.03 Hz); computed as k0 = 1000 N/m * M / M_Table1, kt = 500 N m/rad * J / J_Table1,
      so Table 1 itself gets the paper's numbers back exactly;
    * and, where the plant's panels are softer than Table 1's, both bandwidths scaled with
      the lowest panel mode (``bandwidth_cap``: the gains x (w1 / w1_Table1)^2, w1 of each
      panel as a fixed-free chain, 53.2 rad/s for Table 1), so the loops stay as far below
      the structure as the paper's tuning does (without it a 120 kg bus with 0.5 kg,
      3000 N/m panels got a 0.93 Hz attitude mode growing at +0.48 1/s).
    * design_kx, design_ky, design_kd, design_mass (the Z0 of Sec. 3.1, Z0 = sqrt(k m)) are
      the plant's own panel values (their mean if the panels differ); a spacecraft with no
      lattice panel takes its beams', hinged panels' or modal data's lumped values
      (``structures.lumped_design``: the appendage as a fixed-free chain of its own first
      mode), the same k for the three.
    * Zc = 0.5 sqrt(k0 m0), 0.5 sqrt(kt I0) (Sec. 3.1); zc*/z0* set impedances directly.

    ``resolve(plant)`` says which numbers came from the file and which from the plant.
    """

    k0x_n_per_m: float | None = None
    k0y_n_per_m: float | None = None
    kt_nm_per_rad: float | None = None
    moment_axis: str = "system_com"
    use_interface: bool = True
    design_kx_n_per_m: float | None = None
    design_ky_n_per_m: float | None = None
    design_kd_n_per_m: float | None = None
    design_mass_kg: float | None = None
    thrust_moment_in_torque_integral: bool = False
    zcx: float | None = None
    zcy: float | None = None
    zct: float | None = None
    z0x: float | None = None
    z0y: float | None = None
    z0t: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for name in (*_GAINS, *_DESIGN, "zcx", "zcy", "zct", "z0x", "z0y", "z0t"):
            p.check(optional_positive, name, getattr(self, name))
        p.check(check_bool, "use_interface", self.use_interface)
        p.check(check_bool, "thrust_moment_in_torque_integral", self.thrust_moment_in_torque_integral)
        p.check(check_choice, "moment_axis", self.moment_axis, MOMENT_AXES)
        p.raise_if_any()
        self.gains(SpacecraftParams())  # validates the rest

    def resolve(self, plant: SpacecraftParams) -> DerivedGains:
        """The gains on this spacecraft, with the source of each derived number."""
        mass, _, inertia = mass_properties(plant)
        mass_t1, inertia_t1 = _table1_mass_properties()
        cap = bandwidth_cap(plant)
        derived = {
            "k0x_n_per_m": DEFAULT_K0_N_PER_M * (mass / mass_t1) * cap,
            "k0y_n_per_m": DEFAULT_K0_N_PER_M * (mass / mass_t1) * cap,
            "kt_nm_per_rad": DEFAULT_KT_NM_PER_RAD * (inertia / inertia_t1) * cap,
            "design_kx_n_per_m": _mean(a.kx_n_per_m for a in plant.appendages),
            "design_ky_n_per_m": _mean(a.ky_n_per_m for a in plant.appendages),
            "design_kd_n_per_m": _mean(a.kd_n_per_m for a in plant.appendages),
            "design_mass_kg": _mean(a.mass_kg for a in plant.appendages),
        }
        if not plant.appendages and plant.structures:  # beams, hinged panels, modal data: their lumped values
            lumped = [lumped_design(s) for s in plant.structures]
            for name in ("design_kx_n_per_m", "design_ky_n_per_m", "design_kd_n_per_m"):
                derived[name] = _mean(k for k, _ in lumped)
            derived["design_mass_kg"] = _mean(m for _, m in lumped)
        values = {k: getattr(self, k) if getattr(self, k) is not None else v for k, v in derived.items()}
        missing = [k for k, v in values.items() if math.isnan(v)]
        if missing:
            raise ParameterError.several(
                [
                    ParameterError(f"controller.{k}", None, "must be given: no lattice panel to derive it from")
                    for k in missing
                ]
            )
        sources = {k: "file" if getattr(self, k) is not None else "plant" for k in derived}
        base = ForceWbcGains.planar(
            plant.bus.mass_kg,
            plant.bus.inertia,
            **values,
            use_interface=self.use_interface,
            moment_axis=self.moment_axis,
            thrust_moment_in_torque_integral=self.thrust_moment_in_torque_integral,
            design_com_m=design_mass_centre(plant),
        )
        zc = tuple(o if o is not None else z for o, z in zip((self.zcx, self.zcy, self.zct), base.zc, strict=True))
        z0 = tuple(o if o is not None else z for o, z in zip((self.z0x, self.z0y, self.z0t), base.z0, strict=True))
        return DerivedGains(dataclasses.replace(base, zc=zc, z0=z0), sources, values)

    def gains(self, plant: SpacecraftParams) -> ForceWbcGains:
        return self.resolve(plant).gains

    def describe(self, plant: SpacecraftParams) -> dict[str, Any]:
        """The gains and impedances used on this plant, and which were derived from it."""
        resolved = self.resolve(plant)
        g = resolved.gains
        return {
            "k0": list(g.k0),
            "zc": list(g.zc),
            "z0": list(g.z0),
            "units": "k0: N/m, N/m, N m/rad; zc, z0: N s/m, N s/m, N m s/rad (x, y, theta)",
            "moment_axis": g.moment_axis,
            "use_interface": g.use_interface,
            "from_plant": sorted(k for k, v in resolved.sources.items() if v == "plant"),
        }

    def tunable(self, plant: SpacecraftParams) -> dict[str, float]:
        """The loop gains ``wbc-mujoco tune`` scales (field -> value on this plant; Zc follows k0
        by the design rule unless zc* is given)."""
        k0 = self.gains(plant).k0
        return dict(zip(_GAINS, (float(k) for k in k0), strict=True))

    def resolved_fields(self, plant: SpacecraftParams) -> dict[str, float]:
        """The value on this plant of every number the file may leave out (the gains, the
        design lattice, the impedances Zc and Z0 per loop)."""
        resolved = self.resolve(plant)
        g = resolved.gains
        out = {k: float(v) for k, v in zip(_GAINS, g.k0, strict=True)}
        out |= {k: float(resolved.values[k]) for k in _DESIGN}
        out |= {f"zc{a}": float(z) for a, z in zip("xyt", g.zc, strict=True)}
        out |= {f"z0{a}": float(z) for a, z in zip("xyt", g.z0, strict=True)}
        return out

    def derived_gains(self, plant: SpacecraftParams) -> tuple[str, ...]:
        """The loop gains (``tunable``) this spec derives from the plant: those not given."""
        return tuple(g for g in _GAINS if getattr(self, g) is None)

    def derived_impedances(self, plant: SpacecraftParams) -> dict[str, float]:
        """The returning-wave impedances Z0 (x, y, theta) not given, of the loops whose gain
        is derived too, from the design lattice by Sec. 3.1's rule (sqrt(k m); the paper:
        "their values are not crucial"). A loop whose gain the file gives is flown as given."""
        if not self.use_interface:  # no interface term: Z0 is not used
            return {}
        values = self.resolved_fields(plant)
        loops = zip(("z0x", "z0y", "z0t"), _GAINS, strict=True)
        return {z: values[z] for z, k in loops if getattr(self, z) is None and getattr(self, k) is None}

    def mismatches(self, plant: SpacecraftParams) -> list[tuple[str, float, float]]:
        """(field, given, the plant's) for every design_* given that differs from the panels'
        common value. Panels that differ among themselves have no one value to compare with
        (the paper's asymmetric cases keep the Table 1 design on purpose): nothing is reported."""
        own = {
            "design_kx_n_per_m": [a.kx_n_per_m for a in plant.appendages],
            "design_ky_n_per_m": [a.ky_n_per_m for a in plant.appendages],
            "design_kd_n_per_m": [a.kd_n_per_m for a in plant.appendages],
            "design_mass_kg": [a.mass_kg for a in plant.appendages],
        }
        out = []
        for name, values in own.items():
            given = getattr(self, name)
            if not values:
                continue
            common = all(math.isclose(v, values[0], rel_tol=1e-9) for v in values)
            if given is not None and common and not math.isclose(given, values[0], rel_tol=1e-9):
                out.append((name, given, values[0]))
        return out

    def make(
        self, plant: SpacecraftParams, reference: Reference, simulation: SimulationParams | None = None
    ) -> Controller:
        return ForceWbc(self.gains(plant), reference)

    @classmethod
    def gain_fields(cls) -> tuple[str, ...]:
        """The fields that may differ between the variants of one batch (the numbers)."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.type in ("float", "float | None"))

    def batched(
        self, specs: Sequence[PlanarForceWbcSpec], plants: Sequence[SpacecraftParams], reference: Reference
    ) -> Controller:
        """One batch-first controller whose row i is specs[i] on plants[i] (bitwise)."""
        return ForceWbc.batched([s.gains(p) for s, p in zip(specs, plants, strict=True)], reference)


# the baselines (plants/planar/baselines.py) beside the paper's controller
CONTROLLERS: Final[dict[str, type]] = {
    "force_wbc": PlanarForceWbcSpec,
    "pid_wbc": PlanarPidWbcSpec,
    "rigid_pd": PlanarRigidPdSpec,
    "lqr_oracle": PlanarLqrOracleSpec,
}
