"""The default place a sweep's chunks run: a pool of worker processes over the cores.

Workers are spawned (MuJoCo's threads and fork do not mix), ignore Ctrl-C (the parent
stops them itself, at once) and run their linear algebra on one thread each: the sweep's
parallelism is its processes, and a BLAS thread pool per process on top of them is
oversubscription. On the 2-core machine under load, a 98 x 98 ``eigvals`` (the eigen-
analysis of each run) took 190 ms with OpenBLAS's 2 threads and 11 ms with one.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Final

__all__ = ["SINGLE_THREAD_ENV", "default_executor", "single_threaded_blas", "stop_now"]

SINGLE_THREAD_ENV: Final = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _ignore_ctrl_c() -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (it stops the workers itself)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextmanager
def single_threaded_blas(active: bool = True) -> Iterator[None]:
    """Processes started inside get one BLAS thread each (unless the user chose a number)."""
    changed = [name for name in SINGLE_THREAD_ENV if name not in os.environ] if active else []
    for name in changed:
        os.environ[name] = "1"
    try:
        yield
    finally:
        for name in changed:
            os.environ.pop(name, None)


def default_executor(n_chunks: int, workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool over the cores (spawned: MuJoCo's threads and fork do not mix)."""
    n = workers or os.cpu_count() or 1
    return ProcessPoolExecutor(
        max_workers=max(1, min(n, n_chunks)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_ignore_ctrl_c,
    )


def stop_now(pool: ProcessPoolExecutor) -> None:
    """End a pool at once: queued chunks are cancelled, running ones killed. They have no
    file yet, so a resumed sweep runs them again; finished chunks are already on disk."""
    processes = list(getattr(pool, "_processes", {}).values())  # no public way to stop a running call
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join()
