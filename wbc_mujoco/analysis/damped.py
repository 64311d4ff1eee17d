"""The modes the controller actually damps, and the settling time the analysis predicts.

A closed loop's largest growth rate is often a mode the controller has nothing to do with:
a panel mode not loaded onto the bus by symmetry decays at the structure's own rate
whatever the gains (the -0.025 1/s of a damped panel), so it is useless for tuning. The
modes the controller damps are those the bus sees (``verdict.py``'s ``bus_sees``: the
visibility beyond the finite differences' round-off, judged with the FD step x10), here
decided for every live mode, not only the reported ones. Of those, the loop's own modes are
the ones that move the bus: at least ``LOOP_SHARE`` of their kinetic energy is the bus's
(``participation.py``); a mode the bus sees but hardly moves with (a panel's mode,
damped by the loop at 1e-3 1/s) is not what the manoeuvre's settling shows (on Fig. 9 the least-damped
loop mode predicts 2.2 s; the least-damped seen mode, a 45 Hz panel mode, 1081 s).

The predicted settling time of a mode decaying at sigma < 0 into the 2 % band is
ln(50) / |sigma| (= 3.9 / |sigma|): the time its envelope takes from the full move to 2 %
of it, the worst case of a mode excited at the full move.

Whether the structure damps itself (``structurally_damped``): any damping in the compiled
model, on a joint (``dof_damping``) or a spring (``tendon_damping``). Without it the only
damping a flexible mode gets is the controller's, through the bus: a mode the bus cannot
see is undamped, the reason a marginal verdict gives (``sinks/verdict_text.py``).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.linearise import FD_STEP
from wbc_mujoco.analysis.modes import Mode, modes_of
from wbc_mujoco.analysis.participation import Participation, mass_at_target, participation
from wbc_mujoco.analysis.stability import COARSE_KEY, FD_STEP_FACTOR, NOMINAL_KEY, Shared, closed_loop
from wbc_mujoco.analysis.verdict import VISIBILITY_KEPT, VISIBILITY_TOL, LoopMatrix, visibility
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller

__all__ = [
    "LOOP_SHARE",
    "controlled_record",
    "SETTLING_DECADES",
    "controller_damped",
    "least_damped_controlled",
    "loop_modes",
    "predicted_settling_s",
    "structurally_damped",
]

SETTLING_DECADES: Final = math.log(50.0)  # e-foldings from the full move to the 2 % band
LOOP_SHARE: Final = 0.1  # the bus's share of a mode's kinetic energy for it to be one of the loop's own


def _seen(
    scenario: Scenario, controller: Controller | None, shared: Shared | None = None
) -> tuple[LoopMatrix, list[Mode]]:
    nominal = closed_loop(scenario, controller=controller, shared=shared, key=NOMINAL_KEY)
    coarse = closed_loop(
        scenario, fd_step=FD_STEP * FD_STEP_FACTOR, controller=controller, shared=shared, key=COARSE_KEY
    )
    modes = modes_of(nominal.matrix, nominal.period_s).live_modes()
    fine, rough = visibility(nominal, modes), visibility(coarse, modes)
    seen = [
        dataclasses.replace(m, bus_visibility=c, bus_sees=True)
        for m, f, c in zip(modes, fine, rough, strict=True)
        if c > VISIBILITY_TOL and c >= VISIBILITY_KEPT * f
    ]
    return nominal, seen


def controller_damped(
    scenario: Scenario, controller: Controller | None = None, shared: Shared | None = None
) -> list[Mode]:
    """Every live mode the bus sees (``bus_sees`` true), the least damped first (two linearisations).

    Raises:
        UsageError: the controller has no linear form.
    """
    return _seen(scenario, controller, shared)[1]


def loop_modes(
    scenario: Scenario, controller: Controller | None = None, shared: Shared | None = None
) -> list[tuple[Mode, Participation]]:
    """The modes the controller damps that move the bus (``LOOP_SHARE``), least damped first,
    each with its participation (``shared``: linearisations of this plant already made,
    ``analysis.stability.closed_loop``)."""
    loop, seen = _seen(scenario, controller, shared)
    mass, names = mass_at_target(scenario)
    parts = participation(loop.matrix, loop.period_s, mass, names, seen)
    return [(m, p) for m, p in zip(seen, parts, strict=True) if p.controller_state or p.bus_share >= LOOP_SHARE]


def least_damped_controlled(
    scenario: Scenario, controller: Controller | None = None, shared: Shared | None = None
) -> Mode | None:
    """The least-damped mode the controller damps and the bus moves with (None if none)."""
    modes = loop_modes(scenario, controller, shared)
    return modes[0][0] if modes else None


def predicted_settling_s(mode: Mode | None) -> float:
    """ln(50) / |sigma| for a decaying mode; inf for one that does not decay (or none)."""
    if mode is None or mode.growth_rate_per_s >= 0:
        return math.inf
    return SETTLING_DECADES / -mode.growth_rate_per_s


def structurally_damped(scenario: Scenario) -> bool:
    """The compiled model has damping of its own: on a joint or on a spring (tendon)."""
    model = cache.compiled(scenario.plant_kind, scenario.plant, scenario.simulation)
    return bool(np.any(model.dof_damping > 0) or np.any(model.tendon_damping > 0))


def controlled_record(mode: Mode | None) -> dict[str, Any] | None:
    """The JSON of the least-damped controlled mode, with its predicted settling (None: none)."""
    if mode is None:
        return None
    predicted = predicted_settling_s(mode)
    return {**mode.as_dict(), "predicted_settling_s": predicted if math.isfinite(predicted) else None}
