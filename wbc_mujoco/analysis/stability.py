"""Closed-loop stability: the linearised MuJoCo plant closed with the controller's own
linear state-space form, integrator states included.

The plant is linearised at the target equilibrium the plant kind gives (the spacecraft
moved rigidly by the final reference, or the chain translated by it) over one control
period (``linearise.py``). The analysis is an option of a controller that has a linear
form (``controllers.base.LinearController``); for one that has none, ``analyse`` gives None.

With the plant x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k and the controller
xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k, the closed loop on (x_k, xi_(k-1)) is

    [ Phi + Gamma (C B + D) H    Gamma C A ]
    [          B H                   A     ]

Its eigenvalues z give growth rates ln|z| / T. Eigenvalues at z = 1 to round-off are the
exact invariants of the loop (total momentum minus the integral of the thrust, and the
equilibria they select); they are reported and left out of the growth rate.
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import has_linear_form
from wbc_mujoco.errors import UsageError

__all__ = [
    "INVARIANT_TOL",
    "STABLE_TOL_PER_S",
    "Mode",
    "StabilityResult",
    "analyse",
    "close_loop",
    "closed_loop_matrix",
    "modes_of",
    "scenario_plant",
]

INVARIANT_TOL: Final = 1e-7  # |z - 1| below this is an exact invariant (FD error is ~1e-10)
STABLE_TOL_PER_S: Final = 1e-6  # a growth rate below this is not growth (e-folding > 11 days)
DEADBEAT_TOL: Final = 1e-12  # |z| below this: states that vanish in one step (no growth rate)
N_LEAST_DAMPED: Final = 6


@dataclass(frozen=True)
class Mode:
    """One closed-loop eigenvalue (complex pairs reported once, with frequency >= 0)."""

    eigenvalue: complex
    growth_rate_per_s: float
    frequency_hz: float
    damping_ratio: float | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "growth_rate_per_s": self.growth_rate_per_s,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "abs_z": abs(self.eigenvalue),
        }


@dataclass(frozen=True)
class StabilityResult:
    """Eigen-analysis of the closed loop.

    Attributes:
        period_s: control period T of the discrete loop.
        eigenvalues: every closed-loop eigenvalue z.
        invariants: how many eigenvalues sit at z = 1 (exact invariants, removed).
        max_growth_rate_per_s: largest ln|z| / T over the rest.
        stable: max growth rate below STABLE_TOL_PER_S.
        least_damped: the modes with the largest growth rates.
    """

    period_s: float
    eigenvalues: np.ndarray
    invariants: int
    max_growth_rate_per_s: float
    stable: bool
    least_damped: tuple[Mode, ...]

    def as_dict(self) -> dict[str, Any]:
        return {
            "stable": self.stable,
            "max_growth_rate_per_s": self.max_growth_rate_per_s,
            "invariants_removed": self.invariants,
            "n_states": int(self.eigenvalues.size),
            "period_s": self.period_s,
            "least_damped": [m.as_dict() for m in self.least_damped],
        }


def _mode(z: complex, period_s: float) -> Mode:
    s = complex(np.log(z)) / period_s  # continuous-time equivalent
    return Mode(
        eigenvalue=z,
        growth_rate_per_s=s.real,
        frequency_hz=abs(s.imag) / (2 * math.pi),
        damping_ratio=-s.real / abs(s) if abs(s) > 0 else None,
    )


def modes_of(matrix: np.ndarray, period_s: float) -> StabilityResult:
    """Growth rates of a closed-loop transition matrix, invariants removed."""
    z = np.linalg.eigvals(matrix)
    invariant = np.abs(z - 1.0) < INVARIANT_TOL
    live = ~invariant & (np.abs(z) > DEADBEAT_TOL)
    modes = sorted(
        (_mode(complex(v), period_s) for v in z[live] if v.imag >= 0), key=lambda m: m.growth_rate_per_s, reverse=True
    )
    top = max((m.growth_rate_per_s for m in modes), default=-math.inf)
    return StabilityResult(
        period_s=period_s,
        eigenvalues=z,
        invariants=int(invariant.sum()),
        max_growth_rate_per_s=top,
        stable=bool(top < STABLE_TOL_PER_S),
        least_damped=tuple(modes[:N_LEAST_DAMPED]),
    )


def close_loop(
    phi: np.ndarray, gamma: np.ndarray, h: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray
) -> np.ndarray:
    """The closed-loop transition matrix on (x_k, xi_(k-1)) (see the module docstring)."""
    top = np.hstack([phi + gamma @ (C @ B + D) @ h, gamma @ C @ A])
    bottom = np.hstack([B @ h, A])
    return np.vstack([top, bottom])


def scenario_plant(scenario: Scenario, model: Any = None) -> LinearisedPlant:
    """The linearisable plant of a scenario, at the target its kind gives.

    ``model``: the scenario's compiled model, where the caller already has it (a sweep
    gives each run's from its batch's shared model, ``sim.batch.variant_model``).
    """
    kind, sim = scenario.plant_kind, scenario.simulation
    model = kind.compile(scenario.plant, sim) if model is None else model
    final = scenario.reference.final
    return LinearisedPlant(
        model,
        kind.reader(model).read,
        kind.layout,
        kind.target_qpos(model, scenario.plant, final),
        kind.command_at_rest(scenario.plant, final),
        sim.control_period_steps,
        kind.actuator(scenario.plant),
    )


def closed_loop_matrix(
    scenario: Scenario, model: Any = None, shared: dict[Hashable, Any] | None = None, key: Hashable = None
) -> tuple[np.ndarray, float]:
    """The closed-loop transition matrix of a scenario and its control period.

    Args:
        scenario: the scenario.
        model: its compiled model, if the caller has it (see ``scenario_plant``).
        shared: linearisations already made, by ``key``: variants whose plants are the same
            (equal model fields, target and held command: a sweep over controller gains)
            share one, and only the controller's part is redone.
        key: what identifies this plant's linearisation in ``shared``.

    Raises:
        UsageError: the scenario's controller has no linear form.
    """
    controller = scenario.make_controller()
    if not has_linear_form(controller):
        raise UsageError(f"{type(controller).__name__} has no linear form: its closed loop cannot be analysed")
    period = scenario.simulation.control_period_s
    if shared is not None and key in shared:
        layout, at, (phi, gamma, h) = shared[key]
    else:
        plant = scenario_plant(scenario, model)
        layout, at = plant.layout, plant.measure_observation()
        phi, gamma, h = plant.jacobians()
        if shared is not None:
            shared[key] = (layout, at, (phi, gamma, h))
    form = controller.linear_form(period, layout, at)  # type: ignore[attr-defined]
    return close_loop(phi, gamma, h, form.A, form.B, form.C, form.D), period


def analyse(
    scenario: Scenario, model: Any = None, shared: dict[Hashable, Any] | None = None, key: Hashable = None
) -> StabilityResult | None:
    """Eigen-analysis of a scenario's closed loop at its target; None if the controller has
    no linear form (the analysis is an option of controllers that have one). The optional
    arguments are ``closed_loop_matrix``'s: they save work, never change the result."""
    if not has_linear_form(scenario.make_controller()):
        return None
    matrix, period = closed_loop_matrix(scenario, model, shared, key)
    return modes_of(matrix, period)
