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
import math
import sys
import tomllib
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
BEAM = ROOT / "scenarios" / "beam_appendages_translate.toml"
SEGMENTS = (2, 4, 8, 16, 32, 64)
LATTICE_SEGMENTS = (2, 4, 8)
BETA1_L = 1.8751040687  # Euler-Bernoulli cantilever, first root of cos cosh = -1
BETA2_L = 4.6940911330  # its second


def _effective_fraction(beta_l: float) -> float:
    """A uniform cantilever mode's effective mass over the beam's: 4 sigma^2 / (beta L)^2,
    sigma = (sinh - sin) / (cosh + cos) of beta L (the mode normalised to unit mean square)."""
    sigma = (math.sinh(beta_l) - math.sin(beta_l)) / (math.cosh(beta_l) + math.cos(beta_l))
    return 4 * sigma**2 / beta_l**2


EB_EFFECTIVE = (_effective_fraction(BETA1_L), _effective_fraction(BETA2_L))  # 0.6131, 0.1883
# the beam is axially rigid; the fitted lattice's axial mode sits this far above its first
# bending, out of the manoeuvre's band and within the integrator's step (the real bar's,
# 636 Hz, is 619 x: beyond any lattice of 4 to 8 segments, lattice_fit says so)
LATTICE_AXIAL_OVER_BENDING = 20.0
PAGE = """# Continuous appendages: does the lumped model matter?

The paper ends Sec. 2.3 with the claim that WBC "works even better for completely distributed
(continuous) systems", and that the lumped parameters can be chosen to match a continuous
system's dominant modes. Here one beam of fixed physical properties (the two 2 m, 0.1 m x 5 mm
aluminium strips of `scenarios/beam_appendages_translate.toml`, 0.5 % damping in the first
bending mode) is cut into more and more rigid segments, and the paper's lattice is fitted to
the same beam (`lattice_fit`: its mass, length, first bending frequency and damping; its
axial mode put at 20 x the bending, since the beam is axially rigid and the real bar's 636 Hz
is beyond any lattice of a few segments), and each is flown by the same force WBC (Table 1's
gains), the same manoeuvre (x 0.6 m over 1 s, y 1 m over 2 s):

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

**The lattice fitted to the first mode** predicts the settling too (within 0.3 % of the
finest beam's at 2 to 8 segments), but not the vibration: its residual is 3 to 10 times
smaller and its slowest closed-loop decay 3 times faster. A lattice matched in frequency is
not matched in the mass its mode moves: its first bending mode loads 26 % (2 segments), 18 %
(4) and 5 % (8) more effective mass onto the bus than the beam's (Euler-Bernoulli's 0.613 of
the beam's mass, which the beam reaches from 16 segments), and WBC damps a mode through that
coupling: under WBC the 4-segment lattice's first bending decays at -0.46 1/s, the beam's
(8 segments) at -0.39 1/s. The beam's slowest closed-loop mode is not a vibration at all but
a real one, -0.14 1/s (the attitude's slow return), which the lattice's different mass layout
moves to -0.82 1/s. To predict the residual vibration, fit a lumped model to the modes'
effective masses as well as their frequencies (`model = "modal"` takes both: docs/appendages.md),
or lump the beam itself.

Made by `python tools/continuum.py` (MuJoCo's `implicitfast` integrator at 0.5 ms, the
controller at 1 ms: the segments' own modes stiffen as N^2, and the stiffness-proportional
damping makes them overdamped beyond RK4 at any affordable step from 16 segments on);
`tests/plants/appendages/test_continuum.py` checks the convergence at 4, 8 and 16 segments,
the beam's modes against Euler-Bernoulli's, and the fitted lattice's settling.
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


def beam_data() -> dict[str, float]:
    """The beam's mass (kg), length (m) and Euler-Bernoulli clamped first bending frequency (Hz)."""
    beam = tomllib.loads(BEAM.read_text(encoding="utf-8"))["spacecraft"]["appendages"][0]
    e, rho, length = beam["youngs_modulus_pa"], beam["density_kg_m3"], beam["length_m"]
    area, second_moment = beam["width_m"] * beam["thickness_m"], beam["width_m"] * beam["thickness_m"] ** 3 / 12
    first = BETA1_L**2 / (2 * math.pi) * math.sqrt(e * second_moment / (rho * area * length**4))
    return {"mass_kg": rho * area * length, "length_m": length, "first_bending_hz": first}


def lattice_scenario(segments: int) -> Any:
    """The paper's lattice of ``segments`` segments fitted (``lattice_fit``) to the beam's mass,
    length, first bending mode and damping, its axial mode at ``LATTICE_AXIAL_OVER_BENDING``
    times the bending (the beam is axially rigid), on the study's integrator."""
    from wbc_mujoco.config.scenario import parse_scenario

    doc = tomllib.loads(BEAM.read_text(encoding="utf-8"))
    data = beam_data()
    damping = doc["spacecraft"]["appendages"][0]["damping_ratio"]
    doc["spacecraft"]["appendages"] = [
        {
            "side": side,
            "panel_mass_kg": data["mass_kg"],
            "length_m": data["length_m"],
            "first_bending_hz": data["first_bending_hz"],
            "first_axial_hz": LATTICE_AXIAL_OVER_BENDING * data["first_bending_hz"],
            "damping_ratio": damping,
            "segments": segments,
        }
        for side in ("left", "right")
    ]
    doc["simulation"].pop("control_period_steps", None)
    doc["simulation"].update(timestep_s=0.0005, integrator="implicitfast", control_period_s=0.001)
    return parse_scenario(doc, f"lattice_fitted_{segments}_segments")


