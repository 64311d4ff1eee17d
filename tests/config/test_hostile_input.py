"""Issue 25's hostile inputs on the newer surfaces, one test each: every case ends with its
one line and exit 2 (bad input), or runs, or ends as a detected divergence (exit 3); never
a traceback or a numpy warning. The scenarios are short and small (one panel segment a
side) so that a run that gets past the parse costs a second or two."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco import cli
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.thrusters import corner_thrusters
from wbc_mujoco.config.checks import MAX_WAIT_S, check_number, number_rule
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.streams import ACTUATORS, generators

SMALL = (
    "horizon_s = 0.05\n"
    '[[spacecraft.appendages]]\nside = "left"\nsegments = 1\n'
    '[[spacecraft.appendages]]\nside = "right"\nsegments = 1\n'
)
THRUSTERS = '[actuators]\nforces = "thrusters"\ntorque = "thrusters"\n'


def _jets(*jets: tuple[tuple[float, float], tuple[float, float]]) -> str:
    return "".join(
        f"[[actuators.thrusters.set]]\nname = 'j{i}'\nposition_m = [{p[0]}, {p[1]}]\ndirection = [{d[0]}, {d[1]}]\n"
        for i, (p, d) in enumerate(jets)
    )


def _run(tmp_path: Path, capsys, text: str, *flags: str) -> tuple[int, list[str], Path]:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    code = cli.main(["run", str(path), *flags])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "Warning" not in err, err  # no traceback, no numpy RuntimeWarning
    return code, [line for line in err.splitlines() if line.startswith("error:")], path


BAD_FILES = [
    ("delay inf", "[simulation]\ncomputation_delay_s = inf\n", "simulation.computation_delay_s = inf"),
    ("delay 1e300", "[simulation]\ncomputation_delay_s = 1e300\n", "simulation.computation_delay_s = 1e+300"),
    ("delay nan", "[simulation]\ncomputation_delay_s = nan\n", "simulation.computation_delay_s = nan"),
    ("period inf", "[simulation]\ncontrol_period_s = inf\n", "simulation.control_period_s = inf"),
    ("timestep 1e300", "[simulation]\ntimestep_s = 1e300\n", "simulation.timestep_s = 1e+300"),
    # [-1, 0], [0.6, -0.8], [0.6, 0.8]: three jets spread evenly, rank 3, can push neither way alone
    (
        "three jets",
        THRUSTERS + _jets(((0.1, 0.05), (-1.0, 0.0)), ((-0.1, 0.1), (0.6, -0.8)), ((0.1, -0.1), (0.6, 0.8))),
        "actuators.thrusters.set = ['j0', 'j1', 'j2']: cannot produce +x force, -x force, +y force, -y force",
    ),
    # four jets of rank 3 that only push +x and +y
    (
        "four jets that cannot push -x or -y",
        THRUSTERS
        + _jets(
            ((0.1, 0.1), (1.0, 0.0)), ((0.1, -0.1), (1.0, 0.0)), ((0.1, 0.1), (0.0, 1.0)), ((-0.1, 0.1), (0.0, 1.0))
        ),
        "cannot produce -x force, -y force, +z moment, -z moment:",
    ),
    ("empty set", THRUSTERS + "[actuators.thrusters]\nset = []\n", "actuators.thrusters.set = []: is empty"),
    (
        "thrust error std beyond 1 + bias",
        THRUSTERS + "[actuators.thrusters]\nthrust_error_std = 1.5\nthrust_error_bias = 0.2\n",
        "actuators.thrusters.thrust_error_std = 1.5: must be at most 1 + thrust_error_bias (= 1.2)",
    ),
    ("noise scale inf", "[sensors]\nnoise_scale = inf\n", "sensors.noise_scale = inf: must be a finite number >= 0"),
]


@pytest.mark.parametrize(("extra", "fragment"), [c[1:] for c in BAD_FILES], ids=[c[0] for c in BAD_FILES])
def test_a_hostile_file_exits_2_with_one_line_naming_file_and_field(tmp_path, capsys, extra, fragment):
    code, errors, path = _run(tmp_path, capsys, SMALL + extra)
    assert code == 2
    assert len(errors) == 1 and fragment in errors[0], errors
    assert errors[0].startswith(f"error: {path}: ")


def test_a_thruster_set_of_four_that_positively_spans_is_flown(tmp_path, capsys):
    """The minimum: four jets, each pair of opposite corners pushing the other way round."""
    jets = _jets(
        ((0.2, 0.1), (-1.0, 0.0)), ((-0.2, -0.1), (1.0, 0.0)), ((0.2, 0.1), (0.0, -1.0)), ((-0.2, -0.1), (0.0, 1.0))
    )
    code, errors, _ = _run(tmp_path, capsys, SMALL + THRUSTERS + jets)
    assert code == 0 and not errors


@pytest.mark.parametrize("value", ["inf", "1e300", "nan", "-1", "0"])
def test_inf_and_1e300_get_the_line_nan_gets(tmp_path, capsys, value):
    """The one rule: every value outside a field's range, whatever its kind, the same line."""
    code, errors, _ = _run(tmp_path, capsys, SMALL, "--controller-timeout", value)
    assert code == 2
    assert errors == [
        f"error: --controller-timeout = {float(value)!r}: {number_rule(0, MAX_WAIT_S, low_open=True, unit='s')}"
    ]


