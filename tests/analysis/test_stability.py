"""The stability analysis against closed forms, an independent continuous-time model and
simulation."""

from __future__ import annotations

import dataclasses
import math

import chain_reference as ref
import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS, loop

from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.analysis.stability import analyse, close_loop, modes_of
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.studies.report import threshold

MASS_KG, KP, KD = 2.0, 50.0, 3.0
MASS_XML = f"""<mujoco><option timestep="0.001" integrator="RK4" gravity="0 0 0"/>
<worldbody><body name="m"><joint name="x" type="slide" axis="1 0 0"/><site name="s"/>
<inertial pos="0 0 0" mass="{MASS_KG}" diaginertia="1e-6 1e-6 1e-6"/></body></worldbody>
<actuator><motor name="u" joint="x"/></actuator>
<sensor><framepos name="p" objtype="site" objname="s"/><actuatorfrc name="f" actuator="u"/></sensor></mujoco>"""


def _read(sensordata: np.ndarray) -> Observation:
    zero = np.zeros((sensordata.shape[0], 1))
    return Observation(
        position=sensordata[:, 0:1],
        applied=sensordata[:, 3:4],
        interface=zero,
        interface_moment_bus=None,
        system_com=zero,
    )


class BackwardDifferencePd:
    """u_k = -Kp x_k - Kd (x_k - x_(k-1)) / dt: a PD law on a position sensor."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.reset()

    def reset(self) -> None:
        self.prev: np.ndarray | None = None

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        x = obs.position
        prev = x if self.prev is None else self.prev
        self.prev = x.copy()
        return -KP * x - KD * (x - prev) / self.dt

    def linear_form(self, period_s: float, layout: Layout) -> LinearForm:
        """State xi_k = (x_k, x_(k-1)); u_k = -(Kp + Kd/dt) x_k + (Kd/dt) x_(k-1)."""
        A = np.array([[0.0, 0.0], [1.0, 0.0]])
        B = np.zeros((2, layout.size))
        B[0, layout.position(0)] = 1.0
        C = np.array([[0.0, KD / period_s]])
        D = np.zeros((1, layout.size))
        D[0, layout.position(0)] = -KP - KD / period_s
        return LinearForm(A, B, C, D)


def _pd_loop(dt: float) -> tuple[mujoco.MjModel, np.ndarray]:
    model = mujoco.MjModel.from_xml_string(MASS_XML)
    model.opt.timestep = dt
    plant = LinearisedPlant(model, _read, Layout(1), np.zeros(1), np.zeros(1))
    form = BackwardDifferencePd(dt).linear_form(dt, Layout(1))
    return model, close_loop(*plant.jacobians(), form.A, form.B, form.C, form.D)


def test_single_mass_pd_matches_the_exact_discrete_poles() -> None:
    """A free mass under a sampled PD law: RK4 integrates a constant force exactly, so the
    ZOH discretisation is known in closed form; the FD analysis must reproduce its poles to
    FD accuracy (1e-7)."""
    dt = 1e-3
    _, matrix = _pd_loop(dt)
    a, b = dt**2 / (2 * MASS_KG), dt / MASS_KG
    g1, g2 = -(KP + KD / dt), KD / dt
    exact = np.array([[1 + a * g1, dt, a * g2], [b * g1, 1.0, b * g2], [1.0, 0.0, 0.0]])  # on (x_k, v_k, x_(k-1))
    got = np.linalg.eigvals(matrix)
    want = np.linalg.eigvals(exact)
    for z in want:
        assert np.min(np.abs(got - z)) < 1e-7
    extra = [z for z in got if np.min(np.abs(want - z)) > 1e-7]
    assert all(abs(z) < 1e-9 for z in extra)  # the held-command states vanish in one step


def test_single_mass_pd_tends_to_the_continuous_poles() -> None:
    """s = -Kd/(2m) +- i sqrt(Kp/m - (Kd/2m)^2); the sampled loop differs by O(Kp dt / Kd)."""
    for dt, rel in ((1e-3, 0.02), (1e-4, 0.002)):
        _, matrix = _pd_loop(dt)
        result = modes_of(matrix, dt)
        assert result.max_growth_rate_per_s == pytest.approx(-KD / (2 * MASS_KG), rel=rel)
        assert result.least_damped[0].frequency_hz == pytest.approx(
            math.sqrt(KP / MASS_KG - (KD / (2 * MASS_KG)) ** 2) / (2 * math.pi), rel=rel
        )


def test_single_mass_pd_simulation_decays_at_the_analysed_rate() -> None:
    dt = 1e-3
    model, matrix = _pd_loop(dt)
    sigma = modes_of(matrix, dt).max_growth_rate_per_s
    plant = SinglePlant(model)
    plant.data.qpos[0] = 0.1
    record = loop(plant, _read, BackwardDifferencePd(dt), 8000, 1, dt)
    x = record.position[:, 0, 0]
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    slope = np.polyfit(record.time_s[peaks], np.log(x[peaks]), 1)[0]
    assert slope == pytest.approx(sigma, rel=0.01)


def _chain(name: str) -> Scenario:
    return load_scenario(SCENARIOS / f"{name}.toml")


def with_actuator_mass(base: Scenario, m0: float) -> Scenario:
    return apply_parameters(base, {"chain.actuator_mass_kg": m0})


def with_k0(base: Scenario, k0: float) -> Scenario:
    return apply_parameters(base, {"controller.k0_n_per_m": k0})


def _fine(scenario: Scenario, dt: float) -> Scenario:
    return dataclasses.replace(scenario, simulation=dataclasses.replace(scenario.simulation, timestep_s=dt))


@pytest.mark.parametrize("k0", [10.0, 50.0, 200.0, 500.0])
def test_force_wbc_chain_matches_the_continuous_time_model(k0: float) -> None:
    """At a 0.5 ms step the discrete analysis of Eqs. 9-11 must agree with the continuous
    numpy model: growth rates within 2 % of the continuous value or 2e-4 1/s."""
    scenario = _fine(with_k0(_chain("fig05_force_wbc_k0_10"), k0), 5e-4)
    m0 = scenario.plant.actuator_mass_kg  # type: ignore[union-attr]
    continuous = ref.max_growth(ref.force_wbc(m0, k0, 0.5 * math.sqrt(k0 * m0), math.sqrt(10.0)))
    discrete = analyse(scenario).max_growth_rate_per_s
    assert discrete == pytest.approx(continuous, rel=0.02, abs=2e-4)


def test_pid_wbc_chain_matches_the_continuous_time_model() -> None:
    """The same for classic WBC with the PID sub-controller, at m0 = 1 (stable), 50 (unstable)."""
    for m0 in (1.0, 50.0):
        scenario = _fine(with_actuator_mass(_chain("fig03_pid_subcontroller_m0_1"), m0), 5e-4)
        continuous = ref.max_growth(ref.pid_wbc(m0, kp=300.0, ki=1000.0, kd=30.0, z=math.sqrt(10.0)))
        assert analyse(scenario).max_growth_rate_per_s == pytest.approx(continuous, rel=0.02, abs=2e-4)


def test_pid_instability_trend_of_fig3() -> None:
    """Fig. 3: fine at m0 = 1 kg, unstable at large m0, and once unstable it stays so as the
    actuator gets heavier; at the file's converged step (0.5 ms) the threshold is the
    continuous model's within 0.5 % (the discrete loop's first-order error: 2.693 against
    2.697 kg; at the former 5 ms step it was 2.653 kg, 1.6 % off)."""
    base = _chain("fig03_pid_subcontroller_m0_1")
    stable = [analyse(with_actuator_mass(base, m)).stable for m in (1, 2, 5, 10, 20, 50, 100)]
    assert stable[0] and not stable[-1]
    assert stable == sorted(stable, reverse=True)
    found = threshold(lambda m: with_actuator_mass(base, m), 1.0, 100.0)
    lo, hi = 1.0, 100.0
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        growth = ref.max_growth(ref.pid_wbc(mid, 300.0, 1000.0, 30.0, math.sqrt(10.0)))
        lo, hi = (mid, hi) if growth < 0 else (lo, mid)
    assert found == pytest.approx(lo, rel=0.005)


def test_retuned_pid_is_stable_at_every_mass() -> None:
    base = _chain("fig03_pid_retuned_m0_1")
    for m in (1.0, 5.0, 50.0, 100.0):
        sc = with_actuator_mass(base, m)
        sc = dataclasses.replace(sc, controller=dataclasses.replace(sc.controller, tuning_mass_kg=m))
        assert analyse(sc).stable


def test_a_split_jordan_block_at_one_is_an_invariant_and_a_slow_mode_is_not():
    """A Jordan block of size 3 at z = 1 (superdiagonal c = 1e-3) perturbed by e = 1e-12 in
    its corner splits into three eigenvalues on a circle of radius (c^2 e)^(1/3) = 1e-6
    about 1 (beyond INVARIANT_TOL), of mean 1 to O(e): counted with the invariants. A
    genuine slow mode near 1 (a decaying conjugate pair at the same radius, a real one)
    keeps its growth rate."""
    from scipy.linalg import block_diag

    from wbc_mujoco.analysis.modes import INVARIANT_TOL, modes_of

    period = 0.025
    jordan = np.eye(3) + np.diag([1e-3, 1e-3], 1)
    jordan[2, 0] = 1e-12
    z = np.linalg.eigvals(jordan)
    assert (np.abs(z - 1) > 10 * INVARIANT_TOL).all()  # the split is real: the old rule kept them
    sigma, omega = -4e-5, 3e-5  # 1/s and rad/s: |s| T ~ 1.25e-6, as near 1 as the split
    pair = np.exp(sigma * period) * np.array(
        [[np.cos(omega * period), -np.sin(omega * period)], [np.sin(omega * period), np.cos(omega * period)]]
    )
    real_slow = np.array([[np.exp(2e-5 * period)]])  # a slowly growing real mode
    fast = np.diag([0.5, 0.9])
    result = modes_of(block_diag(jordan, pair, real_slow, fast), period)
    assert result.invariants == 3
    growths = sorted(m.growth_rate_per_s for m in result.least_damped)
    assert growths[-1] == pytest.approx(2e-5, rel=1e-6)  # the real slow mode is still there, on top
    assert any(abs(m.growth_rate_per_s - sigma) < 1e-6 * abs(sigma) + 1e-12 for m in result.least_damped)
    # three eigenvalues on a circle whose mean is not 1 (a cluster of genuine modes) stay too
    trio = np.diag([1 + 3e-6, 1 + 3.01e-6, 1 + 2.99e-6])
    assert modes_of(block_diag(trio, fast), period).invariants == 0
