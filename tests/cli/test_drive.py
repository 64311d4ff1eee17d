"""``run --realtime``, ``run --live`` and ``view``: pacing keeps the results and takes the
wall time it should; the live stream reaches a real Rerun server with the recording's
entities and the run's values; ``view`` without a display is one line and exit 5."""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
from conftest import FIG09, ROOT, SCENARIOS
from rerun.chunk import RrdReader

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario

ENV = {**os.environ, "MUJOCO_GL": "disable"}
CHAIN = SCENARIOS / "fig07_force_wbc_components.toml"


def cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", *args], capture_output=True, text=True, cwd=ROOT,
        env=env or ENV, timeout=300,
    )  # fmt: skip


@pytest.mark.slow
def test_realtime_paces_the_run_and_changes_no_result(tmp_path):
    """500 periods of 5 ms: a paced run cannot end before 500 x 5 ms = 2.5 s of wall time
    (each sample is released no earlier than t0 + k T), and pacing touches no number."""
    start = time.monotonic()
    paced = cli("run", str(CHAIN), "--horizon", "2.5", "--realtime", "--json", str(tmp_path / "rt.json"))
    wall = time.monotonic() - start
    assert paced.returncode == 0, paced.stderr
    assert cli("run", str(CHAIN), "--horizon", "2.5", "--json", str(tmp_path / "plain.json")).returncode == 0
    a, b = json.loads((tmp_path / "rt.json").read_text()), json.loads((tmp_path / "plain.json").read_text())
    assert a["metrics"] == b["metrics"]
    report = a["run"]["realtime"]
    assert report["periods"] == 500 and report["period_us"] == 5000.0
    assert 0 <= report["deadline_misses"] <= 500
    jitter = report["release_jitter_us"]
    assert 0 <= jitter["median"] <= jitter["p99"] <= jitter["max"]
    assert wall >= 499 * 0.005  # the last release is at t0 + 499 T
    assert "realtime: 500 periods of 5000 us" in paced.stdout and "deadline misses" in paced.stdout


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.slow
def test_live_streams_the_recordings_entities_and_the_runs_values_to_a_rerun_server(tmp_path):
    """A real ``rerun --serve-grpc --save`` on 127.0.0.1 receives the stream; read back, the
    bus x series is the run's sensed x, sample for sample (float64 as logged)."""
    rrd = tmp_path / "live.rrd"
    port = _free_port()
    rerun = ROOT / ".venv" / "bin" / "rerun"
    if not rerun.exists():
        rerun = type(rrd)(sys.executable).parent / "rerun"
    server = subprocess.Popen(
        [str(rerun), "--serve-grpc", "--bind", "127.0.0.1", "--port", str(port), "--save", str(rrd)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env={**ENV, "RERUN_ANALYTICS": "0"},
        start_new_session=True,  # the console script runs the real binary as a child: end both
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 20
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "rerun did not start"
                time.sleep(0.2)
        done = cli(
            "run", str(FIG09), "--horizon", "2.5", "--live", f"rerun+http://127.0.0.1:{port}/proxy",
            "--json", str(tmp_path / "s.json"),
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        time.sleep(1.0)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=20)
    with warnings.catch_warnings():  # a file saved by a stopped server has no footer: read it as a stream
        warnings.simplefilter("ignore")
        chunks = list(RrdReader(rrd).stream().to_chunks())
    entities = {c.entity_path for c in chunks}
    for path in ("/world/bus", "/world/springs", "/plots/displacement/x/bus", "/plots/force/f_cx", "/plots/waves/x/b"):
        assert path in entities, path
    times, values = [], []
    for chunk in chunks:
        batch = chunk.to_record_batch()
        if chunk.entity_path == "/plots/displacement/x/bus" and "sim_time" in batch.schema.names:
            times += [t.value for t in batch.column("sim_time")]
            values += [v[0] for v in batch.column("Scalars:scalars").to_pylist()]
    order = np.argsort(times)
    traj = run_scenario(dataclasses.replace(load_scenario(FIG09), horizon_s=2.5))
    np.testing.assert_array_equal(np.array(values)[order], traj.position[:-1, 0])  # samples 0..N-1, as sent
    np.testing.assert_allclose(np.array(times)[order] * 1e-9, traj.time_s[:-1], atol=1e-9)


@pytest.mark.slow
def test_view_without_a_display_is_one_line_and_exit_5():
    env = {k: v for k, v in ENV.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    done = cli("view", str(FIG09), env=env)
    assert done.returncode == 5
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "needs a display" in lines[0] and "DISPLAY" in lines[0]
    bad = cli("view", str(FIG09), "--speed", "0", env=env)
    assert bad.returncode == 2 and "--speed" in bad.stderr
    live = cli("run", str(FIG09), "--live", env=env)  # spawning a native viewer needs a display too
    assert live.returncode == 2 and "--live = 'spawn': a native viewer needs a display" in live.stderr
    chain = cli("run", str(CHAIN), "--live", "rerun+http://127.0.0.1:9/proxy", env=env)
    assert chain.returncode == 2
    assert "a chain plant has no live view: live views are made for planar spacecraft" in chain.stderr


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="no xvfb-run (apt-get install xvfb) for a virtual display")
def test_view_runs_the_loop_in_mujocos_viewer_on_a_virtual_display():
    """Under Xvfb the passive viewer opens, the loop runs to the horizon (2.5 s at 5x:
    at least 0.5 s of wall time) and the process ends cleanly (exit 0, no crash on exit)."""
    start = time.monotonic()
    done = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1280x720x24", sys.executable, "-m", "wbc_mujoco.cli", "view",
         str(CHAIN), "--horizon", "2.5", "--speed", "5"],
        capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "fig07_force_wbc_components: viewed 2.5 of 2.5 s" in done.stdout
    assert time.monotonic() - start >= 0.5
