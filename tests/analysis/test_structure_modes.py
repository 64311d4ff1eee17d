"""The open-loop modes (``analysis/structure_modes.py``) against closed forms: a single
spring-mass, a joint spring on a hinged rod, the paper's two-mass chain, and the Table 1
lattice's effective masses summing to its panels' mass and inertia."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from conftest import FIG09, ROOT

from wbc_mujoco.analysis.structure_modes import structure_modes
from wbc_mujoco.config.scenario import load_scenario

REL = 1e-7  # central differences of qfrc_passive at 1e-6: truncation ~1e-12, round-off ~1e-10


def _spring_mass(m0: float, m: float, k: float, c: float = 0.0) -> mujoco.MjModel:
    """A bus on a slide and a point mass on a slide, joined by a tendon spring along x."""
    xml = f"""
    <mujoco><option gravity="0 0 0"/><compiler inertiafromgeom="false"/>
      <worldbody>
        <body name="bus"><joint name="bus_x" type="slide" axis="1 0 0"/>
          <inertial pos="0 0 0" mass="{m0}" diaginertia="1 1 1"/><site name="a"/></body>
        <body name="right_m1" pos="1 0 0"><joint name="right_m1_x" type="slide" axis="1 0 0"/>
          <inertial pos="0 0 0" mass="{m}" diaginertia="1e-9 1e-9 1e-9"/><site name="b"/></body>
      </worldbody>
      <tendon><spatial stiffness="{k}" damping="{c}" springlength="1">
        <site site="a"/><site site="b"/></spatial></tendon>
    </mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


def test_a_single_spring_mass_clamped_and_free() -> None:
    m0, m, k, c = 50.0, 2.0, 800.0, 1.5
    model = _spring_mass(m0, m, k, c)
    clamped = structure_modes(model, clamped=True)
    (mode,) = clamped.modes
    assert mode.frequency_hz == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=REL)
    assert mode.damping_ratio == pytest.approx(c / (2 * math.sqrt(k * m)), rel=1e-6)
    assert mode.effective_mass == pytest.approx({"x": m}, rel=REL)  # the whole mass moves with its mode
    assert clamped.residual_mass["x"] == pytest.approx(m0, rel=REL) and mode.shape == "axial"
    assert mode.panels == ("right",)
    free = structure_modes(model, clamped=False)
    (flex,) = free.modes
    assert len(free.rigid_hz) == 1 and free.rigid_mass["x"] == pytest.approx(m0 + m, rel=REL)
    assert flex.frequency_hz == pytest.approx(math.sqrt(k * (1 / m0 + 1 / m)) / (2 * math.pi), rel=REL)
    # in the free mode the bus moves against the mass: its share of the kinetic energy is m / (m0 + m)
    assert flex.bus_share == pytest.approx(m / (m0 + m), rel=1e-6) and flex.effective_mass is None


def test_a_joint_spring_on_a_hinged_rod_gives_sqrt_k_over_i_hinge() -> None:
    k, mass, half = 30.0, 1.2, 0.5  # a rod of 1 m hinged at one end: I_hinge = I_c + m d^2
    i_c = mass * (2 * half) ** 2 / 12
    xml = f"""
    <mujoco><option gravity="0 0 0"/><compiler inertiafromgeom="false"/>
      <worldbody><body name="bus"><joint name="bus_x" type="slide" axis="1 0 0"/>
        <joint name="bus_y" type="slide" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="40" diaginertia="1 1 1"/>
        <body name="left_panel1"><joint name="left_h1" type="hinge" axis="0 0 1" stiffness="{k}"/>
          <inertial pos="{half} 0 0" mass="{mass}" diaginertia="1e-6 {i_c} {i_c}"/></body></body>
      </worldbody></mujoco>"""
    result = structure_modes(mujoco.MjModel.from_xml_string(xml), clamped=True)
    (mode,) = result.modes
    assert mode.frequency_hz == pytest.approx(math.sqrt(k / (i_c + mass * half**2)) / (2 * math.pi), rel=REL)
    assert mode.shape == "bending in-plane"
    # the rod's y motion at its centre is half * angle: effective mass (m d)^2 / I_hinge along y
    assert mode.effective_mass["y"] == pytest.approx((mass * half) ** 2 / (i_c + mass * half**2), rel=REL)
    assert mode.effective_mass["x"] == pytest.approx(0.0, abs=1e-12)
    # the rest of the rod's mass moves rigidly with the bus: residual = bus + rod - effective
    assert result.residual_mass["y"] == pytest.approx(40 + mass - mode.effective_mass["y"], rel=REL)


