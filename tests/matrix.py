"""The combination matrix: every plant kind x actuator set x sensor model x controller x
engine x sink, flown for a short horizon on a small model (``tests/test_matrix.py``; the
table in ``docs/combinations.md`` is ``render(run_matrix())``, written by
``tools/combinations.py``).

Each dimension is a dict of one line per entry: a new kind, actuator set, sensor model or
controller is added to the matrix by one line here. Entries are TOML fragments that the
scenario file of the cell is made of, so that a combination that cannot work is refused
exactly as a user's file would be: by the kind's own parsing and checks (an unknown table,
a controller the kind does not accept, a hook it does not offer: ``NotSupported``), and the
refusal's own message is the cell's reason. The compiled engine's refusals are its own
(``engine_note``): the run then goes on in Python, and the cell says so.

A cell that flies passes when its run did not diverge (the health monitor: divergence,
MuJoCo's warnings and, where the actuators' work is exact, the energy balance), every
recorded array is finite, and the bus moved the way the reference asks (the first axis's
displacement at the end has the reference's sign). The sinks (JSON, the Rerun recording,
the figure) write their file for the Python run of each flying row; each file is read back.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.scenario import Scenario, parse_scenario
from wbc_mujoco.errors import ParameterError, WbcError, show_value
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["ACTUATORS", "CONTROLLERS", "ENGINES", "KINDS", "SENSORS", "SINKS", "Row", "render", "run_matrix"]

HORIZON_S: Final = 0.2
SIM: Final = """
horizon_s = 0.2
[simulation]
timestep_s = 0.001
integrator = "RK4"
control_period_s = 0.01
divergence_limit = 100.0
"""
_RAMP: Final = '[reference.{axis}]\ntype = "ramp"\namplitude = {a}\nstart_s = 0.0\nduration_s = 0.1\n'
_PANEL: Final = 'side = "{side}"\nsegments = 1\nmass_kg = 0.2\ngap_m = 0.25\ndamping_ns_per_m = 2.0\n'
_PANEL6: Final = _PANEL + "thickness_m = 0.25\n"

# kind -> the small model of its scenario file and a reference that moves +x (and turns)
KINDS: Final = {
    "chain": 'kind = "chain"\n[chain]\nname = "matrix_chain"\nmasses_kg = [1.0]\nstiffnesses_n_per_m = [10.0]\n'
    + _RAMP.format(axis="x", a=0.05),
    "spacecraft": '[spacecraft]\nname = "matrix_planar"\n'
    + "".join(f"[[spacecraft.appendages]]\n{_PANEL.format(side=s)}" for s in ("left", "right"))
    + _RAMP.format(axis="x", a=0.05)
    + _RAMP.format(axis="theta", a=0.02),
    "spacecraft6": 'kind = "spacecraft6"\n[spacecraft6]\nname = "matrix_6dof"\n'
    + "".join(f"[[spacecraft6.panels]]\n{_PANEL6.format(side=s)}" for s in ("left", "right"))
    + _RAMP.format(axis="x", a=0.05)
    + "[reference.attitude]\naxis = [0.0, 0.0, 1.0]\nangle_rad = 0.02\nstart_s = 0.0\nduration_s = 0.1\n",
}
# actuator set -> what the scenario file adds (the spacecraft kinds' [actuators] tables; the chain's kinematic actuator)
ACTUATORS: Final = {
    "motors": "",
    "saturated": "[actuators.saturation]\nmax_force_n = 5.0\nmax_torque_nm = 1.0\n",
    "thrusters": '[actuators]\nforces = "thrusters"\ntorque = "thrusters"\n[actuators.thrusters]\nmax_thrust_n = 10\n',
    "wheel": '[actuators]\nforces = "motors"\ntorque = "wheel"\n[actuators.wheel]\ninertia_kgm2 = 1.364e-3\n',
    "kinematic": '[chain]\nactuator = "ideal"\n',
}
# sensor model -> what the scenario file adds
SENSORS: Final = {
    "perfect": "",
    "noisy": "[sensors.bus_pos]\nwhite_std = 1.0e-4\nbias = 5.0e-5\n[sensors.applied]\nwhite_std = 0.01\n",
    "attitude": "[sensors.bus_theta]\nwhite_std = 2.4e-5\ndelay_s = 0.01\n",  # a planar bus's angle
    "star_tracker": "[sensors.bus_quat]\nwhite_std = 2.4e-5\ndelay_s = 0.01\n",  # a six-DOF bus's quaternion
    # not a sensor model, what acts from outside: a step force on a tip that nothing measures
    "disturbed": '[[disturbances]]\ntype = "step"\nat = "tip_right"\nforce_n = [0.2, 0.0, 0.0]\nstart_s = 0.05\n',
}
# controller -> its [controller] table (each kind's design rules fill in the rest)
CONTROLLERS: Final = {
    "force_wbc": 'type = "force_wbc"',
    "pid_wbc": 'type = "pid_wbc"',
    "ideal_wbc": 'type = "ideal_wbc"',
    "rigid_pd": 'type = "rigid_pd"\nnatural_frequency_rad_s = 2.0',
    "lqr_oracle": 'type = "lqr_oracle"',
}
ENGINES: Final = ("python", "compiled")
SINKS: Final = ("json", "recording", "figure")


@dataclass
class Row:
    """One (kind, actuators, sensors, controller) and what became of it.

    Attributes:
        refused: the refusal's message (the scenario cannot be made), or "".
        engines: engine -> "ok", "python (REASON)" (the compiled engine refused), or a failure.
        sinks: sink -> "ok", a refusal's message, or a failure.
    """

    kind: str
    actuators: str
    sensors: str
    controller: str
    refused: str = ""
    engines: dict[str, str] | None = None
    sinks: dict[str, str] | None = None

    @property
    def key(self) -> tuple[str, str, str, str]:
        return (self.kind, self.actuators, self.sensors, self.controller)


def scenario_text(kind: str, actuators: str, sensors: str, controller: str) -> str:
    """The scenario file of one cell."""
    text = SIM + KINDS[kind] + ACTUATORS[actuators] + SENSORS[sensors] + f"[controller]\n{CONTROLLERS[controller]}\n"
    return merge_tables(text)


def merge_tables(text: str) -> str:
    """Fragments may open a table twice (``[chain]`` of the kind and of the kinematic
    actuator): join a repeated table's lines under its first header."""
    blocks: dict[str, list[str]] = {}
    order: list[str] = []
    head = ""
    for line in text.splitlines():
        if line.startswith("[") and not line.startswith("[["):
            head = line
        elif line.startswith("[["):
            head = f"{line}#{len(order)}"
        if head not in blocks:
            blocks[head] = []
            order.append(head)
        if line != head.split("#")[0] or not blocks[head]:
            blocks[head].append(line)
    body = [line for h in order for line in blocks[h]]
    top = [line for line in body if line.startswith("kind = ")]  # a top-level key, before any table
    return "\n".join(top + [line for line in body if line not in top]) + "\n"


