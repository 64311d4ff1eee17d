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

__all__ = ["IDEAL_MOTORS", "KINEMATIC", "KINEMATIC_RAMP", "TRUTH_FIELDS", "run_segment"]

IDEAL_MOTORS: Final = 0  # ctrl = command, held over the period
KINEMATIC: Final = 1  # mocap body's x = command, held over the period (motion = "hold")
# mocap body's x ramped from where it was to the command over the period, placed at each
# physics step's mean position (motion = "ramp", actuators/kinematic.py: the same operations)
KINEMATIC_RAMP: Final = 2
# the MjData fields a truth column may sum elements of, by code (``truth.probe_truth``)
TRUTH_FIELDS: Final = ("xpos", "qpos", "qvel", "qfrc_passive", "energy", "xmat")

# cfg: the loop's integers
CFG_N, CFG_STEPS, CFG_INTEGRATOR, CFG_ENERGY, CFG_BALANCE, CFG_WAVES = range(6)
CFG_SIZE: Final = 6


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
def run_segment(  # type: ignore[no-untyped-def]
    m, d, k, k_end, cfg, limit, period_s,
    sd, ctrl, mocap, act_len, fields,
    rcode, rf, ri, ccode, cf, ci, cstate, refs, acode, ai, tfield, tindex, tweight, tstart,
    obs_rec, cmd_rec, wave_rec, truth_rec, len_rec, held_rec,
):  # fmt: skip
    """Run periods k .. k_end - 1; returns the sample it stopped at (k_end, or the first
    sample that failed the per-period health test). Sample k is (re)recorded first."""
    n = cfg[CFG_N]
    steps, integrator, energy_on = cfg[CFG_STEPS], cfg[CFG_INTEGRATOR], cfg[CFG_ENERGY] != 0
    balance, waves_on = cfg[CFG_BALANCE] != 0, cfg[CFG_WAVES] != 0
    obs = np.empty(obs_rec.shape[1])
    u = np.empty(n)
    w = np.empty(3 * n)
    read(rcode, sd, rf, ri, obs)
    _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
    while k < k_end:
        control(ccode, k * period_s, obs, n, cf, ci, cstate, refs[k], u, w)
        for q in range(n):
            cmd_rec[k, q] = u[q]
        if waves_on:
            for q in range(3 * n):
                wave_rec[k, q] = w[q]
        if acode == IDEAL_MOTORS:
            for q in range(n):
                ctrl[q] = u[q]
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
        read(rcode, sd, rf, ri, obs)
        _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
        if not _healthy(obs, n, limit):
            return k
    return k
