"""The contest of a compare file (``[contest]``, ``studies/contest.py``): each chosen design
keeps a gain margin of 2 on every loop by an analysis made afresh, every run stays within
the common limit, the search never ends slower than the file's own design where that one
is feasible, and the JSON has the documented fields.

The plant is Fig. 9's with the moves a tenth (x 0.06 m, y 0.1 m) at a 2 ms step and a
4 N limit: the closed loop is linear but for the limit, so this is Fig. 9 at 40 N scaled
down (the limit binds: the untuned WBC asks for 6.6 N), in a 6 s horizon.
"""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from conftest import FIG09, SCENARIOS

from wbc_mujoco.analysis import tune as tn
from wbc_mujoco.analysis.margins import scenario_margins
from wbc_mujoco.cli import EXIT_OK, main
from wbc_mujoco.config.compare import Compare, load_compare
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.sim.run import simulate
from wbc_mujoco.studies.contest import STEPS, ContestOutcome, contest_json, design_controller, limited, run_contest

LIMIT_N = 4.0
SMALL = {
    "amplitude = 0.6": "amplitude = 0.06",
    "amplitude = 1.0": "amplitude = 0.1",
    "timestep_s = 0.001": "timestep_s = 0.002",
}
CONTEST = f"""base = "small.toml"
horizon_s = 6.0
[controllers.rigid_pd]
type = "rigid_pd"
[contest]
max_force_n = {LIMIT_N}
[robustness]
runs = 2
seed = 3
[robustness.parameters]
"spacecraft.appendages.left.kx_n_per_m" = {{ distribution = "uniform", relative = 0.3 }}
"""


def _files(directory: Path) -> Path:
    text = FIG09.read_text()
    for old, new in SMALL.items():
        assert text.count(old) == 1
        text = text.replace(old, new)
    (directory / "small.toml").write_text(text, encoding="utf-8")
    (directory / "contest.toml").write_text(CONTEST, encoding="utf-8")
    return directory / "contest.toml"


# the module fixture flies the contest once: its tests on one xdist worker
pytestmark = pytest.mark.xdist_group("contest")


@pytest.fixture(scope="module")
def compare(tmp_path_factory: pytest.TempPathFactory) -> Compare:
    return load_compare(_files(tmp_path_factory.mktemp("contest")))


@pytest.fixture(scope="module")
def outcome(compare: Compare) -> ContestOutcome:
    with ThreadPoolExecutor(max_workers=1) as pool:
        return run_contest(compare, executor=pool)


def _fly(scenario: Scenario):  # type: ignore[no-untyped-def]
    return simulate(
        scenario.plant_kind,
        scenario.plant,
        scenario.make_controller(),
        scenario.reference,
        scenario.horizon_s,
        scenario.simulation,
    )


def _keeps_margin_2(scenario: Scenario) -> bool:
    """Every loop 2x from instability both ways, by both measures, found afresh here."""
    gains = tn.loop_gains(scenario)
    assert gains
    loops = [tn.margin(scenario, gains, g, full=False) for g in gains]
    factor = all(m.stable_at_one for m in loops) and all(
        (m.upper is None or m.upper[0] >= 2.0) and (m.lower is None or m.lower[1] <= 0.5) for m in loops
    )
    frequency = scenario_margins(scenario, modes=False)
    assert frequency
    gain = all(
        m.stable
        and (m.gain_db is None or m.gain_db >= 20 * math.log10(2.0))
        and (m.lower_gain_db is None or m.lower_gain_db <= -20 * math.log10(2.0))
        for m in frequency.values()
    )
    return factor and gain


@pytest.mark.slow  # the module's contest: 8 s once
def test_every_chosen_design_keeps_a_gain_margin_of_2_on_every_loop(outcome: ContestOutcome) -> None:
    for name in outcome.compare.names:
        assert outcome.designs[name]["feasible"]
        assert _keeps_margin_2(outcome.tuned.compare.scenario(name))  # the design flown, analysed again


@pytest.mark.slow  # the module's contest: 8 s once
def test_every_run_stays_within_the_common_limit(outcome: ContestOutcome) -> None:
    """The delivered force of the chosen and the untuned design at the limits never exceeds
    4 N on either axis, though both ask for more (the limit binds). The clip is exact and
    the load cell reads the clipped ctrl: 1e-12 relative is float round-off only."""
    for name in outcome.compare.names:
        for scenario in (outcome.tuned.compare.scenario(name), limited(outcome.compare).scenario(name)):
            traj = _fly(scenario)
            assert np.abs(traj.applied[:, :2]).max() <= LIMIT_N * (1 + 1e-12)
            assert np.abs(traj.command[:, :2]).max() > LIMIT_N


@pytest.mark.slow  # the module's contest: 8 s once
def test_the_search_is_no_slower_than_the_files_design(outcome: ContestOutcome) -> None:
    """Where the file's own design is feasible (margin 2, checked here), the chosen one
    settles no later at the same limits (each flown here, settling by the one definition)."""
    for name in outcome.compare.names:
        untuned = limited(outcome.compare).scenario(name)
        tuned = outcome.tuned.compare.scenario(name)
        assert tuned.controller != untuned.controller  # this plant's search moves the PD's gains
        if not _keeps_margin_2(untuned):
            continue
        before = untuned.plant_kind.metrics(_fly(untuned)).settling_time_s
        after = tuned.plant_kind.metrics(_fly(tuned)).settling_time_s
        assert after is not None
        assert before is None or after <= before


