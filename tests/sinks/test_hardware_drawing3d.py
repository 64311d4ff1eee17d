"""The six-DOF recording draws its thrusters and wheels as the planar one does: each firing
jet's plume at its nozzle carried by the bus pose, the thrust and every wheel's speed and
momentum in an "actuators" tab (speed and momentum on plots of their own), read back."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from blueprint_tree import read_tree
from conftest import SCENARIOS
from test_hardware_drawing import FLOAT32_TOL, _temporal

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.controllers.so3 import quat_rotate
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.hardware_drawing import THRUST_ARROW_M_PER_N
from wbc_mujoco.sinks.recording import write_recording

HORIZON_S = 1.0  # the slews' first second: the jets fire, the wheels spin up


def _recorded(name: str, tmp_path: Path) -> tuple[Trajectory, Path]:
    scenario = dataclasses.replace(load_scenario(SCENARIOS / f"{name}.toml"), horizon_s=HORIZON_S)
    traj = run_scenario(scenario)
    return traj, write_recording(traj, scenario.plant, tmp_path / f"{name}.rrd", scenario=scenario)


def _actuator_plots(path: Path) -> dict[str, object]:
    tree = read_tree(path)
    (tab,) = [t for t in tree.tabs() if t.name == "actuators"]
    return {v.origin: v for v in tree.views_under(tab)}


@pytest.mark.slow
def test_six_dof_plumes_fire_at_their_nozzles(tmp_path: Path) -> None:
    traj, path = _recorded("slew_3axis_3d_thrusters", tmp_path)
    times, origins = _temporal(path, "/world/thrusters", "Arrows3D:origins")
    _, vectors = _temporal(path, "/world/thrusters", "Arrows3D:vectors")
    meta = traj.meta["thrusters"]
    fired = 0
    for t, frame_origins, frame_vectors in zip(times, origins, vectors, strict=True):
        k = int(round(t / traj.period_s))
        thrust, bus = traj.truth["thrust_n"][k], traj.truth["bus_qpos"][k]
        firing = np.flatnonzero(thrust > 0)
        assert len(frame_origins) == firing.size
        fired += firing.size > 0
        for i, o, v in zip(firing, frame_origins, frame_vectors, strict=True):
            nozzle = bus[:3] + quat_rotate(bus[3:7], np.array(meta[i]["position_m"]))
            plume = -quat_rotate(bus[3:7], np.array(meta[i]["direction"])) * thrust[i] * THRUST_ARROW_M_PER_N
            np.testing.assert_allclose(o, nozzle, atol=FLOAT32_TOL)
            np.testing.assert_allclose(v, plume, atol=FLOAT32_TOL)
    assert fired > 5
    _, total = _temporal(path, "/plots/thrust/total", "Scalars:scalars")
    assert len(total) > 0
    assert set(_actuator_plots(path)) == {"plots/thrust"}


@pytest.mark.slow
def test_six_dof_wheels_have_a_series_each_on_speed_and_momentum_plots(tmp_path: Path) -> None:
    traj, path = _recorded("slew_3axis_3d_wheels", tmp_path)
    speed = np.asarray(traj.truth["wheel_speed_rad_s"])
    assert speed.ndim == 2 and speed.shape[1] == 4  # the pyramid
    for i in range(speed.shape[1]):
        for leaf, channel in (("speed", "wheel_speed_rad_s"), ("momentum", "wheel_momentum_nms")):
            t, values = _temporal(path, f"/plots/wheel/{leaf}/w{i + 1}", "Scalars:scalars")
            k = np.rint(np.array(t) / traj.period_s).astype(int)
            np.testing.assert_array_equal(np.ravel(values), np.asarray(traj.truth[channel])[k, i])
    plots = _actuator_plots(path)
    assert set(plots) == {"plots/wheel/speed", "plots/wheel/momentum"}
