"""Loop-at-a-time margins against the eigen-analysis, the simulator and an independent
transfer-function computation of the 1-D chain."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
from conftest import QUICK_RAMPS
from margin_cases import CASES, case_loops, case_scenario, write_case

from wbc_mujoco.analysis.margins import Response, loop_margins, margins_of, worst
from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S, modes_of
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario


def _growth(matrix: np.ndarray, period_s: float) -> float:
    return modes_of(matrix, period_s).max_growth_rate_per_s


@pytest.mark.parametrize("case", CASES)
def test_gain_and_delay_margins_bound_the_eigen_analysis_on_both_sides(case: str) -> None:
    """Each loop's gain scaled by 0.9x and 1.1x its gain margin (Gamma's column, the others
    closed) is stable and unstable in the eigenvalues of the closed loop; and its command
    delayed by floor(0.9 x) and ceil(1.1 x) its delay margin in control periods (delay states
    on that loop only: the margin is exact for whole periods) likewise. The nominal loop is
    stable, so the margins mean what they say."""
    loops = case_loops(case)
    T = loops.period_s
    margins = margins_of(loops, modes=False)
    assert set(margins) == set(loops.names)
    assert _growth(loops.matrix(), T) < STABLE_TOL_PER_S
    checked = 0
    for i, (name, m) in enumerate(margins.items()):
        assert m.stable
        if m.gain_factor is not None:
            assert m.gain_factor > 1.0
            for factor, stable in ((0.9, True), (1.1, False)):
                gains = np.ones(len(loops.names))
                gains[i] = factor * m.gain_factor
                assert (_growth(loops.matrix(gains), T) < STABLE_TOL_PER_S) == stable, (name, factor)
            checked += 1
        assert m.delay_s is not None and m.delay_s > 0
        periods = m.delay_s / T
        assert math.ceil(1.1 * periods) > math.floor(0.9 * periods)
        for n, stable in ((math.floor(0.9 * periods), True), (math.ceil(1.1 * periods), False)):
            assert (_growth(loops.delayed(i, n), T) < STABLE_TOL_PER_S) == stable, (name, n)
        assert m.phase_deg is not None and m.crossover_hz is not None
        assert m.crossover_hz in m.crossovers_hz
        assert m.modulus_db >= 0.0  # |1 + L| -> 1 at high frequency in every loop here
    assert checked >= 1


@pytest.mark.parametrize("case", ["chain-force_wbc", "chain-rigid_pd", "planar-force_wbc", "six-force_wbc"])
def test_the_simulators_computation_delay_agrees_with_the_delay_margin(case: str, tmp_path: Path) -> None:
    """The scenario's own computation delay (the linearisation's delay states, all loops at
    once) at floor(0.9 x) and ceil(1.1 x) the smallest loop's delay margin: stable and
    unstable (``analyse``, an independent path through ``LinearisedPlant``). On the chain
    the one loop is the loop; on the spacecraft the attitude loops have the smallest margins
    and the others 30-140 % more, so the common delay meets the worst loop's."""
    loops = case_loops(case)
    worst_delay = worst(margins_of(loops, modes=False))["delay_s"]
    periods = worst_delay / loops.period_s
    for n, stable in ((math.floor(0.9 * periods), True), (math.ceil(1.1 * periods), False)):
        result = analyse(load_scenario(write_case(case, tmp_path, delay_steps=n)), verdict=False)
        assert result is not None and result.stable == stable, (n, result.max_growth_rate_per_s)


class _ScaledLoop:
    """The scenario's controller with one command scaled (an actuator gain on that loop)."""

    def __init__(self, inner, index: int, gain: float) -> None:  # type: ignore[no-untyped-def]
        self.inner, self.index, self.gain = inner, index, gain

    def reset(self) -> None:
        self.inner.reset()

    def __call__(self, t, obs):  # type: ignore[no-untyped-def]
        u = np.array(self.inner(t, obs), dtype=float)
        u[..., self.index] *= self.gain
        return u


def test_a_simulation_diverges_above_the_gain_margin_and_not_below(tmp_path: Path) -> None:
    """The planar Fig. 9 spacecraft (2 segments), its x command scaled by 1.1x its gain
    margin: the simulation diverges within 0.4 s (the loop closes at the Nyquist frequency,
    growth ~180 1/s); at 0.9x it runs to the end, its x force after 0.2 s below its peak during the ramps."""
    case = "planar-force_wbc"
    path = write_case(case, tmp_path, horizon_s=0.4)
    text = path.read_text()
    for old, new in QUICK_RAMPS.items():
        text = text.replace(old, new)
    path.write_text(text)
    scenario = load_scenario(path)
    m = loop_margins(case_loops(case), 0, modes=False)
    assert m.gain_factor is not None
    outcomes = {}
    for factor in (0.9, 1.1):
        controller = _ScaledLoop(scenario.make_controller(), 0, factor * m.gain_factor)
        traj = run_scenario(scenario, controller=controller, allow_divergence=True)
        outcomes[factor] = traj
    assert outcomes[1.1].diverged
    stable = outcomes[0.9]
    assert not stable.diverged
    t, x_force = stable.time_s[:-1], np.abs(stable.command[:, 0])  # command k is held over [t_k, t_k+1)
    assert x_force[t >= 0.2].max() <= x_force[t < 0.2].max()  # nothing grows once the ramps are done


