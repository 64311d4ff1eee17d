"""Input shapers (Singer & Seering 1990): ZV, ZVD, EI, their cascades, and shaped references.

A shaper is a train of impulses A_i at t_i (sum A_i = 1). Convolved with a reference it
gives r_s(t) = sum_i A_i r(t - t_i), which ends max(t_i) later at the same final value.
For a mode of natural frequency w and damping ratio zeta (w_d = w sqrt(1 - zeta^2)) the
residual vibration after the last impulse is (Singer & Seering's normalisation: the
amplitude at t_N over the amplitude an unshaped input starts at t = 0)

    V(w, zeta) = e^(-zeta w t_N) | sum_i A_i e^(zeta w t_i) e^(j w_d t_i) |;

V e^(zeta w t_N) compares with the unshaped input's vibration at the same time instead.

Designs, for a mode (wn, zeta) with damped period T_d = 2 pi / (wn sqrt(1 - zeta^2)) and
K = exp(-zeta pi / sqrt(1 - zeta^2)):

    ZV   A = [1, K] / (1 + K),             t = [0, T_d / 2]
    ZVD  A = [1, 2 K, K^2] / (1 + K)^2,    t = [0, T_d / 2, T_d]      (= ZV convolved with itself)
    EI   A = [(1 + V), 2 (1 - V), (1 + V)] / 4,  t = [0, T / 2, T]   (undamped, T = 2 pi / wn)

Undamped, tuned to wn and used on a mode at w: ZV leaves |cos(pi w / (2 wn))|, ZVD its square;
EI leaves V at wn and at most V over w / wn in [1 - d, 1 + d], d = 1 - arccos((3V - 1)/(1 + V)) / pi
(about 0.2 for V = 0.05), since its residual is |(1 + V)/2 cos(pi w / wn) + (1 - V)/2|.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc_mujoco.config.checks import check_non_negative, check_positive
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.references import Reference, Signal

__all__ = ["ShapedSignal", "Shaper", "cascade", "ei", "shape_reference", "zv", "zvd"]

SUM_TOL = 1e-9  # sum A_i = 1 to round-off: otherwise the shaped reference ends elsewhere
MERGE_TOL_S = 1e-12  # impulses of a cascade closer than this are one impulse


@dataclass(frozen=True)
class Shaper:
    """Impulses ``amplitudes`` at ``times_s`` (non-decreasing, from 0; amplitudes sum to 1)."""

    amplitudes: tuple[float, ...]
    times_s: tuple[float, ...]

    def __post_init__(self) -> None:
        p = Problems()
        amps, times = tuple(float(a) for a in self.amplitudes), tuple(float(t) for t in self.times_s)
        if not amps or len(amps) != len(times):
            p.add(ParameterError("times_s", list(times), f"needs one time per amplitude ({len(amps)})"))
        for i, t in enumerate(times):
            p.check(check_non_negative, f"times_s[{i}]", t)
        if any(b < a for a, b in zip(times, times[1:], strict=False)):
            p.add(ParameterError("times_s", list(times), "must be non-decreasing"))
        if not all(math.isfinite(a) for a in amps) or abs(sum(amps) - 1.0) > SUM_TOL:
            p.add(ParameterError("amplitudes", list(amps), "must be finite and sum to 1"))
        p.raise_if_any()
        object.__setattr__(self, "amplitudes", amps)
        object.__setattr__(self, "times_s", times)

    @property
    def duration_s(self) -> float:
        """The delay it adds: the time of its last impulse."""
        return self.times_s[-1]

    def residual(self, w_rad_s: np.ndarray | float, damping_ratio: float = 0.0) -> np.ndarray:
        """V(w, zeta): residual amplitude of a mode at w after the last impulse, over the amplitude
        the unshaped input starts (Singer & Seering); undamped, simply shaped over unshaped."""
        w = np.asarray(w_rad_s, dtype=float)[..., None]
        a, t = np.array(self.amplitudes), np.array(self.times_s)
        sigma, wd = damping_ratio * w, w * math.sqrt(1.0 - damping_ratio**2)
        phasors = a * np.exp(sigma * (t - t[-1])) * np.exp(1j * wd * t)
        return np.abs(phasors.sum(axis=-1))


def _mode(frequency_rad_s: float, damping_ratio: float) -> tuple[float, float]:
    """(T_d, K) of a mode; checks 0 <= zeta < 1."""
    p = Problems()
    p.check(check_positive, "frequency_rad_s", frequency_rad_s)
    if p.check(check_non_negative, "damping_ratio", damping_ratio) and damping_ratio >= 1.0:
        p.add(ParameterError("damping_ratio", damping_ratio, "must be below 1 (an underdamped mode)"))
    p.raise_if_any()
    root = math.sqrt(1.0 - damping_ratio**2)
    return 2.0 * math.pi / (frequency_rad_s * root), math.exp(-damping_ratio * math.pi / root)


def zv(frequency_rad_s: float, damping_ratio: float = 0.0) -> Shaper:
    """Zero-vibration shaper: two impulses half a damped period apart."""
    td, k = _mode(frequency_rad_s, damping_ratio)
    return Shaper((1.0 / (1.0 + k), k / (1.0 + k)), (0.0, td / 2.0))


def zvd(frequency_rad_s: float, damping_ratio: float = 0.0) -> Shaper:
    """Zero-vibration-and-derivative shaper: three impulses over one damped period."""
    td, k = _mode(frequency_rad_s, damping_ratio)
    s = (1.0 + k) ** 2
    return Shaper((1.0 / s, 2.0 * k / s, k * k / s), (0.0, td / 2.0, td))


def ei(frequency_rad_s: float, vibration_level: float = 0.05) -> Shaper:
    """Singer's extra-insensitive shaper for an undamped mode, residual V at the design frequency."""
    td, _ = _mode(frequency_rad_s, 0.0)
    v = vibration_level
    if not (isinstance(v, (int, float)) and 0.0 <= v < 1.0):
        raise ParameterError("vibration_level", v, "must be a number from 0 (ZVD) up to, not including, 1")
    return Shaper(((1.0 + v) / 4.0, (1.0 - v) / 2.0, (1.0 + v) / 4.0), (0.0, td / 2.0, td))


