"""``run --show-config`` and the JSON's ``resolved`` (sinks/resolved.py): every effective
parameter with its source, a group's values seen in every jet as ``inherited``, a jet's own
value as ``file``, the plant-derived gains as ``derived`` (the one the gain check lowered
with the value the rule gave), and the command line's overrides as such."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from user_spacecraft250 import write_sat250

from wbc_mujoco.cli import main

THRUSTERS = """horizon_s = 0.1
[controller]
k0x_n_per_m = 1000.0
k0y_n_per_m = 1000.0
kt_nm_per_rad = 20.0
[reference.x]
amplitude = 0.1
duration_s = 0.05
[actuators]
forces = "thrusters"
torque = "thrusters"
[actuators.thrusters]
max_thrust_n = 22.0
isp_s = 220.0
"""
S = 0.7071067811865476  # four jets at the vertices of a tetrahedron in (f_x, f_y, M_z): they positively span
JETS = [("a", (0.3, -0.2), (S, S)), ("b", (-0.3, 0.2), (-S, -S)), ("c", (-0.3, -0.2), (-S, S))]


def test_jets_inherit_the_group_and_a_jets_own_value_is_shown_as_the_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = THRUSTERS
    for name, p, d in [*JETS, ("d", (0.3, 0.2), (S, -S))]:
        text += f'[[actuators.thrusters.set]]\nname = "{name}"\nposition_m = [{p[0]}, {p[1]}]\n'
        text += f"direction = [{d[0]}, {d[1]}]\n"
    text += "max_thrust_n = 5.0\n"  # the last jet's own
    path = tmp_path / "jets.toml"
    path.write_text(text)
    out = tmp_path / "run.json"
    assert main(["run", str(path), "--json", str(out), "--no-progress", "--timestep", "0.0005"]) == 0
    table = json.loads(out.read_text())["resolved"]
    for i in range(3):
        assert table[f"actuators.thrusters.set[{i}].max_thrust_n"] == {"value": 22.0, "source": "inherited"}
        assert table[f"actuators.thrusters.set[{i}].isp_s"] == {"value": 220.0, "source": "inherited"}
        assert table[f"actuators.thrusters.set[{i}].response_time_s"] == {"value": 0.0, "source": "default"}
    assert table["actuators.thrusters.set[3].max_thrust_n"] == {"value": 5.0, "source": "file"}
    assert table["actuators.thrusters.max_thrust_n"]["source"] == "file"
    assert table["actuators.thrusters.min_on_time_s"]["source"] == "default"
    assert table["simulation.timestep_s"] == {"value": 0.0005, "source": "command line"}
    assert table["controller.kt_nm_per_rad"] == {"value": 20.0, "source": "file"}
    assert table["spacecraft.bus.inertia_kgm2"]["source"] == "derived"  # m0 h^2 / 12


def test_show_config_lists_the_derived_gains_and_the_lowered_one_and_flies_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_sat250(tmp_path / "sat250.toml")
    assert main(["run", str(path), "--show-config"]) == 0
    lines = capsys.readouterr().out.splitlines()
    by_name = {line.split("=")[0].strip(): line for line in lines if "=" in line}
    assert by_name["controller.k0x_n_per_m"].endswith("[derived]")
    assert "[derived] (lowered by the gain check from" in by_name["controller.kt_nm_per_rad"]
    assert by_name["spacecraft.bus.mass_kg"].endswith("[file]")
    assert by_name["simulation.timestep_s"].endswith("[default]")
    assert not any("settl" in line or "verdict" in line for line in lines)  # nothing was flown