def make_scenario(kind: str, actuators: str, sensors: str, controller: str) -> Scenario:
    """The cell's scenario (``WbcError``: the refusal, as a user's file would get it)."""
    doc = tomllib.loads(scenario_text(kind, actuators, sensors, controller))
    scenario = parse_scenario(doc, f"matrix_{kind}_{actuators}_{sensors}_{controller}")
    scenario.make_controller()  # a design that cannot be made is refused here (NotSupported)
    return scenario


def outcome(scenario: Scenario, traj: Trajectory) -> str:
    """ "ok", or what failed (see the module docstring)."""
    if traj.diverged:
        return f"diverged at {traj.diverged_at_s:.3g} s: {traj.divergence_reason}"
    arrays = {"position": traj.position, "command": traj.command, **traj.truth}
    bad = [name for name, a in arrays.items() if not np.all(np.isfinite(np.asarray(a, dtype=float)))]
    if bad:
        return f"not finite: {', '.join(bad)}"
    moved = float(traj.position[-1, 0] - traj.position[0, 0])
    wanted = float(scenario.reference.final[0])
    if not moved * wanted > 0:
        return f"the bus moved {moved:+.3g} m along {scenario.plant_kind.axes[0]}; the reference asks {wanted:+.3g} m"
    return "ok"


def fly(scenario: Scenario, engine: str) -> tuple[str, Trajectory | None]:
    """(the cell's verdict for this engine, the trajectory)."""
    try:
        traj = run_scenario(scenario, allow_divergence=True, engine=engine)
    except WbcError as err:
        return f"refused: {err}", None
    verdict = outcome(scenario, traj)
    if engine != "python" and traj.meta.get("engine") != engine and verdict == "ok":
        return f"python ({traj.meta.get('engine_note', 'no reason given')})", traj
    return verdict, traj


def write_sinks(scenario: Scenario, traj: Trajectory, out: Path, sinks: tuple[str, ...] = SINKS) -> dict[str, str]:
    """Each sink's file for this run, read back (see ``_read_back``)."""
    from wbc_mujoco.io import write_json
    from wbc_mujoco.sinks.figures import write_run_figure
    from wbc_mujoco.sinks.summary import summarize

    stem = out / scenario.id
    done: dict[str, str] = {}
    for sink in sinks:
        try:
            if sink == "json":
                path = write_json(stem.with_suffix(".json"), summarize(scenario, traj, None, 0.0))
            elif sink == "recording":
                write = scenario.plant_kind.recorder()
                path = write(traj, scenario.plant, stem.with_suffix(".rrd"), scenario=scenario)
            else:
                path = write_run_figure(scenario, traj, stem.with_suffix(".png"))
            done[sink] = _read_back(sink, Path(path), scenario, traj)
        except WbcError as err:
            done[sink] = f"refused: {err}"
    return done


