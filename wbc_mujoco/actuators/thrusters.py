"""Body-fixed on/off thrusters of a planar bus: parameters, geometry and propellant.

Each thruster pushes the bus along a fixed unit direction ``u`` (bus frame, in the plane)
from a fixed point ``r`` (bus frame, relative to the bus centre). Thrust ``f >= 0``; the
wrench on the bus in its own frame is ``(f u_x, f u_y, f (r_x u_y - r_y u_x))``, so the
geometry matrix ``A`` (3, n_thr) has one such column per thruster. In world axes the force
turns with the bus angle theta, ``R(theta) [f_x, f_y]``; the moment about the bus centre
is the same in both frames (a planar rotation leaves z alone).

The default set (``corner_thrusters``): eight thrusters, two per corner of the bus box,
each pair firing its plumes outwards along the two edges that meet there, so every force
points inwards. Corners give the largest moment arms the bus offers; the set positively
spans (f_x, f_y, M_z): opposite jets on one face make a pure force, diagonal pairs a pure
couple. This is the layout of planar air-bearing test vehicles. The plane model ignores
plume impingement (the x jets fire along the panels' rows, which a real spacecraft avoids
by canting them out of the plane).

Figures (typical of cold-gas systems, not one datasheet): thrusts from about 5 mN to 10 N,
a minimum on-time of a few ms, nitrogen's specific impulse near 68 s in vacuum (65 s here,
allowing for nozzle losses). The MJCF of a set is built by the plant kind
(``plants/planar/build.py``); nothing here imports MuJoCo.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Final

import numpy as np

from wbc_mujoco.config.checks import check_finite, check_list, check_name, check_non_negative, check_positive
from wbc_mujoco.errors import ParameterError, Problems

__all__ = [
    "DEFAULT_MAX_THRUST_N",
    "G0_M_PER_S2",
    "NITROGEN_ISP_S",
    "PER_JET",
    "ThrusterParams",
    "ThrusterSet",
    "corner_thrusters",
    "missing_directions",
    "propellant_mass_kg",
    "rotation",
]

G0_M_PER_S2: Final = 9.80665  # standard gravity: defines Isp in seconds
NITROGEN_ISP_S: Final = 65.0
DEFAULT_MAX_THRUST_N: Final = 10.0
_UNIT_TOLERANCE: Final = 1e-9
PER_JET: Final = ("max_thrust_n", "response_time_s", "isp_s")  # a jet's own, else its group's


@dataclass(frozen=True)
class ThrusterParams:
    """One on/off thruster fixed to the bus.

    Attributes:
        name: actuator name in the model.
        position_m: (x, y) of the nozzle in the bus frame, from the bus centre [m].
        direction: (x, y) unit vector of the force on the bus, bus frame (opposite the plume).
        max_thrust_n: nominal thrust when open [N].
        response_time_s: first-order time constant of the thrust build-up and tail (valve
            and chamber) [s]; 0 is an ideal valve.
        isp_s: specific impulse [s], for the propellant mass.

    Each of the last three may be None: the jet takes its group's value (the
    ``[actuators.thrusters]`` table, ``inheriting``), or, in a set made without a group,
    the default (``DEFAULT_MAX_THRUST_N``, 0, ``NITROGEN_ISP_S``).
    """

    name: str
    position_m: tuple[float, float]
    direction: tuple[float, float]
    max_thrust_n: float | None = None
    response_time_s: float | None = None
    isp_s: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_name, "name", self.name)
        position = p.attempt(check_list, "position_m", self.position_m, 2, 2, "coordinates (x, y)")
        if position is not None and all(p.check(check_finite, f"position_m[{i}]", v) for i, v in enumerate(position)):
            object.__setattr__(self, "position_m", (float(position[0]), float(position[1])))
        direction = p.attempt(check_list, "direction", self.direction, 2, 2, "components (x, y)")
        if direction is not None and all(p.check(check_finite, f"direction[{i}]", v) for i, v in enumerate(direction)):
            norm = math.hypot(*direction)
            if abs(norm - 1.0) > _UNIT_TOLERANCE:
                p.add(ParameterError("direction", list(direction), f"must be a unit vector (its length is {norm:g})"))
            else:
                object.__setattr__(self, "direction", (direction[0] / norm, direction[1] / norm))
        for name, check in (
            ("max_thrust_n", check_positive),
            ("response_time_s", check_non_negative),
            ("isp_s", check_positive),
        ):
            if getattr(self, name) is not None:
                p.check(check, name, getattr(self, name))
        p.raise_if_any()

    def inheriting(self, max_thrust_n: float, response_time_s: float, isp_s: float) -> ThrusterParams:
        """This jet with every field it leaves to its group (None) set to the group's value."""
        own = (self.max_thrust_n, self.response_time_s, self.isp_s)
        group = (max_thrust_n, response_time_s, isp_s)
        return dataclasses.replace(
            self, **{f: g if o is None else o for f, o, g in zip(PER_JET, own, group, strict=True)}
        )

    @property
    def moment_arm_m(self) -> float:
        """Moment about the bus centre per newton of thrust: r_x u_y - r_y u_x [m]."""
        (x, y), (ux, uy) = self.position_m, self.direction
        return x * uy - y * ux


