"""Gains that fit the spacecraft: what the planar force-WBC spec derives when the file leaves
its numbers out, against the rule it states (the paper's Table 1 bandwidths, scaled down with
the lowest panel mode where the panels are softer; the plant's own panels for Z0, Sec. 3.1
for Zc), and that a new spacecraft described by its plant and its manoeuvre alone settles
with them, its slew included."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from lattice_reference import mass_matrix

from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.plants.planar.controllers import PlanarForceWbcSpec, bandwidth_cap, first_panel_mode_rad_s
from wbc_mujoco.plants.planar.params import AppendageParams, BusParams, SpacecraftParams
from wbc_mujoco.sim.run import run_scenario

SAT120 = SpacecraftParams(
    name="sat120",
    bus=BusParams(mass_kg=120.0, bar_height_m=0.3),
    appendages=tuple(
        AppendageParams(side=s, segments=4, mass_kg=0.5, kx_n_per_m=3000.0, ky_n_per_m=3500.0, kd_n_per_m=4000.0)
        for s in ("left", "right")
    ),
)


def _mass_and_inertia(sc: SpacecraftParams) -> tuple[float, float]:
    """Total mass and inertia about the mass centre, from the independent numpy lattice: the
    bus's rigid mass and inertia plus every point mass at its node (its mass matrix diagonal)."""
    from lattice_reference import lattice

    rest, owner, _ = lattice(sc)
    points = np.array([rest[i] for i in range(len(rest)) if owner[i] >= 0])
    m = np.diag(mass_matrix(sc))[3::2]  # the masses' x entries, after the bus's x, y, theta
    total = sc.bus.mass_kg + m.sum()
    com = (m[:, None] * points).sum(axis=0) / total  # the bus centre is at the origin
    inertia = sc.bus.inertia + sc.bus.mass_kg * com @ com + (m * ((points - com) ** 2).sum(axis=1)).sum()
    return total, inertia


def test_table_1_gets_the_papers_gains_back_exactly() -> None:
    g = PlanarForceWbcSpec().gains(SpacecraftParams())
    assert g.k0 == (1000.0, 1000.0, 500.0)
    assert g.z0 == pytest.approx((math.sqrt(7000 * 0.2), math.sqrt(8000 * 0.2), math.sqrt(10000 * 0.2)), rel=1e-15)


def _chain_first_mode(k: float, m: float, n: int) -> float:
    """The lowest natural frequency (rad/s) of n masses m on n springs k, fixed at one end:
    the eigenvalues of the tridiagonal stiffness matrix, numerically."""
    K = 2 * k * np.eye(n) - k * np.eye(n, k=1) - k * np.eye(n, k=-1)
    K[-1, -1] = k  # the free end has one spring
    return float(np.sqrt(np.linalg.eigvalsh(K / m).min()))


def test_the_panel_mode_estimate_is_the_fixed_free_chain_of_each_panel() -> None:
    """w1 = 2 sqrt(k/m) sin(pi / (2 (2n + 1))) against the chain's eigenvalues (1e-12: both
    exact), on its softest spring; Table 1's and the new plant's."""
    for sc in (SpacecraftParams(), SAT120):
        a = sc.appendages[0]
        expected = _chain_first_mode(min(a.kx_n_per_m, a.ky_n_per_m, a.kd_n_per_m), a.mass_kg, a.segments)
        assert first_panel_mode_rad_s(sc) == pytest.approx(expected, rel=1e-12)


