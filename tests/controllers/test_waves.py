"""The recorded waves obey the paper's definitions, recomputed here from the recorded
sensor channels by our own numerical integration (not from the controller's integrals)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.sim.trajectory import Trajectory

# Sums of ~40 000 terms of order 1e-3 m in a different order than the controller's: the
# round-off is a few 1e-13 m; 1e-10 m leaves room and is far below any physical effect.
ROUND_OFF_M = 1e-10


def _impedances(scenario: Scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """k0, Zc, Z0 per axis, as Sec. 3.1 defines them, from the scenario's inputs."""
    spec, bus = scenario.controller, scenario.plant.bus
    assert all(getattr(spec, z) is None for z in ("zcx", "zcy", "zct", "z0x", "z0y", "z0t"))  # Sec. 3.1 values
    k0 = np.array([spec.k0x_n_per_m, spec.k0y_n_per_m, spec.kt_nm_per_rad])
    inertia = bus.mass_kg * bus.bar_height_m**2 / 12.0  # the thin-bar I0 of docs/model.md (no I0 in the file)
    assert math.isclose(bus.inertia, inertia)
    zc = 0.5 * np.sqrt(k0 * np.array([bus.mass_kg, bus.mass_kg, inertia]))
    m = spec.design_mass_kg
    z0 = np.sqrt(np.array([spec.design_kx_n_per_m, spec.design_ky_n_per_m, spec.design_kd_n_per_m]) * m)
    return k0, zc, z0


@pytest.mark.slow
def test_return_wave_is_eq_14_of_the_recorded_signals(fig09: Scenario, fig09_run: Trajectory) -> None:
    traj = fig09_run
    k0, zc, z0 = _impedances(fig09)
    n = len(traj.command)
    dt = np.diff(traj.time_s)[:n]
    x0 = traj.position[:n]
    # int f_c dt up to t_k: the command is held over each period (zero-order hold)
    int_fc = np.vstack([np.zeros(3), np.cumsum(traj.command[: n - 1] * dt[: n - 1, None], axis=0)])
    # int f_0 dt up to t_k: trapezoidal rule on the sensed interface load (M0 about the system mass centre)
    f0 = traj.interface[:n]
    int_f0 = np.vstack([np.zeros(3), np.cumsum(0.5 * (f0[1:] + f0[:-1]) * dt[1:, None], axis=0)])
    b = 0.5 * (x0 - int_fc / zc + int_f0 / z0)
    a, b_rec, c = traj.waves[:, 0], traj.waves[:, 1], traj.waves[:, 2]
    np.testing.assert_allclose(b_rec, b, rtol=0, atol=ROUND_OFF_M)
    np.testing.assert_allclose(a + b_rec, x0, rtol=0, atol=1e-15)  # Eq. 2: x0 = a + b
    np.testing.assert_allclose(c, 0.5 * traj.reference[:n] + b_rec, rtol=0, atol=1e-15)  # Eq. 12
    np.testing.assert_allclose(traj.command, k0 * (c - x0), rtol=1e-12, atol=1e-12)  # Eqs. 9, 13


def test_waves_settle_as_the_paper_says(fig09_run: Trajectory) -> None:
    """Rest to rest: b(inf) = r(inf)/2 = a(inf) for the translations (Sec. 2.1); for the
    attitude, with no torque left, c = theta0, so a = r/2 and b carries the final error."""
    traj = fig09_run
    a, b = traj.waves[-1, 0], traj.waves[-1, 1]
    r = traj.reference[-1]
    bus_error_m = 1e-6  # the bus ends within nanometres of its target (docs/paper_cases.md)
    np.testing.assert_allclose(a[:2], r[:2] / 2, atol=bus_error_m)
    np.testing.assert_allclose(b[:2], r[:2] / 2, atol=bus_error_m)
    theta = traj.position[-1, 2]
    assert abs(a[2] - r[2] / 2) < 1e-6 * abs(theta)  # M_c = kt (c - theta0) -> 0
    assert abs(b[2] - (theta - r[2] / 2)) < 1e-6 * abs(theta)
    assert abs(theta - r[2]) > 1e-3  # a real final attitude error (-1.6 mrad) sits in b, not in a
