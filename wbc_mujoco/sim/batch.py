"""Many variants of a scenario in lockstep, in one ``mujoco.batch.Batch``.

Variants that differ only in what the plant kind calls per-simulation model fields (for
the planar spacecraft: masses, the bus inertia, spring stiffnesses and damping) share one
compiled model: their values go into the batch's per-simulation model fields
(``Batch.expand``), and ``Batch.set_const`` recomputes what the compiler derives from the
masses (``body_subtreemass``, ``dof_invweight0``, ``dof_M0``, ...), so every simulation's
model equals a freshly compiled model of its variant (tested field by field). Controller
gains are per-variant rows of the batch-first controller, and each variant's sensor
calibration is its own. Everything else decides the structure: variants that differ there
go to separate batches (``batch_key``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sim.loop import Progress, run_loop
from wbc_mujoco.sim.plant import BatchPlant
from wbc_mujoco.sim.run import make_session, run_meta
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.taps import tapped
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["batch_key", "batch_session", "run_batch", "set_variant_models"]

_BATCH_HOOKS = ("batch_structure", "batch_model_fields", "batch_reader", "recorded_masses")


def _batchable(scenario: Scenario) -> Any:
    kind = scenario.plant_kind
    if not all(hasattr(kind, hook) for hook in _BATCH_HOOKS):
        raise ParameterError("kind", scenario.kind, "this plant kind has no per-simulation model fields to batch")
    return kind


def _switches(spec: Any) -> dict[str, Any]:
    """The controller fields that must be common to a batch (all but its per-variant gains)."""
    gains = spec.gain_fields() if hasattr(spec, "batched") and hasattr(spec, "gain_fields") else ()
    return {k: v for k, v in dataclasses.asdict(spec).items() if k not in gains}


def batch_key(scenario: Scenario) -> str:
    """What variants sharing one batch must have in common (a string; equal = same batch)."""
    kind = _batchable(scenario)
    spec = scenario.controller
    structure = kind.batch_structure(scenario.plant)
    return repr(
        (structure, type(spec).__name__, _switches(spec), scenario.simulation, scenario.reference, scenario.horizon_s)
    )


def set_variant_models(
    batch: mujoco.batch.Batch, model: mujoco.MjModel, per_sim: Sequence[dict[str, np.ndarray]]
) -> None:
    """Write each variant's model fields into the batch's per-simulation model fields.

    A field is expanded only if some variant differs from the compiled model; when a mass or
    inertia changes, set_const() makes the derived constants follow, per simulation.
    """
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


def batch_session(
    scenarios: Sequence[Scenario], nthread: int = 1, all_masses: bool = False
) -> tuple[Session, list[str]]:
    """The session of variants of one structure (equal ``batch_key``) in one Batch.

    Returns:
        The session (its plant a ``BatchPlant``, each simulation with its variant's model
        fields and load-cell calibration) and the masses its truth channels record.
    """
    if not scenarios:
        raise ParameterError("scenarios", [], "needs at least one variant")
    keys = {batch_key(s) for s in scenarios}
    if len(keys) != 1:
        raise ParameterError("scenarios", len(keys), "variants of one batch must share their structure (batch_key)")
    base = scenarios[0]
    kind = base.plant_kind
    sim = base.simulation
    model = kind.compile(base.plant, sim)
    plant = BatchPlant(model, len(scenarios), nthread)
    set_variant_models(plant.batch, model, [kind.batch_model_fields(model, s.plant) for s in scenarios])
    fields = {name: _field(plant.batch, model, name) for name in ("tendon_stiffness", "tendon_damping")}
    recorded = kind.recorded_masses(base.plant, all_masses)
    session = make_session(
        kind,
        base.plant,
        model,
        plant,
        base.horizon_s,
        sim,
        truth=kind.truth(model, plant, base.plant, recorded),
        reader=kind.batch_reader(model, fields),
    )
    return session, recorded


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
        single run gives (``sim.run.simulate``).
    """
    if not scenarios:
        return []
    session, recorded = batch_session(scenarios, nthread, all_masses)
    base = scenarios[0]
    kind, sim, spec = base.plant_kind, base.simulation, base.controller
    if hasattr(spec, "batched"):
        controller = spec.batched([s.controller for s in scenarios], [s.plant for s in scenarios], base.reference)
    else:  # no per-variant gains: batch_key keeps the specs identical
        controller = base.make_controller()
    driven, tap = tapped(controller)
    # A diverging variant keeps stepping beside the others until the batch ends: its
    # overflows are detected (non-finite or out-of-range readings), not warned about.
    with np.errstate(over="ignore", invalid="ignore"):
        record = run_loop(session, driven, progress=progress)
    meta = run_meta(kind, sim, kind.meta(base.plant, recorded))
    trajectories = [record.sim(i, s.reference, {**meta, "scenario": s.id}) for i, s in enumerate(scenarios)]
    return trajectories if tap is None else [tap.attach(traj, i) for i, traj in enumerate(trajectories)]
