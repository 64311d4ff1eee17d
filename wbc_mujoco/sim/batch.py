"""Many variants of a scenario in lockstep, in one ``mujoco.batch.Batch``.

Variants that differ only in what the plant kind calls per-simulation model fields (for
the planar spacecraft: masses, the bus inertia, spring stiffnesses and damping) share one
compiled model: their values go into the batch's per-simulation model fields
(``Batch.expand``), and ``Batch.set_const`` recomputes what the compiler derives from the
masses (``body_subtreemass``, ``dof_invweight0``, ``dof_M0``, ...), so every simulation's
model equals a freshly compiled model of its variant (tested field by field). Controller
gains are per-variant rows of the batch-first controller, each variant's sensor
calibration is its own, and so is its seed: the actuator and sensor models (thrust errors,
sensor noise) draw each simulation's stream from its own variant's seed, so simulation i
draws what a single run of that variant draws. Everything else (the actuators, the sensor
figures, the computation delay) decides the structure: variants that differ there go to
separate batches (``batch_key``).

With ``engine="compiled"`` the variants are instead independent simulations, each with
its own copy of the compiled model holding its fields (``variant_model``: the same values,
and ``mj_setConst`` for what follows from the masses, as ``Batch.set_const`` does), run by
the compiled loop on a pool of threads (``sim/compiled/threads.py``).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.model_cache import compiled as compiled_model
from wbc_mujoco.sensing.oracle import is_oracle
from wbc_mujoco.sim.loop import LoopRecord, Progress, check_engine, run_loop
from wbc_mujoco.sim.plant import BatchPlant, SinglePlant
from wbc_mujoco.sim.run import make_session, run_meta
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.taps import tapped
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["batch_key", "batch_session", "run_batch", "set_variant_models", "variant_model"]


def _batchable(scenario: Scenario) -> Any:
    kind = scenario.plant_kind
    if not kind.batches:
        raise ParameterError("kind", scenario.kind, "this plant kind has no per-simulation model fields to batch")
    return kind


def _switches(spec: Any) -> dict[str, Any]:
    """The controller fields that must be common to a batch (all but its per-variant gains)."""
    gains = spec.gain_fields() if spec.batchable else ()
    return {k: v for k, v in dataclasses.asdict(spec).items() if k not in gains}


def batch_key(scenario: Scenario) -> str:
    """What variants sharing one batch must have in common (a string; equal = same batch)."""
    kind = _batchable(scenario)
    spec = scenario.controller
    structure = kind.batch_structure(scenario.plant)
    sim = dataclasses.replace(scenario.simulation, seed=0)  # seeds are per simulation
    return repr((structure, type(spec).__name__, _switches(spec), sim, scenario.reference, scenario.horizon_s))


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


def variant_model(model: mujoco.MjModel, fields: dict[str, np.ndarray]) -> mujoco.MjModel:
    """A copy of model holding one variant's model fields, its derived constants recomputed
    (``mj_setConst``) where a mass or inertia changed, as ``set_variant_models`` does."""
    out = copy.copy(model)
    changed = set()
    for name, value in fields.items():
        if not np.array_equal(value, getattr(model, name)):
            getattr(out, name)[...] = value
            changed.add(name)
    if changed & {"body_mass", "body_inertia"}:
        mujoco.mj_setConst(out, mujoco.MjData(out))
    return out


def _field(batch: mujoco.batch.Batch, model: mujoco.MjModel, name: str) -> np.ndarray:
    expanded = batch.expanded(name)
    return (
        np.broadcast_to(getattr(model, name), (batch.nsim, *getattr(model, name).shape))
        if expanded is None
        else expanded
    )


def batch_session(
    scenarios: Sequence[Scenario], nthread: int = 1, all_masses: bool = False, oracle: bool = False
) -> tuple[Session, list[str]]:
    """The session of variants of one structure (equal ``batch_key``) in one Batch, each
    simulation with its variant's seed (``oracle``: for a controller that reads the full state).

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
    model = compiled_model(kind, base.plant, sim)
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
        seeds=[s.simulation.seed for s in scenarios],
        oracle=oracle,
        disturbances=base.disturbances,
    )
    return session, recorded


