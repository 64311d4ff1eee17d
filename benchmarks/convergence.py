"""Step-size convergence of scenarios' metrics and growth rates, one table per scenario.

    python benchmarks/convergence.py                      # one case per controller type, and every Fig. 3 case
    python benchmarks/convergence.py SCENARIO [...] [--steps 0.001 0.0005 0.00025] [--horizon S]

Each metric is shown at every step size with its change from the previous (halved) one; a
last line per scenario gives the largest change that is not at its noise floor and whether
the rule of docs/numerics.md (< 0.5 % per halving, ``wbc_mujoco.analysis.convergence``) holds.
Default cases: force WBC on the satellite (Fig. 9) and on a chain (Fig. 5, k0 = 50), the
ideal actuator (Fig. 1) and the PID sub-controller (every ``fig03_*`` file).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")


from wbc_mujoco.analysis.convergence import Convergence, step_convergence  # noqa: E402
from wbc_mujoco.config.scenario import load_scenario, scenario_files  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DEFAULT = [
    SCENARIOS / "fig09_xy_translation.toml",
    SCENARIOS / "fig05_force_wbc_k0_50.toml",
    SCENARIOS / "fig01_ideal_actuator.toml",
    *(p for p in scenario_files(SCENARIOS) if p.stem.startswith("fig03_")),
]


def table(result: Convergence) -> list[str]:
    steps = result.steps_s
    lines = [
        f"\n{result.scenario_id}: metric at each step (change from the previous column)",
        f"{'metric':<30}" + "".join(f"{f'{dt * 1e3:g} ms':>28}" for dt in steps),
    ]
    for change in result.changes:
        cells, prev = [], None
        for v in change.values:
            moved = "" if prev is None or v is None or v == 0 else f" ({100 * (prev - v) / v:+.3f} %)"
            cells.append("None" if v is None else f"{v:.6g}{moved}")
            prev = v
        mark = "" if change.holds else "   <- fails the rule"
        lines.append(f"{change.metric:<30}" + "".join(f"{c:>28}" for c in cells) + mark)
    worst = result.worst()
    if worst is not None:
        largest = max(r for r in worst.relative() if r is not None)
        lines.append(f"largest change: {worst.metric} {100 * largest:.3f} %; rule holds: {result.holds}")
    if any(result.diverged):
        lines.append(f"diverged at steps: {[dt for dt, d in zip(steps, result.diverged, strict=True) if d]}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", type=Path, help="scenario files (default: see the module docstring)")
    parser.add_argument("--steps", type=float, nargs="+", help="step sizes (default: each file's, halved twice)")
    parser.add_argument("--horizon", type=float, help="a shorter horizon (final errors are then left out)")
    args = parser.parse_args()
    summary = []
    for path in args.scenarios or DEFAULT:
        base = load_scenario(path)
        dt = base.simulation.timestep_s
        steps = args.steps or [dt, dt / 2, dt / 4]
        start = time.perf_counter()
        result = step_convergence(base, steps, args.horizon)
        print("\n".join(table(result)), flush=True)
        print(f"({time.perf_counter() - start:.1f} s wall)", flush=True)
        worst = result.worst()
        first = None if worst is None else worst.relative()[0]
        summary.append((base.id, worst.metric if worst else "-", first, result.holds))
    print(f"\n{'scenario':<34} {'largest change, first halving':<44} rule")
    for sid, metric, first, holds in summary:
        change = "-" if first is None else f"{metric} {100 * first:.3f} %"
        print(f"{sid:<34} {change:<44} {'holds' if holds else 'FAILS'}")


if __name__ == "__main__":
    main()
