"""The plane is a special case: the paper's Fig. 9, 11 and 14 manoeuvres on the six-DOF model
(``scenarios/*_3d.toml``) give the planar scenarios' results.

Why they must: the double-layer panel's in-plane stiffness and mass are Table 1's exactly,
the mirror symmetry z -> -z keeps in-plane motion in the plane, and the six-loop controller's
x, y and z-torque loops are the planar loops (``test_force_wbc6.py``). What is left is the
webs' geometric nonlinearity (their in-plane share is the planar springs' only to first
order in the strain), a force second order in the strain (``test_gap_is_second_order``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import SCENARIOS, fastest_engine, run_metrics, scenario_analysis, scenario_run

from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.plants.planar.targets import tip_positions
from wbc_mujoco.references import Ramp, Reference
from wbc_mujoco.sim.run import simulate
from wbc_mujoco.sim.trajectory import Trajectory

pytestmark = pytest.mark.slow


def _grouped(spatial: str) -> object:
    """In the six-DOF scenario's xdist group (test_scenarios' too): its run and analysis,
    cached per worker by conftest, are made once for every test that reads them."""
    return pytest.param(spatial, marks=pytest.mark.xdist_group(spatial))


PAIRS = {"fig09_3d": "fig09_xy_translation", "fig11_3d": "fig11_translate_and_slew", "fig14_3d": "fig14_asymmetric_1"}
# The bound: every metric within 1 % of the planar one, or within 1e-4 in its SI unit
# (m, rad, J, N m) where the metric itself is near zero (final bus errors of nanometres,
# residuals of 1e-8 m, final energies of 1e-9 J) and a relative comparison means nothing.
RELATIVE, ABSOLUTE = 0.01, 1e-4
PATH_GAP_M = 1e-4  # sample by sample, bus and tips, in the plane (and rad for the attitude)


def _paths(name: str) -> Path:
    return SCENARIOS / f"{name}.toml"


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in d.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


@pytest.mark.parametrize("spatial", [_grouped(s) for s in sorted(PAIRS)])
def test_every_metric_is_the_planar_one(spatial: str) -> None:
    planar = _flat(run_metrics(scenario_run(_paths(PAIRS[spatial]))))
    three = _flat(run_metrics(scenario_run(_paths(spatial))))
    assert set(planar) <= set(three)  # every planar metric has its 3-D counterpart
    for key, value in planar.items():
        got = three[key]
        if value is None:
            assert got is None, key
            continue
        if key == "attitude.final_error_rad":  # signed about z in the plane; an angle and an axis in 3-D
            axis = three["attitude.final_error_axis"]
            assert axis is not None and abs(abs(axis[2]) - 1.0) < 1e-9, axis
            got = got * axis[2]
        assert abs(got - value) <= max(RELATIVE * abs(value), ABSOLUTE), f"{key}: planar {value}, 3-D {got}"


def _in_plane_gaps(planar: Trajectory, spatial: Trajectory) -> dict[str, float]:
    gaps = {"bus": float(np.abs(planar.truth["bus_qpos"][:, :2] - spatial.truth["bus_qpos"][:, :2]).max())}
    for name, p in tip_positions(planar).items():
        gaps[name] = float(np.abs(p - spatial.truth[name][:, :2]).max())
    return gaps


@pytest.mark.parametrize("spatial", [_grouped(s) for s in sorted(PAIRS)])
def test_paths_are_the_planar_ones_and_stay_in_the_plane(spatial: str) -> None:
    """Bus and tips follow the planar model within 1e-4 m at every sample, the attitude
    within 1e-4 rad; nothing leaves the plane (mirror symmetry: round-off only) and the
    out-of-plane loops command nothing."""
    planar, three = scenario_run(_paths(PAIRS[spatial])), scenario_run(_paths(spatial))
    assert len(planar.time_s) == len(three.time_s)
    for name, gap in _in_plane_gaps(planar, three).items():
        assert gap < PATH_GAP_M, name
    np.testing.assert_allclose(three.position[:, 5], planar.position[:, 2], rtol=0, atol=PATH_GAP_M)
    for name in ("bus", "tip_left", "tip_right"):
        z = three.truth["bus_qpos"][:, 2] if name == "bus" else three.truth[name][:, 2]
        assert np.abs(z).max() < 1e-12, name
    assert np.abs(three.position[:, 3:5]).max() < 1e-12  # no rotation about x or y
    assert np.abs(three.command[:, 2:5]).max() < 1e-9  # no force along z, no torque about x, y


def _scaled(scenario: Scenario, scale: float, horizon_s: float) -> Scenario:
    axes = tuple(
        Ramp(s.amplitude * scale, s.start_s, s.duration_s) if isinstance(s, Ramp) else s
        for s in scenario.reference.axes
    )
    return dataclasses.replace(scenario, reference=Reference(axes), horizon_s=horizon_s)


def _pair(spatial: str, scale: float, horizon_s: float) -> tuple[Trajectory, Trajectory]:
    runs = []
    for name in (PAIRS[spatial], spatial):
        sc = _scaled(load_scenario(_paths(name)), scale, horizon_s)
        controller = sc.make_controller()
        runs.append(
            simulate(
                sc.plant_kind, sc.plant, controller, sc.reference, horizon_s, sc.simulation, engine=fastest_engine()
            )
        )
    return runs[0], runs[1]


def test_gap_is_second_order_in_the_strain() -> None:
    """What separates the two models is a force second order in the strain: halving the
    Fig. 9 manoeuvre quarters the largest tip gap (ratio 4 within 10 %)."""
    full = max(_in_plane_gaps(*_pair("fig09_3d", 1.0, 4.0)).values())
    half = max(_in_plane_gaps(*_pair("fig09_3d", 0.5, 4.0)).values())
    assert 3.6 < full / half < 4.4


@pytest.mark.parametrize("spatial", [_grouped(s) for s in ("fig09_3d", "fig14_3d")])
def test_closed_loop_modes_contain_the_planar_ones(spatial: str) -> None:
    """The in-plane closed loop of the 3-D model is the planar one: every eigenvalue of the
    planar analysis (the loop linearised at its target) is one of the 3-D analysis's, to the
    finite-difference accuracy of the two linearisations: Jacobians to ~1e-10, and the
    clustered, nearly undamped eigenvalues near z = 1 move by up to ~3e-8 (measured), far
    below their distance to each other (~1e-3)."""
    planar, three = scenario_analysis(_paths(PAIRS[spatial])), scenario_analysis(_paths(spatial))
    assert planar is not None and three is not None
    z3 = three.eigenvalues
    worst = max(float(np.min(np.abs(z3 - z))) for z in planar.eigenvalues if abs(z) > 1e-6)
    assert worst < 1e-7
    assert three.stable and planar.stable
