"""Input shapers against the theory, on one mode solved exactly in numpy.

The mode is x'' + 2 zeta w x' + w^2 x = w^2 r(t), driven by the shaped reference itself. Its
deviation e = x - r is a free damped oscillation between the reference's events; a step of
r by dr makes e jump by -dr, and (undamped) a kink of r by dr' makes e' jump by -dr'. So the
state after the last event is exact to round-off, with no time step at all.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.controllers.shaping import ShapedSignal, Shaper, cascade, ei, shape_reference, zv, zvd
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Constant, PiecewiseLinear, Ramp, Reference

WN = 2 * math.pi * 1.5  # the design mode, rad/s
RATIOS = np.linspace(0.5, 1.5, 41)  # w / wn of the plant's true mode


def free(e: float, de: float, h: float, w: float, zeta: float) -> tuple[float, float]:
    """(e, e') after h seconds of e'' + 2 zeta w e' + w^2 e = 0."""
    s, wd = zeta * w, w * math.sqrt(1 - zeta**2)
    c, sn, decay = math.cos(wd * h), math.sin(wd * h), math.exp(-s * h)
    return decay * (e * c + (de + s * e) / wd * sn), decay * (de * c - (w * w * e + s * de) / wd * sn)


def envelope(e: float, de: float, w: float, zeta: float) -> float:
    """Amplitude of the free oscillation through (e, e'): sqrt(A^2 + B^2) of e^(-s t)(A cos + B sin)."""
    s, wd = zeta * w, w * math.sqrt(1 - zeta**2)
    return math.hypot(e, (de + s * e) / wd)


def after_steps(signal: ShapedSignal, jump_times: list[float], w: float, zeta: float) -> tuple[float, float]:
    """(e, e') just after the last jump; each jump read off the signal itself."""
    e, de, t_prev = 0.0, 0.0, 0.0
    for t in jump_times:
        e, de = free(e, de, t - t_prev, w, zeta)
        e -= float(signal(t)) - float(signal(t - 1e-9))  # r is piecewise constant: exact
        t_prev = t
    return e, de


def after_kinks(signal: ShapedSignal, kinks: list[float], w: float) -> tuple[float, float]:
    """(e, e') just after the last kink of a piecewise-linear r (undamped mode)."""
    kinks = sorted(kinks)
    edges = [kinks[0] - 1.0, *kinks, kinks[-1] + 1.0]
    mids = [(a + b) / 2 for a, b in zip(edges, edges[1:], strict=False)]
    halves = [(b - a) / 4 for a, b in zip(edges, edges[1:], strict=False)]
    # r is linear between kinks: a centred difference inside each piece is its slope exactly
    slopes = [(float(signal(m + h)) - float(signal(m - h))) / (2 * h) for m, h in zip(mids, halves, strict=True)]
    e, de, t_prev = 0.0, 0.0, kinks[0]
    for j, t in enumerate(kinks):
        e, de = free(e, de, t - t_prev, w, 0.0)
        de -= slopes[j + 1] - slopes[j]
        t_prev = t
    return e, de


def shaped_step(shaper: Shaper) -> ShapedSignal:
    return ShapedSignal(Ramp(1.0, 0.0, 0.0), shaper)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.2])
@pytest.mark.parametrize("design", [zv, zvd])
def test_zv_and_zvd_leave_no_vibration_on_their_mode(design: object, zeta: float) -> None:
    shaper = design(WN, zeta)  # type: ignore[operator]
    e, de = after_steps(shaped_step(shaper), list(shaper.times_s), WN, zeta)
    assert envelope(e, de, WN, zeta) < 1e-9  # a unit step unshaped leaves 1/sqrt(1-zeta^2)
    if zeta > 0:  # the damping enters: the undamped design leaves a residual on a damped mode
        blind = design(WN, 0.0)  # type: ignore[operator]
        assert envelope(*after_steps(shaped_step(blind), list(blind.times_s), WN, zeta), WN, zeta) > 1e-3


@pytest.mark.parametrize("design, power", [(zv, 1), (zvd, 2)])
def test_residual_against_frequency_error_is_the_closed_form(design: object, power: int) -> None:
    """Tuned to wn, on a mode at w: |cos(pi w / (2 wn))| (ZV), its square (ZVD), for a step
    and, times the ramp's own |sinc|, for a ramp (the shaper and the ramp are both filters)."""
    shaper = design(WN)  # type: ignore[operator]
    ramp_s = 0.37
    for ratio in RATIOS:
        w = ratio * WN
        theory = abs(math.cos(math.pi * ratio / 2)) ** power
        step = envelope(*after_steps(shaped_step(shaper), list(shaper.times_s), w, 0.0), w, 0.0)
        assert abs(step - theory) < 1e-12  # relative to the unshaped step's 1: round-off
        ramp = ShapedSignal(Ramp(1.0, 0.2, ramp_s), shaper)
        kinks = [t + k for t in shaper.times_s for k in (0.2, 0.2 + ramp_s)]
        unshaped = 2 * abs(math.sin(w * ramp_s / 2)) / (w * ramp_s)
        assert abs(envelope(*after_kinks(ramp, kinks, w), w, 0.0) - theory * unshaped) < 1e-12
        assert abs(shaper.residual(w) - theory) < 1e-12


