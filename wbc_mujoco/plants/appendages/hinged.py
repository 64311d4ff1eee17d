"""Hinged rigid panels: a chain of rigid plates on torsional-spring hinges (a deployable array).

    HingedPanelsParams(side="right", panels=2, panel_mass_kg=6.0, panel_length_m=1.5,
                       panel_width_m=1.0, hinge_stiffness_nm_per_rad=40.0,
                       hinge_damping_nms_per_rad=0.1)

Each plate is a body on a hinge at its inner edge (the first at the bus, at x =
+-attach_x_m; the next at the previous plate's outer edge) with MuJoCo's joint ``stiffness``
and ``damping``: Basilisk's ``hingedRigidBodyStateEffector``. The hinge line runs across the
plate, along its width: ``hinge_axis`` ``z`` (the default: the planar kind's, the plate
standing in the x-z plane and swinging in the spacecraft's plane) or ``y`` (the plate lying
in the x-y plane, flapping out of it: a deployable array on a six-DOF bus, whose panels lie
in that plane; the six-DOF table's default). A plate is a thin uniform rectangle: inertia
about its centre m L^2 / 12 about the hinge axis, so a clamped single plate swings at
sqrt(k / I_hinge), I_hinge = m L^2 / 3, whichever the axis. The interface load is a
6-axis load cell (``force``/``torque`` sensors) at the root hinge's site: the wrench the bus
exerts on the first plate, the hinge spring's torque included (MuJoCo reports both the
constraint force and the joint's passive torque there; tests/plants/appendages checks it
against Newton's law). Nothing else of the panels is sensed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

from wbc_mujoco.config.checks import MAX_SEGMENTS, check_choice, check_count, check_non_negative, check_positive
from wbc_mujoco.errors import Problems

if TYPE_CHECKING:
    from dm_control import mjcf

__all__ = [
    "HINGE_AXES",
    "PANEL_THICKNESS_M",
    "HingedPanelsParams",
    "add_hinged_panels",
    "hinge_joint",
    "panel_body",
    "root_site",
]

SIDES: Final = ("left", "right")
HINGE_AXES: Final = {"z": (0, 0, 1), "y": (0, 1, 0)}
PANEL_THICKNESS_M: Final = 0.02  # drawing only: the inertia is a thin plate's
RGBA: Final = (0.2, 0.3, 0.7, 1.0)


@dataclass(frozen=True)
class HingedPanelsParams:
    """A chain of rigid plates on sprung hinges (see the module docstring); units in the names."""

    side: str
    panels: int = 1
    panel_mass_kg: float = 6.0
    panel_length_m: float = 1.5
    panel_width_m: float = 1.0
    hinge_stiffness_nm_per_rad: float = 40.0
    hinge_damping_nms_per_rad: float = 0.0
    hinge_axis: str = "z"

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "side", self.side, SIDES)
        p.check(check_count, "panels", self.panels, 1, MAX_SEGMENTS)
        for name in ("panel_mass_kg", "panel_length_m", "panel_width_m", "hinge_stiffness_nm_per_rad"):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_non_negative, "hinge_damping_nms_per_rad", self.hinge_damping_nms_per_rad)
        p.check(check_choice, "hinge_axis", self.hinge_axis, tuple(HINGE_AXES))
        p.raise_if_any()

    @property
    def inertia_centre_kgm2(self) -> tuple[float, float, float]:
        """A thin plate's principal inertia (x, y, z) about its centre: x along it, its width
        along the hinge axis (m L^2 / 12 about it), the third axis its normal."""
        m, length, width = self.panel_mass_kg, self.panel_length_m, self.panel_width_m
        normal = m * (length**2 + width**2) / 12
        if self.hinge_axis == "y":
            return m * width**2 / 12, m * length**2 / 12, normal
        return m * width**2 / 12, normal, m * length**2 / 12

    @property
    def plate_half_size_m(self) -> tuple[float, float, float]:
        """The drawn box's half sizes (x, y, z): its width along the hinge axis."""
        thin, width = PANEL_THICKNESS_M / 2, self.panel_width_m / 2
        return (
            (self.panel_length_m / 2, width, thin) if self.hinge_axis == "y" else (self.panel_length_m / 2, thin, width)
        )


def panel_body(side: str, j: int) -> str:
    return f"{side}_panel{j}"


def hinge_joint(side: str, j: int) -> str:
    return f"{side}_hinge{j}"


def root_site(side: str) -> str:
    return f"{side}_panel_root"


def add_hinged_panels(
    root: mjcf.RootElement,
    bus: mjcf.Element,
    params: HingedPanelsParams,
    attach_x_m: float = 0.0,
    *,
    load_cell: bool = True,
) -> None:
    """The plates under ``bus`` (the root hinge at x = +-attach_x_m) and, with ``load_cell``,
    the root load cell on the first plate (``structures.py`` puts one on a mount instead)."""
    length, sign = params.panel_length_m, (1.0 if params.side == "right" else -1.0)
    inertia = list(params.inertia_centre_kgm2)
    parent = bus
    for j in range(1, params.panels + 1):
        body = parent.add(
            "body", name=panel_body(params.side, j), pos=[sign * attach_x_m, 0, 0] if j == 1 else [length, 0, 0]
        )
        if j == 1 and sign < 0:
            body.quat = [0.0, 0.0, 0.0, 1.0]  # the left chain points along -x
        body.add(
            "joint",
            name=hinge_joint(params.side, j),
            type="hinge",
            axis=list(HINGE_AXES[params.hinge_axis]),
            stiffness=params.hinge_stiffness_nm_per_rad,
            damping=params.hinge_damping_nms_per_rad,
        )
        body.add("inertial", pos=[length / 2, 0, 0], mass=params.panel_mass_kg, diaginertia=inertia)
        body.add(
            "geom",
            name=f"{panel_body(params.side, j)}_geom",
            type="box",
            size=list(params.plate_half_size_m),
            pos=[length / 2, 0, 0],
            contype=0,
            conaffinity=0,
            mass=0.0,
            rgba=RGBA,
        )
        if j == 1 and load_cell:
            site = body.add("site", name=root_site(params.side), pos=[0, 0, 0])
            root.sensor.add("force", name=f"{root_site(params.side)}_force", site=site)
            root.sensor.add("torque", name=f"{root_site(params.side)}_torque", site=site)
        parent = body
