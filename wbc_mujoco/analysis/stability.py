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

Its eigenvalues give the modes (``modes.py``). ``analyse`` also judges them
(``verdict.py``: stable, marginal or unstable, each growth rate against its
stated error) from the same loop analysed in physically equivalent ways
(``equivalent_loops``).

A computation delay is in the plant's state (its delay states, ``linearise.py``). The
actuators are those the kind gives the analysis (``analysis_actuator``: thrusters and
limited motors as unlimited motors at the target, PWM as its period average). Sensor
noise, bias and quantisation do not enter a linear analysis; a sensor sampled slower than
the control period or delayed on its own makes the loop periodic, not time-invariant at
the period, and such a scenario is not analysed (``analyse`` gives None).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Hashable
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.blas import one_thread
from wbc_mujoco.analysis.linearise import FD_STEP, LinearisedPlant
from wbc_mujoco.analysis.modes import (
    DEADBEAT_TOL,
    INVARIANT_TOL,
    N_LEAST_DAMPED,
    STABLE_TOL_PER_S,
    Mode,
    StabilityResult,
    modes_of,
)
from wbc_mujoco.analysis.verdict import LoopMatrix, judge
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller, has_linear_form
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.sensing.oracle import is_oracle

__all__ = [
    "COARSE_KEY",
    "DEADBEAT_TOL",
    "EQUIVALENT_MOVE",
    "INVARIANT_TOL",
    "NOMINAL_KEY",
    "N_LEAST_DAMPED",
    "STABLE_TOL_PER_S",
    "Mode",
    "Shared",
    "analysable",
    "StabilityResult",
    "analyse",
    "close_loop",
    "closed_loop",
    "closed_loop_matrix",
    "equivalent_loops",
    "equivalent_move",
    "modes_of",
    "scenario_plant",
]

EQUIVALENT_MOVE: Final = (0.37, -0.23, 0.61)  # m, m, rad: the equilibrium moved, per axis (as many as it has)
FD_STEP_FACTOR: Final = 10.0  # the equivalent analysis with FD_STEP x 10
Shared = dict[Hashable, Any]  # linearisations of one plant already made, by key (``closed_loop``)
# the keys of one scenario's linearisations in a ``Shared`` (its gains may differ: only the
# controller's part is redone): at the target, with the FD step x10, moved, at half the step
NOMINAL_KEY: Final = "nominal"
COARSE_KEY: Final = "coarse"
MOVED_KEY: Final = "moved"
HALF_STEP_KEY: Final = "half step"


def close_loop(
    phi: np.ndarray, gamma: np.ndarray, h: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray
) -> np.ndarray:
    """The closed-loop transition matrix on (x_k, xi_(k-1)) (see the module docstring)."""
    top = np.hstack([phi + gamma @ (C @ B + D) @ h, gamma @ C @ A])
    bottom = np.hstack([B @ h, A])
    return np.vstack([top, bottom])


def scenario_plant(
    scenario: Scenario,
    move: np.ndarray | None = None,
    fd_step: float = FD_STEP,
    oracle: bool = False,
    model: Any = None,
) -> LinearisedPlant:
    """The linearisable plant of a scenario, at the target its kind gives (moved by
    ``move`` along its axes: the same physics elsewhere, for the error estimate; ``oracle``:
    its measurement also carries the full state, for an ORACLE controller).

    ``model``: the scenario's compiled model, where the caller already has it (a sweep
    gives each run's from its batch's shared model, ``sim.batch.variant_model``).
    """
    kind, sim = scenario.plant_kind, scenario.simulation
    model = cache.compiled(kind, scenario.plant, sim) if model is None else model
    final = scenario.reference.final if move is None else scenario.reference.final + move
    actuator = kind.analysis_actuator
    return LinearisedPlant(
        model,
        kind.reader(model).read,
        kind.layout,
        kind.target_qpos(model, scenario.plant, final),
        kind.command_at_rest(scenario.plant, final),
        sim.control_period_steps,
        actuator(scenario.plant),
        sim.computation_delay_steps,
        fd_step=fd_step,
        oracle=oracle,
    )


def _plant_key(scenario: Scenario, move: np.ndarray | None, fd_step: float, oracle: bool) -> Hashable:
    """What a linearisation depends on (``cache.py``): never the controller's gains."""
    final = np.asarray(scenario.reference.final, dtype=float)
    moved = None if move is None else np.asarray(move, dtype=float).tobytes()
    return (scenario.kind, scenario.plant, scenario.simulation, final.tobytes(), moved, fd_step, oracle)


def closed_loop(
    scenario: Scenario,
    move: np.ndarray | None = None,
    fd_step: float = FD_STEP,
    controller: Controller | None = None,
    *,
    model: Any = None,
    shared: dict[Hashable, Any] | None = None,
    key: Hashable = None,
) -> LoopMatrix:
    """The closed loop of a scenario: transition matrix, control period, measurements.

    Args:
        scenario: the plant, its target and the simulation settings.
        move: the equilibrium moved along the kind's axes (``equivalent_loops``).
        fd_step: the central-difference step.
        controller: the controller to close the loop with (default: the scenario's own,
            designed on its plant; give one designed elsewhere, e.g. on nominal values).
        model: its compiled model, if the caller has it (see ``scenario_plant``).
        shared: linearisations already made, by ``key``: variants whose plants are the same
            (equal model fields, target and held command: a sweep over controller gains)
            share one, and only the controller's part is redone.
        key: what identifies this plant's linearisation in ``shared``.

    Raises:
        UsageError: the controller has no linear form.
    """
    controller = scenario.make_controller() if controller is None else controller
    if not has_linear_form(controller):
        raise UsageError(f"{type(controller).__name__} has no linear form: its closed loop cannot be analysed")
    period = scenario.simulation.control_period_s
    oracle = is_oracle(controller)

    def linearise() -> tuple[Any, ...]:
        plant = scenario_plant(scenario, move, fd_step, oracle=oracle, model=model)
        return plant.layout, plant.measure_observation(), plant.jacobians()

    if shared is not None and key in shared:
        layout, at, (phi, gamma, h) = shared[key]
    else:  # the plant's part of a loop this process analysed before is kept (``cache.py``)
        key_now = _plant_key(scenario, move, fd_step, oracle)
        layout, at, (phi, gamma, h) = linearise() if model is not None else cache.linearisation(key_now, linearise)
        if shared is not None:
            shared[key] = (layout, at, (phi, gamma, h))
    form = controller.linear_form(period, layout, at)  # type: ignore[attr-defined]
    return LoopMatrix(close_loop(phi, gamma, h, form.A, form.B, form.C, form.D), period, h)