def clamped_bending(scenario: Any) -> list[tuple[float, float, float]]:
    """(frequency Hz, damping ratio, effective mass along y kg) of one appendage's first two
    in-plane bending modes, bus clamped (the two appendages' modes come in equal pairs)."""
    from wbc_mujoco.analysis.structure_modes import structure_modes

    modes = structure_modes(scenario.plant_kind.compile(scenario.plant, scenario.simulation), clamped=True).modes
    bending = [m for m in modes if (m.effective_mass or {}).get("y", 0.0) > 1e-9 * scenario.plant.bus.mass_kg]
    pairs = [bending[i : i + 2] for i in (0, 2)]  # each pair's two modes may mix the two sides: half their sum
    return [(a.frequency_hz, a.damping_ratio, 0.5 * (a.effective_mass["y"] + b.effective_mass["y"])) for a, b in pairs]  # type: ignore[index]


def measure(segments: int, model: str = "beam") -> dict[str, Any]:
    """WBC on the beam (or the fitted lattice) of ``segments`` segments: settling (s),
    residual vibration (m, the largest of the bus and the tips), the closed loop's largest
    growth rate (1/s) and the clamped first two bending modes."""
    from wbc_mujoco.analysis.stability import analyse
    from wbc_mujoco.sim.run import run_scenario

    scenario = beam_scenario(segments) if model == "beam" else lattice_scenario(segments)
    traj = run_scenario(scenario, allow_divergence=True)
    metrics = scenario.plant_kind.metrics(traj).as_dict()
    stability = analyse(scenario, verdict=False)
    return {
        "model": model,
        "segments": segments,
        "settling_time_s": metrics["settling_time_s"],
        "residual_m": max(metrics[p]["residual_m"] for p in ("bus", "tip_left", "tip_right")),
        "max_growth_rate_per_s": None if stability is None else stability.max_growth_rate_per_s,
        "bending": clamped_bending(scenario),
        "engine": traj.meta["engine"],
    }


def _tables(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| model | segments | settling (s) | residual vibration (mm) | largest growth rate (1/s) |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        growth = "-" if r["max_growth_rate_per_s"] is None else f"{r['max_growth_rate_per_s']:.6g}"
        name = "beam" if r["model"] == "beam" else "lattice fitted"
        settling = "-" if r["settling_time_s"] is None else f"{r['settling_time_s']:.4g}"
        lines.append(f"| {name} | {r['segments']} | {settling} | {1e3 * r['residual_m']:.3g} | {growth} |")
    data = beam_data()
    mass = data["mass_kg"]
    lines += [
        "",
        "Clamped at the bus, one appendage: its first two in-plane bending modes (frequency, damping",
        f"ratio, effective mass along y). Euler-Bernoulli: {data['first_bending_hz']:.4g} Hz and "
        f"{data['first_bending_hz'] * (BETA2_L / BETA1_L) ** 2:.4g} Hz, effective masses "
        f"{EB_EFFECTIVE[0]:.4f} and {EB_EFFECTIVE[1]:.4f} of {mass:g} kg = {EB_EFFECTIVE[0] * mass:.4g} and "
        f"{EB_EFFECTIVE[1] * mass:.4g} kg.",
        "",
        "| model | segments | 1st (Hz) | zeta 1 | m_eff 1 (kg) | 2nd (Hz) | zeta 2 | m_eff 2 (kg) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        (f1, z1, m1), (f2, z2, m2) = r["bending"]
        name = "beam" if r["model"] == "beam" else "lattice fitted"
        lines.append(f"| {name} | {r['segments']} | {f1:.4g} | {z1:.3g} | {m1:.4g} | {f2:.4g} | {z2:.3g} | {m2:.4g} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, nargs="+", default=list(SEGMENTS))
    parser.add_argument("--lattice", type=int, nargs="*", default=list(LATTICE_SEGMENTS))
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from wbc_mujoco.io import atomic_write

    beams = [measure(n) for n in args.segments]
    lattices = [measure(n, "lattice") for n in args.lattice]
    table = _tables(beams + lattices)
    page = PAGE.format(table=table)
    atomic_write(args.out / "continuum.md", lambda p: p.write_text(page, encoding="utf-8"))
    fig = Figure(figsize=(10, 3.2), layout="constrained")
    FigureCanvasAgg(fig)
    panels = (("settling_time_s", "settling (s)", 1.0), ("residual_m", "residual (mm)", 1e3))
    panels += (("max_growth_rate_per_s", "largest growth rate (1/s)", 1.0),)
    for ax, (key, label, scale) in zip(fig.subplots(1, 3), panels, strict=True):
        for rows, style, name in ((beams, "o-", "beam (rigid segments)"), (lattices, "s--", "lattice fitted")):
            kept = [r for r in rows if r[key] is not None]
            ax.plot([r["segments"] for r in kept], [scale * r[key] for r in kept], style, label=name)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("segments per appendage")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    fig.axes[0].legend(fontsize="small")
    fig.suptitle("force WBC on one beam cut into more and more segments, and on lattices fitted to its first mode")
    atomic_write(args.out / "continuum.png", lambda p: fig.savefig(p, dpi=100, format="png"))
    print(table, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
