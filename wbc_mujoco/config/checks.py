"""Field checks shared by every parameter dataclass: each raises a one-line ParameterError
naming the field, the value and what is allowed. Parameter classes call them through
``Problems`` so that every bad field of a table is reported at once.

Also the geometric limits every plant kind shares: the drawn radius of a point mass (the
spacing rule follows from it), the largest structure, the most lattice segments.
"""

from __future__ import annotations

import math
import re
from typing import Final

from wbc_mujoco.errors import ParameterError

__all__ = [
    "MAX_EXTENT_M",
    "MAX_SEGMENTS",
    "MIN_NODE_SPACING_M",
    "POINT_MASS_RADIUS_M",
    "BUS_HALF_WIDTH_M",
    "check_at_most",
    "check_bool",
    "check_choice",
    "check_count",
    "check_extent",
    "check_finite",
    "check_list",
    "check_name",
    "check_non_negative",
    "check_positive",
    "check_spacing",
    "is_finite_number",
]

MAX_SEGMENTS: Final = 100
# Point masses are drawn as spheres of this radius (in the model files and the recording);
# nodes closer than two radii would overlap, and a spring between nodes at (nearly) one
# point has no direction.
BUS_HALF_WIDTH_M: Final = 0.04  # half the drawn bus box beyond its attachment bar (a bus with no size_m)
POINT_MASS_RADIUS_M: Final = 0.02
MIN_NODE_SPACING_M: Final = 2 * POINT_MASS_RADIUS_M
MAX_EXTENT_M: Final = 1.0e4
_NAME_PATTERN: Final = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def is_finite_number(value: object) -> bool:
    """A real number (not a bool) that converts to a finite float (huge integers do not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def check_positive(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number > 0."""
    if not is_finite_number(value) or value <= 0:
        raise ParameterError(name, value, "must be a finite number > 0")


def check_non_negative(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number >= 0."""
    if not is_finite_number(value) or value < 0:
        raise ParameterError(name, value, "must be a finite number >= 0")


def check_finite(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number."""
    if not is_finite_number(value):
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
    count = f"{low}" if low == high else f"{low} to {high}"
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
        raise ParameterError(name, value, f"must be a list of {count} numbers ({what})")
    if not low <= len(value) <= high:
        raise ParameterError(name, list(value), f"must list {count} {what}")
    return tuple(value)


def check_name(name: str, value: str) -> None:
    """Raise ParameterError unless value can name a model file."""
    if not isinstance(value, str) or not _NAME_PATTERN.match(value):
        raise ParameterError(name, value, "must be a non-empty name of letters, digits, '_', '-' or '.'")
