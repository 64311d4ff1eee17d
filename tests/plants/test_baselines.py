"""The baseline [controller] types: what each design takes from the plant (mass, inertia,
mass centre, modes) against independent calculations, and the rigid PD on the rigid-only
MuJoCo plant against the poles of its tuning."""

from __future__ import annotations

import dataclasses
import math

import lattice_reference as lattice
import numpy as np
import pytest

from wbc_mujoco.analysis.flexible_modes import open_loop
from wbc_mujoco.analysis.stability import closed_loop_matrix
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.filters import Filtered
from wbc_mujoco.controllers.rigid_pd import RigidPd
from wbc_mujoco.controllers.shaping import ShapedSignal
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants import plant_kind
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.plants.planar.baselines import PlanarPidWbcSpec, PlanarRigidPdSpec
from wbc_mujoco.plants.planar.params import AppendageParams, SpacecraftParams
from wbc_mujoco.references import Constant, Ramp, Reference

SPACECRAFT, CHAIN = plant_kind("spacecraft"), plant_kind("chain")
ASYM1 = SpacecraftParams(
    name="asym1",
    appendages=(AppendageParams(side="left", segments=2, mass_kg=0.1), AppendageParams(side="right", mass_kg=0.5)),
)
REF3 = Reference((Ramp(0.6, 0.0, 1.0), Ramp(1.0, 0.0, 2.0), Constant(0.0)))


@pytest.mark.parametrize("params", [SpacecraftParams(), ASYM1], ids=["table1", "asym1"])
def test_rigid_body_is_the_lattice_frozen(params: SpacecraftParams) -> None:
    """M, J about the mass centre and the mass centre, from the independent lattice's masses
    and rest positions (the bus's own I0 at its centre). Round-off only: 1e-12."""
    rest, owner, _ = lattice.lattice(params)
    masses = np.diag(lattice.mass_matrix(params))[3::2]  # one per point mass
    points = rest[owner >= 0]
    m_total = params.bus.mass_kg + masses.sum()
    com = (masses[:, None] * points).sum(axis=0) / m_total
    inertia = params.bus.inertia + params.bus.mass_kg * com @ com + (masses * ((points - com) ** 2).sum(axis=1)).sum()
    body = SPACECRAFT.rigid_body(params)
    assert body.mass_kg == pytest.approx(m_total, rel=1e-12)
    assert body.inertia_kgm2 == pytest.approx(inertia, rel=1e-12)
    assert np.allclose(body.com_offset_m, com, rtol=0, atol=1e-12)
    if params is ASYM1:  # (5 x 2 x 0.5 x 0.75 - 2 x 2 x 0.1 x 0.375) / 55.4 by hand: 65 mm right
        assert body.com_offset_m[0] == pytest.approx((3.75 - 0.15) / 55.4, rel=1e-12)


def test_rigid_motion_is_the_kinds_target() -> None:
    """The MuJoCo-free rigid motion (the LQR oracle's target) is the kind's target_qpos, with
    rotations: round-off of a rotation, 1e-15."""
    sim = SimulationParams()
    for kind, params, finals in (
        (SPACECRAFT, ASYM1, ([0.3, -0.2, 0.7], [1.0, 2.0, -2.5])),
        (CHAIN, ChainParams(), ([0.4], [-3.0])),
    ):
        model = kind.compile(params, sim)
        motion = kind.rigid_motion(model, params)
        for final in finals:
            r = np.array(final)
            assert np.allclose(motion.qpos(r), kind.target_qpos(model, params, r), rtol=0, atol=1e-15)
            # its velocity is the derivative of qpos along r(t) = r + t v (central difference, 1e-9 of v)
            v, h = np.array([0.2, -0.1, 0.3][: r.size]), 1e-6
            rate = (motion.qpos(r + h * v) - motion.qpos(r - h * v)) / (2 * h)
            assert np.allclose(motion.velocity(r, v), rate, rtol=0, atol=1e-8)


def _rigid_scenario(fig09: Scenario, spec: object, period_s: float) -> Scenario:
    """A bare bus holding at the origin: linearised there, the command's finite differences
    (1e-14 m of motion) are not lost in the round-off of a translated position (1e-16 x 0.6 m)."""
    sim = dataclasses.replace(fig09.simulation, timestep_s=period_s)
    hold = Reference((Constant(0.0),) * 3)
    return dataclasses.replace(
        fig09, plant=SpacecraftParams(name="rigid", appendages=()), controller=spec, simulation=sim, reference=hold
    )


