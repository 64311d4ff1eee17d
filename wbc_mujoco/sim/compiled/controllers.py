"""Compiled forms of the controllers and of the reference signals they follow.

Each form is its controller's ``__call__`` operation for operation, in the same order, so
the commands are bitwise those of the Python controller given the same observation. Its
state (integrals, previous samples, whether it has been called) lives in one float64
array the kernel carries across calls. The reference is sampled once, before the run,
by the signal's own scalar arithmetic (``reference_table``), for every control period.

A controller of another type, or a subclass (it may compute differently), has no compiled
form: ``controller_part`` refuses it and the run stays in Python.
"""

from __future__ import annotations

from typing import Final

import numpy as np
from numba import njit

from wbc_mujoco.controllers.classic_wbc import IdealWbc, PidWbc
from wbc_mujoco.controllers.filters import FilterBank, Filtered
from wbc_mujoco.controllers.force_wbc import ForceWbc
from wbc_mujoco.controllers.force_wbc6 import N_LOOPS as N6
from wbc_mujoco.controllers.force_wbc6 import ForceWbc6
from wbc_mujoco.controllers.lqr import LqrOracle
from wbc_mujoco.controllers.rigid_pd import RigidPd
from wbc_mujoco.controllers.rigid_pd6 import RigidPd6
from wbc_mujoco.references import Constant, PiecewiseLinear, Ramp, Reference
from wbc_mujoco.sim.compiled.baselines import _lqr_oracle, _rigid_pd, _rigid_pd6, _run_bank, lqr_table
from wbc_mujoco.sim.compiled.parts import ObsLayout, Part, Refusal
from wbc_mujoco.sim.compiled.so3 import quat_exp, quat_log, quat_mul_conj

__all__ = [
    "FILTERED",
    "FORCE_WBC",
    "FORCE_WBC6",
    "IDEAL_WBC",
    "LQR_ORACLE",
    "PID_WBC",
    "RIGID_PD",
    "RIGID_PD6",
    "control",
    "controller_part",
    "lqr_table",
    "reference_table",
]

FORCE_WBC: Final = 0
IDEAL_WBC: Final = 1
PID_WBC: Final = 2
FORCE_WBC6: Final = 3
RIGID_PD: Final = 4
FILTERED: Final = 5  # filter banks on the positions and/or the command around an inner form
LQR_ORACLE: Final = 6  # full-state feedback on the ground truth the ORACLE reader appends
RIGID_PD6: Final = 7  # the rigid PD of a six-DOF bus, its attitude error on SO(3)


def _ramp(signal: Ramp, t: np.ndarray) -> np.ndarray:
    """Ramp.__call__'s scalar path (the one a controller takes each period), elementwise."""
    end = signal.start_s + signal.duration_s
    out = np.full(t.shape, float(signal.amplitude))
    moving = (t >= signal.start_s) & (t < end)
    if signal.duration_s != 0.0:
        out[moving] = signal.amplitude * ((t[moving] - signal.start_s) / signal.duration_s)
    out[t < signal.start_s] = 0.0
    return out


def reference_table(reference: Reference, n_periods: int, period_s: float) -> np.ndarray:
    """(n_periods, n_axes) r(k T), exactly as ``reference(k * T)`` gives it each period."""
    t = np.arange(n_periods) * period_s  # float(k) * T, as the loop's k * period_s
    columns = []
    for signal in reference.axes:
        if type(signal) is Ramp:
            columns.append(_ramp(signal, t))
        elif type(signal) is Constant:
            columns.append(np.full(t.shape, float(signal.value)))
        elif type(signal) is PiecewiseLinear:  # np.interp runs the same C loop for one x or many
            columns.append(np.interp(t, signal.times_s, signal.values))
        else:  # any other signal (a shaped one): its own scalar path, as Reference.__call__ calls it
            columns.append(np.array([float(signal(float(tk))) for tk in t]))
    return np.ascontiguousarray(np.column_stack(columns), dtype=np.float64).reshape(n_periods, len(reference.axes))


def _bank(bank: FilterBank | None, n: int) -> list[float]:
    """A filter bank as ``_run_bank`` takes it: ns, then A, B, C, D and S = (I - A)^-1 B
    (the steady state its first call starts from), row-major; ns = -1: no bank."""
    if bank is None:
        return [-1.0]
    f = bank.linear_form()
    ns = f.A.shape[0]
    if f.B.shape != (ns, n):
        raise Refusal(f"a filter bank of {f.B.shape[1]} axes on a {n}-axis loop")
    steady = np.linalg.solve(np.eye(ns) - f.A, f.B) if ns else np.zeros((0, n))
    return [float(ns), *f.A.ravel(), *f.B.ravel(), *f.C.ravel(), *f.D.ravel(), *steady.ravel()]


