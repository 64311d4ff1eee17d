"""The compiled loop (``sim/compiled``) is the Python loop: piece by piece, whole runs, batches.

Every scenario file is run both ways in ``tests/test_scenarios.py``; here each compiled
form is checked against the Python object it stands for on its own (readers on random
states, controllers on random observation sequences, references at every period), then
the driver's parts that only show in special runs (divergence, refusals and the fallback,
the session afterwards, batches on threads). Expected values come from the Python code,
which is the reference (its physics is tested in its own files).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import quick_fig09
from engines import run_differences

from wbc_mujoco.actuators.motors import IdealMotors
from wbc_mujoco.config.parameters import apply_parameters
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.controllers.base import ZeroController
from wbc_mujoco.controllers.classic_wbc import IdealWbc, PidGains, PidWbc
from wbc_mujoco.controllers.filters import FilterBank, Filtered, low_pass, notch, tustin
from wbc_mujoco.controllers.force_wbc import ForceWbc, ForceWbcGains
from wbc_mujoco.controllers.force_wbc6 import ForceWbc6, ForceWbc6Gains
from wbc_mujoco.controllers.rigid_pd import RigidPd, RigidPdGains
from wbc_mujoco.controllers.rigid_pd6 import RigidPd6
from wbc_mujoco.controllers.shaping import shape_reference, zvd
from wbc_mujoco.errors import UsageError
from wbc_mujoco.references import Constant, PiecewiseLinear, Ramp, Reference, path_through_waypoints
from wbc_mujoco.sensing.models import IdentitySensors
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim import compiled
from wbc_mujoco.sim.batch import run_batch
from wbc_mujoco.sim.loop import run_loop
from wbc_mujoco.sim.plant import SinglePlant
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sim.session import Session

numba = pytest.importorskip("numba", reason="the compiled loop needs numba (the [compiled] extra)")

from wbc_mujoco.sim.compiled.controllers import control, controller_part, reference_table  # noqa: E402
from wbc_mujoco.sim.compiled.kernel import TRUTH_FIELDS  # noqa: E402
from wbc_mujoco.sim.compiled.parts import ObsLayout, Refusal  # noqa: E402
from wbc_mujoco.sim.compiled.readers import read, reader_part  # noqa: E402
from wbc_mujoco.sim.compiled.truth import probe_truth  # noqa: E402

EPS = np.finfo(float).eps
CHAIN = "fig05_force_wbc_k0_50.toml"


def _vector(obs: Observation) -> np.ndarray:
    """The kernel's observation vector (``parts.ObsLayout``) of a one-simulation observation."""
    moment = np.atleast_1d(obs.interface_moment_bus[0]) if obs.interface_moment_bus is not None else [0.0]
    parts = [obs.position[0], obs.applied[0], obs.interface[0], moment, obs.system_com[0]]
    return np.concatenate(parts + ([obs.attitude[0]] if obs.attitude is not None else []))


SIX_DOF = "fig09_3d.toml"
SIX_DOF_WHEELS = "slew_3axis_3d_wheels.toml"  # its reader adds the wheels' torque on the bus


MOUNTED = "hinged_panels_slew.toml"  # its reader adds the mounts' load cells
MOUNTED6 = "modal_array_slew_3d.toml"  # the six-DOF reader with the mounts' load cells
READERS = ["fig09_xy_translation.toml", CHAIN, "fig01_ideal_actuator.toml", SIX_DOF, SIX_DOF_WHEELS, MOUNTED, MOUNTED6]


