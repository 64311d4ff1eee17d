"""``wbc-mujoco stability``: the margins per loop in the table, the JSON and the figure."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import png_size
from margin_cases import case_loops, write_case

from wbc_mujoco.analysis.margins import margins_of
from wbc_mujoco.cli import main
from wbc_mujoco.cli.status import EXIT_BAD_INPUT, EXIT_OK

KEYS = {"gain_db", "gain_hz", "phase_deg", "crossover_hz", "delay_s", "modulus_db"}


@pytest.mark.slow
def test_stability_prints_writes_and_draws_every_loops_margins(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The planar spacecraft (2 segments): one line per loop x, y, theta in the table; the
    JSON's margins block holds the issue's six keys per loop, the same numbers as the
    analysis; the figure is one column of Bode and Nichols charts per loop."""
    case = "planar-force_wbc"
    path = write_case(case, tmp_path)
    out, png = tmp_path / "o" / "s.json", tmp_path / "o" / "s.png"
    assert main(["stability", str(path), "--json", str(out), "--plot", str(png)]) == EXIT_OK
    text = capsys.readouterr().out
    written = json.loads(out.read_text())["margins"]
    expected = margins_of(case_loops(case))
    assert list(written) == ["x", "y", "theta"]
    for loop, m in written.items():
        assert KEYS <= set(m)
        assert m["delay_s"] == pytest.approx(expected[loop].delay_s, rel=1e-9)
        assert m["gain_db"] == pytest.approx(expected[loop].gain_db, rel=1e-9)
        line = next(row for row in text.splitlines() if row.strip().startswith(f"{loop} ") and "gain" in row)
        assert f"delay {m['delay_s'] * 1e3:.3g} ms" in line
    assert png_size(png) == (3 * 340, 840)  # 3.4 in per loop x 8.4 in at 100 dpi


def test_stability_refuses_a_plot_that_is_not_a_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write_case("chain-force_wbc", tmp_path)
    assert main(["stability", str(path), "--plot", str(tmp_path / "bode.jpg")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--plot" in err[0] and ".png" in err[0] and "Traceback" not in err[0]