def run_batch(
    scenarios: Sequence[Scenario],
    nthread: int = 1,
    all_masses: bool = False,
    progress: Progress | None = None,
    controller: Controller | None = None,
    engine: str = "python",
) -> list[Trajectory]:
    """Run variants of one structure (equal ``batch_key``) in one Batch, from rest.

    Args:
        scenarios: the variants.
        nthread: C threads that step the batch (0: MuJoCo's default; compiled: 1).
        all_masses: record every point mass (as a single run does); by default only the
            tips' masses, which is all the metrics need and a fifth of the memory.
        progress: called with the completed fraction.
        controller: one batch-first controller that drives every variant (e.g. designed
            once on nominal parameters); by default each variant's own spec makes its row.
        engine: ``python`` (one ``mujoco.batch.Batch``, the loop in numpy) or ``compiled``
            (independent simulations on nthread threads, a shared ``controller`` copied to
            each; the python batch, saying why, if a piece of the loop has no compiled form).

    Returns:
        One trajectory per variant, each cut where that variant diverged, with the meta a
        single run gives (``sim.run.simulate``).
    """
    if not scenarios:
        return []
    keys = {batch_key(s) for s in scenarios}
    if len(keys) != 1:
        raise ParameterError("scenarios", len(keys), "variants of one batch must share their structure (batch_key)")
    base = scenarios[0]
    kind, sim, spec = base.plant_kind, base.simulation, base.controller
    recorded = kind.recorded_masses(base.plant, all_masses)
    meta = run_meta(kind, sim, kind.meta(base.plant, recorded))
    note = ""
    if check_engine(engine) == "compiled":
        model = compiled_model(kind, base.plant, sim)
        outcome = _run_compiled(scenarios, model, recorded, max(nthread, 1), progress, controller)
        if not isinstance(outcome, str):
            return [_trajectory(record, tap, 0, s, meta) for s, (record, tap) in zip(scenarios, outcome, strict=True)]
        note = outcome
    if controller is None and spec.batchable:
        controller = spec.batched([s.controller for s in scenarios], [s.plant for s in scenarios], base.reference)
    elif controller is None:  # no per-variant gains: batch_key keeps the specs identical
        controller = base.make_controller()
    session, _ = batch_session(scenarios, nthread, all_masses, oracle=is_oracle(controller))
    driven, tap = tapped(controller)
    # A diverging variant keeps stepping beside the others until the batch ends: its
    # overflows are detected (non-finite or out-of-range readings), not warned about.
    with np.errstate(over="ignore", invalid="ignore"):
        record = run_loop(session, driven, progress=progress)
    record.engine_note = note
    return [_trajectory(record, tap, i, s, meta) for i, s in enumerate(scenarios)]


def _trajectory(record: LoopRecord, tap: Any, i: int, scenario: Scenario, meta: dict[str, Any]) -> Trajectory:
    traj = record.sim(i, scenario.reference, {**meta, "scenario": scenario.id})
    return traj if tap is None else tap.attach(traj, i)


def _run_compiled(
    scenarios: Sequence[Scenario],
    model: mujoco.MjModel,
    recorded: list[str],
    nthread: int,
    progress: Progress | None,
    controller: Controller | None = None,
) -> list[tuple[LoopRecord, Any]] | str:
    """Each variant compiled on its own model copy, on threads; or why that cannot be.
    A shared ``controller`` flies each variant as its own copy (reset at the start of the
    run, as the shared one is: the same design, the same state)."""
    from wbc_mujoco.sim.compiled import unavailable

    reason = unavailable()
    if reason is not None:
        return reason
    from wbc_mujoco.sim.compiled.parts import Refusal
    from wbc_mujoco.sim.compiled.threads import run_many

    base = scenarios[0]
    kind = base.plant_kind
    jobs, taps = [], []
    for s in scenarios:
        m = variant_model(model, kind.batch_model_fields(model, s.plant))
        plant = SinglePlant(m)
        own = s.make_controller() if controller is None else copy.deepcopy(controller)
        session = make_session(
            kind,
            s.plant,
            m,
            plant,
            base.horizon_s,
            base.simulation,
            truth=kind.truth(m, plant, base.plant, recorded),
            seeds=[s.simulation.seed],
            oracle=is_oracle(own),
            disturbances=base.disturbances,
        )
        driven, tap = tapped(own)
        jobs.append((session, driven))
        taps.append(tap)
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            records = run_many(jobs, nthread, progress)
    except Refusal as err:
        return str(err)
    return list(zip(records, taps, strict=True))
