"""What the analyses keep (``analysis/cache.py``) never changes a result."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.stability import analyse, closed_loop
from wbc_mujoco.analysis.tune import with_gains
from wbc_mujoco.config.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _mjb(model: mujoco.MjModel) -> bytes:
    buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return buffer.tobytes()


@pytest.mark.parametrize("name", ["fig01_ideal_actuator", "fig09_xy_translation", "fig09_3d"])
def test_a_kept_model_configured_anew_is_the_freshly_compiled_model(name: str) -> None:
    """Every model field (the whole binary model file) of a kept model configured with
    another step equals a model compiled with that step: the verdict's half-step loop."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    half = dataclasses.replace(scenario.simulation, timestep_s=0.5 * scenario.simulation.timestep_s)
    cache.clear()
    first = cache.compiled(scenario.plant_kind, scenario.plant, scenario.simulation)
    first.opt.timestep = 1.0  # the caller's copy is its own
    kept = cache.compiled(scenario.plant_kind, scenario.plant, half)
    assert _mjb(kept) == _mjb(scenario.plant_kind.compile(scenario.plant, half))
    again = cache.compiled(scenario.plant_kind, scenario.plant, scenario.simulation)
    assert _mjb(again) == _mjb(scenario.plant_kind.compile(scenario.plant, scenario.simulation))


def test_other_gains_reuse_the_plant_and_give_what_no_cache_gives() -> None:
    """tune's pattern: the same plant with other gains finds its linearisation kept (the
    kept arrays read-only), and the modes are those of an analysis that keeps nothing."""
    scenario = load_scenario(SCENARIOS / "fig01_ideal_actuator.toml")
    other = with_gains(scenario, {"z_ns_per_m": 2.0})  # Z = sqrt(k1 m1) = 3.16 by default
    assert other.controller != scenario.controller
    cache.clear()
    analyse(scenario, verdict=False)
    hits = cache._linearisations.hits
    kept = analyse(other, verdict=False)
    assert cache._linearisations.hits == hits + 1
    with cache.disabled():
        fresh = analyse(other, verdict=False)
    assert kept is not None and fresh is not None
    assert np.array_equal(kept.eigenvalues, fresh.eigenvalues)
    loop = closed_loop(other)
    with pytest.raises(ValueError, match="read-only"):
        loop.measurement[0, 0] = 1.0
