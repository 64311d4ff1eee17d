"""The committed model files are exactly what the parameters generate."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from conftest import MODELS, SCENARIOS

from wbc_mujoco.plants.files import models_in, stale_models, write_models


@pytest.mark.slow
def test_committed_models_are_fresh() -> None:
    assert stale_models(SCENARIOS, MODELS) == [], "run: wbc-mujoco models"


@pytest.mark.slow
def test_every_spacecraft_of_the_scenarios_has_a_model_file() -> None:
    for name in models_in(SCENARIOS):
        assert (MODELS / f"{name}.xml").is_file()


def test_a_changed_parameter_makes_the_model_stale(tmp_path: Path) -> None:
    scenarios, models = tmp_path / "scenarios", tmp_path / "models"
    scenarios.mkdir()
    shutil.copy(SCENARIOS / "fig09_xy_translation.toml", scenarios)
    write_models(scenarios, models)
    assert stale_models(scenarios, models) == []
    path = scenarios / "fig09_xy_translation.toml"
    path.write_text(path.read_text().replace("kd_n_per_m = 10000.0", "kd_n_per_m = 10001.0", 1))
    assert stale_models(scenarios, models) == [str(models / "table1.xml")]
