"""``wbc-mujoco sweep``: the default process pool end to end, and one-line errors (exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import ROOT, default_sigint, quick_fig09

from wbc_mujoco.cli import EXIT_BAD_INPUT, EXIT_OK, main
from wbc_mujoco.config.sweep import load_sweep
from wbc_mujoco.studies.sweep import read_table


def _sweep(tmp_path: Path, body: str, base: str | None = None) -> Path:
    """A sweep file over Fig. 9 with quick ramps (so short horizons outlast the reference)."""
    path = tmp_path / "s.toml"
    path.write_text(f'base = "{base or quick_fig09(tmp_path)}"\n{body}', encoding="utf-8")
    return path


@pytest.mark.slow
def test_sweep_command_with_the_default_process_pool(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _sweep(
        tmp_path,
        'horizon_s = 0.2\nchunk_size = 1\n[grid]\n"spacecraft.appendages.left.kx_n_per_m" = [6000.0, 8000.0]\n',
    )
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--workers", "2", "--no-progress"]) == EXIT_OK
    rows = read_table(out / "results.csv")
    assert [r["spacecraft.appendages.left.kx_n_per_m"] for r in rows] == [6000.0, 8000.0]
    for name in ("summary.md", "summary.json", "settling.png", "sweep.json"):
        assert (out / name).stat().st_size > 0
    assert "2 runs (grid)" in capsys.readouterr().out
    # started again: nothing to run, the same table
    before = (out / "results.csv").read_bytes()
    assert main(["sweep", str(path), "--out", str(out), "--no-progress"]) == EXIT_OK
    assert "0 chunks run, 2 already done" in capsys.readouterr().out
    assert (out / "results.csv").read_bytes() == before


BAD = [
    ('[grid]\n"spacecraft.bus.colour" = [1.0]\n', "grid.spacecraft.bus.colour = [1.0]: unknown parameter; allowed: "),
    ("[montecarlo]\nruns = 4\n[montecarlo.parameters]\n", "montecarlo.seed = None: must be given"),
    (
        '[montecarlo]\nruns = 4\nseed = 1\n[montecarlo.parameters]\n"spacecraft.bus.mass_kg" = '
        '{ distribution = "cauchy", relative = 0.1 }\n',
        "distribution = 'cauchy': must be one of uniform, normal",
    ),
    (
        '[montecarlo]\nruns = 4\nseed = 1\n[montecarlo.parameters]\n"spacecraft.appendages.left.segments" = '
        '{ distribution = "uniform", relative = 0.1 }\n',
        "is an integer or switch: vary it with a [grid]",
    ),
    (
        '[montecarlo]\nruns = 50\nseed = 1\n[montecarlo.parameters]\n"spacecraft.bus.mass_kg" = '
        '{ distribution = "normal", mean = 1.0, std = 5.0 }\n',
        "spacecraft.bus.mass_kg = ",
    ),
    ('[grid]\n"controller.k0x_n_per_m" = []\n', "must be a non-empty list"),
    ("chunk = 3\n", "chunk = 3: unknown field; did you mean 'chunk_size'? allowed: title, base, horizon_s"),
    ("", "grid/montecarlo = []: give exactly one"),
    ('analysis = "yes"\n[grid]\n"controller.k0x_n_per_m" = [1.0]\n', "analysis = 'yes': must be true or false"),
]


@pytest.mark.parametrize(("body", "message"), BAD)
def test_bad_sweep_files_are_one_line_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str, message: str
) -> None:
    path = _sweep(tmp_path, body)
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"error: {path}: ") and message in err, err
    assert not (tmp_path / "out").exists()


def test_missing_base_and_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _sweep(tmp_path, '[grid]\n"controller.k0x_n_per_m" = [1.0]\n', base="nope.toml")
    assert main(["sweep", str(path)]) == EXIT_BAD_INPUT
    assert "base = 'nope.toml': no such scenario file" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "absent.toml")]) == EXIT_BAD_INPUT
    assert "no such sweep file" in capsys.readouterr().err


@pytest.mark.slow
def test_another_sweep_in_the_same_directory_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    first = _sweep(tmp_path, 'horizon_s = 0.15\n[grid]\n"controller.k0x_n_per_m" = [900.0]\n')
    assert main(["sweep", str(first), "--out", str(out), "--workers", "1"]) == EXIT_OK
    second = _sweep(tmp_path, 'horizon_s = 0.15\n[grid]\n"controller.k0x_n_per_m" = [950.0]\n')
    capsys.readouterr()
    assert main(["sweep", str(second), "--out", str(out)]) == EXIT_BAD_INPUT
    assert "holds the results of another sweep" in capsys.readouterr().err


def test_committed_sweep_files_load() -> None:
    files = sorted((ROOT / "scenarios" / "sweeps").glob("*.toml"))
    assert files
    for path in files:
        sweep = load_sweep(path)
        assert sweep.n_runs >= 1 and sweep.base.plant is not None


@pytest.mark.slow
def test_sweep_command_on_a_dask_cluster(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--dask ADDRESS: the same table as the local process pool."""
    distributed = pytest.importorskip("distributed")
    path = _sweep(tmp_path, 'horizon_s = 0.15\nchunk_size = 1\n[grid]\n"controller.k0y_n_per_m" = [900.0, 1100.0]\n')
    assert main(["sweep", str(path), "--out", str(tmp_path / "local"), "--workers", "1"]) == EXIT_OK
    with distributed.LocalCluster(
        processes=False, n_workers=1, threads_per_worker=1, dashboard_address=":0"
    ) as cluster:
        args = ["sweep", str(path), "--out", str(tmp_path / "dask"), "--dask", cluster.scheduler_address]
        assert main(args) == EXIT_OK
    local, remote = (tmp_path / d / "results.csv" for d in ("local", "dask"))
    assert remote.read_bytes() == local.read_bytes()
    capsys.readouterr()
    bad = ["sweep", str(path), "--out", str(tmp_path / "x"), "--dask", "tcp://127.0.0.1:1", "--dask-timeout", "1"]
    assert main(bad) == EXIT_BAD_INPUT
    assert "no Dask scheduler answered there" in capsys.readouterr().err


