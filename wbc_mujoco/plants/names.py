"""Element names every plant kind shares (each kind's own names are in its ``naming.py``)."""

from __future__ import annotations

from typing import Final

__all__ = ["SENSOR_SYSTEM_COM", "loadcell_length", "loadcell_rate", "loadcell_vector", "sensor_applied"]

SENSOR_SYSTEM_COM: Final = "system_com"  # subtreecom of the world: the system mass centre (an oracle)


def sensor_applied(actuator: str) -> str:
    """Sensor of the force/torque an actuator actually applies."""
    return f"applied_{actuator}"


def loadcell_length(spring: str) -> str:
    """Length sensor of a root spring (magnitude of the load)."""
    return f"{spring}_length"


def loadcell_vector(spring: str) -> str:
    """Far end of a root spring in its attachment frame (the load's line of action)."""
    return f"{spring}_vector"


def loadcell_rate(spring: str) -> str:
    """Length-rate sensor of a spring (the damping part of its load)."""
    return f"{spring}_rate"
