"""``tune`` on every kind with gains: the six-DOF force WBC's six loops and the rigid PD's
natural frequencies (planar and chain), each scaled alone, each margin a sign change of the
growth rate checked directly."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from conftest import SCENARIOS

from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.analysis.tune import RANGE, TOLERANCE, loop_gains, margin, with_gains
from wbc_mujoco.config.scenario import load_scenario

LOOPS6 = ("k0x_n_per_m", "k0y_n_per_m", "k0z_n_per_m", "ktx_nm_per_rad", "kty_nm_per_rad", "ktz_nm_per_rad")


def _growth(scenario, gains) -> float:  # type: ignore[no-untyped-def]
    result = analyse(with_gains(scenario, gains), verdict=False)
    assert result is not None
    return result.max_growth_rate_per_s


@pytest.fixture(scope="module")
def slew(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    text = (SCENARIOS / "slew_3axis_3d.toml").read_text().replace("segments = 5", "segments = 1")
    path = tmp_path_factory.mktemp("tune") / "slew_small.toml"
    path.write_text(text, encoding="utf-8")
    return load_scenario(path)


@pytest.mark.parametrize("loop", range(6))
def test_the_six_dof_loops_scale_one_gain_each(slew, loop: int) -> None:  # type: ignore[no-untyped-def]
    """tune's six loops are the file's k0 and kt; doubling one doubles that loop's stiffness
    and, by the design rule Zc = 0.5 sqrt(k m), multiplies its Zc by sqrt(2), nothing else."""
    gains = loop_gains(slew)
    assert gains == {name: getattr(slew.controller, name) for name in LOOPS6}
    name = LOOPS6[loop]
    before = slew.controller.gains(slew.plant)
    after = with_gains(slew, {name: 2.0 * gains[name]}).controller.gains(slew.plant)
    for i in range(6):
        scale = 2.0 if i == loop else 1.0
        assert after.k0[i] == pytest.approx(scale * before.k0[i], rel=1e-12)
        assert after.zc[i] == pytest.approx(math.sqrt(scale) * before.zc[i], rel=1e-12)
        assert after.z0[i] == before.z0[i]


def test_a_six_dof_margin_brackets_a_sign_change(slew) -> None:  # type: ignore[no-untyped-def]
    """The torque loop about z: stable at the file's gain; its upper margin's bracket is at
    most TOLERANCE wide, stable at its lower end and unstable at its upper (direct checks)."""
    gains = loop_gains(slew)
    m = margin(slew, gains, "ktz_nm_per_rad", full=False)
    assert m.stable_at_one
    if m.upper is None:  # stable up to RANGE: then it must be stable there
        assert _growth(slew, {**gains, "ktz_nm_per_rad": RANGE * gains["ktz_nm_per_rad"]}) < STABLE_TOL_PER_S
        return
    lo, hi = m.upper
    assert 1.0 < lo < hi <= lo * (1 + TOLERANCE) * (1 + 1e-12)
    kt = gains["ktz_nm_per_rad"]
    assert _growth(slew, {**gains, "ktz_nm_per_rad": kt * lo}) < STABLE_TOL_PER_S
    assert _growth(slew, {**gains, "ktz_nm_per_rad": kt * hi}) >= STABLE_TOL_PER_S


def test_the_collocated_rigid_pd_on_the_chain_has_no_margin_to_find() -> None:
    """Fig. 5's PD with a ZVD shaper, sensing and pushing the actuator it moves: a collocated
    PD with positive gains is passive, so the chain is stable for every wn. tune must find
    no limit either way within its range, and the ends of the range are stable (direct checks)."""
    scenario = load_scenario(SCENARIOS / "fig05_rigid_pd_zvd.toml")
    gains = loop_gains(scenario)
    assert gains == {"natural_frequency_rad_s": scenario.controller.natural_frequency_rad_s}
    m = margin(scenario, gains, "natural_frequency_rad_s", full=False)
    assert m.stable_at_one and m.upper is None and m.lower is None
    wn = gains["natural_frequency_rad_s"]
    for factor in (1.0 / RANGE, RANGE):
        assert _growth(scenario, {"natural_frequency_rad_s": wn * factor}) < STABLE_TOL_PER_S


def test_the_planar_rigid_pd_scales_translation_and_attitude_apart(tmp_path: Path) -> None:
    """The planar PD's two loops: wn of x and y, and wn of theta (defaulting to the former);
    Kp = M wn^2 per axis (pole placement) moves only on the loop scaled."""
    scenario = load_scenario(SCENARIOS / "fig09_rigid_pd_notch.toml")
    spec = dataclasses.replace(scenario.controller, filter="none", shaper="none")
    scenario = dataclasses.replace(scenario, controller=spec)
    gains = loop_gains(scenario)
    assert set(gains) == {"natural_frequency_rad_s", "attitude_frequency_rad_s"}
    body = scenario.plant_kind.rigid_body(scenario.plant)
    for name, axes in (("natural_frequency_rad_s", (0, 1)), ("attitude_frequency_rad_s", (2,))):
        made = with_gains(scenario, {**gains, name: 2.0 * gains[name]}).make_controller()
        for i, m in enumerate(body.axis_inertias):
            wn = (gains["attitude_frequency_rad_s"] if i == 2 else gains["natural_frequency_rad_s"]) * (
                2.0 if i in axes else 1.0
            )
            assert made.gains.kp[i] == pytest.approx(m * wn**2, rel=1e-12)
