"""Property-based tests of hostile scenario and compare files (issue 25): generated files with
[simulation], [actuators] (thrusters, explicit jet sets, a wheel, saturation) and [sensors]
tables, hostile numbers among plausible ones. The contract: a valid Scenario (whose
hardware and sensor models build) or a ScenarioError with one line per problem naming the
file; run through the CLI, exit 0, 2 or 3 with one-line messages, no traceback, no numpy
warning (warnings are errors here), no NaN in the JSON and nothing half-written."""

from __future__ import annotations

import math
from pathlib import Path

from conftest import SCENARIOS
from hostile import FAST, RUNS, hostile_numbers, junk, main, numbers, to_toml
from hypothesis import event, given
from hypothesis import strategies as st

from wbc_mujoco.config.compare import load_compare
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.errors import ParameterError, ScenarioError

SMALL = {  # one panel segment a side: a run past the parse costs a second or two
    "horizon_s": 0.05,
    "spacecraft": {"appendages": [{"side": "left", "segments": 1}, {"side": "right", "segments": 1}]},
}
plausible = st.floats(0.0, 0.2) | st.sampled_from([1e-5, 1e-3, 0.01, 0.5, 1.0, 10.0])


def _maybe(keys: dict[str, st.SearchStrategy], values: st.SearchStrategy | None = None) -> st.SearchStrategy:
    """A table holding a random subset of keys, each from its own strategy (or ``values``)."""
    return st.fixed_dictionaries({}, optional={k: (values if values is not None else v) for k, v in keys.items()})


def _jets(value: st.SearchStrategy) -> st.SearchStrategy:
    angle = st.sampled_from([0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0])
    entry = st.builds(
        lambda i, x, y, a, f: {"name": f"j{i}", "position_m": [x, y], "direction": [math.cos(a), math.sin(a)], **f},
        st.integers(0, 3),
        value,
        value,
        angle,
        _maybe({"max_thrust_n": value, "isp_s": value}),
    )
    return st.lists(entry, max_size=6)


def documents(value: st.SearchStrategy) -> st.SearchStrategy:
    """Scenario documents over SMALL with hardware and sensor tables of ``value`` numbers."""
    simulation = _maybe({"computation_delay_s": value, "seed": value, "control_period_s": value, "timestep_s": value})
    thrusters = _maybe(
        {
            "max_thrust_n": value,
            "min_on_time_s": value,
            "thrust_error_bias": value,
            "thrust_error_std": value,
            "response_time_s": value,
            "modulation": st.sampled_from(["pwm", "schmitt", "throttled", "fm"]),
            "set": _jets(value),
        }
    )
    actuators = st.fixed_dictionaries(
        {
            "forces": st.sampled_from(["motors", "thrusters", "ion"]),
            "torque": st.sampled_from(["motors", "thrusters", "wheel"]),
        },
        optional={
            "thrusters": thrusters,
            "wheel": _maybe({"max_torque_nm": value, "inertia_kgm2": value}),
            "saturation": _maybe({"max_force_n": value, "max_torque_nm": value}),
        },
    )
    sensor = _maybe({"white_std": value, "bias": value, "quantum": value, "range_high": value, "delay_s": value})
    sensors = st.fixed_dictionaries(
        {}, optional={"noise_scale": value, "bus_pos": sensor, "bus_theta": sensor, "loadcell_length": sensor}
    )
    tables = st.fixed_dictionaries(
        {}, optional={"simulation": simulation, "actuators": actuators, "sensors": sensors, "horizon_s": value}
    )
    return tables.map(lambda extra: {**SMALL, **extra})


def _write(tmp: Path, doc: dict) -> Path:
    path = tmp / "case.toml"
    path.write_text(to_toml(doc), encoding="utf-8")
    return path


def _outcome(path: Path) -> Scenario | ScenarioError:
    try:
        scenario = load_scenario(path)
    except ScenarioError as err:
        lines = str(err).splitlines()
        assert lines and all(line.startswith(f"{path}: ") for line in lines), lines
        if isinstance(err, ParameterError):
            assert len(err.problems) == len(lines)  # one line per problem
        return err
    kind = scenario.plant_kind
    kind.actuator(scenario.plant)  # the hardware a valid file describes can be built
    assert math.isfinite(scenario.horizon_s) and scenario.horizon_s > 0
    return scenario