@dataclass(frozen=True)
class ThrusterSet:
    """The thrusters of one bus, in actuator order.

    Attributes:
        thrusters: one ``ThrusterParams`` per thruster; names must differ, and together
            the thrusters must span (f_x, f_y, M_z).
    """

    thrusters: tuple[ThrusterParams, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.thrusters, (tuple, list)) or not self.thrusters:
            raise ParameterError("thrusters", self.thrusters, "must be a non-empty sequence of ThrusterParams")
        p = Problems()
        for i, t in enumerate(self.thrusters):
            if not isinstance(t, ThrusterParams):
                p.add(ParameterError(f"thrusters[{i}]", t, "must be a ThrusterParams"))
        p.raise_if_any()
        defaults = (DEFAULT_MAX_THRUST_N, 0.0, NITROGEN_ISP_S)  # a set made without a group
        object.__setattr__(self, "thrusters", tuple(t.inheriting(*defaults) for t in self.thrusters))
        names = [t.name for t in self.thrusters]
        if len(set(names)) != len(names):
            p.add(ParameterError("thrusters", names, "thruster names must differ"))
        elif np.linalg.matrix_rank(self.bus_matrix(), tol=1e-9) < 3:
            p.add(ParameterError("thrusters", names, "must span f_x, f_y and M_z (the geometry has rank < 3)"))
        elif missing := missing_directions(self.bus_matrix()):
            p.add(
                ParameterError(
                    "thrusters",
                    names,
                    f"cannot produce {', '.join(missing)}: thrust only pushes, so the set must "
                    "positively span f_x, f_y and M_z (e.g. the default eight corner jets)",
                )
            )
        p.raise_if_any()

    @property
    def count(self) -> int:
        return len(self.thrusters)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.thrusters)

    @property
    def max_thrust_n(self) -> np.ndarray:
        """(n_thr,) nominal thrust of each open thruster [N]."""
        return np.array([t.max_thrust_n for t in self.thrusters])

    @property
    def isp_s(self) -> np.ndarray:
        """(n_thr,) specific impulses [s]."""
        return np.array([t.isp_s for t in self.thrusters])

    @property
    def response_time_s(self) -> np.ndarray:
        """(n_thr,) valve time constants [s]."""
        return np.array([t.response_time_s for t in self.thrusters])

    def bus_matrix(self) -> np.ndarray:
        """(3, n_thr) map from thrusts [N] to (f_x [N], f_y [N], M_z [N m]) in the bus frame."""
        return np.array([[t.direction[0], t.direction[1], t.moment_arm_m] for t in self.thrusters]).T


