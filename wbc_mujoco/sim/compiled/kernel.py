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
from wbc_mujoco.sim.compiled.sensors import NO_SENSOR_MODEL, SENSOR_NOISE, _noise
from wbc_mujoco.sim.compiled.thrusters import THRUSTERS, thruster_period, thruster_sensed
from wbc_mujoco.sim.compiled.wheels import _drive_wheels, _wheel_energy  # noqa: F401  (loop.py and tests reach them here)

__all__ = [
    "IDEAL_MOTORS",
    "KINEMATIC",
    "KINEMATIC_RAMP",
    "NO_SENSOR_MODEL",
    "WHEELS",
    "SENSOR_NOISE",
    "THRUSTERS",
    "TRUTH_FIELDS",
    "run_segment",
]

IDEAL_MOTORS: Final = 0  # ctrl = command, held over the period
KINEMATIC: Final = 1  # mocap body's x = command, held over the period (motion = "hold")
# mocap body's x ramped from where it was to the command over the period, placed at each
# physics step's mean position (motion = "ramp", actuators/kinematic.py: the same operations)
KINEMATIC_RAMP: Final = 2
# forces on the ideal motors' columns, the torque by a reaction wheel (planar) or a wheel
# set (six DOF): ``_drive_wheels``, actuators/composite.ForcesAndTorque of IdealMotors and
# actuators/wheel.WheelActuator or actuators/wheel_set.WheelSetActuator
WHEELS: Final = 3
# THRUSTERS (4, thrusters.py): ThrusterDrive, alone or beside a planar wheel, on the actuation stream
# the MjData fields a truth column may sum elements of, by code (``truth.probe_truth``; the
# kernel's fields are these, then the compiled actuator's own state)
TRUTH_FIELDS: Final = ("xpos", "qpos", "qvel", "qfrc_passive", "energy", "xmat")

# cfg: the loop's integers; the computation delay D = DELAY_N periods + DELAY_D steps
# and an ORACLE's ground truth: where in the observation, and how many qpos and qvel
CFG_N, CFG_STEPS, CFG_INTEGRATOR, CFG_ENERGY, CFG_BALANCE, CFG_WAVES, CFG_DELAY_N, CFG_DELAY_D = range(8)
CFG_STATE_AT, CFG_NQ, CFG_NV = 8, 9, 10
CFG_SIZE: Final = 11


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
def _saturate(u, out, sat, axes):  # type: ignore[no-untyped-def]
    """``saturation.saturate`` of the command u into out (a copy of u where ``sat[0]`` is 0).

    sat: on, max force (NaN: none), max torque (NaN: none), norm mode (0/1), report
    commanded (0/1); axes: n_force, the force axes, n_torque, the torque axes."""
    for q in range(u.size):
        out[q] = u[q]
    if sat[0] == 0.0:
        return
    nfa = axes[0]
    nta = axes[1 + nfa]
    f_max, t_max = sat[1], sat[2]
    if not np.isnan(f_max) and nfa:
        if sat[3] == 0.0:
            for j in range(nfa):
                v = out[axes[1 + j]]  # np.clip: maximum, then minimum
                v = -f_max if v < -f_max else v
                out[axes[1 + j]] = f_max if v > f_max else v
        else:
            total = 0.0
            for j in range(nfa):
                total += out[axes[1 + j]] * out[axes[1 + j]]
            norm = np.sqrt(total)
            scale = min(1.0, f_max / max(norm, np.finfo(np.float64).tiny))
            for j in range(nfa):
                out[axes[1 + j]] = out[axes[1 + j]] * scale
    if not np.isnan(t_max) and nta:
        for j in range(nta):
            v = out[axes[2 + nfa + j]]
            v = -t_max if v < -t_max else v
            out[axes[2 + nfa + j]] = t_max if v > t_max else v


@njit(nogil=True, cache=True)
def _sensed(acode, obs, n, fields, ctrl, ai, af, astate):  # type: ignore[no-untyped-def]
    """After each reading: the wheels' structure energy, or the thrusters' known wrench as
    the applied load (and the energy of a wheel beside them)."""
    if acode == WHEELS:
        _wheel_energy(fields[4], fields[2], ai, af, astate)
    elif acode == THRUSTERS:
        thruster_sensed(obs, n, fields, ctrl, ai, af, astate)


@njit(nogil=True, cache=True)
def _ground_truth(obs, fields, cfg):  # type: ignore[no-untyped-def]
    """An ORACLE's observation: qpos and qvel appended, as ``sim/oracle.OracleReader`` does."""
    at, nq, nv = cfg[CFG_STATE_AT], cfg[CFG_NQ], cfg[CFG_NV]
    for j in range(nq):
        obs[at + j] = fields[1][j]
    for j in range(nv):
        obs[at + nq + j] = fields[2][j]


