"""The six-loop force-WBC controller, without MuJoCo: import isolation, gains, the planar
controller as its special case, batches, and its linear form against the controller itself."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from wbc_mujoco.controllers.force_wbc import ForceWbc, ForceWbcGains
from wbc_mujoco.controllers.force_wbc6 import ForceWbc6, ForceWbc6Gains
from wbc_mujoco.controllers.linear import PoseLayout
from wbc_mujoco.controllers.so3 import axis_angle_to_quat, quat_exp, quat_log, quat_mul
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.plants.spacecraft6.controllers import ForceWbc6Spec
from wbc_mujoco.plants.spacecraft6.params import Bus6Params, Spacecraft6Params
from wbc_mujoco.references import Constant, Ramp, Reference
from wbc_mujoco.sensing.observation import Observation

INERTIA = np.diag([0.3, 0.4, 0.26041666666666669])
TABLE1 = {"design_mass_kg": 0.2}
DESIGN = dict(
    k0_n_per_m=(1000.0,) * 3,
    kt_nm_per_rad=(500.0,) * 3,
    design_k_n_per_m=(7000.0, 8000.0, 7000.0),
    design_krot_n_per_m=(10000.0,) * 3,
    design_mass_kg=0.2,
)


def test_controller_imports_no_mujoco() -> None:
    """In a fresh interpreter the controller (and what it imports) loads neither MuJoCo nor
    dm_control."""
    code = (
        "import sys, wbc_mujoco.controllers.force_wbc6, wbc_mujoco.controllers.so3\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'dm_control')]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_design_impedances_are_section_3_1() -> None:
    g = ForceWbc6Gains.design(50.0, INERTIA, (1000, 2000, 3000), (400, 500, 600), (7000, 8000, 7000), (10000,) * 3, 0.2)
    assert g.k0 == (1000, 2000, 3000, 400, 500, 600)
    expected_zc = [0.5 * math.sqrt(k * 50.0) for k in (1000, 2000, 3000)]
    expected_zc += [0.5 * math.sqrt(k * INERTIA[i, i]) for i, k in enumerate((400, 500, 600))]
    np.testing.assert_allclose(g.zc, expected_zc, rtol=1e-15)
    np.testing.assert_allclose(g.z0, [math.sqrt(k * 0.2) for k in (7000, 8000, 7000, 10000, 10000, 10000)], rtol=1e-15)


def test_spec_defaults_and_overrides() -> None:
    """With Table 1's gains given, the spec's design is the one above; zc/z0 fields replace
    one loop's impedance."""
    given = {"k0x_n_per_m": 1000.0, "k0y_n_per_m": 1000.0, "k0z_n_per_m": 1000.0}
    given |= {"ktx_nm_per_rad": 500.0, "kty_nm_per_rad": 500.0, "ktz_nm_per_rad": 500.0}
    spec = ForceWbc6Spec(zcrz=7.0, z0z=3.0, **given)  # type: ignore[arg-type]
    bus = Bus6Params(inertia_kgm2=tuple(map(tuple, INERTIA)))  # type: ignore[arg-type]
    plant = Spacecraft6Params(bus=bus)
    g, want = spec.gains(plant), ForceWbc6Gains.design(50.0, INERTIA, **DESIGN)  # type: ignore[arg-type]
    assert g.k0 == want.k0
    assert g.zc == (*want.zc[:5], 7.0) and g.z0 == (*want.z0[:2], 3.0, *want.z0[3:])
    with pytest.raises(ParameterError) as err:
        ForceWbc6Spec(k0z_n_per_m=0.0, zcrx=-1.0, moment_axis="nowhere", use_interface=1)  # type: ignore[arg-type]
    assert {p.field for p in err.value.problems} == {"k0z_n_per_m", "zcrx", "moment_axis", "use_interface"}