@pytest.mark.slow
def test_ctrl_c_stops_a_sweep_at_once_and_keeps_the_finished_chunks(tmp_path: Path) -> None:
    """Ctrl-C reaches the whole process group, as from a terminal: exit 130, one line, the
    chunks already written kept (a restart resumes from them), no table."""
    import os
    import signal
    import subprocess
    import sys
    import time

    runs = ", ".join(f"{900.0 + 10 * i}" for i in range(12))
    path = _sweep(tmp_path, f'horizon_s = 3.0\nchunk_size = 1\n[grid]\n"controller.k0x_n_per_m" = [{runs}]\n')
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "wbc_mujoco.cli", "sweep", str(path), "--out", str(out), "--workers", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MUJOCO_GL": "disable"},
        start_new_session=True,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    while not list((out / "chunks").glob("*.csv")) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert (
        err.replace("\r", "\n").strip().splitlines()[-1] == "interrupted (Ctrl-C): stopped; no partial output written"
    )
    assert "Traceback" not in err
    done = sorted((out / "chunks").glob("*.csv"))
    assert 1 <= len(done) < 12 and not (out / "results.csv").exists()
    assert all(p.read_text().count("\n") == 2 for p in done)  # header + one whole row each


@pytest.mark.slow
def test_a_sweep_stopped_by_a_real_ctrl_c_resumes_through_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """SIGINT to the CLI's process group part-way, then the same command again: it runs only
    the chunks that have no file and ends with the table of an uninterrupted run, byte for byte."""
    import os
    import signal
    import subprocess
    import sys
    import time

    runs = ", ".join(f"{900.0 + 20 * i}" for i in range(6))
    path = _sweep(tmp_path, f'horizon_s = 2.0\nchunk_size = 1\n[grid]\n"controller.k0x_n_per_m" = [{runs}]\n')
    out = tmp_path / "out"
    command = ["sweep", str(path), "--out", str(out), "--workers", "1", "--no-progress"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "wbc_mujoco.cli", *command],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MUJOCO_GL": "disable"},
        start_new_session=True,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    while not list((out / "chunks").glob("*.csv")) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    proc.communicate(timeout=60)
    assert proc.returncode == 130
    done = len(list((out / "chunks").glob("*.csv")))
    assert 1 <= done < 6 and not (out / "results.csv").exists()
    capsys.readouterr()
    assert main(command) == EXIT_OK  # the resume, through the CLI
    assert f"{6 - done} chunks run, {done} already done" in capsys.readouterr().out
    assert main(["sweep", str(path), "--out", str(tmp_path / "whole"), "--workers", "1", "--no-progress"]) == EXIT_OK
    assert (out / "results.csv").read_bytes() == (tmp_path / "whole" / "results.csv").read_bytes()


@pytest.mark.slow
def test_sweep_to_parquet_with_the_compiled_engine(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--table-format parquet writes results.parquet (and no CSV); --engine compiled runs the
    compiled loop, or says on stderr why it could not (numba absent), and the table is the same."""
    path = _sweep(tmp_path, 'horizon_s = 0.15\nchunk_size = 1\n[grid]\n"controller.k0y_n_per_m" = [900.0, 1100.0]\n')
    out = tmp_path / "out"
    args = ["sweep", str(path), "--out", str(out), "--workers", "1", "--no-progress"]
    assert main([*args, "--engine", "compiled", "--table-format", "parquet"]) == EXIT_OK
    assert (out / "results.parquet").is_file() and not (out / "results.csv").exists()
    rows = read_table(out / "results.parquet")
    assert [r["controller.k0y_n_per_m"] for r in rows] == [900.0, 1100.0]
    err = capsys.readouterr().err
    try:
        import numba  # noqa: F401
    except ImportError:
        assert "the runs use the Python loop: numba is not installed" in err
    else:
        assert "Python loop" not in err
    python = tmp_path / "python"
    assert main(["sweep", str(path), "--out", str(python), "--workers", "1", "--no-progress"]) == EXIT_OK
    assert rows == read_table(python / "results.csv")
