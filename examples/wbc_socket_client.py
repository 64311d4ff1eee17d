#!/usr/bin/env python3
"""Reference external controller: the paper's force WBC (Eqs. 9-15), run over the socket.

    wbc-mujoco run scenarios/fig09_xy_translation.toml --controller tcp://127.0.0.1:5555 &
    python examples/wbc_socket_client.py tcp://127.0.0.1:5555

It needs only Python and numpy (not wbc_mujoco): it is what flight software would do,
written against the protocol of docs/controller_protocol.md (version 1). The gains come from
the testbed's hello (the scenario's own controller), so the run equals ``wbc-mujoco run``
in-process; the arithmetic is that of wbc_mujoco/controllers/force_wbc.py, in the same order.

Exit status: 0 the run ended (END: done or diverged), 1 the testbed reported an error, 2 the
client could not connect or the scenario's controller is not a force WBC.
"""

from __future__ import annotations

import argparse
import json
import re
import socket
import struct
import sys
import time

import numpy as np

MAGIC, VERSION = b"WBCS", 1
HEADER = struct.Struct("<4sHHI")  # magic, version, type, payload length
HELLO_PREFIX = struct.Struct("<IIdQ")  # observation size, command size, period_s, n_periods
HELLO, CLIENT_HELLO, OBSERVATION, COMMAND, END, ERROR = 1, 2, 3, 4, 5, 6
MAX_PAYLOAD = 1 << 20


def recv_exact(sock: socket.socket, n: int) -> bytes:
    data = bytearray()
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise ConnectionError("the testbed closed the connection")
        data += chunk
    return bytes(data)


def read_frame(sock: socket.socket) -> tuple[int, bytes]:
    magic, version, kind, length = HEADER.unpack(recv_exact(sock, HEADER.size))
    if magic != MAGIC or version != VERSION or length > MAX_PAYLOAD:
        raise ConnectionError(f"not a version-{VERSION} testbed frame ({magic!r}, version {version}, {length} bytes)")
    return kind, recv_exact(sock, length)


def send_frame(sock: socket.socket, kind: int, payload: bytes) -> None:
    sock.sendall(HEADER.pack(MAGIC, VERSION, kind, len(payload)) + payload)


class ForceWbc:
    """Force WBC per axis: c = r/2 + b, f = k0 (c - q0), b = (q0 - Ic/Zc + I0/Z0)/2 with
    Ic the integral of the applied load (zero-order hold) and I0 the trapezoidal integral
    of the interface load f0."""

    def __init__(self, gains: dict, offsets: dict[str, tuple[int, int]]) -> None:
        self.k0 = np.array(gains["k0"], dtype=float)
        self.inv_zc = 1.0 / np.array(gains["zc"], dtype=float)
        z0 = np.array(gains["z0"], dtype=float)
        self.inv_z0 = 1.0 / z0 if gains["use_interface"] else np.zeros(len(z0))
        self.bus_axis = gains["moment_axis"] == "bus_centre"
        self.thrust_moment = gains["thrust_moment_in_torque_integral"]
        self.at = offsets
        self.int_fc = self.int_f0 = self.f0_prev = None
        self.t_prev = 0.0

    def part(self, y: np.ndarray, name: str) -> np.ndarray:
        a, b = self.at[name]
        return y[a:b]

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        q0, applied, r = self.part(y, "position"), self.part(y, "applied"), self.part(y, "reference")
        f0 = self.part(y, "interface")
        if self.bus_axis:
            f0 = f0.copy()
            f0[-1] = self.part(y, "interface_moment_bus")[0]
        load = applied
        if self.thrust_moment:  # the whole external moment about the system mass centre
            arm = q0[:2] - self.part(y, "system_com")
            load = applied.copy()
            load[2] += arm[0] * applied[1] - arm[1] * applied[0]
        if self.int_fc is None:
            self.int_fc, self.int_f0 = np.zeros_like(f0), np.zeros_like(f0)
        else:
            dt = t - self.t_prev
            self.int_fc += load * dt
            self.int_f0 += 0.5 * dt * (f0 + self.f0_prev)
        self.f0_prev, self.t_prev = f0.copy(), t
        b = 0.5 * (q0 - self.int_fc * self.inv_zc + self.int_f0 * self.inv_z0)
        c = 0.5 * r + b
        return self.k0 * (c - q0)


def connect(url: str, wait_s: float) -> socket.socket:
    match = re.fullmatch(r"tcp://\[?([^\]]*)\]?:([0-9]+)", url)
    if match is None:
        raise SystemExit(f"error: {url}: expected tcp://HOST:PORT")
    host, port = match[1] or "127.0.0.1", int(match[2])
    deadline = time.monotonic() + wait_s
    while True:  # the testbed may not be listening yet
        try:
            sock = socket.create_connection((host, port), timeout=wait_s)
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            return sock
        except OSError as err:
            if time.monotonic() > deadline:
                print(f"error: cannot connect to {url}: {err}", file=sys.stderr)
                raise SystemExit(2) from None
            time.sleep(0.05)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="force WBC over the wbc-mujoco controller socket")
    parser.add_argument("url", help="where the testbed listens, tcp://HOST:PORT")
    parser.add_argument("--wait", type=float, default=30.0, help="seconds to keep trying to connect")
    args = parser.parse_args(argv)
    sock = connect(args.url, args.wait)
    sock.settimeout(None)
    kind, payload = read_frame(sock)
    if kind != HELLO:
        print(f"error: expected HELLO, got frame type {kind}", file=sys.stderr)
        return 1
    n_obs, n_cmd, period_s, n_periods = HELLO_PREFIX.unpack_from(payload)
    hello = json.loads(payload[HELLO_PREFIX.size :])
    if hello["controller"]["type"] != "force_wbc":
        print(f"error: the scenario's controller is {hello['controller']['type']!r}, not force_wbc", file=sys.stderr)
        return 2
    offsets = {c["name"]: (c["offset"], c["offset"] + c["size"]) for c in hello["observation"]["channels"]}
    controller = ForceWbc(hello["controller"]["gains"], offsets)
    send_frame(sock, CLIENT_HELLO, json.dumps({"client": "wbc_socket_client.py", "controller": "force_wbc"}).encode())
    print(f"connected: {hello['scenario']['id']}, {n_periods} periods of {period_s:g} s, {n_obs} in, {n_cmd} out")
    while True:
        kind, payload = read_frame(sock)
        if kind == OBSERVATION:
            k, t = struct.unpack_from("<Qd", payload)
            y = np.frombuffer(payload, dtype="<f8", offset=16)
            command = controller(t, y)
            send_frame(sock, COMMAND, struct.pack("<Q", k) + command.astype("<f8").tobytes())
        elif kind == END:
            end = json.loads(payload)
            print(f"end: {end['status']} after {end['periods']} periods {end.get('message', '')}".rstrip())
            return 0
        elif kind == ERROR:
            print(f"error from the testbed: {payload.decode(errors='replace')}", file=sys.stderr)
            return 1
        else:
            print(f"error: unexpected frame type {kind}", file=sys.stderr)
            return 1


if __name__ == "__main__":
    sys.exit(main())