def closed_loop_matrix(scenario: Scenario, controller: Controller | None = None) -> tuple[np.ndarray, float]:
    """The closed-loop transition matrix of a scenario and its control period."""
    loop = closed_loop(scenario, controller=controller)
    return loop.matrix, loop.period_s


def equivalent_move(axes: tuple[str, ...]) -> np.ndarray:
    """The move of the equilibrium along a kind's axes: x and y by EQUIVALENT_MOVE's first two,
    the rotation in the plane (theta, or rz of a six-DOF kind) by its third; others stay."""
    move = np.zeros(len(axes))
    for name, value in zip(("x", "y"), EQUIVALENT_MOVE[:2], strict=True):
        if name in axes:
            move[axes.index(name)] = value
    for name in ("theta", "rz"):
        if name in axes:
            move[axes.index(name)] = EQUIVALENT_MOVE[2]
    return move


def equivalent_loops(
    scenario: Scenario,
    controller: Controller | None = None,
    shared: Shared | None = None,
    progress: Callable[[float], None] | None = None,
) -> tuple[LoopMatrix, LoopMatrix, LoopMatrix | None]:
    """The same closed loop analysed in physically equivalent ways (``verdict.py``): at the
    equilibrium moved by ``EQUIVALENT_MOVE``, with the FD step x10, and at half the physics
    step (None where the step cannot be halved). ``shared``: this plant's linearisations
    already made (``MOVED_KEY``, ``COARSE_KEY``, ``HALF_STEP_KEY``); ``progress``: called
    with 1/3, 2/3, 1."""
    tick = progress if progress is not None else (lambda fraction: None)
    move = equivalent_move(scenario.plant_kind.axes)
    moved = closed_loop(scenario, move=move, controller=controller, shared=shared, key=MOVED_KEY)
    tick(1 / 3)
    coarse = closed_loop(
        scenario, fd_step=FD_STEP * FD_STEP_FACTOR, controller=controller, shared=shared, key=COARSE_KEY
    )
    tick(2 / 3)
    try:
        sim = dataclasses.replace(scenario.simulation, timestep_s=0.5 * scenario.simulation.timestep_s)
    except ParameterError:  # already at the smallest step a scenario may have
        tick(1.0)
        return moved, coarse, None
    half = closed_loop(
        dataclasses.replace(scenario, simulation=sim), controller=controller, shared=shared, key=HALF_STEP_KEY
    )
    tick(1.0)
    return moved, coarse, half


def analysable(scenario: Scenario, controller: Controller | None = None) -> bool:
    """The controller has a linear form and no sensor has its own sampling or delay."""
    controller = scenario.make_controller() if controller is None else controller
    return has_linear_form(controller) and not scenario.plant_kind.sensors_timed(scenario.plant)


def analyse(
    scenario: Scenario,
    *,
    verdict: bool = True,
    controller: Controller | None = None,
    model: Any = None,
    shared: dict[Hashable, Any] | None = None,
    key: Hashable = None,
    progress: Callable[[float], None] | None = None,
) -> StabilityResult | None:
    """Eigen-analysis of a scenario's closed loop at its target (with ``controller``, or the
    scenario's own); None if the controller has no linear form (the analysis is an option
    of controllers that have one) or a sensor samples or delays on its own (module docstring).

    Args:
        scenario: the scenario.
        verdict: also judge the modes (``verdict.judge``: the three-way verdict, each growth
            rate's stated error, whether the bus sees the least-damped and marginal modes):
            three more analyses. Without it the result has ``stable`` and the growth rates
            only (sweeps, bisections, convergence runs).
        controller: a controller designed elsewhere (e.g. on nominal values) to close the
            loop with; default: the scenario's own.
        model: ``closed_loop``'s, for the nominal loop (as ``shared`` and ``key``): they
            save work, never change the result.
        shared: as ``model``. Without ``key``, it holds one scenario's plant under
            ``NOMINAL_KEY`` and the equivalent loops' keys (the gains may differ between calls).
        key: as ``model``.
        progress: called with the fraction of the loops analysed (four with the verdict).
    """
    own = scenario.make_controller() if controller is None else controller
    if not analysable(scenario, own):
        return None
    own_plant = shared is not None and key is None  # one scenario's plant: every linearisation shared
    with one_thread():
        loop = closed_loop(scenario, controller=own, model=model, shared=shared, key=NOMINAL_KEY if own_plant else key)
        if not verdict:
            if progress is not None:
                progress(1.0)
            return modes_of(loop.matrix, loop.period_s)
        if progress is not None:
            progress(0.25)
        rest = None if progress is None else (lambda fraction: progress(0.25 + 0.75 * fraction))
        # the scenario's own controller is designed again for each equivalent loop (a discrete
        # design follows the halved step); a given one is kept as given
        return judge(loop, *equivalent_loops(scenario, controller, shared if own_plant else None, rest))
