"""Exit statuses of ``wbc-mujoco`` (docs/errors.md; docs/settling_and_verdicts.md)."""

from typing import Final

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_CONTROLLER",
    "EXIT_DIVERGED",
    "EXIT_INTERRUPTED",
    "EXIT_NO_DISPLAY",
    "EXIT_OK",
    "EXIT_STALE",
    "EXIT_UNSETTLED",
    "EXIT_UNSTABLE",
]

EXIT_OK: Final = 0
EXIT_STALE: Final = 1  # models --check: a committed model file is stale
EXIT_BAD_INPUT: Final = 2  # bad input, or an output that cannot be written
EXIT_DIVERGED: Final = 3
EXIT_CONTROLLER: Final = 4  # run --controller: the external controller failed (a partial run, nothing written)
EXIT_NO_DISPLAY: Final = 5  # view: no display to open MuJoCo's viewer on
EXIT_UNSTABLE: Final = 6  # --fail-on-unstable: the analysis calls the closed loop unstable
EXIT_UNSETTLED: Final = 7  # run --fail-on-unsettled: the run did not settle within its horizon
EXIT_INTERRUPTED: Final = 130
