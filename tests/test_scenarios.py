"""Every scenario file runs headless and shows the physical outcome it states in [expect].

settles      every point ends within the tolerance of its target and settles (2 %), and
             the eigen-analysis says stable;
bus_settles  the bus does; the rest comes to rest as a rigid body, rotated by the final
             attitude error: each tip is off its target by the chord 2 L sin(|dtheta|/2);
vibrates     nothing grows, but a residual vibration outlasts the run: its frequency is that
             of a mode of the analysis (1 %) and its energy decays at twice that mode's rate
             (20 %);
unstable     the analysis finds a growing mode, and the simulated energy grows at twice its
             rate (energy ~ amplitude^2) within 20 %.

Each scenario also runs in the compiled loop (``--engine compiled``): every recorded array
agrees with the Python loop's to 1e-9 of its range (``tests/engines.py``), the divergence
(when, what, why) and MuJoCo's warnings are the same. The Python run is made once per
scenario and shared by both tests (a module-scoped fixture, one scenario at a time).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from baseline import differences
from baseline import load as load_baseline
from conftest import SCENARIOS, run_metrics
from engines import run_differences

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import Scenario, load_scenario, scenario_files
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory

FILES = scenario_files(SCENARIOS)
BASELINE = load_baseline()
ENERGY_LEFT = 1e-4  # of the peak energy: a residual vibration below 1 % of the peak deflection
GROWTH_TOLERANCE = 0.20
CHORD_TOLERANCE = 0.02


def _points(kind: str, metrics: dict) -> list[str]:
    if kind == "chain":
        return [k for k in metrics if isinstance(metrics[k], dict)]
    return [k for k in ("bus", "tip_left", "tip_right") if k in metrics]


def _energy_growth_rate(time_s: np.ndarray, energy: np.ndarray) -> float:
    """Slope of ln E over the second half of the record, halved: an amplitude growth rate."""
    late = time_s >= 0.5 * time_s[-1]
    return 0.5 * float(np.polyfit(time_s[late], np.log(energy[late]), 1)[0])


def _furthest_path(traj) -> np.ndarray:  # type: ignore[no-untyped-def]
    """x of the last chain mass, or of the right tip."""
    if traj.meta["kind"] == "chain":
        return traj.truth["mass_x"][:, -1]
    idx = traj.meta["tips"]["tip_right"]
    return traj.truth["mass_xy"][:, idx, 0].mean(axis=1)


def _marks(path: Path) -> list[pytest.MarkDecorator]:
    return [pytest.mark.slow] if load_scenario(path).kind == "spacecraft" else []


@pytest.fixture(scope="module", params=[pytest.param(p, id=p.stem, marks=_marks(p)) for p in FILES])
def scenario_run(request: pytest.FixtureRequest) -> tuple[Scenario, Trajectory]:
    """A scenario and its run in the Python loop (the reference)."""
    scenario = load_scenario(request.param)
    return scenario, run_scenario(scenario, allow_divergence=True)


def test_compiled_loop_equals_python_loop(scenario_run: tuple[Scenario, Trajectory]) -> None:
    pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")
    scenario, traj = scenario_run
    compiled = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert compiled.meta["engine"] == "compiled", compiled.meta.get("engine_note")
    assert traj.meta["engine"] == "python"
    moved = run_differences(traj, compiled)
    assert not moved, "\n".join(moved)


def test_scenario_outcome(scenario_run: tuple[Scenario, Trajectory]) -> None:
    scenario, traj = scenario_run
    stability = analyse(scenario)
    metrics = run_metrics(traj)
    outcome, tol = scenario.expect.outcome, scenario.expect.target_tolerance_m
    points = _points(scenario.kind, metrics)
    energy = traj.truth["energy_j"]

    # regression guard (not physics): the same numbers as the recorded baseline (tests/baseline.py)
    now = {"metrics": None if traj.diverged else metrics, "stability": stability.as_dict(), "stable": stability.stable}
    moved = differences(BASELINE[scenario.id], json.loads(json.dumps(now)))
    assert not moved, "results moved from tests/data/scenario_baseline.json:\n" + "\n".join(moved[:20])

    if outcome == "unstable":
        assert not stability.stable and stability.max_growth_rate_per_s > 0
        measured = _energy_growth_rate(traj.time_s, energy)
        assert measured == pytest.approx(stability.max_growth_rate_per_s, rel=GROWTH_TOLERANCE)
        return

    assert stability.stable, stability.max_growth_rate_per_s
    assert not traj.diverged, traj.divergence_reason
    if outcome == "vibrates":
        assert energy[-1] > 1e-4 * energy.max()  # the residual vibration stays
        t = traj.time_s
        last = t >= t[-1] - 30.0
        x = _furthest_path(traj)[last]
        y = x - x.mean()
        ups = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
        frequency = 1.0 / np.diff(t[last][ups]).mean()
        mode = min(stability.least_damped, key=lambda m: abs(m.frequency_hz - frequency))
        assert frequency == pytest.approx(mode.frequency_hz, rel=0.01)
        assert _energy_growth_rate(t, energy) == pytest.approx(mode.growth_rate_per_s, rel=GROWTH_TOLERANCE)
        return

    must_reach = points if outcome == "settles" else points[:1]
    for name in must_reach:
        assert metrics[name]["final_error_m"] < tol, name
        assert metrics[name]["settling_time_s"] is not None, name
    assert metrics["energy_final_j"] < ENERGY_LEFT * energy.max()
    if outcome == "bus_settles":
        dtheta = abs(metrics["attitude"]["final_error_rad"])
        bus0 = traj.truth["bus_qpos"][0, :2]
        xy0 = traj.truth["mass_xy"][0]
        for tip, idx in traj.meta["tips"].items():
            lever = float(np.linalg.norm(xy0[idx].mean(axis=0) - bus0))
            chord = 2 * lever * math.sin(dtheta / 2)
            assert metrics[tip]["final_error_m"] == pytest.approx(chord, rel=CHORD_TOLERANCE), tip
            assert metrics[tip]["residual_m"] < tol / 10, tip  # at rest, not vibrating
