"""Rerun recording (``.rrd``) of a run: what every kind's recording shares, and the writer
that asks the run's kind for its own (``PlantKind.recorder``).

The planar spacecraft's recording is ``plants/planar/recording.py`` (its scene
``plants/planar/rerun_scene.py``), the six-DOF one's ``plants/spacecraft6/recording.py``;
both use this module's timeline, application id and defaults, and ``sinks/rerun_blueprint.py``,
``sinks/window.py``, ``sinks/palette.py`` and ``sinks/hardware_drawing.py``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Final

import numpy as np

from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.palette import TENSION_COMPRESSED, TENSION_NEUTRAL, TENSION_STRETCHED

__all__ = [
    "APP_ID",
    "DEFAULT_EVERY",
    "DEFAULT_FPS",
    "DEFAULT_TAIL_BIN",
    "DEFAULT_TAIL_FPS",
    "TENSION_COMPRESSED",
    "TENSION_NEUTRAL",
    "TENSION_STRETCHED",
    "TIMELINE",
    "check_count",
    "check_rate",
    "write_recording",
]

TIMELINE: Final = "sim_time"
APP_ID: Final = "wbc-mujoco"
DEFAULT_FPS: Final = 50.0
DEFAULT_TAIL_FPS: Final = 10.0
DEFAULT_EVERY: Final = 1
DEFAULT_TAIL_BIN: Final = 50


def write_recording(traj: Trajectory, params: Any, path: str | Path, *args: Any, **kwargs: Any) -> Path:
    """Write the .rrd of a run with its kind's recorder, atomically; ``NotSupported`` (one
    line) for a kind that records nothing. Arguments as the kind's writer takes them."""
    return plant_kind(traj.meta["kind"]).recorder()(traj, params, path, *args, **kwargs)


def check_count(name: str, value: object) -> int:
    """A recorder's whole number of control periods (``every``, ``tail_bin``), or one line."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ParameterError(name, value, "must be a whole number of control periods >= 1")
    return int(value)


def check_rate(name: str, value: object) -> float:
    """A recorder's frames per second of simulated time (``fps``, ``tail_fps``), or one line."""
    if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ParameterError(name, value, "must be a finite number > 0")
    return float(value)
