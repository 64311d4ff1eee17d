"""One recording of every kind in the real Rerun web viewer (headless Chromium,
tools/view_rrd.py).

The kinds and their scenarios are ``tools/view_kinds.py``'s (planar, thrusters, reaction
wheel, saturated motors, noisy sensors, six-DOF bare and on thrusters and wheels, hinged,
beam and modal appendages, six-DOF hinged plates, the chain), each on a short horizon: its
manoeuvre and a quiet tail. Skipped where there is no Chromium, no Python Playwright (``pip
install -e ".[browser]"``) or no rerun CLI. Marked ``browser``: ``make browser-check`` runs
it (about half a minute to a minute a kind on 2 cores, the software-rendered viewer), ``make
test`` leaves it out and ``.ci/run`` runs it after ``make test`` where Chromium is. Each
recording is opened once (one browser at a time: the module is one xdist group). It asserts
what only the viewer can say: the file loads with no warning or error about the recording in
the console and no view reporting one (a 2-D part under the 3-D scene: "2D visualizers
require a pinhole ancestor"), every view of the blueprint read back from the file is there
and visible, playback starts inside the manoeuvre window, and the scene's part of the
picture is not blank.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from blueprint_tree import read_tree
from conftest import ROOT

from wbc_mujoco.sinks.window import manoeuvre_window

sys.path.insert(0, str(ROOT / "tools"))
import view_kinds  # noqa: E402
import view_rrd  # noqa: E402

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.xdist_group("browser")]
# every kind, or those named in BROWSER_KINDS (comma-separated: .ci/run checks one per plant
# kind and hardware there, since each look costs 30-100 s of a software-rendered viewer)
_ONLY = [n for n in os.environ.get("BROWSER_KINDS", "").split(",") if n]
KINDS = {k.name: k for k in view_kinds.KINDS if not _ONLY or k.name in _ONLY}
SIZE = (1600, 900)
LOAD_TIMEOUT_S = 300.0  # ~60 s on 2 cores shared with three browsers; 120 s was once too few there
SCENE = (slice(60, 780), slice(0, 560))  # inside the scene view: the left third of the layout, below the top bar
INK = 200  # grey level (0-255) darker than the light theme's grid lines
DRAWN_PX = 600  # how many pixels of the scene darker than INK make it "drawn"


@dataclass(frozen=True)
class Look:
    kind: view_kinds.Kind
    rrd: Path
    window_end_s: float
    report: view_rrd.ViewerReport


@pytest.fixture(scope="module")
def look(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Look]:
    missing = view_rrd.browser_missing()
    if missing:
        pytest.skip(missing)
    out = tmp_path_factory.mktemp("viewer")
    seen: dict[str, Look] = {}

    def get(name: str) -> Look:
        if name not in seen:
            kind = KINDS[name]
            rrd, traj, _ = view_kinds.record(kind, out)
            report = view_rrd.look(rrd, out / f"{name}.png", size=SIZE, timeout_s=LOAD_TIMEOUT_S)
            seen[name] = Look(kind, rrd, manoeuvre_window(traj).end_s, report)
        return seen[name]

    return get


@pytest.mark.parametrize("name", KINDS)
def test_the_viewer_opens_the_recording_without_a_problem(look: Callable[[str], Look], name: str) -> None:
    seen = look(name)
    assert view_kinds.faults(seen.report) == []
    assert seen.report.viewer_version.startswith("0.46")
    assert seen.report.timeline["name"] == "sim_time"
    assert seen.report.timeline["end_s"] == pytest.approx(seen.kind.horizon_s)


@pytest.mark.parametrize("name", KINDS)
def test_every_view_of_the_blueprint_is_drawn(look: Callable[[str], Look], name: str) -> None:
    seen = look(name)
    written = sorted(v.name for v in read_tree(seen.rrd).views.values())
    assert sorted(v["name"] for v in seen.report.views) == written
    assert all(v["visible"] and not v["reports"] for v in seen.report.views), seen.report.views
    assert sum(v["class"] == "3D" and v["origin"] == "/world" for v in seen.report.views) == 1


@pytest.mark.parametrize("name", KINDS)
def test_playback_starts_on_the_manoeuvre_and_the_scene_is_drawn(look: Callable[[str], Look], name: str) -> None:
    seen = look(name)
    assert seen.report.play_state in ("playing", "following")
    assert seen.report.cursor_s is not None and 0.0 <= seen.report.cursor_s <= seen.window_end_s
    from PIL import Image

    picture = np.asarray(Image.open(seen.report.screenshot).convert("L"), dtype=float)
    assert picture.shape == (SIZE[1], SIZE[0])
    # drawn lines and points, not an empty background: the grid's lines are lighter than
    # INK; with the grid, the scale bar and its label alone ~300 px are darker; the sparsest
    # scene (hinged panels: a bus, two panel lines, two tips) had 843 with thin panel lines
    assert np.sum(picture[SCENE] < INK) > DRAWN_PX
