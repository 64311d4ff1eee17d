"""Step-size convergence of a scenario's metrics (default: Fig. 9), printed as a table.

    python benchmarks/convergence.py [SCENARIO] [--steps 0.001 0.0005 0.00025]

Each metric is shown at every step size with its change from the previous (halved) one.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

from wbc_mujoco.metrics import spacecraft_metrics  # noqa: E402
from wbc_mujoco.scenario import load_scenario  # noqa: E402
from wbc_mujoco.simulate import simulate_spacecraft  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
KEYS = [
    ("bus", "settling_time_s"),
    ("tip_left", "settling_time_s"),
    ("tip_right", "settling_time_s"),
    ("bus", "overshoot_pct"),
    ("tip_left", "overshoot_pct"),
    ("tip_right", "overshoot_pct"),
    ("bus", "final_error_m"),
    ("tip_left", "final_error_m"),
    ("tip_right", "final_error_m"),
    ("attitude", "final_error_rad"),
    ("force_peak_n", None),
    ("torque_peak_nm", None),
    ("force_impulse_ns", None),
    ("energy_final_j", None),
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=ROOT / "scenarios" / "fig09_xy_translation.toml")
    parser.add_argument("--steps", type=float, nargs="+", default=[1e-3, 5e-4, 2.5e-4])
    args = parser.parse_args()
    base = load_scenario(args.scenario)
    rows = {}
    for dt in args.steps:
        sc = dataclasses.replace(base, simulation=dataclasses.replace(base.simulation, timestep_s=dt))
        start = time.perf_counter()
        traj = simulate_spacecraft(sc.spacecraft, sc.make_controller(), sc.reference, sc.horizon_s, sc.simulation)
        rows[dt] = spacecraft_metrics(traj)
        print(f"dt = {dt * 1e3:g} ms: {time.perf_counter() - start:.1f} s wall", flush=True)
    print(f"\n{base.id}: metric at each step (change from the previous column)")
    print(f"{'metric':<28}" + "".join(f"{f'{dt * 1e3:g} ms':>26}" for dt in args.steps))
    for point, key in KEYS:
        values = [rows[dt][point] if key is None else rows[dt][point][key] for dt in args.steps]
        cells, prev = [], None
        for v in values:
            change = "" if prev is None or v is None or prev == 0 else f" ({100 * (prev - v) / v:+.3f} %)"
            cells.append("None" if v is None else f"{v:.6g}{change}")
            prev = v
        print(f"{point + ('.' + key if key else ''):<28}" + "".join(f"{c:>26}" for c in cells))


if __name__ == "__main__":
    main()