def cascade(*shapers: Shaper) -> Shaper:
    """The convolution of shapers: every product A_i B_j at t_i + s_j, coincident times merged."""
    if not shapers:
        raise ParameterError("shapers", [], "needs at least one shaper")
    amps, times = [1.0], [0.0]
    for s in shapers:
        pairs = sorted(
            (t + u, a * b)
            for t, a in zip(times, amps, strict=True)
            for u, b in zip(s.times_s, s.amplitudes, strict=True)
        )
        times, amps = [], []
        for t, a in pairs:
            if times and t - times[-1] < MERGE_TOL_S:
                amps[-1] += a
            else:
                times.append(t)
                amps.append(a)
    return Shaper(tuple(amps), tuple(times))


@dataclass(frozen=True)
class ShapedSignal:
    """r_s(t) = sum_i A_i r(t - t_i): a ``references.Signal`` (float or array of times)."""

    signal: Signal
    shaper: Shaper

    def __call__(self, t: float | np.ndarray) -> float | np.ndarray:
        if isinstance(t, float) or np.ndim(t) == 0:
            return sum(
                a * float(self.signal(float(t) - ti))
                for a, ti in zip(self.shaper.amplitudes, self.shaper.times_s, strict=True)
            )
        times = np.asarray(t, dtype=float)
        out = np.zeros(times.shape)
        for a, ti in zip(self.shaper.amplitudes, self.shaper.times_s, strict=True):
            out += a * np.broadcast_to(self.signal(times - ti), times.shape)
        return out

    @property
    def final_value(self) -> float:
        return float(sum(a * self.signal.final_value for a in self.shaper.amplitudes))

    @property
    def end_s(self) -> float:
        return self.signal.end_s + self.shaper.duration_s


def shape_reference(reference: Reference, shapers: Shaper | Sequence[Shaper | None]) -> Reference:
    """A ``Reference`` whose axes are shaped: one shaper for all, or one per axis (None: unshaped).

    The result has ``final`` (unchanged up to round-off), ``end_s`` (later by the longest
    shaper), ``axes``, ``__call__`` and ``sample``, as every Reference.
    """
    n = len(reference.axes)
    per_axis = (shapers,) * n if isinstance(shapers, Shaper) else tuple(shapers)
    if len(per_axis) != n:
        raise ParameterError("shapers", len(per_axis), f"needs one shaper (or None) per axis ({n})")
    return Reference(
        tuple(s if sh is None else ShapedSignal(s, sh) for s, sh in zip(reference.axes, per_axis, strict=True))
    )
