"""Derived gains are checked before they fly (analysis/gain_check.py): the issue-24 user's
250 kg spacecraft, whose plant-derived attitude gain grows, flies stable and settles on the
first run with no gains given; given gains that grow are flown but warned about with
tune's suggestion; and over a family of plants (bus 10-1000 kg, panels 0.05-10 Hz, 1-20
segments, panel-to-bus mass 0.01-1) no derived gain set the check lets fly is unstable or
has a gain margin below 2 on a derived loop."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from user_spacecraft250 import (
    SAT250,
    clamped_first_mode,
    family_plant,
    first_mode_damping_ratio,
    scenario_text,
    write_sat250,
)

from wbc_mujoco.analysis import tune as tn
from wbc_mujoco.analysis.gain_check import check_gains
from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.cli import main
from wbc_mujoco.config.scenario import parse_scenario
from wbc_mujoco.sim.run import run_scenario


def _scenario(sc, **kw):  # type: ignore[no-untyped-def]
    return parse_scenario(tomllib.loads(scenario_text(sc, **kw)), sc.name)


def test_the_users_arrays_are_what_the_issue_describes() -> None:
    """12 kg, 3 m arrays, clamped first bending 0.6 Hz and 0.5 % damping (numpy lattice)."""
    a = SAT250.appendages[0]
    assert a.mass_kg * a.n_masses == pytest.approx(12.0) and a.gap_m * a.segments == pytest.approx(3.0)
    assert clamped_first_mode(SAT250)[0] / (2 * math.pi) == pytest.approx(0.6, rel=1e-9)
    assert first_mode_damping_ratio(SAT250) == pytest.approx(0.005, rel=1e-9)


def test_the_derivation_rule_alone_gives_this_spacecraft_a_growing_attitude_loop() -> None:
    """The reproduction: the rule's gains, analysed as derived, grow (the issue's DIVERGED)."""
    scenario = _scenario(SAT250)
    assert tn.growth_rate(scenario, tn.loop_gains(scenario)) > STABLE_TOL_PER_S  # type: ignore[arg-type]


@pytest.mark.slow
def test_with_no_gains_the_user_spacecraft_flies_stable_and_settles_first_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``run`` lowers the derived attitude gain (one note line), the closed loop is stable,
    and the simulation settles: every point within 2 % of its move before the horizon, and
    the bus within 1 mm of its target and the tips within 5 mm (of a 1 m move)."""
    path = write_sat250(tmp_path / "sat250.toml")
    out = tmp_path / "run.json"
    assert main(["run", str(path), "--json", str(out), "--no-progress"]) == 0
    err = capsys.readouterr().err
    notes = [line for line in err.splitlines() if "derived gains lowered" in line]
    assert len(notes) == 1 and "kt_nm_per_rad" in notes[0]
    summary = json.loads(out.read_text())
    check = summary["gain_check"]
    assert check["stable"] and "kt_nm_per_rad" in check["lowered"]
    assert all(loop["holds"] for loop in check["loops"])
    assert summary["stability"]["stable"]
    metrics = summary["metrics"]
    assert metrics["settling_time_s"] is not None and metrics["settling_time_s"] < 30.0
    assert metrics["bus"]["final_error_m"] < 1e-3 and metrics["tip_left"]["final_error_m"] < 5e-3


