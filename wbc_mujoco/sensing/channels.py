"""The observation and the command as named, sized channels with units, for whoever drives
the session from outside: the dm_env and Gymnasium environments (``envs/``) and the
external-controller socket (``remote/``).

The channels are the ``Observation``'s fields, in the order given here, each with one
label and one unit per element; the flat vector a socket client receives is their
concatenation. This module imports no MuJoCo.

For a kind with axes (x, y, theta) the channels are ``position`` (m, m, rad), ``applied``
(N, N, N m), ``interface`` (N, N, N m), ``interface_moment_bus`` (N m) and ``system_com``
(m, m); for a chain (x,): ``position`` (m), ``applied`` (N), ``interface`` (N) and
``system_com`` (m). The command has one element per axis: a force or torque (N, N m), or
a position (m, rad) for a kinematic actuator.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.errors import UsageError
from wbc_mujoco.sensing.observation import Observation

__all__ = [
    "OBSERVATION_FIELDS",
    "Channel",
    "ChannelLayout",
    "command_channel",
    "observation_layout",
    "reference_channel",
]

OBSERVATION_FIELDS: Final = ("position", "applied", "interface", "interface_moment_bus", "system_com")
_ANGLES: Final = ("theta",)  # axes that are angles: rad, and N m for their loads


@dataclass(frozen=True)
class Channel:
    """One named block of numbers.

    Attributes:
        name: the Observation field (or ``command``, ``reference``).
        labels: one label per element (``x``, ``y``, ``theta``, ``M0_bus``, ...).
        units: one SI unit per element (``m``, ``rad``, ``N``, ``N m``).
        description: one line, for the hello message and the specs.
    """

    name: str
    labels: tuple[str, ...]
    units: tuple[str, ...]
    description: str

    @property
    def size(self) -> int:
        return len(self.labels)

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "size": self.size,
            "labels": list(self.labels),
            "units": list(self.units),
            "description": self.description,
        }


def _position_units(axes: Sequence[str]) -> tuple[str, ...]:
    return tuple("rad" if a in _ANGLES else "m" for a in axes)


def _load_units(axes: Sequence[str]) -> tuple[str, ...]:
    return tuple("N m" if a in _ANGLES else "N" for a in axes)


def command_channel(axes: Sequence[str], kinematic: bool = False) -> Channel:
    """The command: a force/torque per axis, or a position for a kinematic actuator."""
    if kinematic:
        return Channel(
            "command", tuple(axes), _position_units(axes), "actuator position per axis, held over the period"
        )
    return Channel("command", tuple(axes), _load_units(axes), "actuator force/torque per axis, held over the period")


def reference_channel(axes: Sequence[str]) -> Channel:
    return Channel(
        "reference", tuple(axes), _position_units(axes), "the reference r(t) per axis (guidance, not sensed)"
    )


@dataclass(frozen=True)
class ChannelLayout:
    """The observation channels of a kind, and how an Observation flattens into them."""

    channels: tuple[Channel, ...]

    @property
    def size(self) -> int:
        return sum(c.size for c in self.channels)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.channels)

    def offsets(self) -> dict[str, tuple[int, int]]:
        """name -> (start, stop) in the flat vector."""
        out, start = {}, 0
        for c in self.channels:
            out[c.name] = (start, start + c.size)
            start += c.size
        return out

    def arrays(self, obs: Observation, i: int | slice = slice(None)) -> dict[str, np.ndarray]:
        """name -> the observation's values for simulation(s) i, (size,) or (B, size), float64."""
        out = {}
        for c in self.channels:
            value = getattr(obs, c.name)
            if value is None:
                raise UsageError(f"the observation has no {c.name}, which this layout needs")
            value = np.array(value, dtype=float)  # a copy: callers keep what they are given
            out[c.name] = value.reshape(value.shape[0], -1)[i]
        return out

    def flatten(self, obs: Observation, i: int = 0) -> np.ndarray:
        """(size,) simulation i's observation as one vector, channels in order."""
        return np.concatenate(list(self.arrays(obs, i).values()))

    def unflatten(self, vector: np.ndarray) -> Observation:
        """The Observation of a flat (size,) vector, batch of one, or of (B, size) vectors."""
        rows = np.atleast_2d(np.asarray(vector, dtype=float))
        parts = {name: rows[:, a:b] for name, (a, b) in self.offsets().items()}
        moment = parts.get("interface_moment_bus")
        return Observation(
            position=parts["position"],
            applied=parts["applied"],
            interface=parts["interface"],
            interface_moment_bus=None if moment is None else (moment[:, 0] if moment.shape[1] == 1 else moment),
            system_com=parts["system_com"],
        )


def observation_layout(axes: Sequence[str], sample: Observation) -> ChannelLayout:
    """The channels of a kind with these axes, given one of its observations (for the sizes)."""
    axes = tuple(axes)
    n_com = np.shape(sample.system_com)[-1]
    com_labels = ("x", "y", "z")[:n_com]
    channels = [
        Channel("position", axes, _position_units(axes), "bus coordinates"),
        Channel("applied", axes, _load_units(axes), "force/torque the actuators applied over the last period"),
        Channel("interface", axes, _load_units(axes), "load the bus applies to the flexible system, f0 (M0 about COM)"),
    ]
    if sample.interface_moment_bus is not None:  # (B,) on a planar bus, (B, 3) on a six-DOF one
        n_moment = 1 if np.ndim(sample.interface_moment_bus) < 2 else np.shape(sample.interface_moment_bus)[-1]
        labels = ("M0_bus",) if n_moment == 1 else tuple(f"M0{a}_bus" for a in ("x", "y", "z")[:n_moment])
        channels.append(Channel("interface_moment_bus", labels, ("N m",) * n_moment, "M0 about the bus centre"))
    channels.append(Channel("system_com", com_labels, ("m",) * n_com, "system mass centre"))
    return ChannelLayout(tuple(channels))
