"""The report's verdicts on the paper's claims, on hand-made results."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.metrics import PointMetrics, Tracking
from wbc_mujoco.analysis.settling import run_settling
from wbc_mujoco.analysis.stability import StabilityResult
from wbc_mujoco.config.claims import PaperClaim
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.plants.chain.metrics import ChainMetrics
from wbc_mujoco.plants.planar.metrics import AttitudeMetrics, SpacecraftMetrics
from wbc_mujoco.studies.report import verdicts


def _stability(growth: float) -> StabilityResult:
    return StabilityResult(
        period_s=1e-3,
        eigenvalues=np.zeros(1),
        invariants=0,
        max_growth_rate_per_s=growth,
        stable=growth < 1e-6,
        least_damped=(),
    )


def _point(error: float, settling: float | None) -> PointMetrics:
    return PointMetrics(final_error=error, settling_time_s=settling, overshoot_pct=1.0, residual=0.0)


def _settling(points: dict[str, PointMetrics]):  # type: ignore[no-untyped-def]
    """The run's settling of hand-made points (a 40 s run, a 1 m move)."""
    times = [p.settling_time_s for p in points.values()]
    return run_settling(times, band_m=0.02, band_rad=None, time_s=np.array([0.0, 40.0]))


def _spacecraft(points: dict[str, PointMetrics], attitude_rad: float) -> SpacecraftMetrics:
    return SpacecraftMetrics(
        points=points,
        attitude=AttitudeMetrics(attitude_rad, abs(attitude_rad), 0.0, None, None),
        force_peak_n=1.0,
        force_impulse_ns=1.0,
        torque_peak_nm=0.0,
        torque_impulse_nms=0.0,
        energy_final_j=0.0,
        tracking=Tracking(0.0, 0.0, 0.0),
        settling=_settling(points),
    )


def _chain(points: dict[str, PointMetrics]) -> ChainMetrics:
    return ChainMetrics(
        points,
        dict.fromkeys(points),
        f0_impulse_ns=0.0,
        f0_peak_n=1.0,
        f0_abs_impulse_ns=1.0,
        force_peak_n=1.0,
        force_impulse_ns=1.0,
        energy_final_j=0.0,
        energy_peak_j=1.0,
        settling=_settling(points),
    )


def test_claims_hold_or_not_from_the_numbers() -> None:
    sc = load_scenario(SCENARIOS / "fig09_xy_translation.toml")
    good = {"bus": _point(1e-9, 3.0), "tip_left": _point(2e-3, 3.2), "tip_right": _point(2e-3, 3.1)}
    assert all(v.holds for v in verdicts(sc, _spacecraft(good, -1.6e-3), _stability(-1e-3), diverged=False))
    slow = _spacecraft({**good, "tip_right": _point(2e-3, 6.0)}, -1.6e-3)
    by_claim = {v.claim: v.holds for v in verdicts(sc, slow, _stability(-1e-3), diverged=False)}
    assert by_claim == {"stable": True, "settles at target": True, "furthest points settle within": False}
    far = _spacecraft({**good, "tip_left": _point(0.03, None)}, -1.6e-3)
    by_claim = {v.claim: v.holds for v in verdicts(sc, far, _stability(0.2), diverged=True)}
    assert not any(by_claim.values())


def test_a_claim_of_instability_holds_when_we_find_it() -> None:
    sc = load_scenario(SCENARIOS / "fig03_pid_subcontroller_m0_50.toml")
    assert sc.paper.stable is False
    points = _chain({"actuator": _point(40.0, None), "m1": _point(30.0, None), "m2": _point(20.0, None)})
    (v,) = verdicts(sc, points, _stability(1.1), diverged=True)
    assert v.holds
    sc = dataclasses.replace(sc, paper=PaperClaim(stable=True))
    (v,) = verdicts(sc, points, _stability(1.1), diverged=True)
    assert not v.holds


def test_families_are_in_numeric_order() -> None:
    from wbc_mujoco.studies.report import natural_key

    ids = ["fig05_force_wbc_k0_100", "fig05_force_wbc_k0_50", "fig06_force_wbc_m0_100", "fig06_force_wbc_m0_20"]
    ordered = sorted(ids, key=natural_key)
    assert ordered == [
        "fig05_force_wbc_k0_50",
        "fig05_force_wbc_k0_100",
        "fig06_force_wbc_m0_20",
        "fig06_force_wbc_m0_100",
    ]


