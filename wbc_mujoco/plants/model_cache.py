"""Compiled models kept per process (bounded, least recently used).

Building a model's MJCF (dm_control) costs more than linearising it (0.12 s of Fig. 9's
0.16 s analysis) and is most of a short run's set-up. The MJCF of a kind depends on its
parameters only (``PlantKind.build(params)``); the simulation settings enter through
``plants.mjcf.configure`` (step, integrator) after compiling, for every kind. So one
compiled model per (kind, parameters) serves every run and analysis of that plant: each
gets a copy (``mj_copyModel``) configured with its own settings, which it may change. A
run, then its analysis, then a compare's or a sweep's next controller on the same
dispersed plants compile it once (``tests/analysis/test_cache.py``: a kept model is the
freshly compiled one, every field).
"""

from __future__ import annotations

import copy
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any, Final

import mujoco

from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.plants.mjcf import configure

__all__ = ["MODELS", "Lru", "compiled", "hashable", "models"]

# compiled models kept: a compare's Monte Carlo chunk flies 8 dispersed plants and the
# nominal one per controller, and the next controller's chunk flies the same plants again
MODELS: Final = 32


class Lru:
    """A bounded least-recently-used store of a pure function's results (``off``: keep none)."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.items: OrderedDict[Hashable, Any] = OrderedDict()
        self.hits = self.misses = 0
        self.off = False

    def get(self, key: Hashable, make: Callable[[], Any]) -> Any:
        if self.off:
            return make()
        if key in self.items:
            self.items.move_to_end(key)
            self.hits += 1
            return self.items[key]
        self.misses += 1
        value = make()
        self.items[key] = value
        if len(self.items) > self.size:
            self.items.popitem(last=False)
        return value


models = Lru(MODELS)


def hashable(key: Hashable) -> bool:
    try:
        hash(key)
    except TypeError:
        return False
    return True


def compiled(kind: Any, params: Any, sim: SimulationParams) -> mujoco.MjModel:
    """A model of this plant (``kind.compile(params, sim)``) configured with sim: a copy of
    the one kept, which the caller may change."""
    key = (type(kind).__qualname__, params)
    if not hashable(key):
        return kind.compile(params, sim)
    master = models.get(key, lambda: kind.compile(params, sim))
    return configure(copy.copy(master), sim)
