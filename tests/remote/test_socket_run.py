"""``wbc-mujoco run --controller``: the run through the socket with the reference clients (Python
and C) equals the in-process run, every metric to 1e-12; a failing client ends the run with
exit 4, a partial-run message and no output file. Real processes on 127.0.0.1."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import FIG09, ROOT

ENV = {**os.environ, "MUJOCO_GL": "disable", "PYTHONUNBUFFERED": "1"}
CLIENT = ROOT / "examples" / "wbc_socket_client.py"
HORIZON = "5"  # the bus and tips settle (2 %) by 3.2 s: every metric is defined
LISTENING = re.compile(r"listening on tcp://127\.0\.0\.1:(\d+)")


def _testbed(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "wbc_mujoco.cli", "run", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=ROOT,
    )


def _port(testbed: subprocess.Popen[str]) -> int:
    assert testbed.stderr is not None
    line = testbed.stderr.readline()
    match = LISTENING.search(line)
    assert match, line
    return int(match[1])


def _run_with(client: list[str], json_path: Path, scenario: Path = FIG09) -> tuple[int, str, str, str]:
    """(testbed exit status, its stdout, its stderr, the client's stdout)."""
    testbed = _testbed(
        str(scenario), "--horizon", HORIZON, "--controller", "tcp://127.0.0.1:0", "--json", str(json_path)
    )
    port = _port(testbed)
    argv = [arg.replace("PORT", str(port)) for arg in client]
    done = subprocess.run(argv, capture_output=True, text=True, env=ENV, timeout=300)
    out, err = testbed.communicate(timeout=300)
    assert done.returncode == 0, done.stderr
    return testbed.returncode, out, err, done.stdout


@pytest.fixture(scope="module")
def in_process(tmp_path_factory) -> dict:
    path = tmp_path_factory.mktemp("inproc") / "run.json"
    done = subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", "run", str(FIG09), "--horizon", HORIZON, "--json", str(path)],
        capture_output=True,
        text=True,
        env=ENV,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(path.read_text())


def _leaves(tree: object, prefix: str = "") -> dict[str, object]:
    if isinstance(tree, dict):
        return {k: v for key, value in tree.items() for k, v in _leaves(value, f"{prefix}.{key}").items()}
    if isinstance(tree, list):
        return {k: v for i, value in enumerate(tree) for k, v in _leaves(value, f"{prefix}[{i}]").items()}
    return {prefix: tree}


def _assert_same_metrics(socket_run: dict, in_process: dict) -> None:
    """Every metric leaf equal to 1e-12 (relative, or absolute near zero); none missing."""
    a, b = _leaves(socket_run["metrics"]), _leaves(in_process["metrics"])
    assert a.keys() == b.keys() and len(a) > 20
    for key, value in b.items():
        if isinstance(value, float):
            assert a[key] == pytest.approx(value, rel=1e-12, abs=1e-12), key
        else:
            assert a[key] == value, key
    settling = [v for k, v in b.items() if "settling" in k]
    assert sum(isinstance(v, float) for v in settling) >= 3  # bus and both tips settled: times, not "never"


@pytest.mark.slow
def test_the_python_reference_client_over_the_socket_is_the_in_process_run(tmp_path, in_process):
    status, out, err, client_out = _run_with([sys.executable, str(CLIENT), "tcp://127.0.0.1:PORT"], tmp_path / "s.json")
    assert status == 0, err
    assert "connected: fig09_xy_translation, 5000 periods of 0.001 s, 15 in, 3 out" in client_out
    assert "end: done after 5000 periods" in client_out
    summary = json.loads((tmp_path / "s.json").read_text())
    _assert_same_metrics(summary, in_process)
    assert summary["stable"] is None  # the scenario's analysis says nothing about an external controller
    trips = summary["run"]["controller"]["round_trip_us"]
    assert 0 < trips["median"] <= trips["p99"] <= trips["max"]
    assert "closed loop: not analysed (an external controller)" in out and "round trip" in out


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no gcc to compile examples/wbc_socket_client.c")
@pytest.mark.slow
def test_the_c_client_over_the_socket_is_the_in_process_run(tmp_path, in_process):
    binary = tmp_path / "wbc_socket_client"
    source = ROOT / "examples" / "wbc_socket_client.c"
    flags = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off"]
    subprocess.run(["gcc", *flags, "-o", str(binary), str(source), "-lm"], check=True, capture_output=True)
    status, _, err, client_out = _run_with([str(binary), "127.0.0.1", "PORT"], tmp_path / "c.json")
    assert status == 0, err
    assert '"status": "done", "periods": 5000' in client_out
    _assert_same_metrics(json.loads((tmp_path / "c.json").read_text()), in_process)


NAN_CLIENT = """
import socket, struct, sys
sock = socket.create_connection(("127.0.0.1", int(sys.argv[1])))
def read():
    head = b""
    while len(head) < 12:
        head += sock.recv(12 - len(head))
    n = struct.unpack("<4sHHI", head)[3]
    body = b""
    while len(body) < n:
        body += sock.recv(n - len(body))
    return struct.unpack("<4sHHI", head)[2], body
read()
sock.sendall(struct.pack("<4sHHI", b"WBCS", 1, 2, 0))
for k in range(4):
    read()
    value = float("nan") if k == 3 else 0.0
    sock.sendall(struct.pack("<4sHHI", b"WBCS", 1, 4, 32) + struct.pack("<Qddd", k, 0.0, value, 0.0))
kind, text = read()
print(kind, text.decode())
"""


@pytest.mark.slow
def test_a_nan_command_ends_the_cli_run_with_exit_4_and_writes_nothing(tmp_path):
    outputs = tmp_path / "out"
    outputs.mkdir()
    testbed = _testbed(
        str(FIG09), "--horizon", HORIZON, "--controller", "tcp://127.0.0.1:0", "--json", str(outputs / "s.json"),
        "--rrd", str(outputs / "s.rrd"),
    )  # fmt: skip
    port = _port(testbed)
    client = subprocess.run([sys.executable, "-c", NAN_CLIENT, str(port)], capture_output=True, text=True, timeout=60)
    out, err = testbed.communicate(timeout=60)
    assert testbed.returncode == 4
    assert client.stdout.startswith("6 command y = nan in period 3")  # ERROR frame with the reason
    lines = [line for line in err.splitlines() if line]
    assert lines[0].endswith("command y = nan in period 3: every command must be finite")
    assert "the run stopped at period 3 of 5000 (t = 0.003 s): a partial run; no output was written" in lines[1]
    assert "Traceback" not in err and out == ""
    assert list(outputs.iterdir()) == []  # no output, not even a temporary file


@pytest.mark.slow
def test_a_missing_client_times_out_with_one_clear_line(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", "run", str(FIG09), "--controller", "tcp://127.0.0.1:0",
         "--controller-timeout", "0.5", "--json", str(tmp_path / "s.json")],
        capture_output=True, text=True, env=ENV, cwd=ROOT, timeout=60,
    )  # fmt: skip
    assert done.returncode == 4
    assert "no controller connected within 0.5 s" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "s.json").exists()
    bad = subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", "run", str(FIG09), "--controller", "127.0.0.1:5555"],
        capture_output=True, text=True, env=ENV, cwd=ROOT, timeout=60,
    )  # fmt: skip
    assert bad.returncode == 2 and "--controller = '127.0.0.1:5555': must be tcp://HOST:PORT" in bad.stderr