@FAST
@given(documents(numbers | junk))
def test_a_hostile_hardware_file_is_a_scenario_or_one_line_per_problem(tmp_path_factory, doc):
    outcome = _outcome(_write(tmp_path_factory.mktemp("s"), doc))
    event(type(outcome).__name__)


def runnable_documents() -> st.SearchStrategy:
    """Files that mostly parse, so that the runs happen: valid hardware, plausible values,
    hostile ones where a finite value still makes sense (a bias of 1e308 parses and diverges)."""
    hardware = st.sampled_from(
        [
            {},
            {"actuators": {"forces": "thrusters", "torque": "thrusters"}},
            {"actuators": {"forces": "thrusters", "torque": "wheel"}},
            {"actuators": {"forces": "motors", "torque": "wheel"}},
        ]
    )
    big = st.sampled_from([1e300, 1e308, 1e-320, 1e-300])
    sensor = _maybe({"white_std": plausible | big, "bias": plausible | big, "quantum": st.sampled_from([1e-5]) | big})
    sensors = st.fixed_dictionaries({}, optional={"noise_scale": plausible | big, "bus_pos": sensor})
    simulation = _maybe(
        {
            "seed": st.integers(0, 2**63 - 1) | hostile_numbers,
            "computation_delay_s": st.sampled_from([0.0, 0.002]) | big,
        }
    )
    return st.tuples(hardware, sensors, simulation).map(
        lambda t: {**SMALL, **t[0], **({"sensors": t[1]} if t[1] else {}), **({"simulation": t[2]} if t[2] else {})}
    )


@RUNS
@given(runnable_documents())
def test_running_a_hostile_hardware_file_keeps_the_cli_contract(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("r")
    path = _write(tmp, doc)
    out = tmp / "out"
    out.mkdir()
    code, _ = main(["run", str(path), "--json", str(out / "s.json")], outputs=out)
    event(f"exit {code}")


def compare_documents() -> st.SearchStrategy:
    controller = st.fixed_dictionaries(
        {"type": st.sampled_from(["force_wbc", "rigid_pd", "pid_wbc", "lqr_oracle", "nope"])},
        optional={"natural_frequency_rad_s": numbers, "damping_ratio": numbers, "omega_rad_s": numbers},
    )
    robustness = st.fixed_dictionaries(
        {},
        optional={
            "runs": numbers,
            "seed": numbers,
            "parameters": st.dictionaries(
                st.sampled_from(["spacecraft.bus.mass_kg", "spacecraft.appendages.left.kx_n_per_m", "nope"]),
                st.fixed_dictionaries(
                    {"distribution": st.sampled_from(["uniform", "normal", "x"])}, optional={"relative": numbers}
                ),
                max_size=2,
            ),
        },
    )
    return st.fixed_dictionaries(
        {
            "title": st.just("hostile"),
            "base": st.sampled_from([str(SCENARIOS / "fig09_xy_translation.toml"), "missing.toml", ""]),
        },
        optional={
            "horizon_s": numbers,
            "bound_from": st.sampled_from(["a", "force_wbc"]),
            "controllers": st.dictionaries(st.sampled_from(["a", "b", "force_wbc"]), controller, max_size=3),
            "robustness": robustness,
        },
    )


@FAST
@given(compare_documents())
def test_a_hostile_compare_file_is_a_comparison_or_one_line_per_problem(tmp_path_factory, doc):
    tmp = tmp_path_factory.mktemp("c")
    path = tmp / "compare.toml"
    path.write_text(to_toml(doc), encoding="utf-8")
    try:
        load_compare(path)
        event("valid")
    except ScenarioError as err:
        lines = str(err).splitlines()
        assert lines and all(line.strip() for line in lines)
        code, errors = main(["compare", str(path)])  # the CLI refuses it before running anything
        assert code == 2 and errors == [f"error: {line}" for line in lines]
