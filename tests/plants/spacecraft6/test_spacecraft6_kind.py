"""The six-DOF spacecraft behind the plant-kind protocol: registry, target equilibrium, the
tangent-space linearisation on free joints, batches and sweeps, metrics and summaries."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.analysis.stability import scenario_plant
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.config.sweep import load_sweep
from wbc_mujoco.controllers.so3 import quat_exp, quat_mul
from wbc_mujoco.plants import KINDS, plant_kind
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.kind import KIND
from wbc_mujoco.plants.spacecraft6.metrics import Spacecraft6Metrics
from wbc_mujoco.sim.batch import batch_key, run_batch, set_variant_models
from wbc_mujoco.sim.plant import BatchPlant
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sinks.summary import format_table, summarize
from wbc_mujoco.studies.sweep import run_chunk

SLEW = SCENARIOS / "slew_3axis_3d.toml"
FINAL = np.array([0.5, -0.3, 0.4, *(np.array([1.0, 2.0, 2.0]) / 3.0)])  # the three-axis manoeuvre's end
EQUAL_RTOL = 1e-12  # batched against single runs: the same operations on the same numbers


def quick(directory: Path, source: Path = SLEW) -> Path:
    """A scenario whose ramps end at 0.1 s (so that a 0.3 s horizon outlasts them)."""
    text = source.read_text(encoding="utf-8").replace("duration_s = 2.0", "duration_s = 0.1")
    path = directory / f"{source.stem}_quick.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def slew() -> Scenario:
    return load_scenario(SLEW)


def test_the_kind_is_registered_and_its_scenarios_parse() -> None:
    assert "spacecraft6" in KINDS and plant_kind("spacecraft6") is KIND
    for path in sorted(SCENARIOS.glob("*_3d.toml")):
        sc = load_scenario(path)
        assert sc.kind == "spacecraft6" and len(sc.reference.axes) == 6
    r = load_scenario(SLEW).reference.final  # the slew's rotation vector: 1 rad about (1, 2, 2)/3
    np.testing.assert_allclose(r, FINAL, rtol=0, atol=1e-15)


def test_target_is_the_rigidly_moved_rest_state(slew: Scenario) -> None:
    """At the target every spring has its rest length (no force, no acceleration) and the bus
    is where the final reference puts it."""
    model = KIND.compile(slew.plant, slew.simulation)
    data = mujoco.MjData(model)
    data.qpos[:] = KIND.target_qpos(model, slew.plant, FINAL)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.ten_length, model.tendon_lengthspring[:, 0], rtol=0, atol=1e-14)
    assert np.abs(data.qacc).max() < 1e-9  # m/s^2: round-off of lengths x k / m
    obs = KIND.reader(model).read(data.sensordata[None])
    np.testing.assert_allclose(obs.position[0], FINAL, rtol=0, atol=1e-15)
    np.testing.assert_allclose(abs(obs.attitude[0] @ quat_exp(FINAL[3:])), 1.0, rtol=0, atol=1e-15)


def _elastic(plant: LinearisedPlant) -> np.ndarray:
    """Open-loop eigenvalues of one period away from z = 1 (the rigid-body motions and the
    dumbbells' spins sit at z = 1; every elastic mode is above 1 Hz: |z - 1| > 6e-3)."""
    z = np.linalg.eigvals(plant.jacobians()[0])
    return z[np.abs(z - 1.0) > 1e-3]


def test_linearisation_on_free_joints_does_not_depend_on_the_attitude(slew: Scenario) -> None:
    """The free spacecraft's modes are those of its shape, not of where it points: linearised
    in the tangent space (mj_integratePos / mj_differentiatePos on the quaternions) at rest
    and at the three-axis target, the elastic eigenvalues agree to the finite differences'
    accuracy. That is ~1e-10 per Jacobian entry, amplified in the eigenvalues of the nearly
    equal left/right panel modes (pairs 4e-7 apart): at rest, two FD steps (1 and 2 um)
    already give eigenvalues 7e-9 apart, so 1e-7 is asked."""
    at_target = scenario_plant(slew)
    model = at_target.model
    at_rest = LinearisedPlant(model, at_target.read, KIND.layout, model.qpos0, np.zeros(6))
    a, b = _elastic(at_rest), _elastic(at_target)
    assert len(a) == len(b) > 100
    assert max(float(np.min(np.abs(b - z))) for z in a) < 1e-7


def test_sensed_quaternion_moves_as_the_tangent_space_says(slew: Scenario) -> None:
    """A rotation dtheta of the bus about its own axes (a free joint's angular dofs) turns the
    sensed quaternion by dq = q (0, dtheta / 2): the measurement Jacobian's attitude rows."""
    plant = scenario_plant(slew)
    q = plant.measure_observation().attitude[0]
    dof = plant.model.joint(nm.BUS_JOINT).dofadr[0] + 3  # the bus's angular dofs
    _, _, h = plant.jacobians()
    for k in range(3):
        e = np.zeros(4)
        e[1 + k] = 0.5
        # central differences of a smooth map: ~1e-10
        np.testing.assert_allclose(h[KIND.layout.attitude, dof + k], quat_mul(q, e), rtol=0, atol=1e-9)


VARIANTS = [
    {},
    {"spacecraft6.panels.left.kx_n_per_m": 7123.456789, "spacecraft6.bus.mass_kg": 45.5},
    {"spacecraft6.panels.right.mass_kg": 0.23, "spacecraft6.panels.left.web_x_n_per_m": 1500.0},
    {"spacecraft6.panels.right.damping_ns_per_m": 0.5, "controller.k0z_n_per_m": 1500.0, "controller.zcrx": 7.0},
]


@pytest.mark.slow
def test_batched_variants_are_single_runs_of_their_own_models(tmp_path: Path) -> None:
    base = dataclasses.replace(load_scenario(quick(tmp_path)), horizon_s=0.3)
    scenarios = [apply_parameters(base, v) for v in VARIANTS]
    assert len({batch_key(s) for s in scenarios}) == 1
    model = KIND.compile(base.plant, base.simulation)
    plant = BatchPlant(model, len(scenarios), nthread=1)
    set_variant_models(plant.batch, model, [KIND.batch_model_fields(model, s.plant) for s in scenarios])
    for i, s in enumerate(scenarios):
        own = KIND.compile(s.plant, s.simulation)
        for name in ("body_mass", "body_inertia", "tendon_stiffness", "tendon_damping", "body_subtreemass"):
            np.testing.assert_array_equal(getattr(plant.batch.get_model(i), name), getattr(own, name), err_msg=name)
    for scenario, traj in zip(scenarios, run_batch(scenarios, all_masses=True), strict=True):
        single = run_scenario(scenario).arrays()
        got = traj.arrays()
        assert single.keys() == got.keys()
        for name, expected in single.items():
            assert np.abs(got[name] - expected).max() <= EQUAL_RTOL * np.abs(expected).max(), name


def test_structural_variants_go_to_separate_batches(tmp_path: Path) -> None:
    base = load_scenario(quick(tmp_path))
    for change in ({"spacecraft6.panels.left.thickness_m": 0.2}, {"spacecraft6.panels.left.web_y_n_per_m": 0.0}):
        assert batch_key(apply_parameters(base, change)) != batch_key(base)


@pytest.mark.slow
def test_a_sweep_chunk_gives_each_run_its_own_metrics(tmp_path: Path) -> None:
    sweep_file = tmp_path / "grid.toml"
    sweep_file.write_text(
        f'base = "{quick(tmp_path)}"\nhorizon_s = 0.3\n'
        '[grid]\n"spacecraft6.panels.left.kx_n_per_m" = [6000.0, 7000.0]\n',
        encoding="utf-8",
    )
    sweep = load_sweep(sweep_file)
    rows = run_chunk(sweep, range(sweep.n_runs))
    for row in rows:
        expected = KIND.metrics(run_scenario(sweep.scenario(row["run"]))).as_dict()
        assert row["tip_left_final_error_m"] == expected["tip_left"]["final_error_m"]
        assert row["attitude_final_error_rad"] == expected["attitude"]["final_error_rad"]
        assert row["stable"] is not None and row["diverged"] is False


def test_metrics_round_trip_and_summary(tmp_path: Path) -> None:
    scenario = dataclasses.replace(load_scenario(quick(tmp_path)), horizon_s=0.3)
    traj = run_scenario(scenario)
    metrics = KIND.metrics(traj)
    d = json.loads(json.dumps(metrics.as_dict()))  # what the JSON summary holds
    assert Spacecraft6Metrics.from_dict(d) == metrics
    axis = d["attitude"]["final_error_axis"]
    assert axis is not None and abs(np.linalg.norm(axis) - 1.0) < 1e-12
    summary = summarize(scenario, traj, None, 0.0)
    text = format_table(json.loads(json.dumps(summary)))
    assert "about axis (" in text and "tip_right" in text
