"""``compare`` on every kind: a six-DOF base flies every controller, its bound is the rigid
closed form and its figure has the six-DOF panels; the hardware columns come from each run's
own metrics, whatever the kind (a thruster run reports its propellant)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matrix as mx
import pytest
from conftest import SCENARIOS, png_size

from wbc_mujoco.cli import EXIT_OK, main
from wbc_mujoco.config.compare import load_compare
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.studies.compare import compare_metrics

G0 = 9.80665  # standard gravity [m/s^2]: the definition of the specific impulse
COMMON = {
    "settling_time_s",
    "settling_after_reference_s",
    "residual_m",
    "force_peak_n",
    "force_impulse_ns",
    "torque_peak_nm",
    "attitude_error_rad",
    "stability",
}

SIX_DOF_COMPARE = """title = "six-DOF, one segment per panel"
base = "slew_small.toml"
horizon_s = 6.0
bound_from = "force_wbc"
[controllers.force_wbc]
type = "force_wbc"
k0x_n_per_m = 1000.0
k0y_n_per_m = 1000.0
k0z_n_per_m = 1000.0
[controllers.stiff]
type = "force_wbc"
k0x_n_per_m = 2000.0
k0y_n_per_m = 2000.0
k0z_n_per_m = 2000.0
"""


def test_the_shipped_six_dof_compare_file_loads() -> None:
    spec = load_compare(SCENARIOS / "compare" / "slew_3axis_3d.toml")
    assert spec.base.kind == "spacecraft6" and spec.names == ["force_wbc", "soft_k0", "stiff_k0", "rigid_pd"]


@pytest.mark.slow
def test_compare_on_a_six_dof_base(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """slew_3axis_3d with one segment per panel: every controller flies and is stable, the
    bound is 2 sqrt(d M / F) with d = |(0.5, -0.3, 0.4)| m and M = m0 + 4 nodes x 0.2 kg =
    50.8 kg (1e-12), and the overlay figure is 3 rows of 2.8 in at 100 dpi."""
    text = (SCENARIOS / "slew_3axis_3d.toml").read_text()
    assert text.count("segments = 5") == 2
    (tmp_path / "slew_small.toml").write_text(text.replace("segments = 5", "segments = 1"), encoding="utf-8")
    (tmp_path / "c6.toml").write_text(SIX_DOF_COMPARE, encoding="utf-8")
    out, png = tmp_path / "c6.json", tmp_path / "c6.png"
    args = ["compare", str(tmp_path / "c6.toml"), "--json", str(out), "--plot", str(png), "--workers", "1"]
    assert main([*args, "--no-progress"]) == EXIT_OK
    report = json.loads(out.read_text())
    assert list(report["controllers"]) == ["force_wbc", "stiff"]
    for row in report["controllers"].values():
        assert row["stable"] and row["settling_time_s"] is not None and row["attitude_error_rad"] < 0.01
        assert set(row) == COMMON | {"stable"}  # ideal motors: no hardware columns
    d, mass = math.sqrt(0.5**2 + 0.3**2 + 0.4**2), 50.0 + 4 * 0.2
    force = report["controllers"]["force_wbc"]["force_peak_n"]
    assert report["time_optimal_s"] == pytest.approx(2 * math.sqrt(d * mass / force), rel=1e-12)
    assert png_size(png) == (1200, 840)
    assert "rigid time-optimal with the peak |f| of force_wbc" in capsys.readouterr().out


def test_the_hardware_columns_come_from_the_runs_metrics() -> None:
    """A planar run on thrusters: compare's row has every thruster metric, prefixed, equal to
    the run's own; its propellant is the impulse over Isp g0 (the definition, independently)."""
    scenario = mx.make_scenario("spacecraft", "thrusters", "perfect", "force_wbc")
    traj = run_scenario(scenario)
    row = compare_metrics(scenario.plant_kind, traj, None)
    thrusters = scenario.plant_kind.metrics(traj).hardware()["thrusters"]
    assert {k for k in row if k.startswith("thrusters_")} == {f"thrusters_{k}" for k in thrusters}
    assert all(row[f"thrusters_{k}"] == v for k, v in thrusters.items())
    isp = {t["isp_s"] for t in traj.meta["thrusters"]}
    assert len(isp) == 1 and row["thrusters_impulse_ns"] > 0
    assert row["thrusters_propellant_kg"] == pytest.approx(row["thrusters_impulse_ns"] / (isp.pop() * G0), rel=1e-12)
