"""The command line as a user meets it: exit codes, one-line errors, JSON layout."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import FIG09, ROOT

ENV = {**os.environ, "MUJOCO_GL": "disable"}


def cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wbc_mujoco.cli", *args], capture_output=True, text=True, cwd=cwd, env=ENV, timeout=300
    )


def _scenario(tmp_path: Path, **replace: str) -> Path:
    text = FIG09.read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


@pytest.mark.slow
def test_run_writes_the_documented_json(tmp_path: Path) -> None:
    out = tmp_path / "deep" / "summary.json"
    result = cli("run", str(FIG09), "--horizon", "3", "--json", str(out))
    assert result.returncode == 0, result.stderr
    assert "tip_left" in result.stdout and "settling" in result.stdout
    summary = json.loads(out.read_text())
    assert summary["scenario"] == "fig09_xy_translation" and summary["stable"] is True
    assert summary["max_growth_rate_per_s"] < 0 and summary["stability"]["invariants_removed"] >= 1
    assert summary["run"]["diverged"] is False
    m = summary["metrics"]
    for point in ("bus", "tip_left", "tip_right"):
        assert set(m[point]) == {"final_error_m", "settling_time_s", "overshoot_pct", "residual_m"}
    assert set(m["attitude"]) == {
        "final_error_rad",
        "peak_deviation_rad",
        "residual_rad",
        "settling_time_s",
        "overshoot_pct",
    }
    for key in ("force_peak_n", "force_impulse_ns", "torque_peak_nm", "torque_impulse_nms", "energy_final_j"):
        assert isinstance(m[key], float)
    # the settling against the manoeuvre's band (docs/settling_and_verdicts.md): a pure translation
    # has no attitude band; 3 s is too short to show the 3.2 s settling held for 1 s
    assert m["settled"] is False and m["settling_time_s"] is None and m["settling_band_rad"] is None
    assert m["settling_band_m"] == pytest.approx(0.02 * math.hypot(0.6, 1.0), rel=1e-9)  # 2 % of the (0.6, 1) m move
    assert m["settling_dwell_s"] == 1.0 and m["settling_horizon_s"] == 3.0
    assert summary["settled"] is False and summary["verdict"] == "marginal"
    assert summary["verdict_line"].startswith("marginal, not settled within 3 s")
    assert result.stdout.strip().splitlines()[-1] == "verdict: " + summary["verdict_line"]
    assert summary["run"]["simulated_s"] == 3.0
    assert [p.name for p in out.parent.iterdir()] == ["summary.json"]  # no temporary files left


@pytest.mark.slow
def test_the_json_metrics_are_the_librarys_numbers(tmp_path: Path) -> None:
    """Not only the keys: every metric the CLI writes is the library's value for the same run
    (the run is bitwise deterministic across processes, and JSON floats round-trip exactly),
    so a swapped tip, a wrong unit or a stale field fails here. The analysis' growth rates
    are compared to 1e-9 (LAPACK may order its work differently in another process)."""
    import dataclasses

    from baseline import differences

    from wbc_mujoco.analysis.stability import analyse
    from wbc_mujoco.config.scenario import load_scenario
    from wbc_mujoco.sim.run import run_scenario
    from wbc_mujoco.sinks.summary import summarize

    for path, horizon in ((FIG09, "3"), (ROOT / "scenarios" / "fig01_ideal_actuator.toml", "6")):
        out = tmp_path / f"{path.stem}.json"
        result = cli("run", str(path), "--horizon", horizon, "--json", str(out))
        assert result.returncode == 0, result.stderr
        written = json.loads(out.read_text())
        scenario = dataclasses.replace(load_scenario(path), horizon_s=float(horizon))
        library = json.loads(json.dumps(summarize(scenario, run_scenario(scenario), analyse(scenario), 0.0)))
        assert written["metrics"] == library["metrics"]
        assert written["run"]["trajectory_sha256"] == library["run"]["trajectory_sha256"]
        assert not differences(library["stability"], written["stability"])
        assert written["verdict"] == library["verdict"] and written["stable"] == library["stable"]


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (("run", "missing.toml"), "missing.toml: no such scenario file"),
        (("run", str(FIG09), "--timestep", "-1"), "--timestep = -1.0: must be a finite number from 1e-06 s to 0.1 s"),
        (("run", str(FIG09), "--horizon", "0.0005"), "--horizon = 0.0005: must be a whole number of control periods"),
        (("run", str(FIG09), "--integrator", "leapfrog"), "invalid choice: 'leapfrog'"),
        (("fly",), "invalid choice: 'fly'"),
    ],
)
@pytest.mark.slow
def test_bad_input_exits_2_with_one_line(args: tuple[str, ...], fragment: str) -> None:
    result = cli(*args)
    assert result.returncode == 2
    assert fragment in result.stderr
    assert "Traceback" not in result.stderr and len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (("--plot", "out/x.jpg"), "--plot = 'out/x.jpg': must be a .png file"),
        (("--plot", "/dev/null/x.png"), "--plot = '/dev/null/x.png': cannot be created: /dev/null is not a directory"),
        (("--rrd", "out/x.txt"), "--rrd = 'out/x.txt': must be a .rrd file"),
        (("--json", "."), "--json = '.': is a directory; give a file path"),
        (("--rrd", "out/x.rrd", "--rrd-every", "0"), "--rrd-every = 0: must be an integer from 1 to 1000000000"),
        (("--rrd-every", "5"), "--rrd-every = 5: needs --rrd PATH"),
    ],
)
def test_bad_output_options_exit_2_before_the_run(
    args: tuple[str, ...], fragment: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """In-process (no simulation may start: run_scenario is replaced by a tripwire)."""
    from wbc_mujoco import cli as cli_module

    def tripwire(*_: object, **__: object) -> None:
        raise AssertionError("the run started")

    monkeypatch.setattr(cli_module.commands, "run_scenario", tripwire)
    assert cli_module.main(["run", str(FIG09), *args]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_run_writes_a_recording_and_a_figure(tmp_path: Path) -> None:
    from conftest import png_size

    from wbc_mujoco.sinks.figures import figure_size_px

    rrd, png = tmp_path / "r" / "fig09.rrd", tmp_path / "p" / "fig09.png"
    result = cli("run", str(FIG09), "--horizon", "2.5", "--rrd", str(rrd), "--rrd-every", "10", "--plot", str(png))
    assert result.returncode == 0, result.stderr
    assert png_size(png) == figure_size_px(4)
    import rerun.chunk as rc

    reader = rc.RrdReader(rrd)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    chunks = [c for c in reader.store().stream().to_chunks() if c.entity_path == "/plots/displacement/x/bus"]
    rows = sum(c.num_rows for c in chunks if "sim_time" in c.to_record_batch().schema.names)
    assert rows == 2500 // 10 + 1  # every 10th of 2501 samples, the last included


def test_an_interrupted_run_leaves_no_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Ctrl-C half-way through the simulation: exit 130, nothing at any requested path."""
    from wbc_mujoco import cli as cli_module

    real = cli_module.commands.run_scenario

    def interrupted(scenario, progress=None, **options):  # type: ignore[no-untyped-def]
        def stop(fraction: float) -> None:
            if fraction >= 0.5:
                raise KeyboardInterrupt

        return real(scenario, progress=stop, **options)

    monkeypatch.setattr(cli_module.commands, "run_scenario", interrupted)
    outputs = [tmp_path / "s.json", tmp_path / "r.rrd", tmp_path / "f.png"]
    args = ["run", str(FIG09), "--horizon", "2.2", "--no-progress"]
    code = cli_module.main([*args, "--json", str(outputs[0]), "--rrd", str(outputs[1]), "--plot", str(outputs[2])])
    assert code == 130
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_bad_field_in_a_file_names_file_and_field(tmp_path: Path) -> None:
    path = _scenario(tmp_path, **{"mass_kg = 50.0": "mass_kg = -50.0"})
    result = cli("run", str(path))
    assert result.returncode == 2
    assert result.stderr.strip() == f"error: {path}: spacecraft.bus.mass_kg = -50.0: must be a finite number > 0"