@pytest.mark.parametrize("name", READERS)
def test_compiled_readers_read_what_the_kinds_readers_read(name: str) -> None:
    """300 random states: position, applied and mass centre are copies (bitwise; in six DOF
    the bus position and the attitude); the loads are the same arithmetic except the
    resultant (16 terms in the plane, 6 x 3n in six DOF), which numpy sums through BLAS or
    einsum's unrolled loops in an order of its own: any order is within (n - 1) eps
    sum|terms| of any other (we see bitwise equality in the plane). Six DOF: the rotation
    vector and the wheels' torque go through the same formulas, whose libm calls (atan2)
    may differ by an ulp between numpy's and numba's: a few eps of the values; every other
    sample's quaternion is taken off the unit sphere by 1e-6, as a noisy star tracker's is,
    and both renormalise it."""
    scenario = load_scenario(f"scenarios/{name}")
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    reader = kind.reader(model)
    part, layout = reader_part(reader)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    six = layout.attitude is not None
    for sample in range(300):
        data.qpos[:] = model.qpos0 + rng.normal(scale=0.05, size=model.nq)
        data.qvel[:] = rng.normal(size=model.nv)
        data.ctrl[:] = rng.normal(scale=50.0, size=model.nu)
        mujoco.mj_forward(model, data)
        sensordata = data.sensordata.copy()
        if six and sample % 2:
            sensordata[reader._quat] *= 1.0 + 1e-6
        expected = _vector(reader.read(sensordata[None, :]))
        got = np.empty(layout.size)
        read(part.code, sensordata, part.f, part.i, got)
        copies = [layout.position, layout.applied, layout.com]
        if six:
            copies = [slice(0, 3), slice(6, 9), layout.com]  # the rest is computed
            if not len(reader.wheel_axes):
                copies.append(slice(9, 12))
            np.testing.assert_array_equal(got[layout.attitude], expected[layout.attitude])
            computed = np.r_[3:6, 9:12]
            assert np.all(np.abs(got[computed] - expected[computed]) <= 8 * EPS * (np.abs(expected[computed]) + 1.0))
        exact = np.concatenate([np.arange(72)[c] for c in copies])
        np.testing.assert_array_equal(got[exact], expected[exact])
        loads = np.r_[layout.interface, layout.moment]
        bound = 15 * EPS * np.abs(expected[loads]).sum() * 16  # generous: |terms| <= 16 x |sum of them| here
        assert np.all(np.abs(got[loads] - expected[loads]) <= bound)


def _observations(n: int, moment: bool, count: int, seed: int) -> list[Observation]:
    """Random observations of n axes (6: six DOF, with a random unit attitude)."""
    rng = np.random.default_rng(seed)
    six = n == 6
    out = []
    for _ in range(count):
        attitude = rng.normal(size=(1, 4))
        out.append(
            Observation(
                position=rng.normal(size=(1, n)),
                applied=rng.normal(scale=30.0, size=(1, n)),
                interface=rng.normal(scale=5.0, size=(1, n)),
                interface_moment_bus=(rng.normal(size=(1, 3)) if six else rng.normal(size=1)) if moment else None,
                system_com=rng.normal(size=(1, 3 if six else 2 if moment else 1)),
                attitude=attitude / np.linalg.norm(attitude) if six else None,
            )
        )
    return out


PLANAR_REF = Reference((Ramp(0.6, 0.0, 1.0), Ramp(1.0, 0.0, 2.0), Constant(0.0)))
CHAIN_REF = Reference((Ramp(1.0, 0.0, 2.0),))
PLANAR_GAINS = ForceWbcGains(k0=(1000.0, 1000.0, 500.0), zc=(111.8, 111.8, 5.7), z0=(37.4, 40.0, 44.7))
# six DOF: a translation and a slew about a skew axis through pi/2 and on (the chart's far side)
SLEW = (Ramp(0.9, 0.0, 0.15), Ramp(1.4, 0.0, 0.15), Ramp(-0.6, 0.0, 0.15))
SIX_REF = Reference((*PLANAR_REF.axes[:2], Ramp(-0.3, 0.0, 1.0), *SLEW))
# M0 and the thrust moment about a design mass centre carried by the sensed bus pose (fig09_flight_like)
DESIGN_THRUST = {"moment_axis": "design_com", "design_com_m": (0.12, -0.05), "thrust_moment_in_torque_integral": True}
SIX_GAINS = ForceWbc6Gains(
    k0=(1000.0, 1000.0, 900.0, 500.0, 450.0, 520.0),
    zc=(111.8, 111.8, 100.0, 5.7, 5.1, 6.2),
    z0=(37.4, 40.0, 38.0, 44.7, 41.0, 43.0),
)


