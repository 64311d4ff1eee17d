"""Panels without a lattice (a beam, hinged panels) are drawn in the recording's scene: each
a line from its root on the bus edge to its tip, carried by the bus pose, read back."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS
from test_hardware_drawing import FLOAT32_TOL, _temporal

from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sinks.recording import write_recording


@pytest.mark.parametrize("name", ["beam_appendages_translate", "hinged_panels_slew"])
def test_a_panel_without_a_lattice_is_drawn_from_the_bus_edge_to_its_tip(name: str, tmp_path: Path) -> None:
    scenario = dataclasses.replace(load_scenario(SCENARIOS / f"{name}.toml"), horizon_s=1.0)
    traj = run_scenario(scenario)
    path = write_recording(traj, scenario.plant, tmp_path / "panels.rrd", scenario=scenario)
    times, strips = _temporal(path, "/world/panels", "LineStrips3D:strips")
    assert len(times) > 10
    tips = list(traj.meta["tips"].values())
    half_x = scenario.plant.bus.half_extent_m[0]
    for t, frame in zip(times, strips, strict=True):
        k = int(round(t / traj.period_s))
        x, y, th = traj.truth["bus_qpos"][k]
        assert len(frame) == len(tips)  # one line a panel
        for strip, idx in zip(frame, tips, strict=True):
            root, tip = np.array(strip[0]), np.array(strip[-1])
            np.testing.assert_allclose(tip[:2], traj.truth["mass_xy"][k, idx].mean(axis=0), atol=FLOAT32_TOL)
            along = (root[0] - x) * np.cos(th) + (root[1] - y) * np.sin(th)  # bus x of the root
            assert abs(along) == pytest.approx(half_x, abs=FLOAT32_TOL)
            assert np.all(np.array(strip)[:, 2] == 0.0)
