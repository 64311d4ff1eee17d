"""Round-trip cost of the external-controller socket per control period, on localhost.

Runs the Fig. 9 scenario (``--horizon``, default 5 s = 5000 periods) in-process and through
the socket with the reference client (``examples/wbc_socket_client.py``, a separate
process), taking turns, and prints medians over ``--repeats``: the wall time of each, the
extra wall time per period of the socket run, and the testbed's own per-period round trip
(OBSERVATION sent to COMMAND received: framing, two loopback transfers, the client's
parsing and its force WBC):

    python benchmarks/socket_cost.py [--repeats R] [--horizon S]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "MUJOCO_GL": "disable", "PYTHONUNBUFFERED": "1"}
CLI = [sys.executable, "-m", "wbc_mujoco.cli", "run", str(ROOT / "scenarios" / "fig09_xy_translation.toml")]


def in_process(horizon: str, out: Path) -> float:
    start = time.perf_counter()
    subprocess.run([*CLI, "--horizon", horizon, "--json", str(out)], check=True, capture_output=True, env=ENV)
    return time.perf_counter() - start


def through_socket(horizon: str, out: Path) -> tuple[float, float]:
    start = time.perf_counter()
    testbed = subprocess.Popen(
        [*CLI, "--horizon", horizon, "--controller", "tcp://127.0.0.1:0", "--json", str(out)],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV,
    )  # fmt: skip
    assert testbed.stderr is not None
    port = testbed.stderr.readline().split(":")[-1].split()[0]
    subprocess.run(
        [sys.executable, str(ROOT / "examples" / "wbc_socket_client.py"), f"tcp://127.0.0.1:{port}"],
        check=True, capture_output=True, env=ENV,
    )  # fmt: skip
    assert testbed.wait() == 0
    wall = time.perf_counter() - start
    return wall, json.loads(out.read_text())["run"]["controller"]["round_trip_us"]["median"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--horizon", default="5")
    args = parser.parse_args()
    periods = round(float(args.horizon) / 0.001)
    local, remote, trips = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            local.append(in_process(args.horizon, Path(tmp) / "a.json"))
            wall, trip = through_socket(args.horizon, Path(tmp) / "b.json")
            remote.append(wall)
            trips.append(trip)
    a, b = statistics.median(local), statistics.median(remote)
    print(
        f"Fig. 9, {periods} periods, medians of {args.repeats} ({platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f})"
    )
    print(f"  in-process run          {a:7.2f} s wall")
    print(f"  through the socket      {b:7.2f} s wall  (+{(b - a) / periods * 1e6:.1f} us per period)")
    print(
        f"  round trip per period   {statistics.median(trips):7.1f} us (median of the runs' medians; "
        f"range {min(trips):.1f}-{max(trips):.1f} us)"
    )


if __name__ == "__main__":
    main()