@pytest.mark.slow
def test_a_simulation_grows_at_the_predicted_rate_past_the_delay_margin(tmp_path: Path) -> None:
    """The planar spacecraft with a small attitude step, flown with a computation delay of
    floor(0.9 x) and ceil(1.1 x) its worst (attitude) loop's delay margin: the bus attitude's
    oscillation shrinks below the margin and grows past it, by exp(sigma 7 s) between the
    windows 4-7 s and 11-14 s to 5 %, sigma the eigen-analysis's growth rate."""
    case = "planar-force_wbc"
    loops = case_loops(case)
    periods = worst(margins_of(loops, modes=False))["delay_s"] / loops.period_s
    ratios, rates = {}, {}
    for n in (math.floor(0.9 * periods), math.ceil(1.1 * periods)):
        path = write_case(case, tmp_path, horizon_s=14.0, delay_steps=n)
        step = '[reference.theta]\ntype = "ramp"\namplitude = 0.05\nstart_s = 0.0\nduration_s = 1.0\n\n[expect]'
        path.write_text(path.read_text().replace("[expect]", step))
        scenario = load_scenario(path)
        rates[n] = analyse(scenario, verdict=False).max_growth_rate_per_s  # type: ignore[union-attr]
        traj = run_scenario(scenario, allow_divergence=True)
        error = traj.position[:, 2] - traj.reference[:, 2]
        t = traj.time_s
        early, late = np.ptp(error[(t >= 4) & (t < 7)]), np.ptp(error[(t >= 11) & (t < 14)])
        ratios[n] = late / early
    low, high = sorted(ratios)
    assert ratios[low] < 1.0 < ratios[high]
    assert rates[high] > 0.01
    assert ratios[high] == pytest.approx(math.exp(7.0 * rates[high]), rel=0.05)


# --- the 1-D chain against an independent transfer function --------------------------------


