"""The appendage models on the planar spacecraft: the mounted load cells give the interface
load the bus feels (Newton on the bus), the modal scenario's clamped modes are its data, and
the tables are checked by name."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import ROOT

from wbc_mujoco.analysis.structure_modes import structure_modes
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.errors import ParameterError

SCENARIOS = ("hinged_panels_slew", "beam_appendages_translate", "modal_array_slew")


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_interface_load_is_what_the_bus_feels(name: str) -> None:
    """With the motors off, m0 a_bus = -f0 and I0 alpha_bus = -M0 (about the bus centre):
    the reader's interface load is the whole load the appendages put on the bus."""
    scenario = load_scenario(ROOT / "scenarios" / f"{name}.toml")
    kind, bus = scenario.plant_kind, scenario.plant.bus
    model = kind.compile(scenario.plant, scenario.simulation)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    data.qpos[3:] += 0.01 * rng.standard_normal(model.nq - 3)  # every appendage joint deflected
    data.qvel[:] = 0.1 * rng.standard_normal(model.nv)
    data.qpos[2] = 0.3  # the bus turned: the load is rotated to world axes
    mujoco.mj_forward(model, data)
    obs = kind.reader(model).read(data.sensordata[None].copy())
    assert obs.interface[0, :2] == pytest.approx(-bus.mass_kg * data.qacc[:2], rel=1e-9, abs=1e-9)
    assert obs.interface_moment_bus[0] == pytest.approx(-bus.inertia * data.qacc[2], rel=1e-9, abs=1e-9)


def test_the_modal_scenario_returns_its_modes() -> None:
    scenario = load_scenario(ROOT / "scenarios" / "modal_array_slew.toml")
    model = scenario.plant_kind.compile(scenario.plant, scenario.simulation)
    result = structure_modes(model, clamped=True)
    given = sorted(m.frequency_hz for s in scenario.plant.structures for m in s.modes)
    assert sorted(m.frequency_hz for m in result.modes) == pytest.approx(given, rel=1e-7)
    sums = result.effective_sum()
    assert sums["x"] == pytest.approx(16.0, rel=1e-7) and sums["y"] == pytest.approx(14.0, rel=1e-7)


def _with(tmp_path: Path, old: str, new: str) -> Path:
    text = (ROOT / "scenarios" / "hinged_panels_slew.toml").read_text()
    assert old in text
    path = tmp_path / "case.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ('model = "hinged"', 'model = "hinge"', "spacecraft.appendages.left.model"),
        ("panels = 2", "panels = 0", "spacecraft.appendages.left.panels"),
        ("hinge_stiffness_nm_per_rad = 4000.0", "hinge_stiffnes = 4000.0", "spacecraft.appendages.left.hinge_stiffnes"),
    ],
)
def test_bad_tables_are_refused_by_name(tmp_path: Path, old: str, new: str, field: str) -> None:
    with pytest.raises(ParameterError) as err:
        scenario = load_scenario(_with(tmp_path, old, new))
        scenario.make_controller()
    assert field in {p.field for p in err.value.problems} or field in str(err.value)


def test_a_design_value_left_out_comes_from_the_panels_lumped_chain(tmp_path: Path) -> None:
    """Hinged panels and no lattice: design_kx_n_per_m left out is the hinged chain's lumped
    stiffness (``structures.lumped_design``), not a refusal; the values given stay as given."""
    from wbc_mujoco.plants.appendages.structures import lumped_design

    scenario = load_scenario(_with(tmp_path, "design_kx_n_per_m = 7000.0\n", ""))
    values = scenario.controller.resolved_fields(scenario.plant)
    k = [lumped_design(s)[0] for s in scenario.plant.structures]
    assert values["design_kx_n_per_m"] == pytest.approx(sum(k) / len(k), rel=1e-12)
    assert values["design_ky_n_per_m"] == scenario.controller.design_ky_n_per_m
