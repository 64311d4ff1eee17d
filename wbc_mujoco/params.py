"""Physical parameters of the spacecraft and of the 1-D chains, validated on construction.

Every field carries its unit in its name. Defaults are the paper's Table 1 (kx 7 kN/m,
ky 8 kN/m, kd 10 kN/m, m 0.2 kg, m0 50 kg, l 0.25 m, five segments per side). The paper
gives no bus inertia; the default is that of a thin bar as tall as the attachment bar,
I0 = m0 * h**2 / 12 (0.26 kg m^2 for Table 1).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Final

from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.naming import SIDES, Side

TABLE1_KX_N_PER_M: Final = 7000.0
TABLE1_KY_N_PER_M: Final = 8000.0
TABLE1_KD_N_PER_M: Final = 10000.0
TABLE1_MASS_KG: Final = 0.2
TABLE1_BUS_MASS_KG: Final = 50.0
TABLE1_GAP_M: Final = 0.25
TABLE1_SEGMENTS: Final = 5

CHAIN_MASS_KG: Final = 1.0
CHAIN_STIFFNESS_N_PER_M: Final = 10.0

MAX_SEGMENTS: Final = 100
# Point masses are drawn as spheres of this radius (build.py); nodes closer than two radii
# would overlap, and a spring between nodes at (nearly) one point has no direction.
POINT_MASS_RADIUS_M: Final = 0.02
MIN_NODE_SPACING_M: Final = 2 * POINT_MASS_RADIUS_M
MAX_EXTENT_M: Final = 1.0e4
_NAME_PATTERN: Final = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def _is_finite_number(value: object) -> bool:
    """A real number (not a bool) that converts to a finite float (huge integers do not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def check_positive(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number > 0."""
    if not _is_finite_number(value) or value <= 0:
        raise ParameterError(name, value, "must be a finite number > 0")


def check_non_negative(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number >= 0."""
    if not _is_finite_number(value) or value < 0:
        raise ParameterError(name, value, "must be a finite number >= 0")


def check_finite(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number."""
    if not _is_finite_number(value):
        raise ParameterError(name, value, "must be a finite number")


def check_count(name: str, value: int, low: int, high: int) -> None:
    """Raise ParameterError unless value is an integer in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ParameterError(name, value, f"must be an integer from {low} to {high}")


def check_at_most(name: str, value: float, high: float) -> None:
    """Raise ParameterError if value (already a finite number) exceeds high."""
    if value > high:
        raise ParameterError(name, value, f"must be at most {high:g}")


def check_extent(name: str, value: float, extent_m: float, what: str) -> None:
    """Raise ParameterError if the structure would reach further than MAX_EXTENT_M."""
    if extent_m > MAX_EXTENT_M:
        raise ParameterError(name, value, f"{what} = {extent_m:g} m; must be at most {MAX_EXTENT_M:g} m")


def check_choice(name: str, value: object, choices: tuple[str, ...]) -> None:
    """Raise ParameterError unless value is one of the strings in choices."""
    if not isinstance(value, str) or value not in choices:
        raise ParameterError(name, value, f"must be one of {', '.join(choices)}")


def check_bool(name: str, value: object) -> None:
    if not isinstance(value, bool):
        raise ParameterError(name, value, "must be true or false")


def check_spacing(name: str, value: float) -> None:
    """Raise ParameterError if lattice nodes this far apart would overlap."""
    if value < MIN_NODE_SPACING_M:
        raise ParameterError(
            name,
            value,
            f"point masses closer than {MIN_NODE_SPACING_M:g} m would overlap (drawn that wide); must be >= that",
        )


def check_list(name: str, value: object, low: int, high: int, what: str) -> tuple[float, ...]:
    """value as a tuple, if it is a list or tuple of low..high numbers; else ParameterError."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
        raise ParameterError(name, value, f"must be a list of {low} to {high} numbers ({what})")
    if not low <= len(value) <= high:
        raise ParameterError(name, list(value), f"must list {low} to {high} {what}")
    return tuple(value)


def check_name(name: str, value: str) -> None:
    """Raise ParameterError unless value can name a model file."""
    if not isinstance(value, str) or not _NAME_PATTERN.match(value):
        raise ParameterError(name, value, "must be a non-empty name of letters, digits, '_', '-' or '.'")


@dataclass(frozen=True)
class BusParams:
    """The rigid bus (the paper's "actuator", of mass m0 and inertia I0).

    Attributes:
        mass_kg: bus mass m0.
        bar_height_m: distance between the two attachment points of a side (the bus bar
            of Fig. 8); the attachments sit at y = +-bar_height_m / 2.
        attach_offset_x_m: attachments sit at x = +-attach_offset_x_m (0: one bar at x = 0).
        inertia_kgm2: moment of inertia about z through the bus centre, I0. ``None`` gives
            the thin-bar value mass_kg * bar_height_m**2 / 12.
    """

    mass_kg: float = TABLE1_BUS_MASS_KG
    bar_height_m: float = TABLE1_GAP_M
    attach_offset_x_m: float = 0.0
    inertia_kgm2: float | None = None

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
        p.raise_if_any()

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
        appendages: the panels, at most one per side.
    """

    name: str = "table1"
    bus: BusParams = field(default_factory=BusParams)
    appendages: tuple[AppendageParams, ...] = field(default_factory=_table1_appendages)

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
        sides = [a.side for a in self.appendages]
        if len(set(sides)) != len(sides):
            p.add(ParameterError("appendages", sides, "at most one appendage per side"))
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


@dataclass(frozen=True)
class ChainParams:
    """The 1-D chain of Figs. 1 and 4: actuator m0 - k1 - m1 - k2 - m2 - ...

    Attributes:
        name: model name; the generated file is ``models/{name}.xml``.
        actuator_mass_kg: actuator mass m0 (ignored by a kinematic, ideal actuator).
        masses_kg: m1, m2, ...
        stiffnesses_n_per_m: k1 (actuator to m1), k2 (m1 to m2), ...; one per mass.
        gap_m: rest length of every spring (geometry only; the dynamics are linear).
        damping_ns_per_m: viscous damping of every spring (default 0).
    """

    name: str = "chain2"
    actuator_mass_kg: float = 50.0
    masses_kg: tuple[float, ...] = (CHAIN_MASS_KG, CHAIN_MASS_KG)
    stiffnesses_n_per_m: tuple[float, ...] = (CHAIN_STIFFNESS_N_PER_M, CHAIN_STIFFNESS_N_PER_M)
    gap_m: float = 1.0
    damping_ns_per_m: float = 0.0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_name, "name", self.name)
        p.check(check_positive, "actuator_mass_kg", self.actuator_mass_kg)
        masses = p.attempt(check_list, "masses_kg", self.masses_kg, 1, MAX_SEGMENTS, "masses")
        stiffnesses = p.attempt(check_list, "stiffnesses_n_per_m", self.stiffnesses_n_per_m, 1, MAX_SEGMENTS, "springs")
        if masses is not None:
            object.__setattr__(self, "masses_kg", masses)
            for i, m in enumerate(masses):
                p.check(check_positive, f"masses_kg[{i}]", m)
        if stiffnesses is not None:
            object.__setattr__(self, "stiffnesses_n_per_m", stiffnesses)
            for i, k in enumerate(stiffnesses):
                p.check(check_positive, f"stiffnesses_n_per_m[{i}]", k)
            if masses is not None and len(stiffnesses) != len(masses):
                p.add(
                    ParameterError(
                        "stiffnesses_n_per_m", list(stiffnesses), f"must list one stiffness per mass ({len(masses)})"
                    )
                )
        if p.check(check_positive, "gap_m", self.gap_m) and p.check(check_spacing, "gap_m", self.gap_m) and not p:
            p.check(check_extent, "gap_m", self.gap_m, self.gap_m * len(self.masses_kg), "masses * gap_m")
        p.check(check_non_negative, "damping_ns_per_m", self.damping_ns_per_m)
        p.raise_if_any()


INTEGRATORS: Final = ("RK4", "Euler", "implicit", "implicitfast")
DEFAULT_DIVERGENCE_LIMIT: Final = 1.0e3  # m or rad: far beyond any manoeuvre in the paper
MIN_TIMESTEP_S: Final = 1e-6
MAX_TIMESTEP_S: Final = 0.1
MAX_CONTROL_PERIOD_STEPS: Final = 10_000
MAX_STEPS: Final = 100_000_000  # physics steps in one run: about an hour of wall time at 40 us/step


@dataclass(frozen=True)
class SimulationParams:
    """Physics and loop settings.

    Attributes:
        timestep_s: physics step.
        integrator: MuJoCo integrator name. Undamped lattices need RK4 (Euler loses or
            gains energy at this step size).
        control_period_steps: physics steps per control period (the controller's rate). A
            scenario file may give ``control_period_s`` instead, a whole multiple of the step.
        divergence_limit: a bus coordinate beyond this (m or rad), or a non-finite sensor,
            stops the run and reports it as diverged.
    """

    timestep_s: float = 1e-3
    integrator: str = "RK4"
    control_period_steps: int = 1
    divergence_limit: float = DEFAULT_DIVERGENCE_LIMIT

    def __post_init__(self) -> None:
        p = Problems()
        if p.check(check_positive, "timestep_s", self.timestep_s) and not (
            MIN_TIMESTEP_S <= self.timestep_s <= MAX_TIMESTEP_S
        ):
            p.add(
                ParameterError(
                    "timestep_s", self.timestep_s, f"must be from {MIN_TIMESTEP_S:g} s to {MAX_TIMESTEP_S:g} s"
                )
            )
        p.check(check_choice, "integrator", self.integrator, INTEGRATORS)
        p.check(check_count, "control_period_steps", self.control_period_steps, 1, MAX_CONTROL_PERIOD_STEPS)
        p.check(check_positive, "divergence_limit", self.divergence_limit)
        p.raise_if_any()

    @property
    def control_period_s(self) -> float:
        return self.timestep_s * self.control_period_steps
