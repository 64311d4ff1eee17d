"""What makes a recording read right at a glance (issue 18), checked from the file itself:
min/max aggregation and peaks kept, plots opening on the manoeuvre, one palette across the
scene, the plots and the figures, units in every title, no "null" property, the blueprint
sent after the data, a y-up 3-D scene framed on the run, and a decimated quiet tail."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
import rerun.chunk as rc
from blueprint_tree import UNIT_FIRST

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.plants.planar.rerun_scene import scene_bounds
from wbc_mujoco.plants.planar.targets import rigid_target, tip_positions
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks import palette
from wbc_mujoco.sinks.figures import POINT_STYLE
from wbc_mujoco.sinks.recording import write_recording
from wbc_mujoco.sinks.rerun_blueprint import FOV_Y_RAD, SCENE_ASPECT, TICKS_PER_DECADE, tick_end

MIN_MAX = 5  # rr.components.AggregationPolicy.MinMax on the wire


@pytest.fixture(scope="module")
def whole_rows(whole: Path) -> dict[str, list[dict]]:
    return _rows(whole)


@pytest.fixture(scope="module")
def whole(fig09: Scenario, fig09_run: Trajectory, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The whole 40 s Fig. 9 run at the default decimation."""
    return write_recording(fig09_run, fig09.plant, tmp_path_factory.mktemp("rrd") / "fig09.rrd", scenario=fig09)


def _rows(path: Path, store: rc.StoreEntry | None = None) -> dict[str, list[dict]]:
    """entity -> its chunks as {column: values} (sim_time as int nanoseconds); the per-frame
    scene geometry (springs, masses, arrows) is left out but for its static styles."""
    reader = rc.RrdReader(path)
    out: dict[str, list[dict]] = {}
    for chunk in reader.store(store=store).stream().to_chunks():
        batch = chunk.to_record_batch()
        if (
            chunk.entity_path in ("/world/springs", "/world/masses", "/world/force")
            and "sim_time" in batch.schema.names
        ):
            continue
        cols = {}
        for name in batch.schema.names:
            if name in ("log_time", "log_tick"):
                continue
            column = batch.column(name)
            cols[name] = column.cast("int64").to_numpy().tolist() if name == "sim_time" else column.to_pylist()
        out.setdefault(chunk.entity_path, []).append(cols)
    return out


def _blueprint(path: Path) -> dict[str, list[dict]]:
    return _rows(path, rc.RrdReader(path).blueprints()[0])


def _one(rows: dict[str, list[dict]], entity: str, column: str) -> object:
    return next(c[column][0][0] for c in rows[entity] if column in c)


def _series(rows: dict[str, list[dict]], entity: str) -> tuple[np.ndarray, np.ndarray]:
    t, v = [], []
    for c in rows[entity]:
        if "sim_time" in c:
            t += c["sim_time"]
            v += [x[0] for x in c["Scalars:scalars"]]
    order = np.argsort(t)
    return np.array(t)[order] * 1e-9, np.array(v)[order]


def _rgb(packed: int) -> tuple[int, int, int]:
    return packed >> 24 & 255, packed >> 16 & 255, packed >> 8 & 255


def _views(path: Path) -> dict[str, dict]:
    """view entity -> {name, origin, class, view_range (or None)}."""
    bp = _blueprint(path)
    views = {}
    for entity, chunks in bp.items():
        for c in chunks:
            if "ViewBlueprint:display_name" in c:
                views[entity] = {
                    "name": c["ViewBlueprint:display_name"][0][0],
                    "origin": c["ViewBlueprint:space_origin"][0][0],
                    "class": c["ViewBlueprint:class_identifier"][0][0],
                    "view_range": None,
                }
    for entity, chunks in bp.items():
        if entity.endswith("/TimeAxis") and "TimeAxis:view_range" in chunks[0]:
            views[entity.rsplit("/", 1)[0]]["view_range"] = chunks[0]["TimeAxis:view_range"][0][0]
    return views


def test_every_series_is_drawn_min_max_and_keeps_its_peaks(whole_rows: dict, fig09_run: Trajectory) -> None:
    """MinMax aggregation in the file, and the decimated tail still holds every extreme:
    the logged max/min of a series are the trajectory's own (exactly: they are samples)."""
    rows = whole_rows
    styled = [e for e, cs in rows.items() if any("SeriesLines:aggregation_policy" in c for c in cs)]
    plotted = [e for e, cs in rows.items() if e.startswith("/plots/") and any("Scalars:scalars" in c for c in cs)]
    assert sorted(styled) == sorted(plotted) and len(plotted) >= 25
    for entity in styled:
        assert _one(rows, entity, "SeriesLines:aggregation_policy") == MIN_MAX, entity
    traj = fig09_run
    window = _one(rows, "/__properties/drawing", "window_end_s")
    after = int(np.searchsorted(traj.time_s, window, side="right"))
    for entity, values in (
        ("/plots/force/f_cx", traj.command[:, 0]),
        ("/plots/interface/f_0y", traj.interface[:, 1]),
        ("/plots/energy", traj.truth["energy_j"]),
    ):
        _, logged = _series(rows, entity)
        assert logged.max() == values.max() and logged.min() == values.min(), entity
        kept = set(logged.tolist())
        for start in range(after, len(values), 50):  # each bin of the quiet tail keeps its extremes
            assert {values[start : start + 50].max(), values[start : start + 50].min()} <= kept, start


