"""An appendage given as FEM modal data at its interface: one spring-mass per mode.

    ModalAppendageParams(side="right", modes=(ModeData(0.8, 0.005, 6.5, "y"),
                                               ModeData(5.2, 0.01, 7.9, "x")),
                         residual_mass_kg=2.0, residual_inertia_kgm2=0.5, attach_x_m=0.05)

This is the equivalent mechanical model an FEM tool's modal effective masses define: each
mode is a body of its effective mass on a slide along its direction (of its effective
inertia on a hinge, for ``rx``, ``ry``, ``rz``; a planar bus takes ``rz`` only), on a
spring k = m_eff w^2 with a damper c = 2 zeta m_eff w, all at the interface point; what no
mode carries (the residual mass and inertia) is a rigid body fixed to the bus there. With the bus
clamped each spring-mass is a mode of exactly the given frequency and damping, and loads the
interface with exactly its effective mass along its direction (``wbc-mujoco modes
--clamped``); free-floating, the modes couple through the bus. Each modal body carries a
6-axis load cell (``force``/``torque``) at the interface point; the interface wrench of the
flexible part is their sum (their sites coincide; the residual body is rigid with the bus).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Final

from wbc_mujoco.config.checks import check_choice, check_non_negative, check_positive
from wbc_mujoco.errors import ParameterError, Problems

if TYPE_CHECKING:
    from dm_control import mjcf

__all__ = ["DIRECTIONS", "ModalAppendageParams", "ModeData", "add_modal_appendage", "mode_body"]

DIRECTIONS: Final = {
    "x": (1.0, 0.0, 0.0),
    "y": (0.0, 1.0, 0.0),
    "z": (0.0, 0.0, 1.0),
    "rx": (1.0, 0.0, 0.0),
    "ry": (0.0, 1.0, 0.0),
    "rz": (0.0, 0.0, 1.0),
}
# a mode about an axis: a hinge, its effective_mass_kg an inertia [kg m^2]; rx and ry only on a
# six-DOF bus (a planar bus turns about z alone: ``structures.parse_structure`` refuses them)
ROTATIONS: Final = ("rx", "ry", "rz")
SIDES: Final = ("left", "right")
MAX_MODES: Final = 50


@dataclass(frozen=True)
class ModeData:
    """One interface mode: frequency [Hz], damping ratio, effective mass [kg] (an effective
    inertia [kg m^2] for ``rx``, ``ry``, ``rz``, a rotation about an interface axis), direction."""

    frequency_hz: float
    damping_ratio: float
    effective_mass_kg: float
    direction: str = "y"

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "frequency_hz", self.frequency_hz)
        p.check(check_non_negative, "damping_ratio", self.damping_ratio)
        p.check(check_positive, "effective_mass_kg", self.effective_mass_kg)
        p.check(check_choice, "direction", self.direction, tuple(DIRECTIONS))
        p.raise_if_any()

    @property
    def stiffness_n_per_m(self) -> float:
        return self.effective_mass_kg * (2 * math.pi * self.frequency_hz) ** 2

    @property
    def damping_ns_per_m(self) -> float:
        return 2 * self.damping_ratio * self.effective_mass_kg * 2 * math.pi * self.frequency_hz


@dataclass(frozen=True)
class ModalAppendageParams:
    """An appendage by its interface modes (see the module docstring)."""

    side: str
    modes: tuple[ModeData, ...] = field(default_factory=tuple)
    residual_mass_kg: float = 0.0
    residual_inertia_kgm2: float = 0.0
    attach_x_m: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "side", self.side, SIDES)
        if not self.modes or len(self.modes) > MAX_MODES or not all(isinstance(m, ModeData) for m in self.modes):
            p.add(ParameterError("modes", self.modes, f"must be 1 to {MAX_MODES} modes"))
        p.check(check_non_negative, "residual_mass_kg", self.residual_mass_kg)
        p.check(check_non_negative, "residual_inertia_kgm2", self.residual_inertia_kgm2)
        p.check(check_non_negative, "attach_x_m", self.attach_x_m)
        p.raise_if_any()


def mode_body(side: str, j: int) -> str:
    return f"{side}_mode{j}"


def add_modal_appendage(
    root: mjcf.RootElement, bus: mjcf.Element, params: ModalAppendageParams, *, load_cell: bool = True
) -> None:
    """The residual body and one spring-mass per mode under ``bus`` at x = +-attach_x_m, each
    with its load cell when ``load_cell`` (``structures.py`` puts one on a mount instead)."""
    from wbc_mujoco.plants.mjcf import POINT_MASS_INERTIA_KGM2  # MuJoCo only when a model is built

    sign = 1.0 if params.side == "right" else -1.0
    at = [sign * params.attach_x_m, 0.0, 0.0]
    if params.residual_mass_kg > 0:
        residual = bus.add("body", name=f"{params.side}_residual", pos=at)
        i = max(params.residual_inertia_kgm2, POINT_MASS_INERTIA_KGM2)
        residual.add("inertial", pos=[0, 0, 0], mass=params.residual_mass_kg, diaginertia=[i, i, i])
    for j, mode in enumerate(params.modes, 1):
        body = bus.add("body", name=mode_body(params.side, j), pos=at)
        rotation = mode.direction in ROTATIONS
        body.add(
            "joint",
            name=f"{mode_body(params.side, j)}_{mode.direction}",
            type="hinge" if rotation else "slide",
            axis=list(DIRECTIONS[mode.direction]),
            stiffness=mode.stiffness_n_per_m,
            damping=mode.damping_ns_per_m,
        )
        if rotation:  # a token mass on the axis, the effective inertia about it (a disc normal to it)
            inertia = [mode.effective_mass_kg / 2] * 3
            inertia[DIRECTIONS[mode.direction].index(1.0)] = mode.effective_mass_kg
            body.add("inertial", pos=[0, 0, 0], mass=POINT_MASS_INERTIA_KGM2, diaginertia=inertia)
        else:
            body.add("inertial", pos=[0, 0, 0], mass=mode.effective_mass_kg, diaginertia=[POINT_MASS_INERTIA_KGM2] * 3)
        if not load_cell:
            continue
        site = body.add("site", name=f"{mode_body(params.side, j)}_site", pos=[0, 0, 0])
        root.sensor.add("force", name=f"{mode_body(params.side, j)}_force", site=site)
        root.sensor.add("torque", name=f"{mode_body(params.side, j)}_torque", site=site)