@pytest.mark.parametrize(
    ("controller", "n"),
    [
        (ForceWbc(PLANAR_GAINS, PLANAR_REF), 3),
        (ForceWbc(dataclasses.replace(PLANAR_GAINS, moment_axis="bus_centre"), PLANAR_REF), 3),
        (ForceWbc(dataclasses.replace(PLANAR_GAINS, thrust_moment_in_torque_integral=True), PLANAR_REF), 3),
        (ForceWbc(dataclasses.replace(PLANAR_GAINS, use_interface=False), PLANAR_REF), 3),
        (
            ForceWbc(
                dataclasses.replace(PLANAR_GAINS, **{**DESIGN_THRUST, "thrust_moment_in_torque_integral": False}),
                PLANAR_REF,
            ),
            3,
        ),
        (ForceWbc(dataclasses.replace(PLANAR_GAINS, **DESIGN_THRUST), PLANAR_REF), 3),
        (ForceWbc(ForceWbcGains(k0=(50.0,), zc=(25.0,), z0=(3.16,)), CHAIN_REF), 1),
        (IdealWbc(3.1623, CHAIN_REF), 1),
        (PidWbc(3.1623, PidGains.triple_pole(1.0, 10.0), CHAIN_REF), 1),
        (ForceWbc6(SIX_GAINS, SIX_REF), 6),
        (ForceWbc6(dataclasses.replace(SIX_GAINS, moment_axis="bus_centre"), SIX_REF), 6),
    ],
    ids=[
        "force_wbc",
        "bus_axis",
        "thrust_moment",
        "no_f0",
        "design_com",
        "design_com_thrust_moment",
        "chain_force_wbc",
        "ideal_wbc",
        "pid_wbc",
        "six",
        "bus6",
    ],
)
def test_compiled_controllers_command_what_the_controllers_command(controller: object, n: int) -> None:
    """200 periods of random observations: every command (and wave) bitwise equal (six DOF:
    random attitudes, so the attitude error goes through both branches of the log map's
    hemisphere and the reference's exp map away from and through its series)."""
    period = 1e-3
    six = n == 6
    layout = ObsLayout(n, 3 if six else 2 if n == 3 else 1, n > 1, nmoment=3 if six else 1, nattitude=4 if six else 0)
    part, state, reference, waves = controller_part(controller, layout)
    refs = reference_table(reference, 200, period)
    controller.reset()  # type: ignore[attr-defined]
    u, w = np.empty(n), np.empty(3 * n)
    for k, obs in enumerate(_observations(n, n > 1, 200, seed=n)):
        expected = controller(k * period, obs)  # type: ignore[operator]
        control(part.code, k * period, _vector(obs), n, part.f, part.i, state, refs[k], u, w)
        np.testing.assert_array_equal(u, expected[0])
        if waves:
            np.testing.assert_array_equal(w.reshape(3, n), controller.waves()[0])  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", ["fig09_xy_translation.toml", CHAIN, SIX_DOF])
def test_the_truth_probe_finds_each_channels_elements_and_weights(name: str) -> None:
    """Each kind's truth channels as the kernel records them (weighted sums of MjData
    elements, ``compiled/truth.py``) give the channel's own values, bitwise, at 50 random
    states; the six-DOF tips are found as the mean of their two nodes (weights 1/2) and
    the energy as the sum of MuJoCo's two terms (weights 1); the momenta (products of
    positions, velocities and rotations) are refused by name, and the plant is left as it was."""
    scenario = load_scenario(f"scenarios/{name}")
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    channels = kind.truth(model, plant, scenario.plant)
    gather = probe_truth(plant.data, channels)
    columns = {c[0]: (c[2], c[3]) for c in gather.channels}
    fields = [getattr(plant.data, f).reshape(-1) for f in TRUTH_FIELDS]
    rng = np.random.default_rng(5)
    for _ in range(50):
        plant.data.qpos[:] = model.qpos0 + rng.normal(scale=0.05, size=model.nq)
        plant.data.qvel[:] = rng.normal(size=model.nv)
        mujoco.mj_forward(model, plant.data)
        row = np.zeros(gather.ncol)
        for col in range(gather.ncol):  # the kernel's sum, term by term (kernel._record)
            for t in range(gather.start[col], gather.start[col + 1]):
                row[col] += gather.weight[t] * fields[gather.field[t]][gather.index[t]]
        for channel, out in gather.split(row[None]).items():
            np.testing.assert_array_equal(out[0], np.asarray(channels[channel]()), err_msg=channel)
    a, b = columns["energy_j"]
    assert b - a == 1 and list(gather.weight[gather.start[a] : gather.start[b]]) == [1.0, 1.0]
    if "tip_right" in columns:
        a, b = columns["tip_right"]
        assert np.all(gather.weight[gather.start[a] : gather.start[b]] == 0.5)
        assert np.all(np.diff(gather.start[a : b + 1]) == 2)  # two nodes per coordinate
        from wbc_mujoco.plants.spacecraft6.truth import spacecraft6_truth

        momenta = spacecraft6_truth(model, scenario.plant, plant.bind, momenta=True)
        before = {f: getattr(plant.data, f).copy() for f in TRUTH_FIELDS}
        with pytest.raises(Refusal, match="angular_momentum|linear_momentum"):
            probe_truth(plant.data, momenta)
        for field, value in before.items():
            np.testing.assert_array_equal(getattr(plant.data, field), value)


def _filter_bank(period: float) -> FilterBank:
    """A notch on x (10 Hz), a low-pass then a notch on y, nothing on theta."""
    w1, w2 = 2 * np.pi * 10.0, 2 * np.pi * 3.0
    return FilterBank(
        [
            [tustin(notch(w1, 0.3), period, w1)],
            [tustin(low_pass(w2), period, w2), tustin(notch(w1, 0.2), period, w1)],
            [],
        ]
    )


