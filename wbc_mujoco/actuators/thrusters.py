"""Body-fixed on/off thrusters of a bus, planar or spatial: parameters, geometry, propellant.

Each thruster pushes the bus along a fixed unit direction ``u`` (bus frame) from a fixed
point ``r`` (bus frame, relative to the bus centre). Thrust ``f >= 0``. On a **planar** bus
(``r`` and ``u`` in the plane, two components) the wrench on the bus in its own frame is
``(f u_x, f u_y, f (r_x u_y - r_y u_x))``, so the geometry matrix ``A`` is (3, n_thr); in
world axes the force turns with the bus angle theta, ``R(theta) [f_x, f_y]``, and the
moment about the bus centre is the same in both frames. On a **six-DOF** bus (three
components) the wrench is ``(f u, f r x u)``, ``A`` is (6, n_thr), and both halves turn
with the bus attitude into world axes.

The default planar set (``corner_thrusters``): eight thrusters, two per corner of the bus
box, each pair firing its plumes outwards along the two edges that meet there, so every
force points inwards. Corners give the largest moment arms the bus offers; the set
positively spans (f_x, f_y, M_z): opposite jets on one face make a pure force, diagonal
pairs a pure couple. This is the layout of planar air-bearing test vehicles. The plane
model ignores plume impingement (the x jets fire along the panels' rows, which a real
spacecraft avoids by canting them out of the plane).

The default six-DOF set (``box_thrusters``): twelve jets, the fewest a decoupled set can
have (each force axis and each moment axis both ways): for each axis a, four jets push
along +-a from the two bus faces across the next axis b (x jets on the +-y faces, y jets
on the +-z faces, z jets on the +-x faces), so two of them together give a pure force
along a and two a pure couple about the third axis c. It positively spans all six
directions, with every jet's moment arm the bus's half-size.

Figures (typical of cold-gas systems, not one datasheet): thrusts from about 5 mN to 10 N,
a minimum on-time of a few ms, nitrogen's specific impulse near 68 s in vacuum (65 s here,
allowing for nozzle losses). The MJCF of a set is built by ``plants/mjcf.add_thrusters``;
nothing here imports MuJoCo.
"""

from __future__ import annotations

import dataclasses
import itertools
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
    "box_thrusters",
    "corner_thrusters",
    "missing_directions",
    "propellant_mass_kg",
    "rotation",
    "spatial_rotation",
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
        position_m: (x, y) of the nozzle in the bus frame, from the bus centre [m]; (x, y, z)
            on a six-DOF bus.
        direction: (x, y) unit vector of the force on the bus, bus frame (opposite the
            plume); (x, y, z) on a six-DOF bus, as many components as ``position_m``.
        max_thrust_n: nominal thrust when open [N].
        response_time_s: first-order time constant of the thrust build-up and tail (valve
            and chamber) [s]; 0 is an ideal valve.
        isp_s: specific impulse [s], for the propellant mass.

    Each of the last three may be None: the jet takes its group's value (the
    ``[actuators.thrusters]`` table, ``inheriting``), or, in a set made without a group,
    the default (``DEFAULT_MAX_THRUST_N``, 0, ``NITROGEN_ISP_S``).
    """

    name: str
    position_m: tuple[float, ...]
    direction: tuple[float, ...]
    max_thrust_n: float | None = None
    response_time_s: float | None = None
    isp_s: float | None = None

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_name, "name", self.name)
        position = p.attempt(check_list, "position_m", self.position_m, 2, 3, "coordinates (x, y) or (x, y, z)")
        if position is not None and all(p.check(check_finite, f"position_m[{i}]", v) for i, v in enumerate(position)):
            object.__setattr__(self, "position_m", tuple(float(v) for v in position))
        direction = p.attempt(check_list, "direction", self.direction, 2, 3, "components (x, y) or (x, y, z)")
        if direction is not None and all(p.check(check_finite, f"direction[{i}]", v) for i, v in enumerate(direction)):
            norm = math.hypot(*direction)
            if abs(norm - 1.0) > _UNIT_TOLERANCE:
                p.add(ParameterError("direction", list(direction), f"must be a unit vector (its length is {norm:g})"))
            elif position is not None and len(direction) != len(position):
                p.add(
                    ParameterError(
                        "direction", list(direction), f"must have as many components as position_m ({len(position)})"
                    )
                )
            else:
                object.__setattr__(self, "direction", tuple(v / norm for v in direction))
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
    def spatial(self) -> bool:
        """Whether this is a six-DOF bus's jet (three components)."""
        return len(self.position_m) == 3

    @property
    def moment_arm_m(self) -> float:
        """Moment about the bus centre per newton of thrust: r_x u_y - r_y u_x [m] (planar)."""
        (x, y), (ux, uy) = self.position_m[:2], self.direction[:2]
        return x * uy - y * ux

    def column(self) -> list[float]:
        """The wrench per newton of thrust, bus frame: (u_x, u_y, r x u . z) on a planar
        bus, (u, r x u) on a six-DOF bus."""
        if not self.spatial:
            return [self.direction[0], self.direction[1], self.moment_arm_m]
        r, u = np.array(self.position_m), np.array(self.direction)
        return [*u.tolist(), *np.cross(r, u).tolist()]


