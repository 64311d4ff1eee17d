"""The lattice of a planar panel (Fig. 8) as data: node positions, springs, point-mass
names and tips. The builder, the sensor reader, the recording and the independent checks
all read the structure from here.

A panel is a two-row lattice: columns at x = +-(attach_offset + j l), j = 1..n, rows at
y = +-l/2. Springs join neighbouring columns in both rows (kx), the two masses of every
column (ky) and both diagonals of every square (kd); column 0 is the bus bar, so the
springs that start there are the root springs that load the bus (the load cells).
"""

from __future__ import annotations

from dataclasses import dataclass

from wbc_mujoco.plants.appendages.structures import point_bodies, rest_masses, tip_bodies
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.naming import Row, Side
from wbc_mujoco.plants.planar.params import AppendageParams, SpacecraftParams

__all__ = [
    "SpringSpec",
    "appendage_springs",
    "design_mass_centre",
    "mass_names",
    "mass_properties",
    "node_position",
    "rigid_mass_properties",
    "spacecraft_springs",
    "tip_indices",
]


@dataclass(frozen=True)
class SpringSpec:
    """One spring of the lattice, as the builder and the independent checks see it.

    Attributes:
        name: tendon name.
        kind: ``kx``, ``ky`` or ``kd``.
        node_a: (side, column, row) of the first end; column 0 is the bus attachment.
        node_b: (side, column, row) of the second end.
        stiffness_n_per_m: spring constant.
        damping_ns_per_m: viscous damping along the spring.
    """

    name: str
    kind: str
    node_a: tuple[Side, int, Row]
    node_b: tuple[Side, int, Row]
    stiffness_n_per_m: float
    damping_ns_per_m: float

    @property
    def is_root(self) -> bool:
        return self.node_a[1] == 0


def _side_sign(side: Side) -> float:
    return -1.0 if side == "left" else 1.0


def node_position(params: SpacecraftParams, side: Side, column: int, row: Row) -> tuple[float, float]:
    """Rest position (x, y) in metres of a lattice node; column 0 is the bus attachment."""
    sign = _side_sign(side)
    row_sign = 1.0 if row == "top" else -1.0
    if column == 0:
        return sign * params.bus.attach_offset_x_m + 0.0, row_sign * params.bus.bar_height_m / 2.0
    app = params.appendage(side)
    assert app is not None
    return sign * (params.bus.attach_offset_x_m + column * app.gap_m), row_sign * app.gap_m / 2.0


def appendage_springs(app: AppendageParams) -> list[SpringSpec]:
    """Springs of one panel, root springs first: 5 per segment (Fig. 8)."""
    s, b = app.side, app.damping_ns_per_m
    springs = []
    for j in range(1, app.segments + 1):
        for row in nm.ROWS:
            springs.append(
                SpringSpec(nm.spring_horizontal(s, j, row), "kx", (s, j - 1, row), (s, j, row), app.kx_n_per_m, b)
            )
        springs.append(
            SpringSpec(nm.spring_diagonal(s, j, "up"), "kd", (s, j - 1, "bottom"), (s, j, "top"), app.kd_n_per_m, b)
        )
        springs.append(
            SpringSpec(nm.spring_diagonal(s, j, "down"), "kd", (s, j - 1, "top"), (s, j, "bottom"), app.kd_n_per_m, b)
        )
        springs.append(SpringSpec(nm.spring_vertical(s, j), "ky", (s, j, "top"), (s, j, "bottom"), app.ky_n_per_m, b))
    return springs


def spacecraft_springs(params: SpacecraftParams) -> list[SpringSpec]:
    return [spring for app in params.appendages for spring in appendage_springs(app)]


def mass_names(params: SpacecraftParams) -> list[str]:
    """Every point-mass body, side by side, column by column, top row first."""
    lattice = [
        nm.mass_body(a.side, j, row) for a in params.appendages for j in range(1, a.segments + 1) for row in nm.ROWS
    ]
    return lattice + [name for s in params.structures for name in point_bodies(s)]


def tip_indices(params: SpacecraftParams, masses: list[str]) -> dict[str, list[int]]:
    """Indices into masses of the two masses of each panel's outermost column."""
    tips = {
        f"tip_{a.side}": [masses.index(nm.mass_body(a.side, a.segments, row)) for row in nm.ROWS]
        for a in params.appendages
    }
    tips.update({f"tip_{s.side}": [masses.index(b) for b in tip_bodies(s)] for s in params.structures})
    return dict(sorted(tips.items(), key=lambda kv: kv[0] != "tip_left"))


def mass_properties(params: SpacecraftParams) -> tuple[float, tuple[float, float], float]:
    """(total mass M, mass centre (x, y), inertia J about it) of the undeformed spacecraft.

    The bus is a rigid body of mass m0 and inertia I0 at the origin; each point mass sits at
    its node's rest position (``node_position``). Units: kg, m, kg m^2.
    """
    masses = [(params.bus.mass_kg, 0.0, 0.0)]
    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                x, y = node_position(params, app.side, j, row)
                masses.append((app.mass_kg, x, y))
    own = params.bus.inertia
    for structure in params.structures:  # hinged panels, beams, modal data: their rigid pieces
        for m, x, y, i in rest_masses(structure, params.bus.attach_offset_x_m):
            masses.append((m, x, y))
            own += i
    total = sum(m for m, _, _ in masses)
    cx = sum(m * x for m, x, _ in masses) / total
    cy = sum(m * y for m, _, y in masses) / total
    inertia = own + sum(m * ((x - cx) ** 2 + (y - cy) ** 2) for m, x, y in masses)
    return total, (cx, cy), inertia


def design_mass_centre(params: SpacecraftParams) -> tuple[float, float]:
    """(x, y) [m] of the undeformed spacecraft's mass centre in the bus frame, from the bus
    centre: the bus (its wheel included, at the centre) and every point mass at rest."""
    return mass_properties(params)[1]


def rigid_mass_properties(params: SpacecraftParams) -> tuple[float, float]:
    """(total mass [kg], inertia about the bus centre [kg m^2]) of the undeformed spacecraft."""
    mass, inertia = params.bus.mass_kg, params.bus.inertia
    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                px, py = node_position(params, app.side, j, row)
                mass += app.mass_kg
                inertia += app.mass_kg * (px * px + py * py)
    for structure in params.structures:
        for m, x, y, i in rest_masses(structure, params.bus.attach_offset_x_m):
            mass += m
            inertia += i + m * (x * x + y * y)
    return mass, inertia
