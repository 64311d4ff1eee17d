"""Low-pass and notch filters: Tustin's frequency map, prewarping, DC gain, realisation, and
the filtered rigid PD's linear form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.controllers.filters import (
    DiscreteBiquad,
    FilterBank,
    Filtered,
    LinearForm,
    low_pass,
    notch,
    tustin,
)
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.controllers.rigid_pd import RigidBody, RigidPd, RigidPdGains
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Constant, Reference
from wbc_mujoco.sensing.observation import Observation

PERIOD_S = 1e-3
MODE_RAD_S = 2 * math.pi * 80.0  # a flexible mode at 80 Hz: w T = 0.5, where Tustin warps by 2 %
SECTIONS = {
    "notch": notch(MODE_RAD_S, pole_damping=0.2),
    "shallow notch": notch(MODE_RAD_S, pole_damping=0.3, zero_damping=0.03),
    "low-pass": low_pass(MODE_RAD_S, 0.5),
}


def form_response(form: LinearForm, w: np.ndarray, period_s: float) -> np.ndarray:
    """H(z) = C (I - A / z)^-1 B + D at z = e^(j w T), from a form's matrices (SISO)."""
    out = []
    for zi in np.exp(-1j * np.atleast_1d(w) * period_s):
        out.append((form.C @ np.linalg.solve(np.eye(form.A.shape[0]) - form.A * zi, form.B) + form.D)[0, 0])
    return np.array(out)


@pytest.mark.parametrize("name", list(SECTIONS))
def test_prewarped_response_is_exact_at_the_mode_and_dc_gain_is_one(name: str) -> None:
    section = SECTIONS[name]
    form = tustin(section, PERIOD_S, prewarp_rad_s=MODE_RAD_S).state_space()
    at_mode = form_response(form, np.array([MODE_RAD_S]), PERIOD_S)[0]
    # exact by construction; what is left is round-off of a 2x2 solve (a few 1e-16 of |H| ~ 1)
    assert abs(at_mode - section.response(MODE_RAD_S)) < 1e-12
    dc = (form.C @ np.linalg.solve(np.eye(2) - form.A, form.B) + form.D)[0, 0]
    assert abs(dc - 1.0) < 1e-12


def test_notch_is_a_true_zero_at_the_mode() -> None:
    form = tustin(SECTIONS["notch"], PERIOD_S, prewarp_rad_s=MODE_RAD_S).state_space()
    assert abs(form_response(form, np.array([MODE_RAD_S]), PERIOD_S)[0]) < 1e-12
    # gain zeta_z / zeta_p at the mode for a shallow notch
    shallow = tustin(SECTIONS["shallow notch"], PERIOD_S, MODE_RAD_S).state_space()
    assert abs(abs(form_response(shallow, np.array([MODE_RAD_S]), PERIOD_S)[0]) - 0.1) < 1e-12


@pytest.mark.parametrize("prewarp", [MODE_RAD_S, None])
def test_tustin_maps_the_whole_axis_by_the_tangent(prewarp: float | None) -> None:
    """H_d(e^(j w T)) = H_c(j c tan(w T / 2)) at every w below Nyquist: the bilinear map itself."""
    section = SECTIONS["notch"]
    c = 2 / PERIOD_S if prewarp is None else prewarp / math.tan(prewarp * PERIOD_S / 2)
    w = np.linspace(1.0, 0.95 * math.pi / PERIOD_S, 400)
    discrete = tustin(section, PERIOD_S, prewarp)
    expected = section.response(c * np.tan(w * PERIOD_S / 2))
    assert np.allclose(discrete.response(w), expected, rtol=0, atol=1e-11)  # |H| <= 1: round-off
    assert np.allclose(form_response(discrete.state_space(), w, PERIOD_S), expected, rtol=0, atol=1e-11)


def test_plain_tustin_misses_the_notch_by_the_warping() -> None:
    """Without prewarping the notch lands at (2/T) arctan(w T / 2), 2 % low at w T = 0.5,
    and passes 11 % of the mode: the prewarp test above would catch its absence."""
    plain = tustin(SECTIONS["notch"], PERIOD_S, None)
    landed = 2 / PERIOD_S * math.atan(MODE_RAD_S * PERIOD_S / 2)
    assert abs(plain.response(landed)) < 1e-12
    assert abs(plain.response(MODE_RAD_S)) > 0.05