def test_bad_gains_report_every_problem() -> None:
    with pytest.raises(ParameterError) as err:
        ForceWbc6Gains(k0=(1.0,) * 5, zc=(1.0, -1.0, 1, 1, 1, 1), z0=(1.0,) * 6, moment_axis="nowhere")  # type: ignore[arg-type]
    assert {p.field for p in err.value.problems} == {"k0", "zc[1]", "moment_axis"}
    with pytest.raises(ParameterError) as err:
        ForceWbc6Gains.design(-1.0, np.eye(2), (1.0, 0.0, 1.0), (1.0,) * 3, (1.0,) * 3, (1.0,) * 3, 0.2)
    assert {p.field for p in err.value.problems} == {"bus_mass_kg", "k0_n_per_m[1]", "bus_inertia_kgm2"}


def _observations(n: int, seed: int) -> list[tuple[Observation, Observation]]:
    """Random planar observations and the same ones as six-DOF observations (z = 0, rotation
    about z only)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        pos, applied, interface = rng.normal(size=(1, 3)), rng.normal(size=(1, 3)), rng.normal(size=(1, 3))
        moment_bus, com = rng.normal(size=1), rng.normal(size=(1, 2))
        planar = Observation(pos, applied, interface, moment_bus, com)
        z = np.zeros((1, 1))
        quat = axis_angle_to_quat(np.array([0.0, 0.0, 1.0]), pos[:, 2])
        six = Observation(
            position=np.hstack([pos[:, :2], z, quat_log(quat)]),
            applied=np.hstack([applied[:, :2], z, z, z, applied[:, 2:]]),
            interface=np.hstack([interface[:, :2], z, z, z, interface[:, 2:]]),
            interface_moment_bus=np.hstack([z, z, moment_bus[:, None]]),
            system_com=np.hstack([com, z]),
            attitude=quat,
        )
        out.append((planar, six))
    return out


@pytest.mark.parametrize("moment_axis", ["system_com", "bus_centre"])
@pytest.mark.parametrize("use_interface", [True, False])
def test_planar_controller_is_the_special_case(moment_axis: str, use_interface: bool) -> None:
    """Fed the same in-plane history, the x, y and z-torque loops command what the planar
    controller commands (the attitude error is exactly theta - theta_ref for a rotation
    about z, up to the rounding of the quaternion maths); the others command nothing."""
    planar_gains = ForceWbcGains.planar(
        50.0,
        float(INERTIA[2, 2]),
        design_kx_n_per_m=7000.0,
        design_ky_n_per_m=8000.0,
        design_kd_n_per_m=10000.0,
        design_mass_kg=0.2,
        use_interface=use_interface,
        moment_axis=moment_axis,
    )
    gains6 = ForceWbc6Gains.design(50.0, INERTIA, **DESIGN, use_interface=use_interface, moment_axis=moment_axis)  # type: ignore[arg-type]
    x, y, theta = Ramp(0.6, 0.0, 1.0), Ramp(1.0, 0.0, 2.0), Ramp(0.8, 0.5, 2.0)
    planar = ForceWbc(planar_gains, Reference((x, y, theta)))
    zero = Constant(0.0)
    six = ForceWbc6(gains6, Reference((x, y, zero, zero, zero, theta)))
    for k, (obs2, obs6) in enumerate(_observations(300, seed=5)):
        t = 0.01 * k
        u2, u6 = planar(t, obs2)[0], six(t, obs6)[0]
        # |theta| < 4 here: the quaternion round trip loses ~1e-15 rad; times kt = 500 N m/rad
        np.testing.assert_allclose(u6[[0, 1, 5]], u2, rtol=0, atol=1e-11)
        assert np.all(np.abs(u6[[2, 3, 4]]) < 1e-12)


def _random_obs(rng: np.random.Generator, rows: int) -> Observation:
    q = rng.normal(size=(rows, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return Observation(
        position=np.hstack([rng.normal(size=(rows, 3)), quat_log(q)]),
        applied=rng.normal(size=(rows, 6)),
        interface=rng.normal(size=(rows, 6)),
        interface_moment_bus=rng.normal(size=(rows, 3)),
        system_com=rng.normal(size=(rows, 3)),
        attitude=q,
    )


def _row(obs: Observation, i: int) -> Observation:
    return Observation(*(getattr(obs, f)[i : i + 1] for f in obs.__dataclass_fields__))  # type: ignore[misc]


def test_batch_rows_are_single_runs() -> None:
    """Row i of a batch command is bitwise what the controller gives row i alone, with
    per-row gains too; a + b = q0 (Eq. 2)."""
    gains = [ForceWbc6Gains.design(50.0 + i, INERTIA, **DESIGN) for i in range(3)]  # type: ignore[arg-type]
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    ref = Reference(
        (Ramp(0.6, 0.0, 1.0), Ramp(1.0, 0.0, 2.0), Ramp(-0.5, 0.0, 1.5), *(Ramp(a, 0.0, 2.0) for a in axis))
    )
    rng = np.random.default_rng(2)
    batch = ForceWbc6.batched(gains, ref)
    singles = [ForceWbc6(g, ref) for g in gains]
    obs = [_random_obs(rng, 3) for _ in range(20)]
    for k, o in enumerate(obs):
        u = batch(0.05 * k, o)
        for i, single in enumerate(singles):
            np.testing.assert_array_equal(single(0.05 * k, _row(o, i))[0], u[i])
    a, b, _ = batch.wave_parts()
    q0, _ = batch.coordinates(0.05 * (len(obs) - 1), obs[-1])
    np.testing.assert_allclose(a + b, q0, rtol=0, atol=1e-15)
    batch.reset()
    with pytest.raises(UsageError):
        batch.wave_parts()


def _pose_obs(y: np.ndarray, layout: PoseLayout) -> Observation:
    """The observation whose measurement vector (PoseLayout) is y (22,)."""
    q = y[layout.attitude]
    return Observation(
        position=np.hstack([y[:3], quat_log(q)])[None],
        applied=y[None, 7:13],
        interface=y[None, 13:19],
        interface_moment_bus=y[None, 19:22],
        system_com=np.zeros((1, 3)),
        attitude=q[None],
    )


@pytest.mark.parametrize("moment_axis", ["system_com", "bus_centre"])
def test_linear_form_is_the_controller_near_its_target(moment_axis: str) -> None:
    """Near the final reference (a slew of 1.2 rad about a skew axis, the sensed quaternion
    on the other hemisphere), the controller's commands for a small random measurement
    history equal the linear form's driven by the same history, to second order in its
    size: with perturbations of 1e-6 the quadratic remainder is ~1e-12 of the command."""
    gains = ForceWbc6Gains.design(50.0, INERTIA, **DESIGN, moment_axis=moment_axis)  # type: ignore[arg-type]
    p_f, r_f = np.array([0.3, -0.2, 0.1]), 1.2 * np.array([0.36, -0.48, 0.8])
    controller = ForceWbc6(gains, Reference(tuple(Constant(v) for v in (*p_f, *r_f))))
    layout, dt, size = PoseLayout(), 1e-3, 1e-6
    y_eq = np.zeros(layout.size)
    y_eq[:3], y_eq[layout.attitude] = p_f, -quat_exp(r_f)  # -q: the same attitude
    form = controller.linear_form(dt, layout, _pose_obs(y_eq, layout))
    # the first call only starts the integrals; at the operating point it commands nothing
    assert np.abs(controller(0.0, _pose_obs(y_eq, layout))).max() < 1e-12
    rng = np.random.default_rng(4)
    xi = np.zeros(form.A.shape[0])
    for k in range(1, 50):
        y = y_eq + size * rng.normal(size=layout.size)
        y[layout.attitude] = quat_mul(quat_exp(size * rng.normal(size=3)), y_eq[layout.attitude])  # a unit quaternion
        dy = y - y_eq
        u = controller(k * dt, _pose_obs(y, layout))[0]
        xi = form.A @ xi + form.B @ dy
        np.testing.assert_allclose(u, form.C @ xi + form.D @ dy, rtol=0, atol=1e-9 * np.abs(u).max())


def test_a_bare_bus_has_its_own_mass_and_inertia_and_table1_gets_the_papers_gains() -> None:
    """The rigid mass properties behind the derived gains: a bus with no panel is its own
    mass and the diagonal of its own tensor (exactly: one body at the origin); on Table 1 in
    six DOF the rule gives the paper's k0 = 1000 N/m on x, y, z and kt = 500 N m/rad about the
    planar model's axis (its J is the planar J about the mass centre)."""
    from wbc_mujoco.config.scenario import load_scenario
    from wbc_mujoco.plants.spacecraft6.controllers import derived_loop_gains, rigid_mass_properties

    bus = Bus6Params(mass_kg=80.0, inertia_kgm2=tuple(map(tuple, INERTIA)))  # type: ignore[arg-type]
    mass, diag = rigid_mass_properties(Spacecraft6Params(bus=bus, panels=()))
    assert mass == pytest.approx(80.0, rel=1e-12)
    np.testing.assert_allclose(diag, np.diag(INERTIA), rtol=1e-9)
    gains = derived_loop_gains(load_scenario("scenarios/fig09_3d.toml").plant)
    for axis in "xyz":
        assert gains[f"k0{axis}_n_per_m"] == pytest.approx(1000.0, rel=1e-9)
    assert max(gains[f"kt{a}_nm_per_rad"] for a in "yz") == pytest.approx(500.0, rel=1e-6)


