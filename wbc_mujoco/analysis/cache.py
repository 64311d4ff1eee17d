"""What the analyses of one process compute again and again, kept (bounded, least recently used).

* **Compiled models.** Building a model's MJCF (dm_control) costs more than linearising it
  (0.12 s of Fig. 9's 0.16 s). The MJCF of a kind depends on its parameters only
  (``PlantKind.build(params)``); the simulation settings enter through
  ``plants.mjcf.configure`` (step, integrator) after compiling, for every kind. So one
  compiled model per (kind, parameters) serves every analysis of that plant: each gets a
  copy (``mj_copyModel``) configured with its own settings (the verdict's half-step loop
  among them).
* **Linearisations.** A plant linearised at a target depends on the kind, its parameters,
  the simulation settings, the target, the FD step and whether the full state is measured,
  never on the controller's gains: ``tune`` bisecting a gain, ``compare`` and the verdict's
  repeated analyses find the plant's part here and redo only the controller's. The arrays
  kept are read-only.

Both caches hold results of pure functions of their keys, so they never change a result;
``clear()`` empties them (tests that time or count work call it).
"""

from __future__ import annotations

import copy
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterator
from contextlib import contextmanager
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.plants.mjcf import configure

__all__ = ["LINEARISATIONS", "MODELS", "clear", "compiled", "disabled", "linearisation"]

MODELS: Final = 8  # compiled models kept (a sweep's variants give their own)
LINEARISATIONS: Final = 64  # linearised plants kept (tune: one; a verdict: four)


class _Lru:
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


_models = _Lru(MODELS)
_linearisations = _Lru(LINEARISATIONS)


def _hashable(key: Hashable) -> bool:
    try:
        hash(key)
    except TypeError:
        return False
    return True


def compiled(kind: Any, params: Any, sim: SimulationParams) -> mujoco.MjModel:
    """A model of this plant (``kind.compile(params, sim)``) configured with sim: a copy of
    the one kept, which the caller may change."""
    key = (type(kind).__qualname__, params)
    if not _hashable(key):
        return kind.compile(params, sim)
    master = _models.get(key, lambda: kind.compile(params, sim))
    return configure(copy.copy(master), sim)


def linearisation(key: Hashable, make: Callable[[], tuple[Any, ...]]) -> tuple[Any, ...]:
    """The linearisation kept under key, or make()'s (its arrays made read-only)."""
    if not _hashable(key):
        return make()

    def kept() -> tuple[Any, ...]:
        out = make()
        for value in out:
            for part in value if isinstance(value, tuple) else (value,):
                if isinstance(part, np.ndarray):
                    part.setflags(write=False)
        return out

    return _linearisations.get(key, kept)


@contextmanager
def disabled() -> Iterator[None]:
    """Nothing kept or found inside (what the analyses cost without the caches)."""
    _models.off = _linearisations.off = True
    try:
        yield
    finally:
        _models.off = _linearisations.off = False


def clear() -> None:
    """Forget every kept model and linearisation."""
    _models.items.clear()
    _linearisations.items.clear()
