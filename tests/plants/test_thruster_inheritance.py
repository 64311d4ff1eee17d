"""An explicit ``[[actuators.thrusters.set]]`` inherits its group's values (issue 24): every
``[actuators.thrusters]`` field set to a value other than its default reaches every jet
through the built actuator model, a field a jet gives itself wins (and only for it), and
the propellant follows the group's specific impulse: m = I / (Isp g0), the rocket
equation's mass flow mdot = F / (Isp g0) integrated."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from wbc_mujoco.actuators.modulation import PwmParams
from wbc_mujoco.actuators.thruster_drive import ThrusterDrive
from wbc_mujoco.actuators.thrusters import G0_M_PER_S2, ThrusterParams, ThrusterSet
from wbc_mujoco.config.scenario import parse_scenario
from wbc_mujoco.plants.hardware import ThrustersParams
from wbc_mujoco.sim.run import run_scenario

GROUP = {  # every field of [actuators.thrusters] but set, none at its default
    "max_thrust_n": 22.0,
    "isp_s": 220.0,
    "response_time_s": 0.01,
    "modulation": "pwm",
    "min_on_time_s": 0.002,
    "carry_remainder": False,
    "alignment": "centred",
    "schmitt_on_fraction": 0.3,
    "schmitt_off_fraction": 0.2,
    "knowledge": "commanded",
    "thrust_error_bias": 0.02,
    "thrust_error_std": 0.0,
    "priority": "direction",
}
OVERRIDE = ("thr_3", "max_thrust_n", 15.0)  # one jet's own thrust


def _value(v: object) -> str:
    return ("true" if v else "false") if isinstance(v, bool) else repr(v) if not isinstance(v, str) else f'"{v}"'


def _scenario_text(horizon_s: float = 2.0) -> str:
    text = f'horizon_s = {horizon_s}\n[simulation]\ncontrol_period_s = 0.025\n[spacecraft]\nname = "inherit"\n'
    text += '[controller]\ntype = "force_wbc"\nk0x_n_per_m = 1000.0\nk0y_n_per_m = 1000.0\nkt_nm_per_rad = 20.0\n'
    text += "[reference.x]\namplitude = 0.6\nduration_s = 1.0\n"
    text += '[actuators]\nforces = "thrusters"\ntorque = "thrusters"\n[actuators.thrusters]\n'
    text += "".join(f"{k} = {_value(v)}\n" for k, v in GROUP.items())
    corners = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    for i, (sx, sy) in enumerate(corners):
        for j, direction in enumerate(((-float(sx), 0.0), (0.0, -float(sy)))):
            name = f"thr_{2 * i + j}"
            text += f'[[actuators.thrusters.set]]\nname = "{name}"\nposition_m = [{0.3 * sx}, {0.2 * sy}]\n'
            text += f"direction = [{direction[0]}, {direction[1]}]\n"
            if name == OVERRIDE[0]:
                text += f"{OVERRIDE[1]} = {OVERRIDE[2]}\n"
    return text


def _scenario(horizon_s: float = 2.0):  # type: ignore[no-untyped-def]
    return parse_scenario(tomllib.loads(_scenario_text(horizon_s)), "inherit")


def test_every_group_field_differs_from_its_default() -> None:
    """The test means something only if no group value is the default one."""
    defaults = ThrustersParams()
    assert all(getattr(defaults, k) != v for k, v in GROUP.items() if k != "modulation" and k != "thrust_error_std")


def test_every_jet_of_the_built_actuator_sees_every_group_field() -> None:
    scenario = _scenario()
    drive = scenario.plant_kind.actuator(scenario.plant)
    assert isinstance(drive, ThrusterDrive)
    jets = drive.thrusters.thrusters
    assert len(jets) == 8
    for jet in jets:
        expected = OVERRIDE[2] if jet.name == OVERRIDE[0] else GROUP["max_thrust_n"]
        assert jet.max_thrust_n == expected, jet.name
        assert jet.isp_s == GROUP["isp_s"] and jet.response_time_s == GROUP["response_time_s"], jet.name
    np.testing.assert_array_equal(drive.tau_s, np.full(8, GROUP["response_time_s"]))
    assert drive.modulation == PwmParams(GROUP["min_on_time_s"], GROUP["carry_remainder"], GROUP["alignment"])
    assert drive.knowledge == GROUP["knowledge"]
    assert drive.error_bias == GROUP["thrust_error_bias"] and drive.error_std == GROUP["thrust_error_std"]
    assert drive.allocator.priority == GROUP["priority"]
    # and the recording's properties (the run's meta) say the same specific impulse
    assert {t["isp_s"] for t in scenario.plant_kind.meta(scenario.plant)["thrusters"]} == {GROUP["isp_s"]}


def test_the_propellant_is_the_impulse_over_the_groups_isp() -> None:
    """m = I / (Isp g0) with the group's 220 s, not the default 65 s (a factor 3.4 apart)."""
    scenario = _scenario(horizon_s=2.0)
    traj = run_scenario(scenario)
    metrics = scenario.plant_kind.metrics(traj).as_dict()["thrusters"]
    impulse = metrics["impulse_ns"]
    assert impulse > 1.0  # the manoeuvre fired the jets
    assert metrics["propellant_kg"] == pytest.approx(impulse / (GROUP["isp_s"] * G0_M_PER_S2), rel=1e-12)


def test_a_set_made_without_a_group_keeps_the_defaults_and_a_jets_own_value_wins() -> None:
    # four jets at the vertices of a tetrahedron in (f_x, f_y, M_z): the fewest that positively span
    jets = (
        ThrusterParams("a", (0.1, -0.1), (0.7071067811865476, 0.7071067811865476)),
        ThrusterParams("b", (-0.1, 0.1), (-0.7071067811865476, -0.7071067811865476), isp_s=100.0),
        ThrusterParams("c", (-0.1, -0.1), (-0.7071067811865476, 0.7071067811865476)),
        ThrusterParams("d", (0.1, 0.1), (0.7071067811865476, -0.7071067811865476)),
    )
    alone = ThrusterSet(jets)
    assert alone.max_thrust_n.tolist() == [10.0] * 4 and alone.isp_s.tolist() == [65.0, 100.0, 65.0, 65.0]
    grouped = ThrustersParams(max_thrust_n=3.0, isp_s=70.0, set=jets).jets()
    assert [j.max_thrust_n for j in grouped] == [3.0] * 4 and [j.isp_s for j in grouped] == [70.0, 100.0, 70.0, 70.0]