PD_GAINS = RigidPdGains(kp=(200.0, 150.0, 12.0), kd=(160.0, 120.0, 9.0))
PD_LIMITED = RigidPdGains(
    kp=(200.0, 150.0, 12.0), kd=(160.0, 120.0, 9.0), derivative_filter_s=0.01, max_command=(40.0, 30.0, 2.0)
)
PD6_GAINS = RigidPdGains(kp=(200.0, 150.0, 180.0, 12.0, 9.0, 15.0), kd=(160.0, 120.0, 140.0, 9.0, 7.0, 11.0))
PD6_LIMITED = RigidPdGains(
    kp=PD6_GAINS.kp, kd=PD6_GAINS.kd, derivative_filter_s=0.01, max_command=(40.0, 30.0, 35.0, 2.0, 1.5, 2.5)
)


@pytest.mark.parametrize(
    ("make", "n", "exact"),
    [
        (lambda: RigidPd(RigidPdGains(kp=(50.0,), kd=(20.0,)), CHAIN_REF), 1, True),
        (lambda: RigidPd(PD_GAINS, PLANAR_REF), 3, True),
        (lambda: RigidPd(PD_LIMITED, PLANAR_REF, com_offset_m=(0.12, -0.05)), 3, False),
        (lambda: Filtered(RigidPd(PD_GAINS, PLANAR_REF), command=_filter_bank(1e-3)), 3, False),
        (lambda: Filtered(RigidPd(PD_GAINS, PLANAR_REF), measurement=_filter_bank(1e-3)), 3, False),
        (lambda: PidWbc((3.0, 3.2, 0.4), PidGains.triple_pole(50.0, 10.0), PLANAR_REF), 3, True),
        (lambda: RigidPd(PD_GAINS, shape_reference(PLANAR_REF, zvd(4.0, 0.02))), 3, True),
        (lambda: RigidPd6(PD6_GAINS, SIX_REF), 6, True),
        (lambda: RigidPd6(PD6_LIMITED, SIX_REF), 6, True),
    ],
    ids=[
        "chain_pd",
        "planar_pd",
        "pd_about_com_limited",
        "pd_command_filter",
        "pd_measurement_filter",
        "pid_wbc3",
        "pd_shaped",
        "pd6",
        "pd6_limited",
    ],
)
def test_compiled_baselines_command_what_the_baselines_command(make, n: int, exact: bool) -> None:  # type: ignore[no-untyped-def]
    """300 periods of random observations: the rigid PD (with its derivative filter, limits
    and the mass-centre offset), the PD behind notch and low-pass banks on its command or
    its measurement, the classic WBC with a PID per planar axis and a PD on a ZVD-shaped
    reference: the commands are the Python controller's — bitwise where the arithmetic is
    the same scalars; within 1e-12 of the command's size where numpy takes its cosines
    vectorised or its filter banks' matrix products through BLAS (in its own order), a
    few eps per term of a stable recursion. The six-DOF PD (random attitudes: its SO(3)
    error through both hemispheres of the log map, the reference's exp map through its
    series) is the same scalar arithmetic as the Python one: bitwise."""
    controller = make()
    period = 1e-3
    six = n == 6
    layout = ObsLayout(6, 3, True, nmoment=3, nattitude=4) if six else ObsLayout(n, 2 if n == 3 else 1, n == 3)
    part, state, reference, _ = controller_part(controller, layout)
    refs = reference_table(reference, 300, period)
    controller.reset()
    u, w = np.empty(n), np.empty(3 * n)
    for k, obs in enumerate(_observations(n, n > 1, 300, seed=7 + n)):
        obs = dataclasses.replace(obs, position=0.01 * obs.position)  # within the limits' reach
        expected = controller(k * period, obs)
        control(part.code, k * period, _vector(obs), n, part.f, part.i, state, refs[k], u, w)
        if exact:
            np.testing.assert_array_equal(u, expected[0])
        else:
            np.testing.assert_allclose(u, expected[0], rtol=0.0, atol=1e-12 * (1.0 + np.abs(expected).max()))


def test_reference_tables_are_the_signals_at_every_period() -> None:
    """Each signal's scalar path (what a controller calls) at t = k T, bitwise, including a
    ramp whose end is not a whole number of periods from a start that is not zero."""
    x, y = path_through_waypoints([(0.0, 0.0), (0.5, 0.8), (1.2, -0.4)], 0.7, start_s=0.15)
    reference = Reference(
        (
            Ramp(0.6, 0.3, 0.7),
            Ramp(-1.0, 0.1, 0.0),
            Constant(2.5),
            PiecewiseLinear((0.0, 0.33, 1.1), (0.0, 1.0, -2.0)),
            x,
            y,
        )
    )
    period, n = 1e-3, 2500
    expected = np.array([reference(k * period) for k in range(n)])
    np.testing.assert_array_equal(reference_table(reference, n, period), expected)


