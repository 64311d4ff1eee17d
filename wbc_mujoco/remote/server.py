"""The testbed's side of the external-controller socket: listen, wait for one client, then
lock-step with it, one OBSERVATION out and one COMMAND back per control period.

    with ControllerServer(parse_endpoint("tcp://127.0.0.1:5555"), timeout_s=30) as server:
        server.listen()
        controller = server.accept(scenario)        # the hello both ways
        traj = run_scenario(scenario, controller=controller, allow_divergence=True)
        server.finish(traj)

Whatever goes wrong with the client (none connects in time, it answers too slowly, it closes,
it sends a malformed, oversized, wrong-version or wrong-shape frame, or a non-finite command)
raises ``ControllerError`` from inside the loop: the run stops there, the client is sent an
ERROR frame with the reason (best effort) and the socket is closed.
"""

from __future__ import annotations

import dataclasses
import ipaddress
import json
import re
import socket
import time
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.checks import MAX_WAIT_S, check_number
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.errors import ParameterError, WbcError
from wbc_mujoco.remote import protocol as p
from wbc_mujoco.sensing.channels import ChannelLayout, observation_layout, reference_channel
from wbc_mujoco.sensing.observation import Observation

__all__ = ["DEFAULT_TIMEOUT_S", "ControllerError", "ControllerServer", "Endpoint", "RemoteController", "parse_endpoint"]

DEFAULT_TIMEOUT_S: Final = 30.0
_ENDPOINT = re.compile(r"tcp://(?P<host>\[[0-9a-fA-F:.]+\]|[A-Za-z0-9.\-]*):(?P<port>[0-9]{1,5})")


class ControllerError(WbcError):
    """The external controller failed; the run stopped at ``period`` of ``n_periods``."""

    def __init__(self, message: str, period: int, n_periods: int, period_s: float) -> None:
        self.period, self.n_periods, self.time_s = period, n_periods, period * period_s
        super().__init__(message)

    def lines(self) -> list[str]:
        return [
            str(self),
            f"the run stopped at period {self.period} of {self.n_periods} (t = {self.time_s:g} s): "
            "a partial run; no output was written",
        ]


