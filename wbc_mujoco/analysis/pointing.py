"""Pointing performance after the manoeuvre, in the indices of ECSS-E-ST-60-10C.

The error of each bus axis is e(t) = bus(t) - reference(t) (m for a position, rad for an
attitude), over the evaluation period from the end of the reference to the end of the run
(``start_s``). With windows of a stated length dt (``WINDOWS_S``: 1 s and 10 s), cut from
the period back to back (a partial window at the end is dropped), the indices are taken as
the worst case over time (the standard's temporal interpretation, one run):

* **APE**, absolute performance error: max |e(t)| over the period;
* **MPE(dt)**, mean performance error: max over the windows of |mean of e over the window|;
* **RPE(dt)**, relative performance error: max over the windows of max |e(t) - that mean|
  (the jitter within a window: what an instrument integrating over dt sees smeared);
* **PDE(dt)**, performance drift error: max |mean of window k+1 - mean of window k| (the
  drift between consecutive windows).

An index whose window does not fit in the period is None. The **jitter spectrum** is the
one-sided power spectral density of each attitude axis's error (Welch's method, Hann
windows of up to ``PSD_SEGMENT_S``, mean removed: rad^2/Hz) with its ``N_PEAKS`` highest
peaks, each named against the nearest closed-loop mode of the analysis within
``MODE_MATCH`` of its frequency (None: no mode there, e.g. a forced tone).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

__all__ = [
    "MODE_MATCH",
    "N_PEAKS",
    "ROTATIONS",
    "SUMMARY_KEYS",
    "WINDOWS_S",
    "AxisPointing",
    "axis_pointing",
    "pointing",
    "pointing_lines",
    "pointing_summary",
    "psd_peaks",
    "run_pointing",
]

WINDOWS_S: Final = (1.0, 10.0)
PSD_SEGMENT_S: Final = 10.0
N_PEAKS: Final = 3
MODE_MATCH: Final = 0.05  # a peak within 5 % of a mode's frequency is that mode's


@dataclass(frozen=True)
class AxisPointing:
    """The ECSS indices of one axis (module docstring); per window length in s."""

    axis: str
    ape: float
    mpe: dict[float, float | None]
    rpe: dict[float, float | None]
    pde: dict[float, float | None]

    def as_dict(self) -> dict[str, Any]:
        def by(values: dict[float, float | None]) -> dict[str, float | None]:
            return {f"{w:g}s": v for w, v in values.items()}

        return {"ape": self.ape, "mpe": by(self.mpe), "rpe": by(self.rpe), "pde": by(self.pde)}


def _windows(error: np.ndarray, per_window: int) -> np.ndarray | None:
    n = error.size // per_window
    return None if per_window < 1 or n < 1 else error[: n * per_window].reshape(n, per_window)


def axis_pointing(axis: str, error: np.ndarray, dt_s: float, windows_s: Sequence[float] = WINDOWS_S) -> AxisPointing:
    """The indices of one axis's error samples (uniform, every dt_s) over the period."""
    mpe: dict[float, float | None] = {}
    rpe: dict[float, float | None] = {}
    pde: dict[float, float | None] = {}
    for w in windows_s:
        cut = _windows(error, int(round(w / dt_s)))
        if cut is None:
            mpe[w] = rpe[w] = pde[w] = None
            continue
        means = cut.mean(axis=1)
        mpe[w] = float(np.abs(means).max())
        rpe[w] = float(np.abs(cut - means[:, None]).max())
        pde[w] = float(np.abs(np.diff(means)).max()) if means.size > 1 else None
    return AxisPointing(axis, float(np.abs(error).max()), mpe, rpe, pde)


def psd_peaks(
    error: np.ndarray, dt_s: float, mode_hz: Sequence[float] = (), n_peaks: int = N_PEAKS
) -> tuple[np.ndarray, np.ndarray, list[dict[str, Any]]]:
    """(Hz, PSD, peaks) of one error signal; each peak ``{frequency_hz, psd, mode_hz}``."""
    nperseg = min(error.size, max(8, int(round(PSD_SEGMENT_S / dt_s))))
    from scipy.signal import find_peaks, welch  # here: scipy.signal costs every command 0.5 s to import

    hz, psd = welch(error, fs=1.0 / dt_s, window="hann", nperseg=nperseg, detrend="constant")
    found, _ = find_peaks(psd)
    top = sorted(found, key=lambda j: psd[j], reverse=True)[:n_peaks]
    peaks = []
    for j in sorted(top, key=lambda j: hz[j]):
        f = float(hz[j])
        near = min(mode_hz, key=lambda m: abs(m - f), default=None)
        named = near if near is not None and abs(near - f) <= MODE_MATCH * max(f, 1e-12) else None
        peaks.append({"frequency_hz": f, "psd": float(psd[j]), "mode_hz": named})
    return hz, psd, peaks


