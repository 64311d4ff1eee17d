"""Without numba (or where MuJoCo's library cannot be loaded for compiled code), asking for
the compiled engine runs the Python loop and says why: the same results, a note in the meta.
This file needs no numba: it is the test of the path a user without it takes."""

from __future__ import annotations

import dataclasses

from conftest import quick_fig09
from engines import bitwise

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim import compiled
from wbc_mujoco.sim.batch import run_batch
from wbc_mujoco.sim.run import run_scenario


def test_without_numba_the_runs_fall_back_and_say_why(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setattr(compiled, "unavailable", lambda: "numba is not installed (test)")
    scenario = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.2)
    single = run_scenario(scenario, engine="compiled")
    assert single.meta["engine"] == "python" and single.meta["engine_note"] == "numba is not installed (test)"
    assert bitwise(single, run_scenario(scenario))
    batch = run_batch([scenario, scenario], engine="compiled")
    assert all(t.meta["engine"] == "python" and "numba" in t.meta["engine_note"] for t in batch)


def test_a_missing_numba_is_named_with_the_extra_to_install(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import sys

    monkeypatch.setitem(sys.modules, "numba", None)  # import numba now raises ImportError
    compiled.unavailable.cache_clear()
    try:
        assert compiled.unavailable() == 'numba is not installed (pip install "wbc-mujoco[compiled]")'
    finally:
        compiled.unavailable.cache_clear()
