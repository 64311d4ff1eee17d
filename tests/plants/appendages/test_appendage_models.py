"""Beams, hinged panels and modal data against their closed forms (bus clamped and free):
Euler-Bernoulli and the fixed-free rod, sqrt(k / I_hinge) and the coupled hub-plus-panel
model, the given modal frequencies and effective masses; the load cells against Newton."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from appendage_reference import clamped_plate_hz, hub_and_plate_hz

from wbc_mujoco.analysis.structure_modes import structure_modes
from wbc_mujoco.plants.appendages.beam import BEAM_DEFAULT_SEGMENTS, BeamParams, add_beam
from wbc_mujoco.plants.appendages.hinged import HingedPanelsParams, add_hinged_panels, root_site
from wbc_mujoco.plants.appendages.modal import ModalAppendageParams, ModeData, add_modal_appendage
from wbc_mujoco.plants.mjcf import base_root, compile_model

BUS_MASS_KG, BUS_INERTIA_KGM2 = 80.0, 4.0
REL = 1e-7  # the modes' central differences (analysis/structure_modes.py)


def _model(add, *params) -> mujoco.MjModel:  # noqa: ANN001 - a builder and its parameters
    """A planar bus (slides x, y, hinge z) with the appendages added by ``add``."""
    root = base_root("appendage_test")
    bus = root.worldbody.add("body", name="bus")
    for name, kind, axis in (
        ("bus_x", "slide", [1, 0, 0]),
        ("bus_y", "slide", [0, 1, 0]),
        ("bus_theta", "hinge", [0, 0, 1]),
    ):
        bus.add("joint", name=name, type=kind, axis=axis)
    bus.add("inertial", pos=[0, 0, 0], mass=BUS_MASS_KG, diaginertia=[BUS_INERTIA_KGM2] * 3)
    for p in params:
        add(root, bus, p)
    return compile_model(root)


def _beam(segments: int, damping_ratio: float = 0.0) -> BeamParams:
    return BeamParams(
        "right", 70e9, 2.0, 0.1, 0.005, density_kg_m3=2700.0, segments=segments, damping_ratio=damping_ratio
    )


def _beam_errors(segments: int) -> tuple[list[float], float]:
    p = _beam(segments)
    result = structure_modes(_model(lambda r, b, q: add_beam(r, b, q, 0.05), p), clamped=True)
    bending = [m for m in result.modes if m.shape == "bending in-plane"][:3]
    axial = next(m for m in result.modes if m.shape == "axial")
    errors = [abs(m.frequency_hz * 2 * math.pi / p.bending_rad_s(k + 1) - 1) for k, m in enumerate(bending)]
    return errors, abs(axial.frequency_hz * 2 * math.pi / p.axial_rad_s(1) - 1)


def test_a_beam_at_the_default_segments_is_euler_bernoulli_within_the_table() -> None:
    errors, axial = _beam_errors(BEAM_DEFAULT_SEGMENTS)
    # docs/appendages.md: 16 segments -> 0.18 %, 0.62 %, 1.01 %; the rod 0.04 %
    assert errors[0] < 2.0e-3 and errors[1] < 6.5e-3 and errors[2] < 1.05e-2 and axial < 4.5e-4


def test_a_beam_converges_as_one_over_n_squared() -> None:
    coarse, coarse_axial = _beam_errors(8)
    fine, fine_axial = _beam_errors(16)
    for c, f in zip(coarse, fine, strict=True):
        assert 3.5 < c / f < 4.5  # halving the segment length quarters the error (Hencky chain)
    assert 3.5 < coarse_axial / fine_axial < 4.5


def test_a_beam_damping_ratio_is_stiffness_proportional() -> None:
    p = _beam(BEAM_DEFAULT_SEGMENTS, damping_ratio=0.01)
    result = structure_modes(_model(lambda r, b, q: add_beam(r, b, q, 0.05), p), clamped=True)
    first, second = [m for m in result.modes if m.shape == "bending in-plane"][:2]
    # C = beta K, beta = 2 zeta / w1(EB): each mode's zeta = beta w / 2
    beta = 2 * 0.01 / p.bending_rad_s(1)
    for m in (first, second):
        assert m.damping_ratio == pytest.approx(beta * m.frequency_hz * math.pi, rel=1e-6)


def test_a_clamped_hinged_panel_swings_at_sqrt_k_over_i_hinge() -> None:
    p = HingedPanelsParams("right", panels=1, panel_mass_kg=6.0, panel_length_m=1.5, hinge_stiffness_nm_per_rad=40.0)
    result = structure_modes(_model(lambda r, b, q: add_hinged_panels(r, b, q, 0.3), p), clamped=True)
    (mode,) = result.modes
    assert mode.frequency_hz == pytest.approx(clamped_plate_hz(6.0, 1.5, 40.0), rel=REL)
    assert mode.shape == "bending in-plane" and mode.panels == ("right",)


def test_a_free_hub_plus_panel_matches_the_coupled_linear_model() -> None:
    m, length, k, r = 6.0, 1.5, 40.0, 0.3
    p = HingedPanelsParams("right", panels=1, panel_mass_kg=m, panel_length_m=length, hinge_stiffness_nm_per_rad=k)
    result = structure_modes(_model(lambda rt, b, q: add_hinged_panels(rt, b, q, r), p), clamped=False)
    (mode,) = result.modes
    assert len(result.rigid_hz) == 3
    expected = hub_and_plate_hz(BUS_MASS_KG, BUS_INERTIA_KGM2, m, length, k, r)
    assert mode.frequency_hz == pytest.approx(expected, rel=REL)


def test_the_root_load_cell_is_the_wrench_the_bus_puts_on_the_panels() -> None:
    p = HingedPanelsParams("right", panels=2, panel_mass_kg=6.0, panel_length_m=1.5, hinge_stiffness_nm_per_rad=40.0)
    model = _model(lambda r, b, q: add_hinged_panels(r, b, q, 0.3), p)
    data = mujoco.MjData(model)
    data.qpos[3:] = [0.02, -0.01]  # the two hinges deflected, everything at rest
    mujoco.mj_forward(model, data)
    force = data.sensor(f"{root_site('right')}_force").data
    torque = data.sensor(f"{root_site('right')}_torque").data
    # Newton on the panels: the bus's force is the rate of their momentum, sum m a_com
    jacp = np.zeros((3, model.nv))
    momentum_rate = np.zeros(3)
    for name in ("right_panel1", "right_panel2"):
        body = model.body(name).id
        mujoco.mj_jacBodyCom(model, data, jacp, None, body)
        momentum_rate += model.body_mass[body] * (jacp @ data.qacc)  # qvel = 0: no dJ/dt term
    site_rot = data.site(root_site("right")).xmat.reshape(3, 3)
    assert site_rot @ force == pytest.approx(momentum_rate, abs=1e-9)
    assert torque[2] == pytest.approx(-40.0 * 0.02, rel=1e-9)  # the root hinge spring: what the bus feels


def test_modal_data_gives_its_frequencies_and_effective_masses() -> None:
    modes = (ModeData(0.8, 0.005, 6.5, "y"), ModeData(2.9, 0.01, 1.5, "y"), ModeData(5.2, 0.02, 7.9, "x"))
    p = ModalAppendageParams("right", modes, residual_mass_kg=2.0, residual_inertia_kgm2=0.5, attach_x_m=0.4)
    result = structure_modes(_model(add_modal_appendage, p), clamped=True)
    assert [m.frequency_hz for m in result.modes] == pytest.approx([0.8, 2.9, 5.2], rel=REL)
    assert [m.damping_ratio for m in result.modes] == pytest.approx([0.005, 0.01, 0.02], rel=1e-6)
    sums = result.effective_sum()
    assert sums["y"] == pytest.approx(6.5 + 1.5, rel=REL) and sums["x"] == pytest.approx(7.9, rel=REL)
    for mode, given in zip(result.modes, modes, strict=True):
        assert mode.effective_mass[given.direction] == pytest.approx(given.effective_mass_kg, rel=REL)
    # what moves rigidly with the bus: the bus, the residual mass and the other direction's modes
    assert result.residual_mass["x"] == pytest.approx(BUS_MASS_KG + 2.0 + 8.0, rel=REL)
