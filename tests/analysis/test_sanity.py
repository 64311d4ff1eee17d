"""Sanity warnings: the mistakes a user makes are named, the paper's cases raise none, and the
modes they are judged by are the plant's own (checked against the independent numpy lattice)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import FIG09, SCENARIOS
from lattice_reference import modes

from wbc_mujoco.analysis.sanity import RK4_LIMIT, STEP_ACCURACY, natural_frequencies, scenario_warnings, step_unstable
from wbc_mujoco.config.scenario import load_scenario, scenario_files

RIGID = 1e-3  # rad/s: the free body's rigid modes come out at ~1e-6 from the differences


def test_natural_frequencies_are_those_of_the_independent_lattice() -> None:
    """M from mj_fullM and K from central differences of the spring forces give the modes of
    the numpy assembly of Table 1 (bus free): the differences' error is O(h^2) ~ 1e-12 of K."""
    sc = load_scenario(FIG09)
    ours = natural_frequencies(sc.plant_kind.compile(sc.plant, sc.simulation))
    theirs = modes(sc.plant)[0]
    flexible = ours > RIGID
    assert flexible.sum() == (theirs > RIGID).sum() == 40  # 43 DOF - 3 rigid motions
    np.testing.assert_allclose(ours[flexible], theirs[theirs > RIGID], rtol=1e-6)


@pytest.mark.parametrize("path", scenario_files(SCENARIOS), ids=lambda p: p.stem)
@pytest.mark.slow
def test_the_paper_cases_raise_no_warning(path: Path) -> None:
    assert [w.line() for w in scenario_warnings(load_scenario(path))] == []


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _case(tmp_path: Path, text: str) -> list[str]:
    return [w.line() for w in scenario_warnings(load_scenario(_write(tmp_path, text)))]


PANELS = "".join(
    f'[[spacecraft.appendages]]\nside = "{s}"\nmass_kg = {{m}}\ngap_m = {{gap}}\n' for s in ("left", "right")
)
BASE = "horizon_s = 20.0\n[reference.x]\namplitude = 0.5\nduration_s = 1.0\n"


def test_grams_for_kilograms(tmp_path: Path) -> None:
    (line,) = _case(tmp_path, BASE + PANELS.format(m=200.0, gap=0.25))
    assert line.startswith("spacecraft.appendages.left.mass_kg, spacecraft.appendages.right.mass_kg")
    assert "4000 kg, 80 times the bus" in line and "grams meant?" in line


def test_degrees_for_radians(tmp_path: Path) -> None:
    (line,) = _case(tmp_path, "horizon_s = 20.0\n[reference.theta]\namplitude = 30.0\nduration_s = 2.0\n")
    assert line.startswith("reference.theta: reaches 30 rad (4.77 turns)") and "degrees meant?" in line


def test_nothing_commanded(tmp_path: Path) -> None:
    assert _case(tmp_path, "horizon_s = 20.0\n") == [
        "reference: commands nothing: the plant holds where it starts (a null manoeuvre)"
    ]


def test_one_panel_and_a_long_gap(tmp_path: Path) -> None:
    lines = _case(tmp_path, BASE + '[[spacecraft.appendages]]\nside = "right"\ngap_m = 30.0\n')
    assert any(line.startswith("spacecraft.appendages: one panel only (no left panel)") for line in lines)
    assert any(line.startswith("spacecraft.appendages.right.gap_m: segments 30 m long") for line in lines)


def test_design_values_that_are_not_the_plants(tmp_path: Path) -> None:
    text = BASE + '[[spacecraft.appendages]]\nside = "left"\nkx_n_per_m = 3000.0\n[[spacecraft.appendages]]\n'
    text += 'side = "right"\nkx_n_per_m = 3000.0\n[controller]\ndesign_kx_n_per_m = 7000.0\n'
    (line,) = _case(tmp_path, text)
    assert line.startswith("controller.design_kx_n_per_m: = 7000 differs from the plant's 3000")


def test_a_step_too_coarse_for_the_stiffest_mode(tmp_path: Path) -> None:
    """Table 1's top mode is 475.15 rad/s (numpy lattice): 2 ms gives omega dt 0.95, below
    STEP_ACCURACY = 1; 2.5 ms gives 1.19, above it."""
    top = modes(load_scenario(FIG09).plant)[0][-1]
    assert top * 2e-3 < STEP_ACCURACY < top * 2.5e-3
    assert _case(tmp_path, BASE + "[simulation]\ntimestep_s = 0.002\n") == []
    (line,) = _case(tmp_path, BASE + "[simulation]\ntimestep_s = 0.0025\n")
    assert line.startswith("simulation.timestep_s: the stiffest mode") and f"{top * 2.5e-3:.3g} > 1" in line


