"""The compiled closed loop: control periods of one simulation, with no Python in between.

``run_segment`` runs periods k .. k_end - 1 of one simulation exactly as
``sim/loop.run_loop`` drives a ``Session`` of a ``SinglePlant``: the controller's command
from the current observation, the actuator model writes it, the plant advances over the
period, the sensors are made current and read, and the sample is recorded with the
ground-truth channels. It stops early at the first sample that fails the health monitor's
per-period test (a non-finite interface load or a bus coordinate at or beyond the
divergence limit), so that the Python side (``loop.py``) can judge that sample with the
very checks of ``sim/health.py``, as it does at every sample where those checks look at
MuJoCo's warnings and the energy balance.

Recorded per sample k (rows of arrays the caller owns): the observation vector, the
truth columns and, for the energy balance, the actuator lengths; per period: the command,
the waves (a, b, c of a wave controller) and the held ctrl.
"""

from __future__ import annotations

from typing import Final

import numpy as np
from numba import njit

from wbc_mujoco.sim.compiled.capi import advance, sense, step_many
from wbc_mujoco.sim.compiled.controllers import control
from wbc_mujoco.sim.compiled.readers import read

__all__ = [
    "IDEAL_MOTORS",
    "KINEMATIC",
    "KINEMATIC_RAMP",
    "NO_SENSOR_MODEL",
    "SENSOR_NOISE",
    "TRUTH_FIELDS",
    "run_segment",
]

IDEAL_MOTORS: Final = 0  # ctrl = command, held over the period
KINEMATIC: Final = 1  # mocap body's x = command, held over the period (motion = "hold")
# mocap body's x ramped from where it was to the command over the period, placed at each
# physics step's mean position (motion = "ramp", actuators/kinematic.py: the same operations)
KINEMATIC_RAMP: Final = 2
# the MjData fields a truth column may sum elements of, by code (``truth.probe_truth``)
TRUTH_FIELDS: Final = ("xpos", "qpos", "qvel", "qfrc_passive", "energy", "xmat")

# cfg: the loop's integers; the computation delay D = DELAY_N periods + DELAY_D steps
CFG_N, CFG_STEPS, CFG_INTEGRATOR, CFG_ENERGY, CFG_BALANCE, CFG_WAVES, CFG_DELAY_N, CFG_DELAY_D = range(8)
CFG_SIZE: Final = 8

NO_SENSOR_MODEL: Final = 0  # the reader reads sensordata as MuJoCo left it
SENSOR_NOISE: Final = 1  # sensing/noise.SensorNoiseModel between them


@njit(nogil=True, cache=True)
def _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec):  # type: ignore[no-untyped-def]
    for j in range(obs.size):
        obs_rec[k, j] = obs[j]
    for col in range(tstart.size - 1):
        v = 0.0
        for t in range(tstart[col], tstart[col + 1]):
            v += tweight[t] * fields[tfield[t]][tindex[t]]
        truth_rec[k, col] = v
    if balance:
        for j in range(act_len.size):
            len_rec[k, j] = act_len[j]


@njit(nogil=True, cache=True)
def _healthy(obs, n, limit):  # type: ignore[no-untyped-def]
    """The health monitor's per-period test: max |q| < limit and a finite interface sum."""
    total = 0.0
    for q in range(n):
        if not abs(obs[q]) < limit:  # NaN fails too
            return False
        total += obs[2 * n + q]
    return np.isfinite(total)


@njit(nogil=True, cache=True)
def _noise(sd, out, ni, nf, draws, walk, held, ring, count):  # type: ignore[no-untyped-def]
    """One call of ``SensorNoiseModel`` (and its ``SampleHoldDelay``): out = sd with the
    model's columns replaced, operation for operation as the numpy model does them.

    ni: ncols, n_white, n_walk, n_quantised, timed, ranged, ring length, then the columns,
    the white, walking and quantised channel indices, each channel's interval and delay;
    nf: bias, white std, walk std, quantum, low, high (ncols each); draws: the normals of
    every call, as the model's generator gives them; count[0]: the calls so far."""
    nc, nw, nk, nq, timed, ranged, length = ni[0], ni[1], ni[2], ni[3], ni[4], ni[5], ni[6]
    cols = ni[7 : 7 + nc]
    white = ni[7 + nc : 7 + nc + nw]
    walking = ni[7 + nc + nw : 7 + nc + nw + nk]
    quantised = ni[7 + nc + nw + nk : 7 + nc + nw + nk + nq]
    interval = ni[7 + nc + nw + nk + nq : 7 + 2 * nc + nw + nk + nq]
    delay = ni[7 + 2 * nc + nw + nk + nq : 7 + 3 * nc + nw + nk + nq]
    bias, white_std, walk_std = nf[0:nc], nf[nc : 2 * nc], nf[2 * nc : 3 * nc]
    quantum, low, high = nf[3 * nc : 4 * nc], nf[4 * nc : 5 * nc], nf[5 * nc : 6 * nc]
    calls = count[0]
    for j in range(sd.size):
        out[j] = sd[j]
    value = np.empty(nc)
    for c in range(nc):
        value[c] = sd[cols[c]] + bias[c]
    if nw or nk:
        row = draws[calls]
        if nk and calls > 0:  # walk_0 = 0: increments from the second call on
            for a in range(nk):
                walk[walking[a]] += walk_std[walking[a]] * row[nw + a]
        for c in range(nc):
            value[c] += walk[c]
        for a in range(nw):
            value[white[a]] += white_std[white[a]] * row[a]
    for a in range(nq):
        q = quantum[quantised[a]]
        value[quantised[a]] = q * np.rint(value[quantised[a]] / q)
    if ranged:
        for c in range(nc):  # np.clip: maximum then minimum, a NaN stays NaN
            v = value[c]
            v = low[c] if v < low[c] else v
            value[c] = high[c] if v > high[c] else v
    count[0] = calls + 1
    if not timed:
        for c in range(nc):
            out[cols[c]] = value[c]
        return
    if calls == 0:  # the first sample stands in for the past
        for c in range(nc):
            held[c] = value[c]
        for slot in range(length):
            for c in range(nc):
                ring[slot * nc + c] = held[c]
    else:
        for c in range(nc):
            if calls % interval[c] == 0:
                held[c] = value[c]
    for c in range(nc):
        ring[(calls % length) * nc + c] = held[c]
    for c in range(nc):
        out[cols[c]] = ring[((calls - delay[c]) % length) * nc + c]


