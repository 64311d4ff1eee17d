"""Names of every MJCF element of the planar spacecraft, in one place.

The builder, the sensor reader, the truth channels and the tests all refer to elements
through these functions, never through raw indices. A name encodes where the element sits in the
lattice of Fig. 8, so a model file is readable on its own:

* masses are ``{side}_m{column}_{row}`` with column 1..n counted outwards from the bus and
  row ``top`` (y = +l/2) or ``bottom`` (y = -l/2);
* springs are ``{side}_k{kind}_{i}_{j}[_{row|diag}]``; column 0 is the bus bar, so the
  springs with ``i == 0`` are the root springs that load the bus (the load cells).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final, Literal

from wbc_mujoco.plants import names
from wbc_mujoco.plants.names import (
    SENSOR_SYSTEM_COM,
    loadcell_length,
    loadcell_rate,
    loadcell_vector,
    sensor_applied,
    thrust_sensor,
    thruster_site,
)

__all__ = [
    "ACTUATORS",
    "ACTUATOR_FX",
    "ACTUATOR_FY",
    "ACTUATOR_MZ",
    "BUS_BODY",
    "BUS_CENTRE_SITE",
    "BUS_JOINTS",
    "BUS_JOINT_THETA",
    "BUS_JOINT_X",
    "BUS_JOINT_Y",
    "DIAGONALS",
    "LINEAR_AXES",
    "ROWS",
    "SENSOR_BUS_POS",
    "SENSOR_BUS_THETA",
    "SENSOR_GROUPS",
    "SENSOR_SYSTEM_COM",
    "SENSOR_WHEEL_MOMENTUM",
    "SENSOR_WHEEL_SPEED",
    "SENSOR_WHEEL_TORQUE",
    "SIDES",
    "WHEEL_JOINT",
    "WHEEL_MOTOR",
    "WHEEL_ROTOR",
    "attach_site",
    "loadcell_length",
    "loadcell_rate",
    "loadcell_vector",
    "mass_body",
    "mass_joint",
    "mass_site",
    "node_site",
    "sensor_applied",
    "spring_diagonal",
    "spring_horizontal",
    "sensor_group",
    "spring_vertical",
    "thrust_sensor",
    "thruster_site",
]

Side = Literal["left", "right"]
Row = Literal["top", "bottom"]
Diagonal = Literal["up", "down"]
Axis = Literal["x", "y"]

SIDES: Final[tuple[Side, ...]] = ("left", "right")
ROWS: Final[tuple[Row, ...]] = ("top", "bottom")
DIAGONALS: Final[tuple[Diagonal, ...]] = ("up", "down")
LINEAR_AXES: Final[tuple[Axis, ...]] = ("x", "y")

# --- bus -------------------------------------------------------------------------------
BUS_BODY: Final = "bus"
BUS_CENTRE_SITE: Final = "bus_centre"
BUS_JOINT_X: Final = "bus_x"
BUS_JOINT_Y: Final = "bus_y"
BUS_JOINT_THETA: Final = "bus_theta"
BUS_JOINTS: Final[tuple[str, str, str]] = (BUS_JOINT_X, BUS_JOINT_Y, BUS_JOINT_THETA)

# --- actuators (force along world x, force along world y, torque about z) --------------
ACTUATOR_FX: Final = "thrust_x"
ACTUATOR_FY: Final = "thrust_y"
ACTUATOR_MZ: Final = "torque_z"
ACTUATORS: Final[tuple[str, str, str]] = (ACTUATOR_FX, ACTUATOR_FY, ACTUATOR_MZ)

# --- sensors ---------------------------------------------------------------------------
SENSOR_BUS_POS: Final = "bus_pos"
SENSOR_BUS_THETA: Final = "bus_theta"

# --- reaction wheel (a rotor body in the bus, on a hinge about z) ------------------------
WHEEL_ROTOR: Final = "wheel_rotor"
WHEEL_JOINT: Final = "wheel_spin"
WHEEL_MOTOR: Final = "wheel_motor"
SENSOR_WHEEL_SPEED: Final = "wheel_speed"  # jointvel: rad/s relative to the bus (the tachometer)
SENSOR_WHEEL_TORQUE: Final = "wheel_torque"  # actuatorfrc: N m on the rotor (minus that on the bus)
SENSOR_WHEEL_MOMENTUM: Final = "wheel_momentum"  # subtreeangmom of the rotor: absolute, N m s


# --- groups of sensors a [sensors.NAME] table may name at once ------------------------------
SENSOR_GROUPS: Final = (
    "bus_pos",
    "bus_theta",
    "applied",
    "system_com",
    "loadcell_length",
    "loadcell_rate",
    "loadcell_vector",
    "wheel_speed",
)


def sensor_group(group: str, root_springs: Sequence[str]) -> tuple[str, ...]:
    """The sensor names of a group (``SENSOR_GROUPS``), given the model's root springs."""
    return names.sensor_group(group, ACTUATORS, root_springs)


def attach_site(side: Side, row: Row) -> str:
    """Site on the bus where the root springs of one side and row attach."""
    return f"bus_attach_{side}_{row}"


# --- appendage lattice -----------------------------------------------------------------
def mass_body(side: Side, column: int, row: Row) -> str:
    return f"{side}_m{column}_{row}"


def mass_joint(side: Side, column: int, row: Row, axis: Axis) -> str:
    return f"{mass_body(side, column, row)}_{axis}"


def mass_site(side: Side, column: int, row: Row) -> str:
    return f"{mass_body(side, column, row)}_site"


def node_site(side: Side, column: int, row: Row) -> str:
    """Site at lattice node (column, row); column 0 is the bus attachment."""
    return attach_site(side, row) if column == 0 else mass_site(side, column, row)


def spring_horizontal(side: Side, column: int, row: Row) -> str:
    """kx spring from column-1 to column along one row (column 1 is a root spring)."""
    return f"{side}_kx_{column - 1}_{column}_{row}"


def spring_vertical(side: Side, column: int) -> str:
    """ky spring between the two masses of one column."""
    return f"{side}_ky_{column}"


def spring_diagonal(side: Side, column: int, diagonal: Diagonal) -> str:
    """kd spring across the square between column-1 and column.

    ``up`` runs from the bottom of column-1 to the top of column, ``down`` from the top
    of column-1 to the bottom of column.
    """
    return f"{side}_kd_{column - 1}_{column}_{diagonal}"
