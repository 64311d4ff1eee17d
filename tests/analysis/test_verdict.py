"""The three-way verdict: each growth rate against its stated error, on cases whose answer is
known in closed form (an undamped and a damped oscillator under RK4) and on the chains."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.analysis.modes import Mode
from wbc_mujoco.analysis.stability import analyse, close_loop
from wbc_mujoco.analysis.verdict import MARGINAL, STABLE, UNSTABLE, LoopMatrix, classify, judge
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.sensing.observation import Observation

MASS_KG, SPRING_N_PER_M = 1.0, 100.0  # w = 10 rad/s
OSCILLATOR = f"""<mujoco><option integrator="RK4" gravity="0 0 0"/>
<worldbody><body name="m"><joint name="x" type="slide" axis="1 0 0" stiffness="{SPRING_N_PER_M}"/><site name="s"/>
<inertial pos="0 0 0" mass="{MASS_KG}" diaginertia="1e-6 1e-6 1e-6"/></body></worldbody>
<actuator><motor name="u" joint="x"/></actuator>
<sensor><framepos name="p" objtype="site" objname="s"/><actuatorfrc name="f" actuator="u"/></sensor></mujoco>"""


def _read(sensordata: np.ndarray) -> Observation:
    zero = np.zeros((sensordata.shape[0], 1))
    return Observation(sensordata[:, 0:1], sensordata[:, 3:4], zero, None, zero)


def _loop(dt: float, kd: float, fd_step: float = 1e-6) -> LoopMatrix:
    """The oscillator under u = -Kd (x_k - x_(k-1)) / dt (no P term: the spring is the plant's)."""
    model = mujoco.MjModel.from_xml_string(OSCILLATOR)
    model.opt.timestep = dt
    plant = LinearisedPlant(model, _read, Layout(1), np.zeros(1), np.zeros(1), fd_step=fd_step)
    A = np.array([[0.0, 0.0], [1.0, 0.0]])
    B = np.zeros((2, 3))
    B[0, 0] = 1.0
    C = np.array([[0.0, kd / dt]])
    D = np.zeros((1, 3))
    D[0, 0] = -kd / dt
    phi, gamma, h = plant.jacobians()
    form = LinearForm(A, B, C, D)
    return LoopMatrix(close_loop(phi, gamma, h, form.A, form.B, form.C, form.D), dt, h)


def _judge(dt: float, kd: float):  # type: ignore[no-untyped-def]
    nominal = _loop(dt, kd)
    return judge(nominal, nominal, _loop(dt, kd, fd_step=1e-5), _loop(dt / 2, kd))


def test_an_undamped_oscillator_is_marginal() -> None:
    """No damping: the continuous mode sits on |z| = 1; RK4 alone damps it at
    ln|R(i w h)| / h ~ -(w h)^6 / (144 h) = -6.9e-7 1/s (w = 10 rad/s, h = 10 ms), which the
    old rule called stable. Halving the step divides that by 32, so its stated error covers it."""
    result = _judge(0.01, kd=0.0)
    top = result.least_damped[0]
    assert top.growth_rate_per_s == pytest.approx(-((10.0 * 0.01) ** 6) / (144 * 0.01), rel=0.05)
    assert result.stable  # the documented flag (docs/numerics.md), unchanged: no growth above 1e-6 1/s
    assert result.verdict == MARGINAL
    assert result.marginal[0].frequency_hz == pytest.approx(10.0 / (2 * np.pi), rel=1e-3)
    assert result.marginal[0].bus_sees  # the position sensor sees it
    assert abs(top.growth_rate_per_s) <= top.growth_rate_error_per_s  # type: ignore[operator]


def test_a_damped_oscillator_is_stable_and_a_pumped_one_unstable() -> None:
    """Kd = 2 N s/m: sigma ~ -Kd / (2 m) = -1 1/s, far outside its error; Kd < 0 pumps energy."""
    damped = _judge(0.01, kd=2.0)
    assert damped.verdict == STABLE
    assert damped.max_growth_rate_per_s == pytest.approx(-1.0, rel=0.05)
    assert damped.growth_rate_error_per_s < 0.05  # first order in the step: ~ Kd dt
    assert _judge(0.01, kd=-2.0).verdict == UNSTABLE


def _mode(growth: float, error: float) -> Mode:
    return Mode(complex(np.exp(growth * 1e-3)), growth, 1.0, None, growth_rate_error_per_s=error)


def test_classify_each_growth_rate_against_its_own_error() -> None:
    assert classify([_mode(-1e-3, 1e-5), _mode(-0.5, 1e-3)]) == STABLE
    assert classify([_mode(-1e-7, 5e-7), _mode(-0.5, 1e-3)]) == MARGINAL
    assert classify([_mode(2e-7, 5e-7)]) == MARGINAL  # growing by less than the analysis can tell
    assert classify([_mode(2e-3, 5e-4), _mode(-1e-7, 5e-7)]) == UNSTABLE
    with pytest.raises(ValueError, match="growth_rate_error_per_s"):
        classify([Mode(1.0 + 0j, 0.0, 0.0, None)])


@pytest.mark.parametrize(
    ("name", "verdict"),
    [
        ("fig05_force_wbc_k0_200", UNSTABLE),  # +0.046 1/s
        ("fig07_force_wbc_components_no_f0", STABLE),  # -1.9e-5 +- 1e-6: slow but damped by the loop
        ("fig01_ideal_actuator", STABLE),
        ("fig03_pid_subcontroller_m0_2", STABLE),
        ("fig03_pid_subcontroller_m0_5", UNSTABLE),
    ],
)
def test_chain_verdicts(name: str, verdict: str) -> None:
    result = analyse(load_scenario(SCENARIOS / f"{name}.toml"))
    assert result.verdict == verdict
    top = result.least_damped[0]
    assert top.growth_rate_error_per_s < 0.1 * abs(top.growth_rate_per_s)  # every chain is far from marginal
