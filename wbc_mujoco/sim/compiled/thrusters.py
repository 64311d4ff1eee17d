"""The compiled thrusters (``actuators/thruster_drive.py``): allocation, modulation, books.

Each control period's drive is ``ThrusterDrive.drive`` operation for operation, for one
simulation: the wrench command turned into the bus frame by the sensed attitude, the
minimum-propellant allocation (``actuators/allocation.py``: the request scaled into the
attainable set, then the cheapest feasible vertex of the precomputed ones), the modulator
(PWM with its carry and minimum on-time, a Schmitt trigger, or none), the valves' lag and
the thrust errors (each jet's true/nominal scale, drawn by the model's own generator when
the session resets it, copied in after), the books (true impulse, on-time, firings, the
shortfall) and the wrench the spacecraft knows it delivered (the observation's
``applied``). A planar reaction wheel may hold the torque beside the jets (their moment
left to it, ``ForcesAndTorque``).

Rounding. The allocation picks the first vertex of least cost, and the geometry's symmetry
makes ties of equal cost common (a pure force or moment of the default sets), so its sums
must round as numpy's do, and a PWM pulse rounded to whole steps likewise: every product
is taken in numpy's own order. ``x @ M`` goes to numpy's BLAS (``blas.gemv``: the very
function, with numpy's arguments); an ``einsum`` whose summed axis is contiguous is numpy's
two-lane sum (``_lanes``: even terms in one lane, odd in the other, then the lanes added),
one whose summed axis is strided is summed in index order. The plan checks the compiled
allocation against the Python allocator on seeded requests (inside, at and beyond the
attainable set; pure axes, the ties) and refuses where one differs in any bit: numpy built
for another machine may sum otherwise. A request whose cheapest vertex is lost to rounding
(on a facet) is solved by HiGHS in Python: the kernel stops there and the run is done in
Python, saying why. Sets the allocator solves by HiGHS alone (too many jets) are refused.
``thruster_plan.py`` builds the numbers (``ai``, ``af``) from the model and checks them.

Delay: the actuation stream of ``Session._consume`` (the delay's idle steps, then each
command's drive in turn, split where periods end), each drive started when the stream
reaches it, with the command and the observation it was computed from. Disturbances: each
physics step's xfrc_applied from the table ``loop.py`` makes before the run.
"""

from __future__ import annotations

from typing import Final

import numpy as np
from numba import njit

from wbc_mujoco.actuators.allocation import _INSIDE
from wbc_mujoco.sim.compiled.blas import gemv
from wbc_mujoco.sim.compiled.capi import advance, step_many
from wbc_mujoco.sim.compiled.wheels import _drive_wheels, _wheel_energy

__all__ = ["CHANNELS", "THRUSTERS", "state_size", "thruster_period", "thruster_sensed"]

THRUSTERS: Final = 4  # the kernel's actuator code (kernel.IDEAL_MOTORS ... WHEELS are 0 ... 3)
MOD_NONE, MOD_PWM, MOD_SCHMITT = 0, 1, 2

# ai: the header's slots, then the int tables; the float tables' offsets into af are in it too
(A_N, A_D, A_K, A_P, A_F, A_MOD, A_MOMENT, A_PRIORITY, A_MEASURED, A_CARRY, A_CENTRED, A_MIN_ON) = range(12)
(A_SPATIAL, A_ATTITUDE, A_WHEEL, A_WHEEL_COL, A_WHEEL_CTRL, A_LAGGED, A_ILP64) = range(12, 19)
A_N_ORDER, A_N_LDA, A_M_ORDER, A_M_LDA = range(19, 23)
A_IDS, A_BASIS, A_REST, A_FORCE, A_WAI = range(23, 28)  # int tables
(A_NORMALS, A_OFFSETS, A_MATRIX, A_INV, A_OFF, A_OFFT, A_HALF, A_LIMIT) = range(28, 36)  # float tables
A_BCOST, A_CCOST, A_RESTF, A_MAX, A_SCALE, A_TAU, A_DECAY, A_WAF, A_SCALARS = range(36, 45)
HEADER: Final = 45
# the state: the wheel's two (as kernel.WHEELS keeps them), the drive whose schedule is
# current (index + 1), whether PWM's carry is set, then the arrays of ``_state``
S_LIMITED, S_ENERGY, S_CURRENT, S_CARRY_SET, S_ARRAYS = 0, 1, 2, 3, 4
CHANNELS: Final = ("thrust_n", "thruster_impulse_ns", "thruster_on_s", "thruster_firings", "thrust_undelivered")


def state_size(n: int, d: int) -> int:
    return S_ARRAYS + 11 * n + 2 * d + (2 * n + 2)


