"""White sensor noise through the closed loop against the linear theory.

The loop is linear about its equilibrium: z_(k+1) = M z_k + E v_k, with M the closed-loop
matrix of the stability analysis, v_k the raw sensor noise of sample k and E = [Gamma (C B
+ D); B] G, G the reader's Jacobian from raw sensordata to the measurement vector.

* Where the loop is asymptotically stable, the stationary covariance solves the discrete
  Lyapunov equation P = M P M^T + E S E^T on the stable modes (solved in modal
  coordinates: P_ij = Q_ij / (1 - l_i conj(l_j))). Position and attitude noise does not
  reach the exact invariants (tested: its projection on them is zero), so the bus and the
  tips jitter stationarily with the RMS it gives.
* Along an exact invariant w (w M = w) noise makes a random walk: w z_(k+1) - w z_k = w E
  v_k, white, so the variance grows as k w E S E^T w^T. Noise on the applied-force reading
  drives the invariant p - integral f_c dt (momentum minus the integrated thrust): the
  predicted increment is T^2 sigma^2 per period.

Simulated statistics over several seeds meet the predictions within 10 %; the test checks
that the estimators' own sampling errors, from the same theory, are below a third of that.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sl
from conftest import fastest_engine

from wbc_mujoco.analysis.stability import INVARIANT_TOL, close_loop, scenario_plant
from wbc_mujoco.config.scenario import parse_scenario
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.sim.batch import run_batch
from wbc_mujoco.sim.plant import BatchPlant
from wbc_mujoco.sim.run import make_session

PERIOD_STEPS = 10  # 100 Hz on a 1 ms step
SIGMA_POS_M, SIGMA_THETA_RAD, SIGMA_APPLIED_N = 2e-4, 1e-4, 0.5
SEEDS = tuple(range(1, 9))
TOLERANCE = 0.10


def _scenario(sensors: dict, horizon_s: float):
    """A small damped spacecraft (one segment per side, 5 N s/m) holding at the origin."""
    app = {"segments": 1, "damping_ns_per_m": 5.0}
    doc = {
        "horizon_s": horizon_s,
        "simulation": {"control_period_steps": PERIOD_STEPS},
        "spacecraft": {"name": "small", "appendages": [{"side": "left", **app}, {"side": "right", **app}]},
        "sensors": sensors,
    }
    return parse_scenario(doc, "noise_theory")


def _linear(scenario):
    """(M, E, noise variances S per noisy column, plant) of the loop at its equilibrium."""
    plant = scenario_plant(scenario)
    controller = scenario.make_controller()
    period = scenario.simulation.control_period_s
    at = plant.measure_observation()
    s0 = plant.data.sensordata.copy()
    form = controller.linear_form(period, plant.layout, at)
    phi, gamma, h = plant.jacobians()
    matrix = close_loop(phi, gamma, h, form.A, form.B, form.C, form.D)
    noise = scenario.plant_kind.sensor_model(plant.model, scenario.plant, period)
    cols, std = noise.columns, noise.white_std
    g = np.empty((plant.layout.size, cols.size))
    for j, c in enumerate(cols):  # the reader's Jacobian on each noisy raw channel (it is linear in them here)
        up, down = s0.copy(), s0.copy()
        up[c] += 1e-6
        down[c] -= 1e-6
        g[:, j] = (plant.layout.vector(plant.read(up[None]))[0] - plant.layout.vector(plant.read(down[None]))[0]) / 2e-6
    e = np.vstack([gamma @ (form.C @ form.B + form.D), form.B]) @ g
    return matrix, e, std**2, plant


def _modes(matrix):
    lam, right = sl.eig(matrix)
    invariant = np.abs(lam - 1) < INVARIANT_TOL
    return lam, right, np.linalg.inv(right), invariant


def _stationary(matrix, e, variances):
    """Stationary covariance on the stable modes (modal Lyapunov), and the invariants' inputs."""
    lam, right, left, invariant = _modes(matrix)
    stable = ~invariant
    b = left[stable] @ e
    q = (b * variances) @ b.conj().T
    pc = q / (1.0 - lam[stable][:, None] * lam[stable][None, :].conj())
    vs = right[:, stable]
    reach = np.abs(left[invariant] @ e).max() / np.abs(b).max()  # relative to what the stable modes get
    return np.real(vs @ pc @ vs.conj().T), lam[stable], vs, pc, reach


def _outputs(plant, scenario):
    """Rows picking bus x, y, theta and the right tip's x, y out of the closed-loop state."""
    model, n = plant.model, plant.x0.size + 9  # plant state, then the controller's (Ic, I0, f0_prev) x 3
    rows = {}
    for name, joint in zip(("bus_x", "bus_y", "bus_theta"), nm.BUS_JOINTS, strict=True):
        row = np.zeros(n)
        row[model.joint(joint).dofadr[0]] = 1.0
        rows[name] = row
    for axis in ("x", "y"):
        row = np.zeros(n)
        for r in nm.ROWS:  # the tip: the mean of the outer column's two masses
            row[model.joint(nm.mass_joint("right", 1, r, axis)).dofadr[0]] = 0.5
        rows[f"tip_{axis}"] = row
    return rows


