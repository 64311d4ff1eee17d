"""Dotted parameter names of a scenario (``spacecraft.bus.mass_kg``, ``controller.k0x_n_per_m``,
``simulation.timestep_s``, ``horizon_s``): the names a sweep varies and a threshold moves.

The plant's names are its kind's (``PlantKind.parameter_names``); the controller's, the
simulation's and the horizon are common to every kind.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.schema import fields, replace_within
from wbc_mujoco.config.simulation import SimulationParams

__all__ = ["apply_parameters", "get_parameter", "parameter_names"]


def parameter_names(scenario: Scenario) -> list[str]:
    """Every dotted parameter of this scenario that may be varied."""
    names = scenario.plant_kind.parameter_names(scenario.plant)
    names += [f"controller.{f}" for f in fields(type(scenario.controller))]
    names += [f"simulation.{f}" for f in fields(SimulationParams)]
    names.append("horizon_s")
    return names


def get_parameter(scenario: Scenario, name: str) -> Any:
    """The base value of a dotted parameter (None where the scenario leaves it to a rule)."""
    head, _, rest = name.partition(".")
    if name == "horizon_s":
        return scenario.horizon_s
    if head == "controller":
        return getattr(scenario.controller, rest)
    if head == "simulation":
        return getattr(scenario.simulation, rest)
    return scenario.plant_kind.get_parameter(scenario.plant, name)


def apply_parameters(scenario: Scenario, values: dict[str, Any]) -> Scenario:
    """The scenario with the dotted parameters set (names already checked); validated.

    Raises:
        ParameterError: a value outside what its field allows (field = the dotted name).
    """
    plant: dict[str, Any] = {}
    controller: dict[str, Any] = {}
    sim: dict[str, Any] = {}
    horizon = scenario.horizon_s
    for name, value in values.items():
        head, _, rest = name.partition(".")
        if name == "horizon_s":
            check_positive(name, value)
            horizon = float(value)
        elif head == "controller":
            controller[rest] = value
        elif head == "simulation":
            sim[rest] = value
        else:
            plant[name] = value
    return dataclasses.replace(
        scenario,
        plant=scenario.plant_kind.with_parameters(scenario.plant, plant),
        controller=replace_within(scenario.controller, controller, "controller"),
        simulation=replace_within(scenario.simulation, sim, "simulation"),
        horizon_s=horizon,
    )