@dataclass(frozen=True)
class Endpoint:
    host: str
    port: int

    @property
    def loopback(self) -> bool:
        try:
            return ipaddress.ip_address(self.host).is_loopback
        except ValueError:
            return self.host == "localhost"

    def __str__(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"tcp://{host}:{self.port}"


def parse_endpoint(text: str, flag: str = "--controller") -> Endpoint:
    """tcp://HOST:PORT (HOST empty: 127.0.0.1; PORT 0: any free port)."""
    match = _ENDPOINT.fullmatch(text)
    if match is None or int(match["port"]) > 65535:
        raise ParameterError(flag, text, "must be tcp://HOST:PORT, e.g. tcp://127.0.0.1:5555 (port 0: any free port)")
    host = match["host"].strip("[]") or "127.0.0.1"
    return Endpoint(host, int(match["port"]))


def describe(scenario: Scenario, layout: ChannelLayout, timeout_s: float) -> dict[str, Any]:
    """The hello's JSON: what the run is and the names, units, sizes and offsets of both sides."""
    kind = scenario.plant_kind
    channels = [*layout.channels, reference_channel(kind.axes)]
    offsets, start = [], 0
    for c in channels:
        offsets.append({**c.as_dict(), "offset": start})
        start += c.size
    command = kind.command_channel(scenario.plant)
    spec_type = next((name for name, cls in kind.controllers.items() if isinstance(scenario.controller, cls)), "")
    made = scenario.make_controller()
    gains = getattr(made, "gains", None)
    return {
        "protocol": "wbc-mujoco external controller",
        "version": p.VERSION,
        "scenario": {"id": scenario.id, "title": scenario.title, "kind": scenario.kind},
        "period_s": scenario.simulation.control_period_s,
        "horizon_s": scenario.horizon_s,
        "observation": {"size": start, "channels": offsets},
        "command": command.as_dict(),
        # the scenario's own controller, for a client that reproduces it (the reference client)
        "controller": {
            "type": spec_type,
            "gains": dataclasses.asdict(gains) if dataclasses.is_dataclass(gains) else {},
        },
        "timeout_s": timeout_s,
    }


class RemoteController:
    """A ``Controller`` whose commands come from the client (one round trip per call).

    Attributes:
        round_trips_s: the wall time of each period's OBSERVATION-out to COMMAND-in.
    """

    def __init__(self, server: ControllerServer, layout: ChannelLayout, scenario: Scenario) -> None:
        self.server, self.layout, self.reference = server, layout, scenario.reference
        self.labels = scenario.plant_kind.axes
        self.n_cmd = len(self.labels)
        self.k = 0
        self.round_trips_s: list[float] = []
        self._limits = {p.COMMAND: p.command_bytes(self.n_cmd), p.END: p.MAX_TEXT_BYTES}

    def reset(self) -> None:
        self.k = 0
        self.round_trips_s = []

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        vector = np.concatenate([self.layout.flatten(obs), self.reference(t)])
        start = time.perf_counter()
        command = self.server.exchange(self.k, t, vector, self._limits, self.labels)
        self.round_trips_s.append(time.perf_counter() - start)
        self.k += 1
        return command[None, :]


class ControllerServer:
    """Listens on one endpoint for one client (see the module docstring).

    Args:
        endpoint: where to listen (127.0.0.1 unless told otherwise).
        timeout_s: how long to wait for the client to connect, and for each of its answers.
    """

    def __init__(self, endpoint: Endpoint, timeout_s: float = DEFAULT_TIMEOUT_S) -> None:
        # a socket deadline is a C time_t: inf and 1e300 are refused as NaN is (config/checks.py)
        check_number("--controller-timeout", timeout_s, 0.0, MAX_WAIT_S, low_open=True, unit="s")
        self.endpoint, self.timeout_s = endpoint, float(timeout_s)
        self._listener: socket.socket | None = None
        self._conn: socket.socket | None = None
        self.n_periods, self.period_s = 0, 0.0

    def __enter__(self) -> ControllerServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def listen(self) -> Endpoint:
        """Bind and listen; the endpoint with its actual port (port 0 picks a free one)."""
        family = socket.AF_INET6 if ":" in self.endpoint.host else socket.AF_INET
        try:
            self._listener = socket.create_server((self.endpoint.host, self.endpoint.port), family=family, backlog=1)
        except OSError as err:
            raise ParameterError("--controller", str(self.endpoint), f"cannot listen there ({err.strerror})") from None
        self.endpoint = Endpoint(self.endpoint.host, self._listener.getsockname()[1])
        return self.endpoint

    def _fail(self, message: str, period: int) -> ControllerError:
        if self._conn is not None:
            try:  # best effort: tell the client why, then end
                self._conn.settimeout(1.0)
                self._conn.sendall(p.frame(p.ERROR, message.encode()[: p.MAX_TEXT_BYTES]))
            except OSError:
                pass
        self.close()
        return ControllerError(f"controller {self.endpoint}: {message}", period, self.n_periods, self.period_s)

    def accept(self, scenario: Scenario, n_periods: int, sample: Observation) -> RemoteController:
        """Wait for the client, exchange hellos, return the controller that talks to it."""
        assert self._listener is not None, "listen() first"
        self.n_periods, self.period_s = n_periods, scenario.simulation.control_period_s
        self._listener.settimeout(self.timeout_s)
        try:
            conn, _ = self._listener.accept()
        except TimeoutError:
            raise self._fail(f"no controller connected within {self.timeout_s:g} s", 0) from None
        finally:
            if self._listener is not None:
                self._listener.close()  # one client only: nobody else can connect now
                self._listener = None
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._conn = conn
        layout = observation_layout(scenario.plant_kind.axes, sample)
        description = describe(scenario, layout, self.timeout_s)
        n_obs = description["observation"]["size"]
        hello = p.hello_payload(n_obs, len(scenario.plant_kind.axes), self.period_s, n_periods, description)
        try:
            conn.sendall(p.frame(p.HELLO, hello))
            _, payload = p.read_frame(conn, self.timeout_s, {p.CLIENT_HELLO: p.MAX_CLIENT_HELLO_BYTES}, "its hello")
            p.parse_client_hello(payload)
        except TimeoutError:
            raise self._fail(f"the controller sent no hello within {self.timeout_s:g} s", 0) from None
        except (p.ProtocolError, OSError) as err:
            raise self._fail(str(err) if isinstance(err, p.ProtocolError) else f"connection lost: {err}", 0) from None
        return RemoteController(self, layout, scenario)

    def exchange(
        self, k: int, t: float, vector: np.ndarray, limits: dict[int, int], labels: tuple[str, ...]
    ) -> np.ndarray:
        """Send period k's observation, return the client's command for it."""
        if self._conn is None:
            raise self._fail("the connection is closed", k)
        try:
            self._conn.sendall(p.frame(p.OBSERVATION, p.observation_payload(k, t, vector)))
            kind, payload = p.read_frame(self._conn, self.timeout_s, limits, f"the command of period {k}")
            if kind == p.END:
                raise p.ProtocolError(f"the controller ended the run itself (END in period {k})")
            return p.parse_command(payload, k, len(labels), labels)
        except TimeoutError:
            raise self._fail(f"no command for period {k} within {self.timeout_s:g} s (too slow, or gone)", k) from None
        except p.ProtocolError as err:
            raise self._fail(str(err), k) from None
        except OSError as err:
            raise self._fail(f"connection lost in period {k}: {err.strerror or err}", k) from None

    def finish(self, status: str, periods: int, message: str = "") -> None:
        """Tell the client the run is over (END) and close."""
        if self._conn is not None:
            text = json.dumps({"status": status, "periods": periods, "message": message}).encode()
            try:
                self._conn.settimeout(1.0)
                self._conn.sendall(p.frame(p.END, text))
            except OSError:
                pass
        self.close()

    def close(self) -> None:
        for sock in (self._conn, self._listener):
            if sock is not None:
                sock.close()
        self._conn = self._listener = None