@pytest.mark.slow  # the module's contest: 8 s once
def test_the_json_has_the_documented_fields(outcome: ContestOutcome) -> None:
    report = contest_json(outcome)
    assert report["robustness"] == {}  # the untuned table is nominal only: the Monte Carlo flies the contest's
    c = report["contest"]
    assert set(c) == {
        "limits",
        "margin",
        "objective",
        "steps",
        "controllers",
        "designs",
        "margins",
        "time_optimal_s",
        "bound_s",
        "robustness",
    }
    assert c["limits"] == {
        "source": "contest",
        "max_force_n": LIMIT_N,
        "max_torque_nm": None,
        "force_mode": "axis",
        "thrusters_max_thrust_n": None,
    }
    assert c["margin"] == 2.0 and c["steps"] == STEPS
    names = outcome.compare.names
    assert list(c["controllers"]) == list(c["designs"]) == list(c["robustness"]) == names
    for name in names:
        d = c["designs"][name]
        assert set(d) == {
            "feasible",
            "chosen",
            "gains",
            "untuned_gains",
            "factors",
            "suggestion_reached",
            "candidates",
        }
        assert d["chosen"] in STEPS and set(d["gains"]) == set(d["untuned_gains"])
        for g, value in d["gains"].items():
            assert value == pytest.approx(d["untuned_gains"][g] * d["factors"][g], rel=1e-12)  # round-off
        assert outcome.tuned.compare.scenario(name).controller.natural_frequency_rad_s == pytest.approx(
            d["gains"]["natural_frequency_rad_s"], rel=0
        )
        assert c["robustness"][name]["runs"] == 2


@pytest.mark.slow  # the module's contest: 8 s once
def test_the_monte_carlo_flies_the_chosen_designs_at_the_limits(outcome: ContestOutcome) -> None:
    tuned = outcome.tuned.compare
    for name in tuned.names:
        run = tuned.variant(name, 1)
        assert run.controller == outcome.designs[name]["spec"]
        sat = run.plant.actuators.saturation
        assert sat is not None and sat.max_force_n == LIMIT_N
        assert run.plant.appendage("left").kx_n_per_m != 7000.0  # a dispersed plant
    assert len(outcome.tuned.robustness["rigid_pd"]) == 2


def test_without_a_contest_the_file_flies_as_before(compare: Compare) -> None:
    """No [contest]: no limits on the base, the file's own spec (the untuned table's)."""
    from dataclasses import replace

    plain = replace(compare, contest=None)
    assert plain.scenario("rigid_pd").plant.actuators.saturation is None
    assert plain.scenario("rigid_pd").controller == dict(compare.controllers)["rigid_pd"]


@pytest.mark.slow  # the contest again, through the command: 8 s
def test_the_command_writes_the_contest_beside_the_untuned_table(
    outcome: ContestOutcome, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``compare FILE --json`` with a [contest]: exit 0, and the JSON's contest is the
    study's (the same deterministic runs) with the untuned table beside it."""
    import wbc_mujoco.studies.contest as contest_module

    monkeypatch.setattr(contest_module, "default_executor", lambda n, workers=None: ThreadPoolExecutor(1))
    out = tmp_path / "contest.json"
    assert main(["compare", str(_files(tmp_path)), "--json", str(out), "--no-progress"]) == EXIT_OK
    report = json.loads(out.read_text())
    study = contest_json(outcome)
    assert set(report) == set(study) and set(report["contest"]) == set(study["contest"])
    for name in outcome.compare.names:
        assert report["controllers"][name]["settling_time_s"] == study["controllers"][name]["settling_time_s"]
        got, want = report["contest"]["designs"][name], study["contest"]["designs"][name]
        assert got["gains"] == want["gains"] and got["chosen"] == want["chosen"]
        assert report["contest"]["controllers"][name] == study["contest"]["controllers"][name]


@pytest.mark.slow  # the margins of one design on thrusters, no flight: 3 s
def test_a_design_short_of_margin_2_is_flown_as_given_and_marked_infeasible(tmp_path: Path) -> None:
    """On the base's own thrusters (a contest of no limits of its own), where the force WBC's
    loops short of a gain margin of 2 by the frequency-domain analysis made here, no
    candidate is feasible, none is flown, and the file's design is kept, marked so."""
    path = tmp_path / "thrusters.toml"
    base = SCENARIOS / "fig09_thrusters.toml"
    path.write_text(f'base = "{base}"\nhorizon_s = 8.0\n[controllers.wbc]\ntype = "force_wbc"\n[contest]\n')
    spec = load_compare(path)
    at = limited(spec)
    assert at.base == spec.base and at.base.plant.actuators.uses_thrusters
    frequency = scenario_margins(at.scenario("wbc"), modes=False)
    assert frequency
    short = [n for n, m in frequency.items() if m.gain_factor is not None and m.gain_factor < 2.0]
    assert short, "this test needs a design short of margin 2; this plant's is no longer"
    design = design_controller(at, "wbc")
    assert not design["feasible"] and design["chosen"] == "untuned"
    assert design["gains"] == design["untuned_gains"]
    assert design["candidates"][0]["feasible"] is False
    assert not any(c["flown"] for c in design["candidates"])