@njit(nogil=True, cache=True)
def _state(s, n, d):  # type: ignore[no-untyped-def]
    """Views of the state: the books (the model's channels), the shortfall and the known
    wrench, the valves open and their filters, PWM's carry, the trigger's state, and the
    current drive's schedule (each jet's first and end step and level, the segment edges)."""
    o = S_ARRAYS
    thrust, impulse, on_s, firings = (
        s[o : o + n],
        s[o + n : o + 2 * n],
        s[o + 2 * n : o + 3 * n],
        s[o + 3 * n : o + 4 * n],
    )
    o += 4 * n
    undelivered, known = s[o : o + d], s[o + d : o + 2 * d]
    o += 2 * d
    opened, filt, carry = s[o : o + n], s[o + n : o + 2 * n], s[o + 2 * n : o + 3 * n]
    trigger = s[o + 3 * n : o + 4 * n]
    o += 4 * n
    start, stop, level = s[o : o + n], s[o + n : o + 2 * n], s[o + 2 * n : o + 3 * n]
    o += 3 * n
    edges = s[o : o + 2 * n + 2]
    return thrust, impulse, on_s, firings, undelivered, known, opened, filt, carry, trigger, start, stop, level, edges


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


@njit(nogil=True, cache=True)
def _modulate(thrust, steps, ai, af, s):  # type: ignore[no-untyped-def]
    """The period's schedule: each jet's first and end step and its level (PWM, the trigger
    or none, ``modulation.py``), and the sorted segment edges; returns their count."""
    n, d = ai[A_N], ai[A_D]
    _, _, _, _, _, _, _, _, carry, trigger, start, stop, level, edges = _state(s, n, d)
    f_max, timestep = af[ai[A_MAX] : ai[A_MAX] + n], af[ai[A_SCALARS]]
    mode = ai[A_MOD]
    period_s = steps * timestep
    for i in range(n):
        start[i], stop[i], level[i] = 0.0, float(steps), thrust[i]
        if mode == MOD_SCHMITT:
            fraction = thrust[i] / f_max[i]
            on = fraction > af[ai[A_SCALARS] + 1] or (trigger[i] != 0.0 and fraction >= af[ai[A_SCALARS] + 2])
            trigger[i] = 1.0 if on else 0.0
            level[i] = f_max[i] if on else 0.0
        elif mode == MOD_PWM:
            quantum = f_max[i] * timestep
            wanted = _clip(thrust[i], 0.0, f_max[i]) * period_s
            if ai[A_CARRY] and s[S_CARRY_SET] != 0.0:
                wanted = wanted + carry[i]
            count = np.floor(wanted / quantum + 0.5)
            count = 0.0 if not count > 0.0 else (float(steps) if count > steps else count)
            on_steps = int(count)
            if on_steps < ai[A_MIN_ON]:
                on_steps = 0
            if ai[A_CARRY]:
                carry[i] = wanted - on_steps * quantum
            first = (steps - on_steps) // 2 if ai[A_CENTRED] else 0
            start[i], stop[i], level[i] = float(first), float(first + on_steps), f_max[i]
    if mode == MOD_PWM and ai[A_CARRY]:
        s[S_CARRY_SET] = 1.0
    nedge = 2  # np.union1d of the fired jets' edges and (0, steps): sorted, unique
    edges[0], edges[1] = 0.0, float(steps)
    for i in range(n):
        if mode == MOD_PWM and stop[i] > start[i]:
            for e in (start[i], stop[i]):
                at = 0
                while at < nedge and edges[at] < e:
                    at += 1
                if at < nedge and edges[at] == e:
                    continue
                for m in range(nedge, at, -1):
                    edges[m] = edges[m - 1]
                edges[at] = e
                nedge += 1
    return nedge


