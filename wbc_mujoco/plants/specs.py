"""The ``[controller]`` table's contract: a frozen spec that makes a controller for a plant.

Each plant kind lists the controller types it accepts (its ``controllers.py``); a spec
holds what the file says, validated on construction, and applies the kind's design rules
to the plant's parameters when it makes the controller.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import NotSupported
from wbc_mujoco.references import Reference

__all__ = ["BatchableSpec", "ControllerSpec", "optional_positive"]


class ControllerSpec:
    """The base of every ``[controller]`` spec (a frozen dataclass of the file's keys).

    A spec must give ``make``; the rest has a default: ``batched`` (one batch-first
    controller for the variants of a batch) refuses, ``gain_fields`` is empty, and
    ``tunable`` (the loop gains ``wbc-mujoco tune`` scales) is None: no gains to scale.
    """

    def make(self, plant: Any, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        """The controller for one plant (the kind's parameter dataclass).

        ``simulation`` gives the control period and integrator to a design that needs them
        (a discrete filter, a gain from the linearised plant); None means the defaults.
        """
        raise NotImplementedError

    @property
    def batchable(self) -> bool:
        """Whether the spec makes one controller of per-variant gains (``batched``)."""
        return type(self).batched is not ControllerSpec.batched

    def batched(self, specs: Sequence[Any], plants: Sequence[Any], reference: Reference) -> Controller:
        """One batch-first controller whose row i is what specs[i].make(plants[i]) gives."""
        raise NotSupported(type(self).__name__, "batched form", "each variant gets its own controller")

    @classmethod
    def gain_fields(cls) -> tuple[str, ...]:
        """The fields that may differ between the variants of one batch (the numbers)."""
        return ()

    def tunable(self, plant: Any) -> dict[str, float] | None:
        """The loop gains ``wbc-mujoco tune`` scales (field -> value on this plant), or None."""
        return None

    def derived_gains(self, plant: Any) -> tuple[str, ...]:
        """The loop gains (``tunable``'s fields) the spec derives from the plant: none here."""
        return ()

    def derived_impedances(self, plant: Any) -> dict[str, float]:
        """The wave impedances the spec takes from the plant by its design rule (field ->
        value on this plant), which the gain check may raise where lowering the gains cannot
        make the loop stable (``analysis/gain_check.py``): none here."""
        return {}


BatchableSpec = ControllerSpec  # a spec whose gains may differ per simulation of a batch (it gives ``batched``)


def optional_positive(name: str, value: float | None) -> None:
    """A field that may be left out (None) but, if given, is a finite number > 0."""
    if value is not None:
        check_positive(name, value)
