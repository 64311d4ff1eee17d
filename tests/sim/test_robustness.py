"""Nothing half-written, a clean stop on Ctrl-C, and the same answer every time."""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import FIG09, ROOT, default_sigint

from wbc_mujoco import cli
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.io import atomic_write, write_json
from wbc_mujoco.sim.run import run_scenario

ENV = {**os.environ, "MUJOCO_GL": "disable"}


class _Crash(Exception):
    pass


@pytest.mark.parametrize("error", [_Crash, KeyboardInterrupt])
def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path: Path, error: type[BaseException]) -> None:
    target = tmp_path / "summary.json"
    write_json(target, {"version": "old"})

    def half_then_fail(tmp: Path) -> None:
        tmp.write_text('{"version": "ne')  # a part of the new file, then the crash
        raise error

    with pytest.raises(error):
        atomic_write(target, half_then_fail)
    assert json.loads(target.read_text()) == {"version": "old"}
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def test_a_crash_mid_run_writes_no_output(tmp_path: Path, monkeypatch, capsys) -> None:
    """An exception inside the simulation (here: in the summary step) leaves no JSON behind."""

    def boom(*args, **kwargs):
        raise _Crash("mid-run")

    monkeypatch.setattr(cli.commands, "summarize", boom)
    out = tmp_path / "s.json"
    with pytest.raises(_Crash):
        cli.main(["run", str(FIG09), "--horizon", "3", "--json", str(out)])
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_ctrl_c_stops_cleanly_with_one_line(tmp_path: Path) -> None:
    out = tmp_path / "s.json"
    proc = subprocess.Popen(
        [sys.executable, "-m", "wbc_mujoco.cli", "run", str(FIG09), "--progress", "--json", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=ROOT,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    assert proc.stderr is not None
    seen = ""
    while "%" not in seen and time.monotonic() < deadline:  # wait until the loop is running
        seen += proc.stderr.read(1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    last = (seen + err).replace("\r", "\n").strip().splitlines()[-1]
    assert last == "interrupted (Ctrl-C): stopped; no partial output written"
    assert "Traceback" not in seen + err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_cli_and_library_agree_bitwise_across_processes(tmp_path: Path) -> None:
    """Two CLI processes and this one: the same trajectory digest, the same metrics."""
    digests, metrics = [], []
    for i in range(2):
        out = tmp_path / f"run{i}.json"
        result = subprocess.run(
            [sys.executable, "-m", "wbc_mujoco.cli", "run", str(FIG09), "--horizon", "4", "--json", str(out)],
            capture_output=True,
            text=True,
            env={**ENV, "PYTHONHASHSEED": str(i)},  # different hash seeds: no dict-order luck
            cwd=ROOT,
            timeout=300,
        )
        assert result.returncode == 0, result.stderr
        summary = json.loads(out.read_text())
        digests.append(summary["run"]["trajectory_sha256"])
        metrics.append(summary["metrics"])
    sc = load_scenario(FIG09)
    here = run_scenario(dataclasses.replace(sc, horizon_s=4.0))
    assert digests[0] == digests[1] == here.digest()
    assert metrics[0] == metrics[1]
