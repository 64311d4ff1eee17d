"""Every scenario file runs headless and shows the physical outcome it states in [expect].

settles      every point ends within the tolerance of its target and settles (2 %), and
             the eigen-analysis says stable; and within bounds from the numbers of the
             run itself: each point's final error is its ringing about the target (at most
             3x its residual vibration), a chain's no more than its 2 % band decayed at the
             slowest analysed rate since it settled, and a spacecraft tip's is the chord of
             the final rotation plus that ringing;
bus_settles  the bus does; the rest comes to rest as a rigid body, rotated by the final
             attitude error: each tip is off its target by the chord 2 L sin(|dtheta|/2);
rests        the analysis says stable, the energy left is below the file's bound, and after
             each disturbance every point comes to rest (analysis/rejection.py), wherever
             that is (tests/sim/test_disturbances.py checks where, from Eqs. 9-11);
vibrates     nothing grows, but a residual vibration outlasts the run: its frequency is that
             of a mode of the analysis (1 %) and its energy decays at twice that mode's rate
             (20 %);
unstable     the analysis finds a growing mode, and the simulated energy grows at twice its
             rate (energy ~ amplitude^2) within 20 %.

Each scenario the compiled loop has a form of (``--engine compiled``) is flown in both loops
over its first ``EQUAL_HORIZON_S`` (the whole horizon where the file expects it unstable:
it carries the divergence): every recorded array agrees with the Python loop's to 1e-9 of its range
(``tests/engines.py``), the divergence (when, what, why) and MuJoCo's warnings are the
same. Both loops step one control period at a time through the same operations, so a run
that agrees over the manoeuvre's first seconds (every piece of the loop exercised, the
ramps under way) agrees over any horizon up to round-off; the outcome test then flies the
whole horizon on the compiled loop (``conftest.fastest_engine``), the Python loop where the
compiled one has no form of a piece.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from baseline import differences
from baseline import load as load_baseline
from conftest import SCENARIOS, run_metrics, scenario_analysis, scenario_run
from engines import run_differences

from wbc_mujoco.config.scenario import load_scenario, scenario_files
from wbc_mujoco.sim.compiled import scenario_refusal
from wbc_mujoco.sim.run import run_scenario

FILES = scenario_files(SCENARIOS)
BASELINE = load_baseline()
GROWTH_TOLERANCE = 0.20
CHORD_TOLERANCE = 0.02
ROUND_OFF_M = 1e-12  # 100x the round-off of positions of up to 200 m (4e-14 m): the floor of any error
# |p(T) - target| <= |p(T) - mean| + |mean - target|: the first is at most the residual; the
# second is the controller's rest condition's error, (int f0 dt - momentum) / Z, of the order of
# the ringing's own momentum: allow twice the residual for it.
RINGING_FACTOR = 3.0
# After a point settles its error is inside the 2 % band; it then decays at least as fast as the
# least-damped mode. Up to three modes superposed at the band (chain: 2 masses + actuator).
ENVELOPE_FACTOR = 3.0
EQUAL_HORIZON_S = 5.0  # the engines compared over this much of a manoeuvre (module docstring)
WAVE_BASED = ("WbcSpec",)  # the specs of the controllers (force, PID, ideal WBC) whose rest condition the bounds assume


def _ringing_bound(metrics: dict, name: str) -> float:
    return RINGING_FACTOR * metrics[name]["residual_m"] + ROUND_OFF_M


def _envelope_bound(metrics: dict, name: str, move_m: float, horizon_s: float, growth: float) -> float:
    settled = metrics[name]["settling_time_s"]
    band = 0.02 * move_m
    return max(ROUND_OFF_M, ENVELOPE_FACTOR * band * math.exp(growth * (horizon_s - settled)))


def _tip_chords(traj, dtheta: float) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """Each tip's distance from its rigid target after a rotation dtheta about the bus: 2 L sin(|dtheta|/2)."""
    return {tip: 2 * lever * math.sin(abs(dtheta) / 2) for tip, lever in _tip_levers(traj).items()}


def _compiled_actuators(scenario) -> bool:  # type: ignore[no-untyped-def]
    """The paper's actuators (the ideal motors, or the chain's kinematic actuator), saturated
    motors, or the (saturated) force motors beside a reaction wheel (a set in six DOF); a
    computation delay on the motors alone, the request reported only undelayed and wheel-less;
    body-fixed thrusters (planar or six-DOF, beside a planar wheel, any delay, disturbed or
    not) but for a set the allocator solves by HiGHS."""
    a = getattr(scenario.plant, "actuators", None)
    if a is None or a.ideal:
        return True
    if a.forces == "thrusters":
        drive = scenario.plant_kind.actuator(scenario.plant)
        drive = getattr(drive, "forces", drive)
        wheel_ok = a.torque != "wheel" or scenario.kind == "spacecraft"
        return wheel_ok and drive.allocator.enumerated
    if a.forces != "motors":
        return False
    delayed = bool(scenario.simulation.computation_delay_steps)
    commanded = a.saturation is not None and a.saturation.report == "commanded"
    if a.torque == "wheel":
        return not (commanded or delayed)
    return not (commanded and delayed)


