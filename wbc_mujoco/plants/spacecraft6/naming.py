"""Names of every MJCF element of the 6-DOF spacecraft, in one place.

The lattice of each panel is the paper's (Fig. 8) twice, one copy per layer:

* a node is ``{side}_n{column}_{row}``: column 1..n outwards from the bus, row ``top``
  (y = +l/2) or ``bottom``; it is one rigid dumbbell body with a site per layer,
  ``{node}_{layer}``, layer ``upper`` (z = +h/2) or ``lower`` (z = -h/2);
* column 0 is the bus: its sites are ``bus_attach_{side}_{row}_{layer}``;
* in-layer springs are ``{side}_{layer}_k{x|d|y}_...`` (the paper's names, per layer),
  shear webs ``{side}_wx_{i}_{j}_{row}_{from layer}`` (along a row, from the layer named
  at column i to the other at column j) and ``{side}_wy_{j}_{from layer}`` (across column
  j, from the top row in the layer named to the bottom row in the other). Springs with
  ``i == 0`` are the root springs that load the bus: the load cells.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final, Literal

from wbc_mujoco.plants import names
from wbc_mujoco.plants.names import SENSOR_SYSTEM_COM, loadcell_length, loadcell_rate, loadcell_vector, sensor_applied

__all__ = [
    "ACTUATORS",
    "AXES",
    "BUS_BODY",
    "BUS_CENTRE_SITE",
    "BUS_JOINT",
    "DIAGONALS",
    "LAYERS",
    "ROWS",
    "SENSOR_BUS_POS",
    "SENSOR_BUS_QUAT",
    "SENSOR_GROUPS",
    "SENSOR_SYSTEM_COM",
    "SIDES",
    "WORLD_SITE",
    "Diagonal",
    "Layer",
    "Row",
    "Side",
    "attach_site",
    "loadcell_length",
    "loadcell_rate",
    "loadcell_vector",
    "node_body",
    "node_joint",
    "node_site",
    "other_layer",
    "sensor_group",
    "wheel_joint",
    "wheel_motor",
    "wheel_rotor",
    "wheel_speed_sensor",
    "wheel_torque_sensor",
    "sensor_applied",
    "spring_diagonal",
    "spring_horizontal",
    "spring_vertical",
    "web_across",
    "web_along",
]

Side = Literal["left", "right"]
Row = Literal["top", "bottom"]
Layer = Literal["upper", "lower"]
Diagonal = Literal["up", "down"]

SIDES: Final[tuple[Side, ...]] = ("left", "right")
ROWS: Final[tuple[Row, ...]] = ("top", "bottom")
LAYERS: Final[tuple[Layer, ...]] = ("upper", "lower")
DIAGONALS: Final[tuple[Diagonal, ...]] = ("up", "down")
AXES: Final = ("x", "y", "z")

BUS_BODY: Final = "bus"
BUS_JOINT: Final = "bus_free"
BUS_CENTRE_SITE: Final = "bus_centre"
WORLD_SITE: Final = "world_frame"  # refsite of the actuators: their gear is in world axes

# force along world x, y, z; torque about world x, y, z (all at the bus centre)
ACTUATORS: Final[tuple[str, ...]] = tuple(f"force_{a}" for a in AXES) + tuple(f"torque_{a}" for a in AXES)

SENSOR_BUS_POS: Final = "bus_pos"
SENSOR_BUS_QUAT: Final = "bus_quat"  # the attitude as a star tracker gives it (wxyz; renormalised)


# --- reaction wheels (rotors on hinges inside the bus) --------------------------------------
def wheel_rotor(index: int) -> str:
    return f"wheel_{index}_rotor"


def wheel_joint(index: int) -> str:
    return f"wheel_{index}_spin"


def wheel_motor(index: int) -> str:
    return f"wheel_{index}_motor"


def wheel_speed_sensor(index: int) -> str:
    """jointvel of a rotor: its speed relative to the bus (the tachometer) [rad/s]."""
    return f"wheel_{index}_speed"


def wheel_torque_sensor(index: int) -> str:
    """actuatorfrc of a wheel motor: the torque on its rotor [N m] (minus that on the bus)."""
    return f"wheel_{index}_torque"


# groups of sensors a [sensors.NAME] table may name at once
SENSOR_GROUPS: Final = (
    "bus_pos",
    "bus_quat",
    "applied",
    "system_com",
    "loadcell_length",
    "loadcell_rate",
    "loadcell_vector",
)


def sensor_group(group: str, root_springs: Sequence[str]) -> tuple[str, ...]:
    """The sensor names of a group (``SENSOR_GROUPS``), given the model's root springs."""
    return names.sensor_group(group, ACTUATORS, root_springs)


def other_layer(layer: Layer) -> Layer:
    return "lower" if layer == "upper" else "upper"


def attach_site(side: Side, row: Row, layer: Layer) -> str:
    """Site on the bus where the root springs of one side, row and layer attach."""
    return f"bus_attach_{side}_{row}_{layer}"


def node_body(side: Side, column: int, row: Row) -> str:
    """The dumbbell body of a lattice node (column >= 1)."""
    return f"{side}_n{column}_{row}"


def node_joint(side: Side, column: int, row: Row) -> str:
    return f"{node_body(side, column, row)}_free"


def node_site(side: Side, column: int, row: Row, layer: Layer) -> str:
    """Site of a node in one layer; column 0 is the bus attachment."""
    return attach_site(side, row, layer) if column == 0 else f"{node_body(side, column, row)}_{layer}"


def spring_horizontal(side: Side, layer: Layer, column: int, row: Row) -> str:
    """kx spring from column-1 to column along one row of one layer."""
    return f"{side}_{layer}_kx_{column - 1}_{column}_{row}"


def spring_vertical(side: Side, layer: Layer, column: int) -> str:
    """ky spring between the two rows of one column in one layer (vertical in the paper's plane)."""
    return f"{side}_{layer}_ky_{column}"


def spring_diagonal(side: Side, layer: Layer, column: int, diagonal: Diagonal) -> str:
    """kd spring across a square of one layer: ``up`` from the bottom row of column-1 to the
    top row of column, ``down`` from the top of column-1 to the bottom of column."""
    return f"{side}_{layer}_kd_{column - 1}_{column}_{diagonal}"


def web_along(side: Side, column: int, row: Row, from_layer: Layer) -> str:
    """Shear web along a row: from_layer at column-1 to the other layer at column."""
    return f"{side}_wx_{column - 1}_{column}_{row}_{from_layer}"


def web_across(side: Side, column: int, from_layer: Layer) -> str:
    """Shear web across a column: top row in from_layer to the bottom row in the other."""
    return f"{side}_wy_{column}_{from_layer}"
