"""The configuration a run flies, every value with its source (``run --show-config``, the
JSON summary's ``resolved``).

Sources: ``file`` (the scenario file gave it), ``default`` (the field's default), ``derived``
(computed from the plant or other values: gains and impedances of a controller's design
rule, the bus inertia, the corner thrusters), ``inherited`` (taken from a group: a jet of
an explicit thruster set from ``[actuators.thrusters]``), ``command line`` (``--timestep``,
``--integrator``, ``--horizon``). A derived gain the gain check lowered
(``analysis/gain_check.py``) is ``derived`` with a ``note`` that says from what.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from wbc_mujoco.config.scenario import Scenario

__all__ = ["format_resolved", "resolved"]


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value if isinstance(value, (int, float, str, bool, type(None), list)) else str(value)


def _entry(value: Any, source: str, note: str | None = None) -> dict[str, Any]:
    out = {"value": _plain(value), "source": source}
    return out if note is None else {**out, "note": note}


def _dataclass(prefix: str, obj: Any, given: frozenset[str]) -> dict[str, dict[str, Any]]:
    out = {}
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            out |= _dataclass(f"{prefix}.{f.name}", value, given)
        else:
            name = f"{prefix}.{f.name}"
            out[name] = _entry(value, "file" if name in given else "default")
    return out


def resolved(
    scenario: Scenario, *, lowered: dict[str, float] | None = None, overrides: frozenset[str] = frozenset()
) -> dict[str, dict[str, Any]]:
    """Dotted name -> {value, source[, note]} of every effective parameter of the run.

    Args:
        scenario: the scenario as flown (after the gain check).
        lowered: controller field -> the value the design rule gave, for each derived gain
            the gain check lowered (or impedance it raised).
        overrides: the dotted names the command line set.
    """
    given, lowered = scenario.given, lowered or {}

    def source(name: str, fallback: str = "default") -> str:
        return "command line" if name in overrides else ("file" if name in given else fallback)

    out: dict[str, dict[str, Any]] = {"horizon_s": _entry(scenario.horizon_s, source("horizon_s"))}
    for f in dataclasses.fields(scenario.simulation):
        name = f"simulation.{f.name}"
        alias = "simulation.control_period_s" if f.name == "control_period_steps" else name
        out[name] = _entry(getattr(scenario.simulation, f.name), source(alias) if alias in given else source(name))
    kind = scenario.plant_kind
    plant = getattr(kind, "resolved", None)
    if plant is not None:
        out |= {name: _entry(value, src) for name, (value, src) in plant(scenario.plant, given).items()}
    else:
        out |= _dataclass(kind.table, scenario.plant, given)
    spec = scenario.controller
    effective = getattr(spec, "resolved_fields", None)
    values = {} if effective is None else effective(scenario.plant)
    out["controller.type"] = _entry(
        next((k for k, v in kind.controllers.items() if isinstance(spec, v)), type(spec).__name__),
        source("controller.type"),
    )
    for f in dataclasses.fields(spec):
        name, value = f"controller.{f.name}", getattr(spec, f.name)
        if f.name in lowered:
            note = (
                f"lowered by the gain check from {lowered[f.name]:.6g} (a gain margin of 2)"
                if value < lowered[f.name]
                else f"raised by the gain check from {lowered[f.name]:.6g} (the loop could not be made stable)"
            )
            out[name] = _entry(value, "derived", note)
        elif name in given:
            out[name] = _entry(value, "file")
        elif value is None:
            out[name] = _entry(values.get(f.name), "derived")
        else:
            out[name] = _entry(value, "default")
    for axis, signal in zip(kind.axes, scenario.reference.axes, strict=True):
        name = f"reference.{axis}"
        out[name] = _entry(signal, "file" if any(g.startswith(f"{name}.") for g in given) else "default")
    return out


def format_resolved(table: dict[str, dict[str, Any]]) -> list[str]:
    """One line per parameter: ``name = value  [source]`` (and its note)."""
    width = max(len(n) for n in table)
    lines = []
    for name, e in table.items():
        value = e["value"]
        shown = f"{value:.6g}" if isinstance(value, float) else repr(value) if isinstance(value, str) else str(value)
        note = f" ({e['note']})" if "note" in e else ""
        lines.append(f"  {name:<{width}} = {shown}  [{e['source']}]{note}")
    return lines
