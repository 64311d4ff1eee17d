"""Every panel of a figure reads at its default size: jets grouped by the direction of their
force, with a legend of one entry per direction that fits in its panel; the tips' deflection
from the rigid motion on its own panel (planar and six-DOF), equal to the tip less the
rigid-body position computed here from the truth arrays; round-off never stretched to a
panel's full height (a quantity whose whole range is below the resolution is drawn on at
least that span, and its panel says so)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import SCENARIOS
from figure_checks import assert_panels_apart
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy.spatial.transform import Rotation

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.plants.spacecraft6.figure import spatial_figure
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import RESOLUTION, hold_resolution, spacecraft_figure

METRES = {"m": 1.0, "mm": 1e3, "µm": 1e6}  # the units a length may be drawn in
RADIANS = {"rad": 1.0, "mrad": 1e3}
SCALES = {  # a panel's unit -> (the quantity's SI unit, the factor it is drawn with)
    **{unit: ("m", factor) for unit, factor in METRES.items()},
    **{unit: ("rad", factor) for unit, factor in RADIANS.items()},
    "N": ("N", 1.0),
    "N m": ("N m", 1.0),
}


def _short(name: str, horizon_s: float) -> Trajectory:
    return run_scenario(dataclasses.replace(load_scenario(SCENARIOS / name), horizon_s=horizon_s))


@pytest.fixture(scope="module")
def z_move() -> Trajectory:
    """A six-DOF translation along z: x, y and the attitude stay at round-off."""
    return _short("z_translation_3d.toml", 0.5)


def _panel(fig: Figure, title: str) -> Axes:
    (ax,) = [ax for ax in fig.axes if ax.get_title().startswith(title)]
    return ax


def _step(ax: Axes, traj: Trajectory) -> int:
    """The figure's thinning, read from the time of its second sample."""
    return round(ax.get_lines()[0].get_xdata()[1] / traj.period_s)


def _unit(label: str) -> str:
    return label[label.rindex("(") + 1 : label.rindex(")")]


def _rigid_deflection_6(traj: Trajectory, tip: str) -> np.ndarray:
    """The tip less where the bus pose carries its starting offset, in bus axes (scipy's rotations)."""
    bus = traj.truth["bus_qpos"]
    turn = Rotation.from_quat(bus[:, 3:7], scalar_first=True)
    p = traj.truth[tip]
    rigid = bus[:, :3] + turn.apply(p[0] - bus[0, :3])
    return turn.inv().apply(p - rigid)


def test_six_dof_figure_has_the_tips_deflection_from_the_rigid_motion(z_move: Trajectory) -> None:
    fig = spatial_figure(z_move)
    ax = _panel(fig, "tip deflection")
    factor = METRES[_unit(ax.get_ylabel())]
    step = _step(ax, z_move)
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert len(lines) == 3 * len(z_move.meta["tips"])
    for tip in z_move.meta["tips"]:
        expected = _rigid_deflection_6(z_move, tip)
        for i, axis in enumerate(("x_b", "y_b", "z_b")):
            line = lines[f"{tip.split('_')[1]} tip, {axis}"]
            np.testing.assert_allclose(line.get_ydata(), factor * expected[::step, i], rtol=0, atol=1e-12)
        assert np.abs(expected[:, 2]).max() > 1e-4  # the push along z bends the panels out of their plane


def _rigid_deflection_planar(traj: Trajectory) -> dict[str, np.ndarray]:
    bus = traj.truth["bus_qpos"]
    c, s = np.cos(bus[:, 2]), np.sin(bus[:, 2])
    turn = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (N, 2, 2) bus -> world
    out = {}
    for name, masses in traj.meta["tips"].items():
        p = traj.truth["mass_xy"][:, masses].mean(axis=1)
        rigid = bus[:, :2] + turn @ (p[0] - bus[0, :2])
        out[name] = np.einsum("nji,nj->ni", turn, p - rigid)
    return out


