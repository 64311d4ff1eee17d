"""Small scenarios for the margin tests: each kind with few segments, force WBC and rigid PD."""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

from conftest import SCENARIOS

from wbc_mujoco.analysis.loops import Loops, scenario_loops
from wbc_mujoco.config.scenario import Scenario, load_scenario

RIGID_PD = '[controller]\ntype = "rigid_pd"\nnatural_frequency_rad_s = 2.0\ndamping_ratio = 0.7\n\n'
BASES = {"chain": "fig05_force_wbc_k0_50.toml", "planar": "fig09_xy_translation.toml", "six": "fig09_3d.toml"}
CASES = ("chain-force_wbc", "chain-rigid_pd", "planar-force_wbc", "planar-rigid_pd", "six-force_wbc")


def case_text(case: str) -> str:
    """The scenario file of a case: its base with 2 segments per appendage and its controller."""
    kind, controller = case.split("-")
    text = (SCENARIOS / BASES[kind]).read_text().replace("segments = 5", "segments = 2")
    if controller == "rigid_pd":
        text = re.sub(r"\[controller\]\n.*?\n\n", RIGID_PD, text, count=1, flags=re.S)
        assert 'type = "rigid_pd"' in text
    return text


def write_case(case: str, directory: Path, horizon_s: float | None = None, delay_steps: int = 0) -> Path:
    text = case_text(case)
    if horizon_s is not None:
        text = re.sub(r"^horizon_s = .*$", f"horizon_s = {horizon_s}", text, count=1, flags=re.M)
    if delay_steps:
        delay = f"control_period_steps = 1\ncomputation_delay_steps = {delay_steps}"
        text = text.replace("control_period_steps = 1", delay)
    path = directory / f"{case}.toml"
    path.write_text(text, encoding="utf-8")
    return path


@cache
def case_scenario(case: str) -> Scenario:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        return load_scenario(write_case(case, Path(d)))


@cache
def case_loops(case: str) -> Loops:
    return scenario_loops(case_scenario(case))
