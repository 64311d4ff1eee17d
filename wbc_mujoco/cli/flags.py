"""The command line's number flags, checked by the package's one rule for numbers
(``config/checks.py``: finite, in range, representable by what consumes it) right after
parsing, before any file is read: ``inf``, ``1e300`` and ``nan`` get the same one line,
``--FLAG = VALUE: must be ...``, exit 2. ``--timestep`` and ``--horizon`` are the file's
``simulation.timestep_s`` and ``horizon_s`` and are checked as those (``commands.py``).
"""

from __future__ import annotations

import argparse
from typing import Final

from wbc_mujoco.config.checks import MAX_WAIT_S, check_count, check_number
from wbc_mujoco.errors import ParameterError, Problems

__all__ = ["FLOAT_FLAGS", "INT_FLAGS", "MAX_SPEED", "MAX_WORKERS", "check_flags"]

MAX_SPEED: Final = 1.0e6  # simulated seconds per wall second: far beyond any real-time view
MAX_WORKERS: Final = 4096  # processes or threads: more than any machine offers
MAX_EVERY: Final = 10**9  # --rrd-every: control periods (a run holds at most 1e8 steps)

# dest -> (flag, low, high, low_open, unit)
FLOAT_FLAGS: Final = {
    "controller_timeout": ("--controller-timeout", 0.0, MAX_WAIT_S, True, "s"),
    "dask_timeout": ("--dask-timeout", 0.0, MAX_WAIT_S, True, "s"),
    "speed": ("--speed", 0.0, MAX_SPEED, True, ""),
}
# dest -> (flag, low, high)
INT_FLAGS: Final = {
    "rrd_every": ("--rrd-every", 1, MAX_EVERY),
    "workers": ("--workers", 1, MAX_WORKERS),
    "threads": ("--threads", 1, MAX_WORKERS),
}


def check_flags(args: argparse.Namespace) -> None:
    """Every number flag given, checked at once (a ParameterError with a line per problem)."""
    problems = Problems()
    for dest, (flag, low, high, low_open, unit) in FLOAT_FLAGS.items():
        value = getattr(args, dest, None)
        if value is not None:
            try:
                check_number(flag, value, low, high, low_open=low_open, unit=unit)
            except ParameterError as err:
                problems.add(err)
    for dest, (flag, low, high) in INT_FLAGS.items():
        value = getattr(args, dest, None)
        if value is not None:
            problems.check(check_count, flag, value, low, high)
    problems.raise_if_any()
