"""Many independent simulations, each a compiled run, on a pool of threads.

The kernel releases the GIL (``nogil``) for a whole segment of control periods, so
threads run simulations truly in parallel; between segments a thread takes the GIL only
for the health monitor's check (every ``WARNING_CHECK_PERIODS`` periods). Each simulation
has its own ``MjModel`` and ``MjData`` and runs its whole horizon without waiting for the
others (no lockstep, unlike ``mujoco.batch.Batch``): a thread takes the next simulation
when it finishes one.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.sim.compiled.loop import run_compiled
from wbc_mujoco.sim.loop import LoopRecord, Progress
from wbc_mujoco.sim.session import Session

__all__ = ["run_many"]


def run_many(
    jobs: Sequence[tuple[Session, Controller]], nthread: int = 1, progress: Progress | None = None
) -> list[LoopRecord]:
    """The record of each (session, controller), run compiled on nthread threads.

    Raises:
        Refusal: a job has no compiled form (found before any runs, by ``loop.plan``).
    """
    from wbc_mujoco.sim.compiled.loop import plan

    for session, controller in jobs:
        plan(session, controller)
    lock = threading.Lock()
    done = [0]

    def one(job: tuple[Session, Controller]) -> LoopRecord:
        record = run_compiled(*job)
        if progress is not None:
            with lock:
                done[0] += 1
                progress(done[0] / len(jobs))
        return record

    if nthread <= 1 or len(jobs) <= 1:
        return [one(job) for job in jobs]
    with ThreadPoolExecutor(max_workers=min(nthread, len(jobs))) as pool:
        return list(pool.map(one, jobs))