def test_the_two_mass_chain_clamped_and_free_closed_forms() -> None:
    scenario = load_scenario(ROOT / "scenarios" / "fig06_force_wbc_m0_10.toml")
    p = scenario.plant
    (m1, m2), (k1, k2), m0 = p.masses_kg, p.stiffnesses_n_per_m, p.actuator_mass_kg
    model = scenario.plant_kind.compile(p, scenario.simulation)
    clamped = structure_modes(model, clamped=True)
    # det([[k1 + k2 - w2 m1, -k2], [-k2, k2 - w2 m2]]) = 0, a quadratic in w2
    a, b, c = m1 * m2, -((k1 + k2) * m2 + k2 * m1), k1 * k2
    roots = sorted(((-b - s * math.sqrt(b * b - 4 * a * c)) / (2 * a)) for s in (1, -1))
    assert [md.frequency_hz for md in clamped.modes] == pytest.approx(
        [math.sqrt(r) / (2 * math.pi) for r in roots], rel=REL
    )
    assert clamped.effective_sum()["x"] == pytest.approx(m1 + m2, rel=REL)
    assert clamped.residual_mass["x"] == pytest.approx(m0, rel=REL)
    free = structure_modes(model, clamped=False)
    assert len(free.rigid_hz) == 1 and len(free.modes) == 2
    # the free chain's w2: the nonzero roots of det(K - w2 M), a quadratic after dividing by w2
    ms = (m0, m1, m2)
    a3 = ms[0] * ms[1] * ms[2]
    b3 = -(k1 * ms[2] * (ms[0] + ms[1]) + k2 * ms[0] * (ms[1] + ms[2]))
    c3 = k1 * k2 * sum(ms)
    free_roots = sorted(((-b3 - s * math.sqrt(b3 * b3 - 4 * a3 * c3)) / (2 * a3)) for s in (1, -1))
    assert [md.frequency_hz for md in free.modes] == pytest.approx(
        [math.sqrt(r) / (2 * math.pi) for r in free_roots], rel=REL
    )


def test_table1_effective_masses_sum_to_the_panels_mass_and_inertia() -> None:
    scenario = load_scenario(FIG09)
    p = scenario.plant
    model = scenario.plant_kind.compile(p, scenario.simulation)
    result = structure_modes(model, clamped=True)
    panel_mass = sum(a.mass_kg * a.n_masses for a in p.appendages)
    inertia = sum(
        a.mass_kg * ((j * a.gap_m) ** 2 + (a.gap_m / 2) ** 2) * 2
        for a in p.appendages
        for j in range(1, a.segments + 1)
    )
    sums = result.effective_sum()
    assert sums["x"] == pytest.approx(panel_mass, rel=REL) and sums["y"] == pytest.approx(panel_mass, rel=REL)
    assert sums["theta"] == pytest.approx(inertia, rel=REL)
    assert result.residual_mass == pytest.approx({"x": 50.0, "y": 50.0, "theta": p.bus.inertia}, rel=REL)
    assert len(result.modes) == 2 * p.n_masses and not result.rigid_hz
    # the two panels are mirror images: every clamped frequency comes twice, once per panel
    f = np.array([m.frequency_hz for m in result.modes])
    assert np.allclose(f[0::2], f[1::2], rtol=1e-8)
    assert {m.panels for m in result.modes} == {("left",), ("right",)}
    free = structure_modes(model, clamped=False)
    assert len(free.rigid_hz) == 3 and free.rigid_mass["x"] == pytest.approx(54.0, rel=REL)
