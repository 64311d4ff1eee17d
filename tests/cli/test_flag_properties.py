"""Property-based tests of the command line's flags (issue 25): random values, hostile ones
among them (inf, 1e300, nan, huge integers, words), for every number flag of ``run`` on a
short chain scenario. The contract: exit 0, 2 or 3 with one-line messages and no
traceback; a refused number gets the one rule's line (``config/checks.py``), the same for
inf, 1e300 and nan. Two subprocess runs check that stderr holds no traceback for real."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import pytest
from conftest import ROOT
from hostile import FAST, main
from hypothesis import event, given, settings
from hypothesis import strategies as st

CHAIN = 'kind = "chain"\nhorizon_s = 0.05\n'
words = st.sampled_from(["inf", "-inf", "nan", "1e300", "-1e300", "1e-320", "0", "-1", "1", "0.5", "2", "x", "", "1e3"])
flag_values = words | st.floats(-10, 10).map(repr) | st.integers(-(2**70), 2**70).map(str)
# a horizon the run accepts stays short (a valid 5000 s would simulate 5000 s)
horizons = st.sampled_from(
    ["inf", "-inf", "nan", "1e300", "1e-320", "0", "-1", "x", "", "1e7", "0.05", "0.1"]
) | st.floats(-1.0, 0.2).map(repr)
flags = st.fixed_dictionaries(
    {},
    optional={
        "--horizon": horizons,
        "--timestep": flag_values,
        "--controller-timeout": flag_values,
        "--rrd-every": flag_values,
    },
)


@settings(FAST, max_examples=25)
@given(flags, st.booleans())
def test_any_number_flag_keeps_the_contract(tmp_path_factory, flags, with_json):
    tmp = tmp_path_factory.mktemp("f")
    path = tmp / "chain.toml"
    path.write_text(CHAIN, encoding="utf-8")
    argv = ["run", str(path)]
    for flag, value in flags.items():
        argv += [f"{flag}={value}"]  # = keeps a value that starts with '-' a value
    if "--rrd-every" in flags:
        argv += ["--rrd", str(tmp / "r.rrd")]  # a chain has no recording: refused, one line
    out = tmp / "out"
    out.mkdir()
    if with_json:
        argv += ["--json", str(out / "s.json")]
    code, lines = main(argv, outputs=out)
    event(f"exit {code}")
    if any(": error: argument " in line for line in lines):
        return  # argparse refused a word or a float where an integer goes (its own one line): nothing else ran
    for flag, value in flags.items():
        try:
            number = float(value)
        except ValueError:
            continue
        if flag == "--controller-timeout" and not (0 < number <= 86400):  # nan too: the same line
            assert (
                f"error: --controller-timeout = {number!r}: must be a finite number > 0 s and at most 86400 s" in lines
            )
        if flag == "--horizon" and not math.isfinite(number):
            assert code == 2 and any(line.startswith(f"error: --horizon = {number!r}: ") for line in lines), lines


def _subprocess(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MUJOCO_GL": "disable"}
    return subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", *args], capture_output=True, text=True, env=env, timeout=120, cwd=ROOT
    )


@pytest.mark.slow
def test_a_real_process_prints_one_line_and_no_traceback(tmp_path):
    """inf and 1e300 where NaN was always refused: exit 2 and the same one line each."""
    bad = tmp_path / "delay.toml"
    bad.write_text("horizon_s = 0.05\n[simulation]\ncomputation_delay_s = inf\n", encoding="utf-8")
    done = _subprocess("run", str(bad), "--controller-timeout", "1e300")
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [
        "error: --controller-timeout = 1e+300: must be a finite number > 0 s and at most 86400 s"
    ]  # the flags are checked before the file is read
    done = _subprocess("run", str(bad))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.splitlines() == [
        f"error: {bad}: simulation.computation_delay_s = inf: must be a finite number from 0 s to 1000 s "
        "(at most 1000000 steps of 0.001 s)"
    ]


@pytest.mark.slow
def test_a_real_process_reports_a_first_sample_divergence_without_numpy_warnings(tmp_path):
    path = tmp_path / "bias.toml"
    path.write_text(
        "horizon_s = 0.05\n[[spacecraft.appendages]]\nside = 'left'\nsegments = 1\n[[spacecraft.appendages]]\n"
        "side = 'right'\nsegments = 1\n[sensors.bus_pos]\nquantum = 1e-320\nwhite_std = 1e-4\n",
        encoding="utf-8",
    )
    done = _subprocess("run", str(path))
    assert done.returncode == 3, done.stderr
    assert "Traceback" not in done.stderr and "RuntimeWarning" not in done.stderr, done.stderr
    errors = [line for line in done.stderr.splitlines() if line.startswith("error:")]
    assert errors == [
        "error: bias: simulation diverged at t = 0.0000 s: a sensor reading is not finite (NaN or inf) [sensordata]"
    ]
