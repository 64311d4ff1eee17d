"""Thrust allocation: a wrench request -> non-negative, bounded thrusts; vectorised.

The controller asks for ``w = (f_x, f_y, M_z)`` (a planar bus; ``(f, M)``, six entries, on a
six-DOF bus): forces on the bus and the moment about the bus centre, in world axes (the
ideal motors' axes, every controller's command) or in the bus frame. Thrusters are
body-fixed, so a world request is turned into the bus frame with the attitude the
observation reports, ``w_bus = R^T w`` (``R(theta)`` in the plane, ``blockdiag(R, R)`` of
the sensed quaternion in 6-D); an attitude-knowledge error is an allocation error, as on a
real spacecraft. Below, d is the wrench's size (3 or 6); the planar numbers are given.

With ``A`` (3, n) the set's bus-frame geometry and the box ``0 <= f <= f_max``, the thrusts:

1. **Inside the attainable set** ``Z = {A f}`` (a zonotope): the minimum-propellant linear
   program ``min sum f_i / Isp_i`` s.t. ``A f = w_bus`` in the box. An LP, not least
   squares: eight jets for three axes leave a five-dimensional null space where only
   propellant matters, and least squares would fire opposed jets that cancel for nothing.
   Solved exactly by enumerating its basic solutions (d basic thrusts solve the
   equations, every other one sits at a bound): an LP optimum is a vertex. For eight
   thrusters that is 56 bases x 32 bound patterns, precomputed once, so a whole batch is
   one vectorised numpy pass (no solver call, no Python loop over simulations); for the
   twelve jets of a six-DOF box, the 924 choices of six (those of full rank) x 64 patterns.
2. **Outside it** (saturation): the request is scaled down to an attainable one, in closed
   form from the zonotope's facets ``n_j . w <= h_j`` (normals of the hyperplanes through
   d - 1 thrusters: ``a_i x a_k`` of every pair in the plane; ``h = sum_k f_max,k max(0,
   n . a_k)``); then the LP on it. ``priority``:

   * ``moment`` (default, as an attitude control system does): the moment first, scaled
     alone if even it is out of reach (``beta``), then the largest multiple of the force
     that still fits beside it, ``alpha = min_j (h_j - n_j . m) / (n_j . f)``. A saturated
     translation never takes the attitude's moment away;
   * ``direction``: the whole wrench scaled, keeping its direction, ``alpha w``; a huge
     translation request then shrinks the moment with it (with 0.5 N jets the bus tumbles).

   Either way a pure-force request (a wheel holds the attitude) stays a pure force.

The undelivered part is ``w - achieved`` (the request's frame), zero inside ``Z``. Planar
sets of more than ``MAX_ENUMERATED`` thrusters, and six-DOF sets with more than
``MAX_VERTICES_6`` vertex candidates (more than twelve jets), are solved with scipy's
HiGHS, one LP per request.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Final

import numpy as np

from wbc_mujoco.actuators.thrusters import ThrusterSet, hyperplane_normals, rotation
from wbc_mujoco.config.checks import check_choice
from wbc_mujoco.errors import ParameterError

__all__ = ["FRAMES", "MAX_ENUMERATED", "PRIORITIES", "Allocation", "ThrustAllocator"]

FRAMES: Final = ("world", "bus")
PRIORITIES: Final = ("moment", "direction")
MAX_ENUMERATED: Final = 10  # 120 bases x 128 patterns; beyond this, one HiGHS LP per request
MAX_VERTICES_6: Final = 924 * 64  # a six-DOF set's C(n, 6) 2^(n - 6): twelve jets, no more
_SINGULAR: Final = 1e-9  # |det| of a basis (relative to the largest) below this: not a basis
_FEASIBLE: Final = 1e-9  # bound violation allowed of a vertex, relative to f_max
_INSIDE: Final = 1.0 - 1e-12  # a scaled request is taken this far inside the boundary


@dataclass(frozen=True)
class Allocation:
    """The thrusts for a batch of wrench requests.

    Attributes:
        thrust_n: (B, n_thr) thrust of each thruster, in [0, max_thrust_n].
        achieved: (B, d) wrench those thrusts give, in the request's frame.
        undelivered: (B, d) request minus achieved.
        saturated: (B,) True where the request was outside the attainable set.
    """

    thrust_n: np.ndarray
    achieved: np.ndarray
    undelivered: np.ndarray
    saturated: np.ndarray


def _facets(matrix: np.ndarray, f_max: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F, d) unit normals and (F,) offsets of the zonotope {A f : 0 <= f <= f_max}."""
    scale = np.linalg.norm(matrix, axis=0).max()
    if matrix.shape[0] == 3:  # each pair's own threshold, as the planar set always had
        normals = []
        for i, k in itertools.combinations(range(matrix.shape[1]), 2):
            n = np.cross(matrix[:, i], matrix[:, k])
            norm = np.linalg.norm(n)
            if norm > 1e-12 * np.linalg.norm(matrix[:, i]) * np.linalg.norm(matrix[:, k]):
                normals += [n / norm, -n / norm]
        found = np.array(normals)
    else:
        found = hyperplane_normals(matrix, 1e-12 * scale)
    unit = np.unique(np.round(found, 12), axis=0)
    offsets = (np.maximum(unit @ matrix, 0.0) * f_max).sum(axis=1)
    return unit, offsets