@dataclass(frozen=True)
class ThrusterSet:
    """The thrusters of one bus, in actuator order.

    Attributes:
        thrusters: one ``ThrusterParams`` per thruster; names must differ, all planar or
            all six-DOF, and together the thrusters must positively span the wrench:
            (f_x, f_y, M_z), or the three forces and three moments.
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
        spatial = self.thrusters[0].spatial
        spans = "the forces and moments about x, y and z" if spatial else "f_x, f_y and M_z"
        default = "twelve box" if spatial else "eight corner"
        if len(set(names)) != len(names):
            p.add(ParameterError("thrusters", names, "thruster names must differ"))
        elif len({t.spatial for t in self.thrusters}) > 1:
            p.add(ParameterError("thrusters", names, "must all be planar (x, y) or all six-DOF (x, y, z) jets"))
        elif np.linalg.matrix_rank(self.bus_matrix(), tol=1e-9) < self.wrench_size:
            p.add(ParameterError("thrusters", names, f"must span {spans} (the geometry has rank < {self.wrench_size})"))
        elif missing := missing_directions(self.bus_matrix()):
            p.add(
                ParameterError(
                    "thrusters",
                    names,
                    f"cannot produce {', '.join(missing)}: thrust only pushes, so the set must "
                    f"positively span {spans} (e.g. the default {default} jets)",
                )
            )
        p.raise_if_any()

    @property
    def spatial(self) -> bool:
        """Whether these are a six-DOF bus's jets."""
        return self.thrusters[0].spatial

    @property
    def wrench_size(self) -> int:
        """Rows of the geometry: 3 (f_x, f_y, M_z) or 6 (forces, then moments)."""
        return 6 if self.spatial else 3

    @property
    def force_rows(self) -> tuple[int, ...]:
        """The geometry's force rows (the rest are moments)."""
        return (0, 1, 2) if self.spatial else (0, 1)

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
        """(3, n_thr) map from thrusts [N] to (f_x [N], f_y [N], M_z [N m]) in the bus frame;
        (6, n_thr) to (f [N], M [N m]) for a six-DOF bus."""
        return np.array([t.column() for t in self.thrusters]).T


AXIS_NAMES: Final = ("x force", "y force", "z moment")
AXIS_NAMES_6: Final = ("x force", "y force", "z force", "x moment", "y moment", "z moment")


def hyperplane_normals(matrix: np.ndarray, tol: float) -> np.ndarray:
    """(F, d) unit normals, both signs, of every hyperplane that d - 1 of the columns of
    ``matrix`` (d, n) span: the facet candidates of the cone and of the zonotope the columns
    generate. In 3-D the cross product of each pair (the planar set's arithmetic); in d
    dimensions the null vector of each (d - 1)-subset, by one batched SVD."""
    d, n = matrix.shape
    cols = matrix.T
    if d == 3:
        normals = []
        for i in range(n):
            for k in range(i + 1, n):
                v = np.cross(cols[i], cols[k])
                norm = np.linalg.norm(v)
                if norm > tol:
                    normals += [v / norm, -v / norm]
        return np.array(normals).reshape(-1, 3)
    subsets = np.array(list(itertools.combinations(range(n), d - 1)), dtype=int)
    _, sigma, vt = np.linalg.svd(cols[subsets])  # (S, d-1, d): rows are the subset's columns
    spanning = sigma[:, -1] > tol  # rank d - 1: a hyperplane
    v = vt[spanning, -1, :]
    return np.concatenate([v, -v]) if v.size else np.zeros((0, d))


