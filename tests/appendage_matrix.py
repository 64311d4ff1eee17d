"""The appendage models' matrix: every spacecraft kind x appendage model x controller, each
flown on both engines, analysed (the closed-loop eigen-analysis) and, once per kind and
model, recorded (``tests/test_appendage_matrix.py``; ``docs/appendage_combinations.md`` is
``render(run_appendage_matrix())``, written by ``tools/combinations.py``).

The actuators and sensors are the kind's defaults: an appendage model changes what hangs on
the bus, never what acts on it or what is sensed (the matrix of ``tests/matrix.py`` crosses
those with the kinds' lattices). Each entry is a TOML fragment of the cell's scenario file,
one line per model, so a combination that cannot work is refused as a user's file would be,
with the refusal's own message. A flying cell passes the outcome check of ``tests/matrix.py``
on each engine (the compiled one may refuse by name and run in Python), and its analysis
either gives finite eigenvalues or the controller has no linear form (said so).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Final

import matrix as mx
import numpy as np

from wbc_mujoco.config.scenario import Scenario, parse_scenario
from wbc_mujoco.errors import WbcError

__all__ = ["MODELS", "Cell", "render", "run_appendage_matrix"]

_HINGED: Final = (
    'model = "hinged"\nside = "{side}"\npanels = 1\npanel_mass_kg = 0.2\npanel_length_m = 0.25\n'
    "panel_width_m = 0.25\nhinge_stiffness_nm_per_rad = 10.0\nhinge_damping_nms_per_rad = 0.05\n"
)  # clamped sqrt(k / (m L^2 / 3)) = 49 rad/s
_BEAM: Final = (
    'model = "beam"\nside = "{side}"\nyoungs_modulus_pa = 70.0e9\ndensity_kg_m3 = 2700.0\nlength_m = 0.5\n'
    "width_m = 0.005\nthickness_m = 0.005\nsegments = 2\ndamping_ratio = 0.01\naxial = false\n"
)  # a 5 mm square rod: Euler-Bernoulli 16.5 Hz in both planes, inside RK4 at 1 ms
_MODAL: Final = 'model = "modal"\nside = "{side}"\nresidual_mass_kg = 0.1\n' + "".join(
    f'[[{{table}}.modes]]\nfrequency_hz = {f}\ndamping_ratio = 0.01\neffective_mass_kg = 0.05\ndirection = "{d}"\n'
    for f, d in ((2.0, "y"), (3.0, "x"))
)  # a bending and an axial mode at the interface
_PHYSICAL: Final = (
    'side = "{side}"\npanel_mass_kg = 0.4\nlength_m = 0.25\nfirst_bending_hz = 5.0\nfirst_axial_hz = 20.0\n'
    "damping_ratio = 0.01\nsegments = 1\n"
)
# appendage model -> (left, right) fragments of one panel table each ({table}: the kind's)
MODELS: Final = {
    "hinged": (_HINGED, _HINGED),
    "beam": (_BEAM, _BEAM),
    "modal": (_MODAL, _MODAL),
    "lattice_by_modes": (_PHYSICAL, _PHYSICAL),
    "mixed": (_HINGED, _BEAM),  # a hinged array on one side, a beam on the other
}
# spacecraft kind -> (its header, its panel table, its reference)
SPACECRAFT: Final = {
    "spacecraft": ('[spacecraft]\nname = "appendage_matrix"\n', "spacecraft.appendages", mx.KINDS["spacecraft"]),
    "spacecraft6": (
        'kind = "spacecraft6"\n[spacecraft6]\nname = "appendage_matrix_6dof"\n',
        "spacecraft6.panels",
        mx.KINDS["spacecraft6"],
    ),
}


@dataclass
class Cell:
    """One (kind, appendage model, controller) and what became of it (as ``matrix.Row``;
    ``analysis``: "ok", "no linear form", or a failure)."""

    kind: str
    model: str
    controller: str
    refused: str = ""
    engines: dict[str, str] | None = None
    analysis: str = ""
    recording: str = ""

    @property
    def key(self) -> tuple[str, str, str]:
        return (self.kind, self.model, self.controller)


def scenario_text(kind: str, model: str, controller: str) -> str:
    """The cell's scenario file: the kind's header, two appendages of the model, its reference."""
    header, table, kind_text = SPACECRAFT[kind]
    reference = kind_text[kind_text.index("[reference.") :]
    panels = "".join(
        f"[[{table}]]\n" + fragment.format(side=side, table=table)
        for side, fragment in zip(("left", "right"), MODELS[model], strict=True)
    )
    return mx.merge_tables(mx.SIM + header + panels + reference + f"[controller]\n{mx.CONTROLLERS[controller]}\n")


def make_scenario(kind: str, model: str, controller: str) -> Scenario:
    """The cell's scenario (``WbcError``: the refusal, as a user's file would get it)."""
    scenario = parse_scenario(tomllib.loads(scenario_text(kind, model, controller)), f"apm_{kind}_{model}_{controller}")
    scenario.make_controller()
    return scenario


def analysis_outcome(scenario: Scenario) -> str:
    from wbc_mujoco.analysis.stability import analyse

    try:
        result = analyse(scenario, verdict=False)
    except WbcError as err:
        return f"refused: {mx.refusal(err)}"
    if result is None:
        return "no linear form"
    growth = result.max_growth_rate_per_s
    return "ok" if np.all(np.isfinite(result.eigenvalues)) and math.isfinite(growth) else "eigenvalues not finite"


@cache
def run_appendage_matrix(out: Path) -> tuple[Cell, ...]:
    """Every cell, flown, analysed and (once per kind and model) recorded; files to ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    cells = []
    for kind in SPACECRAFT:
        for model in MODELS:
            recorded = ""
            for controller in mx.CONTROLLERS:
                cell = Cell(kind, model, controller)
                cells.append(cell)
                try:
                    scenario = make_scenario(kind, model, controller)
                except WbcError as err:
                    cell.refused = mx.refusal(err)
                    continue
                cell.engines, traj = {}, None
                for engine in mx.ENGINES:
                    cell.engines[engine], flown = mx.fly(scenario, engine)
                    traj = flown if engine == "python" else traj
                cell.analysis = analysis_outcome(scenario)
                if traj is not None and not recorded:
                    cell.recording = mx.write_sinks(scenario, traj, out, ("recording",))["recording"]
                    recorded = controller
                else:
                    cell.recording = f"as {recorded}" if recorded else "not flown"
    return tuple(cells)