def _filtered(controller: Filtered, layout: ObsLayout) -> tuple[Part, np.ndarray, Reference, bool]:
    """Filtered(inner): f = [inner f size, inner state size, inner code, the two banks' sizes,
    the measurement bank, the command bank, inner f], i = inner i; the state is the inner's,
    then each bank's (initialised flag, xi)."""
    inner, state, reference, waves = controller_part(controller.inner, layout)
    if inner.code == FILTERED:
        raise Refusal("a filtered controller inside another has no compiled form")
    n = layout.n
    measurement, command = _bank(controller.measurement, n), _bank(controller.command, n)
    head = [float(inner.f.size), float(state.size), float(inner.code), float(len(measurement)), float(len(command))]
    f = np.concatenate([head, measurement, command, inner.f])
    banks = sum(1 + int(b[0]) for b in (measurement, command) if b[0] >= 0)  # a flag and xi each
    return Part.of(FILTERED, f, inner.i), np.concatenate([state, np.zeros(banks)]), reference, waves


def controller_part(controller: object, layout: ObsLayout) -> tuple[Part, np.ndarray, Reference, bool]:
    """(the compiled form, its initial state, the reference it follows, whether it has waves)."""
    n = layout.n
    if type(controller) is ForceWbc:
        g = controller.gains
        if len(g.k0) != n:
            raise Refusal(f"ForceWbc has {len(g.k0)} axes, the observation {n}")
        # the constants exactly as ForceWbc.__init__ derives them from its gains
        k0 = np.array(g.k0)
        inv_zc = 1.0 / np.array(g.zc)
        inv_z0 = 1.0 / np.array(g.z0) if g.use_interface else np.zeros(n)
        switches = [int(g.moment_axis == "bus_centre" and layout.moment_bus), int(g.thrust_moment_in_torque_integral)]
        switches.append(int(g.moment_axis == "design_com" and layout.moment_bus))
        if (switches[1] or switches[2]) and n != 3:
            raise Refusal("the thrust-moment and design-mass-centre variants of ForceWbc need the planar axes")
        state = np.zeros(3 * n + 2)  # int f_c, int f_0, f_0 previous, t previous, called
        f = np.concatenate([k0, inv_zc, inv_z0, controller._com_b])
        return Part.of(FORCE_WBC, f, switches), state, controller.reference, True
    if type(controller) is ForceWbc6:
        if n != N6 or layout.attitude is None or layout.nmoment != 3:
            raise Refusal(f"ForceWbc6 needs a six-DOF observation with an attitude, not {n} axes")
        # the constants exactly as ForceWbc6.__init__ holds them
        f = np.concatenate([controller._k0, controller._inv_zc, controller._inv_z0])
        state = np.zeros(3 * N6 + 2)  # int f_c, int f_0, f_0 previous, t previous, called
        return Part.of(FORCE_WBC6, f, [int(controller._bus_axis)]), state, controller.reference, True
    if type(controller) is IdealWbc:
        if n != 1:
            raise Refusal(f"IdealWbc is a 1-D chain controller, the observation has {n} axes")
        z = float(np.asarray(controller.impedance_ns_per_m, dtype=float).reshape(-1)[0])
        return Part.of(IDEAL_WBC, [z], []), np.zeros(4), controller.reference, False
    if type(controller) is PidWbc:
        z = np.asarray(controller.impedance_ns_per_m, dtype=float).reshape(-1)
        if z.size != n:
            raise Refusal(f"PidWbc has {z.size} axes, the observation {n}")
        gains = [np.asarray(g, dtype=float).reshape(-1) for g in controller.pid_gains]
        return Part.of(PID_WBC, np.concatenate([z, *gains]), []), np.zeros(8 * n), controller.reference, False
    if type(controller) is RigidPd:
        g = controller.gains
        if len(g.kp) != n:
            raise Refusal(f"RigidPd has {len(g.kp)} axes, the observation {n}")
        offset = controller.com_offset
        limit = controller._limit
        f = [*controller._kp, *controller._kd, controller._tau]
        f += [*(offset if offset is not None else (0.0, 0.0)), *(limit if limit is not None else np.zeros(n))]
        i = [int(offset is not None), int(limit is not None)]
        return Part.of(RIGID_PD, f, i), np.zeros(2 * n + 2), controller.reference, False
    if type(controller) is RigidPd6:
        if n != 6 or layout.attitude is None or layout.attitude.start != 24:
            raise Refusal(f"RigidPd6 needs a six-DOF observation with an attitude, not {n} axes")
        limit = controller._limit
        f = [*controller._kp, *controller._kd, controller._tau, 0.0, 0.0]
        f += [*(limit if limit is not None else np.zeros(n))]
        return Part.of(RIGID_PD6, f, [0, int(limit is not None)]), np.zeros(2 * n + 2), controller.reference, False
    if type(controller) is Filtered:
        return _filtered(controller, layout)
    if type(controller) is LqrOracle:
        m, nx = controller.gain.shape
        if layout.nstate != nx or m != n:
            raise Refusal(
                f"the LQR oracle needs {nx} ground-truth entries and {m} axes, the observation {layout.nstate}, {n}"
            )
        pairs = controller._pairs if controller._pairs is not None else np.zeros((0, 2), dtype=int)
        f = np.concatenate([controller.gain.ravel(), controller.command_target])
        i = [layout.state, nx, len(pairs), *pairs.ravel(), *controller._force_pair.ravel()]
        return Part.of(LQR_ORACLE, f, i), np.zeros(1), controller.reference, False
    raise Refusal(f"the controller {type(controller).__name__} has no compiled form")


