"""One recording of every kind, each opened in the real Rerun web viewer (tools/view_rrd.py).

    .venv/bin/python tools/view_kinds.py out/viewer [--full] [--only fig09_3d,...]

Writes ``DIR/KIND.rrd`` of one scenario of each recording kind (planar, thrusters, reaction
wheel, saturated motors, noisy sensors, six-DOF, six-DOF on thrusters and on wheels, and
the hinged, beam and modal appendages, the chain), on a short horizon (the manoeuvre and a quiet tail;
``--full``: the scenario's own horizon), opens each in headless Chromium, saves
``DIR/KIND.png`` and ``DIR/KIND.json`` (the viewer's report), prints one line a kind (file
size, seconds to load, views, problems) and exits 1 if any kind had a viewer warning or
error, a view with a report, or did not load in time. ``make browser-check`` runs it.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tools")]  # this checkout's package, not an installed one
import view_rrd  # noqa: E402

from wbc_mujoco.config.scenario import Scenario, load_scenario, parse_scenario  # noqa: E402
from wbc_mujoco.config.schema import read_toml  # noqa: E402
from wbc_mujoco.sim.compiled import unavailable  # noqa: E402
from wbc_mujoco.sim.run import run_scenario  # noqa: E402
from wbc_mujoco.sim.trajectory import Trajectory  # noqa: E402
from wbc_mujoco.sinks.recording import write_recording  # noqa: E402

SATURATION = {"max_force_n": 10.0, "max_torque_nm": 1.0}  # docs/actuators_sensors.md's saturation case


@dataclass(frozen=True)
class Kind:
    """A recording kind: the scenario that shows it and a horizon that holds its manoeuvre."""

    name: str
    scenario: str
    horizon_s: float
    saturated: bool = False

    def load(self, full: bool = False) -> Scenario:
        path = ROOT / "scenarios" / f"{self.scenario}.toml"
        if self.saturated:
            doc = read_toml(path, "scenario")
            doc["actuators"] = {"saturation": dict(SATURATION)}
            scenario = parse_scenario(doc, f"{self.scenario}_saturated", path)
        else:
            scenario = load_scenario(path)
        return scenario if full else dataclasses.replace(scenario, horizon_s=self.horizon_s)


KINDS: tuple[Kind, ...] = (
    Kind("planar", "fig09_xy_translation", 6.0),
    Kind("thrusters", "fig09_thrusters", 10.0),
    Kind("wheel", "fig11_reaction_wheel", 36.0),
    Kind("saturation", "fig09_xy_translation", 10.0, saturated=True),
    Kind("noisy_sensors", "fig09_realistic_sensors", 6.0),
    Kind("six_dof", "fig09_3d", 6.0),
    Kind("six_dof_thrusters", "slew_3axis_3d_thrusters", 12.0),
    Kind("six_dof_wheels", "slew_3axis_3d_wheels", 16.0),
    Kind("hinged_panels", "hinged_panels_slew", 8.0),
    Kind("beam_appendages", "beam_appendages_translate", 6.0),
    Kind("modal_array", "modal_array_slew", 8.0),
    Kind("six_dof_hinged", "hinged_panels_slew_3d", 8.0),
    Kind("chain", "fig05_force_wbc_k0_100", 20.0),
)


def record(kind: Kind, directory: Path, full: bool = False) -> tuple[Path, Trajectory, float]:
    """Run the kind's scenario and write its recording; (path, the run, seconds to write it)."""
    scenario = kind.load(full)
    traj = run_scenario(scenario, engine="python" if unavailable() else "compiled")
    start = time.monotonic()
    path = write_recording(traj, scenario.plant, directory / f"{kind.name}.rrd", scenario=scenario)
    return path, traj, time.monotonic() - start


def faults(report: view_rrd.ViewerReport) -> list[str]:
    """What the viewer said was wrong: console problems and views with a report or hidden."""
    out = list(report.problems)
    out += [f"view {v['name']!r}: {r}" for v in report.views for r in v["reports"]]
    out += [f"view {v['name']!r} is not visible" for v in report.views if not v["visible"]]
    return out


def check(kind: Kind, directory: Path, full: bool = False) -> dict[str, Any]:
    """Record the kind, look at it in the viewer; its row of the summary."""
    rrd, _, write_s = record(kind, directory, full)
    row: dict[str, Any] = {"kind": kind.name, "scenario": kind.scenario, "mb": round(rrd.stat().st_size / 1e6, 2)}
    row["write_s"] = round(write_s, 1)
    try:
        report = view_rrd.look(rrd, directory / f"{kind.name}.png")
    except TimeoutError as err:
        return {**row, "faults": [str(err)]}
    (directory / f"{kind.name}.json").write_text(json.dumps(dataclasses.asdict(report), indent=2) + "\n")
    return {**row, "load_s": report.seconds_to_load, "views": len(report.views), "faults": faults(report)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("directory", type=Path)
    parser.add_argument("--full", action="store_true", help="the scenarios' own horizons, not the short ones")
    parser.add_argument("--only", default="", help="comma-separated kinds (default: all)")
    args = parser.parse_args(argv)
    missing = view_rrd.browser_missing()
    if missing:
        print(f"view_kinds: {missing}", file=sys.stderr)
        return 2
    names = [n for n in args.only.split(",") if n]
    unknown = sorted(set(names) - {k.name for k in KINDS})
    if unknown:
        print(f"view_kinds: unknown kind(s) {', '.join(unknown)}; known: {', '.join(k.name for k in KINDS)}")
        return 2
    args.directory.mkdir(parents=True, exist_ok=True)
    bad = 0
    for kind in KINDS:
        if names and kind.name not in names:
            continue
        row = check(kind, args.directory, args.full)
        bad += bool(row["faults"])
        print(json.dumps(row), flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
