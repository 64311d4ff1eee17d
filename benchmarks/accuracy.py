"""What a faster integrator setting costs in accuracy: the Fig. 9 metrics against RK4 at 1 ms.

    python benchmarks/accuracy.py [--json PATH] [--engine compiled|python]

Runs the Fig. 9 scenario (40 s) with Euler and implicitfast at 1, 2 and 5 ms and RK4 at 2,
4 and 5 ms, and prints each setting's metrics, their difference from RK4 at 1 ms (the
scenario's setting; halving it moves no metric by 0.5 %, docs/numerics.md), whether it
diverged (and when), and its wall time against the reference's, as a Markdown table.

The stability limits are known beforehand: the lattice's top mode is 475.15 rad/s, so
explicit-velocity Euler (and implicitfast, the same here: the springs are undamped and
not implicit) needs omega dt < 2 (dt < 4.2 ms), RK4 omega dt < 2.83 (dt < 5.95 ms).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "disable")

from wbc_mujoco.config.scenario import load_scenario  # noqa: E402
from wbc_mujoco.io import write_json  # noqa: E402
from wbc_mujoco.sim.run import run_scenario  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIG09 = ROOT / "scenarios" / "fig09_xy_translation.toml"
REFERENCE = ("RK4", 0.001)
SETTINGS = [
    ("Euler", 0.001),
    ("Euler", 0.002),
    ("Euler", 0.005),
    ("implicitfast", 0.001),
    ("implicitfast", 0.002),
    ("implicitfast", 0.005),
    ("RK4", 0.002),
    ("RK4", 0.004),
    ("RK4", 0.005),
]
POINTS = ("bus", "tip_left", "tip_right")


def _settling(m: dict[str, Any]) -> float:
    return max(m[p]["settling_time_s"] or math.inf for p in POINTS)


def _tips(m: dict[str, Any], key: str) -> float:
    return max(m["tip_left"][key], m["tip_right"][key])


# (label, getter, unit scale, unit) of each column
COLUMNS = [
    ("settling (furthest point)", _settling, 1.0, "s"),
    ("bus overshoot", lambda m: m["bus"]["overshoot_pct"], 1.0, "%"),
    ("tip residual (last 5 s)", lambda m: _tips(m, "residual_m"), 1e6, "µm"),
    ("peak force", lambda m: m["force_peak_n"], 1.0, "N"),
    ("tip final error", lambda m: _tips(m, "final_error_m"), 1e3, "mm"),
]


def run(integrator: str, dt: float, engine: str) -> dict[str, Any]:
    base = load_scenario(FIG09)
    sim = dataclasses.replace(base.simulation, integrator=integrator, timestep_s=dt)
    scenario = dataclasses.replace(base, simulation=sim)
    start = time.perf_counter()
    traj = run_scenario(scenario, allow_divergence=True, engine=engine)
    wall = time.perf_counter() - start
    out: dict[str, Any] = {"integrator": integrator, "timestep_s": dt, "wall_s": wall, "engine": traj.meta["engine"]}
    if traj.diverged:
        return {**out, "diverged_at_s": traj.diverged_at_s, "divergence_quantity": traj.divergence_quantity}
    metrics = scenario.plant_kind.metrics(traj).as_dict()
    return {**out, "diverged_at_s": None, "values": {label: get(metrics) for label, get, _, _ in COLUMNS}}


def table(reference: dict[str, Any], rows: list[dict[str, Any]]) -> str:
    head = ["setting", *(f"{label} [{unit}]" for label, _, _, unit in COLUMNS), "wall (x RK4 1 ms)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in [reference, *rows]:
        name = f"{row['integrator']} {row['timestep_s'] * 1e3:g} ms"
        if row["diverged_at_s"] is not None:
            cells = [f"diverged at {row['diverged_at_s']:.2f} s ({row['divergence_quantity']})"] + [""] * (
                len(COLUMNS) - 1
            )
        else:
            cells = []
            for label, _, scale, _ in COLUMNS:
                value, ref = row["values"][label], reference["values"][label]
                text = f"{value * scale:.4g}"
                if row is not reference:
                    text += f" ({100 * (value - ref) / abs(ref):+.2g} %)" if ref else ""
                cells.append(text)
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {row['wall_s'] / reference['wall_s']:.2f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, metavar="PATH")
    parser.add_argument("--engine", choices=("compiled", "python"), default="compiled")
    args = parser.parse_args()
    reference = run(*REFERENCE, args.engine)
    rows = [run(integrator, dt, args.engine) for integrator, dt in SETTINGS]
    print(table(reference, rows))
    if args.json:
        write_json(args.json, {"reference": reference, "settings": rows, "load_average": os.getloadavg()})


if __name__ == "__main__":
    main()
