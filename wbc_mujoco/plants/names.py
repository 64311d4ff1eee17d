"""Element names every plant kind shares (each kind's own names are in its ``naming.py``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

__all__ = [
    "SENSOR_SYSTEM_COM",
    "loadcell_length",
    "loadcell_rate",
    "loadcell_vector",
    "sensor_applied",
    "sensor_group",
    "thrust_sensor",
    "thruster_site",
]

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


# --- thrusters (site actuators on the bus) -----------------------------------------------
def thruster_site(thruster: str) -> str:
    """Site of a thruster's nozzle on the bus (its force acts there)."""
    return f"{thruster}_site"


def thrust_sensor(thruster: str) -> str:
    """actuatorfrc sensor of a thruster: its thrust in N (the valve's output)."""
    return f"{thruster}_thrust"


def sensor_group(group: str, actuators: Sequence[str], root_springs: Sequence[str]) -> tuple[str, ...]:
    """The sensor names of a ``[sensors.NAME]`` group: ``applied`` (one per actuator), a
    ``loadcell_*`` (one per root spring), else the group is one sensor of that name."""
    if group == "applied":
        return tuple(sensor_applied(a) for a in actuators)
    if group.startswith("loadcell_"):
        name = {"loadcell_length": loadcell_length, "loadcell_rate": loadcell_rate, "loadcell_vector": loadcell_vector}
        return tuple(name[group](s) for s in root_springs)
    return (group,)
