"""The committed model files: ``models/{name}.xml`` for every spacecraft a scenario uses.

The files are generated from the scenario parameters; ``wbc-mujoco models`` rewrites them
and ``wbc-mujoco models --check`` (and a test) fails when one is stale.
"""

from __future__ import annotations

from pathlib import Path

from wbc_mujoco.build import build_spacecraft, to_xml
from wbc_mujoco.errors import ScenarioError
from wbc_mujoco.io import atomic_write_text
from wbc_mujoco.params import SpacecraftParams
from wbc_mujoco.scenario import load_scenario, scenario_files


def spacecraft_in(scenarios_dir: str | Path) -> dict[str, SpacecraftParams]:
    """Each distinct spacecraft of the scenarios, by model name.

    Raises:
        ScenarioError: if two scenarios give one name to different spacecraft.
    """
    found: dict[str, tuple[SpacecraftParams, Path]] = {}
    for path in scenario_files(scenarios_dir):
        params = load_scenario(path).spacecraft
        if params.name in found and found[params.name][0] != params:
            raise ScenarioError(
                f"{path}: spacecraft.name = {params.name!r}: already names a different spacecraft in "
                f"{found[params.name][1]}; give this one its own name"
            )
        found.setdefault(params.name, (params, path))
    return {name: params for name, (params, _) in sorted(found.items())}


def model_xml(params: SpacecraftParams) -> str:
    return to_xml(build_spacecraft(params))


def write_models(scenarios_dir: str | Path, models_dir: str | Path) -> list[Path]:
    """(Re)generate every model file; returns the paths written."""
    return [
        atomic_write_text(Path(models_dir) / f"{name}.xml", model_xml(params))
        for name, params in spacecraft_in(scenarios_dir).items()
    ]


def stale_models(scenarios_dir: str | Path, models_dir: str | Path) -> list[str]:
    """Model files that are missing or differ from what the parameters generate."""
    stale = []
    for name, params in spacecraft_in(scenarios_dir).items():
        path = Path(models_dir) / f"{name}.xml"
        if not path.exists() or path.read_text(encoding="utf-8") != model_xml(params):
            stale.append(str(path))
    return stale
