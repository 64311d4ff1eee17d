"""External disturbances (``[[disturbances]]``, ``sim/disturbances.py``): the impulse and
the sinusoid MuJoCo receives against their closed forms, the random one's seed and
statistics, the table's checks, and what WBC does after an impulse nothing measures: its
rest condition (Eqs. 9-11) leaves the bus off its target by J (1/Zc - 1/Z0)."""

from __future__ import annotations

import dataclasses
import math
import tomllib

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS, quick_fig09

from wbc_mujoco.config.scenario import load_scenario, parse_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.planar.kind import KIND as PLANAR
from wbc_mujoco.plants.spacecraft6.kind import KIND as SIX
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.sim.disturbances import DisturbanceParams, DisturbedPlant
from wbc_mujoco.sim.plant import SinglePlant

DT = 1e-3


def _free_six(disturbances, seeds=(0,)):
    """A six-DOF spacecraft with no command (the motors at zero), feeling the disturbances."""
    params = Spacecraft6Params()
    model = SIX.compile(params, load_scenario(SCENARIOS / "slew_3axis_3d.toml").simulation)
    plant = SinglePlant(model)
    targets = SIX.disturbance_targets(params)
    wrapped = DisturbedPlant(plant, tuple(disturbances), [model.body(targets[d.at]).id for d in disturbances], seeds)
    mujoco.mj_forward(model, plant.data)
    return model, plant, wrapped


def _momentum(model, data):
    mujoco.mj_subtreeVel(model, data)
    return data.subtree_linvel[0] * float(model.body_mass.sum()), data.subtree_angmom[0].copy()


def test_an_impulse_delivers_its_momentum_in_whole_steps():
    """20 N along y and 1 N m about z for 0.1 s on the bus from 0.05 s: the spacecraft's linear
    momentum grows by exactly 2 N s (a constant force over whole RK4 steps) and nothing
    before it starts; the angular momentum about the mass centre by 0.1 N m s plus the
    force's moment about it (the bus centre is the mass centre at rest, to 1e-3 m of motion)."""
    d = DisturbanceParams("impulse", "bus", (0.0, 20.0, 0.0), (0.0, 0.0, 1.0), start_s=0.05, duration_s=0.1)
    model, plant, wrapped = _free_six([d])
    wrapped.advance(50)
    p, _ = _momentum(model, plant.data)
    np.testing.assert_allclose(p, 0.0, atol=1e-15)  # not yet
    wrapped.advance(200)  # through its end at 0.15 s and beyond
    p, h = _momentum(model, plant.data)
    np.testing.assert_allclose(p, [0.0, 2.0, 0.0], atol=1e-12)
    assert h[2] == pytest.approx(0.1, rel=2e-2)  # the bus centre drifts ~1e-3 m off the mass centre
    assert np.all(wrapped._xfrc == 0.0)  # cleared after it ends


def test_a_sinusoid_is_held_over_each_step():
    """A 7 Hz tone of 3 N along x from 0 for 0.5 s: the momentum is the sum of its samples at
    each step's start times the step (to round-off), and that sum is the integral
    3 (1 - cos(2 pi 7 0.5)) / (2 pi 7) to O(dt)."""
    d = DisturbanceParams("sinusoid", "bus", (3.0, 0.0, 0.0), start_s=0.0, duration_s=0.5, frequency_hz=7.0)
    model, plant, wrapped = _free_six([d])
    wrapped.advance(600)
    p, _ = _momentum(model, plant.data)
    k = np.arange(500)
    held = float(np.sum(3.0 * np.sin(2 * math.pi * 7.0 * k * DT)) * DT)
    assert p[0] == pytest.approx(held, rel=1e-10)
    exact = 3.0 * (1 - math.cos(2 * math.pi * 7.0 * 0.5)) / (2 * math.pi * 7.0)
    assert abs(held - exact) < 3.0 * DT  # zero-order hold: error at most amplitude x step


def test_a_random_disturbance_is_seeded_and_has_its_standard_deviation():
    """Band-limited noise of 2 N (1-sigma) at 50 Hz: a new normal every 10 ms, held; the same
    seed gives the same run, another seed another, and the momentum's increments per hold
    have the stated deviation (4 standard errors over 400 holds)."""
    d = DisturbanceParams("random", "bus", (2.0, 0.0, 0.0), start_s=0.0, bandwidth_hz=50.0)
    runs = []
    for seed in (3, 3, 4):
        model, plant, wrapped = _free_six([d], seeds=(seed,))
        increments = []
        for _ in range(400):
            before = _momentum(model, plant.data)[0][0]
            wrapped.advance(10)
            increments.append((_momentum(model, plant.data)[0][0] - before) / (10 * DT))
        runs.append(np.array(increments))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])
    assert runs[0].std() == pytest.approx(2.0, abs=4 * 2.0 / math.sqrt(2 * 400))


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"type": "impulse", "force_n": [1, 0, 0]}, r"duration_s = None: an impulse needs its length"),
        ({"type": "kick", "force_n": [1, 0, 0]}, r"type = 'kick': must be one of impulse, step, sinusoid, random"),
        ({"type": "step", "at": "panel", "force_n": [1, 0, 0]}, r"at = 'panel': must be one of .*bus.*tip_left"),
        ({"type": "step", "force_n": [0, 0, 1]}, r"a planar spacecraft takes \(x, y\) force and z torque only"),
        ({"type": "sinusoid", "force_n": [1, 0, 0]}, r"frequency_hz = None: a sinusoid needs its frequency"),
        ({"type": "step"}, r"a disturbance needs a force or a torque"),
        ({"type": "step", "force_n": [1, 0]}, r"force_n = \[1, 0\]: must list 3 components"),
    ],
)
def test_bad_disturbances_are_one_clear_line(table, message):
    doc = tomllib.loads((SCENARIOS / "fig09_xy_translation.toml").read_text())
    doc["disturbances"] = [table]
    with pytest.raises(ParameterError, match=message):
        parse_scenario(doc, "bad")


