"""Second-order low-pass and notch filters, discretised by Tustin's rule with prewarping,
in the state-space form of ``linear.LinearForm`` so that a filtered controller has one too.

Continuous sections, H(s) = (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0):

    low-pass  wc^2 / (s^2 + 2 zeta wc s + wc^2)                      (DC gain 1)
    notch     (s^2 + 2 zeta_z w s + w^2) / (s^2 + 2 zeta_p w s + w^2)  (DC gain 1; at w the
              gain is zeta_z / zeta_p, 0 for zeta_z = 0; zeta_p sets the width, about
              2 zeta_p w between the -3 dB points when zeta_z = 0)

Tustin with prewarping at wp substitutes s = c (z - 1)/(z + 1), c = wp / tan(wp T / 2). On
the unit circle (z - 1)/(z + 1) = j tan(w T / 2), so the discrete response at w is the
continuous one at c tan(w T / 2): exactly equal at w = wp (and at w = 0: DC gains agree).
Plain Tustin (c = 2 / T) moves a notch at w to (2 / T) arctan(w T / 2).

Each section runs as xi_k = A xi_(k-1) + B u_k, y_k = C xi_k + D u_k with xi_k = (w_k,
w_(k-1)) of the direct form w_k = u_k - a1 w_(k-1) - a2 w_(k-2), y_k = b0 w_k + b1 w_(k-1)
+ b2 w_(k-2); w_(k-2) is eliminated through the recursion, which needs a2 != 0 (a2 is the
product of the discrete poles: 0 only if the filter has a real pole at exactly -c).
A bank starts at the steady state of its first input (output = input: DC gain 1), so a
measurement filter does not kick the loop at t = 0.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wbc_mujoco.config.checks import check_non_negative, check_positive
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.sensing.observation import Observation

__all__ = [
    "ContinuousBiquad",
    "DiscreteBiquad",
    "FilterBank",
    "Filtered",
    "low_pass",
    "notch",
    "positions_only",
    "series",
    "tustin",
]

MIN_POLE_PRODUCT = 1e-9  # |a2| below this: a pole at z = 0, no (w_k, w_(k-1)) realisation


@dataclass(frozen=True)
class ContinuousBiquad:
    """H(s) = (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0); num = (b2, b1, b0), den = (a2, a1, a0)."""

    num: tuple[float, float, float]
    den: tuple[float, float, float]

    def response(self, w_rad_s: np.ndarray | float) -> np.ndarray:
        """H(j w), complex, for angular frequencies w (rad/s)."""
        s = 1j * np.asarray(w_rad_s, dtype=float)
        return np.polyval(self.num, s) / np.polyval(self.den, s)


def low_pass(corner_rad_s: float, damping_ratio: float = math.sqrt(0.5)) -> ContinuousBiquad:
    """wc^2 / (s^2 + 2 zeta wc s + wc^2); zeta = 1/sqrt(2) is Butterworth (-3 dB at wc)."""
    p = Problems()
    p.check(check_positive, "corner_rad_s", corner_rad_s)
    p.check(check_positive, "damping_ratio", damping_ratio)
    p.raise_if_any()
    w = float(corner_rad_s)
    return ContinuousBiquad((0.0, 0.0, w * w), (1.0, 2.0 * damping_ratio * w, w * w))


def notch(frequency_rad_s: float, pole_damping: float = 0.2, zero_damping: float = 0.0) -> ContinuousBiquad:
    """(s^2 + 2 zeta_z w s + w^2) / (s^2 + 2 zeta_p w s + w^2): gain zeta_z / zeta_p at w."""
    p = Problems()
    p.check(check_positive, "frequency_rad_s", frequency_rad_s)
    p.check(check_positive, "pole_damping", pole_damping)
    p.check(check_non_negative, "zero_damping", zero_damping)
    p.raise_if_any()
    w = float(frequency_rad_s)
    return ContinuousBiquad((1.0, 2.0 * zero_damping * w, w * w), (1.0, 2.0 * pole_damping * w, w * w))


@dataclass(frozen=True)
class DiscreteBiquad:
    """H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) at sample period period_s."""

    b: tuple[float, float, float]
    a: tuple[float, float]
    period_s: float

    def response(self, w_rad_s: np.ndarray | float) -> np.ndarray:
        """H(e^(j w T)), complex."""
        zi = np.exp(-1j * np.asarray(w_rad_s, dtype=float) * self.period_s)
        b0, b1, b2 = self.b
        a1, a2 = self.a
        return (b0 + b1 * zi + b2 * zi**2) / (1.0 + a1 * zi + a2 * zi**2)

    def state_space(self) -> LinearForm:
        """(A, B, C, D) of xi_k = A xi_(k-1) + B u_k, y_k = C xi_k + D u_k, xi = (w_k, w_(k-1))."""
        b0, b1, b2 = self.b
        a1, a2 = self.a
        if abs(a2) < MIN_POLE_PRODUCT:
            raise ParameterError("period_s", self.period_s, "too long for this filter (a discrete pole at z = 0)")
        A = np.array([[-a1, -a2], [1.0, 0.0]])
        B = np.array([[1.0], [0.0]])
        C = np.array([[b0 - b2 / a2, b1 - a1 * b2 / a2]])
        D = np.array([[b2 / a2]])
        return LinearForm(A, B, C, D)


def tustin(section: ContinuousBiquad, period_s: float, prewarp_rad_s: float | None) -> DiscreteBiquad:
    """Tustin's rule s = c (z - 1)/(z + 1), c = wp / tan(wp T/2) (None: plain, c = 2 / T).

    Raises:
        ParameterError: period not > 0, or wp not in (0, pi / T) (above Nyquist).
    """
    check_positive("period_s", period_s)
    if prewarp_rad_s is None:
        c = 2.0 / period_s
    else:
        check_positive("prewarp_rad_s", prewarp_rad_s)
        if prewarp_rad_s * period_s / 2 >= math.pi / 2:
            raise ParameterError(
                "prewarp_rad_s", prewarp_rad_s, f"must be below Nyquist, pi / T = {math.pi / period_s:g}"
            )
        c = prewarp_rad_s / math.tan(prewarp_rad_s * period_s / 2)

    def z_poly(p: tuple[float, float, float]) -> tuple[float, float, float]:
        # p2 c^2 (z-1)^2 + p1 c (z-1)(z+1) + p0 (z+1)^2, coefficients of z^2, z, 1
        p2, p1, p0 = p
        return (p2 * c * c + p1 * c + p0, 2.0 * (p0 - p2 * c * c), p2 * c * c - p1 * c + p0)

    n, d = z_poly(section.num), z_poly(section.den)
    return DiscreteBiquad((n[0] / d[0], n[1] / d[0], n[2] / d[0]), (d[1] / d[0], d[2] / d[0]), float(period_s))


def series(first: LinearForm, second: LinearForm) -> LinearForm:
    """The form of ``second`` fed by the output of ``first`` (states: first's, then second's).

    xi1_k = A1 xi1_(k-1) + B1 y_k, w_k = C1 xi1_k + D1 y_k, xi2_k = A2 xi2_(k-1) + B2 w_k,
    u_k = C2 xi2_k + D2 w_k; substituting w_k gives the block form below.
    """
    A1, B1, C1, D1 = first.A, first.B, first.C, first.D
    A2, B2, C2, D2 = second.A, second.B, second.C, second.D
    A = np.block([[A1, np.zeros((A1.shape[0], A2.shape[1]))], [B2 @ C1 @ A1, A2]])
    B = np.vstack([B1, B2 @ (C1 @ B1 + D1)])
    C = np.hstack([D2 @ C1, C2])
    return LinearForm(A, B, C, D2 @ D1)


def positions_only(form: LinearForm, layout: Layout) -> LinearForm:
    """An (n -> n) form applied to the positions of a measurement vector, the rest passed on."""
    pos = [layout.position(i) for i in range(layout.n)]
    B = np.zeros((form.A.shape[0], layout.size))
    B[:, pos] = form.B
    C = np.zeros((layout.size, form.A.shape[0]))
    C[pos, :] = form.C
    D = np.eye(layout.size)
    D[np.ix_(pos, pos)] = form.D
    return LinearForm(form.A.copy(), B, C, D)


class FilterBank:
    """One cascade of discrete sections per axis, run on (B, n) arrays.

    Args:
        sections: per axis, the sections in the order the signal meets them (empty: pass-through).
    """

    def __init__(self, sections: Sequence[Sequence[DiscreteBiquad]]) -> None:
        periods = {s.period_s for axis in sections for s in axis}
        if len(periods) > 1:
            raise ParameterError("sections", sorted(periods), "must share one sample period")
        self.period_s: float | None = periods.pop() if periods else None
        self.sections = tuple(tuple(axis) for axis in sections)
        self._form = self._build()
        self.reset()

    def _build(self) -> LinearForm:
        n = len(self.sections)
        forms = []
        for axis in self.sections:
            f = LinearForm(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.eye(1))
            for s in axis:
                f = series(f, s.state_space())
            forms.append(f)
        ns = [f.A.shape[0] for f in forms]
        A, B, C, D = np.zeros((sum(ns), sum(ns))), np.zeros((sum(ns), n)), np.zeros((n, sum(ns))), np.zeros((n, n))
        start = 0
        for i, (f, k) in enumerate(zip(forms, ns, strict=True)):
            block = slice(start, start + k)
            A[block, block], B[block, i], C[i, block], D[i, i] = f.A, f.B[:, 0], f.C[0], f.D[0, 0]
            start += k
        return LinearForm(A, B, C, D)

    def linear_form(self) -> LinearForm:
        """The bank as one (n -> n) form."""
        return self._form

    def reset(self) -> None:
        self._xi: np.ndarray | None = None

    def __call__(self, u: np.ndarray) -> np.ndarray:
        """(B, n) filtered signal; the first call starts from the steady state of its input."""
        f = self._form
        if self._xi is None:  # xi = A xi + B u for constant u: xi = (I - A)^-1 B u
            self._xi = np.linalg.solve(np.eye(f.A.shape[0]) - f.A, f.B @ u.T).T
        self._xi = self._xi @ f.A.T + u @ f.B.T
        return self._xi @ f.C.T + u @ f.D.T


class Filtered:
    """A controller with filters on its position measurement and/or on its command.

    Args:
        inner: the controller (e.g. ``RigidPd``); its linear form, if any, is extended.
        measurement: filters the (B, n) positions it sees, or None.
        command: filters the (B, n) command it returns, or None.
    """

    def __init__(self, inner: Any, measurement: FilterBank | None = None, command: FilterBank | None = None) -> None:
        self.inner, self.measurement, self.command = inner, measurement, command

    def reset(self) -> None:
        self.inner.reset()
        for bank in (self.measurement, self.command):
            if bank is not None:
                bank.reset()

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        if self.measurement is not None:
            obs = dataclasses.replace(obs, position=self.measurement(obs.position))
        u = self.inner(t, obs)
        return u if self.command is None else self.command(u)

    def linear_form(self, period_s: float, layout: Layout, at: Observation | None = None) -> LinearForm:
        """series(measurement on positions, inner, command); the filters' period must be period_s."""
        for name, bank in (("measurement", self.measurement), ("command", self.command)):
            if bank is not None and bank.period_s is not None and not math.isclose(bank.period_s, period_s):
                raise ParameterError(f"{name}.period_s", bank.period_s, f"must equal the control period {period_s:g}")
        form = self.inner.linear_form(period_s, layout, at)
        if self.measurement is not None:
            form = series(positions_only(self.measurement.linear_form(), layout), form)
        if self.command is not None:
            form = series(form, self.command.linear_form())
        return form