@pytest.mark.slow
def test_divergence_is_reported_with_its_time(tmp_path: Path) -> None:
    """RK4 is unstable for omega dt > 2.83; at dt = 10 ms the 475 rad/s lattice mode blows up."""
    path = _scenario(tmp_path, **{"timestep_s = 0.001": "timestep_s = 0.01"})
    out = tmp_path / "s.json"
    result = cli("run", str(path), "--json", str(out))
    assert result.returncode == 3
    assert "simulation diverged at t = " in result.stderr and "Traceback" not in result.stderr
    summary = json.loads(out.read_text())
    assert summary["stable"] is False and 0 < summary["run"]["diverged_at_s"] < 40.0
    assert summary["metrics"] is None  # numbers from a run cut short would mislead


@pytest.mark.slow
def test_models_check_passes_on_the_committed_files() -> None:
    result = cli("models", "--check")
    assert result.returncode == 0, result.stderr


@pytest.mark.slow
def test_models_check_fails_on_a_stale_file(tmp_path: Path) -> None:
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "models").mkdir()
    (tmp_path / "scenarios" / "a.toml").write_text(FIG09.read_text())
    (tmp_path / "models" / "table1.xml").write_text("<mujoco/>")
    result = cli("models", "--check", cwd=tmp_path)
    assert result.returncode == 1 and "stale: models/table1.xml" in result.stderr
    assert cli("models", cwd=tmp_path).returncode == 0
    assert cli("models", "--check", cwd=tmp_path).returncode == 0