def test_a_chain_refuses_disturbances_in_one_line():
    doc = tomllib.loads((SCENARIOS / "fig05_force_wbc_k0_50.toml").read_text())
    doc["disturbances"] = [{"type": "step", "force_n": [1, 0, 0]}]
    with pytest.raises(ParameterError, match=r'disturbances.*not for kind = "chain"'):
        parse_scenario(doc, "bad")


@pytest.mark.parametrize("kind", ["planar", "six_dof"])
def test_a_disturbed_run_is_the_same_in_the_compiled_loop(tmp_path, kind):  # type: ignore[no-untyped-def]
    """A random torque on the bus (redrawn every 10 ms, seeded), a chirp on a tip, an impulse
    on the other and, in the plane, two steps a period and a one-step computation delay:
    the compiled loop writes each physics step's xfrc_applied from a table the plant's own
    ``_write`` made in its own order (so the random one draws the same numbers) and gives
    the Python run (1e-9 of each array's range, the engines' bound; bitwise here)."""
    from engines import run_differences

    from wbc_mujoco.sim.compiled import unavailable
    from wbc_mujoco.sim.run import run_scenario

    if unavailable() is not None:
        pytest.skip(unavailable())
    source = quick_fig09(tmp_path) if kind == "planar" else SCENARIOS / "fig09_3d.toml"
    doc = tomllib.loads(source.read_text())
    three = [0.0, 0.0, 0.0]
    doc["disturbances"] = [
        {"type": "random", "at": "bus", "torque_nm": [0.0, 0.0, 0.05], "force_n": three, "bandwidth_hz": 50.0},
        {"type": "sinusoid", "at": "tip_left", "force_n": [0.2, 0.1, 0.0], "frequency_hz": 3.0,
         "frequency_end_hz": 8.0, "start_s": 0.02, "duration_s": 0.2},
        {"type": "impulse", "at": "tip_right", "force_n": [0.0, 1.0, 0.0], "start_s": 0.05, "duration_s": 0.01},
    ]  # fmt: skip
    if kind == "planar":
        doc["simulation"].update(control_period_steps=2, computation_delay_steps=1)
    scenario = parse_scenario(doc, "disturbed")
    scenario = dataclasses.replace(scenario, horizon_s=0.3)
    python = run_scenario(scenario, allow_divergence=True)
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert fast.meta["engine"] == "compiled", fast.meta.get("engine_note")
    assert not python.diverged
    assert not run_differences(python, fast)


def test_targets_name_the_bus_the_tips_and_every_node():
    scenario = load_scenario(SCENARIOS / "fig09_xy_translation.toml")
    targets = PLANAR.disturbance_targets(scenario.plant)
    assert targets["bus"] == "bus" and targets["tip_right"] in targets and len(targets) == 3 + 20


@pytest.mark.slow
@pytest.mark.xdist_group("fig09_capture_impulse")
def test_wbc_rests_off_target_by_its_rest_condition_after_an_unmeasured_impulse():
    """At rest f_c = 0 gives c = x0, and Eqs. 9-11 then x0 = r - int f_c dt / Zc + int f0 dt / Z0.
    An impulse J on the panel that nothing measures ends with int f_c = -J (the spacecraft's
    momentum is zero again) and int f0 = -J (the panel's is): the bus rests at r + J (1/Zc -
    1/Z0) per loop, for theta with J the angular impulse about the system mass centre (the
    moment axis of the file). The y offset is a property of the controller alone (to the
    1e-4 the ramp's own rest condition leaves); theta's uses the tip's lever at impact, which
    the capture itself moves during its 0.1 s (1 %)."""
    from conftest import scenario_run

    from wbc_mujoco.analysis.rejection import rejection

    path = SCENARIOS / "fig09_capture_impulse.toml"
    scenario = load_scenario(path)
    traj = scenario_run(path)
    gains = scenario.make_controller().gains
    capture = scenario.disturbances[0]
    j_y = capture.force_n[1] * capture.duration_s
    final_y = traj.truth["bus_qpos"][-1, 1] - scenario.reference.final[1]
    zc, z0 = gains.zc, gains.z0  # (x, y, theta)
    assert final_y == pytest.approx(j_y * (1 / zc[1] - 1 / z0[1]), rel=1e-3)
    i0 = int(np.searchsorted(traj.time_s, capture.start_s))
    names = PLANAR.meta(scenario.plant)["mass_names"]
    tip = traj.truth["mass_xy"][i0, names.index(PLANAR.disturbance_targets(scenario.plant)["tip_right"])]
    com = np.asarray(scenario.reference.final[:2])  # the symmetric spacecraft at rest at its target at 15 s
    j_theta = (tip[0] - com[0]) * j_y
    final_theta = traj.truth["bus_qpos"][-1, 2] - scenario.reference.final[2]
    assert final_theta == pytest.approx(j_theta * (1 / zc[2] - 1 / z0[2]), rel=1e-2)
    entry = rejection(scenario, traj)["capture"]  # type: ignore[index]
    assert entry["recovery_s"] is None and entry["rest_s"] is not None  # at rest, and not back
    turned = abs(traj.truth["bus_qpos"][-1, 2] - traj.truth["bus_qpos"][i0, 2])  # from where it was at the capture
    assert entry["offset_rad"] == pytest.approx(turned, rel=1e-12)
