"""Figures: valid PNGs of the documented size, labelled axes with units, legends; the
report embeds them with links relative to itself."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS, png_size

from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import chain_figure, figure_size_px, spacecraft_figure, write_run_figure
from wbc_mujoco.studies.report import write_report

SHORT_HORIZON_S = 5.0
UNIT = re.compile(r"\((m|mm|µm|mrad|rad|N|N m|s)\)")


def _labelled(fig) -> None:  # type: ignore[no-untyped-def]
    for ax in fig.axes:
        assert UNIT.search(ax.get_xlabel()) and UNIT.search(ax.get_ylabel()), (ax.get_xlabel(), ax.get_ylabel())
        assert ax.get_legend() is not None and ax.get_legend().get_texts()


def test_spacecraft_figure_is_a_png_of_the_expected_size(
    fig09: Scenario, fig09_run: Trajectory, tmp_path: Path
) -> None:
    path = write_run_figure(fig09, fig09_run, tmp_path / "deep" / "fig09.png")
    assert png_size(path) == figure_size_px(4)
    assert [p.name for p in path.parent.iterdir()] == ["fig09.png"]  # written atomically, nothing left over
    fig = spacecraft_figure(fig09_run)
    assert len(fig.axes) == 7  # and the tips' deflection
    _labelled(fig)
    # the x panel draws the bus and the tips as displacements and the reference
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["bus", "left tip", "right tip", "reference x"]  # the names the recording uses
    # what is drawn is the run: the bus line is x(t) - x(0) of the bus, the reference r_x(t)
    bus_line, *_, ref_line = fig.axes[0].get_lines()
    x = fig09_run.truth["bus_qpos"][:, 0]
    step = round(bus_line.get_xdata()[1] / fig09_run.period_s)  # the figure thins 40 001 samples
    np.testing.assert_array_equal(bus_line.get_xdata(), fig09_run.time_s[::step])
    np.testing.assert_array_equal(bus_line.get_ydata(), (x - x[0])[::step])
    np.testing.assert_array_equal(ref_line.get_ydata(), fig09_run.reference[::step, 0])
    with pytest.raises(ValueError, match="must be a .png file"):
        write_run_figure(fig09, fig09_run, tmp_path / "fig09.jpg")


def _short(name: str, tmp: Path) -> Path:
    text = (SCENARIOS / name).read_text()
    text, n = re.subn(r"(?m)^horizon_s = .*$", f"horizon_s = {SHORT_HORIZON_S}", text)
    assert n == 1
    out = tmp / name
    out.write_text(text)
    return out


def test_chain_figure_has_every_mass_and_the_forces(tmp_path: Path) -> None:
    scenario = load_scenario(_short("fig07_force_wbc_components.toml", tmp_path))
    traj = run_scenario(scenario)
    fig = chain_figure(traj)
    _labelled(fig)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["x0 (actuator)", "m1", "m2", "reference r"]
    path = write_run_figure(scenario, traj, tmp_path / "chain.png")
    assert png_size(path) == figure_size_px(2)


@pytest.mark.slow
def test_report_embeds_a_family_figure_and_single_figures(tmp_path: Path) -> None:
    scenarios = tmp_path / "scenarios"
    scenarios.mkdir()
    for name in ("fig01_ideal_actuator.toml", "fig05_force_wbc_k0_10.toml", "fig05_force_wbc_k0_50.toml"):
        _short(name, scenarios)
    out = write_report(scenarios, tmp_path / "out" / "report.md")
    text = out.read_text()
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert links == ["figures/fig01_ideal_actuator.png", "figures/fig05_force_wbc.png"]
    for link in links:
        assert png_size(out.parent / link)[0] == figure_size_px(2)[0]
    assert "k0 = 10, 50 N/m" in text  # one figure overlays the family, named by its parameter values


def test_family_members_are_named_from_their_parameters() -> None:
    from wbc_mujoco.sinks.family_figures import family_of

    sc = load_scenario(SCENARIOS / "fig06_force_wbc_m0_20.toml")
    assert family_of(sc) == ("fig06_force_wbc", "m0", sc.plant.actuator_mass_kg)
    assert family_of(dataclasses.replace(sc, id="fig07_force_wbc_components")) is None
    assert family_of(load_scenario(SCENARIOS / "fig09_xy_translation.toml")) is None


def test_spacecraft_figure_says_where_it_cuts_time_and_picks_units_by_magnitude(fig09_run: Trajectory) -> None:
    """Fig. 9 is quiet long before 40 s: the time axis is cut, and says so; its attitude
    (about 2 mrad) is drawn in mrad; the bus and tips have the recording's colours."""
    from wbc_mujoco.sinks import palette

    fig = spacecraft_figure(fig09_run)
    x_panel, attitude = fig.axes[0], fig.axes[2]
    assert "cut at" in x_panel.get_xlabel() and x_panel.get_xlim()[1] < fig09_run.time_s[-1]
    assert attitude.get_ylabel() == "attitude (mrad)"
    line = attitude.get_lines()[0]
    step = round(line.get_xdata()[1] / fig09_run.period_s)  # the figure thins 40 001 samples
    np.testing.assert_array_equal(line.get_ydata(), 1e3 * fig09_run.truth["bus_qpos"][::step, 2])
    assert 1.0 < np.abs(line.get_ydata()).max() < 1000.0
    colours = [line.get_color() for line in x_panel.get_lines()[:3]]
    assert colours == [palette.hex_colour(p) for p in ("bus", "tip_left", "tip_right")]
    widths = [line.get_linewidth() for line in x_panel.get_lines()[:3]]
    assert widths == sorted(widths, reverse=True)  # coinciding lines: the widest underneath
