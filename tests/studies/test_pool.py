"""The default worker pool: its processes get one BLAS thread each, the parent keeps its own."""

from __future__ import annotations

import os

import pytest

from wbc_mujoco.studies.pool import SINGLE_THREAD_ENV, default_executor, single_threaded_blas


def _threads_setting() -> dict[str, str | None]:
    return {name: os.environ.get(name) for name in SINGLE_THREAD_ENV}


def test_workers_started_in_the_pool_run_single_threaded_blas(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in SINGLE_THREAD_ENV:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("MKL_NUM_THREADS", "3")  # a number the user chose is theirs
    with single_threaded_blas(), default_executor(1, workers=1) as pool:
        child = pool.submit(_threads_setting).result()
    assert child == {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "3"}
    assert _threads_setting() == {"OPENBLAS_NUM_THREADS": None, "OMP_NUM_THREADS": None, "MKL_NUM_THREADS": "3"}
