"""Field checks shared by every parameter dataclass: each raises a one-line ParameterError
naming the field, the value and what is allowed. Parameter classes call them through
``Problems`` so that every bad field of a table is reported at once.

**The one rule for a number** (a file's field, a command-line flag, a protocol value, an
argument of the Python API): it is accepted if it is

1. a real number (not a bool, not a string), finite as a float (NaN, inf and integers too
   large for a float are not);
2. within its field's range, ``check_number(name, value, low, high)``;
3. representable by what consumes it: a duration that becomes physics steps is at most
   its step count's bound times the step, a timeout at most ``MAX_WAIT_S`` (a socket's
   deadline is a C ``time_t``), a seed at most ``MAX_SEED`` (numpy's seeds are 64-bit),
   a count at most what an array may hold. The consumer's bound is the field's ``high``.

A value that breaks any of the three gets the same line, ``FIELD = VALUE: must be a finite
number from LOW to HIGH`` (or ``> LOW``, ``>= LOW``, ``at most HIGH``): NaN, inf, 1e300 and
-1 alike. ``docs/input_validation.md`` states it for users, with the exit codes.

Also the geometric limits every plant kind shares: the drawn radius of a point mass (the
spacing rule follows from it), the largest structure, the most lattice segments.
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Final

import numpy as np

from wbc_mujoco.errors import ParameterError

__all__ = [
    "MAX_EXTENT_M",
    "MAX_SEED",
    "MAX_SEGMENTS",
    "MAX_WAIT_S",
    "MIN_NODE_SPACING_M",
    "POINT_MASS_RADIUS_M",
    "BUS_HALF_WIDTH_M",
    "check_array",
    "check_at_most",
    "check_bool",
    "check_choice",
    "check_count",
    "check_extent",
    "check_finite",
    "check_list",
    "check_name",
    "check_non_negative",
    "check_number",
    "check_positive",
    "check_spacing",
    "is_finite_number",
    "number_rule",
]

MAX_SEGMENTS: Final = 100
# Point masses are drawn as spheres of this radius (in the model files and the recording);
# nodes closer than two radii would overlap, and a spring between nodes at (nearly) one
# point has no direction.
BUS_HALF_WIDTH_M: Final = 0.04  # half the drawn bus box beyond its attachment bar (a bus with no size_m)
POINT_MASS_RADIUS_M: Final = 0.02
MIN_NODE_SPACING_M: Final = 2 * POINT_MASS_RADIUS_M
MAX_EXTENT_M: Final = 1.0e4
MAX_SEED: Final = 2**63 - 1  # numpy's SeedSequence takes any, but the JSON's and C's ints are 64-bit
MAX_WAIT_S: Final = 86_400.0  # a timeout: one day; socket deadlines are C time_t, which inf overflows
_NAME_PATTERN: Final = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def is_finite_number(value: object) -> bool:
    """A real number (not a bool) that converts to a finite float (huge integers do not)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def number_rule(
    low: float | None = None, high: float | None = None, *, low_open: bool = False, unit: str = "", why: str = ""
) -> str:
    """What a number field allows, in words (the module docstring's rule); ``why``: where
    the bound comes from, shown in parentheses."""
    u = f" {unit}" if unit else ""
    if low is None and high is None:
        text = "must be a finite number"
    elif high is None:
        text = f"must be a finite number {'>' if low_open else '>='} {low:g}{u}"
    elif low is None:
        text = f"must be a finite number at most {high:g}{u}"
    elif low_open:
        text = f"must be a finite number > {low:g}{u} and at most {high:g}{u}"
    else:
        text = f"must be a finite number from {low:g}{u} to {high:g}{u}"
    return f"{text} ({why})" if why else text


def check_number(
    name: str,
    value: object,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    unit: str = "",
    why: str = "",
) -> float:
    """value as a float if it is a finite number within [low, high] (``low_open``: > low);
    else a ParameterError with ``number_rule``'s line (the module docstring's rule)."""
    ok = is_finite_number(value)
    if ok:
        x = float(value)  # type: ignore[arg-type]
        ok = (low is None or (x > low if low_open else x >= low)) and (high is None or x <= high)
    if not ok:
        raise ParameterError(name, value, number_rule(low, high, low_open=low_open, unit=unit, why=why))
    return x


def check_positive(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number > 0."""
    check_number(name, value, 0.0, low_open=True)


def check_non_negative(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number >= 0."""
    check_number(name, value, 0.0)


def check_finite(name: str, value: float) -> None:
    """Raise ParameterError unless value is a finite number."""
    check_number(name, value)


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


def check_array(name: str, value: object, nsim: int, size: int | None, *, finite: bool = True) -> np.ndarray:
    """(nsim, size) float64 from ``value`` of shape (nsim, size), or (size,) when nsim is 1,
    every entry a number (and finite, unless ``finite`` is False: a session lets a
    diverging controller's NaN through to its health check; ``size`` None: any width);
    else a ParameterError (the Python API's actions and commands: ``None``, a string, a
    wrong shape, NaN, inf)."""
    if type(value) is np.ndarray and value.dtype == np.float64 and value.ndim == 2 and value.shape[0] == nsim:
        array = value  # the loop's own commands: the fast path
    else:
        width = "n" if size is None else str(size)
        shapes = f"({width},) or (1, {width})" if nsim == 1 else f"({nsim}, {width})"
        allowed = f"must be an array of shape {shapes} of {'finite ' if finite else ''}numbers"
        if isinstance(value, (str, bytes)) or value is None:
            raise ParameterError(name, value, allowed)
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise ParameterError(name, value, allowed) from None
        if nsim == 1 and array.ndim == 1:
            array = array[None, :]
        if array.ndim != 2 or array.shape[0] != nsim:
            raise ParameterError(name, value, f"{allowed}, not of shape {np.shape(value)}")
    if size is not None and array.shape[1] != size:
        raise ParameterError(name, value, f"must hold {size} values per simulation, not {array.shape[1]}")
    if finite and not np.isfinite(array).all():
        raise ParameterError(name, value, "must be an array of finite numbers (no NaN or inf)")
    return array
