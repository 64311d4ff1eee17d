"""One BLAS thread for the analyses' small dense matrices.

The closed loops here are 10-400 states: an ``eig`` of 98 x 98 takes 20 ms on one thread
and 190 ms with OpenBLAS's two on the shared 2-core machine under load (its threads spin
against the other processes), and hardly less on a quiet one. The analyses' parallelism is
elsewhere (C threads in the rollout, processes in sweeps), so ``analyse`` and the command
line run their linear algebra on one thread (``threadpoolctl``; a no-op where it finds no
BLAS it knows).
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from typing import Any

__all__ = ["one_thread"]

_controller: Any = None


def one_thread() -> AbstractContextManager[Any]:
    """A context in which BLAS runs on one thread (the controller is found once per process)."""
    global _controller
    from threadpoolctl import ThreadpoolController

    if _controller is None:
        _controller = ThreadpoolController()
    return _controller.limit(limits=1, user_api="blas")