def test_rk4s_stability_limit_is_2_sqrt_2() -> None:
    """RK4 on x' = i w x multiplies by R(i y) = 1 + z + z^2/2 + z^3/6 + z^4/24 per step
    (y = w dt), |R|^2 = 1 - y^6/72 + y^8/576: above 1 exactly for y > sqrt 8."""

    def gain(y: float) -> float:
        z = 1j * y
        return abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)

    assert RK4_LIMIT == pytest.approx(math.sqrt(8.0), rel=1e-15)
    assert gain(RK4_LIMIT * (1 - 1e-6)) < 1.0 < gain(RK4_LIMIT * (1 + 1e-6))


def test_a_step_beyond_rk4s_limit_says_the_integration_grows_and_the_gain_check_blames_the_step(
    tmp_path: Path,
) -> None:
    """Table 1's top mode, 475.15 rad/s, at 7 ms: omega dt 3.33 > 2 sqrt 2. The warning says
    the integration grows and names the step to use (omega dt 1: 1 / 475 s); the gain check
    leaves the gains as they are (no gain helps) and says why; the analysis finds the loop
    growing, as RK4's |R| > 1 says it must."""
    from wbc_mujoco.analysis.gain_check import check_gains

    top = modes(load_scenario(FIG09).plant)[0][-1]
    assert top * 7e-3 > RK4_LIMIT
    path = _write(tmp_path, BASE.replace("20.0", "21.0") + "[simulation]\ntimestep_s = 0.007\n")
    (line,) = [w.line() for w in scenario_warnings(load_scenario(path))]
    assert "beyond RK4's stability limit" in line and "grows" in line and f"{1.0 / top:.2g}" in line
    scenario = load_scenario(path)
    assert step_unstable(scenario) == pytest.approx(top * 7e-3, rel=1e-6)
    check = check_gains(scenario)
    assert check is not None and check.step_wdt is not None and not check.stable and check.outcome == "step"
    assert not check.lowered and check.scenario == scenario
    (level, said), *_ = check.lines()
    assert level == "warning" and "gains not checked" in said
    fine = load_scenario(_write(tmp_path, BASE + "[simulation]\ntimestep_s = 0.002\n"))
    assert step_unstable(fine) is None


def test_a_horizon_shorter_than_the_slowest_period(tmp_path: Path) -> None:
    """Springs 100 times softer than Table 1's: the slowest flexible mode (numpy lattice,
    bus free) has a period of 2 pi / omega_1, ten times Table 1's, longer than a 4 s horizon."""
    soft = "".join(
        f'[[spacecraft.appendages]]\nside = "{s}"\nkx_n_per_m = 70.0\nky_n_per_m = 80.0\nkd_n_per_m = 100.0\n'
        for s in ("left", "right")
    )
    text = (
        "horizon_s = 4.0\n[reference.x]\namplitude = 0.5\nduration_s = 1.0\n"
        + soft
        + ("[controller]\nk0x_n_per_m = 1000.0\n")
    )
    omega = modes(load_scenario(_write(tmp_path, text)).plant)[0]
    period = 2 * math.pi / omega[omega > RIGID][0]
    assert period > 4.0
    (line,) = _case(tmp_path, text)
    assert line.startswith(f"horizon_s: the slowest flexible mode has a period of {period:.4g} s")


def test_the_scenario_itself_is_not_changed_by_the_checks() -> None:
    sc = load_scenario(FIG09)
    before = dataclasses.asdict(sc.plant)
    scenario_warnings(sc)
    assert dataclasses.asdict(sc.plant) == before


def test_a_panels_mass_typed_per_point_mass(tmp_path: Path) -> None:
    """The issue-24 slip: 12 kg arrays of 4 segments typed as mass_kg = 12 on a 250 kg bus
    (192 kg of point masses): the hint names the point masses and the per-node value, 12 / 8."""
    panels = "".join(
        f'[[spacecraft.appendages]]\nside = "{s}"\nsegments = 4\nmass_kg = 12.0\n' for s in ("left", "right")
    )
    (line,) = _case(tmp_path, BASE + "[spacecraft.bus]\nmass_kg = 250.0\n" + panels)
    assert "192 kg" in line and "grams" not in line
    assert "each point mass's, not the panel's" in line and "mass_kg = 1.5 kg" in line
