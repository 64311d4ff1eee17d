"""The open-loop modes against independent models: the Table 1 lattice assembled in numpy
(tests/lattice_reference.py) and the chain's mass and stiffness matrices written out."""

from __future__ import annotations

import lattice_reference as lattice
import numpy as np
import pytest

from wbc_mujoco.analysis.flexible_modes import PARTICIPATION_TOL, RIGID_RAD_S, open_loop
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.plants.planar.params import AppendageParams, SpacecraftParams

# RK4 at w T <= 0.07 turns a mode by w T (1 - O((w T)^4)): 1e-6 relative; the finite
# differences add 1e-10. 1e-5 leaves room and still tells apart modes 0.3 % apart.
FREQUENCY_RTOL = 1e-5


def _independent_first_modes(params: SpacecraftParams) -> list[float]:
    """Per bus axis, the lowest flexible frequency whose collocated residue phi_j[i]^2 (M-
    normalised shapes: the force on axis i to its own position) passes the tolerance."""
    w, shapes = lattice.modes(params)
    flexible = w > RIGID_RAD_S
    out = []
    for i in range(3):
        residue = shapes[i, flexible] ** 2
        out.append(float(w[flexible][residue >= PARTICIPATION_TOL * residue.max()].min()))
    return out


ASYM1 = SpacecraftParams(
    name="asym1",
    appendages=(AppendageParams(side="left", segments=2, mass_kg=0.1), AppendageParams(side="right", mass_kg=0.5)),
)


@pytest.mark.parametrize("params", [SpacecraftParams(), ASYM1], ids=["table1", "asym1"])
def test_first_flexible_mode_of_each_axis(params: SpacecraftParams) -> None:
    """Table 1: x 10.2 Hz, y 1.72 Hz, theta 4.85 Hz; by symmetry the lower panel modes leave
    x and theta alone, and the analysis must skip them exactly as the lattice does. The
    asymmetric satellite couples its lowest panel mode into every axis it can."""
    loop = open_loop(plant_kind("spacecraft"), params, SimulationParams())
    got = [axis[0].frequency_rad_s for axis in loop.flexible_modes()]
    assert got == pytest.approx(_independent_first_modes(params), rel=FREQUENCY_RTOL)


def test_uncontrollable_modes_are_those_the_bus_cannot_load() -> None:
    """The modes no bus force or torque reaches: in the independent lattice, per cluster of
    one frequency, the shapes minus the rank of their bus rows. Each is a pair of states."""
    params = SpacecraftParams()
    w, shapes = lattice.modes(params)
    flexible = np.flatnonzero(w > RIGID_RAD_S)
    expected, start = 0, 0
    while start < flexible.size:  # clusters of equal frequency (1e-9 relative)
        stop = start + 1
        while stop < flexible.size and w[flexible[stop]] - w[flexible[start]] < 1e-9 * w[flexible[start]]:
            stop += 1
        block = shapes[:3, flexible[start:stop]]
        expected += (stop - start) - np.linalg.matrix_rank(block, tol=1e-9 * np.abs(shapes[:3]).max())
        start = stop
    basis, dual = open_loop(plant_kind("spacecraft"), params, SimulationParams()).uncontrollable()
    assert basis.shape[1] == 2 * expected and expected > 0
    assert np.allclose(dual @ basis, np.eye(basis.shape[1]), rtol=0, atol=1e-8)  # dual basis
    phi = open_loop(plant_kind("spacecraft"), params, SimulationParams()).phi
    coords = dual @ phi @ basis  # invariant: Phi maps the subspace into itself
    assert np.linalg.norm(phi @ basis - basis @ coords) < 1e-8 * np.linalg.norm(basis)


def test_chain_modes_are_those_of_its_mass_and_stiffness_matrices() -> None:
    """m0 - k1 - m1 - k2 - m2, free: the two nonzero roots of det(K - w^2 M) = 0, both seen
    from the actuator, nothing uncontrollable."""
    params = ChainParams(actuator_mass_kg=50.0)
    m = np.diag([50.0, 1.0, 1.0])
    k1, k2 = params.stiffnesses_n_per_m
    k = np.array([[k1, -k1, 0.0], [-k1, k1 + k2, -k2], [0.0, -k2, k2]])
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(m, k)).real)[1:])
    sim = SimulationParams(timestep_s=0.005)
    loop = open_loop(plant_kind("chain"), params, sim)
    (axis,) = loop.flexible_modes()
    assert [mode.frequency_rad_s for mode in axis] == pytest.approx(list(w), rel=FREQUENCY_RTOL)
    assert all(abs(mode.damping_ratio) < 1e-6 for mode in axis)  # undamped springs (RK4's own damping: 1e-9)
    assert loop.uncontrollable()[0].shape[1] == 0
