"""Independent closed forms of the appendage models (no MuJoCo), shared by the planar and the
six-DOF tests: a rigid plate on a sprung hinge, clamped and on a free hub."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["clamped_plate_hz", "hub_and_plate_hz"]


def clamped_plate_hz(mass_kg: float, length_m: float, stiffness_nm_per_rad: float) -> float:
    """A thin uniform plate swinging about its edge: sqrt(k / I_hinge), I_hinge = m L^2 / 3."""
    return math.sqrt(stiffness_nm_per_rad / (mass_kg * length_m**2 / 3)) / (2 * math.pi)


def hub_and_plate_hz(
    bus_mass_kg: float, bus_inertia_kgm2: float, mass_kg: float, length_m: float, stiffness: float, arm_m: float
) -> float:
    """The flexible mode of a free hub (mass, inertia about the hinge's direction) with one
    plate hinged at arm_m from its centre, in the plane normal to the hinge.

    Coordinates (u, theta, phi): the hub's translation normal to the plate, its rotation and
    the hinge angle; the plate's centre moves by u + (r + L/2) theta + (L/2) phi and turns by
    theta + phi. Only phi is sprung: w^2 = k / (the Schur complement of the rigid block of the
    mass matrix on phi)."""
    m, i_c, a, h = mass_kg, mass_kg * length_m**2 / 12, arm_m + length_m / 2, length_m / 2
    mass = np.array(
        [
            [bus_mass_kg + m, m * a, m * h],
            [m * a, bus_inertia_kgm2 + m * a * a + i_c, m * a * h + i_c],
            [m * h, m * a * h + i_c, m * h * h + i_c],
        ]
    )
    schur = mass[2, 2] - mass[2, :2] @ np.linalg.solve(mass[:2, :2], mass[:2, 2])
    return math.sqrt(stiffness / schur) / (2 * math.pi)