@pytest.mark.slow
def test_a_six_dof_spacecraft_with_no_gains_flies_checked_derived_gains_that_hold() -> None:
    """A 250 kg bus with 3 m, 0.6 Hz arrays in six DOF and no [controller]: Table 1's constant
    gains (the old default) make its ry loop grow; the derived gains, checked, hold with a
    margin of 2 on every loop."""
    import tomllib

    from wbc_mujoco.analysis import tune as tn
    from wbc_mujoco.analysis.gain_check import check_gains
    from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
    from wbc_mujoco.config.scenario import parse_scenario

    panel = (
        "segments = 4\nmass_kg = 1.5\ngap_m = 0.75\nkx_n_per_m = 3094.4\nky_n_per_m = 3536.4\nkd_n_per_m = 4420.5\n"
        "thickness_m = 0.75\nweb_x_n_per_m = 1500.0\nweb_y_n_per_m = 1500.0\ndamping_ns_per_m = 8.39\n"
    )
    text = (
        'title = "sat250 6-DOF"\nkind = "spacecraft6"\nhorizon_s = 40.0\n[spacecraft6.bus]\nmass_kg = 250.0\n'
        "bar_height_m = 0.75\ninertia_kgm2 = [[110.0, 0.0, 0.0], [0.0, 90.0, 0.0], [0.0, 0.0, 150.0]]\n"
        + "".join(f'[[spacecraft6.panels]]\nside = "{s}"\n{panel}' for s in ("left", "right"))
        + '[reference.x]\ntype = "ramp"\namplitude = 1.0\nduration_s = 5.0\n'
    )
    scenario = parse_scenario(tomllib.loads(text), "sat250_6dof")
    table1 = {f"k0{a}_n_per_m": 1000.0 for a in "xyz"} | {f"kt{a}_nm_per_rad": 500.0 for a in "xyz"}
    shared: dict = {}  # type: ignore[type-arg]
    assert tn.growth_rate(scenario, table1, shared) > STABLE_TOL_PER_S
    check = check_gains(scenario, shared)
    assert check is not None and check.stable and all(c.holds for c in check.loops)
    assert {c.source for c in check.loops} == {"derived"}


def test_the_summary_names_the_six_loops_gains_and_which_were_derived() -> None:
    """describe (the JSON's ``controller`` and the run table's line): the gains flown, the
    Sec. 3.1 impedances, and the loops whose gain came from the plant (the others given)."""
    spec = ForceWbc6Spec(k0x_n_per_m=800.0, ktz_nm_per_rad=300.0)
    plant = Spacecraft6Params()
    record, g = spec.describe(plant), spec.gains(plant)
    assert record["k0"] == list(g.k0) and record["zc"] == list(g.zc) and record["z0"] == list(g.z0)
    assert record["k0"][0] == 800.0 and record["k0"][5] == 300.0
    assert record["from_plant"] == ["k0y_n_per_m", "k0z_n_per_m", "ktx_nm_per_rad", "kty_nm_per_rad"]