def test_derived_gains_keep_the_papers_bandwidths_against_the_structure() -> None:
    """Table 1's rigid-body bandwidths sqrt(k0/M), sqrt(kt/J) (M, J independently), scaled on
    softer panels so that their ratio to the lowest panel mode stays Table 1's; stiffer
    panels keep Table 1's bandwidths (no faster loops than the paper's)."""
    m1, j1 = _mass_and_inertia(SpacecraftParams())
    m2, j2 = _mass_and_inertia(SAT120)
    w1, w2 = _chain_first_mode(7000.0, 0.2, 5), _chain_first_mode(3000.0, 0.5, 4)
    g = PlanarForceWbcSpec().gains(SAT120)
    assert math.sqrt(g.k0[0] / m2) / w2 == pytest.approx(math.sqrt(1000.0 / m1) / w1, rel=1e-12)
    assert g.k0[1] == g.k0[0]
    assert math.sqrt(g.k0[2] / j2) / w2 == pytest.approx(math.sqrt(500.0 / j1) / w1, rel=1e-12)
    stiff = SpacecraftParams(
        appendages=tuple(
            AppendageParams(side=s, kx_n_per_m=70000.0, ky_n_per_m=80000.0, kd_n_per_m=100000.0)
            for s in ("left", "right")
        )
    )
    assert bandwidth_cap(stiff) == 1.0
    kept = PlanarForceWbcSpec().gains(stiff)
    assert kept.k0[0] == pytest.approx(1000.0, rel=1e-12) and kept.k0[2] == pytest.approx(500.0, rel=1e-12)
    zc = (
        0.5 * math.sqrt(g.k0[0] * 120.0),
        0.5 * math.sqrt(g.k0[1] * 120.0),
        0.5 * math.sqrt(g.k0[2] * SAT120.bus.inertia),
    )
    assert g.zc == pytest.approx(zc, rel=1e-15)
    assert g.z0 == pytest.approx((math.sqrt(3000 * 0.5), math.sqrt(3500 * 0.5), math.sqrt(4000 * 0.5)), rel=1e-15)


def test_given_numbers_win_and_the_sources_say_which_were_derived() -> None:
    spec = PlanarForceWbcSpec(k0x_n_per_m=800.0, design_mass_kg=0.4)
    resolved = spec.resolve(SAT120)
    assert resolved.gains.k0[0] == 800.0 and resolved.gains.z0[0] == pytest.approx(math.sqrt(3000 * 0.4))
    assert resolved.sources["k0x_n_per_m"] == "file" and resolved.sources["k0y_n_per_m"] == "plant"
    assert spec.mismatches(SAT120) == [("design_mass_kg", 0.4, 0.5)]
    assert spec.describe(SAT120)["from_plant"] == [
        "design_kd_n_per_m",
        "design_kx_n_per_m",
        "design_ky_n_per_m",
        "k0y_n_per_m",
        "kt_nm_per_rad",
    ]


@pytest.mark.slow
def test_a_new_spacecraft_with_only_its_plant_and_manoeuvre_settles(tmp_path: Path) -> None:
    """The user's 120 kg bus, two 4-segment panels of 0.5 kg masses, 3000-4000 N/m springs, no
    [controller] table, a translation and a 0.2 rad slew: the analysis finds no growing mode,
    every point ends within 5 mm of its rigid target and settles (2 %) by 12 s, the attitude
    too, a tenth of a percent of the peak energy left (Fig. 9's outcome)."""
    text = 'horizon_s = 12.0\n[spacecraft]\nname = "sat120"\n[spacecraft.bus]\nmass_kg = 120.0\nbar_height_m = 0.3\n'
    for side in ("left", "right"):
        text += f'[[spacecraft.appendages]]\nside = "{side}"\nsegments = 4\nmass_kg = 0.5\n'
        text += "kx_n_per_m = 3000.0\nky_n_per_m = 3500.0\nkd_n_per_m = 4000.0\n"
    text += "[reference.x]\namplitude = 0.6\nduration_s = 1.0\n[reference.y]\namplitude = 1.0\nduration_s = 2.0\n"
    text += "[reference.theta]\namplitude = 0.2\nduration_s = 2.0\n"  # the slew Table 1's attitude gain cannot fly
    path = tmp_path / "sat120.toml"
    path.write_text(text, encoding="utf-8")
    scenario = load_scenario(path)
    assert analyse(scenario, verdict=False).stable  # type: ignore[union-attr]
    traj = run_scenario(scenario)
    metrics = scenario.plant_kind.metrics(traj)
    for name, point in metrics.points.items():
        assert point.final_error < 5e-3 and point.settling_time_s is not None, name
    assert metrics.energy_final_j < 1e-3 * traj.truth["energy_j"].max()
    # the attitude settles into its 2 % band of the slew and stays there (it rests off the
    # target by what WBC's rest condition leaves, as Fig. 11's slew does)
    assert abs(metrics.attitude.final_error_rad) < 0.02 * 0.2 and metrics.attitude.settling_time_s is not None