def missing_directions(matrix: np.ndarray) -> list[str]:
    """The axis directions (``+x force``, ``-z moment``, ...) that no thrusts f >= 0 give.

    A set positively spans the wrench space, every wrench being some ``A f`` with f >= 0,
    exactly when it reaches both directions of every axis. The thrusts reach the cone
    spanned by A's columns; a direction d is outside it iff some facet of the cone
    separates it: a normal n of a hyperplane through d - 1 columns (``hyperplane_normals``)
    with ``n . a <= 0`` for every column and ``n . d > 0``.

    Args:
        matrix: (3, n_thr) or (6, n_thr) the set's geometry, of full rank.
    """
    cols = matrix.T
    tol = 1e-9 * max(1.0, float(np.abs(cols).max()))
    normals = hyperplane_normals(matrix, tol)
    blocking = normals[(cols @ normals.T).max(axis=0) <= tol]  # half-spaces holding every column
    missing = []
    for axis, name in enumerate(AXIS_NAMES if matrix.shape[0] == 3 else AXIS_NAMES_6):
        for sign in (1.0, -1.0):
            if (sign * blocking[:, axis] > tol).any():
                missing.append(f"{'+' if sign > 0 else '-'}{name}")
    return missing


def rotation(theta_rad: np.ndarray) -> np.ndarray:
    """(B, 3, 3) planar rotation of (f_x, f_y, M_z) from bus to world axes (M_z unchanged)."""
    theta = np.asarray(theta_rad, dtype=float).reshape(-1)
    c, s = np.cos(theta), np.sin(theta)
    rot = np.zeros((theta.size, 3, 3))
    rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1], rot[:, 2, 2] = c, -s, s, c, 1.0
    return rot


def spatial_rotation(quaternion_wxyz: np.ndarray) -> np.ndarray:
    """(B, 6, 6) rotation of (f, M) from bus to world axes by each unit quaternion (B, 4),
    wxyz: ``blockdiag(R, R)``."""
    q = np.asarray(quaternion_wxyz, dtype=float).reshape(-1, 4)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    r = np.empty((q.shape[0], 3, 3))
    r[:, 0, 0], r[:, 0, 1], r[:, 0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    r[:, 1, 0], r[:, 1, 1], r[:, 1, 2] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    r[:, 2, 0], r[:, 2, 1], r[:, 2, 2] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    out = np.zeros((q.shape[0], 6, 6))
    out[:, :3, :3] = r
    out[:, 3:, 3:] = r
    return out


def box_thrusters(
    half_size_m: tuple[float, float, float],
    max_thrust_n: float = DEFAULT_MAX_THRUST_N,
    response_time_s: float = 0.0,
    isp_s: float = NITROGEN_ISP_S,
) -> ThrusterSet:
    """Twelve jets on the faces of a six-DOF bus box (module docstring), forces inwards.

    Names are ``thr_{a}{s}_{b}{t}``: the jet pushes along ``s`` a (``p``: +a, ``m``: -a)
    from the ``t`` b face; x jets sit on the y faces, y jets on the z faces, z jets on the
    x faces, each at the middle of its face's edge line through the bus centre plane.

    Args:
        half_size_m: the box's half-sizes along x, y, z [m] (the kind passes its bus box).
        max_thrust_n, response_time_s, isp_s: each jet's (as ``corner_thrusters``).
    """
    p = Problems()
    sizes = p.attempt(check_list, "half_size_m", half_size_m, 3, 3, "half-sizes (x, y, z) [m]")
    if sizes is not None:
        for i, v in enumerate(sizes):
            p.check(check_positive, f"half_size_m[{i}]", v)
    p.raise_if_any()
    thrusters = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        for push in (1.0, -1.0):
            for face in (1.0, -1.0):
                position, direction = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
                position[a] = -push * float(sizes[a])  # on the far side: the plume points away
                position[b] = face * float(sizes[b])
                direction[a] = push
                name = f"thr_{'xyz'[a]}{'p' if push > 0 else 'm'}_{'xyz'[b]}{'p' if face > 0 else 'm'}"
                thrusters.append(
                    ThrusterParams(name, tuple(position), tuple(direction), max_thrust_n, response_time_s, isp_s)
                )
    return ThrusterSet(tuple(thrusters))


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