@njit(nogil=True, cache=True)
def _integrate_loads(t, s, n, load, f0):  # type: ignore[no-untyped-def]
    """The force WBC's integrals (Eq. 14), its state s: int f_c [0, n), int f_0 [n, 2n), f_0
    previous [2n, 3n), t previous 3n, called 3n + 1; int f_c dt sums the applied load of
    each past period (zero-order hold), int f_0 dt is trapezoidal, both zero at the first call."""
    dt = t - s[3 * n]
    called = s[3 * n + 1] != 0.0
    for q in range(n):
        if called:
            s[q] += load[q] * dt
            s[n + q] += 0.5 * dt * (f0[q] + s[2 * n + q])
        else:
            s[q] = 0.0
            s[n + q] = 0.0
        s[2 * n + q] = f0[q]
    s[3 * n] = t
    s[3 * n + 1] = 1.0


@njit(nogil=True, cache=True)
def _wave_command(n, q0, r, f, s, u, waves):  # type: ignore[no-untyped-def]
    """b = (q0 - int f_c / Zc + int f_0 / Z0) / 2, c = r / 2 + b, u = k0 (c - q0) (Eqs. 12-14);
    f = k0, 1/Zc, 1/Z0 (n each); waves = a, b, c."""
    for q in range(n):
        b = 0.5 * (q0[q] - s[q] * f[n + q] + s[n + q] * f[2 * n + q])
        c = 0.5 * r[q] + b
        waves[q] = q0[q] - b
        waves[n + q] = b
        waves[2 * n + q] = c
        u[q] = f[q] * (c - q0[q])


@njit(nogil=True, cache=True)
def _force_wbc(t, obs, n, f, i, s, r, u, waves):  # type: ignore[no-untyped-def]
    """``ForceWbc.__call__`` on the planar or chain layout; f = k0, 1/Zc, 1/Z0, then the
    design mass centre (bus frame); i = M0 about the bus centre, the thrust moment in the
    torque integral, M0 about the design mass centre carried by the sensed pose."""
    bus_axis, thrust_moment, design = i[0], i[1], i[2]
    load, f0 = np.empty(n), np.empty(n)
    for q in range(n):
        f0[q] = obs[3 * n] if bus_axis and q == n - 1 else obs[2 * n + q]  # M0 about the bus centre
        load[q] = obs[n + q]
    if thrust_moment or design:  # ForceWbc.mass_centre: the sensor's, or the design point's
        c0, c1 = obs[3 * n + 1], obs[3 * n + 2]
        if design:
            cos, sin = np.cos(obs[2]), np.sin(obs[2])
            x, y = f[3 * n], f[3 * n + 1]
            c0, c1 = obs[0] + (cos * x - sin * y), obs[1] + (sin * x + cos * y)
        arm0, arm1 = obs[0] - c0, obs[1] - c1
        if design and not bus_axis:  # interface_load: M0 moved from the bus centre to it
            f0[2] = obs[3 * n] + arm0 * f0[1] - arm1 * f0[0]
        if thrust_moment:
            load[2] = load[2] + (arm0 * obs[n + 1] - arm1 * obs[n])
    _integrate_loads(t, s, n, load, f0)
    _wave_command(n, obs[:n], r, f, s, u, waves)


