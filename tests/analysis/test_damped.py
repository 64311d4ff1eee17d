"""The modes the controller damps: a mode the bus cannot see keeps its growth rate whatever the
gains, the one tune optimises moves with them; the horizon warning against the prediction."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from user_spacecraft import UNCAPPED, write_sat120

from wbc_mujoco.analysis.damped import SETTLING_DECADES, least_damped_controlled, predicted_settling_s
from wbc_mujoco.analysis.sanity import settling_warning
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.analysis.tune import loop_gains, with_gains
from wbc_mujoco.config.scenario import Scenario, load_scenario


@pytest.fixture(scope="module")
def damped_sat(tmp_path_factory: pytest.TempPathFactory) -> Scenario:
    path = tmp_path_factory.mktemp("sat") / "sat.toml"
    return load_scenario(write_sat120(path, controller="kt_nm_per_rad = 700.0", horizon_s=10.0))


def _nearest(modes, frequency_hz: float):  # type: ignore[no-untyped-def]
    return min(modes, key=lambda m: abs(m.frequency_hz - frequency_hz))


def test_a_mode_the_bus_cannot_see_keeps_its_rate_when_every_gain_doubles(damped_sat: Scenario) -> None:
    """The symmetric panel mode loads the bus with equal and opposite forces, so no gain can
    touch it: doubling k0x, k0y and kt leaves its growth rate to the analysis's stated error
    (1e-7 1/s here; 1e-6 allowed). The least-damped mode the controller damps must move by
    more than 1 % under the same change."""
    result = analyse(damped_sat)
    assert result is not None
    unseen = [m for m in result.least_damped if m.bus_sees is False]
    assert unseen
    gains = loop_gains(damped_sat)
    assert gains is not None
    doubled = with_gains(damped_sat, {k: 2 * v for k, v in gains.items()})
    again = analyse(doubled, verdict=False)
    assert again is not None
    for mode in unseen:
        twin = _nearest(again.live_modes(), mode.frequency_hz)
        assert twin.growth_rate_per_s == pytest.approx(mode.growth_rate_per_s, abs=1e-6)
    controlled = least_damped_controlled(damped_sat)
    assert controlled is not None and controlled.growth_rate_per_s < 0
    assert all(abs(controlled.eigenvalue - m.eigenvalue) > 1e-9 for m in unseen)
    after = least_damped_controlled(doubled)
    assert after is not None
    assert abs(after.growth_rate_per_s - controlled.growth_rate_per_s) > 0.01 * abs(controlled.growth_rate_per_s)


def test_the_horizon_warning_fires_below_the_predicted_settling_only(damped_sat: Scenario) -> None:
    """ln 50 / |sigma|: the e-foldings from the full move down to the 2 % band."""
    mode = least_damped_controlled(damped_sat)
    assert mode is not None
    predicted = predicted_settling_s(mode)
    assert predicted == pytest.approx(math.log(50.0) / -mode.growth_rate_per_s, rel=1e-12)
    assert SETTLING_DECADES == pytest.approx(3.912, abs=1e-3)
    period = damped_sat.simulation.control_period_s
    for factor, warned in ((0.8, True), (1.25, False)):
        horizon = round(factor * predicted / period) * period
        case = dataclasses.replace(damped_sat, horizon_s=max(horizon, damped_sat.reference.end_s + period))
        lines = [w.line() for w in settling_warning(case)]
        assert bool(lines) == warned, (factor, predicted, lines)
        if warned:
            assert lines[0].startswith("horizon_s: ") and f"{predicted:.3g} s" in lines[0]


def test_no_prediction_for_a_loop_that_does_not_decay(tmp_path: Path) -> None:
    """Table 1's bandwidths on this plant, no panel cap: an unstable attitude loop (its 0.93 Hz
    mode moves the bus by 21 % of its energy): the least-damped controlled mode grows, so
    there is no settling to predict and no horizon warning (the verdict says why)."""
    scenario = load_scenario(write_sat120(tmp_path / "sat.toml", horizon_s=5.0, controller=UNCAPPED))
    mode = least_damped_controlled(scenario)
    assert mode is not None and mode.growth_rate_per_s > 0
    assert predicted_settling_s(mode) == math.inf and predicted_settling_s(None) == math.inf
    assert settling_warning(scenario) == []