def test_the_compiled_sensor_model_reads_what_the_noise_model_reads() -> None:
    """600 calls (past two of the model's 256-call blocks of normals) of a noise model with
    every imperfection on some channel — white noise, bias, a random walk, quantisation, a
    range, sample-and-hold, transport delay — on random sensordata: the kernel's reading
    (its normals drawn before the run from the same seed, ``compiled/sensors.py``) is the
    model's, bitwise, call for call."""
    from wbc_mujoco.sensing.noise import SensorNoiseModel, SensorNoiseParams
    from wbc_mujoco.sim.compiled.sensors import SensorPart, _noise

    slices = {"a": slice(0, 3), "b": slice(3, 5), "c": slice(5, 7), "d": slice(7, 8)}
    specs = {
        "a": SensorNoiseParams(white_std=0.3, bias=0.05, bias_walk_std_per_sqrt_s=0.2),
        "b": SensorNoiseParams(quantum=0.25, range_low=-1.0, range_high=1.5, bias=0.01),
        "c": SensorNoiseParams(sample_interval_s=0.003, delay_s=0.005),
        "d": SensorNoiseParams(white_std=0.1, quantum=0.05, sample_interval_s=0.002, delay_s=0.004),
    }
    model = SensorNoiseModel(slices, specs, 1e-3, seeds=np.array([11]))
    model.reset()
    calls = 600
    args = SensorPart(model).start(calls, 10)
    rng = np.random.default_rng(2)
    for _ in range(calls):
        sd = rng.normal(size=10)
        expected = model(0.0, sd[None, :])[0]
        _noise(sd, args[-1], *args[1:-1])  # the reading goes into the buffer, the last argument
        np.testing.assert_array_equal(args[-1], expected)


def _quick(tmp_path, **values) -> Scenario:  # type: ignore[no-untyped-def]
    return apply_parameters(load_scenario(quick_fig09(tmp_path)), values)


@pytest.mark.parametrize(
    ("values", "horizon_s", "quantity"),
    [
        ({"simulation.timestep_s": 0.006}, 2.4, "energy"),  # RK4 beyond omega dt = 2.83: the energy balance
        ({"controller.k0x_n_per_m": 1e9}, 0.5, None),  # k0 T^2 / m0 = 20: the per-period test
    ],
    ids=["energy_balance", "blow_up"],
)
def test_a_diverging_run_stops_at_the_same_sample_for_the_same_reason(tmp_path, values, horizon_s, quantity) -> None:  # type: ignore[no-untyped-def]
    scenario = dataclasses.replace(_quick(tmp_path, **values), horizon_s=horizon_s)
    python = run_scenario(scenario, allow_divergence=True)
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert fast.meta["engine"] == "compiled"
    assert python.diverged and 0 < python.diverged_at_s < horizon_s
    if quantity is not None:
        assert python.divergence_quantity == quantity
    assert not run_differences(python, fast)


@pytest.mark.parametrize("delay_steps", [3, 8, 11], ids=["within_a_period", "two_periods", "two_and_three_steps"])
def test_a_computation_delay_runs_compiled_as_in_python(tmp_path, delay_steps: int) -> None:  # type: ignore[no-untyped-def]
    """Four steps a period and a delay of 3 steps (the command arrives within its period),
    of 8 (two whole periods: at a period's start) and of 11 (two periods and three steps):
    the command's arrival splits the period as ``Session._consume`` does; the recorded runs
    are equal (1e-9 of each array's range, the engines' bound; bitwise here)."""
    values = {"simulation.control_period_steps": 4, "simulation.computation_delay_steps": delay_steps}
    scenario = dataclasses.replace(_quick(tmp_path, **values), horizon_s=0.3)
    python = run_scenario(scenario, allow_divergence=True)
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert fast.meta["engine"] == "compiled", fast.meta.get("engine_note")
    assert not python.diverged
    assert not run_differences(python, fast)


class NoisySensors(IdentitySensors):
    """A sensor model the compiled loop does not know (a subclass may compute differently)."""


class CappedMotors(IdealMotors):
    """An actuator model the compiled loop does not know."""