@njit(nogil=True, cache=True)
def _start_drive(command, obs, ctrl, qvel, steps, ai, af, s):  # type: ignore[no-untyped-def]
    """``ThrusterDrive.drive`` up to its first segment (allocation, modulation, the books of
    every segment, the known wrench), then the wheel's drive beside it; False: no vertex."""
    n, d = ai[A_N], ai[A_D]
    thrust_n, impulse_ns, on_s, firings, undelivered, known, opened, filt, _, _, start, stop, level, edges = _state(
        s, n, d
    )
    rot = np.empty(d * d)
    _to_world(obs, ai, rot)
    wrench = np.empty(d)
    force = ai[ai[A_FORCE] : ai[A_FORCE] + d]
    for i in range(d):
        wrench[i] = command[i] if (ai[A_MOMENT] or force[i]) else 0.0
    thrust = np.empty(n)
    if not _allocate(wrench, rot, ai, af, thrust, undelivered):
        return False
    nedge = _modulate(thrust, steps, ai, af, s)
    timestep = af[ai[A_SCALARS]]
    scale, tau = af[ai[A_SCALE] : ai[A_SCALE] + n], af[ai[A_TAU] : ai[A_TAU] + n]
    decay = af[ai[A_DECAY] :]
    true_ns, nominal_ns = np.zeros(n), np.zeros(n)
    for e in range(nedge - 1):  # ThrusterDrive._segment, segment by segment
        a = edges[e]
        seg = int(edges[e + 1] - a)
        duration = seg * timestep
        for i in range(n):
            nominal = level[i] if (start[i] <= a and stop[i] > a) else 0.0
            true = nominal * scale[i]
            impulse = true * duration
            if ai[A_LAGGED]:
                if tau[i] > 0:
                    factor = decay[seg * n + i]
                    impulse = impulse + (filt[i] - true) * tau[i] * (1.0 - factor)
                    filt[i] = true + (filt[i] - true) * factor
                else:
                    filt[i] = true
            firings[i] = firings[i] + (1.0 if (nominal > 0 and opened[i] == 0.0) else 0.0)
            opened[i] = 1.0 if nominal > 0 else 0.0
            on_s[i] = on_s[i] + (duration if nominal > 0 else 0.0)
            true_ns[i] += impulse
            nominal_ns[i] += nominal * duration
    period_s = steps * timestep
    average = np.empty(n)
    for i in range(n):
        thrust_n[i] = true_ns[i] / period_s
        impulse_ns[i] = impulse_ns[i] + true_ns[i]
        average[i] = thrust_n[i] if ai[A_MEASURED] else nominal_ns[i] / period_s
    _known(average, rot, ai, af, known)
    if ai[A_WHEEL]:  # ForcesAndTorque: the wheel's drive after the jets' (merge's order)
        _drive_wheels(command, command, obs, ctrl, qvel, ai[ai[A_WAI] :], af[ai[A_WAF] :], s)
    return True


@njit(nogil=True, cache=True)
def _write_segment(off, ctrl, ai, af, s):  # type: ignore[no-untyped-def]
    """The jets' true ctrl over the current drive's segment holding step ``off``; its end."""
    n, d = ai[A_N], ai[A_D]
    _, _, _, _, _, _, _, _, _, _, start, stop, level, edges = _state(s, n, d)
    e = 0
    while edges[e + 1] <= off:
        e += 1
    a = edges[e]
    ids, scale = ai[ai[A_IDS] : ai[A_IDS] + n], af[ai[A_SCALE] : ai[A_SCALE] + n]
    for i in range(n):
        ctrl[ids[i]] = (level[i] if (start[i] <= a and stop[i] > a) else 0.0) * scale[i]
    return int(edges[e + 1])


@njit(nogil=True, cache=True)
def _advance(m, d, a, take, first, integrator, bodies, table, xfrc):  # type: ignore[no-untyped-def]
    """Steps a .. a + take - 1 (the first of a period reusing the stages sensing computed),
    each disturbed step's xfrc_applied rows from the table (``kernel._step_period``'s)."""
    nb = bodies.size if table.size > 1 else 0
    if nb == 0:
        if first:
            advance(m, d, take, integrator)
        else:
            step_many(m, d, take)
        return
    for j in range(take):
        row = (a + j) * nb * 6
        for b in range(nb):
            for c in range(6):
                xfrc[bodies[b] * 6 + c] = table[row + b * 6 + c]
        if first and j == 0:
            advance(m, d, 1, integrator)
        else:
            step_many(m, d, 1)


@njit(nogil=True, cache=True)
def thruster_period(m, d, k, steps, integrator, delay, ctrl, qvel, cmd_rec, obs_rec, ai, af, s, bodies, table, xfrc):  # type: ignore[no-untyped-def]
    """Period k along the actuation stream (``Session._consume``): the delay's idle steps,
    then each command's drive, started where the stream reaches it, split where the period
    ends; the first chunk reuses the stages sensing computed, a disturbed plant's steps
    feel the disturbances' table. False: a drive found no vertex."""
    a, end = k * steps, (k + 1) * steps
    first = True
    while a < end:
        at = a - delay
        if at < 0:
            take = min(-at, end - a)
        else:
            j = at // steps
            off = at - j * steps
            if s[S_CURRENT] != j + 1:
                if not _start_drive(cmd_rec[j], obs_rec[j], ctrl, qvel, steps, ai, af, s):
                    return False
                s[S_CURRENT] = j + 1
            take = min(_write_segment(off, ctrl, ai, af, s) - off, end - a)
        _advance(m, d, a, take, first, integrator, bodies, table, xfrc)
        first = False
        a += take
    return True


@njit(nogil=True, cache=True)
def thruster_sensed(obs, n, fields, ctrl, ai, af, s):  # type: ignore[no-untyped-def]
    """After sensing: the observation's applied is the wrench known delivered (the wheel's
    bus torque added, minus its motor's), and the wheel's structure energy."""
    known = _state(s, ai[A_N], ai[A_D])[5]
    for q in range(n):
        obs[n + q] = known[q]
    if ai[A_WHEEL]:
        col = ai[A_WHEEL_COL]
        obs[n + col] = known[col] + (-ctrl[ai[A_WHEEL_CTRL]])
        _wheel_energy(fields[4], fields[2], ai[ai[A_WAI] :], af[ai[A_WAF] :], s)