def pointing(
    time_s: np.ndarray,
    position: np.ndarray,
    reference: np.ndarray,
    axes: Sequence[str],
    *,
    start_s: float,
    rotations: Sequence[str],
    mode_hz: Sequence[float] = (),
) -> dict[str, Any] | None:
    """The indices of every axis and the jitter peaks of the rotation axes (None: the period
    after ``start_s`` holds fewer than two samples).

    Args:
        time_s: (N,) uniform sample times.
        position: (N, n_axes) the bus on ``axes``.
        reference: (N, n_axes) its reference.
        axes: the axis names.
        start_s: where the evaluation period starts (the end of the reference).
        rotations: the axes that are attitudes (their PSD is the jitter).
        mode_hz: the closed-loop modes' frequencies, to name the peaks.
    """
    keep = time_s >= start_s - 1e-12
    if keep.sum() < 2:
        return None
    t = time_s[keep]
    dt = float(np.median(np.diff(t)))
    error = position[keep] - reference[keep]
    out: dict[str, Any] = {
        "start_s": float(t[0]),
        "duration_s": float(t[-1] - t[0]),
        "windows_s": list(WINDOWS_S),
        "axes": {},
        "jitter": {},
    }
    for j, name in enumerate(axes):
        out["axes"][name] = axis_pointing(name, error[:, j], dt).as_dict()
        if name in rotations:
            _, _, peaks = psd_peaks(error[:, j], dt, mode_hz)
            out["jitter"][name] = peaks
    return out


ROTATIONS: Final = ("theta", "rx", "ry", "rz")  # the axes that are attitudes (rad), by the kinds' axis names


def run_pointing(scenario: Any, traj: Any, stability: Any = None) -> dict[str, Any] | None:
    """The pointing block of a run (``pointing`` after the reference ends; the peaks named
    against the closed-loop modes of ``stability``, a ``StabilityResult``); None for a run
    that diverged or ends with its reference."""
    if traj.diverged:
        return None
    modes: list[float] = []
    if stability is not None:
        z = np.asarray(stability.eigenvalues)
        live = z[(np.abs(z) > 1e-12) & (z.imag > 0)]
        modes = sorted(float(f) for f in np.angle(live) / (2 * np.pi * stability.period_s))
    axes = tuple(scenario.plant_kind.axes)
    rotations = tuple(a for a in axes if a in ROTATIONS)
    return pointing(
        traj.time_s, traj.position, traj.reference, axes, start_s=scenario.reference.end_s,
        rotations=rotations, mode_hz=modes,
    )  # fmt: skip


SUMMARY_KEYS: Final = (
    "pointing_ape_m",
    "pointing_ape_rad",
    "pointing_rpe_1s_m",
    "pointing_rpe_1s_rad",
    "jitter_peak_hz",
)


def pointing_summary(block: dict[str, Any] | None) -> dict[str, float | None]:
    """A pointing block in a few numbers, for a sweep's row and a compare table: the worst
    APE and 1 s RPE over the translation axes (m) and over the attitude axes (rad), and the
    frequency of the strongest jitter peak of any attitude axis (Hz); None where the run has
    no such axis, no such window or no block (it diverged, or ended with its reference)."""
    out: dict[str, float | None] = dict.fromkeys(SUMMARY_KEYS)
    if block is None:
        return out
    for unit, pick in (("m", lambda a: a not in ROTATIONS), ("rad", lambda a: a in ROTATIONS)):
        axes = [v for a, v in block["axes"].items() if pick(a)]
        if axes:
            out[f"pointing_ape_{unit}"] = max(v["ape"] for v in axes)
            rpe = [v["rpe"].get("1s") for v in axes if v["rpe"].get("1s") is not None]
            out[f"pointing_rpe_1s_{unit}"] = max(rpe) if rpe else None
    peaks = [p for found in block.get("jitter", {}).values() for p in found]
    if peaks:
        out["jitter_peak_hz"] = max(peaks, key=lambda p: p["psd"])["frequency_hz"]
    return out


def pointing_lines(block: dict[str, Any] | None) -> list[str]:
    """The run table's lines: APE and the worst RPE per axis, the jitter peaks."""
    if not block:
        return []
    windows = "/".join(f"{w:g}" for w in block["windows_s"])
    lines = [f"  pointing after the manoeuvre ({block['duration_s']:.3g} s, ECSS): APE, RPE over {windows} s"]
    for axis, p in block["axes"].items():
        unit, scale = ("mrad", 1e3) if axis in ROTATIONS else ("mm", 1e3)
        rpe = " / ".join("-" if v is None else f"{v * scale:.3g}" for v in p["rpe"].values())
        lines.append(f"    {axis:<6} APE {p['ape'] * scale:.3g} {unit}   RPE {rpe} {unit}")
    for axis, peaks in block["jitter"].items():
        named = ", ".join(
            f"{k['frequency_hz']:.3g} Hz" + ("" if k["mode_hz"] is None else f" (mode {k['mode_hz']:.3g} Hz)")
            for k in peaks
        )
        lines.append(f"    jitter {axis}: peaks at {named or 'none'}")
    return lines
