"""One palette for every picture of a run: the Rerun scene, its plots and the matplotlib figures.

A point keeps its colour everywhere: the bus is blue in the scene (its outline and path),
in every plot and in every figure; the left tip orange, the right tip green (their two
outer masses in the scene too). Force components x, y and the torque about z have their
own three colours, shared by f_c, f_0 and the figures. References are grey. Both kinds'
recordings draw from it (the six-DOF one: its bus blue in every displacement plot, not one
colour per axis; a component x, y, z its own colour, z the palette's ``z``).

The colours are Paul Tol's colour-blind-safe "bright" and "vibrant" sets, chosen to stay
readable on the Rerun viewer's light (#fafafa) and dark (#0d0d0d) backgrounds and on
matplotlib's white.
"""

from __future__ import annotations

from typing import Final

__all__ = [
    "COLOURS",
    "LABELS",
    "REFERENCE_ALPHA",
    "TENSION_COMPRESSED",
    "TENSION_NEUTRAL",
    "TENSION_STRETCHED",
    "hex_colour",
    "rgb",
    "rgba",
]

COLOURS: Final[dict[str, str]] = {
    # points of the spacecraft (scene, displacement and deflection plots, figures)
    "bus": "#4477AA",
    "tip_left": "#EE7733",
    "tip_right": "#228833",
    "reference": "#888888",
    # the scene
    "mass": "#7A8591",
    "target": "#EE3377",
    "force": "#CC3311",
    "scale": "#888888",
    # components: x, y and the rotation about z (forces, torques, waves, interface load)
    "x": "#EE6677",
    "y": "#33A6CC",
    "theta": "#AA3377",
    "z": "#004488",  # a six-DOF vector's third component (dark blue: apart from x's red and y's cyan)
    # a reaction wheel's two series, drawn on twin axes in the figures
    "wheel_speed": "#0077BB",
    "wheel_momentum": "#EE3377",
    # waves (Eqs. 2, 11-14) and energy
    "a": "#DDAA33",
    "b": "#004488",
    "half_reference": "#888888",
    "energy": "#882255",
    "diverged": "#CC3311",
}
LABELS: Final[dict[str, str]] = {
    "bus": "bus",
    "tip_left": "left tip",
    "tip_right": "right tip",
    "reference": "reference",
    "half_reference": "r/2",
}
REFERENCE_ALPHA: Final = 150  # of 255: references are drawn wide and translucent, behind the responses

# Spring tension: grey at zero, red stretched, blue compressed (the scene's diverging map).
TENSION_NEUTRAL: Final = (154, 154, 154)
TENSION_STRETCHED: Final = (204, 51, 17)
TENSION_COMPRESSED: Final = (0, 119, 187)


def hex_colour(name: str) -> str:
    """The colour of a named thing as ``#RRGGBB`` (for matplotlib)."""
    return COLOURS[name]


def rgb(name: str) -> tuple[int, int, int]:
    """The colour of a named thing as an (r, g, b) tuple of 0-255 (for Rerun)."""
    h = COLOURS[name].lstrip("#")
    return int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16)


def rgba(name: str, alpha: int = 255) -> tuple[int, int, int, int]:
    """(r, g, b, alpha) of a named thing, 0-255."""
    return (*rgb(name), alpha)
