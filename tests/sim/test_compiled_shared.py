"""A controller designed once (on the nominal plant) flown on dispersed plants, as
``compare`` flies it: compiled, each variant gets its own copy of the design; the runs are
the Python batch's, where the one shared controller drives every variant."""

from __future__ import annotations

import dataclasses

import pytest
from conftest import quick_fig09
from engines import run_differences

from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim import compiled
from wbc_mujoco.sim.batch import run_batch


@pytest.mark.skipif(compiled.unavailable() is not None, reason="the compiled engine needs numba")
def test_a_shared_nominal_controller_flies_compiled_as_the_python_batch_flies_it(tmp_path) -> None:  # type: ignore[no-untyped-def]
    base = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.4)
    variants = [
        apply_parameters(base, v)
        for v in ({}, {"spacecraft.appendages.left.kx_n_per_m": 8123.4, "spacecraft.bus.mass_kg": 45.5})
    ]
    nominal = base.make_controller()
    python = run_batch(variants, controller=nominal)
    fast = run_batch(variants, controller=nominal, engine="compiled")
    assert [t.meta["engine"] for t in python] == ["python"] * 2
    assert [t.meta["engine"] for t in fast] == ["compiled"] * 2, fast[0].meta.get("engine_note")
    for a, b in zip(python, fast, strict=True):
        assert not run_differences(a, b)
