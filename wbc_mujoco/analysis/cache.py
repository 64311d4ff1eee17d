"""What the analyses of one process compute again and again, kept (bounded, least recently used).

* **Compiled models** (``plants/model_cache.py``, shared with the runs): one compiled model
  per (kind, parameters) serves every run and analysis of that plant, each a copy
  configured with its own settings (the verdict's half-step loop among them).
* **Linearisations.** A plant linearised at a target depends on the kind, its parameters,
  the simulation settings, the target, the FD step and whether the full state is measured,
  never on the controller's gains: ``tune`` bisecting a gain, ``compare`` and the verdict's
  repeated analyses find the plant's part here and redo only the controller's. The arrays
  kept are read-only.

Both caches hold results of pure functions of their keys, so they never change a result;
``clear()`` empties them (tests that time or count work call it).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterator
from contextlib import contextmanager
from typing import Any, Final

import numpy as np

from wbc_mujoco.plants.model_cache import MODELS, Lru, compiled, hashable, models

__all__ = ["LINEARISATIONS", "MODELS", "clear", "compiled", "disabled", "linearisation"]

LINEARISATIONS: Final = 64  # linearised plants kept (tune: one; a verdict: four)

_models = models  # the compiled models, kept with the runs' (plants/model_cache.py)
_linearisations = Lru(LINEARISATIONS)


def linearisation(key: Hashable, make: Callable[[], tuple[Any, ...]]) -> tuple[Any, ...]:
    """The linearisation kept under key, or make()'s (its arrays made read-only)."""
    if not hashable(key):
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
