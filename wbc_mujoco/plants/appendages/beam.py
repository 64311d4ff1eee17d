"""A continuous beam from its material and cross-section, as a chain of rigid segments.

    BeamParams(side="right", youngs_modulus_pa=70e9, density_kg_m3=2700, length_m=2.0,
               width_m=0.1, thickness_m=0.005, segments=16)

Why rigid segments on sprung joints and not MuJoCo 4's flex: a chain of bodies with hinge
and slide joints carrying ``stiffness`` (MuJoCo's own joint springs) is exact, linear, runs
under RK4 like the rest of the testbed, and every piece of the analysis (tangent-space
linearisation, the compiled engine's gathers) already handles bodies and joints; the flex
elasticity solver is experimental on the GPU and the cable plugin is not shipped
(``<composite>`` is gone). The chain is Hencky's: n segments of length d = L / n, each on a
slide (axial) and a hinge (bending about z, in the plane) at its root end, springs
EA / d and EI / d between segments and 2 EA / d, 2 EI / d at the clamped root (the root
joint stands for the half segment beyond it). Its bus-clamped frequencies converge to the
Euler-Bernoulli cantilever's (beta_k L = 1.8751, 4.6941, 7.8548, w_k = (beta_k L)^2
sqrt(EI / (rho A L^4))) and to the fixed-free rod's ((2k - 1) pi / 2 sqrt(E / rho) / L) as
O(1 / n^2); docs/appendages.md gives the table.

The beam lies along x (``right``: +x; ``left``: -x) in the spacecraft's plane; ``thickness_m``
is its depth in the plane (y), ``width_m`` out of it (z): in-plane bending (about z) uses
I = width thickness^3 / 12. ``bending = "both"`` (a six-DOF bus's default) adds a hinge about
y at each joint, out-of-plane bending with I = thickness width^3 / 12 (the same Hencky
chain, its springs from that I); torsion stays rigid (no shear modulus is given). Each
segment carries its rotary inertia m (d^2 + t^2) / 12 about z, m (d^2 + w^2) / 12 about y
(the beam is Euler-Bernoulli only as t / L, w / L -> 0). ``axial = false`` leaves the
slides out (an axially rigid beam): the axial springs EA / d are stiff (a 2 m aluminium
strip in 16 segments: w_max ~ 1e5 rad/s), beyond what RK4 at 1 ms integrates.
``damping_ratio`` makes each joint's damping beta times its stiffness, beta = 2 zeta / w_1
(w_1 the Euler-Bernoulli first bending frequency of the joint's plane; the axial slides
take the in-plane one's): stiffness-proportional damping, zeta on each plane's first mode,
rising with frequency.

A 6-axis load cell (``force`` and ``torque`` sensors) sits at the root site of the first
segment: the interface wrench with the bus, what a spacecraft would fit. Nothing else of
the beam is sensed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

from wbc_mujoco.config.checks import (
    MAX_SEGMENTS,
    check_bool,
    check_choice,
    check_count,
    check_non_negative,
    check_positive,
)
from wbc_mujoco.errors import ParameterError, Problems

if TYPE_CHECKING:
    from dm_control import mjcf

__all__ = ["BEAM_DEFAULT_SEGMENTS", "EULER_BERNOULLI_BETA_L", "BeamParams", "add_beam", "beam_body", "beam_site"]

BEAM_DEFAULT_SEGMENTS: Final = 16  # first three clamped modes within 0.2, 0.7, 1.1 % (docs/appendages.md)
EULER_BERNOULLI_BETA_L: Final = (1.8751040687, 4.6940911330, 7.8547574382)
SIDES: Final = ("left", "right")
BENDING: Final = ("in-plane", "both")  # the planes a beam bends in: about z, or about z and y
ROOT_FACTOR: Final = 2.0  # Hencky: the clamped root joint's springs are twice the others
RGBA: Final = (0.55, 0.55, 0.85, 1.0)


@dataclass(frozen=True)
class BeamParams:
    """One beam (see the module docstring); units in the names. Give the density or the mass."""

    side: str
    youngs_modulus_pa: float
    length_m: float
    width_m: float
    thickness_m: float
    density_kg_m3: float | None = None
    mass_kg: float | None = None
    segments: int = BEAM_DEFAULT_SEGMENTS
    damping_ratio: float = 0.0
    axial: bool = True
    bending: str = "in-plane"

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "side", self.side, SIDES)
        for name in ("youngs_modulus_pa", "length_m", "width_m", "thickness_m"):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_count, "segments", self.segments, 1, MAX_SEGMENTS)
        p.check(check_non_negative, "damping_ratio", self.damping_ratio)
        p.check(check_bool, "axial", self.axial)
        p.check(check_choice, "bending", self.bending, BENDING)
        if (self.density_kg_m3 is None) == (self.mass_kg is None):
            p.add(ParameterError("density_kg_m3", self.density_kg_m3, "give either density_kg_m3 or mass_kg"))
        for name in ("density_kg_m3", "mass_kg"):
            if getattr(self, name) is not None:
                p.check(check_positive, name, getattr(self, name))
        p.raise_if_any()

    @property
    def area_m2(self) -> float:
        return self.width_m * self.thickness_m

    @property
    def second_moment_m4(self) -> float:
        """I of in-plane bending (about z): width thickness^3 / 12."""
        return self.width_m * self.thickness_m**3 / 12.0

    @property
    def second_moment_out_of_plane_m4(self) -> float:
        """I of out-of-plane bending (about y): thickness width^3 / 12."""
        return self.thickness_m * self.width_m**3 / 12.0

    @property
    def total_mass_kg(self) -> float:
        if self.mass_kg is not None:
            return self.mass_kg
        assert self.density_kg_m3 is not None
        return self.density_kg_m3 * self.area_m2 * self.length_m

    @property
    def line_density_kg_m(self) -> float:
        return self.total_mass_kg / self.length_m

    def bending_rad_s(self, mode: int = 1, *, out_of_plane: bool = False) -> float:
        """The Euler-Bernoulli cantilever's k-th bending frequency (k = 1, 2, 3), in the plane
        (about z) or out of it (about y)."""
        bl = EULER_BERNOULLI_BETA_L[mode - 1]
        ei = self.youngs_modulus_pa * (self.second_moment_out_of_plane_m4 if out_of_plane else self.second_moment_m4)
        return bl**2 * math.sqrt(ei / (self.line_density_kg_m * self.length_m**4))

    def axial_rad_s(self, mode: int = 1) -> float:
        """The fixed-free rod's k-th axial frequency."""
        ea = self.youngs_modulus_pa * self.area_m2
        return (2 * mode - 1) * math.pi / 2 * math.sqrt(ea / self.line_density_kg_m) / self.length_m


