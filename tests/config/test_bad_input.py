"""Malformed scenario files, table-driven: each gives exit status 2 and names its field.

The CLI is called in-process (``cli.main``: the very code path of the console script,
without paying a Python start-up per case); one case is also run as a subprocess.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import FIG09, ROOT

from wbc_mujoco import cli
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.errors import ParameterError, ScenarioError, ScenarioFileError
from wbc_mujoco.plants.planar.params import AppendageParams, BusParams, SpacecraftParams

SC = "horizon_s = 10\n"  # the smallest valid scenario: Table 1, holding at the origin
CHAIN = 'kind = "chain"\nhorizon_s = 10\n'

# (case id, file text, what the message must contain: the field path, or the file-level problem)
CASES: list[tuple[str, str | bytes, str]] = [
    ("empty file", "", "empty scenario file"),
    ("only a comment", "# nothing here\n", "empty scenario file"),
    ("not TOML at all", "this is not a scenario\n", "not valid TOML"),
    ("unclosed array", "horizon_s = [\n", "not valid TOML"),
    ("not UTF-8", b"horizon_s = 10\n\xff\xfe\n", "not UTF-8"),
    ("missing horizon", "[simulation]\ntimestep_s = 0.001\n", "horizon_s = '(missing)'"),
    ("horizon a string", 'horizon_s = "ten"\n', "horizon_s = 'ten'"),
    ("horizon zero", "horizon_s = 0\n", "horizon_s = 0"),
    ("horizon negative", "horizon_s = -3\n", "horizon_s = -3"),
    ("horizon nan", "horizon_s = nan\n", "horizon_s = nan"),
    ("horizon inf", "horizon_s = inf\n", "horizon_s = inf"),
    (
        "horizon shorter than the reference",
        "horizon_s = 1.5\n[reference.y]\namplitude = 1.0\nduration_s = 2.0\n",
        "horizon_s = 1.5: must be longer than the reference",
    ),
    ("horizon not whole periods", "horizon_s = 10.0005\n", "horizon_s = 10.0005: must be a whole number"),
    (
        "horizon far too many steps",
        "horizon_s = 1e7\n",
        "horizon_s = 10000000.0: must be a finite number > 0 s and at most 100000 s",
    ),
    ("unknown top-level key", "horizon = 10\n", "horizon = 10: unknown field; did you mean 'horizon_s'"),
    ("simulation not a table", SC + "simulation = 5\n", "simulation = 5: must be a table"),
    ("timestep zero", SC + "[simulation]\ntimestep_s = 0\n", "simulation.timestep_s = 0"),
    ("timestep negative", SC + "[simulation]\ntimestep_s = -0.001\n", "simulation.timestep_s = -0.001"),
    ("timestep nan", SC + "[simulation]\ntimestep_s = nan\n", "simulation.timestep_s = nan"),
    ("timestep too large", SC + "[simulation]\ntimestep_s = 0.5\n", "simulation.timestep_s = 0.5"),
    (
        "step does not divide the control period",
        SC + "[simulation]\ntimestep_s = 0.001\ncontrol_period_s = 0.0025\n",
        "simulation.control_period_s = 0.0025: must be a whole multiple",
    ),
    (
        "control period steps not an integer",
        SC + "[simulation]\ncontrol_period_steps = 1.5\n",
        "simulation.control_period_steps = 1.5",
    ),
    ("unknown integrator", SC + '[simulation]\nintegrator = "leapfrog"\n', "simulation.integrator = 'leapfrog'"),
    ("bus not a table", SC + "[spacecraft]\nbus = 3\n", "spacecraft.bus = 3: must be a table"),
    (
        "misspelt bus field",
        SC + "[spacecraft.bus]\nmas_kg = 50\n",
        "spacecraft.bus.mas_kg = 50: unknown field; did you mean 'mass_kg'",
    ),
    ("bus mass zero", SC + "[spacecraft.bus]\nmass_kg = 0\n", "spacecraft.bus.mass_kg = 0"),
    ("bus mass negative", SC + "[spacecraft.bus]\nmass_kg = -50.0\n", "spacecraft.bus.mass_kg = -50.0"),
    ("bus mass a bool", SC + "[spacecraft.bus]\nmass_kg = true\n", "spacecraft.bus.mass_kg = True"),
    ("bus mass a string", SC + '[spacecraft.bus]\nmass_kg = "50"\n', "spacecraft.bus.mass_kg = '50'"),
    ("bus inertia inf", SC + "[spacecraft.bus]\ninertia_kgm2 = inf\n", "spacecraft.bus.inertia_kgm2 = inf"),
    (
        "stiffness nan",
        SC + '[[spacecraft.appendages]]\nside = "left"\nkx_n_per_m = nan\n',
        "spacecraft.appendages.left.kx_n_per_m = nan",
    ),
    (
        "no segments",
        SC + '[[spacecraft.appendages]]\nside = "right"\nsegments = 0\n',
        "spacecraft.appendages.right.segments = 0",
    ),
    (
        "fractional segments",
        SC + '[[spacecraft.appendages]]\nside = "left"\nsegments = 2.5\n',
        "spacecraft.appendages.left.segments = 2.5",
    ),
    (
        "appendage without a side",
        SC + "[[spacecraft.appendages]]\nsegments = 3\n",
        "spacecraft.appendages[0] = '(missing)': required field missing",
    ),
    (
        "appendage side unknown",
        SC + '[[spacecraft.appendages]]\nside = "top"\n',
        "spacecraft.appendages[0].side = 'top'",
    ),
    ("appendages not an array of tables", SC + '[spacecraft]\nappendages = "left"\n', "spacecraft.appendages = 'left'"),
    (
        "two panels on one side",
        SC + '[[spacecraft.appendages]]\nside = "left"\n[[spacecraft.appendages]]\nside = "left"\n',
        "spacecraft.appendages = ['left', 'left']: at most one appendage per side",
    ),
    (
        "overlapping masses",
        SC + '[[spacecraft.appendages]]\nside = "left"\ngap_m = 0.01\n',
        "spacecraft.appendages.left.gap_m = 0.01: point masses closer than",
    ),
    ("reference not a table", SC + "[reference]\nx = 5\n", "reference.x = 5: must be a table"),
    ("unknown signal type", SC + '[reference.x]\ntype = "sine"\n', "reference.x.type = 'sine'"),
    (
        "negative ramp duration",
        SC + "[reference.x]\namplitude = 1.0\nduration_s = -1.0\n",
        "reference.x.duration_s = -1.0",
    ),
    ("ramp amplitude nan", SC + "[reference.theta]\namplitude = nan\n", "reference.theta.amplitude = nan"),
    (
        "knots out of order",
        SC + '[reference.x]\ntype = "piecewise_linear"\ntimes_s = [0.0, 2.0, 1.0]\nvalues = [0, 1, 2]\n',
        "reference.x.times_s = [0.0, 2.0, 1.0]: must be strictly increasing",
    ),
    (
        "one value per knot",
        SC + '[reference.x]\ntype = "piecewise_linear"\ntimes_s = [0.0, 1.0]\nvalues = [0, 1, 2]\n',
        "reference.x.values = [0, 1, 2]: must give one value per knot",
    ),
    ("waypoint not a pair", SC + "[reference.path]\nwaypoints = [[0, 0], [1]]\n", "reference.path.waypoints[1] = [1]"),
    ("waypoint nan", SC + "[reference.path]\nwaypoints = [[0, 0], [nan, 1]]\n", "reference.path.waypoints[1][0] = nan"),
    ("one waypoint", SC + "[reference.path]\nwaypoints = [[0, 0]]\n", "reference.path.waypoints = [[0, 0]]"),
    (
        "zero leg duration",
        SC + "[reference.path]\nwaypoints = [[0, 0], [1, 1]]\nleg_duration_s = 0\n",
        "reference.path.leg_duration_s = 0",
    ),
    ("gain inf", SC + "[controller]\nk0x_n_per_m = inf\n", "controller.k0x_n_per_m = inf"),
    ("gain a string", SC + '[controller]\nkt_nm_per_rad = "high"\n', "controller.kt_nm_per_rad = 'high'"),
    ("unknown controller", SC + '[controller]\ntype = "pid"\n', "controller.type = 'pid'"),
    ("bool as a string", SC + '[controller]\nuse_interface = "yes"\n', "controller.use_interface = 'yes'"),
    ("unknown outcome", SC + '[expect]\noutcome = "explodes"\n', "expect.outcome = 'explodes'"),
    ("paper flag a string", SC + '[paper]\nstable = "yes"\n', "paper.stable = 'yes'"),
    ("id a number", "id = 42\n" + SC, "id = 42: must be a non-empty string"),
    ("unknown kind", 'kind = "rocket"\nhorizon_s = 10\n', "kind = 'rocket'"),
    ("chain section on a spacecraft", SC + "[chain]\nactuator_mass_kg = 5\n", "chain = "),
    ("chain without masses", CHAIN + "[chain]\nmasses_kg = []\nstiffnesses_n_per_m = []\n", "chain.masses_kg = []"),
    ("chain masses a string", CHAIN + '[chain]\nmasses_kg = "heavy"\n', "chain.masses_kg = 'heavy'"),
    (
        "chain one spring short",
        CHAIN + "[chain]\nmasses_kg = [1.0, 1.0]\nstiffnesses_n_per_m = [10.0]\n",
        "chain.stiffnesses_n_per_m = [10.0]: must list one stiffness per mass",
    ),
    ("chain mass negative", CHAIN + "[chain]\nmasses_kg = [1.0, -1.0]\n", "chain.masses_kg[1] = -1.0"),
    (
        "ideal controller, force actuator",
        CHAIN + '[controller]\ntype = "ideal_wbc"\n',
        "chain.actuator = 'force': must be \"ideal\" exactly when",
    ),
    ("pid gain negative", CHAIN + '[controller]\ntype = "pid_wbc"\nkp = -1.0\n', "controller.kp = -1.0"),
]


def _case_file(tmp_path: Path, text: str | bytes) -> Path:
    path = tmp_path / "case.toml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def test_there_are_enough_cases() -> None:
    assert len(CASES) >= 25 and len({c[0] for c in CASES}) == len(CASES)


@pytest.mark.parametrize(("text", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_file_exits_2_naming_the_field(tmp_path: Path, capsys, text: str | bytes, fragment: str) -> None:
    path = _case_file(tmp_path, text)
    assert cli.main(["run", str(path), "--json", str(tmp_path / "s.json")]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert any(fragment in line for line in lines), captured.err
    assert all(line.startswith(f"error: {path}: ") for line in lines), captured.err  # names the file
    assert "Traceback" not in captured.err and captured.out == ""
    assert not (tmp_path / "s.json").exists()  # nothing was run, nothing written


@pytest.mark.parametrize(("text", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_library_gets_scenario_errors_with_the_same_information(
    tmp_path: Path, text: str | bytes, fragment: str
) -> None:
    with pytest.raises(ScenarioError) as err:
        load_scenario(_case_file(tmp_path, text))
    assert fragment in str(err.value)
    if isinstance(err.value, ParameterError):
        assert all(p.field and p.allowed for p in err.value.problems)
        assert any(fragment.startswith(p.field) or p.field in fragment for p in err.value.problems)
    else:
        assert isinstance(err.value, ScenarioFileError)


def test_every_problem_of_a_file_is_reported_one_line_each(tmp_path: Path, capsys) -> None:
    text = "horizon_s = 10\nspeed = 3\n[spacecraft.bus]\nmass_kg = -1\n[simulation]\nintegrator = 'leapfrog'\n"
    path = _case_file(tmp_path, text)
    assert cli.main(["run", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 3
    assert {line.split(": ")[2].split(" = ")[0] for line in lines} == {
        "speed",
        "spacecraft.bus.mass_kg",
        "simulation.integrator",
    }
    with pytest.raises(ParameterError) as err:
        load_scenario(path)
    assert [p.field for p in err.value.problems] == ["speed", "simulation.integrator", "spacecraft.bus.mass_kg"]


def test_library_constructors_report_every_bad_field() -> None:
    with pytest.raises(ParameterError) as err:
        AppendageParams("left", mass_kg=-1.0, kx_n_per_m=0.0, segments=0)
    assert [p.field for p in err.value.problems] == ["segments", "mass_kg", "kx_n_per_m"]
    with pytest.raises(ParameterError, match="gap_m = 0.001: point masses closer than 0.04 m"):
        SpacecraftParams(appendages=(AppendageParams("left", gap_m=0.001),))
    with pytest.raises(ParameterError, match="bar_height_m = 0"):
        BusParams(bar_height_m=0)


@pytest.mark.slow
def test_the_console_script_exits_2_with_no_traceback_and_debug_shows_one(tmp_path: Path) -> None:
    path = _case_file(tmp_path, SC + "[spacecraft.bus]\nmass_kg = nan\n")
    env = {**os.environ, "MUJOCO_GL": "disable"}
    base = [sys.executable, "-m", "wbc_mujoco.cli"]
    quiet = subprocess.run([*base, "run", str(path)], capture_output=True, text=True, env=env, cwd=ROOT, timeout=120)
    assert (
        quiet.returncode == 2
        and quiet.stderr == f"error: {path}: spacecraft.bus.mass_kg = nan: must be a finite number > 0\n"
    )
    loud = subprocess.run(
        [*base, "run", str(path), "--debug"], capture_output=True, text=True, env=env, cwd=ROOT, timeout=120
    )
    assert loud.returncode != 0 and "Traceback" in loud.stderr and "ParameterError" in loud.stderr


def test_an_output_path_that_cannot_be_a_file_is_refused_before_running(tmp_path: Path, capsys) -> None:
    assert cli.main(["run", str(FIG09), "--json", str(tmp_path)]) == 2
    assert "--json" in capsys.readouterr().err
    assert cli.main(["run", str(FIG09), "--rrd", str(tmp_path / "x.txt")]) == 2
    assert "must be a .rrd file" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert cli.main(["run", str(FIG09), "--json", str(blocker / "s.json")]) == 2
    assert "is not a directory" in capsys.readouterr().err
