"""The external-controller protocol, version 1: length-prefixed binary frames over plain TCP.

The full description, precise enough to write a client from, is ``docs/controller_protocol.md``;
in short, every frame is a 12-byte header and a payload, all little-endian:

    magic  4 bytes  b"WBCS"
    version uint16  1
    type    uint16  HELLO 1, CLIENT_HELLO 2, OBSERVATION 3, COMMAND 4, END 5, ERROR 6
    length  uint32  payload bytes

    HELLO        testbed -> client: uint32 observation size, uint32 command size,
                 float64 period_s, uint64 n_periods, then UTF-8 JSON (names, units, sizes)
    CLIENT_HELLO client -> testbed: empty, or a UTF-8 JSON object (at most 4096 bytes)
    OBSERVATION  testbed -> client: uint64 period k, float64 t_k, float64[observation size]
    COMMAND      client -> testbed: uint64 period k (the observation's), float64[command size]
    END          either way: UTF-8 JSON {"status": ...}; the run is over
    ERROR        testbed -> client: UTF-8 text, why the testbed ends the run; then it closes

Nothing received is ever unpickled or evaluated: headers and numbers are read with
``struct``/``numpy.frombuffer``, the client's hello with ``json.loads`` (bounded). A frame's
length is checked against what its type allows before its payload is read.
"""

from __future__ import annotations

import json
import socket
import struct
import time
from typing import Any, Final

import numpy as np

from wbc_mujoco.errors import WbcError

__all__ = [
    "CLIENT_HELLO",
    "COMMAND",
    "END",
    "ERROR",
    "HEADER",
    "HELLO",
    "HELLO_PREFIX",
    "MAGIC",
    "MAX_CLIENT_HELLO_BYTES",
    "MAX_TEXT_BYTES",
    "OBSERVATION",
    "TYPE_NAMES",
    "VERSION",
    "ProtocolError",
    "command_bytes",
    "frame",
    "hello_payload",
    "observation_payload",
    "parse_client_hello",
    "parse_command",
    "parse_hello",
    "read_frame",
]

MAGIC: Final = b"WBCS"
VERSION: Final = 1
HEADER: Final = struct.Struct("<4sHHI")
HELLO_PREFIX: Final = struct.Struct("<IIdQ")
HELLO, CLIENT_HELLO, OBSERVATION, COMMAND, END, ERROR = 1, 2, 3, 4, 5, 6
TYPE_NAMES: Final = {
    HELLO: "HELLO",
    CLIENT_HELLO: "CLIENT_HELLO",
    OBSERVATION: "OBSERVATION",
    COMMAND: "COMMAND",
    END: "END",
    ERROR: "ERROR",
}
MAX_CLIENT_HELLO_BYTES: Final = 4096
MAX_TEXT_BYTES: Final = 65536  # the testbed's hello, END and ERROR texts
_K = struct.Struct("<Q")
_KT = struct.Struct("<Qd")


class ProtocolError(WbcError):
    """What the peer sent (or did not send in time) is not the protocol."""


def frame(kind: int, payload: bytes = b"") -> bytes:
    return HEADER.pack(MAGIC, VERSION, kind, len(payload)) + payload


