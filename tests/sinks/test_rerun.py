"""The Rerun recording holds the run: read it back and compare with the trajectory and
with independent computations (spring tensions against MuJoCo's own spring forces)."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import mujoco
import numpy as np
import pytest
import rerun.chunk as rc
from conftest import run

import wbc_mujoco
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar import recording as rerun_log
from wbc_mujoco.plants.planar.lattice import node_position, spacecraft_springs
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.recording import TENSION_COMPRESSED, TENSION_NEUTRAL, TENSION_STRETCHED, write_recording

HORIZON_S = 1.2
FLOAT32_TOL = 1e-6  # positions are stored as float32 (~7 significant digits, |x| < 2 m)
EVERY = 7


@pytest.fixture(scope="module")
def short_run(fig09: Scenario) -> Trajectory:
    return run(dataclasses.replace(fig09, horizon_s=HORIZON_S))


@pytest.fixture(scope="module")
def recorded(fig09: Scenario, short_run: Trajectory, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_recording(short_run, fig09.plant, tmp_path_factory.mktemp("rrd") / "fig09.rrd", scenario=fig09)


def _chunks(path: Path) -> list:
    return list(rc.RrdReader(path).store().stream().to_chunks())


def _columns(path: Path, entity: str, column: str) -> tuple[np.ndarray, list]:
    """(times in s, values) of a temporal column, in time order."""
    times, values = [], []
    for chunk in _chunks(path):
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        if "sim_time" not in batch.schema.names or column not in batch.schema.names:
            continue  # the static style chunk
        times += [t.value for t in batch.column("sim_time")]
        values += batch.column(column).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.array(times)[order] * 1e-9, [values[i] for i in order]


def _property(path: Path, name: str) -> dict:
    for chunk in _chunks(path):
        if chunk.entity_path == f"/__properties/{name}":
            batch = chunk.to_record_batch()
            return {k: batch.column(k).to_pylist()[0] for k in batch.schema.names if not k.startswith("rerun.")}
    raise AssertionError(f"no property {name}")


def _sample_index(times: np.ndarray, traj: Trajectory) -> np.ndarray:
    k = np.rint(times / traj.period_s).astype(int)
    np.testing.assert_allclose(traj.time_s[k], times, atol=1e-9)  # logged times are sample times
    return k


def test_recording_has_the_entities_properties_and_one_blueprint(recorded: Path, fig09: Scenario) -> None:
    reader = rc.RrdReader(recorded)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    entities = {c.entity_path for c in _chunks(recorded)}
    expected = [
        "/world/bus",
        "/world/bus/outline",
        "/world/bus/bar",
        "/world/springs",
        "/world/masses",
        "/world/target",
        "/world/target/outline",
        "/world/force",
        "/world/scale",
        "/plots/deflection/tip_left",
        "/plots/deflection/tip_right",
        "/world/paths/bus",
        "/plots/energy",
        "/plots/force/f_cx",
        "/plots/force/f_cy",
        "/plots/torque/M_c",
        "/plots/interface/f_0x",
        "/plots/interface/f_0y",
        "/plots/interface_moment/M_0",
    ]
    for axis in ("x", "y", "theta"):
        expected += [f"/plots/displacement/{axis}/bus", f"/plots/displacement/{axis}/_reference"]
        expected += [f"/plots/waves/{axis}/{w}" for w in ("a", "b", "_half_reference")]
    for axis in ("x", "y"):
        expected += [f"/plots/displacement/{axis}/{tip}" for tip in ("tip_left", "tip_right")]
    assert set(expected) <= entities, sorted(set(expected) - entities)

    scenario = _property(recorded, "scenario")
    assert scenario["id"] == [fig09.id]
    assert scenario["spacecraft.bus.mass_kg"] == [fig09.plant.bus.mass_kg]
    assert scenario["controller.k0x_n_per_m"] == [fig09.controller.k0x_n_per_m]
    assert scenario["simulation.integrator"] == [fig09.simulation.integrator]
    versions = _property(recorded, "versions")
    assert versions["mujoco"] == [mujoco.__version__] and versions["wbc_mujoco"] == [wbc_mujoco.__version__]


def test_blueprint_opens_on_the_scene_beside_the_paper_groups(recorded: Path) -> None:
    reader = rc.RrdReader(recorded)
    views, containers = {}, set()
    for chunk in reader.store(store=reader.blueprints()[0]).stream().to_chunks():
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "ViewBlueprint:display_name" in names:
            views[batch.column("ViewBlueprint:display_name").to_pylist()[0][0]] = batch.column(
                "ViewBlueprint:space_origin"
            ).to_pylist()[0][0]
        if "ContainerBlueprint:display_name" in names:
            containers.add(batch.column("ContainerBlueprint:display_name").to_pylist()[0][0])
    assert [o for name, o in views.items() if name.startswith("spacecraft")] == ["world"]
    assert {"displacements", "forces and torque", "waves and energy", "whole run"} <= containers
    entities = {c.entity_path for c in _chunks(recorded)}
    for name, origin in views.items():  # every view shows something that was logged
        assert any(e == f"/{origin}" or e.startswith(f"/{origin}/") for e in entities), name


def test_bus_pose_round_trips_at_the_logged_times(recorded: Path, short_run: Trajectory) -> None:
    traj = short_run
    times, translation = _columns(recorded, "/world/bus", "Transform3D:translation")
    _, quaternion = _columns(recorded, "/world/bus", "Transform3D:quaternion")
    np.testing.assert_allclose(times, np.arange(0, HORIZON_S + 1e-9, 0.02), atol=1e-12)  # 50 frames per second
    k = _sample_index(times, traj)
    bus = traj.truth["bus_qpos"][k]
    translation = np.array(translation).reshape(len(k), 3)
    np.testing.assert_allclose(translation[:, :2], bus[:, :2], rtol=0, atol=FLOAT32_TOL)
    np.testing.assert_array_equal(translation[:, 2], 0.0)
    q = np.array(quaternion).reshape(len(k), 4)  # x, y, z, w: a rotation about z by theta
    np.testing.assert_allclose(q[:, :2], 0.0, atol=0)
    np.testing.assert_allclose(2 * np.arctan2(q[:, 2], q[:, 3]), bus[:, 2], rtol=0, atol=FLOAT32_TOL)
    # the bus series keep every control period, in float64
    times, values = _columns(recorded, "/plots/displacement/x/bus", "Scalars:scalars")
    assert len(times) == len(traj.time_s)
    np.testing.assert_array_equal(np.ravel(values), traj.position[:, 0])
    factor = _property(recorded, "drawing")["theta_factor"][0]  # rad or mrad, by magnitude
    np.testing.assert_array_equal(
        np.ravel(_columns(recorded, "/plots/displacement/theta/bus", "Scalars:scalars")[1]),
        factor * traj.position[:, 2],
    )


def test_mass_positions_and_waves_round_trip(recorded: Path, short_run: Trajectory) -> None:
    traj = short_run
    times, positions = _columns(recorded, "/world/masses", "Points2D:positions")
    for k, frame in zip(_sample_index(times, traj), positions, strict=True):
        np.testing.assert_allclose(np.array(frame), traj.truth["mass_xy"][k], rtol=0, atol=FLOAT32_TOL)
    times, b = _columns(recorded, "/plots/waves/y/b", "Scalars:scalars")
    np.testing.assert_array_equal(np.ravel(b), traj.waves[_sample_index(times, traj), 1, 1])
    times, fc = _columns(recorded, "/plots/force/f_cy", "Scalars:scalars")
    np.testing.assert_array_equal(np.ravel(fc), traj.command[_sample_index(times, traj), 1])
    # a tip is the mean of its outer column's two masses, shown as displacement from its start
    outer = [traj.meta["mass_names"].index(nm.mass_body("left", 5, row)) for row in nm.ROWS]
    tip = traj.truth["mass_xy"][:, outer, 0].mean(axis=1)
    times, x = _columns(recorded, "/plots/displacement/x/tip_left", "Scalars:scalars")
    np.testing.assert_allclose(np.ravel(x), (tip - tip[0])[_sample_index(times, traj)], rtol=0, atol=1e-15)


def _node_xy(fig09: Scenario, traj: Trajectory, node: tuple, k: np.ndarray) -> np.ndarray:
    """(F, 2) world position of a lattice node, from the trajectory (our own transcription)."""
    side, column, row = node
    if column == 0:  # an attachment point, carried by the bus
        ax, ay = node_position(fig09.plant, side, 0, row)
        x, y, th = traj.truth["bus_qpos"][k].T
        return np.column_stack([x + np.cos(th) * ax - np.sin(th) * ay, y + np.sin(th) * ax + np.cos(th) * ay])
    return traj.truth["mass_xy"][k, traj.meta["mass_names"].index(nm.mass_body(side, column, row))]


def test_spring_tensions_are_the_forces_mujoco_puts_on_the_bus(
    recorded: Path, short_run: Trajectory, fig09: Scenario
) -> None:
    """Tension k (L - L0), L0 the length at t = 0 (the run starts at rest); the root
    springs' tensions along their lines add up to the spring force MuJoCo applies to the
    bus slide joints (qfrc_passive; Table 1 has no damping)."""
    traj = short_run
    springs = spacecraft_springs(fig09.plant)
    assert all(sp.damping_ns_per_m == 0 for sp in springs)
    times, logged = _columns(recorded, "/world/springs", "tension_n")
    k = _sample_index(times, traj)
    logged = np.array(logged)
    assert logged.shape == (len(k), len(springs))
    force_on_bus = np.zeros((len(k), 2))
    for s, sp in enumerate(springs):
        a, b = _node_xy(fig09, traj, sp.node_a, k), _node_xy(fig09, traj, sp.node_b, k)
        rest = np.linalg.norm(
            _node_xy(fig09, traj, sp.node_b, np.array([0])) - _node_xy(fig09, traj, sp.node_a, np.array([0]))
        )
        length = np.linalg.norm(b - a, axis=1)
        tension = sp.stiffness_n_per_m * (length - rest)
        np.testing.assert_allclose(logged[:, s], tension, rtol=0, atol=1e-8)  # 1e4 N/m x 1e-12 m
        if sp.is_root:  # the spring pulls the bus towards its far end
            force_on_bus += tension[:, None] * (b - a) / length[:, None]
    assert np.abs(logged).max() > 1.0  # the manoeuvre loads the springs
    np.testing.assert_allclose(force_on_bus, traj.truth["bus_spring_force"][k, :2], rtol=0, atol=1e-8)

    # the colour is the documented diverging map of tension / T_scale, T_scale the 75th
    # percentile of each frame's largest |tension| (the whole 1.2 s run is in the window)
    _, colours = _columns(recorded, "/world/springs", "LineStrips3D:colors")
    rgb = np.array([[(c >> 24 & 255, c >> 16 & 255, c >> 8 & 255) for c in frame] for frame in colours], dtype=float)
    scale = _property(recorded, "drawing")["tension_colour_scale_n"][0]
    assert scale == pytest.approx(np.percentile(np.abs(logged).max(axis=1), 75), rel=1e-12)
    assert scale < np.abs(logged).max()  # the peaks saturate: the rest of the run keeps its colours
    neutral = np.array(TENSION_NEUTRAL, dtype=float)
    for end, sign in ((TENSION_STRETCHED, 1.0), (TENSION_COMPRESSED, -1.0)):
        span = np.array(end, dtype=float) - neutral
        c = int(np.argmax(np.abs(span)))
        u = (rgb[..., c] - neutral[c]) / span[c]
        mask = (sign * logged > 0) & (np.abs(logged) <= scale)
        np.testing.assert_allclose(sign * u[mask] * scale, logged[mask], atol=scale / abs(span[c]))  # uint8 steps
        np.testing.assert_array_equal(u[sign * logged > scale], 1.0)  # beyond T_scale: the full colour
    np.testing.assert_array_equal(rgb[0], np.broadcast_to(neutral, rgb[0].shape))  # at rest: all neutral


def test_decimation_keeps_every_nth_period_and_the_last(fig09: Scenario, short_run: Trajectory, tmp_path: Path) -> None:
    path = write_recording(short_run, fig09.plant, tmp_path / "d.rrd", every=EVERY)
    times, values = _columns(path, "/plots/displacement/y/bus", "Scalars:scalars")
    k = _sample_index(times, short_run)
    n = len(short_run.time_s)
    np.testing.assert_array_equal(k, np.unique(np.append(np.arange(0, n, EVERY), n - 1)))
    np.testing.assert_array_equal(np.ravel(values), short_run.position[k, 1])
    frames, _ = _columns(path, "/world/masses", "Points2D:positions")
    assert set(_sample_index(frames, short_run)) <= set(k)  # scene frames are logged samples
    with pytest.raises(ValueError, match="every = 0"):
        write_recording(short_run, fig09.plant, tmp_path / "e.rrd", every=0)


@pytest.mark.parametrize("exception", [RuntimeError, KeyboardInterrupt])
def test_an_interrupted_write_leaves_no_file(
    fig09: Scenario, short_run: Trajectory, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, exception: type
) -> None:
    calls = []
    real = rerun_log._scalars

    def failing(*args: object) -> None:
        calls.append(1)
        if len(calls) == 5:  # mid-way through the series, after the scene was sent
            raise exception("interrupted")
        real(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(rerun_log, "_scalars", failing)
    target = tmp_path / "new.rrd"
    with pytest.raises(exception):
        write_recording(short_run, fig09.plant, target)
    assert not target.exists()
    old = tmp_path / "old.rrd"
    old.write_bytes(b"previous recording")
    calls.clear()
    with pytest.raises(exception):
        write_recording(short_run, fig09.plant, old)
    assert old.read_bytes() == b"previous recording"  # replaced only by a whole new file
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.rrd"]  # no temporary left behind


def test_the_viewer_of_the_installed_version_loads_the_recording(recorded: Path) -> None:
    """The rerun CLI shipped with the installed rerun-sdk (the viewer's own loader) reads the file."""
    rerun_cli = Path(sys.executable).parent / "rerun"
    if not rerun_cli.exists():
        pytest.skip("the rerun CLI is not installed beside this Python")
    version = subprocess.run([rerun_cli, "--version"], capture_output=True, text=True, timeout=60).stdout
    assert f" {metadata.version('rerun-sdk')} " in version, version
    result = subprocess.run(
        [rerun_cli, "rrd", "verify", str(recorded)],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "RERUN_ANALYTICS": "0"},
    )
    assert result.returncode == 0, result.stderr
    assert "verified without error" in result.stdout + result.stderr