@pytest.mark.slow
def test_given_gains_that_grow_are_flown_and_warned_about_with_tunes_suggestion(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The rule's own numbers typed into the file: not changed (the user asked), a warning
    before the run naming them and tune's suggestion, and the run diverges (exit 3)."""
    derived = _scenario(SAT250).controller.gains(SAT250).k0  # type: ignore[attr-defined]
    lines = f"k0x_n_per_m = {derived[0]!r}\nk0y_n_per_m = {derived[1]!r}\nkt_nm_per_rad = {derived[2]!r}"
    path = write_sat250(tmp_path / "given.toml", controller=lines, horizon_s=12.0)
    assert main(["run", str(path), "--no-progress"]) == 3
    err = capsys.readouterr().err.splitlines()
    warning = next(line for line in err if "UNSTABLE" in line and line.startswith("warning"))
    assert "flown as it is" in warning and "tune suggests" in warning and "kt_nm_per_rad = " in warning
    assert not any("derived gains lowered" in line for line in err)


# bus kg, first panel mode Hz, segments, panel / bus mass; the corners of the family and its middle
FAMILY = [
    (10.0, 10.0, 1, 0.01),
    (10.0, 0.05, 1, 0.01),
    (1000.0, 0.05, 1, 1.0),
    (1000.0, 10.0, 1, 1.0),
    (1000.0, 10.0, 6, 0.01),
    (10.0, 0.05, 8, 1.0),
    (100.0, 1.0, 5, 0.1),
    (1000.0, 0.05, 20, 0.01),  # the one whose derived Z0t must be raised (test below)
]


@pytest.mark.parametrize("case", FAMILY, ids=lambda c: f"{c[0]:g}kg-{c[1]:g}Hz-{c[2]}seg-{c[3]:g}")
@pytest.mark.slow
def test_no_derived_default_of_the_family_is_unstable_or_short_of_margin(case: tuple) -> None:  # type: ignore[type-arg]
    """Each derived loop as flown (with any Z0 the check raised): the closed loop stable, and
    stable with that gain doubled (its margin 2) and at sqrt 2 (tune's grid between), each
    the others held."""
    scenario = _scenario(family_plant(*case))
    check = check_gains(scenario)
    assert check is not None and check.stable
    gains = {c.gain: c.value for c in check.loops}
    for c in check.loops:
        assert c.source == "derived"
        for f in (math.sqrt(2.0), 2.0):
            grown = tn.growth_rate(check.scenario, {**gains, c.gain: c.value * f}, check.shared)
            assert grown < STABLE_TOL_PER_S, (c, f)


@pytest.mark.slow
def test_a_one_panel_twenty_segment_plant_is_checked_and_one_flight_stays_bounded() -> None:
    """The family's longest panel (20 segments, 10 kg bus, 0.05 Hz, panel as heavy as the
    bus, one side only), analysed, and one short flight of the middle plant: it does not
    diverge and its structural energy falls over the flight's last half."""
    long = _scenario(family_plant(10.0, 0.05, 20, 1.0, panels=("right",)))
    check = check_gains(long)
    assert check is not None and check.stable and all(c.holds for c in check.loops)
    middle = check_gains(_scenario(family_plant(100.0, 1.0, 5, 0.1), horizon_s=12.0))
    assert middle is not None
    traj = run_scenario(middle.scenario)
    energy = traj.truth["energy_j"][:, 0] if traj.truth["energy_j"].ndim > 1 else traj.truth["energy_j"]
    half = len(energy) // 2
    assert energy[-1] < 0.2 * energy[half:].max()


@pytest.mark.slow
def test_a_loop_no_lower_gain_can_hold_gets_its_derived_z0_raised_and_then_holds() -> None:
    """1000 kg bus, two 10 m panels of 5 kg at 0.05 Hz: the paper's Z0t = sqrt(kd m) is a
    translational impedance (N s/m), some 300 times below what the attitude loop needs, and
    leaves a real pole that no gain lowers (checked here: at every derived gain scaled by
    1/64 .. 1, all together, the loop grows). The check raises the derived Z0t (not Z0x,
    Z0y) and the loop then holds with a margin of 2 on every loop; a given Z0, or the Z0 of a
    loop whose gain is given, is never a candidate."""
    scenario = _scenario(family_plant(1000.0, 0.05, 20, 0.01))
    gains = tn.loop_gains(scenario)
    assert gains is not None
    shared: dict = {}  # type: ignore[type-arg]
    for f in (1.0, 1.0 / 8.0, 1.0 / 64.0):
        assert tn.growth_rate(scenario, {g: v * f for g, v in gains.items()}, shared) > STABLE_TOL_PER_S, f
    check = check_gains(scenario, shared)
    assert check is not None and check.stable and all(c.holds for c in check.loops)
    assert set(check.raised) == {"z0t"}
    derived, flown = check.raised["z0t"]
    assert math.isclose(derived, scenario.controller.resolved_fields(scenario.plant)["z0t"]) and flown > derived
    assert check.scenario.controller.z0t == flown
    assert any(level == "note" and "z0t" in line for level, line in check.lines())
    # only a Z0 the file leaves out, on a loop whose gain is derived, is ever a candidate
    for given in (f"z0t = {derived!r}", f"kt_nm_per_rad = {check.gains['kt_nm_per_rad']!r}"):
        spec = _scenario(family_plant(1000.0, 0.05, 20, 0.01), controller=given).controller
        assert set(spec.derived_impedances(scenario.plant)) == {"z0x", "z0y"}, given


@pytest.mark.slow
def test_a_sweep_flies_each_variants_derived_gains_checked_as_run_does(tmp_path: Path) -> None:
    """A sweep of the 250 kg spacecraft over its bus mass, no gains given: each row flies the
    gains ``check_gains`` gives that variant (lowered: the rule's attitude gain grows), says
    so in its ``gain_check`` column, and is stable; with ``analysis = false`` the rows say
    ``unchecked``. The check is the run's: row i's flown gains are check_gains(variant i)'s."""
    from wbc_mujoco.config.parameters import apply_parameters
    from wbc_mujoco.config.sweep import load_sweep
    from wbc_mujoco.studies.sweep import run_chunk

    base = write_sat250(tmp_path / "sat250.toml", horizon_s=5.5)
    grid = '[grid]\n"spacecraft.bus.mass_kg" = [250.0, 300.0]\n'
    path = tmp_path / "sweep.toml"
    path.write_text(f'base = "{base}"\nhorizon_s = 5.5\n{grid}', encoding="utf-8")
    sweep = load_sweep(path)
    rows = run_chunk(sweep, [0, 1])
    for run, row in enumerate(rows):
        variant = apply_parameters(sweep.base, sweep.values[run])
        check = check_gains(variant)
        assert check is not None and check.outcome == "lowered" == row["gain_check"]
        assert row["stable"] is True and row["max_growth_rate_per_s"] == pytest.approx(check.growth_per_s, abs=1e-9)
    path.write_text(f'base = "{base}"\nhorizon_s = 5.5\nanalysis = false\n{grid}', encoding="utf-8")
    assert [r["gain_check"] for r in run_chunk(load_sweep(path), [0, 1])] == ["unchecked", "unchecked"]


def test_compare_flies_a_controllers_derived_gains_checked_and_given_ones_as_given(tmp_path: Path) -> None:
    """A compare file on the 250 kg spacecraft: the force WBC with no gains gets the lowered
    attitude gain ``run`` would fly (and a note), the one with the rule's gains typed in keeps
    them (the user asked)."""
    from wbc_mujoco.config.compare import load_compare
    from wbc_mujoco.studies.compare import with_checked_gains

    base = write_sat250(tmp_path / "sat250.toml", horizon_s=5.5)
    derived = _scenario(SAT250).controller.gains(SAT250).k0  # type: ignore[attr-defined]
    path = tmp_path / "c.toml"
    path.write_text(
        f'base = "{base}"\n[controllers.derived]\ntype = "force_wbc"\n[controllers.typed]\ntype = "force_wbc"\n'
        f"k0x_n_per_m = {derived[0]!r}\nk0y_n_per_m = {derived[1]!r}\nkt_nm_per_rad = {derived[2]!r}\n",
        encoding="utf-8",
    )
    spec = load_compare(path)
    checked, said = with_checked_gains(spec)
    expected = check_gains(spec.scenario("derived"))
    assert expected is not None and "kt_nm_per_rad" in [c.gain for c in expected.lowered]
    assert checked.scenario("derived").controller == expected.scenario.controller
    assert checked.scenario("typed").controller == spec.scenario("typed").controller
    assert [(name, level) for name, level, _ in said] == [("derived", "note")]


BEAMS_ONLY = (
    """title = "600 kg bus, two 5 m arrays as beams"
horizon_s = 40.0
[spacecraft.bus]
mass_kg = 600.0
inertia_kgm2 = 324.0
size_m = [1.8, 1.8]
bar_height_m = 0.5
"""
    + "".join(
        f'[[spacecraft.appendages]]\nmodel = "beam"\nside = "{side}"\nyoungs_modulus_pa = 70.0e9\nmass_kg = 15.0\n'
        "length_m = 5.0\nwidth_m = 1.5\nthickness_m = 0.02\ndamping_ratio = 0.005\naxial = false\nsegments = 4\n"
        for side in ("left", "right")
    )
    + '[reference.x]\ntype = "ramp"\namplitude = 2.0\nduration_s = 10.0\n'
)


def test_a_spacecraft_of_beams_alone_gets_its_design_lattice_from_the_beams_and_holds() -> None:
    """No lattice panel and no [controller]: the design values (Z0 = sqrt(k m)) are each
    beam's lumped chain, m = M / n and k such that a fixed-free chain of n masses m on
    springs k has the beam's first clamped bending mode (checked with numpy's eigenvalues of
    that chain); the derived gains are then checked and hold with a margin of 2."""
    scenario = parse_scenario(tomllib.loads(BEAMS_ONLY), "beams600")
    beam = scenario.plant.structures[0]  # type: ignore[attr-defined]
    values = scenario.controller.resolved_fields(scenario.plant)
    n, m, k = beam.segments, values["design_mass_kg"], values["design_kx_n_per_m"]
    assert m == pytest.approx(15.0 / n, rel=1e-12)
    assert values["design_ky_n_per_m"] == values["design_kd_n_per_m"] == k
    chain = 2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    chain[-1, -1] = 1.0  # the free end
    first = math.sqrt(np.linalg.eigvalsh(chain * k / m)[0])
    assert first == pytest.approx(beam.bending_rad_s(1), rel=1e-9)
    check = check_gains(scenario)
    assert check is not None and check.stable and all(c.holds for c in check.loops)