def _read_back(sink: str, path: Path, scenario: Scenario, traj: Trajectory) -> str:
    """The JSON's metrics are the run's (through the kind's round trip); a recording holds
    rerun's file header and the recording's name; a PNG its signature and a size."""
    data = path.read_bytes()
    if sink == "json":
        import json

        metrics = json.loads(data)["metrics"]
        again = scenario.plant_kind.metrics_from_dict(metrics).as_dict()
        return "ok" if again == metrics else "the JSON's metrics do not round-trip"
    if sink == "recording":
        import rerun.chunk as rc

        entities = {chunk.entity_path for chunk in rc.RrdReader(path).store().stream().to_chunks()}
        return "ok" if data[:4] == b"RRF2" and any(e.startswith("/plots/") for e in entities) else "not a recording"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    return "ok" if data[:8] == b"\x89PNG\r\n\x1a\n" and width > 100 and height > 100 else "not a PNG"


@cache
def run_matrix(out: Path) -> tuple[Row, ...]:
    """Every cell, flown (see the module docstring); files go to ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for kind in KINDS:
        for actuators in ACTUATORS:
            # the drawings depend on the kind and its hardware, not on the sensor model or the
            # controller (sinks/ reads neither): made once per kind and actuator set
            drawn = ""
            for sensors in SENSORS:
                for controller in CONTROLLERS:
                    row = _row(Row(kind, actuators, sensors, controller), out, drawn)
                    drawn = drawn or ("" if row.refused else f"{sensors} {controller}")
                    rows.append(row)
    return tuple(rows)


def _row(row: Row, out: Path, drawn: str) -> Row:
    """Fly one row; its recording and figure unless the ``drawn`` row of its group made them
    (what they draw comes from the kind and its hardware, not from the controller)."""
    try:
        scenario = make_scenario(*row.key)
    except WbcError as err:
        row.refused = refusal(err)
        return row
    row.engines, traj = {}, None
    for engine in ENGINES:
        row.engines[engine], flown = fly(scenario, engine)
        traj = flown if engine == "python" else traj
    if traj is None:
        row.sinks = dict.fromkeys(SINKS, "not flown")
        return row
    row.sinks = write_sinks(scenario, traj, out, SINKS if not drawn else ("json",))
    for sink in SINKS:
        row.sinks.setdefault(sink, f"as {drawn}")
    return row


def refusal(err: WbcError) -> str:
    """The refusal's own message on one line: each problem's field, its value where short,
    and what is allowed."""
    if not isinstance(err, ParameterError):
        return " ".join(str(err).split())
    out = []
    for e in err.singles():
        value = show_value(e.value)
        out.append(f"{e.field} = {value}: {e.allowed}" if len(value) <= 40 else f"{e.field}: {e.allowed}")
    return "; ".join(out)


def passed(text: str) -> bool:
    """A cell that flew and passed (on the engine asked, or in Python after its refusal)."""
    return text == "ok" or text.startswith("python (")


def render(rows: tuple[Row, ...]) -> str:
    """docs/combinations.md: one line per flying row, then every refusal with its reason."""
    flying = [r for r in rows if not r.refused]
    lines = [
        "# Combinations",
        "",
        "Every plant kind x actuator set x sensor model x controller x engine x sink, flown for",
        f"{HORIZON_S:g} s on a small model by `tests/test_matrix.py` (the cells are defined in",
        "`tests/matrix.py`, one line per kind, actuator set, sensor model and controller; this",
        "page is written by `tools/combinations.py` and a test fails when it is stale).",
        "",
        "A flying cell passes when its run did not diverge (the health monitor, with the energy",
        "balance where the actuators' work is exact), every recorded array is finite and the bus",
        "moved the way the reference asks; each sink's file is written and read back.",
        "`python (...)`: the compiled engine refused the run (its reason) and it ran, and passed,",
        "in Python. The recording and the figure draw what the kind and its hardware give, the",
        "same for every sensor model and controller: they are made for the first flying row of",
        'each kind and actuator set (`"`: as that row).',
        "",
        f"## Flown ({len(flying)} of {len(rows)})",
        "",
        "| kind | actuators | sensors | controller | " + " | ".join(ENGINES) + " | " + " | ".join(SINKS) + " |",
        "|" + "---|" * (4 + len(ENGINES) + len(SINKS)),
    ]
    for r in flying:
        assert r.engines is not None and r.sinks is not None
        cells = [cell_text(r.engines[e]) for e in ENGINES] + [cell_text(r.sinks[s]) for s in SINKS]
        lines.append(f"| {r.kind} | {r.actuators} | {r.sensors} | {r.controller} | " + " | ".join(cells) + " |")
    lines += ["", f"## Not applicable ({len(rows) - len(flying)}), with the refusal's own message", ""]
    lines += ["| kind | actuators | sensors | controller | why not |", "|---|---|---|---|---|"]
    for r in rows:
        if r.refused:
            lines.append(f"| {r.kind} | {r.actuators} | {r.sensors} | {r.controller} | {escape(r.refused)} |")
    return "\n".join(lines) + "\n"


def cell_text(text: str) -> str:
    return "ok" if text == "ok" else ('"' if text.startswith("as ") else escape(text))


def escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def document(rows: tuple[Row, ...]) -> dict[str, Any]:
    """The rows as plain data (for a failure message)."""
    return {"/".join(r.key): r.refused or {**(r.engines or {}), **(r.sinks or {})} for r in rows}