@njit(nogil=True, cache=True)
def _step_period(m, d, k, steps, integrator, mid, achieved, ctrl, bodies, table, xfrc):  # type: ignore[no-untyped-def]
    """Integrate period k: the first step reusing the stages sensing computed, ctrl set to
    ``achieved`` before step ``mid`` (a delayed command's arrival; -1: none), and with
    disturbances (``bodies`` not empty: ``DisturbedPlant``) each step's xfrc_applied rows
    of the disturbed bodies from ``table`` (steps x bodies x 6), written before the step."""
    nb = bodies.size if table.size > 1 else 0
    if nb == 0:
        if mid < 0:
            advance(m, d, steps, integrator)
        else:
            advance(m, d, mid, integrator)
            for q in range(achieved.size):
                ctrl[q] = achieved[q]
            step_many(m, d, steps - mid)
        return
    for j in range(steps):
        if j == mid:
            for q in range(achieved.size):
                ctrl[q] = achieved[q]
        row = (k * steps + j) * nb * 6
        for b in range(nb):
            for c in range(6):
                xfrc[bodies[b] * 6 + c] = table[row + b * 6 + c]
        if j == 0:
            advance(m, d, 1, integrator)
        else:
            step_many(m, d, 1)


@njit(nogil=True, cache=True)
def run_segment(  # type: ignore[no-untyped-def]
    m, d, k, k_end, cfg, limit, period_s,
    sd, ctrl, mocap, act_len, fields,
    rcode, rf, ri, ccode, cf, ci, cstate, refs, acode, ai, af, astate, sat, sat_axes,
    tfield, tindex, tweight, tstart,
    scode, si, sf, draws, swalk, sheld, sring, scount, reported,
    dist_bodies, dist_table, xfrc,
    obs_rec, cmd_rec, wave_rec, truth_rec, len_rec, held_rec,
):  # fmt: skip
    """Run periods k .. k_end - 1; returns the sample it stopped at (k_end, or the first
    sample that failed the per-period health test; -1 - k where the thrusters' allocation
    of period k has no compiled answer, ``thrusters.py``). Sample k is (re)recorded first (a
    sensor model is called once per sample: its reading of sample k is kept in ``reported``)."""
    n = cfg[CFG_N]
    steps, integrator, energy_on = cfg[CFG_STEPS], cfg[CFG_INTEGRATOR], cfg[CFG_ENERGY] != 0
    balance, waves_on = cfg[CFG_BALANCE] != 0, cfg[CFG_WAVES] != 0
    delay_n, delay_d = cfg[CFG_DELAY_N], cfg[CFG_DELAY_D]
    obs = np.empty(obs_rec.shape[1])
    u = np.empty(n)
    achieved = np.empty(n)  # what the (saturated) motors give
    w = np.empty(3 * n)
    commanded = sat[4] != 0.0  # the applied reading is the request (saturation's report)
    reading = sd
    if scode == SENSOR_NOISE:
        if scount[0] == k:  # sample k not read yet
            _noise(sd, reported, si, sf, draws, swalk, sheld, sring, scount)
        reading = reported
    read(rcode, reading, rf, ri, obs)
    _ground_truth(obs, fields, cfg)
    if commanded and k > 0:
        for q in range(n):
            obs[n + q] = cmd_rec[k - 1, q]
    _sensed(acode, obs, n, fields, ctrl, ai, af, astate)
    _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
    while k < k_end:
        control(ccode, k * period_s, obs, n, cf, ci, cstate, refs[k], u, w)
        for q in range(n):
            cmd_rec[k, q] = u[q]
        if waves_on:
            for q in range(3 * n):
                wave_rec[k, q] = w[q]
        if acode == IDEAL_MOTORS or acode == WHEELS:
            mid = -1  # the step of the period at which a delayed command arrives
            if acode == WHEELS:
                _saturate(u, achieved, sat, sat_axes)
                _drive_wheels(u, achieved, obs, ctrl, fields[2], ai, af, astate)
            elif delay_n == 0 and delay_d == 0:
                _saturate(u, achieved, sat, sat_axes)
                for q in range(n):
                    ctrl[q] = achieved[q]
            else:
                # as Session._consume: command k - delay_n arrives delay_d steps into the
                # period (before the first arrival ctrl holds what it held at reset)
                arriving = k - delay_n
                if arriving >= 0:
                    _saturate(cmd_rec[arriving], achieved, sat, sat_axes)
                    if delay_d:
                        mid = delay_d
                    else:
                        for q in range(n):
                            ctrl[q] = achieved[q]
            _step_period(m, d, k, steps, integrator, mid, achieved, ctrl, dist_bodies, dist_table, xfrc)
        elif acode == THRUSTERS:
            delay = delay_n * steps + delay_d
            past = (ctrl, fields[2], cmd_rec, obs_rec, ai, af, astate, dist_bodies, dist_table, xfrc)
            if not thruster_period(m, d, k, steps, integrator, delay, *past):
                return -1 - k  # no vertex for the request: the caller runs the Python loop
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
        _ground_truth(obs, fields, cfg)
        if commanded:
            for q in range(n):
                obs[n + q] = cmd_rec[k - 1, q]
        _sensed(acode, obs, n, fields, ctrl, ai, af, astate)
        _record(k, obs, obs_rec, fields, tfield, tindex, tweight, tstart, truth_rec, balance, act_len, len_rec)
        if not _healthy(obs, n, limit):
            return k
    return k