def test_planar_figure_has_the_tips_deflection_from_the_rigid_motion(fig09_run: Trajectory) -> None:
    fig = spacecraft_figure(fig09_run)
    ax = _panel(fig, "tip deflection")
    factor = METRES[_unit(ax.get_ylabel())]
    step = _step(ax, fig09_run)
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert len(lines) == 4
    for name, expected in _rigid_deflection_planar(fig09_run).items():
        side = name.split("_")[1]
        for i, axis in enumerate(("x_b", "y_b")):
            line = lines[f"{side} tip, {axis}"]
            np.testing.assert_allclose(line.get_ydata(), factor * expected[::step, i], rtol=0, atol=1e-12)
    assert np.abs(expected).max() > 1e-4  # the manoeuvre does bend the panels
    assert factor > 1.0  # millimetres of vibration are not drawn at the metre scale of the motion


def test_round_off_is_drawn_on_the_resolution_span(z_move: Trajectory) -> None:
    """A z translation: the attitude and the torque asked are round-off, and so is every
    point's displacement along some axis (checked here from the truth). A panel whose whole range is below the
    resolution spans at least the resolution, in its own unit, and says so; a panel with
    signal on it (z, the force) is autoscaled and says nothing."""
    bus = z_move.truth["bus_qpos"]
    points = [bus[:, :3], *(z_move.truth[tip] for tip in z_move.meta["tips"])]
    reference = z_move.reference
    ranges = {  # the range of everything a panel draws, all its lines together
        f"{axis} displacement": np.ptp(np.concatenate([*(p[:, i] - p[0, i] for p in points), reference[:, i]]))
        for i, axis in enumerate("xyz")
    }
    ranges["attitude"] = np.ptp(np.concatenate([z_move.position[:, 3:6], reference[:, 3:6]]))
    ranges["input f_c"], ranges["input M_c"] = np.ptp(z_move.command[:, :3]), np.ptp(z_move.command[:, 3:])
    assert ranges["attitude"] < RESOLUTION["rad"] and ranges["input M_c"] < RESOLUTION["N m"]
    assert ranges["z displacement"] > 0.01 and ranges["input f_c"] > 1.0
    assert any(ranges[f"{axis} displacement"] < RESOLUTION["m"] for axis in "xy")
    fig = spatial_figure(z_move)
    for title, whole in ranges.items():
        ax = _panel(fig, title)
        unit = _unit(ax.get_ylabel())
        base, factor = SCALES[unit]
        resolution = RESOLUTION[base]
        low, high = ax.get_ylim()
        if whole < resolution:
            assert high - low >= resolution * factor * (1 - 1e-9), title
            assert any("below" in text.get_text() and "resolution" in text.get_text() for text in ax.texts)
        else:
            assert not ax.texts
            assert high - low < 2 * whole * factor, title  # autoscaled to the motion


def test_a_pointing_panel_of_round_off_is_floored() -> None:
    """A 5e-15 rad wobble drawn in mrad: the axis spans the resolution (in mrad), not 1e-11."""
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    wobble = 5e-15 * np.sin(np.linspace(0.0, 20.0, 200))
    ax.plot(np.arange(200), RADIANS["mrad"] * wobble)
    assert hold_resolution(ax, RADIANS["mrad"], "rad")
    low, high = ax.get_ylim()
    assert high - low >= RESOLUTION["rad"] * RADIANS["mrad"] * (1 - 1e-9)
    assert low <= RADIANS["mrad"] * wobble.min() and RADIANS["mrad"] * wobble.max() <= high
    ax2 = fig.add_subplot(2, 1, 2)
    ax2.plot([0.0, 1.0], [0.0, 2.0])  # a signal: left as it is
    assert not hold_resolution(ax2, RADIANS["mrad"], "rad")


def test_panels_keep_apart(fig09_run: Trajectory, z_move: Trajectory) -> None:
    """On the fixed grid, no panel's labels, ticks or legend run into another's or off the page."""
    assert_panels_apart(spacecraft_figure(fig09_run, "fig09: a title as long as the scenarios' titles are, or so"))
    assert_panels_apart(spatial_figure(z_move, "z translation: a title as long as the scenarios' titles are"))
