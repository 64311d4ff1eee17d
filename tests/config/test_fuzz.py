"""Property-based fuzzing of the scenario loader: the only outcomes are a valid Scenario or
a ScenarioError (one line per problem), whatever the document holds; nothing hangs.

Three generators: whole random documents over the schema's own names (and a few that are
not), valid files with one field replaced by a random value, and random text.
"""

from __future__ import annotations

import math
import tomllib
from datetime import timedelta

import pytest
from conftest import FIG09, ROOT
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wbc_mujoco.config.scenario import Scenario, load_scenario, parse_scenario
from wbc_mujoco.errors import ParameterError, ScenarioError

BASES = [tomllib.loads(p.read_text()) for p in (FIG09, ROOT / "scenarios" / "fig05_force_wbc_k0_50.toml")]
NAMES = sorted(
    {
        "id", "title", "kind", "horizon_s", "simulation", "spacecraft", "chain", "controller", "reference",
        "expect", "paper", "bus", "appendages", "side", "segments", "mass_kg", "gap_m", "kx_n_per_m",
        "timestep_s", "integrator", "control_period_s", "control_period_steps", "type", "amplitude",
        "duration_s", "start_s", "x", "y", "theta", "path", "waypoints", "leg_duration_s", "masses_kg",
        "stiffnesses_n_per_m", "actuator", "k0_n_per_m", "outcome", "times_s", "values", "stable",
        "spacecraft ", "", "horizon",
    }
)  # fmt: skip
SETTINGS = settings(
    max_examples=150,
    deadline=timedelta(seconds=2),  # parsing is pure Python on small documents: a hang fails fast
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,  # the same examples every run: CI is reproducible
)

scalars = (
    st.booleans()
    | st.integers()
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(["left", "right", "chain", "spacecraft", "ramp", "piecewise_linear", "RK4", "ideal"])
)
values = st.recursive(
    scalars,
    lambda children: st.lists(children, max_size=5) | st.dictionaries(st.sampled_from(NAMES), children, max_size=5),
    max_leaves=30,
)
random_documents = st.dictionaries(st.sampled_from(NAMES), values, max_size=8)
# a valid file's tables with random ones laid over them, so the parse goes deep
documents = random_documents | st.builds(
    lambda base, extra: {**base, **extra}, st.sampled_from(BASES), random_documents
)


def _outcome(doc: dict) -> Scenario | ScenarioError:
    try:
        scenario = parse_scenario(doc, "fuzz")
    except ScenarioError as err:
        assert str(err) and all(line.strip() for line in str(err).splitlines())
        if isinstance(err, ParameterError):
            assert len(err.problems) == len(str(err).splitlines())  # one line per problem
        return err
    assert isinstance(scenario, Scenario)
    assert math.isfinite(scenario.horizon_s) and scenario.horizon_s > 0
    return scenario


@SETTINGS
@given(documents)
@pytest.mark.slow
def test_random_documents_give_a_scenario_or_a_scenario_error(doc: dict) -> None:
    _outcome(doc)


def _replace(doc: dict, path: list[int], value: object) -> dict:
    """A deep copy of doc with the field picked by path (indices into sorted keys) replaced."""
    if not isinstance(doc, dict) or not doc or not path:
        return value  # type: ignore[return-value]
    key = sorted(doc)[path[0] % len(doc)]
    return {**doc, key: _replace(doc[key], path[1:], value)}


@SETTINGS
@given(st.sampled_from(BASES), st.lists(st.integers(min_value=0, max_value=50), min_size=1, max_size=4), values)
def test_valid_files_with_one_field_changed(base: dict, path: list[int], value: object) -> None:
    _outcome(_replace(base, path, value))


@SETTINGS
@given(st.text(max_size=200) | st.sampled_from(["horizon_s = 1e400\n", "[a]\nb = [\n", "horizon_s = 10\n[[x]]\n"]))
def test_random_text_gives_a_scenario_or_a_scenario_error(tmp_path_factory, text: str) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "case.toml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_scenario(path)
    except ScenarioError as err:
        assert str(err).startswith(str(path))
