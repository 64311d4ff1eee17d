"""The eigen-analyses of variants of one structure (equal ``sim.batch.batch_key``), as a
sweep or a compare's Monte Carlo flies them.

Each variant's model is the batch's compiled model holding that variant's model fields
(``sim.batch.variant_model``: every numeric array equal to the variant's own compile,
``tests/studies/test_sweep.py``), so no variant compiles its MJCF (dm_control's build is
most of an analysis's time); variants with the same fields, target and hardware share one
linearisation. The results are ``analyse(variant)``'s.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.stability import StabilityResult, analyse
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.sim.batch import variant_model

__all__ = ["variant_analyses"]


def variant_analyses(
    scenarios: Sequence[Scenario], controller: Controller | None = None
) -> list[StabilityResult | None]:
    """Each variant's ``analyse(variant, verdict=False, controller=controller)``."""
    base = scenarios[0]
    kind = base.plant_kind
    model = cache.compiled(kind, base.plant, base.simulation)
    shared: dict[Any, Any] = {}
    out = []
    for s in scenarios:
        fields = kind.batch_model_fields(model, s.plant)
        hardware = repr((getattr(s.plant, "actuators", None), getattr(s.plant, "sensors", None)))
        key = (tuple((k, v.tobytes()) for k, v in sorted(fields.items())), s.reference.final.tobytes(), hardware)
        variant = None if key in shared else variant_model(model, fields)
        out.append(analyse(s, verdict=False, controller=controller, model=variant, shared=shared, key=key))
    return out