def render(cells: tuple[Cell, ...]) -> str:
    """docs/appendage_combinations.md: one line per flying cell, then every refusal."""
    flying = [c for c in cells if not c.refused]
    lines = [
        "# Appendage models x controllers",
        "",
        f"Every spacecraft kind x appendage model x controller, flown for {mx.HORIZON_S:g} s on small appendages by",
        "`tests/test_appendage_matrix.py` (the cells: `tests/appendage_matrix.py`, one line per",
        "model; this page is written by `tools/combinations.py` and a test fails when it is stale),",
        "on the kind's default actuators and sensors (`combinations.md` crosses those with the",
        "lattice). A cell passes as a cell of `combinations.md` does, on each engine; its",
        "analysis gives finite eigenvalues or the controller has no linear form; the recording is",
        'made once per kind and model (`"`: as that row). `lattice_by_modes`: the lattice fitted',
        "to a first bending and axial frequency; `mixed`: a hinged array on the left, a beam on",
        "the right.",
        "",
        f"## Flown ({len(flying)} of {len(cells)})",
        "",
        "| kind | appendages | controller | " + " | ".join(mx.ENGINES) + " | analysis | recording |",
        "|" + "---|" * (5 + len(mx.ENGINES)),
    ]
    for c in flying:
        assert c.engines is not None
        row = [mx.cell_text(c.engines[e]) for e in mx.ENGINES] + [mx.cell_text(c.analysis), mx.cell_text(c.recording)]
        lines.append(f"| {c.kind} | {c.model} | {c.controller} | " + " | ".join(row) + " |")
    lines += ["", f"## Not applicable ({len(cells) - len(flying)}), with the refusal's own message", ""]
    lines += ["| kind | appendages | controller | why not |", "|---|---|---|---|"]
    lines += [f"| {c.kind} | {c.model} | {c.controller} | {mx.escape(c.refused)} |" for c in cells if c.refused]
    return "\n".join(lines) + "\n"
