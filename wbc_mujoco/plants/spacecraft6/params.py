"""Parameters of the 6-DOF spacecraft, validated on construction (every problem at once).

The panel is the paper's Table 1 two-row lattice made three-dimensional as a double layer
of thickness h: each lattice node is a rigid dumbbell of mass m (two halves at z = +-h/2,
see ``lattice``), each in-plane spring of the paper is a pair, one per layer, and shear webs
join the layers (``web_x``: upper node of column j-1 to lower node of column j along a row,
and the mirror one; ``web_y``: across a column, upper top to lower bottom and the mirror).
A web also resists in-plane stretching (by ``web s^2 / (s^2 + h^2)`` for an in-plane span
s), so each layer spring takes what is left of the paper's stiffness:

    k_layer = k_paper / 2 - k_web s^2 / (s^2 + h^2)

and the in-plane stiffness of the panel is the paper's exactly. Damping is split in the
same proportion as stiffness, so it too is the paper's in the plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np

from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.config.checks import (
    MAX_EXTENT_M,
    MAX_SEGMENTS,
    check_at_most,
    check_choice,
    check_count,
    check_finite,
    check_list,
    check_name,
    check_non_negative,
    check_positive,
    check_spacing,
)
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants.hardware import ActuatorsParams, SensorsParams, jet_dimension_problems
from wbc_mujoco.plants.planar.params import (
    TABLE1_BUS_MASS_KG,
    TABLE1_GAP_M,
    TABLE1_KD_N_PER_M,
    TABLE1_KX_N_PER_M,
    TABLE1_KY_N_PER_M,
    TABLE1_MASS_KG,
    TABLE1_SEGMENTS,
)
from wbc_mujoco.plants.spacecraft6.naming import SIDES, Side

__all__ = [
    "DEFAULT_WEB_N_PER_M",
    "Bus6Params",
    "Panel6Params",
    "Spacecraft6Params",
    "check_inertia",
]

# With h = l (the default) the layer springs keep 7000/2 - 2000/2 = 2500 N/m (kx) and
# 8000/2 - 2000/2 = 3000 N/m (ky) in the bays of spacing l.
DEFAULT_WEB_N_PER_M: Final = 2000.0
INERTIA_SYMMETRY_RTOL: Final = 1e-12  # a tensor written out in decimal is symmetric to this


def check_inertia(name: str, value: object) -> tuple[tuple[float, float, float], ...]:
    """value as a 3x3 tuple if it is a symmetric, positive definite, physical inertia tensor.

    Physical: the principal moments obey the triangle inequality A + B >= C (MuJoCo's
    compiler refuses other tensors).
    """
    rows = check_list(name, value, 3, 3, "rows of a 3x3 inertia tensor [kg m^2]")
    out = []
    for i, row in enumerate(rows):
        entries = check_list(f"{name}[{i}]", row, 3, 3, "entries of a row [kg m^2]")
        for j, v in enumerate(entries):
            check_finite(f"{name}[{i}][{j}]", v)
        out.append(tuple(float(v) for v in entries))
    tensor = np.array(out)
    scale = float(np.abs(tensor).max())
    if float(np.abs(tensor - tensor.T).max()) > INERTIA_SYMMETRY_RTOL * scale:
        raise ParameterError(name, out, "must be symmetric (I[i][j] == I[j][i])")
    moments = np.linalg.eigvalsh(tensor)
    if moments[0] <= 0.0:
        raise ParameterError(name, out, f"must be positive definite (principal moments {moments.tolist()})")
    if moments[0] + moments[1] < moments[2] * (1.0 - INERTIA_SYMMETRY_RTOL):
        raise ParameterError(name, out, "principal moments must satisfy A + B >= C (a physical body)")
    return tuple(out)  # type: ignore[return-value]


@dataclass(frozen=True)
class Bus6Params:
    """The rigid bus on a free joint; its mass centre is the bus centre (body origin).

    Attributes:
        mass_kg: bus mass m0.
        inertia_kgm2: 3x3 inertia tensor about the bus centre in bus axes. ``None`` gives
            the planar model's I0 = m0 * bar_height_m**2 / 12 about every axis.
        bar_height_m: the attachments of a side sit at y = +-bar_height_m / 2 ...
        attach_offset_x_m: ... and x = +-attach_offset_x_m; in z at +-h/2 of their panel.
    """

    mass_kg: float = TABLE1_BUS_MASS_KG
    inertia_kgm2: tuple[tuple[float, float, float], ...] | None = None
    bar_height_m: float = TABLE1_GAP_M
    attach_offset_x_m: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        mass_ok = p.check(check_positive, "mass_kg", self.mass_kg)
        bar_ok = p.check(check_positive, "bar_height_m", self.bar_height_m) and p.check(
            check_at_most, "bar_height_m", self.bar_height_m, MAX_EXTENT_M
        )
        if p.check(check_non_negative, "attach_offset_x_m", self.attach_offset_x_m):
            p.check(check_at_most, "attach_offset_x_m", self.attach_offset_x_m, MAX_EXTENT_M)
        if self.inertia_kgm2 is None and mass_ok and bar_ok:
            i0 = self.mass_kg * self.bar_height_m**2 / 12.0
            object.__setattr__(self, "inertia_kgm2", ((i0, 0.0, 0.0), (0.0, i0, 0.0), (0.0, 0.0, i0)))
        elif self.inertia_kgm2 is not None:
            tensor = p.attempt(check_inertia, "inertia_kgm2", self.inertia_kgm2)
            if tensor is not None:
                object.__setattr__(self, "inertia_kgm2", tensor)
        p.raise_if_any()

    @property
    def inertia(self) -> np.ndarray:
        """(3, 3) inertia tensor [kg m^2] in bus axes (a fresh array)."""
        assert self.inertia_kgm2 is not None
        return np.array(self.inertia_kgm2, dtype=float)


@dataclass(frozen=True)
class Panel6Params:
    """One double-layer panel; columns at x = +-(offset + j gap_m), rows at y = +-gap_m / 2.

    Attributes:
        side: ``left`` (negative x) or ``right``.
        segments: number of square segments (columns of nodes).
        mass_kg: mass m of each lattice node (each dumbbell; half in each layer).
        gap_m: lattice spacing l.
        kx_n_per_m, ky_n_per_m, kd_n_per_m: the paper's in-plane stiffnesses, which the
            panel has exactly (the layer springs and the webs share them).
        thickness_m: distance h between the layers; ``None`` (the default) gives h = gap_m,
            a square cross-section, whose first out-of-plane bending mode is close to the
            first in-plane one (with h = 0.05 m it is about six times lower, see the tests).
        web_x_n_per_m: each shear web along a row (out-of-plane bending and torsion).
        web_y_n_per_m: each shear web across a column (section shear; 0 leaves it out).
        damping_ns_per_m: the paper's in-plane damping per spring, shared like stiffness.
    """

    side: Side
    segments: int = TABLE1_SEGMENTS
    mass_kg: float = TABLE1_MASS_KG
    gap_m: float = TABLE1_GAP_M
    kx_n_per_m: float = TABLE1_KX_N_PER_M
    ky_n_per_m: float = TABLE1_KY_N_PER_M
    kd_n_per_m: float = TABLE1_KD_N_PER_M
    thickness_m: float | None = None
    web_x_n_per_m: float = DEFAULT_WEB_N_PER_M
    web_y_n_per_m: float = DEFAULT_WEB_N_PER_M
    damping_ns_per_m: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "side", self.side, SIDES)
        p.check(check_count, "segments", self.segments, 1, MAX_SEGMENTS)
        p.check(check_positive, "mass_kg", self.mass_kg)
        gap_ok = p.check(check_positive, "gap_m", self.gap_m) and p.check(check_spacing, "gap_m", self.gap_m)
        if gap_ok and isinstance(self.segments, int) and self.segments * self.gap_m > MAX_EXTENT_M:
            p.add(ParameterError("gap_m", self.gap_m, f"segments * gap_m must be at most {MAX_EXTENT_M:g} m"))
        for name in ("kx_n_per_m", "ky_n_per_m", "kd_n_per_m", "web_x_n_per_m"):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_non_negative, "web_y_n_per_m", self.web_y_n_per_m)
        if self.thickness_m is None and gap_ok:
            object.__setattr__(self, "thickness_m", float(self.gap_m))
        elif self.thickness_m is not None and p.check(check_positive, "thickness_m", self.thickness_m) and gap_ok:
            p.check(check_at_most, "thickness_m", self.thickness_m, self.gap_m)
        p.check(check_non_negative, "damping_ns_per_m", self.damping_ns_per_m)
        if not p:  # the layers must keep a positive share of ky (kx depends on the bus: Spacecraft6Params)
            _check_layer_share(p, self, "web_y_n_per_m", self.ky_n_per_m, self.web_y_n_per_m, self.gap_m)
        p.raise_if_any()

    @property
    def thickness(self) -> float:
        """h [m] (never None after construction)."""
        assert self.thickness_m is not None
        return self.thickness_m

    def layer_stiffness_n_per_m(self, paper_n_per_m: float, web_n_per_m: float, span_m: float) -> float:
        """Stiffness of each layer spring whose in-plane span_m is shared with two webs."""
        return paper_n_per_m / 2.0 - web_n_per_m * span_m**2 / (span_m**2 + self.thickness**2)

    @property
    def n_nodes(self) -> int:
        return 2 * self.segments


def _check_wheels(bus: Bus6Params, wheel: WheelParams) -> None:
    """The wheels are part of the bus: their masses below m0, and the bus body left a
    physical inertia tensor once their rotors' are taken from I0."""
    from wbc_mujoco.actuators.wheel_set import rotors_inertia, wheel_axes

    axes = wheel_axes(wheel)
    if len(axes) * wheel.mass_kg >= bus.mass_kg:
        raise ParameterError(
            "actuators.wheel.mass_kg",
            wheel.mass_kg,
            f"the {len(axes)} wheels must weigh less than the bus (they are part of it)",
        )
    left = np.linalg.eigvalsh(bus.inertia - rotors_inertia(wheel))
    if left[0] <= 0.0 or left[0] + left[1] < left[2] * (1.0 - INERTIA_SYMMETRY_RTOL):
        raise ParameterError(
            "actuators.wheel.inertia_kgm2",
            wheel.inertia_kgm2,
            f"the {len(axes)} rotors' inertia must be well below the bus's inertia_kgm2 (they are part of it)",
        )