@pytest.mark.slow
def test_chain_run_and_stability_commands(tmp_path: Path) -> None:
    chain = ROOT / "scenarios" / "fig03_pid_subcontroller_m0_50.toml"
    out = tmp_path / "s.json"
    result = cli("run", str(chain), "--json", str(out))
    assert result.returncode == 3  # it diverges, as the analysis says it must
    summary = json.loads(out.read_text())
    assert summary["stable"] is False and summary["max_growth_rate_per_s"] > 0
    assert summary["metrics"] is None and summary["run"]["divergence_quantity"] == "bus x"
    result = cli("stability", str(chain))
    assert result.returncode == 0 and "UNSTABLE" in result.stdout
    result = cli("run", str(chain), "--rrd", str(tmp_path / "x.rrd"))  # a chain records too, diverged or not
    assert result.returncode == 3 and "Traceback" not in result.stderr and (tmp_path / "x.rrd").stat().st_size > 0


@pytest.mark.slow
def test_report_and_models_refuse_an_empty_scenario_directory(tmp_path: Path) -> None:
    for args in (
        ("report", "--scenarios", str(tmp_path / "none"), "--out", str(tmp_path / "r.md")),
        ("models", "--scenarios", str(tmp_path), "--models", str(tmp_path / "m")),
    ):
        result = cli(*args)
        assert result.returncode == 2 and "Traceback" not in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "r.md").exists()


def _broken_recording(*_: object, **__: object) -> None:
    # what rerun-sdk 0.45 did to the 0.43 blueprint
    raise TypeError("TimePanel.__init__() got an unexpected keyword argument 'expanded'")


