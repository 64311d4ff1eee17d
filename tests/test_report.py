"""The report's verdicts on the paper's claims, on hand-made results."""

from __future__ import annotations

import dataclasses

import numpy as np
from conftest import SCENARIOS

from wbc_mujoco.report import verdicts
from wbc_mujoco.scenario import PaperClaim, load_scenario
from wbc_mujoco.stability import StabilityResult


def _stability(growth: float) -> StabilityResult:
    return StabilityResult(
        period_s=1e-3,
        eigenvalues=np.zeros(1),
        invariants=0,
        max_growth_rate_per_s=growth,
        stable=growth < 1e-6,
        least_damped=(),
    )


def _point(error: float, settling: float | None) -> dict:
    return {"final_error_m": error, "settling_time_s": settling, "overshoot_pct": 1.0, "residual_m": 0.0}


def test_claims_hold_or_not_from_the_numbers() -> None:
    sc = load_scenario(SCENARIOS / "fig09_xy_translation.toml")
    good = {
        "bus": _point(1e-9, 3.0),
        "tip_left": _point(2e-3, 3.2),
        "tip_right": _point(2e-3, 3.1),
        "attitude": {"final_error_rad": -1.6e-3},
    }
    assert all(v.holds for v in verdicts(sc, good, _stability(-1e-3), diverged=False))
    slow = {**good, "tip_right": _point(2e-3, 6.0)}
    by_claim = {v.claim: v.holds for v in verdicts(sc, slow, _stability(-1e-3), diverged=False)}
    assert by_claim == {"stable": True, "settles at target": True, "furthest points settle within": False}
    far = {**good, "tip_left": _point(0.03, None)}
    by_claim = {v.claim: v.holds for v in verdicts(sc, far, _stability(0.2), diverged=True)}
    assert not any(by_claim.values())


def test_a_claim_of_instability_holds_when_we_find_it() -> None:
    sc = load_scenario(SCENARIOS / "fig03_pid_subcontroller_m0_50.toml")
    assert sc.paper.stable is False
    points = {"actuator": _point(40.0, None), "m1": _point(30.0, None), "m2": _point(20.0, None)}
    (v,) = verdicts(sc, points, _stability(1.1), diverged=True)
    assert v.holds
    sc = dataclasses.replace(sc, paper=PaperClaim(stable=True))
    (v,) = verdicts(sc, points, _stability(1.1), diverged=True)
    assert not v.holds