def _recv_exact(sock: socket.socket, n: int, deadline: float, what: str) -> bytes:
    chunks, got = [], 0
    while got < n:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise TimeoutError(what)
        sock.settimeout(remaining)
        try:
            chunk = sock.recv(min(n - got, 1 << 16))
        except TimeoutError:
            raise TimeoutError(what) from None
        if not chunk:
            raise ProtocolError(f"the controller closed the connection while the testbed waited for {what}")
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def read_frame(sock: socket.socket, timeout_s: float, limits: dict[int, int], what: str) -> tuple[int, bytes]:
    """One frame whose type is a key of limits and whose length is at most limits[type].

    Raises:
        TimeoutError: the whole frame did not arrive within timeout_s (what: for the message).
        ProtocolError: a bad magic, version or type, an oversized length, or a closed socket.
    """
    deadline = time.monotonic() + timeout_s
    magic, version, kind, length = HEADER.unpack(_recv_exact(sock, HEADER.size, deadline, what))
    if magic != MAGIC:
        raise ProtocolError(f"malformed frame: it starts with {magic!r}, not {MAGIC!r} (not a wbc-mujoco client?)")
    if version != VERSION:
        raise ProtocolError(f"protocol version {version}: this testbed speaks version {VERSION}")
    if kind not in limits:
        expected = " or ".join(TYPE_NAMES[k] for k in limits)
        raise ProtocolError(f"expected {expected}, got frame type {TYPE_NAMES.get(kind, kind)}")
    if length > limits[kind]:
        raise ProtocolError(
            f"oversized {TYPE_NAMES[kind]} frame: {length} bytes announced, at most {limits[kind]} allowed"
        )
    return kind, _recv_exact(sock, length, deadline, what)


def hello_payload(n_obs: int, n_cmd: int, period_s: float, n_periods: int, description: dict[str, Any]) -> bytes:
    text = json.dumps(description, allow_nan=False).encode()
    if len(text) > MAX_TEXT_BYTES - HELLO_PREFIX.size:
        raise ProtocolError(f"the hello is {len(text)} bytes, over the protocol's {MAX_TEXT_BYTES}")
    return HELLO_PREFIX.pack(n_obs, n_cmd, period_s, n_periods) + text


def parse_hello(payload: bytes) -> tuple[int, int, float, int, dict[str, Any]]:
    """(observation size, command size, period_s, n_periods, description) of a HELLO payload."""
    try:
        n_obs, n_cmd, period_s, n_periods = HELLO_PREFIX.unpack_from(payload)
        description = json.loads(payload[HELLO_PREFIX.size :].decode())
    except (struct.error, UnicodeDecodeError, ValueError, RecursionError):
        raise ProtocolError("malformed HELLO: a 24-byte prefix and a UTF-8 JSON object expected") from None
    return n_obs, n_cmd, period_s, n_periods, description


def parse_client_hello(payload: bytes) -> dict[str, Any]:
    """The client's hello: empty, or a JSON object (bounded by the frame limit)."""
    if not payload:
        return {}
    try:
        value = json.loads(payload.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):  # RecursionError: 4000 '[' nest too deep
        raise ProtocolError("malformed CLIENT_HELLO: its payload must be empty or a UTF-8 JSON object") from None
    if not isinstance(value, dict):
        raise ProtocolError(f"malformed CLIENT_HELLO: a JSON {type(value).__name__}, not an object")
    return value


def observation_payload(k: int, t: float, vector: np.ndarray) -> bytes:
    return _KT.pack(k, t) + np.ascontiguousarray(vector, dtype="<f8").tobytes()


def command_bytes(n_cmd: int) -> int:
    """The exact payload length of a COMMAND with n_cmd values."""
    return _K.size + 8 * n_cmd


def parse_command(payload: bytes, k: int, n_cmd: int, labels: tuple[str, ...]) -> np.ndarray:
    """The (n_cmd,) command of a COMMAND payload for period k, or a ProtocolError."""
    if len(payload) != command_bytes(n_cmd):
        values = (len(payload) - _K.size) / 8
        shown = f"{values:g}" if values >= 0 else "no"
        raise ProtocolError(
            f"wrong shape: a COMMAND of {len(payload)} bytes holds {shown} values; "
            f"this run's command has {n_cmd} ({', '.join(labels)}), {command_bytes(n_cmd)} bytes"
        )
    (got,) = _K.unpack_from(payload)
    if got != k:
        raise ProtocolError(f"a COMMAND for period {got} arrived where period {k} was expected")
    command = np.frombuffer(payload, dtype="<f8", offset=_K.size).astype(float)
    bad = np.flatnonzero(~np.isfinite(command))
    if bad.size:
        i = int(bad[0])
        raise ProtocolError(f"command {labels[i]} = {float(command[i])} in period {k}: every command must be finite")
    return command