def test_plots_open_on_the_manoeuvre_and_the_tail_is_decimated(
    whole: Path, whole_rows: dict, fig09: Scenario, fig09_run: Trajectory, tmp_path: Path
) -> None:
    """The window ends 1.5 x after the later of the reference's end and the 2 % settling of
    the bus and both tips, recomputed here from the trajectory; the window's plots open on
    it, the "whole run" tab does not; samples are every period inside, envelopes after."""
    traj = fig09_run
    t = traj.time_s
    moving = np.flatnonzero(np.any(traj.reference != traj.reference[-1], axis=1))
    ref_end = t[moving[-1] + 1]
    assert ref_end == pytest.approx(fig09.reference.end_s, abs=traj.period_s)
    bus = traj.truth["bus_qpos"][:, :2]
    settled = 0.0
    for p in (bus, *tip_positions(traj).values()):
        target = rigid_target(p[0], bus[0], traj.reference[-1])
        error = np.linalg.norm(p - target, axis=1)
        band = 0.02 * np.linalg.norm(target - p[0])
        settled = max(settled, t[np.flatnonzero(error > band)[-1] + 1])
    window = 1.5 * max(ref_end, settled)
    assert window < t[-1] / 4  # Fig. 9 is quiet long before its 40 s
    views = _views(whole)
    ranges = [v["view_range"] for v in views.values() if v["class"] == "TimeSeries"]
    assert {r["start"] for r in ranges} == {0}
    # the manoeuvre tabs on the window; the whole-run tab (six plots) on the whole run, a
    # little past it so that its last time label ("+40s") is not cut at the edge
    ends = sorted(r["end"] * 1e-9 for r in ranges)
    assert ends[:-6] == pytest.approx([tick_end(window)] * (len(ranges) - 6), abs=1e-9)
    assert ends[-6:] == pytest.approx([tick_end(t[-1])] * 6) and t[-1] < tick_end(t[-1]) < 1.1 * t[-1]
    panel = _blueprint(whole)["/time_panel"][0]
    assert panel["TimePanelBlueprint:time_selection"][0][0] == {"min": 0, "max": round(window * 1e9)}

    times, _ = _series(whole_rows, "/plots/displacement/x/bus")
    inside = times[times <= window + 1e-9]
    np.testing.assert_allclose(np.diff(inside), traj.period_s, rtol=1e-9)  # every period in the window
    outside = np.sum(times > window + 1e-9)
    assert outside <= 2 * math.ceil((t[-1] - window) / (50 * traj.period_s)) + 2  # two per 50-period bin
    full = write_recording(traj, fig09.plant, tmp_path / "full.rrd", tail_bin=1)
    assert whole.stat().st_size < 0.35 * full.stat().st_size


def test_one_palette_for_a_point_across_scene_plots_and_figures(whole_rows: dict) -> None:
    rows = whole_rows
    for point in ("bus", "tip_left", "tip_right"):
        colour = palette.rgb(point)
        assert _rgb(_one(rows, f"/plots/displacement/x/{point}", "SeriesLines:colors")) == colour
        assert _rgb(_one(rows, f"/plots/displacement/y/{point}", "SeriesLines:colors")) == colour
        assert _rgb(_one(rows, f"/world/paths/{point}", "LineStrips3D:colors")) == colour
        assert POINT_STYLE[point]["color"] == palette.hex_colour(point)
    assert _rgb(_one(rows, "/world/bus/outline", "LineStrips3D:colors")) == palette.rgb("bus")
    masses = next(c["Points3D:colors"][0] for c in rows["/world/masses"] if "Points3D:colors" in c)
    assert {_rgb(c) for c in masses} == {palette.rgb(p) for p in ("mass", "tip_left", "tip_right")}
    # the target shows on the viewer's light background (#fafafa): far from it in every channel sum
    assert sum(abs(250 - c) for c in palette.rgb("target")) > 200


