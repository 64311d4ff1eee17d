"""Shared fixtures. Long physics runs are made once per session and shared."""

from __future__ import annotations

import dataclasses
import os
import struct
from functools import cache
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

import pytest  # noqa: E402

from wbc_mujoco.analysis.stability import StabilityResult, analyse  # noqa: E402
from wbc_mujoco.config.scenario import Scenario, load_scenario  # noqa: E402
from wbc_mujoco.plants import plant_kind  # noqa: E402
from wbc_mujoco.sim.run import run_scenario, simulate  # noqa: E402
from wbc_mujoco.sim.trajectory import Trajectory  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
MODELS = ROOT / "models"
FIG09 = SCENARIOS / "fig09_xy_translation.toml"


QUICK_RAMPS = {"duration_s = 1.0": "duration_s = 0.05", "duration_s = 2.0": "duration_s = 0.1"}


def quick_fig09(directory: Path) -> Path:
    """Fig. 9 with its ramps 20x faster (the reference ends at 0.1 s), so that a scenario
    may stop after a fraction of a second and still outlast its reference, as it must."""
    text = FIG09.read_text()
    for old, new in QUICK_RAMPS.items():
        assert text.count(old) == 1
        text = text.replace(old, new)
    path = directory / "fig09_quick.toml"
    path.write_text(text, encoding="utf-8")
    return path


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_size(path: Path) -> tuple[int, int]:  # shared by the figure and CLI tests
    """(width, height) from the IHDR chunk, after checking the signature and chunk type."""
    head = path.read_bytes()[:24]
    assert head[:8] == PNG_SIGNATURE and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def default_sigint() -> None:
    """Popen preexec_fn: the child gets Ctrl-C's default action even when this test process
    was started in the background of a non-interactive shell, where SIGINT is inherited as
    ignored (and Python then installs no KeyboardInterrupt handler)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


SPACECRAFT = plant_kind("spacecraft")


def simulate_spacecraft(params, controller, reference, horizon_s, sim=None, progress=None, meta=None) -> Trajectory:  # type: ignore[no-untyped-def]
    """A planar spacecraft run of these parameters (sim.run.simulate for that kind)."""
    return simulate(SPACECRAFT, params, controller, reference, horizon_s, sim, progress=progress, meta=meta)


def run_metrics(traj: Trajectory) -> dict:
    """The JSON metrics of a run, by its kind."""
    return plant_kind(traj.meta["kind"]).metrics(traj).as_dict()


def spacecraft_truth(model, plant, masses):  # type: ignore[no-untyped-def]
    """The planar kind's ground-truth channels, recording these masses."""
    return SPACECRAFT.truth(model, plant, None, masses)


def loop(plant, read, controller, n_periods, period_steps, period_s, **session):  # type: ignore[no-untyped-def]
    """run_loop on a session of this plant with ideal motors (tests of the loop itself)."""
    from wbc_mujoco.actuators.motors import IdealMotors
    from wbc_mujoco.sim.loop import run_loop
    from wbc_mujoco.sim.session import Session

    actuator = session.pop("actuator", None) or IdealMotors()
    s = Session(plant, read, actuator, n_periods=n_periods, period_steps=period_steps, period_s=period_s, **session)
    return run_loop(s, controller)


def run(scenario: Scenario) -> Trajectory:
    """A planar spacecraft scenario's run, on the fastest engine (``fastest_engine``)."""
    return simulate(
        SPACECRAFT,
        scenario.plant,
        scenario.make_controller(),
        scenario.reference,
        scenario.horizon_s,
        scenario.simulation,
        engine=fastest_engine(),
    )


@pytest.fixture(scope="session")
def fig09() -> Scenario:
    return load_scenario(FIG09)


@pytest.fixture(scope="session")
def fig09_run(fig09: Scenario) -> Trajectory:
    """The full 40 s Fig. 9 manoeuvre (about 6 s of wall time on 2 cores)."""
    return run(fig09)


# The six-DOF runs are long (40 s of a 126-dof model, ~20-40 s of wall time each) and several
# tests look at the same scenario files (their [expect] outcome, the planar equivalence, the
# baseline, the step halving): those runs, and the planar ones they are compared with, are
# made once per session and kept (without the per-node channels: tens of MB each); the
# others are run afresh each time, so that the session does not hold every run at once.
HEAVY_CHANNELS = ("node_xyz", "node_axis")
SHARED_PLANAR = ("fig09_xy_translation", "fig11_translate_and_slew", "fig14_asymmetric_1")


@cache
def _shared_run(path: Path) -> Trajectory:
    traj = run_scenario(load_scenario(path), allow_divergence=True, engine=fastest_engine())
    return dataclasses.replace(traj, truth={k: v for k, v in traj.truth.items() if k not in HEAVY_CHANNELS})


def fastest_engine() -> str:
    """The compiled loop where numba is installed (the [compiled] extra), else Python. The
    compiled loop runs what it has a form of and equals the Python loop there (to 1e-9 of
    each array's range; bitwise on the machines we ran: test_scenarios' equality test); a
    scenario with a piece it has none of runs in Python, as ``run_scenario`` falls back."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return "python"
    return "compiled"


def scenario_run(path: Path) -> Trajectory:
    """The run of a scenario file from rest (divergence allowed), on the fastest engine;
    the shared ones once per session."""
    if path.stem in SHARED_PLANAR or load_scenario(path).kind == "spacecraft6":
        return _shared_run(path)
    return run_scenario(load_scenario(path), allow_divergence=True, engine=fastest_engine())


@cache
def scenario_analysis(path: Path) -> StabilityResult | None:
    """The closed-loop eigen-analysis of a scenario file, once per session."""
    return analyse(load_scenario(path))