def _chain_return_ratio(theta: np.ndarray, case: str) -> np.ndarray:
    """L(e^(j theta)) of the chain m0 - k1 - m1 - k2 - m2 pushed at m0, from the paper's
    model alone: the ZOH discretisation by a matrix exponential, the measurements (x0, the
    force applied over the last period, the interface force k1 (x0 - x1)) as transfer
    functions, and the controller's own linear form as U = (C z (zI - A)^-1 B + D) Y."""
    scenario = case_scenario(case)
    plant = scenario.plant
    m = [plant.actuator_mass_kg, *plant.masses_kg]
    k1, k2 = plant.stiffnesses_n_per_m
    K = np.array([[k1, -k1, 0.0], [-k1, k1 + k2, -k2], [0.0, -k2, k2]])
    Ac = np.zeros((6, 6))
    Ac[:3, 3:] = np.eye(3)
    Ac[3:, :3] = -K / np.array(m)[:, None]
    Bc = np.zeros((6, 1))
    Bc[3, 0] = 1.0 / m[0]
    T = scenario.simulation.control_period_s
    big = sla.expm(np.block([[Ac, Bc], [np.zeros((1, 7))]]) * T)
    Ad, Bd = big[:6, :6], big[:6, 6:]
    form = case_loops(case).form
    out = np.empty(theta.size, dtype=complex)
    h = np.array([[1.0, 0, 0, 0, 0, 0], [k1, -k1, 0, 0, 0, 0]])  # x0 and the interface force
    nc = form.A.shape[0]
    for chunk in np.array_split(np.arange(theta.size), max(1, theta.size // 20_000)):
        z = np.exp(1j * theta[chunk])[:, None, None]  # (N, 1, 1): one dense solve per frequency
        x = np.linalg.solve(z * np.eye(6) - Ad, np.broadcast_to(Bd, (chunk.size, 6, 1)))
        y = np.concatenate([h[:1] @ x, 1.0 / z, h[1:] @ x], axis=1)  # (N, 3, 1): applied = last command
        # the controller: U = (C z (zI - A)^-1 B + D) Y
        xi = np.linalg.solve(z * np.eye(nc) - form.A, np.broadcast_to(form.B, (chunk.size, *form.B.shape)))
        ctrl = z * (form.C @ xi) + form.D
        out[chunk] = -(ctrl @ y)[:, 0, 0]
    return out


def _brute_margins(theta: np.ndarray, L: np.ndarray, T: float) -> dict[str, float]:
    """Gain, phase, delay and modulus margins read off a dense grid by linear interpolation."""
    mag, out = np.abs(L), {}
    cross = np.flatnonzero(np.sign(mag[:-1] - 1) != np.sign(mag[1:] - 1))
    pms, delays = [], []
    for j in cross:
        f = (1 - mag[j]) / (mag[j + 1] - mag[j])
        th = theta[j] + f * (theta[j + 1] - theta[j])
        ph = np.angle(L[j] + f * (L[j + 1] - L[j]))
        pms.append(((math.degrees(ph) + 360.0) % 360.0) - 180.0)
        delays.append(((ph + math.pi) % (2 * math.pi)) * T / th)
    gains = []
    for j in np.flatnonzero(np.sign(L.imag[:-1]) != np.sign(L.imag[1:])):
        f = -L.imag[j] / (L.imag[j + 1] - L.imag[j])
        value = L[j] + f * (L[j + 1] - L[j])
        if value.real < 0 and abs(L[j]) < 1e3:
            gains.append(1 / abs(value.real))
    out["gain"] = min(g for g in gains if g > 1)
    out["phase"] = min(pms, key=abs)
    out["delay"] = min(delays)
    out["modulus"] = -20 * math.log10(np.abs(1 + L).min())
    return out


@pytest.mark.parametrize("case", ["chain-force_wbc", "chain-rigid_pd"])
def test_the_chain_margins_match_an_independent_transfer_function(case: str) -> None:
    """The chain's one loop: the four margins from the FD linearisation of MuJoCo equal those
    of the closed-form ZOH model read off a 200 000-point grid, one dense solve per frequency
    (a transfer function's polynomials lose the double poles at z = 1 to cancellation);
    interpolation error ~1e-5 relative, RK4 at 5 ms against the exponential ~1e-9."""
    loops = case_loops(case)
    m = loop_margins(loops, 0)
    theta = np.geomspace(2 * math.pi * 1e-3 * loops.period_s, math.pi, 200_000)
    ref = _brute_margins(theta, _chain_return_ratio(theta, case), loops.period_s)
    assert m.gain_factor == pytest.approx(ref["gain"], rel=1e-3)
    assert m.phase_deg == pytest.approx(ref["phase"], abs=0.05)
    assert m.delay_s == pytest.approx(ref["delay"], rel=1e-3)
    assert m.modulus_db == pytest.approx(ref["modulus"], abs=0.01)
    # the chain's two flexible modes (undamped, so |L| peaks without bound): phase-stabilised,
    # at the free chain's frequencies (M^-1 K of the three masses)
    plant = case_scenario(case).plant
    masses = np.array([plant.actuator_mass_kg, *plant.masses_kg])
    k1, k2 = plant.stiffnesses_n_per_m
    stiffness = np.array([[k1, -k1, 0.0], [-k1, k1 + k2, -k2], [0.0, -k2, k2]])
    w2 = np.sort(np.linalg.eigvals(stiffness / masses[:, None]).real)[1:]
    assert [mode.stabilised for mode in m.modes] == ["phase", "phase"]
    assert [mode.frequency_hz for mode in m.modes] == pytest.approx(np.sqrt(w2) / (2 * math.pi), rel=1e-4)


def test_worst_picks_the_smallest_margin_of_every_kind() -> None:
    margins = margins_of(case_loops("planar-force_wbc"), modes=False)
    w = worst(margins)
    assert w["delay_s"] == min(m.delay_s for m in margins.values())
    assert w["modulus_db"] == max(m.modulus_db for m in margins.values())
    assert margins[w["gain_db_loop"]].gain_db == w["gain_db"]


@pytest.mark.parametrize("case", ["chain-rigid_pd", "six-force_wbc"])
def test_the_residue_sum_equals_the_triangular_solve(case: str) -> None:
    """The fast path (defective blocks at z = 1 and 0 split off, the rest summed over its
    residues) against a triangular solve of the whole Schur form, at frequencies it was not
    checked at, to 1e-8 of |L| (or absolute below 1)."""
    loops = case_loops(case)
    for i in range(len(loops.names)):
        response = Response(*loops.broken(i))
        assert response.modal is not None
        theta = np.geomspace(2 * math.pi * 1e-3 * loops.period_s, math.pi, 97)
        fast = response.many(theta)
        slow = np.array([response._solve(float(th)) for th in theta])
        assert np.all(np.abs(fast - slow) <= 1e-8 * np.maximum(np.abs(slow), 1.0))
