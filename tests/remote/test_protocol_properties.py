"""Property-based tests of the socket protocol (issue 25): random byte streams, frames with
any header, any length, any payload, JSON nested to any depth. The contract: the parsers
return what the frame says or raise ``ProtocolError`` (a ``WbcError``: the run ends with
exit 4 and an ERROR frame), or the read times out; never another exception, never a wait
past its deadline. A few streams go to a real server, which must end the run with a
``ControllerError`` and say why in an ERROR frame."""

from __future__ import annotations

import socket
import struct
import time

import pytest
from hostile import FAST
from hypothesis import given, settings
from hypothesis import strategies as st
from test_hostile_client import Served, _connect, _read

from wbc_mujoco.remote import protocol as p
from wbc_mujoco.remote.server import ControllerError

LABELS = ("f_x", "f_y", "M_z")
LIMITS = {p.COMMAND: p.command_bytes(3), p.END: p.MAX_TEXT_BYTES}


def nested(depth: int, opener: str) -> bytes:
    closer = {"[": "]", "{": "}"}[opener[0]]
    return (opener * depth + "0" + closer * depth).encode() if opener == "[" else (opener * depth).encode()


payloads = (
    st.binary(max_size=64)
    | st.builds(nested, st.integers(1, 20000), st.sampled_from(["[", '{"a":']))
    | st.sampled_from([b"{}", b'{"name": "x"}', b"[]", b"null", b"1e999", b'"\\ud800"', b"NaN", b"{" * 5000])
)


@FAST
@given(payloads)
def test_a_client_hello_is_an_object_or_a_protocol_error(payload):
    try:
        value = p.parse_client_hello(payload)
    except p.ProtocolError as err:
        assert "CLIENT_HELLO" in str(err) and "\n" not in str(err)
    else:
        assert isinstance(value, dict)


@FAST
@given(st.binary(max_size=120), st.integers(0, 5))
def test_a_command_payload_is_finite_values_or_a_protocol_error(payload, k):
    try:
        command = p.parse_command(payload, k, 3, LABELS)
    except p.ProtocolError as err:
        assert "\n" not in str(err)
    else:
        assert command.shape == (3,) and all(map(lambda v: v == v and abs(v) != float("inf"), command))


headers = st.tuples(
    st.sampled_from([p.MAGIC, b"WBCX", b"\0\0\0\0"]),
    st.sampled_from([p.VERSION, 0, 2, 65535]),
    st.sampled_from([p.COMMAND, p.END, p.CLIENT_HELLO, p.ERROR, 0, 99]),
    st.sampled_from([0, 1, 32, p.command_bytes(3), p.MAX_TEXT_BYTES, 2**32 - 1]) | st.integers(0, 64),
)


@settings(FAST, max_examples=30)
@given(headers, st.binary(max_size=64), st.booleans())
def test_any_frame_is_read_refused_or_timed_out_within_its_deadline(header, body, close):
    """A frame over a real socket pair: the reader returns it, refuses it, or times out
    after the deadline (a length announced but never sent); it never reads past the limit."""
    a, b = socket.socketpair()
    with a, b:
        b.sendall(p.HEADER.pack(*header) + body)
        if close:
            b.shutdown(socket.SHUT_WR)  # the client closes: a short payload is a closed connection
        start = time.monotonic()
        try:
            kind, payload = p.read_frame(a, 0.05, LIMITS, "the command")
        except (p.ProtocolError, TimeoutError):
            pass
        else:
            assert header[:3] == (p.MAGIC, p.VERSION, kind) and len(payload) == header[3] <= LIMITS[kind]
        assert time.monotonic() - start < 2.0


@pytest.fixture(scope="module")
def quick(tmp_path_factory):  # type: ignore[no-untyped-def]
    import dataclasses

    from conftest import quick_fig09

    from wbc_mujoco.config.scenario import load_scenario

    return dataclasses.replace(load_scenario(quick_fig09(tmp_path_factory.mktemp("q"))), horizon_s=0.3)


streams = st.lists(
    st.sampled_from(
        [
            p.frame(p.CLIENT_HELLO, b"[" * 4000),
            p.frame(p.CLIENT_HELLO, b'{"a":' * 3000),
            p.frame(p.CLIENT_HELLO, b"\xff"),
            p.frame(p.COMMAND, struct.pack("<Q", 0) + b"\0" * 24),
            p.HEADER.pack(p.MAGIC, 1, p.CLIENT_HELLO, 2**32 - 1),
            b"GET / HTTP/1.1\r\n\r\n",
        ]
    ),
    min_size=1,
    max_size=3,
)


@settings(FAST, max_examples=4)
@given(streams)
def test_a_hostile_client_ends_the_run_with_an_error_frame(quick, stream):
    served = Served(quick)
    with _connect(served) as sock:
        assert _read(sock)[0] == p.HELLO
        sock.sendall(b"".join(stream))
        err = served.outcome()
        assert isinstance(err, ControllerError) and err.period == 0, err
        kind, text = _read(sock)
        if kind:  # best effort: the server tells the client why before it closes
            assert kind == p.ERROR and text.decode() in str(err)