def _check_layer_share(p: Problems, panel: Panel6Params, name: str, paper: float, web: float, span_m: float) -> None:
    """Record a problem if two webs leave the layer springs of span_m no stiffness."""
    if panel.layer_stiffness_n_per_m(paper, web, span_m) <= 0.0:
        most = paper / 2.0 * (span_m**2 + panel.thickness**2) / span_m**2
        p.add(ParameterError(name, web, f"must be below {most:.6g} N/m, or the layer springs go slack"))


def _table1_panels() -> tuple[Panel6Params, ...]:
    return (Panel6Params(side="left"), Panel6Params(side="right"))


@dataclass(frozen=True)
class Spacecraft6Params:
    """A bus with at most one double-layer panel per side.

    Attributes:
        name: model name (the file ``models/{name}.xml``).
        bus: the rigid bus.
        panels: the lattice panels, at most one per side (stored left first).
        structures: the other appendage models (hinged panels, beams, modal data:
            ``plants/appendages/structures.py``, each on a mount with a 6-axis load cell), at
            most one appendage per side in all.
        actuators: what moves the bus (``[actuators]``; default: ideal world-axis motors):
            saturated motors, body-fixed thrusters (``forces = "thrusters"``; twelve box
            jets by default) and a reaction-wheel set for the torque (``torque =
            "wheel"``: a pyramid of four by default, ``actuators/wheel_set.py``).
        sensors: the sensors' imperfections (``[sensors]``; default: perfect sensors).
    """

    name: str = "table1_6dof"
    bus: Bus6Params = field(default_factory=Bus6Params)
    panels: tuple[Panel6Params, ...] = field(default_factory=_table1_panels)
    structures: tuple[Any, ...] = ()
    actuators: ActuatorsParams = field(default_factory=ActuatorsParams)
    sensors: SensorsParams = field(default_factory=SensorsParams)

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_name, "name", self.name)
        if not isinstance(self.bus, Bus6Params):
            p.add(ParameterError("bus", self.bus, "must be a Bus6Params"))
        if not isinstance(self.panels, (tuple, list)) or not all(isinstance(a, Panel6Params) for a in self.panels):
            p.add(ParameterError("panels", self.panels, "must be a sequence of Panel6Params"))
            p.raise_if_any()
        sides = [a.side for a in self.panels] + [s.side for s in self.structures]
        if len(set(sides)) != len(sides):
            p.add(ParameterError("panels", sides, "at most one panel per side"))
        if not isinstance(self.actuators, ActuatorsParams):
            p.add(ParameterError("actuators", self.actuators, "must be an ActuatorsParams"))
        else:
            if (wheel := self.actuators.wheel) is not None and isinstance(self.bus, Bus6Params):
                p.attempt(_check_wheels, self.bus, wheel)
            for err in jet_dimension_problems(self.actuators, spatial=True):
                p.add(err)
        if not isinstance(self.sensors, SensorsParams):
            p.add(ParameterError("sensors", self.sensors, "must be a SensorsParams"))
        if not p:
            for i, panel in enumerate(self.panels):  # the root bay may be longer than the others
                sub = Problems()
                span = self.root_span_m(panel)
                _check_layer_share(sub, panel, "web_x_n_per_m", panel.kx_n_per_m, panel.web_x_n_per_m, span)
                for err in sub.found:
                    p.add(err, f"panels[{i}]")
        p.raise_if_any()
        object.__setattr__(self, "panels", tuple(sorted(self.panels, key=lambda a: SIDES.index(a.side))))

    def root_span_m(self, panel: Panel6Params) -> float:
        """In-plane length of a root kx spring (attachment to column 1 along a row)."""
        return math.hypot(panel.gap_m, (panel.gap_m - self.bus.bar_height_m) / 2.0)

    def panel(self, side: Side) -> Panel6Params | None:
        return next((a for a in self.panels if a.side == side), None)