def test_titles_carry_units_first_and_theta_is_in_mrad_for_a_small_attitude(
    whole: Path, whole_rows: dict, fig09_run: Trajectory
) -> None:
    views = _views(whole)
    for v in views.values():
        if v["class"] == "TimeSeries":
            assert UNIT_FIRST.match(v["name"]), v["name"]
    assert any(v["name"].startswith("θ (mrad)") for v in views.values())  # Fig. 9's bus turns by ~2 mrad
    _, theta = _series(whole_rows, "/plots/displacement/theta/bus")
    assert 1.0 < np.abs(theta).max() < 1000.0
    np.testing.assert_array_equal(np.abs(theta).max(), 1e3 * np.abs(fig09_run.position[:, 2]).max())


def test_no_property_reads_null(whole_rows: dict) -> None:
    rows = whole_rows
    props = {e: cs for e, cs in rows.items() if e.startswith("/__properties")}
    assert {"/__properties/run", "/__properties/scenario", "/__properties/drawing"} <= set(props)
    for entity, chunks in props.items():
        for c in chunks:
            for name, values in c.items():
                assert "null" not in {str(v[0]) if isinstance(v, list) and v else str(v) for v in values}, (
                    entity,
                    name,
                )
    assert _one(rows, "/__properties/run", "diverged") is False


def test_the_blueprint_comes_after_the_data(whole: Path) -> None:
    """So the viewer never sees a blueprint naming a timeline it does not have yet (it
    warns `Timeline "sim_time" not found` otherwise). `rerun rrd print` lists in file order."""
    cli = Path(sys.executable).parent / "rerun"
    if not cli.exists():
        pytest.skip("the rerun CLI is not installed beside this Python")
    text = subprocess.run([cli, "rrd", "print", str(whole)], capture_output=True, text=True, timeout=120).stdout
    lines = text.splitlines()
    blueprint_at = next(i for i, line in enumerate(lines) if line.strip() == "Blueprint,")
    data = [
        i for i, line in enumerate(lines) if line.startswith("Chunk(") and (" - /plots/" in line or " - /world" in line)
    ]
    assert data and max(data) < blueprint_at


def test_the_scene_looks_down_z_with_y_up_and_holds_the_run(
    whole: Path, whole_rows: dict, fig09: Scenario, fig09_run: Trajectory
) -> None:
    rows = whole_rows
    assert rows["/world"][0]["ViewCoordinates:xyz"][0][0] == list(
        rr.ViewCoordinates.RIGHT_HAND_Z_UP.as_arrow_array().to_pylist()[0]
    )
    bp = _blueprint(whole)
    eye = next(cs[0] for e, cs in bp.items() if e.endswith("/EyeControls3D"))
    position, target = np.array(eye["EyeControls3D:position"][0][0]), np.array(eye["EyeControls3D:look_target"][0][0])
    assert eye["EyeControls3D:eye_up"][0][0] == [0.0, 1.0, 0.0]
    np.testing.assert_allclose(position[:2], target[:2], atol=1e-6)  # straight down the z axis
    assert target[2] == 0.0 and position[2] > 0.0
    lo, hi = scene_bounds(fig09_run, fig09.plant)
    seen_half_h = position[2] * math.tan(FOV_Y_RAD / 2)  # what the vertical field of view holds at z = 0
    assert seen_half_h >= (hi[1] - lo[1]) / 2 and SCENE_ASPECT * seen_half_h >= (hi[0] - lo[0]) / 2
    assert np.all(np.abs(target[:2] - (lo + hi) / 2) < 1e-5)


@pytest.mark.parametrize("end_s", [0.3, 1.0, 4.8, 6.0, 6.5, 8.0, 9.99, 10.0, 12.0, 40.0, 45.0, 70.0, 100.0, 1000.0])
def test_a_time_axis_ends_where_the_viewer_labels_it(end_s: float) -> None:
    """The 0.46 viewer labels time at powers of ten, only where labels are ~60 px apart: a
    ~400 px plot labels at most TICKS_PER_DECADE + 1 of a step (seen: 0..8 s showed "+0s"
    alone). The axis keeps all of 0..end_s and has 2 to 7 labels of one power of ten, the
    last inside the right edge (seen: "+40s" cut to "+4")."""
    end = tick_end(end_s)
    assert end_s <= end <= max(1.5 * end_s, 10.4 * 10 ** math.floor(math.log10(end_s)))

    def labels(step: float) -> int:
        return math.floor(end / step + 1e-9) + 1

    steps = [10.0**k for k in range(-2, 5) if 2 <= labels(10.0**k) <= TICKS_PER_DECADE + 1]
    assert steps, end  # some power of ten gives 2 to 7 labels (0 included)
    step = steps[-1]
    # half a "+10s" label is ~4 % of a ~400 px plot: the 0..10.4 s axis showed it whole
    assert end - step * (labels(step) - 1) >= 0.04 * step - 1e-9