class ThrustAllocator:
    """Maps (B, d) wrench requests to (B, n_thr) thrusts (see the module docstring).

    Args:
        thrusters: the set (planar, d = 3, or six-DOF, d = 6).
        frame: ``world`` (requests in world axes, turned by the bus attitude) or ``bus``.
        priority: at saturation, ``moment`` first or the whole wrench's ``direction``.
    """

    def __init__(self, thrusters: ThrusterSet, frame: str = "world", priority: str = "moment") -> None:
        if not isinstance(thrusters, ThrusterSet):
            raise ParameterError("thrusters", thrusters, "must be a ThrusterSet")
        check_choice("frame", frame, FRAMES)
        check_choice("priority", priority, PRIORITIES)
        self.thrusters, self.frame, self.priority = thrusters, frame, priority
        self.matrix = thrusters.bus_matrix()
        self.size = thrusters.wrench_size
        self.force_rows = thrusters.force_rows
        self.max_thrust_n = thrusters.max_thrust_n
        self.cost = 1.0 / thrusters.isp_s
        self.normals, self.offsets = _facets(self.matrix, self.max_thrust_n)
        n, d = thrusters.count, self.size
        self.enumerated = n <= MAX_ENUMERATED if d == 3 else math.comb(n, d) * 2 ** max(n - d, 0) <= MAX_VERTICES_6
        if self.enumerated:
            self._vertices()

    def _vertices(self) -> None:
        """Precompute every basis inverse and bound pattern of the LP (module docstring)."""
        n, a, f_max, cost, d = self.thrusters.count, self.matrix, self.max_thrust_n, self.cost, self.size
        bases = [b for b in itertools.combinations(range(n), d)]
        dets = np.array([abs(np.linalg.det(a[:, b])) for b in bases])
        keep = [b for b, det in zip(bases, dets, strict=True) if det > _SINGULAR * dets.max()]
        # (P, n - d), and integer indices even where d thrusters leave no rest (n - d = 0)
        patterns = np.array(list(itertools.product((0.0, 1.0), repeat=n - d)), dtype=float).reshape(2 ** (n - d), n - d)
        self._basis = np.array(keep, dtype=int).reshape(len(keep), d)  # (K, d)
        rest = [[i for i in range(n) if i not in b] for b in keep]
        self._rest = np.array(rest, dtype=int).reshape(len(keep), n - d)  # (K, n - d)
        self._inverse = np.linalg.inv(np.stack([a[:, b] for b in keep]))  # (K, d, d)
        rest_f = patterns[None, :, :] * f_max[self._rest][:, None, :]  # (K, P, n - d)
        self._rest_f = rest_f
        pushed = np.einsum("kin,kpn->kpi", a[:, self._rest].transpose(1, 0, 2), rest_f)  # A_N f_N, (K, P, d)
        self._offset = np.einsum("kij,kpj->kpi", self._inverse, pushed)  # B^-1 A_N f_N, (K, P, d)
        self._basis_cost = cost[self._basis]  # (K, d)
        rest_cost = np.einsum("kn,kpn->kp", cost[self._rest], rest_f)  # (K, P)
        self._const_cost = rest_cost - np.einsum("ki,kpi->kp", self._basis_cost, self._offset)
        # the feasibility test |f_B - f_max/2| <= f_max/2 on (d, K, P, B) arrays, axis by axis
        self._offset_t = np.ascontiguousarray(self._offset.transpose(2, 0, 1))[..., None]  # (d, K, P, 1)
        half = f_max[self._basis].T[:, :, None, None] / 2.0  # (d, K, 1, 1)
        self._half, self._limit = half, half * (1.0 + 2.0 * _FEASIBLE)

    def scale(self, w_bus: np.ndarray, base: np.ndarray | None = None) -> np.ndarray:
        """(B,) the largest alpha in [0, 1] with base + alpha w_bus attainable (base attainable;
        default 0): 1 inside the set."""
        reach = w_bus @ self.normals.T  # (B, F)
        room = self.offsets if base is None else self.offsets - base @ self.normals.T
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(reach > 0, np.maximum(room, 0.0) / reach, np.inf)
        return np.minimum(1.0, ratio.min(axis=1))

    def attainable(self, w_bus: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, d) the attainable request the thrusts are found for, and (B,) where it was cut."""
        if self.priority == "direction":
            alpha = self.scale(w_bus)
            cut = alpha < 1.0
            return w_bus * np.where(cut, alpha * _INSIDE, 1.0)[:, None], cut
        moment, force = w_bus.copy(), w_bus.copy()
        rows = list(self.force_rows)
        moment_rows = [i for i in range(self.size) if i not in self.force_rows]
        moment[:, rows], force[:, moment_rows] = 0.0, 0.0
        beta = self.scale(moment)
        moment *= beta[:, None]
        alpha = self.scale(force, moment)
        cut = (alpha < 1.0) | (beta < 1.0)
        return (moment + alpha[:, None] * force) * np.where(cut, _INSIDE, 1.0)[:, None], cut

    def __call__(
        self, wrench: np.ndarray, theta_rad: np.ndarray | None = None, to_world: np.ndarray | None = None
    ) -> Allocation:
        """Allocate a batch of requests.

        Args:
            wrench: (B, 3) requested (f_x [N], f_y [N], M_z [N m]) in ``frame``; (B, 6)
                (f [N], M [N m]) for a six-DOF set.
            theta_rad: (B,) bus angle [rad] (planar), or
            to_world: (B, d, d) the wrench's rotation from bus to world axes; one of the
                two for the world frame.

        Returns:
            The thrusts, the achieved and undelivered wrench, and where it saturated.
        """
        w = np.asarray(wrench, dtype=float)
        if w.ndim != 2 or w.shape[1] != self.size:
            raise ParameterError("wrench", w.shape, f"must have shape (B, {self.size})")
        w_bus = w
        if self.frame == "world":
            if to_world is None and theta_rad is None:
                raise ParameterError("theta_rad", None, "the bus attitude is needed to allocate a world-frame wrench")
            if to_world is None:
                to_world = rotation(np.broadcast_to(np.asarray(theta_rad, dtype=float).reshape(-1), (w.shape[0],)))
            w_bus = np.einsum("bji,bj->bi", to_world, w)  # R^T w
        else:
            to_world = None
        target, saturated = self.attainable(w_bus)
        thrust = self._enumerate(target) if self.enumerated else self._highs(target)
        achieved_bus = thrust @ self.matrix.T
        achieved = achieved_bus if to_world is None else np.einsum("bij,bj->bi", to_world, achieved_bus)
        return Allocation(thrust, achieved, w - achieved, saturated)

    def _enumerate(self, target: np.ndarray) -> np.ndarray:
        """(B, n) the cheapest feasible vertex for each attainable target (B, d)."""
        nb = target.shape[0]
        solved = np.einsum("kij,bj->ikb", self._inverse, target)  # B^-1 w, (d, K, B)
        ok = None
        for i in range(self.size):  # f_B = B^-1 w - B^-1 A_N f_N within [0, f_max], one axis at a time
            inside = np.abs(solved[i][:, None, :] - self._offset_t[i] - self._half[i]) <= self._limit[i]
            ok = inside if ok is None else ok & inside
        assert ok is not None
        cost = np.einsum("ki,ikb->kb", self._basis_cost, solved)[:, None, :] + self._const_cost[:, :, None]
        cost = np.where(ok, cost, np.inf).reshape(-1, nb)  # (K P, B)
        best = cost.argmin(axis=0)
        k, pattern = np.divmod(best, self._offset.shape[1])
        rows = np.arange(nb)
        thrust = np.zeros((nb, self.thrusters.count))
        thrust[rows[:, None], self._basis[k]] = solved[:, k, rows].T - self._offset[k, pattern]
        thrust[rows[:, None], self._rest[k]] = self._rest_f[k, pattern]
        lost = ~np.isfinite(cost[best, rows])
        if lost.any():  # a target on a facet lost to rounding: the solver decides
            thrust[lost] = self._highs(target[lost])
        return np.clip(thrust, 0.0, self.max_thrust_n)

    def _highs(self, target: np.ndarray) -> np.ndarray:
        """(B, n) one HiGHS LP per target (large sets, and the rare rounding fallback)."""
        from scipy.optimize import linprog

        bounds = np.stack([np.zeros(self.thrusters.count), self.max_thrust_n], axis=1)
        out = np.zeros((target.shape[0], self.thrusters.count))
        for b, w in enumerate(target):
            if w.any():
                res = linprog(self.cost, A_eq=self.matrix, b_eq=w, bounds=bounds, method="highs")
                if res.status == 0:
                    out[b] = res.x
        return np.clip(out, 0.0, self.max_thrust_n)
