"""A PD on the bus pose, tuned for the spacecraft as if it were rigid (the baseline that
ignores flexibility).

Per axis q (x, y, theta), with e = r - q the tracking error:

    u = Kp e + Kd e'          (force along x, y in N; torque about the bus centre in N m)

Tuning by pole placement for the rigid spacecraft of total mass M and inertia J about the
system mass centre: each axis is a double integrator m q'' = u (m = M, M, J), and the PD
puts the closed-loop poles at s = wn (-zeta +- j sqrt(1 - zeta^2)):

    m s^2 + Kd s + Kp = m (s^2 + 2 zeta wn s + wn^2)  =>  Kp = m wn^2,  Kd = 2 zeta wn m.

Discretisation. The derivative is that of the *error*, taken from the controller's own
state: a backward difference, optionally low-passed by a first-order filter of time
constant tau (backward Euler of s / (tau s + 1)):

    e'_k = (tau e'_(k-1) + e_k - e_(k-1)) / (tau + T)      (tau = 0: (e_k - e_(k-1)) / T)

so r' is obtained by differencing the Reference at the control instants, exactly as the
measurement is differenced: a body that follows r exactly sees e' = 0, and a ramp is
tracked with zero steady error (a type-2 loop). A step in r gives a one-period kick
Kd dr / T; shape or ramp the reference. The first call has no previous sample: e' = 0.
Why backward differences: they are causal, and the discrete loop's poles converge to
exp(s T) as T -> 0, the pole moving by ln(z)/T - s = delta1 T + O(T^2), where (tau = 0)

    delta1 = s (Kp / 2 + Kd s) / (2 m s + Kd)

(the hold lags by T/2 and the backward difference by another T/2). Tustin's rule on a
pure differentiator, 2/T (z - 1)/(z + 1), puts a pole at z = -1: an undamped oscillation
at the Nyquist rate that never decays, so its derivative does not converge.

Optional saturation clips each axis to +-max_command; ``linear_form`` is the unsaturated law.

A mass centre off the bus centre (an asymmetric spacecraft). The bus pose is what is
sensed, the force acts at the bus centre and the torque motor turns the bus; a force there
also turns the body about its mass centre. With the nominal mass centre at c (bus frame)
the PD works on the rigid body's own coordinates z = (p_bus + R(theta) c, theta), against
the same rigid motion of the reference, z_r = (r_xy + R(r_theta) c, r_theta), and commands
the force F and the torque about the mass centre tau_c it finds there, sent to the bus as

    (f_x, f_y, tau_bus) = (F_x, F_y, tau_c + a x F),   a = R(theta) c,

which cancels the moment of F about the mass centre: a rigid body then obeys M z'' = F,
J theta'' = tau_c exactly, the decoupled double integrators of the tuning. With c = 0
(symmetric spacecraft, the chain) z is the bus pose and nothing changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc_mujoco.config.checks import check_finite, check_non_negative, check_positive
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.errors import ParameterError, Problems, UsageError
from wbc_mujoco.references import Reference
from wbc_mujoco.sensing.observation import Observation

__all__ = ["RigidBody", "RigidPd", "RigidPdGains", "rigid_body_about_com"]


@dataclass(frozen=True)
class RigidBody:
    """The plant frozen rigid.

    Attributes:
        mass_kg: total mass M.
        inertia_kgm2: moment of inertia J about z through the system mass centre; None for
            a plant that only translates along x (the 1-D chain).
        com_offset_m: (x, y) of the mass centre relative to the bus centre, in the bus frame.
    """

    mass_kg: float
    inertia_kgm2: float | None = None
    com_offset_m: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_positive, "mass_kg", self.mass_kg)
        if self.inertia_kgm2 is not None:
            p.check(check_positive, "inertia_kgm2", self.inertia_kgm2)
        offset = tuple(self.com_offset_m)
        if len(offset) != 2:
            p.add(ParameterError("com_offset_m", list(offset), "must be an (x, y) pair in metres"))
        else:
            for i, v in enumerate(offset):
                p.check(check_finite, f"com_offset_m[{i}]", v)
        p.raise_if_any()
        object.__setattr__(self, "com_offset_m", (float(offset[0]), float(offset[1])))

    @property
    def axis_inertias(self) -> tuple[float, ...]:
        """(M, M, J) for x, y, theta; (M,) for a body that only moves along x."""
        if self.inertia_kgm2 is None:
            return (self.mass_kg,)
        return (self.mass_kg, self.mass_kg, self.inertia_kgm2)


def rigid_body_about_com(
    masses_kg: np.ndarray, positions_m: np.ndarray, inertias_kgm2: np.ndarray | None = None
) -> RigidBody:
    """M, J and the mass centre of rigidly joined bodies: J = sum(I_i + m_i |p_i - p_com|^2).

    Args:
        masses_kg: (N,) masses.
        positions_m: (N, 2) their centres in the plane, relative to the bus centre (the
            mass centre is reported relative to the origin of these positions).
        inertias_kgm2: (N,) their own inertias about their centres (default 0: point masses).
    """
    m = np.asarray(masses_kg, dtype=float)
    p = np.asarray(positions_m, dtype=float).reshape(len(m), 2)
    own = np.zeros_like(m) if inertias_kgm2 is None else np.asarray(inertias_kgm2, dtype=float)
    com = (m[:, None] * p).sum(axis=0) / m.sum()
    inertia = float((own + m * ((p - com) ** 2).sum(axis=1)).sum())
    return RigidBody(float(m.sum()), inertia, (float(com[0]), float(com[1])))


def _per_axis(name: str, value: float | Sequence[float], n: int) -> tuple[float, ...]:
    values = (value,) * n if isinstance(value, (int, float)) else tuple(value)
    if len(values) != n:
        raise ParameterError(name, list(values), f"needs one value per axis ({n})")
    return tuple(float(v) for v in values)


@dataclass(frozen=True)
class RigidPdGains:
    """PD gains per axis.

    Attributes:
        kp: stiffness per axis (N/m; N m/rad for theta).
        kd: damping per axis (N s/m; N m s/rad).
        derivative_filter_s: tau of the derivative's first-order low-pass (0: none).
        max_command: per-axis limit |u_i| <= max_command[i] (N; N m), or None for none.
    """

    kp: tuple[float, ...]
    kd: tuple[float, ...]
    derivative_filter_s: float = 0.0
    max_command: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        p = Problems()
        n = len(self.kp)
        for name in ("kp", "kd") + (("max_command",) if self.max_command is not None else ()):
            values = p.attempt(_per_axis, name, getattr(self, name), n)
            if values is not None:
                object.__setattr__(self, name, values)
                for i, v in enumerate(values):
                    p.check(check_non_negative if name == "kd" else check_positive, f"{name}[{i}]", v)
        p.check(check_non_negative, "derivative_filter_s", self.derivative_filter_s)
        p.raise_if_any()

    @classmethod
    def pole_placement(
        cls,
        body: RigidBody,
        natural_frequency_rad_s: float | Sequence[float],
        damping_ratio: float | Sequence[float] = 0.7,
        **kwargs: object,
    ) -> RigidPdGains:
        """Kp = m wn^2, Kd = 2 zeta wn m per axis, m = (M, M, J): poles wn (-zeta +- j sqrt(1 - zeta^2))."""
        p = Problems()
        n = len(body.axis_inertias)
        wn = p.attempt(_per_axis, "natural_frequency_rad_s", natural_frequency_rad_s, n)
        zeta = p.attempt(_per_axis, "damping_ratio", damping_ratio, n)
        for i in range(n):
            if wn is not None:
                p.check(check_positive, f"natural_frequency_rad_s[{i}]", wn[i])
            if zeta is not None:
                p.check(check_positive, f"damping_ratio[{i}]", zeta[i])
        p.raise_if_any()
        assert wn is not None and zeta is not None
        m = body.axis_inertias
        kp = tuple(m[i] * wn[i] ** 2 for i in range(n))
        kd = tuple(2.0 * zeta[i] * wn[i] * m[i] for i in range(n))
        return cls(kp=kp, kd=kd, **kwargs)  # type: ignore[arg-type]


def _rotate(theta: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(B, 2) R(theta) c for (B,) angles and a fixed (2,) vector."""
    cos, sin = np.cos(theta), np.sin(theta)
    return np.stack([cos * c[0] - sin * c[1], sin * c[0] + cos * c[1]], axis=-1)