def ei_band(v: float) -> tuple[float, float]:
    """The band of w / wn where the simulated EI residual stays <= V, found by bisection from
    each of its two zeros outward."""
    shaper = ei(WN, v)

    def excess(ratio: float) -> float:
        w = ratio * WN
        return envelope(*after_steps(shaped_step(shaper), list(shaper.times_s), w, 0.0), w, 0.0) - v

    edges = []
    for inside, outside in ((0.9, 0.5), (1.1, 1.5)):
        assert excess(inside) < 0 < excess(outside)
        for _ in range(60):
            mid = (inside + outside) / 2
            inside, outside = (mid, outside) if excess(mid) <= 0 else (inside, mid)
        edges.append(inside)
    return edges[0], edges[1]


@pytest.mark.parametrize("v", [0.05, 0.02])
def test_ei_keeps_the_residual_under_v_over_its_band(v: float) -> None:
    shaper = ei(WN, v)
    lo, hi = ei_band(v)
    d = 1 - math.acos((3 * v - 1) / (1 + v)) / math.pi
    assert abs(lo - (1 - d)) < 1e-9 and abs(hi - (1 + d)) < 1e-9  # bisection to 2^-60 of 0.4
    if v == 0.05:
        assert 0.19 < d < 0.21  # Singer's "about +-20 % for V = 5 %"
    for ratio in np.linspace(lo, hi, 101)[1:-1]:
        w = ratio * WN
        res = envelope(*after_steps(shaped_step(shaper), list(shaper.times_s), w, 0.0), w, 0.0)
        assert res <= v + 1e-12
    w = WN
    assert abs(envelope(*after_steps(shaped_step(shaper), list(shaper.times_s), w, 0.0), w, 0.0) - v) < 1e-12
    zvd_band = 2 * (1 - 2 * math.acos(math.sqrt(v)) / math.pi)  # cos^2(pi r / 2) <= V
    assert hi - lo > 1.3 * zvd_band  # the point of EI: ~1.4x ZVD's band, same length (one period)


def test_cascade_is_convolution() -> None:
    for zeta in (0.0, 0.1):  # ZV * ZV is ZVD exactly: [1, K] * [1, K] = [1, 2K, K^2]
        both = cascade(zv(WN, zeta), zv(WN, zeta))
        assert np.allclose(both.amplitudes, zvd(WN, zeta).amplitudes, rtol=0, atol=1e-15)
        assert np.allclose(both.times_s, zvd(WN, zeta).times_s, rtol=0, atol=1e-15)
    two = cascade(zv(WN), zv(2.7 * WN, 0.05))
    assert len(two.amplitudes) == 4 and abs(sum(two.amplitudes) - 1) < 1e-15
    for w, zeta in ((WN, 0.0), (2.7 * WN, 0.05)):
        e, de = after_steps(shaped_step(two), list(two.times_s), w, zeta)
        assert envelope(e, de, w, zeta) < 1e-9  # both modes silenced


def test_residual_formula_matches_the_exact_mode_when_damped() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        zeta, ratio = rng.uniform(0.0, 0.3), rng.uniform(0.5, 1.5)
        shaper = cascade(zvd(WN, rng.uniform(0, 0.3)), ei(1.9 * WN, 0.05))
        w = ratio * WN
        e, de = after_steps(shaped_step(shaper), list(shaper.times_s), w, zeta)
        # Singer's V: the envelope at t_N over the one the unshaped step starts with at t = 0
        # (1 / sqrt(1 - zeta^2)); a ratio at one time would lack the factor e^(-zeta w t_N)
        unshaped = 1 / math.sqrt(1 - zeta**2)
        assert abs(envelope(e, de, w, zeta) / unshaped - shaper.residual(w, zeta)) < 1e-12


def test_shaped_reference_behaves_like_a_reference() -> None:
    base = Reference((Ramp(0.5, 0.1, 1.0), PiecewiseLinear((0.0, 1.0, 2.0), (0.0, 1.0, 0.25)), Constant(0.3)))
    shapers = (zv(WN), ei(WN), None)
    shaped = shape_reference(base, shapers)
    assert isinstance(shaped, Reference) and len(shaped.axes) == 3 and shaped.axes[2] is base.axes[2]
    assert np.allclose(shaped.final, base.final, rtol=0, atol=1e-15)
    assert shaped.end_s == pytest.approx(base.end_s + ei(WN).duration_s, rel=1e-15)
    t = np.linspace(-0.5, 4.0, 301)
    grid = shaped.sample(t)
    for i, sh in enumerate(shapers[:2]):
        assert sh is not None
        expected = sum(a * base.axes[i](t - ti) for a, ti in zip(sh.amplitudes, sh.times_s, strict=True))
        assert np.allclose(grid[:, i], expected, rtol=0, atol=1e-15)
    for k in (0, 77, 300):  # the float path agrees with the array path
        assert np.allclose(shaped(float(t[k])), grid[k], rtol=0, atol=1e-15)
    assert np.allclose(shaped(shaped.end_s), shaped.final, rtol=0, atol=1e-15)


def test_bad_shapers_are_refused() -> None:
    with pytest.raises(ParameterError) as info:
        Shaper((0.5, 0.6), (0.0, -1.0))
    assert {p.field for p in info.value.problems} == {"times_s[1]", "times_s", "amplitudes"}
    with pytest.raises(ParameterError) as info:
        zv(-1.0, 1.0)
    assert {p.field for p in info.value.problems} == {"frequency_rad_s", "damping_ratio"}
    with pytest.raises(ParameterError, match="vibration_level"):
        ei(WN, 1.0)
    with pytest.raises(ParameterError, match="per axis"):
        shape_reference(Reference((Constant(0.0),)), (zv(WN), zv(WN)))
