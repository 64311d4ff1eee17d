"""Playback checked in a real browser: a recording served by the installed rerun CLI on
127.0.0.1, opened in headless Chromium (Python Playwright, software WebGL), loads with no
error about the recording and draws every view of the blueprint.

Skipped where Chromium, the rerun CLI or Playwright is missing (``tools/view_rrd.py``,
the harness shared with the README picture's ``make readme-picture``). About a minute: the
web viewer is WebAssembly drawn by a software rasteriser.
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest
from conftest import ROOT, quick_fig09

sys.path.insert(0, str(ROOT / "tools"))
import view_rrd  # noqa: E402

from wbc_mujoco.config.scenario import load_scenario  # noqa: E402
from wbc_mujoco.sim.run import run_scenario  # noqa: E402
from wbc_mujoco.sinks.recording import blueprint, write_recording  # noqa: E402

missing = view_rrd.browser_missing()
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(missing is not None, reason=str(missing)),
]


def _views(node: object) -> list[tuple[str, str]]:
    """(name, origin) of every view in a blueprint's container tree."""
    if hasattr(node, "class_identifier"):  # a view (its ``contents`` are entity queries)
        return [(node.name, "/" + str(node.origin).strip("/"))]  # type: ignore[attr-defined]
    return [view for child in node.contents for view in _views(child)]  # type: ignore[attr-defined]


def test_the_web_viewer_plays_a_recording_back_with_every_view_drawn(tmp_path):
    scenario = dataclasses.replace(load_scenario(quick_fig09(tmp_path)), horizon_s=0.5)
    traj = run_scenario(scenario)
    rrd = write_recording(traj, scenario.plant, tmp_path / "q.rrd", scenario=scenario)
    png = tmp_path / "viewer.png"
    report = view_rrd.look(rrd, png, at_s=0.3, size=(1280, 720), timeout_s=240)

    # no console error or warning about the recording (the harness sets apart the lines about
    # this machine, and the one-off 'Timeline "sim_time" not found' of a slow start: the
    # timeline is checked below to be there)
    assert report.problems == [], report.problems
    assert all(request.startswith("https://") for request in report.blocked_requests)  # only the web, never data
    expected = sorted(_views(blueprint().root_container))
    shown = sorted((v["name"], v["origin"]) for v in report.views)
    assert shown == expected and len(expected) == 12  # the scene and the 11 plots of the layout
    for view in report.views:
        assert view["visible"] and view["reports"] == [], view
    assert report.timeline["name"] == "sim_time"
    assert report.timeline["end_s"] == pytest.approx(0.5, abs=1e-9)  # the whole run arrived
    assert report.cursor_s == pytest.approx(0.3, abs=1e-6) and report.play_state == "paused"

    import matplotlib.image as mpimg

    pixels = mpimg.imread(png)[..., :3]
    assert pixels.shape[:2] == (720, 1280)
    colours = np.unique((pixels * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    # drawn, not blank: a white page has one colour; the scene and plots bring hundreds
    assert len(colours) > 200 and pixels.std() > 0.05
