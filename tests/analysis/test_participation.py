"""Which coordinates take part in a mode: the modal kinetic-energy shares against a closed form,
and the symmetry of a symmetric spacecraft against verdict.py's independent bus visibility."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from user_spacecraft import write_sat120

from wbc_mujoco.analysis.modes import modes_of
from wbc_mujoco.analysis.participation import describe_modes, group_of, participation
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import load_scenario


def test_energy_shares_of_two_masses_are_the_closed_form_mode_shapes() -> None:
    """Wall -k- m1 -k- m2 with m1 = 1 kg, m2 = 2 kg, k = 100 N/m: the mode shapes phi of
    K phi = w^2 M phi (solved here in closed form for the 2x2 pencil) give each mass the share
    m_i phi_i^2 / sum m_j phi_j^2 of the modal kinetic energy. The discrete transition matrix
    is exact (the matrix exponential), so an exact mode has dv = s dq and the shares agree to
    the eigen-solver's round-off (1e-9 is 1e6 times it)."""
    k, m1, m2, period = 100.0, 1.0, 2.0, 1e-3
    mass = np.diag([m1, m2])
    stiffness = np.array([[2 * k, -k], [-k, k]])
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(mass, stiffness), np.zeros((2, 2))]])
    lam, vec = np.linalg.eig(a * period)
    phi = (vec @ np.diag(np.exp(lam)) @ np.linalg.inv(vec)).real
    modes = modes_of(phi, period).least_damped
    parts = participation(phi, period, mass, ["one_x", "two_x"], modes)
    # closed form: w^2 roots of det(K - w^2 M) = m1 m2 w^4 - (2k m2 + k m1) w^2 + k^2 = 0; phi = (k, 2k - m1 w^2)
    b, c = -(2 * k * m2 + k * m1) / (m1 * m2), k * k / (m1 * m2)
    for w2 in ((-b - math.sqrt(b * b - 4 * c)) / 2, (-b + math.sqrt(b * b - 4 * c)) / 2):
        shape = np.array([k, 2 * k - m1 * w2])
        energy = np.array([m1, m2]) * shape**2
        mode = min(range(len(modes)), key=lambda i: abs(2 * math.pi * modes[i].frequency_hz - math.sqrt(w2)))
        assert parts[mode].groups["one"] == pytest.approx(energy[0] / energy.sum(), abs=1e-9)
        assert parts[mode].groups["two"] == pytest.approx(energy[1] / energy.sum(), abs=1e-9)


def test_a_symmetric_spacecraft_shares_its_panels_and_the_bus_sees_what_moves_it(tmp_path: Path) -> None:
    """Two identical panels mirror each other, so every (non-degenerate) mode is symmetric or
    antisymmetric: both panels carry the same energy. A symmetric one loads the bus with equal
    and opposite forces: the bus takes no energy, and verdict.py, which judges from the
    measurement rows H (not from M), must call it unseen; a mode that moves the bus by 1 %
    of its energy must be seen. Round-off: the bus share of a symmetric mode is ~1e-16."""
    scenario = load_scenario(write_sat120(tmp_path / "sat.toml", controller="kt_nm_per_rad = 700.0"))
    result = analyse(scenario)
    assert result is not None
    modes = describe_modes(scenario, result)
    assert len(modes) >= len(result.least_damped)
    unseen = [m for m in modes if m["bus_sees"] is False]
    moving = [m for m in modes if m["participation"]["groups"]["bus"] >= 0.01]
    assert unseen and moving  # the case has both kinds among its least-damped modes
    for m in modes:
        groups = m["participation"]["groups"]
        assert sum(groups.values()) == pytest.approx(1.0, abs=1e-12)
        assert groups["left"] == pytest.approx(groups["right"], abs=1e-3)  # mirror symmetry (degenerate pairs: 1e-3)
        assert all(group_of(c) in groups for c in m["participation"]["coordinates"])
    assert all(m["participation"]["groups"]["bus"] < 1e-9 for m in unseen)
    assert all(m["bus_sees"] for m in moving)
