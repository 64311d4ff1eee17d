"""The environments' inputs checked as the package checks a file's fields: an action (or a
command) and a seed. Each problem is a ``ParameterError`` with one line naming the
argument, the value and what is allowed (``config/checks.py``'s rule), never numpy's or
Gymnasium's own error: a wrong shape, ``None``, a string, a NaN or an inf, a seed of 2**64.
"""

from __future__ import annotations

import numpy as np

from wbc_mujoco.config.checks import check_array
from wbc_mujoco.streams import seeds_for

__all__ = ["batch_of", "check_seed"]


def batch_of(value: object, nsim: int, size: int, name: str = "action") -> np.ndarray:
    """(nsim, size) finite float64 (``config.checks.check_array``)."""
    return check_array(name, value, nsim, size)


def check_seed(seed: object, nsim: int = 1) -> np.ndarray | None:
    """None, or the (nsim,) seeds of ``seed`` (one for all, or one each; ``streams.seeds_for``)."""
    return None if seed is None else seeds_for(seed, nsim, "seed")
