"""Force WBC out of the plane: the z translation and the three-axis manoeuvre
(``scenarios/z_translation_3d.toml``, ``scenarios/slew_3axis_3d.toml``), whose [expect]
outcome (bus and tips settle at their targets) ``tests/test_scenarios.py`` asserts; here,
that the out-of-plane vibration is excited and then absorbed, and what symmetry demands."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS, run_metrics, scenario_run

from wbc_mujoco.analysis.metrics import RESIDUAL_WINDOW_S
from wbc_mujoco.controllers.so3 import attitude_error_world, quat_exp, quat_rotate
from wbc_mujoco.sim.trajectory import Trajectory

pytestmark = pytest.mark.slow

Z_MOVE = SCENARIOS / "z_translation_3d.toml"
SLEW = SCENARIOS / "slew_3axis_3d.toml"
EXCITED_M = 0.01  # the manoeuvres bend the panels by centimetres (1 m in 2 s against ~2.5 Hz bending)
ABSORBED = 0.01  # what is left over the last 5 s: below 1 % of the peak deflection


def _deflection(traj: Trajectory, tip: str) -> np.ndarray:
    """(N+1,) out-of-plane deflection of a tip [m]: its offset from where the rigid
    spacecraft (the bus pose) would carry its rest position, along the bus's z axis."""
    bus = traj.truth["bus_qpos"]
    q = bus[:, 3:7]
    rigid = bus[:, :3] + quat_rotate(q, traj.truth[tip][0] - bus[0, :3])
    normal = quat_rotate(q, np.array([0.0, 0.0, 1.0]))
    return np.einsum("ni,ni->n", traj.truth[tip] - rigid, normal)


# each test in its scenario's xdist group (test_scenarios' too): one worker flies each six-DOF
# run once (conftest's session cache) for every test that reads it
@pytest.mark.parametrize(
    "path",
    [pytest.param(p, id=p.stem, marks=pytest.mark.xdist_group(p.stem)) for p in (Z_MOVE, SLEW)],
)
def test_out_of_plane_vibration_is_excited_and_absorbed(path: Path) -> None:
    traj = scenario_run(path)
    assert not traj.diverged
    tail = traj.time_s >= traj.time_s[-1] - RESIDUAL_WINDOW_S
    for tip in traj.meta["tips"]:
        d = _deflection(traj, tip)
        peak = float(np.abs(d).max())
        assert peak > EXCITED_M, tip
        assert float(np.abs(d[tail]).max()) < ABSORBED * peak, tip


@pytest.mark.xdist_group(Z_MOVE.stem)
def test_z_translation_keeps_the_symmetry() -> None:
    """A move normal to a spacecraft symmetric under x -> -x and y -> -y excites neither x,
    y nor any rotation: they stay at round-off, and only the z loop commands anything."""
    traj = scenario_run(Z_MOVE)
    assert np.abs(traj.truth["bus_qpos"][:, :2]).max() < 1e-12
    assert np.abs(traj.truth["bus_qpos"][:, 4:7]).max() < 1e-12
    assert np.abs(traj.command[:, [0, 1, 3, 4, 5]]).max() < 1e-9
    # both tips bend alike (mirror images)
    np.testing.assert_allclose(traj.truth["tip_left"][:, 2], traj.truth["tip_right"][:, 2], rtol=0, atol=1e-12)


@pytest.mark.xdist_group(SLEW.stem)
def test_three_axis_manoeuvre_reports_the_final_attitude_error() -> None:
    """The slew about (1, 2, 2)/3 settles (2 % of the angle) and its final attitude error is
    an angle and a unit axis that are those of q_f^-1 q(T) computed here from the bus
    quaternion and the scenario's own slew (1 rad about (1, 2, 2)/3)."""
    traj = scenario_run(SLEW)
    attitude = run_metrics(traj)["attitude"]
    q_f = quat_exp(np.array([1.0, 2.0, 2.0]) / 3.0)
    error = attitude_error_world(q_f, traj.truth["bus_qpos"][-1, 3:7])
    angle = float(np.linalg.norm(error))
    assert attitude["final_error_rad"] == pytest.approx(angle, rel=1e-12)
    np.testing.assert_allclose(attitude["final_error_axis"], error / angle, rtol=0, atol=1e-12)
    assert angle < 1e-3  # rad: the bus reaches the commanded attitude
    assert attitude["settling_time_s"] is not None and attitude["settling_time_s"] < 5.0
