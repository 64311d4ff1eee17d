"""What variants of one six-DOF spacecraft may differ in and still share one compiled model:
the masses (and with them the dumbbells' inertia m h^2 / 4), every spring's stiffness and
damping, which go into a ``mujoco.batch.Batch``'s per-simulation model fields
(``sim/batch.py``). The bus inertia tensor, the geometry (spacing, thickness, bus bar) and
the cross webs' presence decide the structure."""

from __future__ import annotations

import dataclasses
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.plants.mjcf import model_value
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.lattice import dumbbell_inertia_kgm2, spacecraft_springs
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params

__all__ = ["BUS_MODEL_FIELDS", "PANEL_MODEL_FIELDS", "model_fields", "structure"]

BUS_MODEL_FIELDS: Final = ("mass_kg",)
PANEL_MODEL_FIELDS: Final = ("mass_kg", "kx_n_per_m", "ky_n_per_m", "kd_n_per_m", "web_x_n_per_m", "damping_ns_per_m")


def structure(sc: Spacecraft6Params) -> tuple[Any, ...]:
    """Everything but the per-simulation fields: equal structures can share a batch. (The
    web across a column is structural only in whether it is there: 0 leaves it out.)"""
    bus = {k: v for k, v in dataclasses.asdict(sc.bus).items() if k not in BUS_MODEL_FIELDS}
    panels = []
    for panel in sc.panels:
        fields = {k: v for k, v in dataclasses.asdict(panel).items() if k not in PANEL_MODEL_FIELDS}
        fields["web_y_n_per_m"] = panel.web_y_n_per_m > 0.0
        panels.append(tuple(sorted(fields.items())))
    return sc.name, tuple(sorted(bus.items())), tuple(panels), sc.structures  # the other models: whole


def model_fields(model: mujoco.MjModel, params: Spacecraft6Params) -> dict[str, np.ndarray]:
    """The values a compiled model of params has in body_mass, body_inertia, tendon_stiffness
    and tendon_damping (the parameters as the model file writes them: 15 digits)."""
    out = {name: getattr(model, name).copy() for name in ("body_mass", "body_inertia", "tendon_stiffness")}
    out["tendon_damping"] = model.tendon_damping.copy()
    out["body_mass"][model.body(nm.BUS_BODY).id] = model_value(params.bus.mass_kg)
    for panel in params.panels:
        inertia = [model_value(v) for v in dumbbell_inertia_kgm2(panel)]
        for j in range(1, panel.segments + 1):
            for row in nm.ROWS:
                body = model.body(nm.node_body(panel.side, j, row)).id
                out["body_mass"][body] = model_value(panel.mass_kg)
                out["body_inertia"][body] = inertia
    for spring in spacecraft_springs(params):
        tendon = model.tendon(spring.name).id
        out["tendon_stiffness"][tendon] = model_value(spring.stiffness_n_per_m)
        out["tendon_damping"][tendon] = model_value(spring.damping_ns_per_m)
    return out