class RigidPd:
    """The rigid-body PD; batch-first, it never touches MuJoCo.

    Reads ``obs.position`` (B, n) only; returns the (B, n) force/torque command.

    Args:
        gains: the PD gains per axis.
        reference: one signal per axis (bus coordinates).
        com_offset_m: the nominal mass centre relative to the bus centre, bus frame (3 axes
            only); the PD then works about it (module docstring). None or (0, 0): none.
    """

    def __init__(self, gains: RigidPdGains, reference: Reference, com_offset_m: Sequence[float] | None = None) -> None:
        if len(reference.axes) != len(gains.kp):
            raise ParameterError("reference", len(reference.axes), f"needs one signal per axis ({len(gains.kp)})")
        offset = None if com_offset_m is None else np.asarray(com_offset_m, dtype=float)
        if offset is not None and not np.any(offset):
            offset = None
        if offset is not None and (len(gains.kp) != 3 or offset.shape != (2,)):
            raise ParameterError("com_offset_m", list(offset), "an (x, y) offset, for the three planar axes only")
        self.gains = gains
        self.reference = reference
        self.com_offset = offset
        self._kp = np.array(gains.kp)
        self._kd = np.array(gains.kd)
        self._tau = float(gains.derivative_filter_s)
        self._limit = None if gains.max_command is None else np.array(gains.max_command)
        self.reset()

    def reset(self) -> None:
        """Forget all history; the next call is the first sample of a new run."""
        self._e_prev: np.ndarray | None = None
        self._rate: np.ndarray | None = None
        self._t_prev = 0.0

    def _about_com(self, q: np.ndarray) -> np.ndarray:
        """(B, 3) z = (p + R(theta) c, theta) of (B, 3) bus poses."""
        assert self.com_offset is not None
        z = q.copy()
        z[:, :2] += _rotate(q[:, 2], self.com_offset)
        return z

    def error(self, t: float, obs: Observation) -> np.ndarray:
        """(B, n) the tracking error e = r - q (about the mass centre where one is set)."""
        r = self.reference(t)[None, :]
        if self.com_offset is None:
            return r - obs.position
        return self._about_com(r) - self._about_com(obs.position)

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        e = self.error(t, obs)
        if self._e_prev is None or self._rate is None:
            self._rate = np.zeros_like(e)
        else:
            dt = t - self._t_prev
            self._rate = (self._tau * self._rate + (e - self._e_prev)) / (self._tau + dt)
        self._e_prev = e
        self._t_prev = t
        u = self._kp * e + self._kd * self._rate
        if self.com_offset is not None:  # tau_bus = tau_c + a x F: no moment of F about the mass centre
            arm = _rotate(obs.position[:, 2], self.com_offset)
            u[:, 2] += arm[:, 0] * u[:, 1] - arm[:, 1] * u[:, 0]
        return u if self._limit is None else np.clip(u, -self._limit, self._limit)

    def _maps(self, at: Observation | None) -> tuple[np.ndarray, np.ndarray]:
        """(T_in, T_out): dz = T_in dq and du = T_out dv at the operating point (identities
        without a mass-centre offset). F = 0 there, so the arm's own variation drops out."""
        n = len(self.gains.kp)
        t_in, t_out = np.eye(n), np.eye(n)
        if self.com_offset is None:
            return t_in, t_out
        if at is None:
            raise UsageError("a PD about an offset mass centre needs the operating point (at=...)")
        theta = float(at.position[0, 2])
        cx, cy = self.com_offset
        t_in[0, 2] = -math.sin(theta) * cx - math.cos(theta) * cy  # d(R(theta) c)/d theta
        t_in[1, 2] = math.cos(theta) * cx - math.sin(theta) * cy
        arm = _rotate(np.array([theta]), self.com_offset)[0]
        t_out[2, 0], t_out[2, 1] = -arm[1], arm[0]
        return t_in, t_out

    def linear_form(self, period_s: float, layout: Layout, at: Observation | None = None) -> LinearForm:
        """State (z_k, z'_k) per axis, reference dropped (e = -z, z = T_in q):

        z'_k = (tau z'_(k-1) + z_k - z_(k-1)) / (tau + T),  u_k = T_out (-Kp z_k - Kd z'_k).
        """
        check_positive("period_s", period_s)
        n = len(self.gains.kp)
        g = 1.0 / (self._tau + period_s)
        A, Bz = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, n))
        Cz, Dz = np.zeros((n, 2 * n)), np.zeros((n, n))
        for i in range(n):
            q, v = 2 * i, 2 * i + 1
            Bz[q, i] = 1.0  # xi[q]_k = z_k
            A[v, v] = self._tau * g
            A[v, q] = -g
            Bz[v, i] = g
            Cz[i, v] = -self._kd[i]
            Dz[i, i] = -self._kp[i]
        t_in, t_out = self._maps(at)
        pos = [layout.position(i) for i in range(n)]
        B, D = np.zeros((2 * n, layout.size)), np.zeros((n, layout.size))
        B[:, pos] = Bz @ t_in
        D[:, pos] = t_out @ Dz @ t_in
        return LinearForm(A, B, t_out @ Cz, D)
