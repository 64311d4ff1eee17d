"""Sanity warnings particular to the planar spacecraft (``analysis/sanity.py`` has the rest)."""

from __future__ import annotations

from typing import Any, Final

from wbc_mujoco.analysis.sanity import SanityWarning
from wbc_mujoco.plants.planar.naming import SIDES
from wbc_mujoco.plants.planar.params import SpacecraftParams

__all__ = ["LONG_GAP_M", "PER_NODE_SHARE", "planar_sanity"]

PER_NODE_SHARE: Final = 0.5  # panels this heavy against the bus, each mass_kg a plausible panel: typed per node?
LONG_GAP_M: Final = 10.0  # a lattice segment this long is a 50 m panel at five segments


def planar_sanity(sc: SpacecraftParams, controller: Any) -> list[SanityWarning]:
    """Panels heavy against the bus (a panel's mass typed per point mass, or grams meant?),
    one panel only, segments of tens of metres (centimetres meant?), and controller design
    values that are not the plant's."""
    out = []
    panels = sum(a.mass_kg * a.n_masses for a in sc.appendages)
    per_panel = all(a.mass_kg * len(sc.appendages) <= sc.bus.mass_kg for a in sc.appendages)
    if panels > sc.bus.mass_kg or (per_panel and panels > PER_NODE_SHARE * sc.bus.mass_kg):
        fields = tuple(f"spacecraft.appendages.{a.side}.mass_kg" for a in sc.appendages)
        heavy = f"the panels' point masses total {panels:g} kg, {panels / sc.bus.mass_kg:.3g} times the bus "
        if per_panel:
            # each value is a plausible panel mass: the likely slip is a panel's mass typed per node
            nodes = ", ".join(f"{a.side} {a.n_masses}" for a in sc.appendages)
            per_node = ", ".join(f"{a.mass_kg / a.n_masses:.4g} kg" for a in sc.appendages)
            hint = (
                f"mass_kg is each point mass's, not the panel's (point masses per panel: {nodes}); "
                f"a panel of {sc.appendages[0].mass_kg:g} kg is mass_kg = {per_node}"
            )
        else:
            hint = "kilograms are expected; grams meant?"
        out.append(SanityWarning((*fields, "spacecraft.bus.mass_kg"), f"{heavy}({sc.bus.mass_kg:g} kg): {hint}"))
    if len(sc.appendages) == 1:
        missing = next(s for s in SIDES if sc.appendage(s) is None)
        out.append(
            SanityWarning(
                ("spacecraft.appendages",),
                f"one panel only (no {missing} panel): the spacecraft is asymmetric and only one tip is reported",
            )
        )
    for a in sc.appendages:
        if a.gap_m > LONG_GAP_M:
            out.append(
                SanityWarning(
                    (f"spacecraft.appendages.{a.side}.gap_m",),
                    f"segments {a.gap_m:g} m long (the panel is {a.gap_m * a.segments:g} m): metres are expected; "
                    "centimetres meant?",
                )
            )
    mismatches = getattr(controller, "mismatches", None)
    for name, given, plant in mismatches(sc) if mismatches is not None else []:
        out.append(
            SanityWarning(
                (f"controller.{name}",),
                f"= {given:g} differs from the plant's {plant:g}: the interface impedance Z0 is designed for "
                "another panel (leave it out to use the plant's own)",
            )
        )
    return out