def beam_body(side: str, j: int) -> str:
    return f"{side}_beam{j}"


def beam_site(side: str) -> str:
    """The root site of the beam: its load cell's."""
    return f"{side}_beam_root"


def add_beam(
    root: mjcf.RootElement, bus: mjcf.Element, params: BeamParams, attach_x_m: float = 0.0, *, load_cell: bool = True
) -> None:
    """The beam's segments under ``bus`` (its root at x = +-attach_x_m) and, with ``load_cell``,
    its load cell on the first segment (``structures.py`` puts one on a mount instead)."""
    n, d = params.segments, params.length_m / params.segments
    m = params.total_mass_kg / n
    kb = params.youngs_modulus_pa * params.second_moment_m4 / d
    ka = params.youngs_modulus_pa * params.area_m2 / d
    beta = 2 * params.damping_ratio / params.bending_rad_s(1)
    joints = [("slide", "axial", [1, 0, 0], ka, beta)] if params.axial else []
    joints.append(("hinge", "bend", [0, 0, 1], kb, beta))
    if params.bending == "both":  # out of the plane: about y, its own I and its own first mode's beta
        ky = params.youngs_modulus_pa * params.second_moment_out_of_plane_m4 / d
        joints.append(
            ("hinge", "flap", [0, 1, 0], ky, 2 * params.damping_ratio / params.bending_rad_s(1, out_of_plane=True))
        )
    t, w = params.thickness_m, params.width_m
    inertia = [m * (w * w + t * t) / 12, m * (d * d + w * w) / 12, m * (d * d + t * t) / 12]
    sign = 1.0 if params.side == "right" else -1.0
    parent = bus
    for j in range(1, n + 1):
        factor = ROOT_FACTOR if j == 1 else 1.0
        pos = [sign * attach_x_m, 0.0, 0.0] if j == 1 else [d, 0.0, 0.0]
        body = parent.add("body", name=beam_body(params.side, j), pos=pos)
        if j == 1 and sign < 0:
            body.quat = [0.0, 0.0, 0.0, 1.0]  # the left beam points along -x
        for kind, suffix, axis, k, b in joints:
            body.add(
                "joint",
                name=f"{beam_body(params.side, j)}_{suffix}",
                type=kind,
                axis=axis,
                stiffness=factor * k,
                damping=b * factor * k,
            )
        body.add("inertial", pos=[d / 2, 0.0, 0.0], mass=m, diaginertia=inertia)
        body.add(
            "geom",
            name=f"{beam_body(params.side, j)}_geom",
            type="box",
            size=[d / 2, t / 2, w / 2],
            pos=[d / 2, 0.0, 0.0],
            contype=0,
            conaffinity=0,
            mass=0.0,
            rgba=RGBA,
        )
        if j == 1 and load_cell:
            site = body.add("site", name=beam_site(params.side), pos=[0.0, 0.0, 0.0])
            root.sensor.add("force", name=f"{beam_site(params.side)}_force", site=site)
            root.sensor.add("torque", name=f"{beam_site(params.side)}_torque", site=site)
        parent = body
