"""The Rerun recording holds the run: read it back and compare with the trajectory."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import rerun.chunk as rc
from conftest import run

from wbc_mujoco.rerun_log import write_recording
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.trajectory import Trajectory

FLOAT32_TOL = 1e-6  # positions are stored as float32 (~7 significant digits, |x| < 2 m)


@pytest.fixture(scope="module")
def recorded(fig09: Scenario, tmp_path_factory: pytest.TempPathFactory) -> tuple[Trajectory, Path]:
    traj = run(dataclasses.replace(fig09, horizon_s=1.2))
    path = write_recording(traj, fig09.spacecraft, tmp_path_factory.mktemp("rrd") / "fig09.rrd", fps=50)
    return traj, path


def _columns(path: Path, entity: str, column: str) -> tuple[np.ndarray, list]:
    times, values = [], []
    for chunk in rc.RrdReader(path).store().stream().to_chunks():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        if "sim_time" not in batch.schema.names:
            continue  # the static style chunk
        times += [t.value for t in batch.column("sim_time")]
        values += batch.column(column).to_pylist()
    order = np.argsort(times)
    return np.array(times)[order] * 1e-9, [values[i] for i in order]


def test_recording_has_the_scene_the_plots_and_a_blueprint(recorded: tuple[Trajectory, Path]) -> None:
    _, path = recorded
    reader = rc.RrdReader(path)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    entities = {c.entity_path for c in reader.store().stream().to_chunks()}
    for entity in (
        "/world/springs",
        "/world/masses",
        "/world/bus",
        "/plots/position/x",
        "/plots/command/fcy",
        "/plots/interface/M0",
        "/plots/energy",
        "/plots/tips/tip_left_y",
    ):
        assert entity in entities


def test_mass_positions_round_trip(recorded: tuple[Trajectory, Path]) -> None:
    traj, path = recorded
    times, positions = _columns(path, "/world/masses", "Points2D:positions")
    np.testing.assert_allclose(times, np.arange(0, 1.2 + 1e-9, 0.02), atol=1e-12)  # 50 frames per second
    for t, frame in zip(times, positions, strict=True):
        k = round(t / traj.period_s)
        np.testing.assert_allclose(np.array(frame), traj.truth["mass_xy"][k], rtol=0, atol=FLOAT32_TOL)


def test_every_spring_is_drawn_between_its_nodes(recorded: tuple[Trajectory, Path]) -> None:
    traj, path = recorded
    _, strips = _columns(path, "/world/springs", "LineStrips2D:strips")
    assert all(len(frame) == 50 for frame in strips)
    masses = traj.truth["mass_xy"][-1]
    ends = np.array(strips[-1]).reshape(-1, 2)
    # every mass is the end of some spring in the last frame
    for p in masses:
        assert np.min(np.linalg.norm(ends - p, axis=1)) < FLOAT32_TOL


def test_scalars_keep_every_control_period(recorded: tuple[Trajectory, Path]) -> None:
    traj, path = recorded
    times, values = _columns(path, "/plots/position/y", "Scalars:scalars")
    assert len(times) == len(traj.time_s)
    np.testing.assert_allclose(np.ravel(values), traj.position[:, 1], rtol=0, atol=1e-12)
