"""Classic (motion-controls-motion) WBC of Sec. 1 and 2.1, for a 1-D chain, and its
per-axis form for the planar spacecraft (the Sec. 2.2 idea in 2-D).

The outer loop is the same in both controllers (Eqs. 3 and 8), one per axis q:

    c = r/2 + b,   b = 1/2 (q0 - (1/Z) int f0 dt),   Z = sqrt(k1 m1) (chain)

(for the spacecraft: Z per axis from the design lattice, f0 and M0 the sensed interface
load, M0 about the system mass centre, as the force WBC reads them).

* ``IdealWbc`` (Fig. 1 with an ideal actuator): the command *is* the actuator position,
  x0 = c; the runner places a kinematic (mocap) actuator there.
* ``PidWbc`` (Fig. 3): an actuator of mass m0 is driven by a PID position sub-controller,
  f = Kp e + Ki int e dt + Kd de/dt with e = c - x0, discretised with a backward-Euler
  integral and a backward-difference derivative; on the spacecraft one PID per axis drives
  the bus (m0, m0, I0) towards c.

x0 in b is the measured actuator position at the same instant; for the ideal actuator that
is where it was placed one control period earlier (the explicit form of x0 = c).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc_mujoco.config.checks import check_non_negative, check_positive
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Reference
from wbc_mujoco.sensing.observation import Observation

__all__ = ["IdealWbc", "PidGains", "PidWbc"]

TRIPLE_POLE_KP: float = 3.0  # (s + w)^3 = s^3 + 3 w s^2 + 3 w^2 s + w^3
TRIPLE_POLE_KI: float = 1.0
TRIPLE_POLE_KD: float = 3.0


@dataclass(frozen=True)
class PidGains:
    """Gains of the PID sub-controller (N/m, N/(m s), N s/m)."""

    kp: float
    ki: float
    kd: float

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            check_non_negative(name, getattr(self, name))

    @classmethod
    def triple_pole(cls, mass_kg: float, omega_rad_s: float) -> PidGains:
        """Closed-loop triple pole at -omega for a free mass: Kp = 3 m w^2, Ki = m w^3, Kd = 3 m w."""
        check_positive("tuning_mass_kg", mass_kg)
        check_positive("omega_rad_s", omega_rad_s)
        return cls(
            kp=TRIPLE_POLE_KP * mass_kg * omega_rad_s**2,
            ki=TRIPLE_POLE_KI * mass_kg * omega_rad_s**3,
            kd=TRIPLE_POLE_KD * mass_kg * omega_rad_s,
        )


def _per_axis(values: float | Sequence[float], n: int, name: str) -> np.ndarray:
    out = np.array([values] * n if isinstance(values, (int, float)) else list(values), dtype=float)
    if out.shape != (n,):
        raise ParameterError(name, list(out), f"needs one value per reference axis ({n})")
    return out


class _WaveOuterLoop:
    """State and update of b = 1/2 (q0 - int f0 dt / Z) per axis (trapezoidal integral)."""

    def __init__(self, impedance: float | Sequence[float], reference: Reference) -> None:
        z = _per_axis(impedance, len(reference.axes), "z_ns_per_m")
        for i, v in enumerate(z):
            check_positive(f"z_ns_per_m[{i}]" if z.size > 1 else "z_ns_per_m", float(v))
        self.impedance = z
        self.reference = reference
        self._t_prev = 0.0
        self.int_f0: np.ndarray | None = None
        self._f0_prev: np.ndarray | None = None

    def reset(self) -> None:
        self.int_f0 = None
        self._f0_prev = None
        self._t_prev = 0.0

    def wave_command(self, t: float, obs: Observation) -> np.ndarray:
        """c = r/2 + b, (B, n)."""
        f0 = obs.interface
        if self.int_f0 is None or self._f0_prev is None:
            self.int_f0 = np.zeros_like(f0)
        else:
            self.int_f0 += 0.5 * (t - self._t_prev) * (f0 + self._f0_prev)
        self._f0_prev = f0.copy()
        self._t_prev = t
        b = 0.5 * (obs.position - self.int_f0 / self.impedance)
        return 0.5 * self.reference(t) + b


class IdealWbc:
    """Classic WBC with an ideal position actuator (a 1-D chain): returns x0 = c (m)."""

    def __init__(self, impedance_ns_per_m: float, reference: Reference) -> None:
        if len(reference.axes) != 1:
            raise ParameterError("reference", len(reference.axes), "a 1-D chain takes one reference axis (x)")
        self._outer = _WaveOuterLoop(impedance_ns_per_m, reference)
        self.reference = reference

    @property
    def int_f0(self) -> np.ndarray | None:
        return self._outer.int_f0

    @property
    def impedance_ns_per_m(self) -> float:
        """Z of the outer wave loop (N s/m)."""
        return self._outer.impedance

    def reset(self) -> None:
        self._outer.reset()

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        return self._outer.wave_command(t, obs)

    def linear_form(self, period_s: float, layout: Layout, at: Observation | None = None) -> LinearForm:
        """State (I0, f0_prev); u = x0/2 - I0/(2Z) (+ r/2)."""
        A = np.array([[1.0, 0.5 * period_s], [0.0, 0.0]])
        B = np.zeros((2, layout.size))
        B[0, layout.interface(0)] = 0.5 * period_s
        B[1, layout.interface(0)] = 1.0
        C = np.array([[-0.5 / self._outer.impedance[0], 0.0]])
        D = np.zeros((1, layout.size))
        D[0, layout.position(0)] = 0.5
        return LinearForm(A, B, C, D)


class PidWbc:
    """Classic WBC whose actuator (the chain's m0, or the bus per axis) follows c through a
    PID sub-controller (N; N m for theta).

    Args:
        impedance_ns_per_m: Z, one for all axes or one per axis.
        pid: the PID gains, one for all axes or one per axis.
        reference: one signal per axis.
    """

    def __init__(
        self, impedance_ns_per_m: float | Sequence[float], pid: PidGains | Sequence[PidGains], reference: Reference
    ) -> None:
        self._outer = _WaveOuterLoop(impedance_ns_per_m, reference)
        n = len(reference.axes)
        pids = (pid,) * n if isinstance(pid, PidGains) else tuple(pid)
        if len(pids) != n:
            raise ParameterError("pid", len(pids), f"needs one PID per reference axis ({n})")
        self.pid = pid
        self._kp = np.array([g.kp for g in pids])
        self._ki = np.array([g.ki for g in pids])
        self._kd = np.array([g.kd for g in pids])
        self.reference = reference
        self.reset()

    @property
    def int_f0(self) -> np.ndarray | None:
        return self._outer.int_f0

    @property
    def impedance_ns_per_m(self) -> float:
        """Z of the outer wave loop (N s/m)."""
        return self._outer.impedance

    @property
    def pid_gains(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(kp, ki, kd), each (n,): the PID of each axis."""
        return self._kp, self._ki, self._kd

    def reset(self) -> None:
        self._outer.reset()
        self._int_e: np.ndarray | None = None
        self._e_prev: np.ndarray | None = None
        self._t_prev = 0.0

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        c = self._outer.wave_command(t, obs)
        e = c - obs.position
        if self._int_e is None or self._e_prev is None:
            self._int_e = np.zeros_like(e)
            de = np.zeros_like(e)
        else:
            dt = t - self._t_prev
            self._int_e += e * dt
            de = (e - self._e_prev) / dt
        self._e_prev = e
        self._t_prev = t
        return self._kp * e + self._ki * self._int_e + self._kd * de

    def linear_form(self, period_s: float, layout: Layout, at: Observation | None = None) -> LinearForm:
        """Per axis the state (I0, f0_prev, int e, e, e_prev) at step k, e = -q0/2 - I0/(2Z) (+ r/2)."""
        dt, n = period_s, len(self._kp)
        A, B = np.zeros((5 * n, 5 * n)), np.zeros((5 * n, layout.size))
        C = np.zeros((n, 5 * n))
        for i in range(n):
            z = self._outer.impedance[i]
            q0, f0 = layout.position(i), layout.interface(i)
            i0, fp, ie, e, ep = (5 * i + j for j in range(5))
            # I0_k = I0_(k-1) + dt/2 (f0_(k-1) + f0_k); f0_prev_k = f0_k
            A[i0, i0], A[i0, fp], B[i0, f0] = 1.0, 0.5 * dt, 0.5 * dt
            B[fp, f0] = 1.0
            # e_k = -q0_k / 2 - I0_k / (2 Z), with I0_k from the row above
            A[e] = -0.5 / z * A[i0]
            B[e] = -0.5 / z * B[i0]
            B[e, q0] += -0.5
            # int e_k = int e_(k-1) + dt e_k;  e_prev_k = e_(k-1)
            A[ie] = dt * A[e]
            A[ie, ie] += 1.0
            B[ie] = dt * B[e]
            A[ep, e] = 1.0
            kp, ki, kd = self._kp[i], self._ki[i], self._kd[i]
            C[i, ie], C[i, e], C[i, ep] = ki, kp + kd / dt, -kd / dt
        return LinearForm(A, B, C, np.zeros((n, layout.size)))