def _ideal_hardware(scenario) -> bool:  # type: ignore[no-untyped-def]
    """The paper's actuators and sensors, one control period per physics step."""
    actuators, sensors = getattr(scenario.plant, "actuators", None), getattr(scenario.plant, "sensors", None)
    return (
        (actuators is None or actuators.ideal)
        and (sensors is None or not sensors.active)
        and scenario.simulation.control_period_steps == 1
    )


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
    if traj.meta["kind"] == "spacecraft6":
        return traj.truth["tip_right"][:, 0]
    idx = traj.meta["tips"]["tip_right"]
    return traj.truth["mass_xy"][:, idx, 0].mean(axis=1)


def _tip_levers(traj) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """Each tip's initial distance from the bus centre (m)."""
    if traj.meta["kind"] == "spacecraft6":
        bus0 = traj.truth["bus_qpos"][0, :3]
        return {tip: float(np.linalg.norm(traj.truth[tip][0] - bus0)) for tip in traj.meta["tips"]}
    bus0, xy0 = traj.truth["bus_qpos"][0, :2], traj.truth["mass_xy"][0]
    return {tip: float(np.linalg.norm(xy0[idx].mean(axis=0) - bus0)) for tip, idx in traj.meta["tips"].items()}


def _marks(path: Path) -> list[pytest.MarkDecorator]:
    """Slow for the spacecraft; one xdist group per scenario, so that its tests share one worker's runs."""
    group = [pytest.mark.xdist_group(path.stem)]
    return group + ([pytest.mark.slow] if load_scenario(path).kind in ("spacecraft", "spacecraft6") else [])


# the controller specs with a compiled form (sim/compiled/controllers.py): the force WBC of
# every kind, the classic WBC (ideal on the chain, PID on the chain and the plane) and the
# rigid PD of every kind with its filters and shaped references, the ORACLE LQR
COMPILED_CONTROLLERS = (
    "ChainForceWbcSpec",
    "PlanarForceWbcSpec",
    "ForceWbc6Spec",
    "IdealWbcSpec",
    "PidWbcSpec",
    "PlanarPidWbcSpec",
    "ChainRigidPdSpec",
    "PlanarRigidPdSpec",
    "RigidPd6Spec",
    "ChainLqrOracleSpec",
    "PlanarLqrOracleSpec",
)


def _compiled_form(scenario) -> bool:  # type: ignore[no-untyped-def]
    """The pieces the compiled loop implements (sim/compiled): the controllers above on the
    chain, the planar or the six-DOF spacecraft with the paper's ideal actuators (any
    control period, any computation delay), saturated motors or a reaction wheel (a set)
    beside the force motors, the thrusters (beside a planar wheel), ideal or
    noisy/sampled/delayed sensors, lattice panels or mounted appendages (hinged, modal,
    beams), disturbed or not. Anything else is refused by name and runs in Python."""
    known = type(scenario.controller).__name__ in COMPILED_CONTROLLERS
    return known and _compiled_actuators(scenario)


@pytest.mark.slow
def test_every_shipped_scenario_has_a_compiled_form() -> None:
    """No shipped scenario is refused by the compiled loop (the thrusters and the six-DOF
    rigid PD were the last): each runs compiled by default, and the test below flies it
    both ways; a refusal is still tested, on pieces made for it (tests/sim/test_compiled.py,
    tests/cli/test_engine_default.py)."""
    pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")
    refused = {path.stem: scenario_refusal(load_scenario(path)) for path in FILES}
    assert not {k: v for k, v in refused.items() if v is not None}


@pytest.mark.parametrize("path", [pytest.param(p, id=p.stem, marks=_marks(p)) for p in FILES])
@pytest.mark.slow
def test_compiled_loop_equals_python_loop(path: Path) -> None:
    """Every scenario the compiled loop can run gives the Python loop's run (engines.py's
    bound); a scenario it refuses must be one with a piece it has no compiled form of."""
    pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")
    scenario = load_scenario(path)
    reason = scenario_refusal(scenario)  # asked first: a refused run would fall back to a whole Python run
    if reason is not None:
        assert not _compiled_form(scenario), reason
        pytest.skip(f"no compiled form: {reason}")
    if scenario.expect.outcome != "unstable":
        scenario = dataclasses.replace(scenario, horizon_s=min(scenario.horizon_s, EQUAL_HORIZON_S))
    compiled = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert compiled.meta["engine"] == "compiled", compiled.meta.get("engine_note")
    traj = run_scenario(scenario, allow_divergence=True)
    assert traj.meta["engine"] == "python"
    compiled = dataclasses.replace(compiled, truth={k: v for k, v in compiled.truth.items() if k in traj.truth})
    moved = run_differences(traj, compiled)
    assert not moved, "\n".join(moved)


