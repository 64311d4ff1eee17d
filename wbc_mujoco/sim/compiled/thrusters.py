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

import numpy as np
from numba import njit

from wbc_mujoco.sim.compiled.capi import advance, step_many
from wbc_mujoco.sim.compiled.thrust_allocation import _allocate, _clip, _known, _to_world
from wbc_mujoco.sim.compiled.thrust_layout import (
    A_CARRY,
    A_CENTRED,
    A_D,
    A_DECAY,
    A_FORCE,
    A_IDS,
    A_LAGGED,
    A_MAX,
    A_MEASURED,
    A_MIN_ON,
    A_MOD,
    A_MOMENT,
    A_N,
    A_SCALARS,
    A_SCALE,
    A_TAU,
    A_WAF,
    A_WAI,
    A_WHEEL,
    A_WHEEL_COL,
    A_WHEEL_CTRL,
    CHANNELS,
    MOD_PWM,
    MOD_SCHMITT,
    S_CARRY_SET,
    S_CURRENT,
    THRUSTERS,
    _state,
    state_size,
)
from wbc_mujoco.sim.compiled.wheels import _drive_wheels, _wheel_energy

__all__ = ["CHANNELS", "THRUSTERS", "state_size", "thruster_period", "thruster_sensed"]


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