@njit(nogil=True, cache=True)
def _force_wbc6(t, obs, f, i, s, r, u, waves):  # type: ignore[no-untyped-def]
    """``ForceWbc6.__call__``; obs is the six-DOF layout (moment about the bus centre at
    18:21, the attitude quaternion at 24:28), s as in ``_force_wbc`` with n = 6."""
    n = 6
    f0 = np.empty(n)
    for q in range(n):
        f0[q] = obs[18 + q - 3] if i[0] and q >= 3 else obs[2 * n + q]  # M0 about the bus centre
    _integrate_loads(t, s, n, obs[n : 2 * n], f0)
    # the attitude in the chart of the reference: r + log(q q_ref*) (so3.attitude_error_world)
    rw, rx, ry, rz = quat_exp(r[3], r[4], r[5])
    ew, ex, ey, ez = quat_mul_conj(obs[24], obs[25], obs[26], obs[27], rw, rx, ry, rz)
    e0, e1, e2 = quat_log(ew, ex, ey, ez)
    q0 = np.empty(n)
    q0[0], q0[1], q0[2] = obs[0], obs[1], obs[2]
    q0[3], q0[4], q0[5] = r[3] + e0, r[4] + e1, r[5] + e2
    _wave_command(n, q0, r, f, s, u, waves)


@njit(nogil=True, cache=True)
def _wave_outer(t, obs, z, r, s):  # type: ignore[no-untyped-def]
    """c = r/2 + b, b = (x0 - int f0 dt / Z) / 2; s: int_f0, f0_prev, t_prev, called."""
    f0 = obs[2]
    if s[3] != 0.0:
        s[0] += 0.5 * (t - s[2]) * (f0 + s[1])
    else:
        s[0] = 0.0
    s[1] = f0
    s[2] = t
    s[3] = 1.0
    b = 0.5 * (obs[0] - s[0] / z)
    return 0.5 * r[0] + b


@njit(nogil=True, cache=True)
def _pid_wbc(t, obs, n, f, s, r, u):  # type: ignore[no-untyped-def]
    """``PidWbc.__call__`` per axis q: f = z, kp, ki, kd (n each); s[8q:8q+8]: the outer
    loop's int f0, f0 previous, t previous, called, then int e, e previous, t previous, called."""
    for q in range(n):
        z = f[q]
        sq = s[8 * q : 8 * q + 8]
        f0 = obs[2 * n + q]
        if sq[3] != 0.0:
            sq[0] += 0.5 * (t - sq[2]) * (f0 + sq[1])
        else:
            sq[0] = 0.0
        sq[1] = f0
        sq[2] = t
        sq[3] = 1.0
        b = 0.5 * (obs[q] - sq[0] / z)
        c = 0.5 * r[q] + b
        e = c - obs[q]
        if sq[7] != 0.0:
            dt = t - sq[6]
            sq[4] += e * dt
            de = (e - sq[5]) / dt
        else:
            sq[4] = 0.0
            de = 0.0
        sq[5] = e
        sq[6] = t
        sq[7] = 1.0
        u[q] = f[n + q] * e + f[2 * n + q] * sq[4] + f[3 * n + q] * de


@njit(nogil=True, cache=True)
def _inner(code, t, obs, n, f, i, s, r, u, waves):  # type: ignore[no-untyped-def]
    if code == FORCE_WBC:
        _force_wbc(t, obs, n, f, i, s, r, u, waves)
    elif code == FORCE_WBC6:
        _force_wbc6(t, obs, f, i, s, r, u, waves)
    elif code == IDEAL_WBC:
        u[0] = _wave_outer(t, obs, f[0], r, s)
    elif code == PID_WBC:
        _pid_wbc(t, obs, n, f, s, r, u)
    elif code == LQR_ORACLE:
        _lqr_oracle(obs, n, f, i, r, u)
    elif code == RIGID_PD6:
        _rigid_pd6(t, obs, f, i, s, r, u)
    else:
        _rigid_pd(t, obs, n, f, i, s, r, u)


@njit(nogil=True, cache=True)
def control(code, t, obs, n, f, i, s, r, u, waves):  # type: ignore[no-untyped-def]
    """The command u (n,) of controller ``code`` at time t; its state s is updated."""
    if code != FILTERED:
        _inner(code, t, obs, n, f, i, s, r, u, waves)
        return
    nf, ns, inner = int(f[0]), int(f[1]), int(f[2])
    msize, csize = int(f[3]), int(f[4])
    measurement, command = f[5 : 5 + msize], f[5 + msize : 5 + msize + csize]
    inner_f = f[5 + msize + csize : 5 + msize + csize + nf]
    seen = obs
    start = ns
    if measurement[0] >= 0:  # the positions the inner controller sees are filtered
        seen = obs.copy()
        _run_bank(measurement, s, start, obs[:n].copy(), seen[:n])
        start += 1 + int(measurement[0])
    _inner(inner, t, seen, n, inner_f, i, s[:ns], r, u, waves)
    if command[0] >= 0:
        _run_bank(command, s, start, u.copy(), u)