@pytest.mark.parametrize("path", [pytest.param(p, id=p.stem, marks=_marks(p)) for p in FILES])
@pytest.mark.slow
def test_scenario_outcome(path: Path) -> None:
    scenario = load_scenario(path)
    traj = scenario_run(path)
    stability = scenario_analysis(path)
    metrics = run_metrics(traj)
    outcome, tol = scenario.expect.outcome, scenario.expect.target_tolerance_m
    points = _points(scenario.kind, metrics)
    energy = traj.truth["energy_j"]

    # regression guard (not physics): the same numbers as the recorded baseline (tests/baseline.py)
    now = {
        "metrics": None if traj.diverged else metrics,
        "stability": stability.as_dict(),
        "stable": stability.stable,
        "verdict": stability.verdict,
    }
    moved = differences(BASELINE[scenario.id], json.loads(json.dumps(now)))
    assert not moved, "results moved from tests/data/scenario_baseline.json:\n" + "\n".join(moved[:20])

    if outcome == "unstable":
        assert not stability.stable and stability.max_growth_rate_per_s > 0
        measured = _energy_growth_rate(traj.time_s, energy)
        assert measured == pytest.approx(stability.max_growth_rate_per_s, rel=GROWTH_TOLERANCE)
        return

    assert stability.stable, stability.max_growth_rate_per_s
    assert not traj.diverged, traj.divergence_reason
    if outcome == "rests":  # at rest after each disturbance, wherever (its own test says where)
        from wbc_mujoco.analysis.rejection import rejection

        assert metrics["energy_final_j"] < scenario.expect.energy_left_max * energy.max()
        for name, entry in rejection(scenario, traj).items():  # type: ignore[union-attr]
            assert entry["rest_s"] is not None, name
        return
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
    assert metrics["energy_final_j"] < scenario.expect.energy_left_max * energy.max()
    error = {name: metrics[name]["final_error_m"] for name in points}
    if scenario.kind == "chain":  # every point: ringing about its target, inside its decayed 2 % band
        move = abs(float(scenario.reference.final[0]))
        for name in points:
            assert error[name] <= _ringing_bound(metrics, name), name
            bound = _envelope_bound(metrics, name, move, traj.time_s[-1], stability.max_growth_rate_per_s)
            assert error[name] <= bound, (name, error[name], bound)
        return
    if not _ideal_hardware(scenario):
        # the rest point of a loop with on/off thrusters, a wheel, noise, quantisation or a slower
        # sampled loop is set by those (limit cycles, a noise floor, the attitude a wheel leaves),
        # not by the ideal loop's rest condition the bounds below come from: the file's tolerance
        # (asserted above) is the claim
        return
    if not type(scenario.controller).__name__.endswith(WAVE_BASED):
        # the ringing bound's second term is WBC's rest condition (int f0 dt = momentum); a
        # rigid PD or the LQR oracle comes to rest by its own law (the oracle's slow rigid
        # mode is still closing at the horizon): the file's tolerance (asserted above) is the claim
        return
    if getattr(scenario.plant, "structures", ()):
        # a mounted appendage (hinged panels, beams, modal data) is joined to the bus by joints: its
        # load cell reads a constraint force that jumps with each new command, sampled before it,
        # so the trapezoidal int f0 dt that WBC's rest condition needs is O(dt)-biased (the bus
        # rests a few micrometres off): the file's tolerance (asserted above) is the claim
        return
    assert error["bus"] <= _ringing_bound(metrics, "bus"), error["bus"]
    chords = _tip_chords(traj, metrics["attitude"]["final_error_rad"])
    for tip, chord in chords.items():
        if outcome == "bus_settles":
            assert error[tip] == pytest.approx(chord, rel=CHORD_TOLERANCE), tip
            assert metrics[tip]["residual_m"] < tol / 10, tip  # at rest, not vibrating
        else:  # settles: off by the rigid rotation of the final attitude error, plus the ringing and the bus's error
            assert abs(error[tip] - chord) <= _ringing_bound(metrics, tip) + error["bus"], (tip, error[tip], chord)
