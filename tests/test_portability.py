"""The regression guard holds on another floating-point path, and still catches a real change.

The baseline (``tests/data/scenario_baseline.json``) was recorded on one CPU; OpenBLAS picks
its kernel per CPU (DYNAMIC_ARCH) and numpy its SIMD paths per CPU, so another machine rounds
the controllers' and the designs' arithmetic differently. Here the same scenarios are run
again in a subprocess on the oldest x86-64 path there is — OpenBLAS's Prescott kernel (SSE
only, which every x86-64 runs) with numpy's AVX2 paths switched off — and must agree with the
baseline to ``baseline.differences``' tolerances: one of each kind and controller family, the
BLAS-heaviest design (the LQR oracle's Riccati solve), a six-DOF loop with undamped marginal
modes (the issue-23 failure) and the on/off thrusters whose limit cycle round-off picks.

The guard's own tests then show it is not a blanket: a change of 1e-6 of any metric above
round-off fails it, and so do a growth rate moved by twice its stated error, a lost mode, a
changed verdict or count; round-off in the quantities that are noise (stated errors, the
visibility of unseen modes, the order of modes the analysis cannot tell apart at the
least-damped list's cut, a mode at the marginal boundary) does not.
"""

from __future__ import annotations

import copy
import json
import os
import platform
import subprocess
import sys

import pytest
from baseline import ROOT, TRAJ_REL, differences, floor_of, load

BASELINE = load()
# A scenario per kind and controller family, the BLAS-heaviest design, on/off thrusters, and a
# six-DOF loop with undamped marginal modes (the one issue 23 saw move on an AMD EPYC).
PORTABILITY = (
    "fig01_ideal_actuator",
    "fig03_pid_retuned_m0_2",
    "fig05_force_wbc_k0_100",
    "fig09_lqr_oracle",
    "fig09_thrusters",
    "fig11_reaction_wheel",
    "fig09_realistic_sensors",
    "slew_3axis_3d",
)
OTHER_PATH = {"OPENBLAS_CORETYPE": "Prescott", "NPY_DISABLE_CPU_FEATURES": "X86_V3", "MUJOCO_GL": "disable"}

_RECORD = """
import ctypes, glob, json, os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "tests"))
import numpy
from baseline import record
from wbc_mujoco.analysis.stability import analyse
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.sim.run import run_scenario
from conftest import fastest_engine
from wbc_mujoco.sinks.summary import summarize
lib = glob.glob(os.path.join(os.path.dirname(numpy.__file__), os.pardir, "numpy.libs", "libscipy_openblas*.so"))
core = None
if lib:
    get = getattr(ctypes.CDLL(lib[0]), "scipy_openblas_get_corename64_", None)
    if get is not None:
        get.restype = ctypes.c_char_p
        core = get().decode()
out = {"core": core, "records": {}}
for path in sys.argv[2:]:
    scenario = load_scenario(path)
    traj = run_scenario(scenario, allow_divergence=True, engine=fastest_engine())  # as test_scenarios flies it
    out["records"][scenario.id] = record(summarize(scenario, traj, analyse(scenario), 0.0))
print(json.dumps(out))
"""


def _paths(ids: tuple[str, ...]) -> list[str]:
    from wbc_mujoco.config.scenario import load_scenario, scenario_files

    found = {load_scenario(p).id: str(p) for p in scenario_files(ROOT / "scenarios")}
    return [found[i] for i in ids]


