"""The rigid rest-to-rest bound T* = 2 sqrt(d M / F) against numpy integrations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.controllers.time_optimal import BangBang, reachable_distance, rest_to_rest_time_s
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.references import Reference

M, F = 54.0, 10.0  # the Table 1 spacecraft frozen rigid, a 10 N thruster


def integrate(force: np.ndarray, h: float) -> tuple[float, float]:
    """Final (x, v) of M x'' = f from rest, f constant over each step: exact per step."""
    x = v = 0.0
    for f in force:
        a = f / M
        x += v * h + 0.5 * a * h * h
        v += a * h
    return x, v


@pytest.mark.parametrize("distance", [0.5, -2.0])
def test_bang_bang_arrives_at_rest_exactly_at_t_star(distance: float) -> None:
    move = BangBang(distance, M, F)
    t_star = rest_to_rest_time_s(distance, M, F)
    assert move.duration_s == t_star
    n = 2000  # the switch falls on a step boundary: each step is exact, so is the sum
    h = t_star / n
    t = (np.arange(n) + 0.5) * h
    x, v = integrate(np.asarray(move.force(t)), h)
    assert abs(x - distance) < 1e-13 * abs(distance)  # round-off of n additions (~sqrt(n) 1e-16)
    assert abs(v) < 1e-13 * F / M * t_star
    # the path the signal reports is the one the force produces
    xs, vs, path = 0.0, 0.0, []
    for f in np.asarray(move.force(t)):
        path.append(xs)
        xs, vs = xs + vs * h + 0.5 * f / M * h * h, vs + f / M * h
    assert np.allclose(np.asarray(move(t - 0.5 * h)), path, rtol=0, atol=1e-13 * abs(distance))


def test_a_cruder_integration_converges_to_the_same_arrival() -> None:
    """Steps that do not land on the switch: semi-implicit Euler at the midpoint force, error O(h).
    The switch and the end fall 1/6 and 1/3 of a step late for both n, so the O(h) coefficient
    is the same and the error halves exactly to leading order."""
    d = 1.0
    move = BangBang(d, M, F)
    errors = []
    for n in (1000, 2000):
        h = move.duration_s / (n + 1 / 3)
        x = v = 0.0
        for k in range(n + n // 4):  # run past the end: the body must stay put
            v += float(move.force((k + 0.5) * h)) / M * h
            x += v * h
        errors.append(math.hypot(x - d, v * move.duration_s))
    assert errors[0] < 5 * F / M * move.duration_s**2 / 997  # O(h) of the motion's scale
    assert 1.9 < errors[0] / errors[1] < 2.1


def test_no_admissible_force_profile_beats_the_bound() -> None:
    """Random forces with |f| <= F and zero net impulse (rest to rest) over T never travel
    farther than F T^2 / (4 M): T* of what they reach is never more than T."""
    rng = np.random.default_rng(5)
    duration = 3.0
    for _ in range(200):
        f = rng.uniform(-1, 1, size=rng.integers(2, 40))
        f -= f.mean()  # zero net impulse: ends at rest
        f *= F / np.abs(f).max()  # hits the limit somewhere, never exceeds it
        x, v = integrate(f, duration / f.size)
        assert abs(v) < 1e-12
        assert rest_to_rest_time_s(x, M, F) <= duration * (1 + 1e-12)
    assert reachable_distance(duration, M, F) == pytest.approx(F * duration**2 / (4 * M), rel=1e-15)
    assert rest_to_rest_time_s(reachable_distance(duration, M, F), M, F) == pytest.approx(duration, rel=1e-15)


def test_bang_bang_is_a_reference_signal() -> None:
    move = BangBang(0.8, M, F, start_s=0.5)
    ref = Reference((move,))
    assert ref.final[0] == 0.8 and ref.end_s == pytest.approx(0.5 + 2 * math.sqrt(0.8 * M / F), rel=1e-15)
    assert ref(0.0)[0] == 0.0 and ref(ref.end_s + 1.0)[0] == 0.8
    mid = move.start_s + move.duration_s / 2
    assert move(mid) == pytest.approx(0.4, rel=1e-14)  # symmetric: half way at the switch
    grid = np.linspace(0, 5, 101)
    assert np.allclose(ref.sample(grid)[:, 0], [move(float(t)) for t in grid], rtol=0, atol=0)


def test_bad_input_is_refused() -> None:
    with pytest.raises(ParameterError) as info:
        rest_to_rest_time_s(math.inf, 0.0, -1.0)
    assert {p.field for p in info.value.problems} == {"distance", "mass_kg", "peak_force_n"}
    with pytest.raises(ParameterError, match="start_s"):
        BangBang(1.0, M, F, start_s=-1.0)
