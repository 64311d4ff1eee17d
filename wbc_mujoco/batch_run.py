"""Many variants of a spacecraft scenario in lockstep, in one ``mujoco.batch.Batch``.

Variants that differ only in masses, the bus inertia, spring stiffnesses and damping
share one compiled model: their values go into the batch's per-simulation model fields
(``Batch.expand``: ``body_mass``, ``body_inertia``, ``tendon_stiffness``,
``tendon_damping``), and ``Batch.set_const`` recomputes what the compiler derives from
the masses (``body_subtreemass``, ``dof_invweight0``, ``dof_M0``, ...), so every
simulation's model equals a freshly compiled model of its variant (tested field by field).
Controller gains are per-variant rows of the batch-first controller, and each variant's
load-cell calibration (the root springs' k and b) is its own. Everything else (segments,
geometry, integrator, step, horizon, reference, controller switches) decides the
structure: variants that differ there go to separate batches (``batch_key``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco import naming as nm
from wbc_mujoco.build import build_spacecraft, compile_model, model_value, spacecraft_springs
from wbc_mujoco.controller_specs import PlanarForceWbcSpec
from wbc_mujoco.controllers.force_wbc import ForceWbc
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.params import SpacecraftParams
from wbc_mujoco.plant import BatchPlant
from wbc_mujoco.runner import Progress, run_loop
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.sensors import SpacecraftSensors
from wbc_mujoco.simulate import WaveTap, configure, mass_names, n_periods_for, spacecraft_truth, tip_indices
from wbc_mujoco.trajectory import Trajectory

# Parameters that are per-simulation model fields of one batch.
BUS_MODEL_FIELDS: Final = ("mass_kg", "inertia_kgm2")
APPENDAGE_MODEL_FIELDS: Final = ("mass_kg", "kx_n_per_m", "ky_n_per_m", "kd_n_per_m", "damping_ns_per_m")
# Gains of the planar force WBC that are per-variant rows of one batched controller.
CONTROLLER_GAIN_FIELDS: Final = tuple(
    f.name for f in dataclasses.fields(PlanarForceWbcSpec) if f.type in ("float", "float | None")
)
_PLACEHOLDER: Final = 1.0


def batch_key(scenario: Scenario) -> str:
    """What variants sharing one batch must have in common (a string; equal = same batch)."""
    sc = scenario.spacecraft
    if sc is None:
        raise ParameterError("kind", scenario.kind, "batched runs are made of spacecraft scenarios")
    bus = dataclasses.replace(sc.bus, **dict.fromkeys(BUS_MODEL_FIELDS, _PLACEHOLDER))
    apps = tuple(dataclasses.replace(a, **dict.fromkeys(APPENDAGE_MODEL_FIELDS, _PLACEHOLDER)) for a in sc.appendages)
    ctrl = scenario.controller
    switches = (
        {k: v for k, v in dataclasses.asdict(ctrl).items() if k not in CONTROLLER_GAIN_FIELDS}
        if isinstance(ctrl, PlanarForceWbcSpec)
        else dataclasses.asdict(ctrl)  # type: ignore[call-overload]
    )
    structure = dataclasses.replace(sc, bus=bus, appendages=apps)
    return repr((structure, type(ctrl).__name__, switches, scenario.simulation, scenario.reference, scenario.horizon_s))


def model_fields(model: mujoco.MjModel, params: SpacecraftParams) -> dict[str, np.ndarray]:
    """The values a compiled model of params has in body_mass, body_inertia, tendon_stiffness
    and tendon_damping (the parameters as the model file writes them: 15 digits)."""
    out = {name: getattr(model, name).copy() for name in ("body_mass", "body_inertia", "tendon_stiffness")}
    out["tendon_damping"] = model.tendon_damping.copy()
    bus = model.body(nm.BUS_BODY).id
    out["body_mass"][bus] = model_value(params.bus.mass_kg)
    out["body_inertia"][bus] = model_value(params.bus.inertia)
    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                out["body_mass"][model.body(nm.mass_body(app.side, j, row)).id] = model_value(app.mass_kg)
    for spring in spacecraft_springs(params):
        tendon = model.tendon(spring.name).id
        out["tendon_stiffness"][tendon] = model_value(spring.stiffness_n_per_m)
        out["tendon_damping"][tendon] = model_value(spring.damping_ns_per_m)
    return out


def set_variant_models(batch: mujoco.batch.Batch, model: mujoco.MjModel, variants: Sequence[SpacecraftParams]) -> None:
    """Write each variant's masses and springs into the batch's per-simulation model fields.

    A field is expanded only if some variant differs from the compiled model; when a mass or
    inertia changes, set_const() makes the derived constants follow, per simulation.
    """
    per_sim = [model_fields(model, v) for v in variants]
    for name in per_sim[0]:
        values = np.stack([f[name] for f in per_sim])
        if not np.array_equal(values, np.broadcast_to(getattr(model, name), values.shape)):
            batch.expand(name)[:] = values
    if batch.expanded("body_mass") is not None or batch.expanded("body_inertia") is not None:
        batch.set_const()


def _field(batch: mujoco.batch.Batch, model: mujoco.MjModel, name: str) -> np.ndarray:
    expanded = batch.expanded(name)
    return (
        np.broadcast_to(getattr(model, name), (batch.nsim, *getattr(model, name).shape))
        if expanded is None
        else expanded
    )


def run_batch(
    scenarios: Sequence[Scenario],
    nthread: int = 1,
    all_masses: bool = False,
    progress: Progress | None = None,
) -> list[Trajectory]:
    """Run variants of one structure (equal ``batch_key``) in one Batch, from rest.

    Args:
        scenarios: the variants.
        nthread: C threads that step the batch (0: MuJoCo's default).
        all_masses: record every point mass (as a single run does); by default only the
            tips' masses, which is all the metrics need and a fifth of the memory.
        progress: called with the completed fraction.

    Returns:
        One trajectory per variant, each cut where that variant diverged, with the meta a
        single run gives (``simulate_spacecraft``).
    """
    if not scenarios:
        return []
    keys = {batch_key(s) for s in scenarios}
    if len(keys) != 1:
        raise ParameterError("scenarios", len(keys), "variants of one batch must share their structure (batch_key)")
    base = scenarios[0]
    params = base.spacecraft
    assert params is not None
    sim = base.simulation
    model = configure(compile_model(build_spacecraft(params)), sim)
    plant = BatchPlant(model, len(scenarios), nthread)
    set_variant_models(plant.batch, model, [s.spacecraft for s in scenarios])  # type: ignore[misc]
    sensors = SpacecraftSensors(model)
    sensors.calibrate(_field(plant.batch, model, "tendon_stiffness"), _field(plant.batch, model, "tendon_damping"))
    specs = [s.controller for s in scenarios]
    if isinstance(base.controller, PlanarForceWbcSpec):
        gains = [spec.gains(s.spacecraft.bus) for spec, s in zip(specs, scenarios, strict=True)]  # type: ignore[union-attr, attr-defined]
        controller = ForceWbc.batched(gains, base.reference)
    else:  # other controllers have no per-variant gains: batch_key keeps them identical
        controller = base.make_controller()
    tap = WaveTap(controller) if WaveTap.wraps(controller) else None
    names = mass_names(params)
    tips = tip_indices(params, names)
    recorded = names if all_masses else [names[i] for idx in tips.values() for i in idx]
    # A diverging variant keeps stepping beside the others until the batch ends: its
    # overflows are detected (non-finite or out-of-range readings), not warned about.
    with np.errstate(over="ignore", invalid="ignore"):
        record = run_loop(
            plant,
            sensors.read,
            controller if tap is None else tap,
            n_periods_for(base.horizon_s, sim),
            sim.control_period_steps,
            sim.control_period_s,
            truth=spacecraft_truth(model, plant, recorded),  # type: ignore[arg-type]
            divergence_limit=sim.divergence_limit,
            progress=progress,
        )
    meta: dict[str, Any] = {
        "timestep_s": sim.timestep_s,
        "integrator": sim.integrator,
        "control_period_steps": sim.control_period_steps,
        "kind": "spacecraft",
        "model": params.name,
        "mass_names": recorded,
        "tips": tip_indices(params, recorded),
    }
    trajectories = [record.sim(i, s.reference, {**meta, "scenario": s.id}) for i, s in enumerate(scenarios)]
    return trajectories if tap is None else [tap.attach(traj, i) for i, traj in enumerate(trajectories)]
