"""The committed model files: ``models/{name}.xml`` for every plant a scenario uses.

The files are generated from the scenario parameters; ``wbc-mujoco models`` rewrites them
and ``wbc-mujoco models --check`` (and a test) fails when one is stale.
"""

from __future__ import annotations

from pathlib import Path

from wbc_mujoco.build import build_chain, build_spacecraft, to_xml
from wbc_mujoco.errors import ScenarioError
from wbc_mujoco.io import atomic_write_text
from wbc_mujoco.scenario import Scenario, load_scenario, scenario_files


def model_name(scenario: Scenario) -> str:
    if scenario.spacecraft is not None:
        return scenario.spacecraft.name
    assert scenario.chain is not None
    return scenario.chain.name


def model_xml(scenario: Scenario) -> str:
    """The MJCF text of a scenario's plant."""
    if scenario.spacecraft is not None:
        return to_xml(build_spacecraft(scenario.spacecraft))
    assert scenario.chain is not None
    return to_xml(build_chain(scenario.chain, ideal_actuator=scenario.actuator == "ideal"))


def models_in(scenarios_dir: str | Path) -> dict[str, str]:
    """The MJCF of each distinct plant of the scenarios, by model name.

    Raises:
        ScenarioError: if two scenarios give one name to different plants.
    """
    found: dict[str, tuple[str, Path]] = {}
    for path in scenario_files(scenarios_dir):
        scenario = load_scenario(path)
        name, xml = model_name(scenario), model_xml(scenario)
        if name in found and found[name][0] != xml:
            raise ScenarioError(
                f"{path}: model name {name!r} already names a different plant in {found[name][1]}; "
                "give this one its own name"
            )
        found.setdefault(name, (xml, path))
    return {name: xml for name, (xml, _) in sorted(found.items())}


def write_models(scenarios_dir: str | Path, models_dir: str | Path) -> list[Path]:
    """(Re)generate every model file; returns the paths written."""
    return [atomic_write_text(Path(models_dir) / f"{name}.xml", xml) for name, xml in models_in(scenarios_dir).items()]


def stale_models(scenarios_dir: str | Path, models_dir: str | Path) -> list[str]:
    """Model files that are missing or differ from what the parameters generate."""
    stale = []
    for name, xml in models_in(scenarios_dir).items():
        path = Path(models_dir) / f"{name}.xml"
        if not path.exists() or path.read_text(encoding="utf-8") != xml:
            stale.append(str(path))
    return stale
