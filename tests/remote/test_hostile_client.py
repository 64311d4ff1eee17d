"""The controller socket is a network surface: a hostile or broken client gets a clear
error and a clean end of the run, never a hang, a traceback, an unpickled object or a
half-read frame. Each case runs the real server (in a thread) against a raw socket."""

from __future__ import annotations

import dataclasses
import json
import pickle
import socket
import struct
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import quick_fig09

from wbc_mujoco.cli.drive import sample_observation
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.remote import protocol as p
from wbc_mujoco.remote.server import ControllerError, ControllerServer, parse_endpoint
from wbc_mujoco.sim.run import run_scenario

TIMEOUT_S = 1.0  # the server's wait for each message; a case that should not wait finishes far sooner


class Served:
    """The server side of one run, in a thread: listen, accept, run; keeps its outcome."""

    def __init__(self, scenario, timeout_s: float = TIMEOUT_S) -> None:
        self.server = ControllerServer(parse_endpoint("tcp://127.0.0.1:0"), timeout_s)
        self.endpoint = self.server.listen()
        self.error: BaseException | None = None
        self.traj = None
        self.scenario = scenario
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        try:
            controller = self.server.accept(self.scenario, 300, sample_observation(self.scenario))
            self.traj = run_scenario(self.scenario, controller=controller, allow_divergence=True)
            self.server.finish("done", len(self.traj.command))
        except BaseException as err:  # noqa: BLE001 - kept for the test to look at
            self.error = err
        finally:
            self.server.close()

    def outcome(self, within_s: float = 10.0) -> BaseException | None:
        self.thread.join(within_s)
        assert not self.thread.is_alive(), "the server did not end the run"
        return self.error


@pytest.fixture
def scenario(tmp_path):
    return dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.3)


def _connect(served: Served) -> socket.socket:
    sock = socket.create_connection(("127.0.0.1", served.endpoint.port), timeout=5)
    return sock


def _read(sock: socket.socket) -> tuple[int, bytes]:
    """One frame, or (0, b"") once the server has closed (a reset counts: it closed with
    our unread bytes in its buffer)."""
    try:
        head = b""
        while len(head) < p.HEADER.size:
            chunk = sock.recv(p.HEADER.size - len(head))
            if not chunk:
                return 0, b""
            head += chunk
        _, _, kind, n = p.HEADER.unpack(head)
        body = b""
        while len(body) < n:
            body += sock.recv(n - len(body))
        return kind, body
    except ConnectionResetError:
        return 0, b""


def _hello(sock: socket.socket) -> dict:
    kind, payload = _read(sock)
    assert kind == p.HELLO
    n_obs, n_cmd, period_s, n_periods, description = p.parse_hello(payload)
    assert (n_obs, n_cmd, period_s, n_periods) == (15, 3, 0.001, 300)  # 12 sensed + 3 reference values
    sock.sendall(p.frame(p.CLIENT_HELLO, b""))
    return description


def _expect(served: Served, sock: socket.socket, message: str, period: int) -> None:
    with sock:
        err = served.outcome()
        assert isinstance(err, ControllerError), err
        assert message in str(err) and err.period == period
        assert "partial run" in err.lines()[1]
        kind, text = _read(sock)
        while kind == p.OBSERVATION:  # the period it waited for in vain
            kind, text = _read(sock)
        if kind:  # the server says why before it closes (best effort)
            assert kind == p.ERROR and message in text.decode()
            assert _read(sock) == (0, b"")


def _command(k: int, values) -> bytes:  # type: ignore[no-untyped-def]
    return p.frame(p.COMMAND, struct.pack("<Q", k) + np.asarray(values, "<f8").tobytes())


def test_no_client_connects_in_time(scenario):
    served = Served(scenario, timeout_s=0.3)
    start = time.monotonic()
    err = served.outcome()
    assert isinstance(err, ControllerError) and "no controller connected within 0.3 s" in str(err)
    assert time.monotonic() - start < 5
    with pytest.raises(ConnectionRefusedError):  # the listener is closed: nobody can connect afterwards
        socket.create_connection(("127.0.0.1", served.endpoint.port), timeout=1)


