"""The sinks draw the spacecraft-grade actuators: the recording's thruster arrows (one per
firing thruster, at its nozzle, along its plume, as long as its thrust) and wheel series
read back, and the figure's thrust and wheel panels."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import rerun.chunk as rc
from blueprint_tree import read_tree
from conftest import SCENARIOS, png_size
from figure_checks import assert_panels_apart
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.plants.spacecraft6.figure import spatial_figure
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import figure_size_px, spacecraft_figure, write_run_figure
from wbc_mujoco.sinks.hardware_drawing import THRUST_ARROW_M_PER_N
from wbc_mujoco.sinks.recording import write_recording

FLOAT32_TOL = 1e-5  # arrows are float32: positions ~1 m to 7 digits


@pytest.fixture(scope="module")
def flight() -> Scenario:
    scenario = load_scenario(SCENARIOS / "fig09_flight_like.toml")
    return dataclasses.replace(scenario, horizon_s=7.0)


@pytest.fixture(scope="module")
def flight_run(flight: Scenario) -> Trajectory:
    return run_scenario(flight)


@pytest.fixture(scope="module")
def flight_rrd(flight: Scenario, flight_run: Trajectory, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_recording(flight_run, flight.plant, tmp_path_factory.mktemp("rrd") / "flight.rrd", scenario=flight)


WHEEL_UNITS = {"/plots/wheel/speed": "(rad/s)", "/plots/wheel/momentum": "(N m s)"}


def test_wheel_speed_and_momentum_have_plots_of_their_own(flight_rrd: Path) -> None:
    """Different units, different axes: on one axis the momentum (two orders smaller than the
    speed) reads as a flat line. Each wheel series has a plot, no plot shows both, and the
    plot's title names the unit of what it shows."""
    entities = {c.entity_path for c in rc.RrdReader(flight_rrd).store().stream().to_chunks()}
    assert set(WHEEL_UNITS) <= entities
    views = read_tree(flight_rrd).time_series()
    for entity, unit in WHEEL_UNITS.items():
        showing = [v for v in views if v.shows(entity)]
        assert showing, entity
        for v in showing:
            assert [e for e in WHEEL_UNITS if v.shows(e)] == [entity], v.name
            assert unit in v.name and "wheel" in v.name, v.name


def _temporal(path: Path, entity: str, column: str) -> tuple[list, list]:
    times, values = [], []
    for chunk in rc.RrdReader(path).store().stream().to_chunks():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        if "sim_time" in batch.schema.names and column in batch.schema.names:
            times += [t.value * 1e-9 for t in batch.column("sim_time")]
            values += batch.column(column).to_pylist()
    return times, values


def test_recording_draws_each_firing_thruster_at_its_nozzle(flight_run: Trajectory, flight_rrd: Path):
    traj, path = flight_run, flight_rrd
    times, origins = _temporal(path, "/world/thrusters", "Arrows3D:origins")
    _, vectors = _temporal(path, "/world/thrusters", "Arrows3D:vectors")
    assert len(times) > 10
    meta = traj.meta["thrusters"]
    fired_frames = 0
    for t, frame_origins, frame_vectors in zip(times, origins, vectors, strict=True):
        k = int(round(t / traj.period_s))
        thrust, (x, y, th) = traj.truth["thrust_n"][k], traj.truth["bus_qpos"][k]
        firing = np.flatnonzero(thrust > 0)
        assert len(frame_origins) == firing.size  # one arrow per firing thruster, none for the others
        fired_frames += firing.size > 0
        c, s = np.cos(th), np.sin(th)
        for i, o, v in zip(firing, frame_origins, frame_vectors, strict=True):
            px, py = meta[i]["position_m"]
            ux, uy = meta[i]["direction"]
            np.testing.assert_allclose(o, [x + c * px - s * py, y + s * px + c * py, 0.0], atol=FLOAT32_TOL)
            plume = -np.array([c * ux - s * uy, s * ux + c * uy, 0.0]) * thrust[i] * THRUST_ARROW_M_PER_N
            np.testing.assert_allclose(v, plume, atol=FLOAT32_TOL)
    assert fired_frames > 5
    t_speed, speed = _temporal(path, "/plots/wheel/speed", "Scalars:scalars")
    k = np.rint(np.array(t_speed) / traj.period_s).astype(int)
    np.testing.assert_array_equal(np.ravel(speed), traj.truth["wheel_speed_rad_s"][k])
    _, total = _temporal(path, "/plots/thrust/total", "Scalars:scalars")
    np.testing.assert_allclose(np.ravel(total), traj.truth["thrust_n"][k].sum(axis=1), rtol=1e-15)


@pytest.mark.slow
def test_figure_gains_the_thrust_and_wheel_panels(flight: Scenario, flight_run: Trajectory, tmp_path: Path):
    path = write_run_figure(flight, flight_run, tmp_path / "flight.png")
    assert png_size(path) == figure_size_px(5)  # three rows, the deflection's, the thrust and the wheel's
    fig = spacecraft_figure(flight_run)
    titles = [ax.get_title() for ax in fig.axes]
    assert any("thrusters" in t for t in titles) and any("reaction wheel" in t for t in titles)
    thrust_ax = next(ax for ax in fig.axes if "thrusters" in ax.get_title())
    assert thrust_ax.get_ylabel() == "thrust (N)"
    assert_panels_apart(fig)