def direct_form(section: DiscreteBiquad, u: np.ndarray) -> np.ndarray:
    """The difference equation y_k = b.u - a.y, its history at the steady state of u_0."""
    b0, b1, b2 = section.b
    a1, a2 = section.a
    u_hist, y_hist = [u[0], u[0]], [u[0], u[0]]  # DC gain 1: output = input at rest
    out = []
    for uk in u:
        yk = b0 * uk + b1 * u_hist[0] + b2 * u_hist[1] - a1 * y_hist[0] - a2 * y_hist[1]
        u_hist, y_hist = [uk, u_hist[0]], [yk, y_hist[0]]
        out.append(yk)
    return np.array(out)


def test_bank_runs_each_axis_through_its_cascade() -> None:
    rng = np.random.default_rng(1)
    lp = tustin(SECTIONS["low-pass"], PERIOD_S, MODE_RAD_S)
    nt = tustin(SECTIONS["notch"], PERIOD_S, MODE_RAD_S)
    bank = FilterBank([[nt], [], [nt, lp]])
    u = rng.normal(size=(400, 2, 3)) + 3.0  # an offset: the start at steady state matters
    y = np.array([bank(uk) for uk in u])
    for b in range(2):
        assert np.allclose(y[:, b, 0], direct_form(nt, u[:, b, 0]), rtol=0, atol=1e-11)
        assert np.array_equal(y[:, b, 1], u[:, b, 1])  # no sections: untouched
        assert np.allclose(y[:, b, 2], direct_form(lp, direct_form(nt, u[:, b, 2])), rtol=0, atol=1e-11)
    bank.reset()
    assert np.array_equal(np.array([bank(uk) for uk in u]), y)  # reset(): bit for bit


def filtered_pd(period_s: float) -> Filtered:
    """The rigid PD behind a notch on each position and a low-pass on the x and theta commands."""
    gains = RigidPdGains.pole_placement(RigidBody(54.0, 3.07), (2.0, 3.0, 5.0), 0.7, derivative_filter_s=0.005)
    pd = RigidPd(gains, Reference((Constant(0.0), Constant(0.0), Constant(0.0))))
    nt = tustin(SECTIONS["notch"], period_s, MODE_RAD_S)
    lp = tustin(SECTIONS["low-pass"], period_s, MODE_RAD_S)
    return Filtered(pd, measurement=FilterBank([[nt]] * 3), command=FilterBank([[lp], [], [lp]]))


def test_filtered_pd_runtime_is_its_linear_form() -> None:
    """Random bus positions through the controller's own calls and through its composed linear
    form, both from rest at zero, give the same commands (the series algebra, the embedding on
    the position entries and the wrapper's wiring, checked together)."""
    layout = Layout(3, moment_bus=True)
    ctrl = filtered_pd(PERIOD_S)
    form = ctrl.linear_form(PERIOD_S, layout)
    rng = np.random.default_rng(2)
    xi = np.zeros(form.A.shape[0])
    for k in range(300):
        y = np.zeros(layout.size) if k == 0 else rng.normal(size=layout.size)
        obs = Observation(y[None, :3], y[None, 3:6], y[None, 6:9], y[None, 9], np.zeros((1, 2)))
        u = ctrl(k * PERIOD_S, obs)
        xi = form.A @ xi + form.B @ y
        assert np.allclose(u[0], form.C @ xi + form.D @ y, rtol=1e-10, atol=1e-9)  # |u| ~ 1e3 N


def test_filtered_pd_does_not_feed_the_mode_back() -> None:
    """The controller's response from bus x to force x vanishes at the notched mode."""
    layout = Layout(3, moment_bus=True)
    ctrl = filtered_pd(PERIOD_S)
    form = ctrl.linear_form(PERIOD_S, layout)
    zi = np.exp(-1j * MODE_RAD_S * PERIOD_S)
    k_mode = form.C @ np.linalg.solve(np.eye(form.A.shape[0]) - form.A * zi, form.B) + form.D
    k_dc_scale = abs(ctrl.inner.gains.kp[0])
    assert abs(k_mode[0, layout.position(0)]) < 1e-9 * k_dc_scale
    assert abs(k_mode[1, layout.position(1)]) < 1e-9 * k_dc_scale


def test_bad_filters_are_refused() -> None:
    with pytest.raises(ParameterError, match="prewarp_rad_s"):
        tustin(SECTIONS["notch"], PERIOD_S, 4000.0)  # above pi / T
    with pytest.raises(ParameterError) as info:
        notch(-1.0, pole_damping=0.0)
    assert {p.field for p in info.value.problems} == {"frequency_rad_s", "pole_damping"}
    with pytest.raises(ParameterError, match="sample period"):
        FilterBank([[tustin(SECTIONS["notch"], 1e-3, None)], [tustin(SECTIONS["notch"], 2e-3, None)]])
    ctrl = filtered_pd(2e-3)
    with pytest.raises(ParameterError, match="control period"):
        ctrl.linear_form(1e-3, Layout(3, moment_bus=True))