def _session(scenario: Scenario, n_periods: int, **changes) -> Session:  # type: ignore[no-untyped-def]
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    reader = kind.reader(model)
    options = {
        "n_periods": n_periods,
        "period_steps": 1,
        "period_s": scenario.simulation.control_period_s,
        "truth": kind.truth(model, plant, scenario.plant),
    }
    actuator = changes.pop("actuator", IdealMotors())
    truth = changes.pop("truth", None)
    if truth is not None:
        options["truth"] = truth(plant)
    return Session(plant, changes.pop("read", reader.read), actuator, **options, **changes)


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ({"sensors": NoisySensors()}, "NoisySensors"),
        ({"actuator": CappedMotors()}, "CappedMotors"),
        ({"controller": ZeroController()}, "ZeroController"),
        ({"truth": lambda plant: {"squared_qpos": lambda: plant.qpos**2}}, "squared_qpos"),
        ({"truth": lambda plant: {"actuator_state": lambda: np.zeros((1, 2))}}, "actuator_state"),
        ({"read": lambda sensordata: None}, "reader"),
    ],
    ids=["sensor_model", "actuator_model", "controller", "truth_channel", "not_mjdata", "reader"],
)
def test_a_piece_without_a_compiled_form_runs_in_python_and_says_so(tmp_path, change, named) -> None:  # type: ignore[no-untyped-def]
    scenario = _quick(tmp_path)
    change = dict(change)
    controller = change.pop("controller", None) or scenario.make_controller()
    if "read" in change:  # a plain function as the reader: a real reader behind it, for the run
        real = scenario.plant_kind.reader(scenario.plant_kind.compile(scenario.plant, scenario.simulation))
        change["read"] = lambda sensordata: real.read(sensordata)
    session = _session(scenario, 60, **change)
    before = {f: getattr(session.plant.data, f).copy() for f in TRUTH_FIELDS}
    note = compiled.refusal(session, controller)
    assert note is not None and named in note
    for field, value in before.items():  # the truth probe put the plant back as it was, bit for bit
        np.testing.assert_array_equal(getattr(session.plant.data, field), value)
    record = run_loop(session, controller, engine="compiled")
    assert record.engine == "python" and named in record.engine_note
    reference = run_loop(_session(scenario, 60, **change), controller)
    np.testing.assert_array_equal(record.position, reference.position)
    np.testing.assert_array_equal(record.command, reference.command)


def test_the_session_goes_on_from_where_the_compiled_loop_left_it(tmp_path) -> None:  # type: ignore[no-untyped-def]
    scenario = _quick(tmp_path)
    session = _session(scenario, 120)
    record = run_loop(session, scenario.make_controller(), engine="compiled")
    assert record.engine == "compiled" and session.k == 120 and session.done
    np.testing.assert_array_equal(session.observe().position, record.position[-1])
    with pytest.raises(UsageError, match="the run is over"):
        session.step(np.zeros((1, 3)))


