"""The chain's Rerun recording (``plants/chain/recording.py``), read back from the .rrd.

What is asserted comes from the run's own truth and the chain's parameters, not from the
recorder: each spring's logged tension is k (L - L0) of the true body positions, the scene
draws each body at its slot plus its true displacement, the plots hold every body and the
reference from their starts, and the blueprint has the spacecraft kinds' shape (tabs of at
most six plots, titles quantity and unit first, the manoeuvre window).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import rerun.chunk as rc
from blueprint_tree import UNIT_FIRST, read_tree
from conftest import SCENARIOS

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.plants.chain.recording import SLOT_OVER_MOVE, slot_spacing
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.recording import write_recording
from wbc_mujoco.sinks.rerun_blueprint import MAX_PLOTS_PER_TAB
from wbc_mujoco.sinks.window import manoeuvre_window


def _flight(name: str, horizon_s: float, tmp_path: Path) -> tuple[Trajectory, Path, object]:
    scenario = dataclasses.replace(load_scenario(SCENARIOS / f"{name}.toml"), horizon_s=horizon_s)
    traj = run_scenario(scenario)
    return traj, write_recording(traj, scenario.plant, tmp_path / f"{name}.rrd", scenario=scenario), scenario.plant


def _columns(path: Path, entity: str) -> list[dict[str, list]]:
    out = []
    for chunk in rc.RrdReader(path).store().stream().to_chunks():
        if chunk.entity_path == entity:
            batch = chunk.to_record_batch()
            out.append({n: batch.column(n).to_pylist() for n in batch.schema.names})
    return out


@pytest.fixture(scope="module")
def fig05(tmp_path_factory: pytest.TempPathFactory) -> tuple[Trajectory, Path, object]:
    return _flight("fig05_force_wbc_k0_100", 20.0, tmp_path_factory.mktemp("chain"))


def test_the_springs_carry_the_true_tension_and_the_bodies_their_true_displacement(fig05) -> None:  # type: ignore[no-untyped-def]
    traj, rrd, params = fig05
    x = np.column_stack([traj.truth["actuator_x"], traj.truth["mass_x"]])
    t_ns = np.rint(traj.time_s * 1e9).astype(np.int64)
    rows = {}
    for c in _columns(rrd, "/world/springs"):
        if "sim_time" in c and "tension_n" in c:
            for when, tension in zip(c["sim_time"], c["tension_n"], strict=True):  # timedeltas
                rows[round(when.total_seconds() * 1e9)] = tension
    assert len(rows) > 10
    k = np.array(params.stiffnesses_n_per_m)
    for when, tension in list(rows.items())[:: max(1, len(rows) // 20)]:
        i = int(np.argmin(np.abs(t_ns - when)))
        np.testing.assert_allclose(tension, k * (np.diff(x[i]) - params.gap_m), rtol=1e-12, atol=1e-12)
    slot = slot_spacing(traj)
    moved = max(np.abs(x - x[0]).max(), np.abs(traj.reference[:, 0]).max())
    assert SLOT_OVER_MOVE * moved / 1.2 <= slot <= 2 * SLOT_OVER_MOVE * moved  # round 1-2-5 spacing near 3 moves
    masses = [c for c in _columns(rrd, "/world/masses") if "sim_time" in c and "Points3D:positions" in c]
    first = masses[0]["Points3D:positions"][0]
    np.testing.assert_allclose(np.array(first)[:, 0], slot * np.arange(1, x.shape[1]), atol=1e-12)  # at rest: the slots


def test_the_plots_hold_every_body_and_the_blueprint_reads_like_the_spacecraft_ones(fig05) -> None:  # type: ignore[no-untyped-def]
    traj, rrd, _ = fig05
    entities = {c.entity_path for c in rc.RrdReader(rrd).store().stream().to_chunks()}
    bodies = ["actuator"] + [f"m{i + 1}" for i in range(traj.truth["mass_x"].shape[1])]
    for leaf in [*bodies, "reference"]:
        assert f"/plots/displacement/{leaf}" in entities
    assert {"/plots/force/f_c", "/plots/force/f_0", "/plots/waves/a", "/plots/waves/b", "/plots/energy"} <= entities
    tree = read_tree(rrd)
    tabs = tree.tabs()
    assert [t.name for t in tabs] == ["manoeuvre", "whole run"]
    for tab in tabs:
        plots = tree.views_under(tab)
        assert 1 <= len(plots) <= MAX_PLOTS_PER_TAB
        assert all(UNIT_FIRST.match(v.name) for v in plots), [v.name for v in plots]
    shown = {e for e in entities if e.startswith("/plots/")}
    assert all(any(v.shows(e) for v in tree.views_under(tabs[0])) for e in shown)
    assert manoeuvre_window(traj).end_s < traj.time_s[-1]  # the plots open on the manoeuvre, not the whole run


def test_an_ideal_actuator_chain_records_without_waves(tmp_path: Path) -> None:
    traj, rrd, _ = _flight("fig01_ideal_actuator", 10.0, tmp_path)
    assert traj.waves is None
    names = {v.name for v in read_tree(rrd).time_series()}
    assert not any(n.startswith("waves") for n in names) and any(n.startswith("x (m)") for n in names)


@pytest.mark.parametrize(("field", "value"), [("fps", 0.0), ("every", 0), ("tail_bin", 1.5)])
def test_bad_writer_arguments_are_one_line_naming_the_field(fig05, tmp_path: Path, field: str, value: object) -> None:  # type: ignore[no-untyped-def]
    from wbc_mujoco.errors import ParameterError

    traj, _, params = fig05
    with pytest.raises(ParameterError, match=field) as err:
        write_recording(traj, params, tmp_path / "bad.rrd", **{field: value})
    assert "\n" not in str(err.value) and not (tmp_path / "bad.rrd").exists()
