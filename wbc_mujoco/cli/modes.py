"""``wbc-mujoco modes SCENARIO [--clamped] [--json PATH]``: the structure's own open-loop modes.

Free-floating by default (the rigid-body modes listed apart), or with the bus clamped
(``--clamped``): each mode's undamped frequency, damping ratio, the effective mass (inertia
about a rotation axis) it loads onto the clamped bus along each bus axis, its shape class and
the panels taking part (``analysis/structure_modes.py``). Where a panel was given by its
physical data, the fitted springs are printed first and written to the JSON (``fits``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wbc_mujoco.analysis.structure_modes import StructureModes, structure_modes
from wbc_mujoco.cli.commands import check_output_path
from wbc_mujoco.cli.status import EXIT_OK
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.io import write_json
from wbc_mujoco.plants.appendages.report import appendage_fits

__all__ = ["add_parser", "format_modes", "modes"]


def add_parser(sub: Any) -> argparse.ArgumentParser:
    parser = sub.add_parser("modes", help="the structure's open-loop modes, free-floating or with the bus clamped")
    parser.add_argument("scenario", type=Path, help="scenario file, e.g. scenarios/fig09_xy_translation.toml")
    parser.add_argument("--clamped", action="store_true", help="hold the bus fixed (default: free-floating)")
    parser.add_argument("--json", type=Path, metavar="PATH", help="write the modes here (atomically)")
    parser.set_defaults(func=modes)
    return parser


def _unit(axis: str, result: StructureModes) -> str:
    return f"I_{axis} [kg m2]" if axis in result.rotational else f"m_{axis} [kg]"


def format_modes(result: StructureModes) -> list[str]:
    """The text table of the modes."""
    state = "bus clamped" if result.clamped else "free-floating"
    rigid = f"{len(result.rigid_hz)} rigid-body" + (" (or mechanism)" if result.clamped else "")
    lines = [f"  {state}: {len(result.modes)} flexible modes, {rigid} modes listed apart"]
    head = f"  {'#':>3} {'f [Hz]':>10} {'zeta':>8}"
    if result.clamped:
        head += "".join(f" {_unit(a, result):>14}" for a in result.axes)
    else:
        head += f" {'bus share':>9}"
    lines.append(head + "  shape (panels)")
    for i, m in enumerate(result.modes, 1):
        row = f"  {i:>3} {m.frequency_hz:>10.5g} {m.damping_ratio:>8.3g}"
        if result.clamped and m.effective_mass is not None:
            row += "".join(f" {m.effective_mass[a]:>14.4g}" for a in result.axes)
        elif not result.clamped:
            row += f" {100 * m.bus_share:>8.3g}%"
        lines.append(f"{row}  {m.shape} ({', '.join(m.panels) or '-'})")
    if result.clamped and result.axes:
        sums = result.effective_sum()
        lines.append("  sum of effective masses: " + ", ".join(f"{a} {sums[a]:.6g}" for a in result.axes))
        lines.append(
            "  residual (rigid with the bus): " + ", ".join(f"{a} {result.residual_mass[a]:.6g}" for a in result.axes)
        )
    if result.axes:
        lines.append(
            "  whole structure, moved rigidly: " + ", ".join(f"{a} {result.rigid_mass[a]:.6g}" for a in result.axes)
        )
    return lines


def modes(args: argparse.Namespace) -> int:
    check_output_path("--json", args.json)
    scenario = load_scenario(args.scenario)
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    result = structure_modes(model, clamped=args.clamped)
    fits = appendage_fits(scenario.plant)
    print(f"{scenario.id}: open-loop modes of {kind.model_name(scenario.plant)} ({model.nv} DOF)")
    for fit in fits:
        print(f"  fitted {fit['panel']}: {fit['text']}")
    print("\n".join(format_modes(result)))
    if args.json:
        record = {"scenario": scenario.id, "model": kind.model_name(scenario.plant), **result.as_dict(), "fits": fits}
        write_json(args.json, record)
    return EXIT_OK