@njit(nogil=True, cache=True)
def run_segment(  # type: ignore[no-untyped-def]
    m, d, k, k_end, cfg, limit, period_s,
    sd, ctrl, mocap, act_len, fields,
    rcode, rf, ri, ccode, cf, ci, cstate, refs, acode, ai, tfield, tindex, tweight, tstart,
    scode, si, sf, draws, swalk, sheld, sring, scount, reported,
    obs_rec, cmd_rec, wave_rec, truth_rec, len_rec, held_rec,
):  # fmt: skip
    """Run periods k .. k_end - 1; returns the sample it stopped at (k_end, or the first
    sample that failed the per-period health test). Sample k is (re)recorded first (a
    sensor model is called once per sample: its reading of sample k is kept in ``reported``)."""
    n = cfg[CFG_N]
    steps, integrator, energy_on = cfg[CFG_STEPS], cfg[CFG_INTEGRATOR], cfg[CFG_ENERGY] != 0
    balance, waves_on = cfg[CFG_BALANCE] != 0, cfg[CFG_WAVES] != 0
    delay_n, delay_d = cfg[CFG_DELAY_N], cfg[CFG_DELAY_D]
    obs = np.empty(obs_rec.shape[1])
    u = np.empty(n)
    w = np.empty(3 * n)
    reading = sd
    if scode == SENSOR_NOISE:
        if scount[0] == k:  # sample k not read yet
            _noise(sd, reported, si, sf, draws, swalk, sheld, sring, scount)
        reading = reported
    read(rcode, reading, rf, ri, obs)
    _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
    while k < k_end:
        control(ccode, k * period_s, obs, n, cf, ci, cstate, refs[k], u, w)
        for q in range(n):
            cmd_rec[k, q] = u[q]
        if waves_on:
            for q in range(3 * n):
                wave_rec[k, q] = w[q]
        if acode == IDEAL_MOTORS and delay_n == 0 and delay_d == 0:
            for q in range(n):
                ctrl[q] = u[q]
            advance(m, d, steps, integrator)
        elif acode == IDEAL_MOTORS:
            # as Session._consume: command k - delay_n arrives delay_d steps into the period
            # (before the first arrival ctrl holds what it held at reset)
            arriving = k - delay_n
            if delay_d:
                advance(m, d, delay_d, integrator)
            if arriving >= 0:
                for q in range(n):
                    ctrl[q] = cmd_rec[arriving, q]
            if delay_d:
                step_many(m, d, steps - delay_d)
            else:
                advance(m, d, steps, integrator)
        else:
            # as SinglePlant.advance: the stages sensing computed are reused only while the
            # mocap body stands where it was sensed; a moved body needs the whole mj_step
            sensed = mocap[3 * ai[0]]
            if acode == KINEMATIC:
                mocap[3 * ai[0]] = u[0]
                if u[0] == sensed:
                    advance(m, d, steps, integrator)
                else:
                    step_many(m, d, steps)
            else:
                per_step = (u[0] - sensed) / steps
                for j in range(steps):
                    mocap[3 * ai[0]] = sensed + (j + 0.5) * per_step
                    if j == 0 and mocap[3 * ai[0]] == sensed:
                        advance(m, d, 1, integrator)
                    else:
                        step_many(m, d, 1)
                mocap[3 * ai[0]] = u[0]
        if balance:
            for j in range(ctrl.size):
                held_rec[k, j] = ctrl[j]
        k += 1
        sense(m, d, energy_on)
        if scode == SENSOR_NOISE:
            _noise(sd, reported, si, sf, draws, swalk, sheld, sring, scount)
        read(rcode, reading, rf, ri, obs)
        _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
        if not _healthy(obs, n, limit):
            return k
    return k