AXIS_NAMES: Final = ("x force", "y force", "z moment")


def missing_directions(matrix: np.ndarray) -> list[str]:
    """The axis directions (``+x force``, ``-z moment``, ...) that no thrusts f >= 0 give.

    A set positively spans (f_x, f_y, M_z), every wrench being some ``A f`` with f >= 0,
    exactly when it reaches all six. The thrusts reach the cone spanned by A's columns; a
    direction d is outside it iff some facet of the cone separates it: a normal n, parallel
    to a_i x a_k for a pair of columns, with ``n . a <= 0`` for every column and ``n . d > 0``.

    Args:
        matrix: (3, n_thr) the set's geometry, of rank 3.
    """
    cols = matrix.T
    tol = 1e-9 * max(1.0, float(np.abs(cols).max()))
    normals = []
    for i in range(len(cols)):
        for k in range(i + 1, len(cols)):
            n = np.cross(cols[i], cols[k])
            norm = np.linalg.norm(n)
            if norm > tol:
                normals += [n / norm, -n / norm]
    blocking = [n for n in normals if (cols @ n).max() <= tol]  # half-spaces holding every column
    missing = []
    for axis, name in enumerate(AXIS_NAMES):
        for sign in (1.0, -1.0):
            if any(sign * n[axis] > tol for n in blocking):
                missing.append(f"{'+' if sign > 0 else '-'}{name}")
    return missing


def rotation(theta_rad: np.ndarray) -> np.ndarray:
    """(B, 3, 3) planar rotation of (f_x, f_y, M_z) from bus to world axes (M_z unchanged)."""
    theta = np.asarray(theta_rad, dtype=float).reshape(-1)
    c, s = np.cos(theta), np.sin(theta)
    rot = np.zeros((theta.size, 3, 3))
    rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1], rot[:, 2, 2] = c, -s, s, c, 1.0
    return rot


def corner_thrusters(
    half_width_m: float,
    half_height_m: float,
    max_thrust_n: float = DEFAULT_MAX_THRUST_N,
    response_time_s: float = 0.0,
    isp_s: float = NITROGEN_ISP_S,
) -> ThrusterSet:
    """Eight thrusters, two per corner of a bus box of these half-sides, forces inwards.

    Names are ``thr_{corner}_{axis}``: corner ``pp`` is (+x, +y), ``mp`` (-x, +y), and so on;
    axis ``x`` pushes along -+x (inwards), ``y`` along -+y.

    Args:
        half_width_m: half the box along x [m] (the kind passes its bus box).
        half_height_m: half the box along y [m].
        max_thrust_n: each thruster's nominal thrust [N].
        response_time_s: each valve's time constant [s].
        isp_s: each thruster's specific impulse [s].
    """
    p = Problems()
    p.check(check_positive, "half_width_m", half_width_m)
    p.check(check_positive, "half_height_m", half_height_m)
    p.raise_if_any()
    thrusters = []
    for tag, sx, sy in (("pp", 1, 1), ("mp", -1, 1), ("mm", -1, -1), ("pm", 1, -1)):
        position = (sx * half_width_m, sy * half_height_m)
        for axis, direction in (("x", (-float(sx), 0.0)), ("y", (0.0, -float(sy)))):
            thrusters.append(
                ThrusterParams(f"thr_{tag}_{axis}", position, direction, max_thrust_n, response_time_s, isp_s)
            )
    return ThrusterSet(tuple(thrusters))


def propellant_mass_kg(impulse_ns: np.ndarray | float, isp_s: np.ndarray | float) -> np.ndarray:
    """Propellant used for a total impulse: m = I / (Isp g0) [kg]. Broadcasts."""
    return np.asarray(impulse_ns, dtype=float) / (np.asarray(isp_s, dtype=float) * G0_M_PER_S2)
