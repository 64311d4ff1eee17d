"""The ``[simulation]`` table: step, integrator, control period; and the horizon rule.

The horizon is a whole number of control periods, of bounded length, past the end of the
reference; ``n_periods`` is the one place that turns a horizon into a period count.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

from wbc_mujoco.config.checks import MAX_SEED, check_choice, check_count, check_number, check_positive
from wbc_mujoco.config.schema import construct, fields
from wbc_mujoco.errors import ParameterError, Problems

if TYPE_CHECKING:
    from wbc_mujoco.references import Reference

__all__ = [
    "DEFAULT_DIVERGENCE_LIMIT",
    "INTEGRATORS",
    "MAX_STEPS",
    "PERIOD_TOLERANCE",
    "SimulationParams",
    "check_horizon",
    "n_periods",
    "parse_simulation",
]

INTEGRATORS: Final = ("RK4", "Euler", "implicit", "implicitfast")
DEFAULT_DIVERGENCE_LIMIT: Final = 1.0e3  # m or rad: far beyond any manoeuvre in the paper
MIN_TIMESTEP_S: Final = 1e-6
MAX_TIMESTEP_S: Final = 0.1
MAX_CONTROL_PERIOD_STEPS: Final = 10_000
MAX_STEPS: Final = 100_000_000  # physics steps in one run: about an hour of wall time at 40 us/step
MAX_DELAY_STEPS: Final = 1_000_000


@dataclass(frozen=True)
class SimulationParams:
    """Physics and loop settings.

    Attributes:
        timestep_s: physics step.
        integrator: MuJoCo integrator name. Undamped lattices need RK4 (Euler loses or
            gains energy at this step size).
        control_period_steps: physics steps per control period (the controller's rate). A
            scenario file may give ``control_period_s`` instead, a whole multiple of the step.
        divergence_limit: a bus coordinate beyond this (m or rad), or a non-finite sensor,
            stops the run and reports it as diverged.
        computation_delay_steps: physics steps between sensing at t_k and the command
            reaching the actuators (flight software's computation and bus latency); any
            whole number of steps, within or beyond the control period. A scenario file
            may give ``computation_delay_s`` instead, a whole multiple of the step.
        seed: the run's seed: every random draw (sensor noise, thrust errors) comes from
            it (``wbc_mujoco.streams``); the JSON records it as ``run.seed``.
    """

    timestep_s: float = 1e-3
    integrator: str = "RK4"
    control_period_steps: int = 1
    divergence_limit: float = DEFAULT_DIVERGENCE_LIMIT
    computation_delay_steps: int = 0
    seed: int = 0

    def __post_init__(self) -> None:
        p = Problems()
        p.check(lambda: check_number("timestep_s", self.timestep_s, MIN_TIMESTEP_S, MAX_TIMESTEP_S, unit="s"))
        p.check(check_choice, "integrator", self.integrator, INTEGRATORS)
        p.check(check_count, "control_period_steps", self.control_period_steps, 1, MAX_CONTROL_PERIOD_STEPS)
        p.check(check_positive, "divergence_limit", self.divergence_limit)
        p.check(check_count, "computation_delay_steps", self.computation_delay_steps, 0, MAX_DELAY_STEPS)
        p.check(check_count, "seed", self.seed, 0, MAX_SEED)
        p.raise_if_any()

    @property
    def control_period_s(self) -> float:
        return self.timestep_s * self.control_period_steps

    @property
    def computation_delay_s(self) -> float:
        return self.timestep_s * self.computation_delay_steps


_HIGH_STEPS: Final = {
    "control_period_steps": MAX_CONTROL_PERIOD_STEPS,
    "computation_delay_steps": MAX_DELAY_STEPS,
}
PERIOD_TOLERANCE: Final = 1e-9  # relative: times given in decimal seconds are not exact binary multiples


def _steps_of(table: dict[str, Any], sim: SimulationParams, seconds_key: str, steps_key: str, low: int) -> int | None:
    """table[seconds_key] as a whole number of steps (None if absent); checks it agrees
    with table[steps_key] when both are given."""
    if seconds_key not in table:
        return None
    value = table[seconds_key]
    field = f"simulation.{seconds_key}"
    high = _HIGH_STEPS[steps_key] * sim.timestep_s  # what the step count can hold
    why = f"at most {_HIGH_STEPS[steps_key]} steps of {sim.timestep_s:g} s"
    check_number(field, value, 0.0, high, low_open=low > 0, unit="s", why=why)
    steps = round(value / sim.timestep_s)
    if steps < low or abs(steps * sim.timestep_s - value) > PERIOD_TOLERANCE * max(value, sim.timestep_s):
        raise ParameterError(field, value, f"must be a whole multiple of simulation.timestep_s ({sim.timestep_s:g} s)")
    if steps_key in table and table[steps_key] != steps:
        raise ParameterError(
            f"simulation.{steps_key}",
            table[steps_key],
            f"contradicts {seconds_key} / timestep_s = {steps}; give one of the two",
        )
    return steps


def parse_simulation(table: dict[str, Any]) -> SimulationParams:
    """[simulation]; ``control_period_s`` and ``computation_delay_s`` (whole multiples of the
    step) may replace the step counts."""
    seconds = ("control_period_s", "computation_delay_s")
    body = {k: v for k, v in table.items() if k not in seconds}
    sim = construct(SimulationParams, body, "simulation", [*fields(SimulationParams), *seconds])
    changes = {}
    period = _steps_of(table, sim, "control_period_s", "control_period_steps", 1)
    if period is not None:
        changes["control_period_steps"] = period
    delay = _steps_of(table, sim, "computation_delay_s", "computation_delay_steps", 0)
    if delay is not None:
        changes["computation_delay_steps"] = delay
    if not changes:
        return sim
    try:
        return dataclasses.replace(sim, **changes)
    except ParameterError as err:
        raise err.within("simulation") from None


def check_horizon(horizon_s: object, sim: SimulationParams, reference: Reference | None) -> None:
    """The horizon is a whole number of control periods, of bounded length, past the reference's end."""
    # at most MAX_STEPS physics steps: the bound is the step count's, in seconds
    why = f"at most {MAX_STEPS:.0e} physics steps of {sim.timestep_s:g} s"
    check_number("horizon_s", horizon_s, 0.0, MAX_STEPS * sim.timestep_s, low_open=True, unit="s", why=why)
    assert isinstance(horizon_s, (int, float))
    period = sim.control_period_s
    n = round(horizon_s / period)
    if n < 1 or abs(n * period - horizon_s) > PERIOD_TOLERANCE * max(1.0, horizon_s):
        raise ParameterError("horizon_s", horizon_s, f"must be a whole number of control periods ({period:g} s)")
    if reference is not None and horizon_s <= reference.end_s:
        raise ParameterError(
            "horizon_s", horizon_s, f"must be longer than the reference, which ends at {reference.end_s:g} s"
        )


def n_periods(horizon_s: float, sim: SimulationParams) -> int:
    """Whole control periods in a horizon that ``check_horizon`` accepts."""
    check_horizon(horizon_s, sim, None)
    return round(horizon_s / sim.control_period_s)