def _zoh_double_integrators(masses: tuple[float, ...], period_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Gamma, H of exact ZOH double integrators on (q, v, held u), y = the planar layout."""
    n, T = len(masses), period_s
    inv = np.diag(1.0 / np.array(masses))
    phi = np.zeros((3 * n, 3 * n))
    phi[:n, :n], phi[:n, n : 2 * n], phi[n : 2 * n, n : 2 * n] = np.eye(n), T * np.eye(n), np.eye(n)
    gamma = np.vstack([0.5 * T**2 * inv, T * inv, np.eye(n)])
    h = np.zeros((3 * n + 1, 3 * n))
    h[:n, :n], h[n : 2 * n, 2 * n :] = np.eye(n), np.eye(n)
    return phi, gamma, h


def test_rigid_pd_on_the_rigid_only_plant_has_the_poles_of_its_tuning(fig09: Scenario) -> None:
    """A bare bus (m0, I0) under the rigid PD: MuJoCo's RK4 is exact for a body under a held
    force, so the analysed closed loop has the eigenvalues of exact ZOH double integrators
    closed with the PD (1e-7: the finite differences' error), and those are exp(sT) of the
    tuned poles s = wn (-zeta +- j sqrt(1 - zeta^2)) moved by delta1 T, delta1 = s (Kp/2 +
    Kd s) / (2 m s + Kd) (tests/controllers/test_rigid_pd.py derives it): within 1.05 |delta1| T."""
    period_s = 1e-3
    spec = PlanarRigidPdSpec(natural_frequency_rad_s=3.0, damping_ratio=0.6, attitude_frequency_rad_s=5.0)
    scenario = _rigid_scenario(fig09, spec, period_s)
    matrix, _ = closed_loop_matrix(scenario)
    analysed = np.linalg.eigvals(matrix)
    pd = scenario.make_controller()
    assert isinstance(pd, RigidPd)
    masses = (50.0, 50.0, scenario.plant.bus.inertia)  # the bus alone, frozen rigid: nothing else
    form = pd.linear_form(period_s, SPACECRAFT.layout)
    phi, gamma, h = _zoh_double_integrators(masses, period_s)
    from wbc_mujoco.analysis.stability import close_loop

    exact = np.linalg.eigvals(close_loop(phi, gamma, h, form.A, form.B, form.C, form.D))
    live = lambda z: np.sort_complex(z[np.abs(z) > 1e-6])  # noqa: E731 - the deadbeat zeros are round-off
    assert np.allclose(live(analysed), live(exact), rtol=0, atol=1e-7)
    for m, kp, kd, wn in zip(masses, pd.gains.kp, pd.gains.kd, (3.0, 3.0, 5.0), strict=True):
        s = wn * (-0.6 + 1j * math.sqrt(1 - 0.36))
        assert kp == pytest.approx(m * wn**2, rel=1e-12) and kd == pytest.approx(2 * 0.6 * wn * m, rel=1e-12)
        delta1 = s * (kp / 2 + kd * s) / (2 * m * s + kd)
        lam = np.log(analysed[np.argmin(np.abs(analysed - np.exp(s * period_s)))]) / period_s
        assert abs(lam - s) < 1.05 * abs(delta1) * period_s


def test_filters_and_shapers_sit_on_each_axiss_first_flexible_mode() -> None:
    """The notch is at the axis's first flexible mode (its gain there is 0 by design: checked
    on the discrete section), a ZV shaper's second impulse half that mode's period later, the
    two-mode cascade's impulses at the sums of both halves; the filter runs at the control
    period."""
    sim = SimulationParams()
    modes = open_loop(SPACECRAFT, SpacecraftParams(), sim).flexible_modes()
    first = [axis[0].frequency_rad_s for axis in modes]
    notch = PlanarRigidPdSpec(filter="notch").make(SpacecraftParams(), REF3, sim)
    assert isinstance(notch, Filtered) and notch.command is not None and notch.measurement is None
    for axis, w in zip(notch.command.sections, first, strict=True):
        (section,) = axis
        assert section.period_s == sim.control_period_s
        assert abs(section.response(w)) < 1e-9  # a true zero at the mode (Tustin prewarped there)
    zv = PlanarRigidPdSpec(shaper="zv").make(SpacecraftParams(), REF3, sim)
    assert isinstance(zv, RigidPd)
    for signal, w in zip(zv.reference.axes, first, strict=True):
        assert isinstance(signal, ShapedSignal)
        assert signal.shaper.times_s[-1] == pytest.approx(math.pi / w, rel=1e-6)  # T_d / 2 (zeta ~ 1e-9)
    two = PlanarRigidPdSpec(shaper="zv", shaper_modes=2).make(SpacecraftParams(), REF3, sim)
    for signal, axis in zip(two.reference.axes, modes, strict=True):  # type: ignore[attr-defined]
        expected = sum(math.pi / m.frequency_rad_s for m in axis[:2])
        assert signal.shaper.times_s[-1] == pytest.approx(expected, rel=1e-6)


def test_pid_wbc_spec_follows_section_3_1_and_the_bus() -> None:
    """Z per axis sqrt(k m) of the design lattice (Table 1), the PID a triple pole for m0, m0, I0."""
    spec = PlanarPidWbcSpec(omega_rad_s=4.0)
    assert spec.impedances() == pytest.approx((math.sqrt(7000 * 0.2), math.sqrt(8000 * 0.2), math.sqrt(10000 * 0.2)))
    pids = spec.pids(SpacecraftParams())
    for pid, m in zip(pids, (50.0, 50.0, 50.0 * 0.25**2 / 12), strict=True):
        assert (pid.kp, pid.ki, pid.kd) == pytest.approx((3 * m * 16, m * 64, 3 * m * 4), rel=1e-12)


def test_bad_baseline_fields_are_reported_together() -> None:
    with pytest.raises(ParameterError) as info:
        PlanarRigidPdSpec(natural_frequency_rad_s=-1.0, filter="band", shaper_modes=3, ei_vibration=1.5)
    fields = {p.field for p in info.value.problems}
    assert fields == {"natural_frequency_rad_s", "filter", "shaper_modes", "ei_vibration"}
