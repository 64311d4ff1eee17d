"""The uniform fixed-free chain: n equal masses m on equal springs k, clamped at one end.

Its first mode is exactly w1 = 2 sqrt(k / m) sin(pi / (2 (2 n + 1))) (the tridiagonal
stiffness matrix's lowest eigenvalue). The derived gains' bandwidth cap reads a lattice
panel this way (its softest spring), and a beam, hinged panels or modal data get their
lumped design values by the inverse (``plants/appendages/structures.lumped_design``).
"""

from __future__ import annotations

import math

__all__ = ["first_mode_rad_s", "stiffness_for"]


def first_mode_rad_s(k: float, m: float, n: int) -> float:
    """w1 of n masses m on springs k (rad/s); the operations in the order the derived gains
    always took them (their values stay bitwise)."""
    return 2.0 * math.sqrt(k / m) * math.sin(math.pi / (2 * (2 * n + 1)))


def stiffness_for(first_rad_s: float, m: float, n: int) -> float:
    """The k that gives n masses m the first mode first_rad_s: m (w1 / (2 sin(pi / (4 n + 2))))^2."""
    return m * (first_rad_s / (2.0 * math.sin(math.pi / (4 * n + 2)))) ** 2
