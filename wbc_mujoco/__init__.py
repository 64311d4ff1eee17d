"""wbc-mujoco: a MuJoCo testbed for wave-based control of flexible spacecraft.

Data flows one way (``docs/architecture.md``): scenario file (``config``) -> plant kind
(``plants``) -> MJCF -> session (``sim``: sensors -> ``sensing`` -> controller
(``controllers``) -> ``actuators`` -> physics) -> trajectory -> ``analysis``, ``sinks``,
``studies``.

The public API is re-exported here lazily (importing ``wbc_mujoco`` stays cheap and free
of MuJoCo until a name that needs it is used).
"""

from __future__ import annotations

import importlib
import os
from typing import Any

# dm_control picks and initialises a renderer when it is imported (GLFW by default, which
# warns on a machine without a display); the testbed renders nothing through dm_control
# (figures are matplotlib, recordings Rerun, `view` opens MuJoCo's own viewer), so unless
# the user chose a backend, none.
os.environ.setdefault("MUJOCO_GL", "disable")

__version__ = "0.1.0"

_API = {
    "Scenario": "wbc_mujoco.config.scenario",
    "load_scenario": "wbc_mujoco.config.scenario",
    "scenario_files": "wbc_mujoco.config.scenario",
    "load_sweep": "wbc_mujoco.config.sweep",
    "plant_kind": "wbc_mujoco.plants",
    "Observation": "wbc_mujoco.sensing.observation",
    "Controller": "wbc_mujoco.controllers.base",
    "ForceWbc": "wbc_mujoco.controllers.force_wbc",
    "Session": "wbc_mujoco.sim.session",
    "SinglePlant": "wbc_mujoco.sim.plant",
    "BatchPlant": "wbc_mujoco.sim.plant",
    "run_loop": "wbc_mujoco.sim.loop",
    "run_scenario": "wbc_mujoco.sim.run",
    "simulate": "wbc_mujoco.sim.run",
    "run_batch": "wbc_mujoco.sim.batch",
    "Trajectory": "wbc_mujoco.sim.trajectory",
    "analyse": "wbc_mujoco.analysis.stability",
    "summarize": "wbc_mujoco.sinks.summary",
    "WbcError": "wbc_mujoco.errors",
    "ScenarioError": "wbc_mujoco.errors",
    "ParameterError": "wbc_mujoco.errors",
    "SimulationDiverged": "wbc_mujoco.errors",
}

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str) -> Any:
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'wbc_mujoco' has no attribute {name!r}")
