"""The package's exceptions. Every message is one line a user can act on."""

from __future__ import annotations


class WbcError(Exception):
    """Base class of every error this package raises on purpose."""


class ParameterError(WbcError, ValueError):
    """A parameter is out of its allowed range.

    Attributes:
        field: dotted name of the offending field, e.g. ``bus.mass_kg``.
        value: the value that was given.
        allowed: what would have been accepted, in words.
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r}: {allowed}")

    def within(self, prefix: str) -> ParameterError:
        """The same error with its field placed under ``prefix``."""
        return ParameterError(f"{prefix}.{self.field}" if prefix else self.field, self.value, self.allowed)


class ScenarioError(WbcError):
    """A scenario file cannot be read or describes something invalid."""


class SimulationDiverged(WbcError):
    """The closed loop left any physical range; ``time_s`` is when it was detected."""

    def __init__(self, time_s: float, reason: str) -> None:
        self.time_s = time_s
        self.reason = reason
        super().__init__(f"simulation diverged at t = {time_s:.4f} s: {reason}")
