"""The ECSS pointing indices against closed forms, and the run summary's pointing block."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from baseline import record
from conftest import QUICK_RAMPS
from margin_cases import write_case

from wbc_mujoco.analysis.pointing import axis_pointing, pointing, psd_peaks
from wbc_mujoco.cli import main
from wbc_mujoco.cli.status import EXIT_OK

DT = 1e-3


def test_indices_of_an_offset_a_drift_and_a_tone() -> None:
    """e(t) = a + c t + b sin(2 pi f t) over 20 s, f = 5 Hz (whole cycles per window): the
    mean of window k is a + c (k + 1/2) dt_w, so MPE(dt_w) is that of the last window and
    PDE(dt_w) = c dt_w; RPE(dt_w) is b plus the ramp from the window's mean to its last crest
    (0.15 s before its end); APE = a + b + c t at the last crest."""
    a, c, b, f = 2e-3, 1e-4, 5e-4, 5.0
    t = np.arange(0.0, 20.0, DT)
    e = a + c * t + b * np.sin(2 * math.pi * f * t)
    p = axis_pointing("theta", e, DT, windows_s=(1.0, 10.0))
    assert p.ape == pytest.approx(a + c * 19.85 + b, rel=1e-6)  # the tone's last crest, at 19.85 s
    for w in (1.0, 10.0):
        last = 20.0 / w - 1
        assert p.mpe[w] == pytest.approx(a + c * ((last + 0.5) * w - DT / 2), rel=1e-9)  # samples' mean
        assert p.pde[w] == pytest.approx(c * w, rel=1e-6)
        assert p.rpe[w] == pytest.approx(b + c * (w - 0.15 - (w - DT) / 2), rel=1e-6)  # last crest - mean
    short = axis_pointing("x", e[:500], DT, windows_s=(1.0,))  # half a second: no whole window
    assert short.mpe[1.0] is None and short.rpe[1.0] is None and short.pde[1.0] is None


def test_the_jitter_peak_is_named_after_the_mode_at_its_frequency() -> None:
    """A 4.85 Hz tone (Fig. 9's first attitude mode) over noise-free samples: the highest PSD
    peak is within one Welch bin (0.1 Hz) of it and named after the mode within 5 %; a mode
    list 20 % away names nothing."""
    t = np.arange(0.0, 30.0, DT)
    e = 1e-4 * np.sin(2 * math.pi * 4.85 * t) + 1e-6 * np.sin(2 * math.pi * 17.0 * t)
    _, _, peaks = psd_peaks(e, DT, mode_hz=[1.72, 4.87, 10.2])
    top = max(peaks, key=lambda k: k["psd"])
    assert abs(top["frequency_hz"] - 4.85) <= 0.1 and top["mode_hz"] == 4.87
    _, _, far = psd_peaks(e, DT, mode_hz=[5.9])
    assert all(k["mode_hz"] is None for k in far)


def test_the_block_starts_at_the_reference_end() -> None:
    t = np.arange(0.0, 3.0, DT)
    ref = np.where(t < 1.0, t, 1.0)[:, None]
    bus = ref + np.where(t < 1.0, 0.5, 1e-3)[:, None]  # large during the manoeuvre, 1 mm after
    block = pointing(t, bus, ref, ("x",), start_s=1.0, rotations=())
    assert block is not None and block["axes"]["x"]["ape"] == pytest.approx(1e-3)
    assert block["jitter"] == {}


def test_a_run_writes_pointing_outside_the_regression_record(tmp_path: Path) -> None:
    """The planar spacecraft (2 segments): the JSON has a pointing block per axis x, y,
    theta, with the jitter of theta; the baseline's record (metrics, stability) holds none."""
    path = write_case("planar-force_wbc", tmp_path, horizon_s=2.5)
    text = path.read_text()
    for old, new in QUICK_RAMPS.items():
        text = text.replace(old, new)
    path.write_text(text)
    out = tmp_path / "run.json"
    assert main(["run", str(path), "--json", str(out), "--no-progress"]) == EXIT_OK
    summary = json.loads(out.read_text())
    block = summary["pointing"]
    assert list(block["axes"]) == ["x", "y", "theta"] and list(block["jitter"]) == ["theta"]
    assert block["start_s"] == pytest.approx(0.1) and block["duration_s"] == pytest.approx(2.4)
    for p in block["axes"].values():
        assert p["ape"] >= p["rpe"]["1s"] / 2 and set(p["rpe"]) == {"1s", "10s"} and p["rpe"]["10s"] is None
    assert "pointing" not in json.dumps(record(summary))


def test_the_summary_takes_the_worst_axis_of_each_unit_and_the_strongest_jitter_peak() -> None:
    """Two translation axes and one attitude axis of known indices: the summary's APE and 1 s
    RPE are the larger translation's (m) and the attitude's (rad), the jitter peak the
    strongest one's frequency; a run with no block (diverged) has every entry None."""
    from wbc_mujoco.analysis.pointing import SUMMARY_KEYS, pointing_summary

    def axis(ape: float, rpe: float) -> dict:
        return {"ape": ape, "mpe": {"1s": 0.0}, "rpe": {"1s": rpe, "10s": None}, "pde": {"1s": 0.0}}

    block = {
        "axes": {"x": axis(0.02, 0.005), "y": axis(0.03, 0.001), "theta": axis(1e-3, 2e-4)},
        "jitter": {"theta": [{"frequency_hz": 0.4, "psd": 1e-9}, {"frequency_hz": 4.85, "psd": 3e-8}]},
    }
    out = pointing_summary(block)
    assert out == {
        "pointing_ape_m": 0.03,
        "pointing_ape_rad": 1e-3,
        "pointing_rpe_1s_m": 0.005,
        "pointing_rpe_1s_rad": 2e-4,
        "jitter_peak_hz": 4.85,
    }
    assert pointing_summary(None) == dict.fromkeys(SUMMARY_KEYS)