def test_a_batch_on_threads_is_the_python_batch(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Four dispersed variants and one that blows up, on two threads: each variant is the
    Python Batch's (bitwise here, 1e-9 of the range asked), the diverging one stops alone.

    A diverged variant of a Batch keeps stepping beside the others, so its MuJoCo warning
    count goes on growing after its record ends; on threads it stops at its divergence,
    as its single run does, and counts what its single run counts."""
    base = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.6)
    variants = [
        {},
        {"spacecraft.appendages.left.kx_n_per_m": 8123.45678901234, "spacecraft.bus.mass_kg": 45.5},
        {"spacecraft.appendages.right.mass_kg": 0.23, "controller.k0x_n_per_m": 1500.0},
        {"spacecraft.bus.inertia_kgm2": 0.31, "controller.zct": 7.0},
        {"controller.k0x_n_per_m": 1e9},
    ]
    scenarios = [apply_parameters(base, v) for v in variants]
    python = run_batch(scenarios, nthread=1)
    fast = run_batch(scenarios, nthread=2, engine="compiled")
    assert [t.meta["engine"] for t in fast] == ["compiled"] * 5
    assert python[-1].diverged and not any(t.diverged for t in python[:-1])
    for a, b in zip(python[:-1], fast[:-1], strict=True):
        assert not run_differences(a, b)
    assert not run_differences(dataclasses.replace(python[-1], warnings=fast[-1].warnings), fast[-1])
    assert fast[-1].warnings == run_scenario(scenarios[-1], allow_divergence=True).warnings


def test_an_edit_of_any_compiled_source_clears_the_kernel_cache(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """numba keys a cached function on its own file; the kernel inlines other files' code."""
    from wbc_mujoco.sim.compiled.parts import clear_stale_cache

    (tmp_path / "kernel.py").write_text("x = 1\n")
    (tmp_path / "readers.py").write_text("y = 1\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    (cache / "kernel.run_segment-1.py311.nbi").write_bytes(b"old")
    assert clear_stale_cache(tmp_path) and not list(cache.glob("*.nbi"))
    (cache / "kernel.run_segment-1.py311.nbi").write_bytes(b"new")
    assert not clear_stale_cache(tmp_path) and list(cache.glob("*.nbi"))  # nothing changed: kept
    (tmp_path / "loop.py").write_text("z = 1\n")  # no compiled code in it: nothing to clear
    assert not clear_stale_cache(tmp_path) and list(cache.glob("*.nbi"))
    (tmp_path / "readers.py").write_text("y = 2\n")  # another file than the kernel's
    assert clear_stale_cache(tmp_path) and not list(cache.glob("*.nbi"))


@pytest.mark.parametrize("name", ["fig11_reaction_wheel.toml", SIX_DOF_WHEELS])
def test_the_compiled_wheels_drive_what_the_wheel_models_drive(name: str) -> None:
    """300 random commands at random wheel speeds (a third at or past the speed limit) and,
    in six DOF, random sensed attitudes: the force motors' ctrl is the command (bitwise),
    the wheel motors' ctrl and ``wheel_limited`` are the Python models' (the planar wheel
    bitwise; the set's allocation through numpy's matmuls within a few eps of its torque
    limit), with commands and speeds that make both outcomes, cut and not, common."""
    from wbc_mujoco.sim.compiled.kernel import _drive_wheels
    from wbc_mujoco.sim.compiled.loop import _actuator
    from wbc_mujoco.sim.run import make_session

    scenario = load_scenario(f"scenarios/{name}")
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    session = make_session(kind, scenario.plant, model, plant, 1.0, scenario.simulation)
    wheels = session.actuator.torque  # type: ignore[attr-defined]
    n = session.command_size
    form = _actuator(session, n)
    limit_t, limit_w = wheels.params.max_torque_nm, wheels.params.max_speed_rad_per_s
    spin = np.atleast_1d(wheels._spin)
    cols = np.atleast_1d(wheels._cols if n == 6 else wheels._col)
    rng = np.random.default_rng(4)
    cut = 0
    for sample in range(300):
        plant.data.qvel[spin] = rng.uniform(-1.2, 1.2, size=spin.size) * limit_w
        command = rng.normal(scale=1.5 * limit_t, size=(1, n))
        attitude = rng.normal(size=4)
        obs = np.zeros(28)
        obs[24:28] = attitude / np.linalg.norm(attitude)
        zeros = np.zeros((1, n))
        observation = Observation(zeros, zeros, zeros, None, np.zeros((1, 3)), attitude=obs[None, 24:28])
        for _ in session.actuator.drive(command, observation if n == 6 else None, 1):
            pass
        expected, limited = plant.data.ctrl.copy(), float(wheels.limited[0])
        plant.data.ctrl[:] = np.nan
        u = command[0]  # the force motors unlimited here: what they give is the command
        _drive_wheels(u, u, obs, plant.data.ctrl, plant.data.qvel, form.part.i, form.part.f, form.state)
        forces = list(session.actuator.forces.columns)  # type: ignore[attr-defined]
        np.testing.assert_array_equal(plant.data.ctrl[forces], command[0, forces])
        bound = 0.0 if n == 3 else 8 * EPS * limit_t
        assert np.all(np.abs(plant.data.ctrl[cols] - expected[cols]) <= bound), sample
        assert form.state[0] == limited, sample
        cut += limited
    assert 20 <= cut <= 280  # both outcomes, cut and not, seen often


def test_a_kinds_energy_channel_the_wheels_form_does_not_know_is_refused() -> None:
    """The wheels' form records the kind's ``energy_j`` itself (the structure's energy, the
    rotor's spin taken out) only after checking it against the kind's channel: a channel
    that is MuJoCo's whole energy instead is refused by name, and the run stays in Python."""
    from wbc_mujoco.sim.run import make_session

    scenario = load_scenario("scenarios/fig11_reaction_wheel.toml")
    kind = scenario.plant_kind
    model = kind.compile(scenario.plant, scenario.simulation)
    plant = SinglePlant(model)
    truth = dict(kind.truth(model, plant, scenario.plant))
    energy = plant.bind("energy")
    truth["energy_j"] = lambda: energy.sum(axis=1)
    session = make_session(kind, scenario.plant, model, plant, 0.2, scenario.simulation, truth=truth)
    note = compiled.refusal(session, scenario.make_controller())
    assert note is not None and "energy_j" in note


@pytest.mark.parametrize(
    ("saturation", "extra"),
    [
        ({"max_force_n": 4.0, "max_torque_nm": 0.5}, {}),
        ({"max_force_n": 4.0, "force_mode": "norm", "report": "commanded"}, {}),
        ({"max_force_n": 4.0, "max_torque_nm": 0.5}, {"computation_delay_steps": 3, "control_period_steps": 2}),
        ({"max_force_n": 4.0}, {"wheel": {}}),
    ],
    ids=["axis_achieved", "norm_commanded", "delayed", "beside_a_wheel"],
)
def test_saturated_motors_run_compiled_as_in_python(tmp_path, saturation: dict, extra: dict) -> None:  # type: ignore[no-untyped-def]
    """Limits small enough that the quick Fig. 9 manoeuvre saturates them, per axis and on
    the force vector's norm, the applied reading the achieved force or the request (the
    windup case), under a computation delay, and on the force motors beside a wheel: the
    compiled runs are the Python runs (1e-9 of each array's range; bitwise here)."""
    from wbc_mujoco.config.scenario import parse_scenario
    from wbc_mujoco.config.schema import read_toml

    doc = read_toml(quick_fig09(tmp_path), "scenario")
    doc["horizon_s"] = 0.4
    doc["actuators"] = {"saturation": saturation}
    if "wheel" in extra:
        doc["actuators"].update(forces="motors", torque="wheel", wheel={})
    for key in ("computation_delay_steps", "control_period_steps"):
        if key in extra:
            doc.setdefault("simulation", {})[key] = extra[key]
    scenario = parse_scenario(doc, "fig09_saturated")
    python = run_scenario(scenario, allow_divergence=True)
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled")
    assert fast.meta["engine"] == "compiled", fast.meta.get("engine_note")
    assert np.abs(python.command[:, :2]).max() > 4.0  # the limit was reached
    assert not run_differences(python, fast)


def test_the_compiled_oracle_commands_what_the_lqr_oracle_commands() -> None:
    """The ORACLE LQR on fig11_translate_and_slew (its target following the manoeuvre as a
    rigid motion, the deviation turned into the final frame while the body still turns) on
    200 random full states along the reference: the command is the Python oracle's within
    1e-12 of its size (numpy takes K x through BLAS, in its own order: (nx - 1) eps of the
    sum of |terms|, here well under that)."""
    from wbc_mujoco.config.scenario import parse_scenario
    from wbc_mujoco.config.schema import read_toml
    from wbc_mujoco.sensing.oracle import OracleObservation
    from wbc_mujoco.sim.compiled.controllers import lqr_table

    doc = read_toml(Path("scenarios/fig11_translate_and_slew.toml"), "scenario")
    doc["controller"] = {"type": "lqr_oracle"}
    controller = parse_scenario(doc, "slew_oracle").make_controller()
    nq = controller.qpos_target.size
    nx = controller.gain.shape[1]
    layout = ObsLayout(3, 2, True, nstate=nx)
    part, _, _, _ = controller_part(controller, layout)
    period, count = 0.02, 200  # 4 s: through the ramps, where the body turns
    table = lqr_table(controller, count, period)
    rng = np.random.default_rng(9)
    turned = 0
    for k in range(count):
        t = k * period
        x = controller.target(t) + rng.normal(scale=0.01, size=nx)
        base = _observations(3, True, 1, seed=k)[0]
        obs = OracleObservation(
            **{f: getattr(base, f) for f in ("position", "applied", "interface", "interface_moment_bus", "system_com")},
            qpos=x[None, :nq],
            qvel=x[None, nq:],
        )
        expected = controller(t, obs)[0]
        vector = np.concatenate([_vector(base), x])
        u = np.empty(3)
        control(part.code, t, vector, 3, part.f, part.i, np.zeros(1), table[k], u, np.empty(9))
        np.testing.assert_allclose(u, expected, rtol=0.0, atol=1e-12 * (1.0 + np.abs(expected).max()))
        turned += table[k, -1] != 0.0
    assert turned > 50  # the turning branch was taken


@pytest.mark.parametrize("name", ["slew_3axis_3d.toml", "slew_3axis_3d_thrusters.toml"])
def test_the_six_dof_rigid_pd_of_compare_flies_compiled_as_in_python(name: str) -> None:
    """compare's six-DOF rigid PD (``scenarios/compare``: on the ideal motors and on the
    twelve PWM jets) runs in the compiled loop and gives the Python loop's run over the
    first second of its manoeuvre (1e-9 of each array's range; bitwise here)."""
    from wbc_mujoco.config.compare import load_compare

    compare = load_compare(Path("scenarios/compare") / name)
    scenario = dataclasses.replace(compare.scenario("rigid_pd"), horizon_s=1.0)
    controller = scenario.make_controller()
    assert type(controller) is RigidPd6
    fast = run_scenario(scenario, allow_divergence=True, engine="compiled", controller=controller)
    assert fast.meta["engine"] == "compiled", fast.meta.get("engine_note")
    python = run_scenario(scenario, allow_divergence=True, controller=controller)
    assert not run_differences(python, fast)
