"""Parameters of the planar spacecraft of Fig. 8: a rigid bus and lattice panels, validated
on construction. Every field carries its unit in its name.

Defaults are the paper's Table 1 (kx 7 kN/m, ky 8 kN/m, kd 10 kN/m, m 0.2 kg, m0 50 kg,
l 0.25 m, five segments per side). The paper gives no bus inertia; the default is that of
a thin bar as tall as the attachment bar, I0 = m0 * h**2 / 12 (0.26 kg m^2 for Table 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Final

from wbc_mujoco.config.checks import (
    BUS_HALF_WIDTH_M,
    MAX_EXTENT_M,
    MAX_SEGMENTS,
    check_at_most,
    check_choice,
    check_count,
    check_extent,
    check_list,
    check_name,
    check_non_negative,
    check_positive,
    check_spacing,
)
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants.hardware import ActuatorsParams, SensorsParams, jet_dimension_problems
from wbc_mujoco.plants.planar.naming import SIDES, Side

__all__ = [
    "TABLE1_BUS_MASS_KG",
    "TABLE1_GAP_M",
    "TABLE1_KD_N_PER_M",
    "TABLE1_KX_N_PER_M",
    "TABLE1_KY_N_PER_M",
    "TABLE1_MASS_KG",
    "TABLE1_SEGMENTS",
    "AppendageParams",
    "BusParams",
    "SpacecraftParams",
]

TABLE1_KX_N_PER_M: Final = 7000.0
TABLE1_KY_N_PER_M: Final = 8000.0
TABLE1_KD_N_PER_M: Final = 10000.0
TABLE1_MASS_KG: Final = 0.2
TABLE1_BUS_MASS_KG: Final = 50.0
TABLE1_GAP_M: Final = 0.25
TABLE1_SEGMENTS: Final = 5


@dataclass(frozen=True)
class BusParams:
    """The rigid bus (the paper's "actuator", of mass m0 and inertia I0).

    Attributes:
        mass_kg: bus mass m0.
        bar_height_m: distance between the two attachment points of a side (the bus bar
            of Fig. 8); the attachments sit at y = +-bar_height_m / 2.
        attach_offset_x_m: where each side's panel attaches, from the bus centre along x:
            its two root springs start at (+-attach_offset_x_m, +-bar_height_m / 2), the
            right panel at +, the left at - (0: both on one bar through the centre, the
            paper's Fig. 8). A bus of width w with panels on its faces has w / 2.
        inertia_kgm2: moment of inertia about z through the bus centre, I0. ``None`` gives
            the thin-bar value mass_kg * bar_height_m**2 / 12.
        size_m: (width along x, height along y) of the bus box [m], drawn and used for the
            default thrusters' corners; it must hold the attachment points. ``None``: the
            box of the attachment bar, (2 attach_offset_x_m + 0.08 m, bar_height_m) (the
            bus has no other size then; the model files stay as they were).
    """

    mass_kg: float = TABLE1_BUS_MASS_KG
    bar_height_m: float = TABLE1_GAP_M
    attach_offset_x_m: float = 0.0
    inertia_kgm2: float | None = None
    size_m: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        p = Problems()
        mass_ok = p.check(check_positive, "mass_kg", self.mass_kg)
        bar_ok = p.check(check_positive, "bar_height_m", self.bar_height_m) and p.check(
            check_at_most, "bar_height_m", self.bar_height_m, MAX_EXTENT_M
        )
        if p.check(check_non_negative, "attach_offset_x_m", self.attach_offset_x_m):
            p.check(check_at_most, "attach_offset_x_m", self.attach_offset_x_m, MAX_EXTENT_M)
        if self.inertia_kgm2 is None and mass_ok and bar_ok:
            object.__setattr__(self, "inertia_kgm2", self.mass_kg * self.bar_height_m**2 / 12.0)
        if self.inertia_kgm2 is not None:
            p.check(check_positive, "inertia_kgm2", self.inertia_kgm2)
        if self.size_m is not None:
            size = p.attempt(check_list, "size_m", self.size_m, 2, 2, "lengths (width along x, height along y)")
            if size is not None and all(
                p.check(check_positive, f"size_m[{i}]", v) and p.check(check_at_most, f"size_m[{i}]", v, MAX_EXTENT_M)
                for i, v in enumerate(size)
            ):
                object.__setattr__(self, "size_m", (float(size[0]), float(size[1])))
                if not p and (size[0] < 2 * self.attach_offset_x_m or size[1] < self.bar_height_m):
                    p.add(
                        ParameterError(
                            "size_m",
                            list(size),
                            f"must hold the attachment points: at least (2 attach_offset_x_m, bar_height_m) = "
                            f"({2 * self.attach_offset_x_m:g}, {self.bar_height_m:g}) m",
                        )
                    )
        p.raise_if_any()

    @property
    def half_extent_m(self) -> tuple[float, float]:
        """Half the bus box along x and y [m]: size_m / 2, or the attachment bar's box."""
        if self.size_m is not None:
            return self.size_m[0] / 2.0, self.size_m[1] / 2.0
        return self.attach_offset_x_m + BUS_HALF_WIDTH_M, self.bar_height_m / 2.0

    @property
    def inertia(self) -> float:
        """I0 in kg m^2 (never None after construction)."""
        assert self.inertia_kgm2 is not None
        return self.inertia_kgm2


@dataclass(frozen=True)
class AppendageParams:
    """One flexible panel: a two-row lattice of point masses and springs (Fig. 8).

    Columns sit at x = +-(attach_offset + j * gap_m), j = 1..segments, rows at y = +-gap_m/2.

    Attributes:
        side: ``left`` (negative x) or ``right`` (positive x).
        segments: number of square segments, i.e. of mass columns.
        mass_kg: each point mass m.
        gap_m: lattice spacing l.
        kx_n_per_m: stiffness of the springs along the rows (and of the root horizontals).
        ky_n_per_m: stiffness of the vertical spring of each column.
        kd_n_per_m: stiffness of the diagonals (and of the root diagonals).
        damping_ns_per_m: viscous damping of every spring of the panel (default 0).
    """

    side: Side
    segments: int = TABLE1_SEGMENTS
    mass_kg: float = TABLE1_MASS_KG
    gap_m: float = TABLE1_GAP_M
    kx_n_per_m: float = TABLE1_KX_N_PER_M
    ky_n_per_m: float = TABLE1_KY_N_PER_M
    kd_n_per_m: float = TABLE1_KD_N_PER_M
    damping_ns_per_m: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "side", self.side, SIDES)
        p.check(check_count, "segments", self.segments, 1, MAX_SEGMENTS)
        p.check(check_positive, "mass_kg", self.mass_kg)
        if p.check(check_positive, "gap_m", self.gap_m) and p.check(check_spacing, "gap_m", self.gap_m) and not p:
            p.check(check_extent, "gap_m", self.gap_m, self.segments * self.gap_m, "segments * gap_m")
        p.check(check_positive, "kx_n_per_m", self.kx_n_per_m)
        p.check(check_positive, "ky_n_per_m", self.ky_n_per_m)
        p.check(check_positive, "kd_n_per_m", self.kd_n_per_m)
        p.check(check_non_negative, "damping_ns_per_m", self.damping_ns_per_m)
        p.raise_if_any()

    @property
    def n_masses(self) -> int:
        return 2 * self.segments

    @property
    def n_springs(self) -> int:
        """Springs of the panel, its four root springs included: 5 per segment."""
        return 5 * self.segments


def _table1_appendages() -> tuple[AppendageParams, ...]:
    return (AppendageParams(side="left"), AppendageParams(side="right"))


@dataclass(frozen=True)
class SpacecraftParams:
    """A bus with at most one appendage per side.

    Attributes:
        name: model name; the generated file is ``models/{name}.xml``.
        bus: the rigid bus.
        appendages: the lattice panels, at most one per side.
        structures: the other appendage models (hinged panels, beams, modal data:
            ``plants/appendages/structures.py``), at most one appendage per side in all.
        actuators: what moves the bus (``[actuators]``; default: the paper's ideal motors).
        sensors: the sensors' imperfections (``[sensors]``; default: perfect sensors).
    """

    name: str = "table1"
    bus: BusParams = field(default_factory=BusParams)
    appendages: tuple[AppendageParams, ...] = field(default_factory=_table1_appendages)
    structures: tuple[Any, ...] = ()
    actuators: ActuatorsParams = field(default_factory=ActuatorsParams)
    sensors: SensorsParams = field(default_factory=SensorsParams)

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_name, "name", self.name)
        if not isinstance(self.bus, BusParams):
            p.add(ParameterError("bus", self.bus, "must be a BusParams"))
        if not isinstance(self.appendages, (tuple, list)) or not all(
            isinstance(a, AppendageParams) for a in self.appendages
        ):
            p.add(ParameterError("appendages", self.appendages, "must be a sequence of AppendageParams"))
            p.raise_if_any()
        sides = [a.side for a in self.appendages] + [s.side for s in self.structures]
        if len(set(sides)) != len(sides):
            p.add(ParameterError("appendages", sides, "at most one appendage per side"))
        if not isinstance(self.actuators, ActuatorsParams):
            p.add(ParameterError("actuators", self.actuators, "must be an ActuatorsParams"))
        elif problems := jet_dimension_problems(self.actuators, spatial=False):
            for err in problems:
                p.add(err)
        elif (wheel := self.actuators.wheel) is not None and isinstance(self.bus, BusParams):
            for name in ("layout", "cant_angle_deg"):
                if getattr(wheel, name) is not None:
                    p.add(
                        ParameterError(
                            f"actuators.wheel.{name}",
                            getattr(wheel, name),
                            "a planar bus has one wheel, about z: leave it out",
                        )
                    )
            if wheel.mass_kg >= self.bus.mass_kg:
                p.add(
                    ParameterError(
                        "actuators.wheel.mass_kg", wheel.mass_kg, "must be below the bus mass (it is part of it)"
                    )
                )
            if wheel.inertia_kgm2 >= self.bus.inertia:
                p.add(
                    ParameterError("actuators.wheel.inertia_kgm2", wheel.inertia_kgm2, "must be below the bus inertia")
                )
        if not isinstance(self.sensors, SensorsParams):
            p.add(ParameterError("sensors", self.sensors, "must be a SensorsParams"))
        p.raise_if_any()
        object.__setattr__(self, "appendages", tuple(sorted(self.appendages, key=lambda a: SIDES.index(a.side))))

    @property
    def n_masses(self) -> int:
        return sum(a.n_masses for a in self.appendages)

    @property
    def n_springs(self) -> int:
        return sum(a.n_springs for a in self.appendages)

    @property
    def n_dof(self) -> int:
        """Bus x, y, theta plus x, y of every point mass."""
        return 3 + 2 * self.n_masses

    def appendage(self, side: Side) -> AppendageParams | None:
        for a in self.appendages:
            if a.side == side:
                return a
        return None