def _sampling_error(row, vs, lam, pc, n_samples: int, lag_max: int) -> float:
    """Relative standard error of a time-averaged variance over n_samples periods, from the
    predicted autocovariance R(l) = row V diag(l^lag) P_c V^H row^T: 2 sum R(l)^2 / (N R(0)^2)."""
    a = row @ vs
    lags = np.arange(lag_max)
    r = np.real(np.einsum("i,li,ij,j->l", a, lam[None, :] ** lags[:, None], pc, a.conj()))
    return float(np.sqrt(2.0 * (r[0] ** 2 + 2 * (r[1:] ** 2).sum()) / n_samples) / r[0])


@pytest.mark.slow
def test_stationary_jitter_follows_the_discrete_lyapunov_equation():
    sensors = {"bus_pos": {"white_std": SIGMA_POS_M}, "bus_theta": {"white_std": SIGMA_THETA_RAD}}
    horizon, skip = 200.0, 10.0
    scenario = _scenario(sensors, horizon)
    matrix, e, variances, plant = _linear(scenario)
    cov, lam, vs, pc, reach = _stationary(matrix, e, variances)
    # asymptotically stable; nothing reaches the invariants (to the linearisation's ~1e-8 accuracy)
    assert np.abs(lam).max() < 1.0 and reach < 1e-6
    rows = _outputs(plant, scenario)
    runs = run_batch(
        [dataclasses.replace(scenario, simulation=dataclasses.replace(scenario.simulation, seed=s)) for s in SEEDS],
        all_masses=True,
        engine=fastest_engine(),  # the noise model's compiled form draws the same numbers
    )
    assert all(traj.meta["engine"] == fastest_engine() for traj in runs)
    period = scenario.simulation.control_period_s
    n = int(round((horizon - skip) / period)) * len(SEEDS)
    for name, row in rows.items():
        predicted = float(row @ cov @ row)
        assert _sampling_error(row, vs, lam, pc, n, 4000) < TOLERANCE / 3, name  # the test can tell 10 %
        samples = []
        for traj in runs:
            late = traj.time_s >= skip
            if name.startswith("bus"):
                value = traj.truth["bus_qpos"][late, ("bus_x", "bus_y", "bus_theta").index(name)]
            else:
                idx = traj.meta["tips"]["tip_right"]
                value = traj.truth["mass_xy"][late][:, idx, "xy".index(name[-1])].mean(axis=1)
                value = value - traj.truth["mass_xy"][0][idx, "xy".index(name[-1])].mean()
            samples.append(value)
        measured = float(np.mean(np.concatenate(samples) ** 2))
        assert measured == pytest.approx(predicted, rel=TOLERANCE), name


@pytest.mark.slow
def test_noise_on_the_applied_force_random_walks_along_the_momentum_invariant():
    """The invariant p_x - Ic_x (total x momentum minus the controller's integral of the
    applied force) takes a white increment each period: the analysis predicts its variance
    from the invariant subspace, and it is T^2 sigma^2 in closed form."""
    scenario = _scenario({"applied": {"white_std": SIGMA_APPLIED_N}}, 40.0)
    matrix, e, variances, plant = _linear(scenario)
    period = scenario.simulation.control_period_s
    model = plant.model
    x_dofs = [model.joint(nm.BUS_JOINT_X).dofadr[0]] + [
        model.joint(nm.mass_joint(s, 1, r, "x")).dofadr[0] for s in nm.SIDES for r in nm.ROWS
    ]
    nv = plant.nv
    w = np.zeros(matrix.shape[0])  # (x_k, xi_(k-1)): p_k - (Ic_(k-1) + T applied_k), applied_k = the held command
    w[[nv + d for d in x_dofs]] = model.body_mass[model.dof_bodyid[x_dofs]]
    w[2 * nv] = -period
    w[plant.x0.size] = -1.0
    np.testing.assert_allclose(w @ matrix, w, atol=1e-8 * np.abs(w).max())  # an exact invariant of the loop
    predicted = float((w @ e) ** 2 @ variances)
    assert predicted == pytest.approx(period**2 * SIGMA_APPLIED_N**2, rel=1e-9)  # one applied_x sample enters
    # simulate: the controller's integral and the true momentum, every period, per seed
    kind = scenario.plant_kind
    batch = BatchPlant(kind.compile(scenario.plant, scenario.simulation), len(SEEDS))
    session = make_session(
        kind, scenario.plant, batch.model, batch, scenario.horizon_s, scenario.simulation, seeds=SEEDS
    )
    controller = scenario.make_controller()
    controller.reset()
    obs = session.reset()
    mass = model.body_mass[model.dof_bodyid[x_dofs]]
    walk = []
    while not session.done:
        u = controller(session.time_s, obs)
        walk.append(batch.qvel[:, x_dofs] @ mass - controller.int_fc[:, 0])
        obs = session.step(u)
    steps = np.diff(np.array(walk[1:]), axis=0)  # (periods, seeds) increments: white, variance T^2 sigma^2
    n = steps.size
    # a sample variance of n normals: relative standard error sqrt(2/n) (1 %), far inside 10 %
    assert np.sqrt(2.0 / n) < TOLERANCE / 3
    assert steps.var() == pytest.approx(predicted, rel=TOLERANCE)
    corr = np.corrcoef(steps[:-1].ravel(), steps[1:].ravel())[0, 1]
    assert abs(corr) < 4.9 / np.sqrt(n)  # uncorrelated increments: the variance grows linearly in time