def _panel(fig: Figure, title: str) -> Axes:
    (ax,) = [ax for ax in fig.axes if ax.get_title().startswith(title)]
    return ax


def _direction_name(u: list[float]) -> str:
    (axis,) = np.flatnonzero(np.abs(u) > 0.5)  # the default sets' jets lie along an axis
    return ("+" if u[axis] > 0 else "-") + "xyz"[axis]


def _check_jet_groups(fig: Figure, traj: Trajectory) -> int:
    """One line per force direction the set's geometry has, each the sum of its jets' thrust
    and labelled with its direction; the legend inside the panel. How many directions."""
    ax = _panel(fig, "thrusters")
    directions: dict[str, list[int]] = {}
    for i, jet in enumerate(traj.meta["thrusters"]):
        directions.setdefault(_direction_name(jet["direction"]), []).append(i)
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert sorted(label.split(":")[0] for label in labels) == sorted(directions)  # one entry per direction
    step = round(ax.get_lines()[0].get_xdata()[1] / traj.period_s)  # the figure's thinning
    for line in ax.get_lines():
        jets = directions[line.get_label().split(":")[0]]
        np.testing.assert_allclose(line.get_ydata(), traj.truth["thrust_n"][::step, jets].sum(axis=1), rtol=1e-12)
    assert any(np.ptp(line.get_ydata()) > 0 for line in ax.get_lines())
    fig.canvas.draw()
    inside, legend = ax.get_window_extent(), ax.get_legend().get_window_extent()
    assert inside.x0 <= legend.x0 and legend.x1 <= inside.x1 and inside.y0 <= legend.y0 and legend.y1 <= inside.y1
    return len(directions)


def test_planar_jets_are_grouped_by_direction(flight_run: Trajectory) -> None:
    """The eight corner jets: four directions (two jets each), one legend entry each."""
    assert _check_jet_groups(spacecraft_figure(flight_run), flight_run) == 4
    assert len(flight_run.meta["thrusters"]) == 8


@pytest.mark.slow
def test_six_dof_jets_are_grouped_by_direction() -> None:
    """The twelve-jet box set: six directions, one legend entry each."""
    scenario = load_scenario(SCENARIOS / "slew_3axis_3d_thrusters.toml")
    traj = run_scenario(dataclasses.replace(scenario, horizon_s=1.0))
    fig = spatial_figure(traj, scenario.title)
    assert _check_jet_groups(fig, traj) == 6
    assert_panels_apart(fig)
    assert len(traj.meta["thrusters"]) == 12


def test_wheel_panel_reads_speed_and_momentum_on_two_labelled_axes(flight_run: Trajectory) -> None:
    """Speed (rad/s) on the left axis, momentum (N m s) on a twin right axis: each axis names
    its unit, the two lines differ in colour and style, and one legend names both."""
    fig = spacecraft_figure(flight_run)
    ax = _panel(fig, "reaction wheel")
    (twin,) = [other for other in ax.get_shared_x_axes().get_siblings(ax) if other is not ax]
    assert "(rad/s)" in ax.get_ylabel() and "(N m s)" in twin.get_ylabel()
    (speed,), (momentum,) = ax.get_lines(), twin.get_lines()
    assert speed.get_color() != momentum.get_color() and speed.get_linestyle() != momentum.get_linestyle()
    step = round(speed.get_xdata()[1] / flight_run.period_s)
    np.testing.assert_array_equal(speed.get_ydata(), flight_run.truth["wheel_speed_rad_s"][::step])
    np.testing.assert_array_equal(momentum.get_ydata(), flight_run.truth["wheel_momentum_nms"][::step])
    legends = [a.get_legend() for a in (ax, twin) if a.get_legend() is not None]
    assert len(legends) == 1
    assert [t.get_text() for t in legends[0].get_texts()] == [speed.get_label(), momentum.get_label()]


def test_a_wheel_sets_panel_has_each_wheel_on_both_axes() -> None:
    """The four-wheel pyramid: each wheel's speed on the left axis and momentum on the right,
    one colour per wheel on both, one legend naming all of them."""
    scenario = load_scenario(SCENARIOS / "slew_3axis_3d_wheels.toml")
    traj = run_scenario(dataclasses.replace(scenario, horizon_s=0.5))
    fig = spatial_figure(traj, scenario.title)
    ax = _panel(fig, "reaction wheels")
    (twin,) = [other for other in ax.get_shared_x_axes().get_siblings(ax) if other is not ax]
    assert "(rad/s)" in ax.get_ylabel() and "(N m s)" in twin.get_ylabel()
    n = traj.truth["wheel_speed_rad_s"].shape[1]
    assert n == 4 and len(ax.get_lines()) == len(twin.get_lines()) == n
    step = round(ax.get_lines()[0].get_xdata()[1] / traj.period_s)
    for i, (speed, momentum) in enumerate(zip(ax.get_lines(), twin.get_lines(), strict=True)):
        np.testing.assert_array_equal(speed.get_ydata(), traj.truth["wheel_speed_rad_s"][::step, i])
        np.testing.assert_array_equal(momentum.get_ydata(), traj.truth["wheel_momentum_nms"][::step, i])
        assert speed.get_color() == momentum.get_color() and speed.get_linestyle() != momentum.get_linestyle()
    assert len({line.get_color() for line in ax.get_lines()}) == n
    assert len(twin.get_legend().get_texts()) == 2 * n
    assert_panels_apart(fig)
