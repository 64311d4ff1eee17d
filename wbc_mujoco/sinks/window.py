"""What part of a run to show, at what rate to keep it, in which units.

* The manoeuvre window: from t = 0 until WINDOW_MARGIN times the later of the reference's
  end and the 2 % settling time of the furthest point (bus, tips, attitude) — the part of
  a run a reader wants first; the recording opens its plots on it and keeps it at full
  rate, the figures cut their time axis there (and say so).
* Envelope decimation of the quiet tail after the window: each bin of ``bin_len`` samples
  keeps its smallest and its largest sample, so peaks and envelopes stay exact while the
  sample count drops by bin_len / 2.
* Units by magnitude: metres as m, mm or um and radians as rad or mrad, so that a
  displacement of 2 mm is not drawn as 0.002 m nor a 1 rad slew as 1000 mrad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np

from wbc_mujoco.plants import plant_kind
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["WINDOW_MARGIN", "Window", "envelope_rows", "manoeuvre_window", "reference_end_s", "unit_for"]

WINDOW_MARGIN: Final = 1.5
POINTS: Final = ("bus", "tip_left", "tip_right")
_SCALES: Final = {
    "m": ((0.1, 1.0, "m"), (1e-4, 1e3, "mm"), (0.0, 1e6, "µm")),
    "rad": ((0.2, 1.0, "rad"), (0.0, 1e3, "mrad")),
}


@dataclass(frozen=True)
class Window:
    """The manoeuvre window of a run (s).

    Attributes:
        reference_end_s: when the reference stops moving.
        settled_s: the latest 2 % settling time of the bus, the tips and the attitude
            (None: something had not settled by the end, or the run diverged).
        end_s: the end of the window.
        run_end_s: the last sample time.
    """

    reference_end_s: float
    settled_s: float | None
    end_s: float
    run_end_s: float

    @property
    def cut(self) -> bool:
        """Whether the window ends before the run does."""
        return self.end_s < self.run_end_s


def reference_end_s(time_s: np.ndarray, reference: np.ndarray) -> float:
    """The first sample time from which the reference holds its final value (s)."""
    ref = reference.reshape(len(time_s), -1)
    moving = np.flatnonzero(np.any(ref != ref[-1], axis=1))
    return float(time_s[min(moving[-1] + 1, len(time_s) - 1)]) if moving.size else float(time_s[0])


def _settled_s(traj: Trajectory) -> float | None:
    """The run's settling time (``analysis/settling.py``: the bus, the tips and, in a slew, the attitude)."""
    return plant_kind(traj.meta["kind"]).metrics(traj).settling_time_s


def manoeuvre_window(traj: Trajectory, margin: float = WINDOW_MARGIN) -> Window:
    """The window of a spacecraft run; a diverged or unsettled run is shown whole."""
    t = traj.time_s
    run_end = float(t[-1])
    ref_end = reference_end_s(t, traj.reference)
    if traj.diverged_at_s is not None or len(t) < 2:
        return Window(ref_end, None, max(run_end, traj.diverged_at_s or 0.0), run_end)
    settled = _settled_s(traj)
    if settled is None:
        return Window(ref_end, None, run_end, run_end)
    end = min(run_end, max(margin * max(ref_end, settled), float(t[1])))
    return Window(ref_end, settled, end, run_end)


def envelope_rows(values: np.ndarray, start: int, bin_len: int, head: np.ndarray) -> np.ndarray:
    """Sample indices that keep ``head`` and, after ``start``, each bin's extremes.

    Args:
        values: (N,) or (N, k) samples (the extremes of every column are kept).
        start: first index of the decimated tail (N: no tail).
        bin_len: samples per bin (>= 1; 1 or 2 keep everything).
        head: indices kept before start (already decimated as the caller wants).

    Returns:
        Sorted unique indices, always including the last sample.
    """
    n = len(values)
    rows = [head[head < start]]
    if start < n:
        tail = values[start:].reshape(n - start, -1)
        if bin_len <= 2:
            rows.append(np.arange(start, n))
        else:
            nbins = math.ceil(len(tail) / bin_len)
            pad = nbins * bin_len - len(tail)
            padded = np.concatenate([tail, np.repeat(tail[-1:], pad, axis=0)]) if pad else tail
            binned = padded.reshape(nbins, bin_len, -1)
            base = start + bin_len * np.arange(nbins)[:, None]
            for pick in (np.argmin, np.argmax):
                rows.append(np.minimum(base + pick(binned, axis=1), n - 1).ravel())
            rows.append(np.array([start]))
    rows.append(np.array([n - 1]))
    return np.unique(np.concatenate(rows).astype(int))


def unit_for(peak: float, unit: str) -> tuple[float, str]:
    """(factor, unit) that draws values of magnitude up to peak readably: value * factor in unit.

    ``unit`` is ``m`` or ``rad``; anything else is returned as it is (factor 1).
    """
    if not (math.isfinite(peak) and peak):
        return 1.0, unit
    for threshold, factor, name in _SCALES.get(unit, ()):
        if abs(peak) >= threshold:
            return factor, name
    return 1.0, unit