def test_a_client_that_sends_no_hello(scenario):
    served = Served(scenario)
    sock = _connect(served)
    assert _read(sock)[0] == p.HELLO
    _expect(served, sock, "sent no hello within", 0)


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        (b"GET / HTTP/1.1\r\nHost: x\r\n\r\n", "malformed frame"),
        (p.HEADER.pack(p.MAGIC, 2, p.CLIENT_HELLO, 0), "protocol version 2: this testbed speaks version 1"),
        (p.HEADER.pack(p.MAGIC, 1, p.CLIENT_HELLO, 50_000_000), "oversized CLIENT_HELLO frame: 50000000 bytes"),
        (p.HEADER.pack(p.MAGIC, 1, p.COMMAND, 32), "expected CLIENT_HELLO, got frame type COMMAND"),
        (p.frame(p.CLIENT_HELLO, b"[1, 2]"), "a JSON list, not an object"),
        (p.frame(p.CLIENT_HELLO, b"\xff\xfe"), "malformed CLIENT_HELLO"),
        (p.frame(p.CLIENT_HELLO, b"[" * 4000), "malformed CLIENT_HELLO"),  # nested past Python's recursion limit
    ],
)
def test_a_bad_hello_ends_the_run_at_once(scenario, raw, message):
    served = Served(scenario)
    sock = _connect(served)
    assert _read(sock)[0] == p.HELLO
    sock.sendall(raw)
    start = time.monotonic()
    _expect(served, sock, message, 0)
    assert time.monotonic() - start < TIMEOUT_S  # it did not wait for a 50 MB payload


class _Planted:
    """Unpickling this creates a file: proof, if it appears, that a payload was unpickled."""

    target = ""

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (Path(self.target).write_text, ("unpickled",))


def test_a_pickle_is_never_unpickled(scenario, tmp_path):
    planted = _Planted()
    planted.target = str(tmp_path / "proof")
    pickle.loads(pickle.dumps(planted))  # the probe works: unpickling it writes the file
    assert (tmp_path / "proof").read_text() == "unpickled"
    planted.target = str(tmp_path / "pwned")
    served = Served(scenario)
    sock = _connect(served)
    assert _read(sock)[0] == p.HELLO
    sock.sendall(p.frame(p.CLIENT_HELLO, pickle.dumps(planted)))
    _expect(served, sock, "malformed CLIENT_HELLO", 0)
    assert not (tmp_path / "pwned").exists()


@pytest.mark.parametrize(
    ("reply", "message", "period"),
    [
        (lambda k: _command(k, [1.0, 2.0]), "wrong shape: a COMMAND of 24 bytes holds 2 values", 0),
        (lambda k: _command(k, [1.0, np.nan, 0.0]), "command y = nan in period 0: every command must be finite", 0),
        (lambda k: _command(k, [np.inf, 0.0, 0.0]), "command x = inf", 0),
        (lambda k: _command(k + 7, [0.0, 0.0, 0.0]), "a COMMAND for period 7 arrived where period 0", 0),
        (lambda k: p.frame(p.OBSERVATION, b""), "expected COMMAND or END, got frame type OBSERVATION", 0),
        (lambda k: p.frame(p.END, json.dumps({"status": "stop"}).encode()), "ended the run itself", 0),
        (lambda k: p.HEADER.pack(p.MAGIC, 1, p.COMMAND, 1 << 31), "oversized COMMAND frame", 0),
    ],
)
def test_a_bad_command_ends_the_run_with_the_reason(scenario, reply, message, period):
    served = Served(scenario)
    sock = _connect(served)
    _hello(sock)
    kind, payload = _read(sock)
    assert kind == p.OBSERVATION and struct.unpack_from("<Qd", payload) == (0, 0.0)
    sock.sendall(reply(0))
    _expect(served, sock, message, period)


def test_a_slow_client_times_out_and_a_vanished_one_is_noticed(scenario):
    served = Served(scenario, timeout_s=0.3)
    sock = _connect(served)
    _hello(sock)
    for k in range(3):  # three good periods, then silence
        assert _read(sock)[0] == p.OBSERVATION
        sock.sendall(_command(k, [0.0, 0.0, 0.0]))
    _expect(served, sock, "no command for period 3 within 0.3 s", 3)

    served = Served(scenario)
    sock = _connect(served)
    _hello(sock)
    assert _read(sock)[0] == p.OBSERVATION
    sock.sendall(_command(0, [0.0, 0.0, 0.0])[:10])  # half a frame, then gone
    sock.close()
    err = served.outcome()
    assert isinstance(err, ControllerError) and "closed the connection" in str(err) and err.period == 0


def test_endpoints_are_checked_and_loopback_is_the_default():
    assert parse_endpoint("tcp://:5555").host == "127.0.0.1"
    assert parse_endpoint("tcp://[::1]:0").loopback
    assert not parse_endpoint("tcp://0.0.0.0:5555").loopback
    for bad in ("5555", "udp://127.0.0.1:5", "tcp://127.0.0.1:99999", "tcp://127.0.0.1"):
        with pytest.raises(Exception, match="must be tcp://HOST:PORT"):
            parse_endpoint(bad)
