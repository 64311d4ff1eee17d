"""The compiled minimum-propellant allocation (``actuators/allocation.py``), in numpy's own
rounding order (``thrusters.py``'s docstring): the wrench into the bus frame, the request
scaled into the attainable set, the cheapest feasible vertex, the moment a wheel holds."""

from __future__ import annotations

import numpy as np
from numba import njit

from wbc_mujoco.actuators.allocation import _INSIDE
from wbc_mujoco.sim.compiled.blas import gemv
from wbc_mujoco.sim.compiled.thrust_layout import (
    A_ATTITUDE,
    A_BASIS,
    A_BCOST,
    A_CCOST,
    A_D,
    A_F,
    A_FORCE,
    A_HALF,
    A_ILP64,
    A_INV,
    A_K,
    A_LIMIT,
    A_M_LDA,
    A_M_ORDER,
    A_MATRIX,
    A_MAX,
    A_N,
    A_N_LDA,
    A_N_ORDER,
    A_NORMALS,
    A_OFF,
    A_OFFSETS,
    A_OFFT,
    A_P,
    A_PRIORITY,
    A_REST,
    A_RESTF,
    A_SPATIAL,
)


@njit(nogil=True, cache=True)
def _lanes(a, a0, sa, b, b0, sb, count):  # type: ignore[no-untyped-def]
    """numpy einsum's sum of products over a contiguous axis: two lanes of doubles (even
    terms, odd terms, each a * b + lane), a zero-padded last pair, the lanes added, added to
    the zeroed output."""
    l0, l1 = 0.0, 0.0
    j = 0
    while j + 1 < count:
        l0 = a[a0 + j * sa] * b[b0 + j * sb] + l0
        l1 = a[a0 + (j + 1) * sa] * b[b0 + (j + 1) * sb] + l1
        j += 2
    if j < count:
        l0 = a[a0 + j * sa] * b[b0 + j * sb] + l0
        l1 = 0.0 + l1
    return 0.0 + (l0 + l1)


@njit(nogil=True, cache=True)
def _clip(x, lo, hi):  # type: ignore[no-untyped-def]
    """``np.clip`` with array bounds: max(x, lo) then min(., hi), NaN kept."""
    a = x if (np.isnan(x) or x > lo) else lo
    return a if (np.isnan(a) or a < hi) else hi


