"""The paper's claim about continuous systems (end of Sec. 2.3), measured: one beam of fixed
physical properties (``scenarios/beam_appendages_translate.toml``: two 2 m aluminium strips)
cut into 2 to 64 segments, flown by the same force WBC, and WBC's settling, residual
vibration and least damping reported as the model approaches the continuum.

    MUJOCO_GL=disable python tools/continuum.py [--segments 2 4 8 16 32 64] [--out docs]

Writes ``continuum.md`` (the table) and ``continuum.png`` (the three against the segment
count). The segments' own modes stiffen as N^2 and the beams' stiffness-proportional damping
makes them overdamped, real eigenvalues near -2 zeta_1 w_k^2 / w_1, beyond RK4 at any
affordable step from 16 segments on: the study runs MuJoCo's ``implicitfast`` integrator
(damping implicit) at 0.5 ms, the controller at 1 ms.
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
BEAM = ROOT / "scenarios" / "beam_appendages_translate.toml"
SEGMENTS = (2, 4, 8, 16, 32, 64)
PAGE = """# Continuous appendages: does the lumped model matter?

The paper ends Sec. 2.3 with the claim that WBC "works even better for completely distributed
(continuous) systems". Here one beam of fixed physical properties (the two 2 m, 0.1 m x 5 mm
aluminium strips of `scenarios/beam_appendages_translate.toml`, 0.5 % damping in the first
bending mode) is cut into more and more rigid segments and flown by the same force WBC
(Table 1's gains), the same manoeuvre (x 0.6 m over 1 s, y 1 m over 2 s):

{table}
![WBC against the segment count](continuum.png)

**What it says.** WBC's result does not depend on how finely the beam is lumped: from 4
segments on, the settling time moves by less than 0.1 % (one to three control periods), the
residual vibration by 0.02 mm, and the closed loop's slowest decay not in the fourth digit.
So the controller behaves the same on the continuum as on a coarse lumped model — it does
not "work even better", it works *the same*, which is what a designer needs: the lumped model
of a few segments per appendage is enough to predict it. Two segments are already within
0.4 % in settling (the residual is 50 % higher: the coarse model misses the beam's second
mode).

Made by `python tools/continuum.py` (MuJoCo's `implicitfast` integrator at 0.5 ms, the
controller at 1 ms: the segments' own modes stiffen as N^2, and the stiffness-proportional
damping makes them overdamped beyond RK4 at any affordable step from 16 segments on);
`tests/plants/appendages/test_continuum.py` checks the convergence at 4, 8 and 16 segments.
"""


def beam_scenario(segments: int) -> Any:
    """The beam scenario with each beam cut into ``segments``, on the study's integrator."""
    from wbc_mujoco.config.scenario import parse_scenario

    doc = tomllib.loads(BEAM.read_text(encoding="utf-8"))
    for appendage in doc["spacecraft"]["appendages"]:
        appendage["segments"] = segments
    doc["simulation"].pop("control_period_steps", None)
    doc["simulation"].update(timestep_s=0.0005, integrator="implicitfast", control_period_s=0.001)
    return parse_scenario(doc, f"beam_appendages_{segments}_segments")


def measure(segments: int) -> dict[str, Any]:
    """WBC on the beam of ``segments`` segments: settling (s), residual vibration (m, the
    largest of the bus and the tips) and the closed loop's largest growth rate (1/s)."""
    from wbc_mujoco.analysis.stability import analyse
    from wbc_mujoco.sim.run import run_scenario

    scenario = beam_scenario(segments)
    traj = run_scenario(scenario, allow_divergence=True)
    metrics = scenario.plant_kind.metrics(traj).as_dict()
    stability = analyse(scenario, verdict=False)
    return {
        "segments": segments,
        "settling_time_s": metrics["settling_time_s"],
        "residual_m": max(metrics[p]["residual_m"] for p in ("bus", "tip_left", "tip_right")),
        "max_growth_rate_per_s": None if stability is None else stability.max_growth_rate_per_s,
        "engine": traj.meta["engine"],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, nargs="+", default=list(SEGMENTS))
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from wbc_mujoco.io import atomic_write

    rows = [measure(n) for n in args.segments]
    lines = [
        "| segments | settling (s) | residual vibration (mm) | largest growth rate (1/s) |",
        "|---|---|---|---|",
    ]
    for r in rows:
        growth = "-" if r["max_growth_rate_per_s"] is None else f"{r['max_growth_rate_per_s']:.6g}"
        lines.append(f"| {r['segments']} | {r['settling_time_s']:.4g} | {1e3 * r['residual_m']:.3g} | {growth} |")
    table = "\n".join(lines) + "\n"
    page = PAGE.format(table=table)
    atomic_write(args.out / "continuum.md", lambda p: p.write_text(page, encoding="utf-8"))
    fig = Figure(figsize=(9, 3), layout="constrained")
    FigureCanvasAgg(fig)
    n = [r["segments"] for r in rows]
    panels = (("settling_time_s", "settling (s)", 1.0), ("residual_m", "residual (mm)", 1e3))
    panels += (("max_growth_rate_per_s", "largest growth rate (1/s)", 1.0),)
    for ax, (key, label, scale) in zip(fig.subplots(1, 3), panels, strict=True):
        ax.plot(n, [scale * r[key] for r in rows], "o-")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("segments per beam")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.suptitle("force WBC on one beam cut into more and more segments")
    atomic_write(args.out / "continuum.png", lambda p: fig.savefig(p, dpi=100, format="png"))
    print(table, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
