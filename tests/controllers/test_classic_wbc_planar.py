"""The classic WBC with a PID per axis (the planar spacecraft's ``pid_wbc``): each axis is
the 1-D controller of Fig. 3 on its own, and the runtime law is its linear form."""

from __future__ import annotations

import numpy as np

from wbc_mujoco.controllers.classic_wbc import PidGains, PidWbc
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.references import Constant, Ramp, Reference
from wbc_mujoco.sensing.observation import Observation

Z = (37.4, 40.0, 44.7)
PIDS = (PidGains.triple_pole(50.0, 3.0), PidGains.triple_pole(50.0, 4.0), PidGains.triple_pole(0.26, 5.0))
LAYOUT = Layout(3, moment_bus=True)


def _observations(steps: int, seed: int = 5) -> list[Observation]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(steps):
        out.append(
            Observation(
                position=rng.normal(size=(1, 3)),
                applied=rng.normal(size=(1, 3)),
                interface=rng.normal(size=(1, 3)),
                interface_moment_bus=rng.normal(size=1),
                system_com=np.zeros((1, 2)),
            )
        )
    return out


def test_each_axis_is_the_one_dimensional_controller() -> None:
    """Row-for-row, bit for bit: axis i of the planar controller is PidWbc(Z_i, PID_i) on x alone."""
    ref = Reference((Ramp(0.6, 0.0, 1.0), Ramp(1.0, 0.0, 2.0), Ramp(-0.5, 0.2, 2.0)))
    planar = PidWbc(Z, PIDS, ref)
    singles = [PidWbc(Z[i], PIDS[i], Reference((ref.axes[i],))) for i in range(3)]
    dt = 1e-3
    for k, obs in enumerate(_observations(200)):
        u = planar(k * dt, obs)
        for i, single in enumerate(singles):
            one = Observation(
                obs.position[:, i : i + 1], obs.applied[:, i : i + 1], obs.interface[:, i : i + 1], None, obs.system_com
            )
            assert np.array_equal(u[:, i], single(k * dt, one)[:, 0])


def test_runtime_law_is_its_linear_form() -> None:
    """Random measurements, reference zero: the calls equal the state-space recursion
    xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k from xi_(-1) = 0 (the first call has no
    history: its integrals start at zero and its derivative at zero, as the form's first step
    with e_prev = e_0 does not; so the comparison starts at the second sample, from the
    controller's own state then). Round-off: 1e-9 of the commands."""
    dt = 1e-3
    pid = PidWbc(Z, PIDS, Reference((Constant(0.0),) * 3))
    form = pid.linear_form(dt, LAYOUT)
    observations = _observations(300)
    u0 = pid(0.0, observations[0])
    assert pid._int_e is not None and pid._e_prev is not None and pid._outer.int_f0 is not None
    xi = np.zeros(15)
    y0 = LAYOUT.vector(observations[0])[0]
    for i in range(3):  # the controller's state after its first call: (I0, f0_prev, int e, e, e_prev)
        xi[5 * i : 5 * i + 5] = [0.0, y0[LAYOUT.interface(i)], 0.0, pid._e_prev[0, i], 0.0]
    scale = np.abs(u0).max()
    for k, obs in enumerate(observations[1:], start=1):
        y = LAYOUT.vector(obs)[0]
        xi = form.A @ xi + form.B @ y
        expected = form.C @ xi + form.D @ y
        assert np.allclose(pid(k * dt, obs)[0], expected, rtol=0, atol=1e-9 * max(scale, 1.0))