@njit(nogil=True, cache=True)
def _to_world(obs, ai, rot):  # type: ignore[no-untyped-def]
    """rot (d x d, row-major): ``thrusters.rotation`` of the sensed angle or
    ``spatial_rotation`` of the sensed quaternion (normalised), ``bus_to_world``."""
    d, at = ai[A_D], ai[A_ATTITUDE]
    for j in range(d * d):
        rot[j] = 0.0
    if not ai[A_SPATIAL]:
        c, s = np.cos(obs[at]), np.sin(obs[at])
        rot[0], rot[1], rot[3], rot[4], rot[8] = c, -s, s, c, 1.0
        return
    w, x, y, z = obs[at], obs[at + 1], obs[at + 2], obs[at + 3]
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    r = np.empty(9)
    r[0], r[1], r[2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    r[3], r[4], r[5] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    r[6], r[7], r[8] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    for i in range(3):
        for j in range(3):
            rot[i * 6 + j] = r[i * 3 + j]
            rot[(i + 3) * 6 + j + 3] = r[i * 3 + j]


@njit(nogil=True, cache=True)
def _scale(w, base, has_base, ai, af):  # type: ignore[no-untyped-def]
    """``ThrustAllocator.scale``: the largest alpha in [0, 1] with base + alpha w attainable."""
    nf, d = ai[A_F], ai[A_D]
    normals = af[ai[A_NORMALS] : ai[A_NORMALS] + nf * d]
    offsets = af[ai[A_OFFSETS] : ai[A_OFFSETS] + nf]
    reach, room = np.empty(nf), np.empty(nf)
    gemv(ai[A_ILP64], ai[A_N_ORDER], ai[A_N_LDA], normals, w, reach)  # w @ normals.T
    if has_base:
        gemv(ai[A_ILP64], ai[A_N_ORDER], ai[A_N_LDA], normals, base, room)
        for f in range(nf):
            room[f] = offsets[f] - room[f]
    else:
        for f in range(nf):
            room[f] = offsets[f]
    least = np.inf
    for f in range(nf):  # np.where(reach > 0, np.maximum(room, 0) / reach, inf).min(): NaN wins
        ratio = np.inf
        if reach[f] > 0:
            ratio = (room[f] if (np.isnan(room[f]) or room[f] > 0.0) else 0.0) / reach[f]
        if np.isnan(ratio):
            return ratio
        least = ratio if ratio < least else least
    return 1.0 if 1.0 < least else least  # np.minimum(1.0, least)


@njit(nogil=True, cache=True)
def _allocate(wrench, rot, ai, af, thrust, undelivered):  # type: ignore[no-untyped-def]
    """``ThrustAllocator.__call__`` of one world-frame request: thrust (n) and the shortfall
    (d); False where no vertex is feasible (HiGHS's case, not compiled)."""
    n, d, nk, npat = ai[A_N], ai[A_D], ai[A_K], ai[A_P]
    force = ai[ai[A_FORCE] : ai[A_FORCE] + d]
    w_bus = np.empty(d)
    for i in range(d):  # einsum("bji,bj->bi", to_world, w): R^T w, a strided sum in index order
        v = 0.0
        for j in range(d):
            v += rot[j * d + i] * wrench[j]
        w_bus[i] = v
    target = np.empty(d)
    if ai[A_PRIORITY] == 1:  # the whole wrench scaled
        alpha = _scale(w_bus, w_bus, False, ai, af)
        factor = alpha * _INSIDE if alpha < 1.0 else 1.0
        for i in range(d):
            target[i] = w_bus[i] * factor
    else:  # the moment first, then the force beside it
        moment, push = w_bus.copy(), w_bus.copy()
        for i in range(d):
            if force[i]:
                moment[i] = 0.0
            else:
                push[i] = 0.0
        beta = _scale(moment, moment, False, ai, af)
        for i in range(d):
            moment[i] = moment[i] * beta
        alpha = _scale(push, moment, True, ai, af)
        factor = _INSIDE if (alpha < 1.0 or beta < 1.0) else 1.0
        for i in range(d):
            target[i] = (moment[i] + alpha * push[i]) * factor
    inverse = af[ai[A_INV] :]
    solved = np.empty(nk * d)  # B^-1 w per basis: einsum("kij,bj->ikb"), contiguous j
    for k in range(nk):
        for i in range(d):
            solved[k * d + i] = _lanes(inverse, (k * d + i) * d, 1, target, 0, 1, d)
    bcost, ccost = af[ai[A_BCOST] :], af[ai[A_CCOST] :]
    offt, half, limit = af[ai[A_OFFT] :], af[ai[A_HALF] :], af[ai[A_LIMIT] :]
    best, best_cost = 0, np.inf
    for k in range(nk):
        basis_cost = _lanes(bcost, k * d, 1, solved, k * d, 1, d)  # einsum("ki,ikb->kb")
        for p in range(npat):
            ok = True
            for i in range(d):
                if not abs(solved[k * d + i] - offt[(i * nk + k) * npat + p] - half[i * nk + k]) <= limit[i * nk + k]:
                    ok = False
                    break
            cost = basis_cost + ccost[k * npat + p] if ok else np.inf
            flat = k * npat + p
            if flat == 0:
                best_cost = cost
            if np.isnan(best_cost):  # argmin: the first NaN, else the first least
                break
            if cost < best_cost or np.isnan(cost):
                best, best_cost = flat, cost
        if np.isnan(best_cost):
            break
    if not np.isfinite(best_cost):
        return False
    k, p = best // npat, best % npat
    basis, rest = ai[ai[A_BASIS] + k * d :], ai[ai[A_REST] + k * (n - d) :]
    vertex = k * npat + p
    offset, rest_f, f_max = af[ai[A_OFF] + vertex * d :], af[ai[A_RESTF] + vertex * (n - d) :], af[ai[A_MAX] :]
    for i in range(d):
        thrust[basis[i]] = solved[k * d + i] - offset[i]
    for r in range(n - d):
        thrust[rest[r]] = rest_f[r]
    for j in range(n):
        thrust[j] = _clip(thrust[j], 0.0, f_max[j])
    bus = np.empty(d)
    gemv(ai[A_ILP64], ai[A_M_ORDER], ai[A_M_LDA], af[ai[A_MATRIX] : ai[A_MATRIX] + n * d], thrust, bus)
    for i in range(d):  # achieved = einsum("bij,bj->bi", to_world, thrust @ A.T): contiguous j
        undelivered[i] = wrench[i] - _lanes(rot, i * d, 1, bus, 0, 1, d)
    return True


@njit(nogil=True, cache=True)
def _known(average, rot, ai, af, known):  # type: ignore[no-untyped-def]
    """The wrench known delivered, world axes: einsum("bij,bj->bi", to_world, average @ A.T)."""
    n, d = ai[A_N], ai[A_D]
    bus = np.empty(d)
    gemv(ai[A_ILP64], ai[A_M_ORDER], ai[A_M_LDA], af[ai[A_MATRIX] : ai[A_MATRIX] + n * d], average, bus)
    for i in range(d):
        known[i] = _lanes(rot, i * d, 1, bus, 0, 1, d)