def test_the_rule_refuses_every_non_finite_or_unrepresentable_value_alike():
    for value in (float("nan"), float("inf"), -float("inf"), 1e300, 10**400, True, "1", None):
        with pytest.raises(ParameterError) as caught:
            check_number("f", value, 0.0, 10.0)
        assert caught.value.allowed == "must be a finite number from 0 to 10"
    assert check_number("f", np.float64(2.5), 0.0, 10.0) == 2.5


@pytest.mark.parametrize(
    "table",
    [
        "[sensors.bus_pos]\nquantum = 1e-320\nwhite_std = 1e-4\n",
        "[sensors]\nnoise_scale = 1e300\n[sensors.bus_pos]\nwhite_std = 1e-4\n",
        "[sensors.bus_pos]\nbias = 1e308\n",
    ],
    ids=["quantum 1e-320", "noise scale 1e300", "bias 1e308"],
)
def test_a_first_reading_that_is_not_finite_is_a_divergence_at_t_0(tmp_path, capsys, table):
    """The sensor model overflows at the first sample: the health check stops the run there,
    exit 3 with its time and cause; the JSON says so (0 s simulated, no metrics)."""
    out = tmp_path / "s.json"
    code, errors, _ = _run(tmp_path, capsys, SMALL + table, "--json", str(out), "--plot", str(tmp_path / "f.png"))
    assert code == 3
    assert errors[-1].startswith("error: case: simulation diverged at t = 0.0000 s: ")
    assert "--plot" in errors[0] and "diverged at its first sample" in errors[0]
    assert not (tmp_path / "f.png").exists()
    run = json.loads(out.read_text())["run"]
    assert run["diverged"] and run["diverged_at_s"] == 0.0 and run["simulated_s"] == 0.0


def test_thrust_errors_of_std_half_never_give_negative_thrust_and_keep_the_normal_draws():
    """A truncated normal: over 200 seeds a std of 0.5 (2.3 % of draws below -100 %) always
    runs; every error is >= -1; and a draw that needs no redraw is the plain normal's, so
    runs whose draws were all above -100 % are what they were before the truncation."""
    drive = ThrusterDrive(corner_thrusters(0.25, 0.125), thrust_error_std=0.5)
    n, seeds = drive.thrusters.count, np.arange(200)
    drive._ctrl, drive.nsim, drive.modulator = np.zeros((seeds.size, n)), seeds.size, None  # bind()'s part
    drive.reset(seeds)
    assert (drive.scale >= 0).all()
    plain = np.stack([g.standard_normal(n) for g in generators(seeds, ACTUATORS)])
    untouched = (1.0 + 0.5 * plain >= 0).all(axis=1)
    assert 0 < (~untouched).sum() < seeds.size  # some seeds needed a redraw, most did not
    np.testing.assert_array_equal(drive.scale[untouched], 1.0 + 0.5 * plain[untouched])


def test_thrust_error_std_half_runs_whatever_the_seed(tmp_path, capsys):
    for seed in (0, 1):  # seed 0 draws an error below -100 % at std 0.5 (it exited 2 before), seed 1 none
        text = SMALL + f"[simulation]\nseed = {seed}\n" + THRUSTERS + "[actuators.thrusters]\nthrust_error_std = 0.5\n"
        code, errors, _ = _run(tmp_path, capsys, text)
        assert code == 0 and not errors, errors


def test_tune_on_a_controller_without_gains_names_what_it_knows(capsys):
    assert cli.main(["tune", str(SCENARIOS / "fig09_lqr_oracle.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(
        "error: controller.type = 'lqr_oracle': offers no gains to scale on kind = \"spacecraft\"; tune knows "
    )
    known = err[0].split("tune knows ", 1)[1].split(", ")
    assert 'force_wbc (kind = "spacecraft6")' in known and 'rigid_pd (kind = "spacecraft")' in known
    assert not [k for k in known if k.startswith(("lqr_oracle", "pid_wbc", "ideal_wbc"))]
