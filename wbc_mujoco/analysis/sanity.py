"""Sanity warnings: what a scenario's numbers suggest was typed by mistake, or cannot give a
trustworthy run. Warnings, not errors: each is one line naming the fields, and the run goes on.

Generic checks (every kind): an angle commanded beyond one turn (degrees meant?); a
reference that commands nothing (a null manoeuvre); a stiffest mode the step resolves with
too few steps (RK4 then damps it numerically: omega dt above ``STEP_ACCURACY``) and a
slowest flexible mode whose period outlasts the horizon (the run cannot show it settle).
The modes come from the compiled model itself: M from ``mj_fullM`` and K from central
differences of the spring forces (``qfrc_passive``) at the initial configuration. Each
kind adds its own (``PlantKind.sanity``: for the planar spacecraft, panels heavy against
the bus, one panel only, design values of the controller that differ from the plant).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.references import Constant

__all__ = [
    "RK4_LIMIT",
    "STEP_ACCURACY",
    "SanityWarning",
    "natural_frequencies",
    "scenario_warnings",
    "settling_warning",
    "step_unstable",
]

# omega dt above which RK4 damps a mode fast: its amplitude gain per step is about
# 1 - (omega dt)^6 / 144, so at 1.0 (6.3 steps per period) the mode loses 1.4 % of its
# energy per step and is gone within ~0.1 s; the stability limit is 2.83.
STEP_ACCURACY: Final = 1.0
RK4_LIMIT: Final = 2.0 * math.sqrt(2.0)  # RK4's stability boundary on the imaginary axis: |omega dt| <= 2 sqrt 2
FULL_TURN_RAD: Final = 2 * math.pi
FD_STEP_M: Final = 1e-6
MISSING: Final = object()  # settling_warning: the mode not given
RIGID_RAD_S: Final = 1e-3  # modes below this are the free body's rigid motions


@dataclass(frozen=True)
class SanityWarning:
    """One warning: the fields it concerns and what is suspicious about them."""

    fields: tuple[str, ...]
    message: str

    def line(self) -> str:
        return f"{', '.join(self.fields)}: {self.message}"


def natural_frequencies(model: mujoco.MjModel) -> np.ndarray:
    """Undamped natural frequencies (rad/s, ascending) of the model at rest at qpos0, with
    no control: the generalised eigenvalues of K = -d qfrc_passive / dq against M."""
    data = mujoco.MjData(model)
    nv = model.nv
    mujoco.mj_forward(model, data)
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)  # MuJoCo 4: (model, data, destination)
    stiffness = np.zeros((nv, nv))
    q0 = model.qpos0.copy()
    for j in range(nv):
        forces = []
        for sign in (1.0, -1.0):
            dq = np.zeros(nv)
            dq[j] = sign * FD_STEP_M
            mujoco.mj_resetData(model, data)
            mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
            mujoco.mj_forward(model, data)
            forces.append(data.qfrc_passive.copy())
        stiffness[:, j] = -(forces[0] - forces[1]) / (2 * FD_STEP_M)
    stiffness = 0.5 * (stiffness + stiffness.T)
    data.qpos[:] = q0
    w2 = np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real
    return np.sqrt(np.sort(np.clip(w2, 0.0, None)))


def _reference_warnings(scenario: Scenario) -> list[SanityWarning]:
    out = []
    ref = scenario.reference
    axes = scenario.plant_kind.axes
    if all(isinstance(s, Constant) and s.value == 0.0 for s in ref.axes):
        out.append(
            SanityWarning(("reference",), "commands nothing: the plant holds where it starts (a null manoeuvre)")
        )
    angular = scenario.plant_kind.angular_axes
    times = np.linspace(0.0, max(ref.end_s, 1e-9), 2001)
    path = ref.sample(times)
    for i, axis in enumerate(axes):
        if axis in angular:
            peak = float(np.abs(path[:, i]).max())
            if peak > FULL_TURN_RAD:
                out.append(
                    SanityWarning(
                        (f"reference.{axis}",),
                        f"reaches {peak:g} rad ({peak / FULL_TURN_RAD:.3g} turns): "
                        "radians are expected; degrees meant?",
                    )
                )
    return out


def _mode_warnings(scenario: Scenario) -> list[SanityWarning]:
    sim = scenario.simulation
    omega = natural_frequencies(cache.compiled(scenario.plant_kind, scenario.plant, sim))
    flexible = omega[omega > RIGID_RAD_S]
    out = []
    if flexible.size == 0:
        return out
    top, slow = float(flexible[-1]), float(flexible[0])
    wdt = top * sim.timestep_s
    if wdt > RK4_LIMIT and sim.integrator == "RK4":
        out.append(
            SanityWarning(
                ("simulation.timestep_s",),
                f"the stiffest mode ({top / (2 * math.pi):.4g} Hz) is beyond RK4's stability limit at "
                f"{sim.timestep_s:g} s (omega dt = {wdt:.3g} > {RK4_LIMIT:.3g}): the integration itself grows, "
                f"whatever the controller; use timestep_s <= {STEP_ACCURACY / top:.2g} (omega dt <= "
                f"{STEP_ACCURACY:g}), or fewer segments",
            )
        )
    elif wdt > STEP_ACCURACY:
        out.append(
            SanityWarning(
                ("simulation.timestep_s",),
                f"the stiffest mode ({top / (2 * math.pi):.4g} Hz) gets {2 * math.pi / wdt:.3g} steps per period "
                f"at {sim.timestep_s:g} s (omega dt = {wdt:.3g} > {STEP_ACCURACY:g}): "
                "RK4 damps it away numerically within a fraction of a second; use a smaller step",
            )
        )
    period = 2 * math.pi / slow
    if period > scenario.horizon_s:
        out.append(
            SanityWarning(
                ("horizon_s",),
                f"the slowest flexible mode has a period of {period:.4g} s, longer than the horizon "
                f"({scenario.horizon_s:g} s): the run cannot show it settle",
            )
        )
    return out


def settling_warning(scenario: Scenario, mode: Any = MISSING) -> list[SanityWarning]:
    """The horizon shorter than the slowest settling the analysis predicts: ln(50) / |sigma| of
    the least-damped mode the controller damps and the bus moves with (``analysis.damped``;
    give it as ``mode`` if already found, None for none). Empty where the loop has no linear
    form, or does not decay (its verdict says so)."""
    from wbc_mujoco.analysis.damped import least_damped_controlled, predicted_settling_s
    from wbc_mujoco.analysis.stability import analysable

    if mode is MISSING:
        if not analysable(scenario):
            return []
        mode = least_damped_controlled(scenario)
    predicted = predicted_settling_s(mode)
    if mode is None or not math.isfinite(predicted) or predicted <= scenario.horizon_s:
        return []
    return [
        SanityWarning(
            ("horizon_s",),
            f"= {scenario.horizon_s:g} s is shorter than the slowest settling the analysis predicts: "
            f"{predicted:.3g} s (the {mode.frequency_hz:.3g} Hz mode decays at {mode.growth_rate_per_s:.3g} 1/s; "
            "ln 50 / |sigma| to the 2 % band from the full move)",
        )
    ]


def scenario_warnings(scenario: Scenario) -> list[SanityWarning]:
    """Every sanity warning of a scenario (empty for the paper's cases)."""
    own = scenario.plant_kind.sanity(scenario.plant, scenario.controller)
    return [*_reference_warnings(scenario), *own, *_mode_warnings(scenario)]


def step_unstable(scenario: Scenario) -> float | None:
    """omega dt of the plant's stiffest mode where it is beyond RK4's stability limit (the
    open loop itself grows in the integration, whatever the controller), else None."""
    sim = scenario.simulation
    if sim.integrator != "RK4":
        return None
    omega = natural_frequencies(cache.compiled(scenario.plant_kind, scenario.plant, sim))
    wdt = float(omega[-1]) * sim.timestep_s if omega.size else 0.0
    return wdt if wdt > RK4_LIMIT else None
