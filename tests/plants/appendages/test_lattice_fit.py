"""Lattice panels given by physical data (``plants/appendages/lattice_fit.py``): the fitted
springs give back, in MuJoCo, the frequencies and the damping ratio asked for; Table 1's
springs are found again from its own modes; bad data is refused by name."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import FIG09, ROOT

from wbc_mujoco.analysis.structure_modes import structure_modes
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.appendages.lattice_fit import PanelData, fit_lattice

ENV = {**os.environ, "MUJOCO_GL": "disable"}
PANELS = """
[[spacecraft.appendages]]
side = "left"
panel_mass_kg = 12.0
length_m = 3.0
first_bending_hz = 0.6
first_axial_hz = 12.0
damping_ratio = 0.005

[[spacecraft.appendages]]
side = "right"
panel_mass_kg = 12.0
length_m = 3.0
first_bending_hz = 0.6
first_axial_hz = 20.0
segments = 6
"""


def _scenario(tmp_path: Path, panels: str = PANELS) -> Path:
    text = FIG09.read_text()
    head, tail = text.split("[[spacecraft.appendages]]", 1)
    tail = tail[tail.index("[controller]") :]
    path = tmp_path / "arrays.toml"
    path.write_text(head.replace('name = "table1"', 'name = "fitted_arrays"') + panels + "\n" + tail)
    return path


def _dominant(modes: list, panel: str, axis: str):  # noqa: ANN202 - a StructureMode
    return max((m for m in modes if m.panels == (panel,)), key=lambda m: m.effective_mass[axis])


def test_table1_springs_are_found_again_from_its_own_modes() -> None:
    scenario = load_scenario(FIG09)
    result = structure_modes(scenario.plant_kind.compile(scenario.plant, scenario.simulation), clamped=True)
    bending = _dominant(result.modes, "right", "y").frequency_hz  # MuJoCo's modes, not the fit's own model
    axial = _dominant(result.modes, "right", "x").frequency_hz
    fit = fit_lattice(PanelData(2.0, 1.25, bending, axial, segments=5), bar_height_m=0.25)
    assert (fit.mass_kg, fit.gap_m) == pytest.approx((0.2, 0.25), rel=1e-12)
    assert (fit.kx_n_per_m, fit.ky_n_per_m, fit.kd_n_per_m) == pytest.approx((7000.0, 8000.0, 10000.0), rel=1e-6)


def test_modes_clamped_returns_the_requested_frequencies_and_damping(tmp_path: Path) -> None:
    scenario = load_scenario(_scenario(tmp_path))
    left, right = scenario.plant.appendages
    assert left.segments >= 2 and right.segments == 6  # left: fitted; right: as given
    assert left.mass_kg * left.n_masses == pytest.approx(12.0) and left.segments * left.gap_m == pytest.approx(3.0)
    result = structure_modes(scenario.plant_kind.compile(scenario.plant, scenario.simulation), clamped=True)
    for panel, axial in (("left", 12.0), ("right", 20.0)):
        assert _dominant(result.modes, panel, "y").frequency_hz == pytest.approx(0.6, rel=1e-6)
        assert _dominant(result.modes, panel, "x").frequency_hz == pytest.approx(axial, rel=1e-6)
    assert _dominant(result.modes, "left", "y").damping_ratio == pytest.approx(0.005, rel=1e-6)
    assert _dominant(result.modes, "right", "y").damping_ratio == pytest.approx(0.0, abs=1e-9)
    sums = result.effective_sum()  # the fitted panels carry the mass given
    assert sums["x"] == pytest.approx(24.0, rel=1e-7) and sums["y"] == pytest.approx(24.0, rel=1e-7)


def test_the_modes_command_prints_the_fit_and_writes_the_json(tmp_path: Path) -> None:
    out = tmp_path / "modes.json"
    args = [sys.executable, "-m", "wbc_mujoco.cli", "modes", str(_scenario(tmp_path)), "--clamped", "--json", str(out)]
    result = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "fitted left:" in result.stdout and "sum of effective masses" in result.stdout
    record = json.loads(out.read_text())
    assert record["clamped"] is True and record["axes"] == ["x", "y", "theta"]
    mode = record["modes"][0]
    assert set(mode) >= {"frequency_hz", "damping_ratio", "effective_mass_kg", "shape", "panels"}
    assert set(mode["effective_mass_kg"]) == {"x", "y"} and set(mode["effective_inertia_kgm2"]) == {"theta"}
    fits = {f["panel"]: f for f in record["fits"]}
    assert fits["left"]["given"]["first_axial_hz"] == 12.0 and fits["left"]["segments_fitted"] is True
    assert fits["right"]["fitted"]["segments"] == 6 and fits["right"]["segments_fitted"] is False


def test_springs_beside_physical_data_are_refused_by_name(tmp_path: Path) -> None:
    panels = PANELS.replace("segments = 6", "segments = 6\nkx_n_per_m = 7000.0")
    with pytest.raises(ParameterError) as err:
        load_scenario(_scenario(tmp_path, panels))
    assert "spacecraft.appendages.right.kx_n_per_m" in str(err.value) and "fitted" in str(err.value)


def test_an_unreachable_ratio_is_one_line_naming_the_field(tmp_path: Path) -> None:
    panels = PANELS.replace("first_axial_hz = 20.0", "first_axial_hz = 1.0")  # axial below bending
    args = [sys.executable, "-m", "wbc_mujoco.cli", "modes", str(_scenario(tmp_path, panels))]
    result = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "spacecraft.appendages.right.first_axial_hz" in lines[0] and "reaches" in lines[0]


def test_bad_physical_data_names_each_field() -> None:
    with pytest.raises(ParameterError) as err:
        PanelData(-1.0, 3.0, 0.6, 12.0, damping_ratio=0.7)
    fields = {p.field for p in err.value.problems}
    assert fields == {"panel_mass_kg", "damping_ratio"}
