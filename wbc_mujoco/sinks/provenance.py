"""What produced a result, as flat key -> value pairs: the scenario and every parameter,
and the versions of the package and of what it runs on (for recording metadata)."""

from __future__ import annotations

import dataclasses
import json
import math
from importlib import metadata
from typing import Any

import mujoco
import numpy as np

import wbc_mujoco
from wbc_mujoco.config.scenario import Scenario

__all__ = ["no_nulls", "flatten", "scenario_parameters", "versions"]


def flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    """Dotted keys -> str / float / bool leaves of nested dataclasses, dicts and lists.

    A dataclass adds its class name under ``.type``; a list of dataclasses is indexed
    (``appendages[0].mass_kg``); other lists, None and non-finite numbers become JSON text.
    """
    out: dict[str, Any] = {}
    _flatten(value, prefix, out)
    return out


def _flatten(value: Any, prefix: str, out: dict[str, Any]) -> None:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out[f"{prefix}.type" if prefix else "type"] = type(value).__name__
        for f in dataclasses.fields(value):
            _flatten(getattr(value, f.name), f"{prefix}.{f.name}" if prefix else f.name, out)
    elif isinstance(value, dict):
        for k, v in value.items():
            _flatten(v, f"{prefix}.{k}" if prefix else str(k), out)
    elif isinstance(value, (list, tuple)) and value and all(dataclasses.is_dataclass(v) for v in value):
        for i, v in enumerate(value):
            _flatten(v, f"{prefix}[{i}]", out)
    elif isinstance(value, bool) or (isinstance(value, (int, float)) and math.isfinite(value)):
        out[prefix] = value if isinstance(value, bool) else float(value)
    else:
        out[prefix] = value if isinstance(value, str) else json.dumps(value, default=str)


def scenario_parameters(scenario: Scenario) -> dict[str, Any]:
    """Every parameter of a scenario, flat, with the controller gains actually used
    (impedances the file leaves to their Sec. 3.1 defaults are resolved)."""
    fields: dict[str, Any] = {
        "id": scenario.id,
        "title": scenario.title,
        "kind": scenario.kind,
        "horizon_s": scenario.horizon_s,
        "simulation": scenario.simulation,
        scenario.plant_kind.table: scenario.plant,
        "controller": scenario.controller,
        "reference": scenario.reference,
    }
    gains = getattr(scenario.make_controller(), "gains", None)
    if gains is not None:
        fields["controller_gains"] = gains
    return flatten({k: v for k, v in fields.items() if v is not None})


def versions() -> dict[str, str]:
    """Versions of this package and of what it runs on."""
    return {
        "wbc_mujoco": wbc_mujoco.__version__,
        "mujoco": mujoco.__version__,
        "rerun_sdk": metadata.version("rerun-sdk"),
        "numpy": np.__version__,
    }


def no_nulls(values: dict[str, Any]) -> dict[str, Any]:
    """Drop what has no value (None, flattened to the string "null") rather than show "null":
    rerun fixes a property's type per process by its name, so a "null" string would also
    clash with the number another recording logs under that name."""
    return {k: v for k, v in values.items() if v is not None and v != "null"}
