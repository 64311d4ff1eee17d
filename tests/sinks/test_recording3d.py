"""The 3-D Rerun recording of a six-DOF run holds the run: read it back and compare with the
trajectory and with MuJoCo's own spring forces on the bus; the figure of the same run."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import rerun.chunk as rc
from blueprint_tree import UNIT_FIRST, read_tree
from conftest import SCENARIOS, png_size

from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.plants.base import PlantKind
from wbc_mujoco.plants.spacecraft6.figure import spatial_figure
from wbc_mujoco.plants.spacecraft6.lattice import spacecraft_springs
from wbc_mujoco.plants.spacecraft6.recording import TITLE_MAX, site_paths, write_recording3d
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks import palette
from wbc_mujoco.sinks.figures import figure_size_px, write_run_figure
from wbc_mujoco.sinks.rerun_blueprint import MAX_PLOTS_PER_TAB, WHOLE_RUN
from wbc_mujoco.sinks.window import manoeuvre_window

FLOAT32_TOL = 1e-6  # scene positions are float32 (~7 digits, |x| < 2 m)


@pytest.fixture(scope="module")
def slew(tmp_path_factory: pytest.TempPathFactory) -> Scenario:
    """The three-axis manoeuvre with its ramps over 0.1 s, run for 0.5 s."""
    text = (
        (SCENARIOS / "slew_3axis_3d.toml").read_text(encoding="utf-8").replace("duration_s = 2.0", "duration_s = 0.1")
    )
    path = tmp_path_factory.mktemp("s6") / "slew_quick.toml"
    path.write_text(text, encoding="utf-8")
    return dataclasses.replace(load_scenario(path), horizon_s=0.5)


@pytest.fixture(scope="module")
def run(slew: Scenario) -> Trajectory:
    return run_scenario(slew)


@pytest.fixture(scope="module")
def recorded(slew: Scenario, run: Trajectory, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_recording3d(run, slew.plant, tmp_path_factory.mktemp("rrd") / "slew.rrd", scenario=slew)


def _chunks(path: Path) -> list:
    return list(rc.RrdReader(path).store().stream().to_chunks())


def _columns(path: Path, entity: str, column: str) -> tuple[np.ndarray, list]:
    times, values = [], []
    for chunk in _chunks(path):
        batch = chunk.to_record_batch()
        if chunk.entity_path != entity or "sim_time" not in batch.schema.names or column not in batch.schema.names:
            continue
        times += [t.value for t in batch.column("sim_time")]
        values += batch.column(column).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.array(times)[order] * 1e-9, [values[i] for i in order]


def _samples(times: np.ndarray, traj: Trajectory) -> np.ndarray:
    k = np.rint(times / traj.period_s).astype(int)
    np.testing.assert_allclose(traj.time_s[k], times, atol=1e-9)
    return k


def test_the_kind_gives_its_recording_and_figure() -> None:
    kind = plant_kind("spacecraft6")
    assert kind.recorder() is write_recording3d
    assert type(kind).figure is not PlantKind.figure  # its own, not the base's refusal
    assert spatial_figure.__module__ == "wbc_mujoco.plants.spacecraft6.figure"


def test_recording_has_the_scene_the_plots_and_the_properties(recorded: Path, slew: Scenario) -> None:
    entities = {c.entity_path for c in _chunks(recorded)}
    expected = {f"/world/{e}" for e in ("bus", "bus/box", "nodes", "dumbbells", "springs", "target", "force", "torque")}
    expected |= {f"/plots/displacement/{a}/{p}" for a in "xyz" for p in ("bus", "reference", "tip_left", "tip_right")}
    expected |= {f"/plots/attitude/r{a}/bus" for a in "xyz"} | {"/plots/attitude/error_angle", "/plots/energy"}
    expected |= {f"/plots/waves/{loop}/b" for loop in ("x", "y", "z", "rx", "ry", "rz")}
    expected |= {"/plots/deflection/tip_left", "/plots/deflection/tip_right", "/plots/torque/M_cz"}
    assert expected <= entities, sorted(expected - entities)
    for chunk in _chunks(recorded):
        if chunk.entity_path == "/__properties/scenario":
            batch = chunk.to_record_batch()
            assert batch.column("kind").to_pylist() == [["spacecraft6"]]
            assert batch.column("spacecraft6.bus.mass_kg").to_pylist() == [[slew.plant.bus.mass_kg]]


def test_bus_pose_round_trips(recorded: Path, run: Trajectory) -> None:
    times, translation = _columns(recorded, "/world/bus", "Transform3D:translation")
    _, quaternion = _columns(recorded, "/world/bus", "Transform3D:quaternion")
    k = _samples(times, run)
    bus = run.truth["bus_qpos"][k]
    np.testing.assert_allclose(np.array(translation).reshape(-1, 3), bus[:, :3], rtol=0, atol=FLOAT32_TOL)
    xyzw = np.array(quaternion).reshape(-1, 4)  # Rerun's order
    np.testing.assert_allclose(xyzw, bus[:, [4, 5, 6, 3]], rtol=0, atol=FLOAT32_TOL)
    assert np.abs(bus[-1, 3:7] - [1.0, 0.0, 0.0, 0.0]).max() > 0.1  # it did turn


def test_spring_tensions_are_the_forces_mujoco_puts_on_the_bus(recorded: Path, run: Trajectory, slew: Scenario) -> None:
    """The logged tensions k (L - L0), from the recorded node centres and axes, of the root
    springs add up along their lines to the spring force MuJoCo applies to the bus
    (qfrc_passive, world axes; the scenario has no damping). Round-off of lengths ~1e-16 m
    times k ~ 1e3 N/m: 1e-9 N asked."""
    springs = spacecraft_springs(slew.plant)
    assert all(s.damping_ns_per_m == 0 for s in springs)
    times, logged = _columns(recorded, "/world/springs", "tension_n")
    k = _samples(times, run)
    logged = np.array(logged)
    assert logged.shape == (len(k), len(springs)) and np.abs(logged).max() > 1.0
    sites = site_paths(slew.plant, run, k)
    force = np.zeros((len(k), 3))
    for i, spring in enumerate(springs):
        a, b = sites[spring.end_a], sites[spring.end_b]
        length = np.linalg.norm(b - a, axis=1)
        np.testing.assert_allclose(logged[:, i], spring.stiffness_n_per_m * (length - spring.rest_length_m), atol=1e-9)
        if spring.is_root:
            force += logged[:, i, None] * (b - a) / length[:, None]
    np.testing.assert_allclose(force, run.truth["bus_spring_force"][k, :3], rtol=0, atol=1e-9)


def test_series_round_trip_and_decimation(slew: Scenario, run: Trajectory, tmp_path: Path) -> None:
    path = write_recording3d(run, slew.plant, tmp_path / "d.rrd", every=7)
    times, values = _columns(path, "/plots/attitude/rz/bus", "Scalars:scalars")
    k = _samples(times, run)
    n = len(run.time_s)
    np.testing.assert_array_equal(k, np.unique(np.append(np.arange(0, n, 7), n - 1)))
    np.testing.assert_array_equal(np.ravel(values), run.position[k, 5])
    times, b = _columns(path, "/plots/waves/rx/b", "Scalars:scalars")
    np.testing.assert_array_equal(np.ravel(b), run.waves[_samples(times, run), 1, 3])
    with pytest.raises(ParameterError, match="every = 0"):
        write_recording3d(run, slew.plant, tmp_path / "e.rrd", every=0)
    without_nodes = dataclasses.replace(run, truth={k: v for k, v in run.truth.items() if k != "node_xyz"})
    with pytest.raises(ParameterError, match="every node recorded"):
        write_recording3d(without_nodes, slew.plant, tmp_path / "f.rrd")
    assert not (tmp_path / "e.rrd").exists() and not (tmp_path / "f.rrd").exists()


def test_the_figure_of_a_six_dof_run(slew: Scenario, run: Trajectory, tmp_path: Path) -> None:
    path = write_run_figure(slew, run, tmp_path / "slew.png")
    assert png_size(path) == figure_size_px(4)


# the unit of every plotted entity of a six-DOF recording, by path prefix (the module docstring's table)
UNITS = (
    ("/plots/displacement/", "m"),
    ("/plots/attitude/", "rad"),
    ("/plots/deflection/", "m"),
    ("/plots/force/", "N"),
    ("/plots/torque/", "N m"),
    ("/plots/interface/", "N"),
    ("/plots/interface_moment/", "N m"),
    ("/plots/waves/r", "rad"),
    ("/plots/waves/", "m"),
    ("/plots/energy", "J"),
)


def _unit(entity: str) -> str:
    return next(unit for prefix, unit in UNITS if entity.startswith(prefix))


def test_plots_are_in_tabs_of_at_most_six_with_short_titles_of_one_unit(recorded: Path) -> None:
    """Like the planar kind: tabs on the manoeuvre and a "whole run" one, each with at most
    six plots; every title short enough not to be cut, its quantity's unit first, and one
    unit per plot (two would share one axis)."""
    tree = read_tree(recorded)
    tabs = tree.tabs()
    assert len(tabs) >= 2 and tabs[-1].name == WHOLE_RUN
    assert all(0 < len(tree.views_under(t)) <= MAX_PLOTS_PER_TAB for t in tabs), [t.name for t in tabs]
    plotted = {c.entity_path for c in _chunks(recorded) if c.entity_path.startswith("/plots/")}
    plotted = {e for e in plotted if not any(o != e and o.startswith(e + "/") for o in plotted)}  # leaves
    in_tabs = [v for t in tabs[:-1] for v in tree.views_under(t)]
    assert {e for e in plotted if any(v.shows(e) for v in in_tabs)} == plotted  # the manoeuvre tabs show it all
    for view in tree.time_series():
        shown = {_unit(e) for e in plotted if view.shows(e)}
        assert len(shown) == 1, (view.name, shown)
        assert len(view.name) <= TITLE_MAX and UNIT_FIRST.match(view.name), view.name
        assert f"({shown.pop()})" in view.name, view.name


def _static_colour(path: Path, entity: str, column: str) -> tuple[int, int, int]:
    for chunk in _chunks(path):
        batch = chunk.to_record_batch()
        if chunk.entity_path == entity and "sim_time" not in batch.schema.names and column in batch.schema.names:
            packed = batch.column(column).to_pylist()[0][0]
            return packed >> 24 & 255, packed >> 16 & 255, packed >> 8 & 255
    raise AssertionError(f"no {column} at {entity}")


def test_a_quantity_has_the_planar_kinds_colour(recorded: Path) -> None:
    """One palette across kinds: the bus and each tip the colour of that point everywhere
    (in every displacement plot and its path, as in the planar recording), not one per axis;
    a component x, y, z its own colour in every load plot, as the planar f_cx, f_cy."""
    for point in ("bus", "tip_left", "tip_right"):
        for a in "xyz":
            assert _static_colour(recorded, f"/plots/displacement/{a}/{point}", "SeriesLines:colors") == palette.rgb(
                point
            )
        assert _static_colour(recorded, f"/world/paths/{point}", "LineStrips3D:colors") == palette.rgb(point)
    assert _static_colour(recorded, "/world/bus/box", "Boxes3D:colors") == palette.rgb("bus")
    for a in "xyz":
        for entity in (f"/plots/force/f_c{a}", f"/plots/interface/f_0{a}", f"/plots/torque/M_c{a}"):
            assert _static_colour(recorded, entity, "SeriesLines:colors") == palette.rgb(a)
    assert _static_colour(recorded, "/plots/displacement/x/reference", "SeriesLines:colors") == palette.rgb("reference")


@pytest.mark.slow
def test_the_quiet_tail_is_thinned_like_the_planar_kinds(tmp_path: Path) -> None:
    """After the manoeuvre window a six-DOF recording keeps, of each bin of 50 periods, the
    smallest and the largest sample of a series, and 10 scene frames a second (40 s of
    fig09_3d were 50 MB with every period of everything)."""
    scenario = dataclasses.replace(load_scenario(SCENARIOS / "fig09_3d.toml"), horizon_s=12.0)
    traj = run_scenario(scenario)
    path = write_recording3d(traj, scenario.plant, tmp_path / "tail.rrd")
    end = manoeuvre_window(traj).end_s
    assert end < 8.0  # a quiet tail of 4 s or more
    times, values = _columns(path, "/plots/displacement/x/bus", "Scalars:scalars")
    k = _samples(times, traj)
    x = traj.truth["bus_qpos"][:, 0] - traj.truth["bus_qpos"][0, 0]
    np.testing.assert_array_equal(np.ravel(values), x[k])
    inside, start = k[times <= end + 1e-9], int(np.searchsorted(traj.time_s, end, side="right"))
    np.testing.assert_array_equal(inside, np.arange(len(inside)))  # every period in the window
    for b in range(start, len(x), 50):  # each tail bin: its extremes are kept
        chunk = x[b : b + 50]
        assert chunk.min() in x[k[(k >= b) & (k < b + 50)]] and chunk.max() in x[k[(k >= b) & (k < b + 50)]]
    assert np.sum(k >= start) <= 2 * math.ceil((len(x) - start) / 50) + 2
    frames, _ = _columns(path, "/world/bus", "Transform3D:translation")
    quiet = frames[frames > end + 0.1]
    assert len(quiet) > 20 and np.all(np.diff(quiet) > 0.099)  # 10 frames a second after the window
