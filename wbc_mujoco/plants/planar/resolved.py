"""Every effective parameter of a planar spacecraft and where it came from (``run
--show-config``, the JSON's ``resolved``): ``file`` (the scenario gave it), ``default`` (the
dataclass's), ``derived`` (computed from other values: the bus inertia from its mass and
bar, the corner thrusters' positions from the bus box) or ``inherited`` (a jet of an
explicit thruster set that takes its ``[actuators.thrusters]`` group's value)."""

from __future__ import annotations

import dataclasses
from collections.abc import Set
from typing import Any

from wbc_mujoco.actuators.thrusters import PER_JET
from wbc_mujoco.config.schema import fields
from wbc_mujoco.plants.planar.build import thruster_set
from wbc_mujoco.plants.planar.params import AppendageParams, SpacecraftParams

__all__ = ["Entry", "resolved_spacecraft"]

Entry = tuple[Any, str]  # (value, source)


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def resolved_spacecraft(sc: SpacecraftParams, given: Set[str]) -> dict[str, Entry]:
    """Dotted name -> (value, source) of every parameter of the plant, its actuators and sensors."""
    out: dict[str, Entry] = {}

    def put(name: str, value: Any, source: str | None = None) -> None:
        out[name] = (_plain(value), source or ("file" if name in given else "default"))

    def table(prefix: str, obj: Any, skip: tuple[str, ...] = ()) -> None:
        for f in dataclasses.fields(obj):
            if f.name not in skip and not dataclasses.is_dataclass(getattr(obj, f.name)):
                put(f"{prefix}.{f.name}", getattr(obj, f.name))

    put("spacecraft.name", sc.name)
    table("spacecraft.bus", sc.bus)
    if "spacecraft.bus.inertia_kgm2" not in given:
        put("spacecraft.bus.inertia_kgm2", sc.bus.inertia, "derived")  # m0 h^2 / 12, a thin bar
    for a in sc.appendages:
        for f in fields(AppendageParams):
            if f != "side":
                put(f"spacecraft.appendages.{a.side}.{f}", getattr(a, f))
    act = sc.actuators
    put("actuators.forces", act.forces)
    put("actuators.torque", act.torque)
    for part in ("saturation", "wheel"):
        if getattr(act, part) is not None:
            table(f"actuators.{part}", getattr(act, part))
    group = act.thrusters
    jets = thruster_set(sc)
    if group is not None and jets is not None:
        table("actuators.thrusters", group, skip=("set",))
        for i, jet in enumerate(jets.thrusters):
            where = f"actuators.thrusters.set[{i}]"
            for f in ("name", "position_m", "direction"):
                put(f"{where}.{f}", getattr(jet, f), None if group.set else "derived")
            for f in PER_JET:
                source = "inherited" if f"actuators.thrusters.{f}" in given else "default"
                put(f"{where}.{f}", getattr(jet, f), "file" if f"{where}.{f}" in given else source)
    put("sensors.noise_scale", sc.sensors.noise_scale)
    for name, spec in sc.sensors.specs:
        table(f"sensors.{name}", spec)
    return out
