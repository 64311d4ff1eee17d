"""The paper-trend claims of docs/paper_cases.md, each with a test of its own: Fig. 5's rise time and
overshoot against k0 and the force-WBC k0 threshold, Fig. 6's m0 trend, and the final
rotations of Figs. 14/15 explained by the thrust's moment about the mass centre."""

from __future__ import annotations

import dataclasses
import math

import chain_reference as ref
import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.analysis.verdict import STABLE, UNSTABLE
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.plants.chain.metrics import ChainMetrics, chain_metrics
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.studies.report import threshold

CHAIN_HORIZON_S = 40.0  # every stable force-WBC chain has settled by 28 s (m0 = 100 kg)


def _chain(name: str) -> ChainMetrics:
    scenario = dataclasses.replace(load_scenario(SCENARIOS / f"{name}.toml"), horizon_s=CHAIN_HORIZON_S)
    return chain_metrics(run_scenario(scenario))


def _increasing(values: list[float]) -> bool:
    return all(a < b for a, b in zip(values, values[1:], strict=False))


@pytest.mark.slow
def test_fig5_k0_trades_rise_time_against_overshoot() -> None:
    """k0 = 10, 50, 100 N/m: the actuator rises faster, the far mass overshoots more, and the
    chain settles sooner as the notional spring stiffens (Sec. 2.2)."""
    runs = [_chain(f"fig05_force_wbc_k0_{k0}") for k0 in (10, 50, 100)]
    rise = [m.rise_time_s["actuator"] for m in runs]
    overshoot = [m.points["m2"].overshoot_pct for m in runs]
    settling = [m.settling_time_s for m in runs]
    assert _increasing([-r for r in rise])  # type: ignore[operator]
    assert _increasing(overshoot)  # type: ignore[arg-type]
    assert _increasing([-s for s in settling])  # type: ignore[operator]


def test_fig5_force_wbc_k0_threshold_is_the_continuous_models() -> None:
    """The report's bisection on the discrete analysis (5 ms) against the continuous numpy
    model of Eqs. 9-11 bisected on its own (Zc = 0.5 sqrt(k0 m0), Z0 = sqrt(k1 m1)): within
    0.5 % (the discrete loop's first-order error at 5 ms; they are 182.6 and 182.9 N/m). The
    scenario files on either side agree: k0 = 100 decays, 200 and 500 grow."""
    base = load_scenario(SCENARIOS / "fig05_force_wbc_k0_10.toml")
    found = threshold(lambda k0: apply_parameters(base, {"controller.k0_n_per_m": k0}), 10.0, 500.0)
    m0, z0 = base.plant.actuator_mass_kg, math.sqrt(10.0)  # type: ignore[union-attr]
    lo, hi = 10.0, 500.0
    for _ in range(50):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if ref.max_growth(ref.force_wbc(m0, mid, 0.5 * math.sqrt(mid * m0), z0)) < 0 else (lo, mid)
    assert found == pytest.approx(lo, rel=0.005)
    assert 100.0 < found < 200.0
    verdicts = {
        k0: analyse(load_scenario(SCENARIOS / f"fig05_force_wbc_k0_{k0}.toml")).verdict for k0 in (100, 200, 500)
    }  # type: ignore[union-attr]
    assert verdicts == {100: STABLE, 200: UNSTABLE, 500: UNSTABLE}


@pytest.mark.slow
def test_fig6_more_actuator_mass_more_delay_no_instability() -> None:
    """m0 = 1 ... 100 kg (k0 = 50 N/m): every loop decays (by more than its stated error),
    every point settles, and from 5 kg on the actuator's rise time grows with m0. (At 1 kg
    it is longer than at 5 kg: docs/paper_cases.md says so; the paper's claim is about heavy actuators.)"""
    masses = (1, 5, 10, 20, 100)
    runs = [_chain(f"fig06_force_wbc_m0_{m}") for m in masses]
    rise = [m.rise_time_s["actuator"] for m in runs]
    assert _increasing(rise[1:])  # type: ignore[arg-type]
    assert rise[0] > rise[1]  # type: ignore[operator]
    for m0, m in zip(masses, runs, strict=True):
        assert analyse(load_scenario(SCENARIOS / f"fig06_force_wbc_m0_{m0}.toml")).verdict == STABLE  # type: ignore[union-attr]
        assert m.settling_time_s is not None and m.settling_time_s < CHAIN_HORIZON_S


def _rotation_budget(scenario: Scenario) -> dict[str, float]:
    """The final attitude error and the integrals that explain it, from a run's own records."""
    traj = run_scenario(scenario)
    model = scenario.plant_kind.compile(scenario.plant, scenario.simulation)
    masses = np.array([model.body(name).mass[0] for name in traj.meta["mass_names"]])
    m0 = scenario.plant.bus.mass_kg  # type: ignore[union-attr]
    bus, xy = traj.truth["bus_qpos"][:, :2], traj.truth["mass_xy"]
    arm = bus - (m0 * bus + np.einsum("i,kij->kj", masses, xy)) / (m0 + masses.sum())  # p_bus - p_com
    dt, fc = traj.period_s, traj.command  # command k is held over [t_k, t_(k+1))
    m0_com = traj.interface[:, 2]
    gains = scenario.make_controller().gains  # type: ignore[attr-defined]
    return {
        "dtheta": float(traj.position[-1, 2] - traj.reference[-1, 2]),
        "int_mc": float(fc[:, 2].sum() * dt),
        "int_thrust_moment": float((arm[:-1, 0] * fc[:, 1] - arm[:-1, 1] * fc[:, 0]).sum() * dt),
        "int_m0": float(np.sum(0.5 * (m0_com[1:] + m0_com[:-1])) * dt),
        "zct": gains.zc[2],
        "z0t": gains.z0[2],
    }


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig14_asymmetric_1", "fig15_asymmetric_2"])
def test_figs14_15_final_rotation_is_the_thrusts_moment_about_the_mass_centre(name: str) -> None:
    """At rest the theta loop holds theta - r = -int M_c dt / Zct + int M0 dt / Z0t (Eqs. 13-14),
    and the angular momentum about the system mass centre returns to zero, so
    int M_c dt = -int (p_bus - p_com) x f_c dt: the torque loop integrates M_c, but the thrust's
    own moment about the (offset) mass centre is what the torque had to cancel. Both identities
    hold to 1e-3 (the held thrust's arm moves within each 1 ms period, a first-order quadrature
    of ~1e-4, plus the ringing's angular momentum). The rotation is large (> 10 mrad), and the
    variant that integrates the thrust's moment too (com_torque) leaves a tenth of it or less."""
    base = load_scenario(SCENARIOS / f"{name}.toml")
    b = _rotation_budget(dataclasses.replace(base, horizon_s=20.0))
    assert abs(b["int_mc"] + b["int_thrust_moment"]) <= 1e-3 * abs(b["int_mc"])
    predicted = b["int_thrust_moment"] / b["zct"] + b["int_m0"] / b["z0t"]
    assert b["dtheta"] == pytest.approx(predicted, rel=1e-3)
    assert b["dtheta"] > 0.010
    variant = load_scenario(SCENARIOS / f"{name}_com_torque.toml")
    fixed = _rotation_budget(dataclasses.replace(variant, horizon_s=20.0))
    assert abs(fixed["dtheta"]) < 0.1 * b["dtheta"]