def _row(name: str, metrics, growth: float, diverged_at: float | None = None):  # type: ignore[no-untyped-def]
    from wbc_mujoco.studies.report import Row

    sc = load_scenario(SCENARIOS / f"{name}.toml")
    st = _stability(growth)
    why = "energy balance broken [energy]" if diverged_at is not None else ""
    return Row(sc, metrics, st, diverged_at, why, 0.1, verdicts(sc, metrics, st, diverged_at is not None))


def test_a_diverged_run_shows_when_and_why_not_numbers() -> None:
    from wbc_mujoco.studies.report import render

    row = _row("fig03_pid_subcontroller_m0_5", None, 0.9, diverged_at=7.7)
    text = render([row], {})
    line = next(x for x in text.splitlines() if x.startswith("| fig03_pid_subcontroller_m0_5"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert "diverged at 7.7 s" in cells[2] and cells[3:7] == ["-", "-", "-", "-"]
    assert "diverged at 7.7 s: energy balance broken [energy] (no metrics)" in text
    assert "Thresholds" not in text and "Force WBC" not in text and "Moment axis" not in text  # none of theirs here


def test_the_claims_column_says_what_was_checked() -> None:
    from wbc_mujoco.studies.report_render import claims_cell

    good = {"bus": _point(2e-9, 3.2), "tip_left": _point(0.087, None), "tip_right": _point(0.087, None)}
    row = _row("fig14_asymmetric_1_bus_axis", _spacecraft(good, 0.07), -1e-4)
    assert claims_cell(row) == "holds (stable)"  # only stability is claimed there: 87 mm tips are not "holding"
    row = _row("fig09_xy_translation", _spacecraft(good, 0.07), -1e-4)
    assert claims_cell(row).startswith("**does not hold** (settles at target, furthest points settle within")


@pytest.mark.slow
def test_report_command_logs_each_case_and_agrees_with_its_json(tmp_path: Path) -> None:
    """On a non-terminal: one line per case on stderr, in numeric order. The Markdown and the
    JSON say the same: a diverged run has null metrics and no numbers in the table."""
    import json
    import os
    import re
    import subprocess
    import sys

    folder = tmp_path / "cases"
    folder.mkdir()
    for name in ("fig05_force_wbc_k0_100", "fig05_force_wbc_k0_50", "fig03_pid_subcontroller_m0_5"):
        text = (SCENARIOS / f"{name}.toml").read_text()
        (folder / f"{name}.toml").write_text(re.sub(r"(?m)^horizon_s = .*$", "horizon_s = 10.0", text))
    out = tmp_path / "r" / "report.md"
    result = subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", "report", "--scenarios", str(folder), "--out", str(out)]
        + ["--no-figures"],
        capture_output=True,
        text=True,
        env={**os.environ, "MUJOCO_GL": "disable"},
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    lines = [x for x in result.stderr.splitlines() if x.startswith("report [")]
    assert [x.split()[2].rstrip(":") for x in lines] == [
        "fig03_pid_subcontroller_m0_5",
        "fig05_force_wbc_k0_50",
        "fig05_force_wbc_k0_100",
    ]
    assert "diverged at" in lines[0]
    data = json.loads(out.with_suffix(".json").read_text())
    by_id = {s["scenario"]: s for s in data["scenarios"]}
    assert by_id["fig03_pid_subcontroller_m0_5"]["metrics"] is None
    assert by_id["fig03_pid_subcontroller_m0_5"]["verdict"] == "unstable"
    md = out.read_text()
    assert md.index("| fig05_force_wbc_k0_50 ") < md.index("| fig05_force_wbc_k0_100 ")
    for sid, entry in by_id.items():
        if entry["metrics"] is None:
            continue
        worst = max(v["final_error_m"] for v in entry["metrics"].values() if isinstance(v, dict))
        line = next(x for x in md.splitlines() if x.startswith(f"| {sid} "))
        assert line.split("|")[4].strip() == f"{worst * 1e3:.3g}"  # the table's final error is the JSON's
        settled = entry["metrics"]["settling_time_s"]  # null: not settled within the 10 s (the dwell is 1 s)
        assert line.split("|")[5].strip() == ("never" if settled is None else f"{settled:.3g}")
    assert "## Thresholds" not in md  # the thresholds live in fig03_..._m0_1 and fig05_..._k0_10, not here
    assert "Force WBC" in md and "Moment axis" not in md
