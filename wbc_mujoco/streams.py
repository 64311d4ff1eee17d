"""Seeded random streams: one generator per simulation and purpose, from the run's seed.

A run's seed (``[simulation] seed``, ``run.seed`` in the JSON) decides every random draw of
that run. Each purpose (the sensor noise, the actuators' thrust errors) has its own
stream, ``SeedSequence(seed, spawn_key=(purpose,))``, so adding noise to a sensor does not
change the thrust errors a run draws, and the other way round. A simulation's streams
depend only on its own seed, never on its place in a batch: simulation i of a sweep draws
what a single run of that variant draws. Variants with equal seeds draw equal numbers
(common random numbers: a sweep over a noise level compares like with like); variants
with different seeds draw independent streams.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import Final

import numpy as np

from wbc_mujoco.config.checks import MAX_SEED
from wbc_mujoco.errors import ParameterError

__all__ = ["ACTUATORS", "SENSORS", "generators", "seeds_for"]

SENSORS: Final = 0
ACTUATORS: Final = 1


def generators(seeds: Sequence[int] | np.ndarray, purpose: int) -> list[np.random.Generator]:
    """One PCG64 generator per simulation for this purpose (``SENSORS``, ``ACTUATORS``).

    Args:
        seeds: (B,) each simulation's seed, integers >= 0.
        purpose: which stream of each seed.
    """
    return [np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(s), spawn_key=(purpose,)))) for s in seeds]


def _seed_ok(value: object) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)) and 0 <= value <= MAX_SEED


def seeds_for(seeds: object, nsim: int, name: str = "seed") -> np.ndarray:
    """(nsim,) int64 seeds from one seed (every simulation's) or one per simulation.

    Raises:
        ParameterError: not an integer from 0 to ``MAX_SEED`` (a bool, a float, a string,
            2**64), or not one per simulation; the one line names ``name``.
    """
    allowed = f"must be an integer from 0 to {MAX_SEED}"
    if _seed_ok(seeds):
        return np.full(nsim, int(seeds), dtype=np.int64)  # type: ignore[call-overload]
    if isinstance(seeds, np.ndarray) and seeds.ndim == 0:
        return seeds_for(seeds.item(), nsim, name)
    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, (Sequence, np.ndarray)):
        raise ParameterError(name, seeds, f"{allowed}, or a list of one per simulation ({nsim})")
    values = list(seeds)
    if len(values) != nsim:
        raise ParameterError(name, values, f"needs one seed per simulation ({nsim})")
    for i, v in enumerate(values):
        if not _seed_ok(v):
            raise ParameterError(f"{name}[{i}]" if nsim > 1 else name, v, allowed)
    return np.array([int(v) for v in values], dtype=np.int64)
