"""The package's exceptions. Every problem is one line a user can act on.

    WbcError                      anything this package raises on purpose
    +-- ScenarioError             a scenario or sweep file, or parameters, cannot be used
    |   +-- ScenarioFileError     the file is missing, unreadable, empty or not TOML
    |   +-- ParameterError        one or more fields are invalid (field, value, allowed)
    +-- SimulationDiverged        a run left its physical range (time, quantity)
    +-- UsageError                the library was called in a way it cannot serve (a
    |                             controller asked for waves before its first call, an
    |                             analysis of a controller that has no linear form, ...)
    |   +-- NotSupported          a plant kind (or a controller spec) does not offer a hook
    |                             (``plants/base.PlantKind``): which, and why, in one line
    +-- DependencyError           (wbc_mujoco.dependencies) an installed package is outside
                                  the supported range

A ``ParameterError`` may carry several problems (``problems``); its message has one line
per problem, ``FIELD = VALUE: what is allowed``, prefixed by the file when it came from one.
"""

from __future__ import annotations

import reprlib
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TypeVar

__all__ = [
    "NotSupported",
    "ParameterError",
    "Problems",
    "ScenarioError",
    "ScenarioFileError",
    "SimulationDiverged",
    "UsageError",
    "WbcError",
    "show_value",
]

T = TypeVar("T")

_SHOW = reprlib.Repr()  # Python 3.11 takes no keyword arguments here
_SHOW.maxstring, _SHOW.maxother, _SHOW.maxlist, _SHOW.maxdict, _SHOW.maxlevel = 60, 60, 8, 4, 2


def show_value(value: object) -> str:
    """A value as a message shows it: its repr, shortened to fit one line."""
    return _SHOW.repr(value).replace("\n", " ")


class WbcError(Exception):
    """Base class of every error this package raises on purpose."""


class ScenarioError(WbcError):
    """A scenario or sweep file, or a set of parameters, cannot be used.

    Attributes:
        source: the file it came from, if any.
    """

    def __init__(self, message: str, source: str | Path | None = None) -> None:
        self.source = None if source is None else Path(source)
        super().__init__(message)

    def lines(self) -> list[str]:
        """One line per problem, as the CLI prints them."""
        return str(self).splitlines()


class ScenarioFileError(ScenarioError):
    """The file cannot be read as TOML at all (missing, unreadable, empty, bad syntax)."""


class ParameterError(ScenarioError, ValueError):
    """A field is out of its allowed range; possibly several fields (``problems``).

    Attributes:
        field: dotted path of the (first) offending field, e.g. ``spacecraft.bus.mass_kg``.
        value: the value that was given.
        allowed: what would have been accepted, in words.
        problems: every problem found, this one first; each has field, value and allowed.
    """

    def __init__(
        self,
        field: str,
        value: object,
        allowed: str,
        *,
        also: Iterable[ParameterError] = (),
        source: str | Path | None = None,
    ) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        # each problem after the first is kept as a single-problem error of its own
        self.problems: tuple[ParameterError, ...] = (self, *(ParameterError(p.field, p.value, p.allowed) for p in also))
        prefix = f"{source}: " if source is not None else ""
        message = "\n".join(prefix + p.line() for p in self.problems)
        super().__init__(message, source)

    def singles(self) -> list[ParameterError]:
        """Each problem as an error of its own, with no further problems attached."""
        return [ParameterError(p.field, p.value, p.allowed) for p in self.problems]

    def line(self) -> str:
        """This problem alone, on one line."""
        return f"{self.field} = {show_value(self.value)}: {self.allowed}"

    @staticmethod
    def several(problems: Iterable[ParameterError], source: str | Path | None = None) -> ParameterError:
        """One error carrying every problem given (at least one)."""
        flat = [p for e in problems for p in e.singles()]
        first, rest = flat[0], flat[1:]
        return ParameterError(first.field, first.value, first.allowed, also=rest, source=source)

    def within(self, prefix: str) -> ParameterError:
        """The same problems with their fields placed under ``prefix``."""
        if not prefix:
            return self
        moved = [
            ParameterError(f"{prefix}.{p.field}" if p.field else prefix, p.value, p.allowed) for p in self.problems
        ]
        return ParameterError.several(moved, self.source)

    def from_file(self, source: str | Path) -> ParameterError:
        """The same problems, each line naming the file."""
        return ParameterError.several([self], source)


class Problems:
    """Collects ParameterErrors so that one pass reports every bad field, not only the first."""

    def __init__(self) -> None:
        self.found: list[ParameterError] = []

    def add(self, err: ParameterError, prefix: str = "") -> None:
        self.found.extend(err.within(prefix).singles())

    def check(self, validate: Callable[..., object], *args: Any) -> bool:
        """validate(*args); False after recording its ParameterError."""
        try:
            validate(*args)
        except ParameterError as err:
            self.add(err)
            return False
        return True

    def attempt(self, make: Callable[..., T], *args: Any, prefix: str = "", **kwargs: Any) -> T | None:
        """make(*args, **kwargs), or None after recording its ParameterError."""
        try:
            return make(*args, **kwargs)
        except ParameterError as err:
            self.add(err, prefix)
            return None

    def raise_if_any(self) -> None:
        if self.found:
            raise ParameterError.several(self.found)

    def __bool__(self) -> bool:
        return bool(self.found)


class SimulationDiverged(WbcError):
    """The closed loop left its physical range.

    Attributes:
        time_s: simulated time at which it was detected.
        quantity: what failed, e.g. ``bus x``, ``energy``, ``sensordata``, ``mujoco``.
        reason: the whole finding in words.
        trajectory: the run up to the divergence (for inspection), if available.
    """

    def __init__(self, time_s: float, reason: str, quantity: str = "", trajectory: object | None = None) -> None:
        self.time_s = time_s
        self.reason = reason
        self.quantity = quantity
        self.trajectory = trajectory
        super().__init__(f"simulation diverged at t = {time_s:.4f} s: {reason}")


class UsageError(WbcError):
    """The library was called in a way it cannot serve; the message says what to do instead."""


class NotSupported(UsageError):
    """A plant kind or a controller spec does not offer what was asked of it.

    Attributes:
        owner: who was asked (``spacecraft6``, ``controller.type = "pid_wbc"``).
        what: the hook, in words (``a live view``, ``a rigid-body model``).
        reason: why not, or what to do instead.
    """

    def __init__(self, owner: str, what: str, reason: str) -> None:
        self.owner, self.what, self.reason = owner, what, reason
        super().__init__(f"{owner} has no {what}: {reason}")
