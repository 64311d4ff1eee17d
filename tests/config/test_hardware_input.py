"""Malformed [actuators], [sensors] and the new [simulation] fields, table-driven like
test_bad_input.py: each exits 2 naming its field path, the value and what is allowed, and
every problem of a file is reported at once."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbc_mujoco import cli
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.errors import ParameterError

SC = "horizon_s = 10\n"
CHAIN = 'kind = "chain"\nhorizon_s = 10\n'
THR = SC + '[actuators]\nforces = "thrusters"\ntorque = "thrusters"\n'

CASES: list[tuple[str, str, str]] = [
    ("actuators not a table", SC + "actuators = 3\n", "actuators = 3: must be a table"),
    (
        "unknown actuator key",
        SC + "[actuators]\nforce = 'motors'\n",
        "actuators.force = 'motors': unknown field; did you mean 'forces'",
    ),
    (
        "unknown force source",
        SC + "[actuators]\nforces = 'ion'\n",
        "actuators.forces = 'ion': must be one of motors, thrusters",
    ),
    ("torque from thrusters on motors", SC + "[actuators]\ntorque = 'thrusters'\n", "actuators.torque = 'thrusters'"),
    ("thrusters but motor torque", SC + "[actuators]\nforces = 'thrusters'\n", "actuators.torque = 'motors'"),
    (
        "thruster table unused",
        SC + "[actuators.thrusters]\nmax_thrust_n = 5.0\n",
        "actuators.thrusters = '(table)': is used only with forces = \"thrusters\" in [actuators]",
    ),
    ("wheel table unused", SC + "[actuators.wheel]\nmass_kg = 1.0\n", "actuators.wheel = '(table)'"),
    ("thrust zero", THR + "[actuators.thrusters]\nmax_thrust_n = 0.0\n", "actuators.thrusters.max_thrust_n = 0.0"),
    ("isp negative", THR + "[actuators.thrusters]\nisp_s = -65.0\n", "actuators.thrusters.isp_s = -65.0"),
    ("unknown modulation", THR + "[actuators.thrusters]\nmodulation = 'fm'\n", "actuators.thrusters.modulation = 'fm'"),
    (
        "unknown knowledge",
        THR + "[actuators.thrusters]\nknowledge = 'guessed'\n",
        "actuators.thrusters.knowledge = 'guessed'",
    ),
    (
        "thrust error below -100 %",
        THR + "[actuators.thrusters]\nthrust_error_bias = -1.5\n",
        "actuators.thrusters.thrust_error_bias = -1.5",
    ),
    (
        "thrust error std negative",
        THR + "[actuators.thrusters]\nthrust_error_std = -0.1\n",
        "actuators.thrusters.thrust_error_std = -0.1",
    ),
    (
        "schmitt thresholds crossed",
        THR + "[actuators.thrusters]\nmodulation = 'schmitt'\nschmitt_on_fraction = 0.2\nschmitt_off_fraction = 0.3\n",
        "actuators.thrusters.schmitt_off_fraction = 0.3",
    ),
    (
        "thruster set entry not a unit vector",
        THR + "[[actuators.thrusters.set]]\nname = 'a'\nposition_m = [0.1, 0.0]\ndirection = [1.0, 1.0]\n",
        "actuators.thrusters.set[0].direction = [1.0, 1.0]: must be a unit vector",
    ),
    (
        "thruster set of rank 1",
        THR + "[[actuators.thrusters.set]]\nname = 'a'\nposition_m = [0.1, 0.0]\ndirection = [1.0, 0.0]\n",
        "must span f_x, f_y and M_z",
    ),
    ("saturation zero", SC + "[actuators.saturation]\nmax_force_n = 0.0\n", "actuators.saturation.max_force_n = 0.0"),
    ("saturation mode", SC + "[actuators.saturation]\nforce_mode = 'box'\n", "actuators.saturation.force_mode = 'box'"),
    (
        "wheel heavier than the bus",
        SC + "[actuators]\ntorque = 'wheel'\n[actuators.wheel]\nmass_kg = 60.0\n",
        "actuators.wheel.mass_kg = 60.0",
    ),
    (
        "wheel torque negative",
        SC + "[actuators]\ntorque = 'wheel'\n[actuators.wheel]\nmax_torque_nm = -0.1\n",
        "actuators.wheel.max_torque_nm = -0.1",
    ),
    ("sensors not a table", SC + "sensors = 'noisy'\n", "sensors = 'noisy': must be a table"),
    ("unknown sensor", SC + "[sensors.gyro]\nwhite_std = 0.1\n", "sensors.gyro = '(table)': no such sensor or group"),
    ("sensor entry not a table", SC + "[sensors]\nbus_pos = 0.1\n", "sensors.bus_pos = 0.1: must be a table"),
    (
        "sensor field misspelt",
        SC + "[sensors.bus_pos]\nwhite = 0.1\n",
        "sensors.bus_pos.white = 0.1: unknown field; did you mean 'white_std'",
    ),
    ("sensor noise negative", SC + "[sensors.bus_theta]\nwhite_std = -1e-5\n", "sensors.bus_theta.white_std = -1e-05"),
    (
        "sensor range crossed",
        SC + "[sensors.bus_pos]\nrange_low = 1.0\nrange_high = -1.0\n",
        "sensors.bus_pos.range_high = -1.0",
    ),
    ("noise scale negative", SC + "[sensors]\nnoise_scale = -1.0\n", "sensors.noise_scale = -1.0"),
    ("wheel speed without a wheel", SC + "[sensors.wheel_speed]\nwhite_std = 0.1\n", "sensors.wheel_speed"),
    (
        "sensor delay not whole periods",
        SC + "[simulation]\ncontrol_period_s = 0.01\n[sensors.bus_pos]\ndelay_s = 0.015\n",
        "sensors.bus_pos.delay_s = 0.015: must be a whole number of control periods",
    ),
    (
        "hardware on a chain",
        CHAIN + "[actuators]\nforces = 'thrusters'\n",
        "actuators = {'forces': 'thrusters'}: only for kind = \"spacecraft\"",
    ),
    (
        "computation delay negative",
        SC + "[simulation]\ncomputation_delay_steps = -1\n",
        "simulation.computation_delay_steps = -1",
    ),
    (
        "computation delay not whole steps",
        SC + "[simulation]\ncomputation_delay_s = 0.0015\n",
        "simulation.computation_delay_s = 0.0015: must be a whole multiple",
    ),
    (
        "computation delay contradicts its steps",
        SC + "[simulation]\ncomputation_delay_s = 0.002\ncomputation_delay_steps = 3\n",
        "simulation.computation_delay_steps = 3: contradicts",
    ),
    ("seed negative", SC + "[simulation]\nseed = -4\n", "simulation.seed = -4"),
    ("seed a float", SC + "[simulation]\nseed = 1.5\n", "simulation.seed = 1.5"),
    ("energy left above one", SC + "[expect]\nenergy_left_max = 2.0\n", "expect.energy_left_max = 2.0"),
    ("moment axis unknown", SC + "[controller]\nmoment_axis = 'tip'\n", "controller.moment_axis = 'tip'"),
    (
        "rigid pd damping zero",
        SC + "[controller]\ntype = 'rigid_pd'\ndamping_ratio = 0.0\n",
        "controller.damping_ratio = 0.0",
    ),
]


@pytest.mark.parametrize(("text", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_hardware_exits_2_naming_the_field(tmp_path: Path, capsys, text: str, fragment: str) -> None:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    assert cli.main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert any(fragment in line for line in lines), err
    assert all(line.startswith(f"error: {path}: ") for line in lines) and "Traceback" not in err
    with pytest.raises(ParameterError) as caught:
        load_scenario(path)
    assert all(p.field and p.allowed for p in caught.value.problems)


def test_every_hardware_problem_is_reported_at_once(tmp_path: Path) -> None:
    text = THR + "[actuators.thrusters]\nmax_thrust_n = -1.0\nknowledge = 'x'\n[sensors.bus_pos]\nwhite_std = -1.0\n"
    path = tmp_path / "case.toml"
    path.write_text(text + "[simulation]\nseed = -1\n", encoding="utf-8")
    with pytest.raises(ParameterError) as caught:
        load_scenario(path)
    fields = {p.field for p in caught.value.problems}
    assert fields == {
        "actuators.thrusters.max_thrust_n",
        "actuators.thrusters.knowledge",
        "sensors.bus_pos.white_std",
        "simulation.seed",
    }
