"""A thruster set is checked for what it can do: the six axis directions it cannot produce
(``missing_directions``) and the largest wrench it gives along a direction (``capability``)
agree with linear programs solved independently by scipy's HiGHS, on random sets."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from wbc_mujoco.actuators.allocation import ThrustAllocator
from wbc_mujoco.actuators.capability import capability
from wbc_mujoco.actuators.saturation import SaturatedMotors, SaturationParams
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.thrusters import ThrusterParams, ThrusterSet, corner_thrusters, missing_directions

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True)
AXES = [(axis, sign) for axis in range(3) for sign in (1.0, -1.0)]
NAMES = ["+x force", "-x force", "+y force", "-y force", "+z moment", "-z moment"]

jet = st.tuples(
    st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(0, 2 * math.pi, exclude_max=True), st.floats(1.0, 10.0)
)
jet_sets = st.lists(jet, min_size=3, max_size=7)


def _params(jets: list[tuple[float, float, float, float]]) -> list[ThrusterParams]:
    return [ThrusterParams(f"j{i}", (x, y), (math.cos(a), math.sin(a)), f) for i, (x, y, a, f) in enumerate(jets)]


def _matrix(params: list[ThrusterParams]) -> np.ndarray:
    return np.array([[t.direction[0], t.direction[1], t.moment_arm_m] for t in params]).T


def _reachable(matrix: np.ndarray, d: np.ndarray) -> bool:
    """Some thrusts f >= 0 give A f = d (HiGHS feasibility)."""
    res = linprog(np.zeros(matrix.shape[1]), A_eq=matrix, b_eq=d, bounds=(0, None), method="highs")
    return res.status == 0


def _support(matrix: np.ndarray, f_max: np.ndarray, d: np.ndarray) -> float:
    """max s such that A f = s d with 0 <= f <= f_max (HiGHS)."""
    n = matrix.shape[1]
    a_eq = np.hstack([matrix, -d[:, None]])
    bounds = [(0.0, float(f)) for f in f_max] + [(0.0, None)]
    res = linprog(np.r_[np.zeros(n), -1.0], A_eq=a_eq, b_eq=np.zeros(3), bounds=bounds, method="highs")
    assert res.status == 0
    return float(res.x[-1])


@SETTINGS
@given(jet_sets)
def test_the_missing_directions_are_those_no_thrusts_reach(jets):
    matrix = _matrix(_params(jets))
    if np.linalg.matrix_rank(matrix, tol=1e-6) < 3 or np.linalg.svd(matrix, compute_uv=False)[-1] < 1e-3:
        return  # rank-deficient or nearly so: the rank check refuses it first
    expected = [
        name for name, (axis, sign) in zip(NAMES, AXES, strict=True) if not _reachable(matrix, sign * np.eye(3)[axis])
    ]
    assert missing_directions(matrix) == expected


@SETTINGS
@given(jet_sets)
def test_a_set_is_accepted_exactly_when_it_positively_spans(jets):
    params = _params(jets)
    matrix = _matrix(params)
    if np.linalg.svd(matrix, compute_uv=False)[-1] < 1e-3:
        return
    spans = all(_reachable(matrix, sign * np.eye(3)[axis]) for axis, sign in AXES)
    try:
        ThrusterSet(tuple(params))
        accepted = True
    except ValueError as err:  # ParameterError
        accepted = False
        assert "cannot produce" in str(err)
    assert accepted == spans
    if len(params) == 3:
        assert not accepted  # three vectors never positively span three dimensions


@SETTINGS
@given(jet_sets, st.floats(0, 2 * math.pi), st.floats(-1.0, 1.0))
def test_capability_is_the_largest_wrench_along_a_direction(jets, angle, moment):
    params = _params(jets)
    try:
        drive = ThrusterDrive(ThrusterSet(tuple(params)))
    except ValueError:
        return
    d = np.array([math.cos(angle), math.sin(angle), moment])
    d /= np.linalg.norm(d)
    expected = _support(drive.matrix, drive.thrusters.max_thrust_n, d)
    assert math.isclose(capability(drive, d), expected, rel_tol=1e-7, abs_tol=1e-9)


def test_the_corner_set_gives_twice_one_jet_along_an_axis_and_the_box_of_saturated_motors():
    drive = ThrusterDrive(corner_thrusters(0.25, 0.125, max_thrust_n=10.0))
    assert math.isclose(capability(drive, np.array([1.0, 0.0, 0.0])), 20.0, rel_tol=1e-9)  # two x jets a side
    assert math.isclose(capability(drive, np.array([0.6, 0.8, 0.0])), 20.0 / 0.8, rel_tol=1e-9)  # the y jets bind
    motors = SaturatedMotors(SaturationParams(max_force_n=5.0, force_mode="norm"), (0, 1), (2,))
    assert capability(motors, np.array([0.6, 0.8, 0.0])) == 5.0


def test_three_jets_allocate_without_crashing():
    """The LP's enumeration with no thruster left out of a basis (n - 3 = 0): integer indices."""
    params = _params([(0.1, 0.05, math.pi, 10.0), (-0.1, 0.1, -0.9273, 10.0), (0.1, -0.1, 0.9273, 10.0)])
    unchecked = object.__new__(ThrusterSet)  # the set's own check refuses three jets; the allocator must not crash
    object.__setattr__(unchecked, "thrusters", tuple(t.inheriting(10.0, 0.0, 65.0) for t in params))
    allocator = ThrustAllocator(unchecked, frame="bus")
    target = _matrix(params) @ np.array([1.0, 2.0, 3.0])  # inside the attainable set
    result = allocator(target[None, :])
    np.testing.assert_allclose(result.thrust_n[0], [1.0, 2.0, 3.0], atol=1e-9)