@pytest.mark.slow
def test_a_failing_recording_spares_the_json_figure_and_table(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """One broken sink: the others are written, one line names the output and the cause, exit 2."""
    from conftest import png_size, quick_fig09

    from wbc_mujoco import cli as cli_module
    from wbc_mujoco.plants.planar import recording as rerun_log  # the planar kind's recorder
    from wbc_mujoco.sinks.figures import figure_size_px

    monkeypatch.setattr(rerun_log, "write_recording", _broken_recording)
    case = quick_fig09(tmp_path)
    out, png, rrd = tmp_path / "s.json", tmp_path / "s.png", tmp_path / "s.rrd"
    args = ["run", str(case), "--horizon", "0.5", "--json", str(out), "--plot", str(png), "--rrd", str(rrd)]
    assert cli_module.main(args) == 2
    captured = capsys.readouterr()
    assert json.loads(out.read_text())["scenario"] == "fig09_quick"
    assert png_size(png) == figure_size_px(4)
    assert not rrd.exists() and list(tmp_path.glob(".s.rrd*")) == []
    assert "tip_left" in captured.out and "settling" in captured.out  # the metrics table
    lines = [line for line in captured.err.strip().splitlines() if not line.startswith("warning:")]
    assert len(lines) == 1 and "Traceback" not in captured.err
    assert lines[0].startswith(f"error: --rrd {rrd}: not written: TypeError") and "'expanded'" in lines[0]
    with pytest.raises(TypeError):  # --debug shows the real failure
        cli_module.main([*args, "--debug"])


def test_an_unsupported_rerun_is_named_with_its_version(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from conftest import quick_fig09

    from wbc_mujoco import cli as cli_module
    from wbc_mujoco import dependencies

    fake = tuple(
        dependencies.Supported(s.name, s.specifier, "0.47.0" if s.name == "rerun-sdk" else s.installed, s.extra)
        for s in dependencies.supported()
    )
    monkeypatch.setattr(dependencies, "supported", lambda: fake)
    out, rrd = tmp_path / "s.json", tmp_path / "s.rrd"
    assert (
        cli_module.main(["run", str(quick_fig09(tmp_path)), "--horizon", "0.5", "--json", str(out), "--rrd", str(rrd)])
        == 2
    )
    err = [line for line in capsys.readouterr().err.strip().splitlines() if not line.startswith("warning:")]
    assert out.exists() and not rrd.exists()
    assert len(err) == 1 and "rerun-sdk 0.47.0 is installed" in err[0] and "rerun-sdk<0.47" in err[0]


@pytest.mark.slow
def test_the_summary_shows_the_gains_used_and_the_warnings(tmp_path: Path) -> None:
    """A spacecraft with no [controller]: the JSON and the table give the k0, Zc and Z0 it got
    from the plant and say which were derived; the warnings go to stderr and to the JSON."""
    text = 'horizon_s = 3.0\n[spacecraft]\nname = "sat120"\n[spacecraft.bus]\nmass_kg = 120.0\n'
    text += '[[spacecraft.appendages]]\nside = "left"\nmass_kg = 0.5\n'
    text += "[reference.x]\namplitude = 0.6\nduration_s = 1.0\n"
    case = tmp_path / "sat120.toml"
    case.write_text(text)
    out = tmp_path / "s.json"
    result = cli("run", str(case), "--json", str(out))
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    controller = summary["controller"]
    assert controller["type"] == "force_wbc" and len(controller["k0"]) == len(controller["z0"]) == 3
    assert "k0x_n_per_m" in controller["from_plant"]
    assert result.stdout.splitlines()[0] == "sat120"  # the id once: the title is the id
    assert "controller force_wbc: k0" in result.stdout and "derived from the plant" in result.stdout
    warned = [line for line in result.stderr.splitlines() if line.startswith(f"warning: {case}: ")]
    assert any("one panel only" in line for line in warned)
    assert summary["run"]["warnings"] == [line.split(": ", 2)[2] for line in warned]


@pytest.mark.slow
def test_run_engine_compiled_says_which_loop_ran(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """--engine compiled: the JSON's run.engine says "compiled" and the metrics are the
    Python loop's; where the compiled loop cannot run, stderr says why and the Python loop runs."""
    from wbc_mujoco import cli as cli_module
    from wbc_mujoco.sim import compiled

    outputs = {engine: tmp_path / f"{engine}.json" for engine in ("python", "compiled")}
    for engine, out in outputs.items():
        args = ["run", str(FIG09), "--horizon", "3", "--no-progress", "--engine", engine, "--json", str(out)]
        assert cli_module.main(args) == 0
    python, fast = (json.loads(p.read_text()) for p in outputs.values())
    assert python["run"]["engine"] == "python"
    assert fast["run"]["engine"] == ("compiled" if compiled.unavailable() is None else "python")
    assert fast["metrics"] == python["metrics"]
    capsys.readouterr()
    monkeypatch.setattr(compiled, "unavailable", lambda: "numba is not installed (test)")
    out = tmp_path / "fallback.json"
    args = ["run", str(FIG09), "--horizon", "3", "--no-progress", "--engine", "compiled", "--json", str(out)]
    assert cli_module.main(args) == 0
    assert "note: fig09_xy_translation: ran the Python loop: numba is not installed (test)" in capsys.readouterr().err
    assert json.loads(out.read_text())["run"]["engine"] == "python"
