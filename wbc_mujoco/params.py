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

from wbc_mujoco.errors import ParameterError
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
_NAME_PATTERN: Final = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def check_positive(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ParameterError(name, value, "must be a finite number > 0")


def check_non_negative(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number >= 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
        raise ParameterError(name, value, "must be a finite number >= 0")


def check_finite(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(name, value, "must be a finite number")


def check_count(name: str, value: int, low: int, high: int) -> None:
    """Raise ParameterError unless value is an integer in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ParameterError(name, value, f"must be an integer from {low} to {high}")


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
        check_positive("mass_kg", self.mass_kg)
        check_positive("bar_height_m", self.bar_height_m)
        check_non_negative("attach_offset_x_m", self.attach_offset_x_m)
        if self.inertia_kgm2 is None:
            object.__setattr__(self, "inertia_kgm2", self.mass_kg * self.bar_height_m**2 / 12.0)
        check_positive("inertia_kgm2", self.inertia_kgm2)  # type: ignore[arg-type]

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
        if self.side not in SIDES:
            raise ParameterError("side", self.side, f"must be one of {', '.join(SIDES)}")
        check_count("segments", self.segments, 1, MAX_SEGMENTS)
        check_positive("mass_kg", self.mass_kg)
        check_positive("gap_m", self.gap_m)
        check_positive("kx_n_per_m", self.kx_n_per_m)
        check_positive("ky_n_per_m", self.ky_n_per_m)
        check_positive("kd_n_per_m", self.kd_n_per_m)
        check_non_negative("damping_ns_per_m", self.damping_ns_per_m)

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
        check_name("name", self.name)
        sides = [a.side for a in self.appendages]
        if len(set(sides)) != len(sides):
            raise ParameterError("appendages", sides, "at most one appendage per side")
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
        check_name("name", self.name)
        check_positive("actuator_mass_kg", self.actuator_mass_kg)
        object.__setattr__(self, "masses_kg", tuple(self.masses_kg))
        object.__setattr__(self, "stiffnesses_n_per_m", tuple(self.stiffnesses_n_per_m))
        if not 1 <= len(self.masses_kg) <= MAX_SEGMENTS:
            raise ParameterError("masses_kg", list(self.masses_kg), f"must list 1 to {MAX_SEGMENTS} masses")
        if len(self.stiffnesses_n_per_m) != len(self.masses_kg):
            raise ParameterError(
                "stiffnesses_n_per_m",
                list(self.stiffnesses_n_per_m),
                f"must list one stiffness per mass ({len(self.masses_kg)})",
            )
        for i, m in enumerate(self.masses_kg):
            check_positive(f"masses_kg[{i}]", m)
        for i, k in enumerate(self.stiffnesses_n_per_m):
            check_positive(f"stiffnesses_n_per_m[{i}]", k)
        check_positive("gap_m", self.gap_m)
        check_non_negative("damping_ns_per_m", self.damping_ns_per_m)


INTEGRATORS: Final = ("RK4", "Euler", "implicit", "implicitfast")
DEFAULT_DIVERGENCE_LIMIT: Final = 1.0e3  # m or rad: far beyond any manoeuvre in the paper


@dataclass(frozen=True)
class SimulationParams:
    """Physics and loop settings.

    Attributes:
        timestep_s: physics step.
        integrator: MuJoCo integrator name. Undamped lattices need RK4 (Euler loses or
            gains energy at this step size).
        control_period_steps: physics steps per control period (the controller's rate).
        divergence_limit: a bus coordinate beyond this (m or rad), or a non-finite sensor,
            stops the run and reports it as diverged.
    """

    timestep_s: float = 1e-3
    integrator: str = "RK4"
    control_period_steps: int = 1
    divergence_limit: float = DEFAULT_DIVERGENCE_LIMIT

    def __post_init__(self) -> None:
        check_positive("timestep_s", self.timestep_s)
        if self.timestep_s > 0.1:
            raise ParameterError("timestep_s", self.timestep_s, "must be at most 0.1 s")
        if self.integrator not in INTEGRATORS:
            raise ParameterError("integrator", self.integrator, f"must be one of {', '.join(INTEGRATORS)}")
        check_count("control_period_steps", self.control_period_steps, 1, 10_000)
        check_positive("divergence_limit", self.divergence_limit)

    @property
    def control_period_s(self) -> float:
        return self.timestep_s * self.control_period_steps