@pytest.mark.slow
@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="Prescott is an x86-64 OpenBLAS kernel")
def test_the_guard_passes_on_the_oldest_x86_64_floating_point_path() -> None:
    env = {**os.environ, **OTHER_PATH}
    done = subprocess.run(
        [sys.executable, "-c", _RECORD, str(ROOT), *_paths(PORTABILITY)],
        capture_output=True,
        text=True,
        env=env,
        timeout=1500,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    out = json.loads(done.stdout.splitlines()[-1])
    if out["core"] is not None:  # the subprocess really ran the other kernel (Prescott is reported as Katmai)
        assert out["core"].lower() in ("katmai", "prescott"), out["core"]
    moved = {sid: differences(BASELINE[sid], rec) for sid, rec in out["records"].items()}
    moved = {sid: lines for sid, lines in moved.items() if lines}
    assert not moved, "\n".join(f"{sid}: " + "; ".join(lines[:6]) for sid, lines in moved.items())


def _leaves(tree: object, path: tuple = ()) -> list[tuple]:
    if isinstance(tree, dict):
        return [leaf for k, v in tree.items() for leaf in _leaves(v, (*path, k))]
    if isinstance(tree, (int, float)) and not isinstance(tree, bool):
        return [(path, tree)]
    return []


def _set(tree: dict, path: tuple, value: object) -> None:
    for k in path[:-1]:
        tree = tree[k]
    tree[path[-1]] = value


def test_the_guard_catches_a_change_of_one_part_in_a_million_of_any_metric() -> None:
    """Every metric of every smooth scenario whose 1e-6 is above round-off (its unit's floor)."""
    assert TRAJ_REL < 1e-6
    checked = 0
    for sid, entry in BASELINE.items():
        if entry["metrics"] is None or "spread" in entry:
            continue
        for path, value in _leaves(entry["metrics"]):
            if 1e-6 * abs(value) <= 2 * floor_of(path[-1]) + 1e-12:
                continue
            moved = copy.deepcopy(entry)
            _set(moved["metrics"], path, value * (1 + 1e-6))
            moved.pop("spread", None)
            assert differences(entry, moved), (sid, path, value)
            checked += 1
    assert checked > 300  # most of the baseline's metrics


def _mode_entry() -> tuple[str, dict]:
    """A stable scenario whose least-damped mode is well resolved (growth rate >> its error)."""
    for sid, entry in BASELINE.items():
        stab = entry["stability"]
        if stab and stab["least_damped"] and stab["verdict"] == "stable":
            first = stab["least_damped"][0]
            if abs(first["growth_rate_per_s"]) > 100 * first["growth_rate_error_per_s"] > 0:
                return sid, entry
    raise AssertionError("no stable scenario with a resolved mode in the baseline")


def test_the_guard_catches_a_growth_rate_moved_by_twice_its_stated_error() -> None:
    sid, entry = _mode_entry()
    moved = copy.deepcopy(entry)
    mode = moved["stability"]["least_damped"][0]
    mode["growth_rate_per_s"] += 2 * mode["growth_rate_error_per_s"]
    assert differences(entry, moved), sid
    inside = copy.deepcopy(entry)
    inside["stability"]["least_damped"][0]["growth_rate_per_s"] += 0.5 * mode["growth_rate_error_per_s"]
    assert not differences(entry, inside), sid


def test_the_guard_catches_a_frequency_a_verdict_and_a_count() -> None:
    sid, entry = _mode_entry()

    def frequency(e: dict) -> None:
        mode = e["stability"]["least_damped"][0]
        mode["frequency_hz"] = mode["frequency_hz"] * 1.01 + 0.01

    def verdict(e: dict) -> None:
        e["verdict"] = e["stability"]["verdict"] = "marginal"

    def states(e: dict) -> None:
        e["stability"]["n_states"] += 1

    def invariants(e: dict) -> None:
        e["stability"]["invariants_removed"] += 1

    for change in (frequency, verdict, states, invariants):
        moved = copy.deepcopy(entry)
        change(moved)
        assert differences(entry, moved), (sid, change.__name__)


def _marginal_entry() -> tuple[str, dict]:
    for sid, entry in BASELINE.items():
        stab = entry["stability"]
        if stab and len(stab.get("marginal", [])) >= 2:
            return sid, entry
    raise AssertionError("no scenario with marginal modes in the baseline")


def test_round_off_in_the_noise_quantities_does_not_fail_the_guard() -> None:
    sid, entry = _marginal_entry()
    moved = copy.deepcopy(entry)
    stab = moved["stability"]
    stab["growth_rate_error_per_s"] *= 1.5  # a stated error is FD round-off itself
    for mode in stab["least_damped"] + stab["marginal"]:
        mode["growth_rate_error_per_s"] *= 1.5
        if mode.get("bus_visibility", 1.0) < 1e-7:  # round-off by the verdict's definition
            mode["bus_visibility"] *= 3
    assert not differences(entry, moved), differences(entry, moved)


def test_a_clearly_marginal_mode_may_not_be_lost_but_one_at_the_boundary_may() -> None:
    cases = [
        (sid, i)
        for sid, entry in BASELINE.items()
        for i, m in enumerate((entry["stability"] or {}).get("marginal", []))
        if abs(m["growth_rate_per_s"]) <= 0.5 * m["growth_rate_error_per_s"]
    ]
    assert cases, "no clearly marginal mode in the baseline"
    for sid, i in cases[:5]:
        entry = BASELINE[sid]
        lost = copy.deepcopy(entry)
        del lost["stability"]["marginal"][i]
        assert differences(entry, lost), (sid, i)
        at_boundary = copy.deepcopy(entry)
        mode = at_boundary["stability"]["marginal"][i]
        mode["growth_rate_per_s"] = -0.9 * mode["growth_rate_error_per_s"]  # |sigma| near its error
        gone = copy.deepcopy(at_boundary)
        del gone["stability"]["marginal"][i]
        assert not differences(at_boundary, gone), (sid, i, differences(at_boundary, gone))


def test_a_run_sensitive_to_round_off_is_compared_within_its_measured_spread() -> None:
    sensitive = {sid: e for sid, e in BASELINE.items() if "spread" in e}
    assert "fig09_thrusters" in sensitive  # the on/off jets pick their limit cycle by round-off
    for sid, entry in sensitive.items():
        for key, width in entry["spread"].items():
            path = tuple(key.strip("/").split("/"))
            value = dict(_leaves(entry["metrics"]))[path]
            inside = copy.deepcopy(entry)
            _set(inside["metrics"], path, value + 0.9 * width)
            inside.pop("spread")
            assert not differences(entry, inside), (sid, key)
            outside = copy.deepcopy(entry)
            _set(outside["metrics"], path, value + 1.5 * width + 1e-6 * abs(value) + 1e-6)
            outside.pop("spread")
            assert differences(entry, outside), (sid, key)
