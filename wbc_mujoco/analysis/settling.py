"""Settling, defined once for the manoeuvre (``docs/settling_and_verdicts.md``).

The band is a fraction of the manoeuvre's size, not of each point's own move:

* translation: ``SETTLING_FRACTION`` (2 %) of the largest move of any tracked point of the
  spacecraft (bus, tips; a chain's actuator and masses) from its start to its target, the
  same band for every point: a slew that nearly cancels one tip's move does not shrink that
  tip's band to nothing, and the bus of a pure slew must stay within 2 % of the tips' move;
* attitude: 2 % of the attitude's own move (the slew angle from the start to the final
  reference); an attitude that is not commanded to move has no band and no settling time
  (its error is reported as the final and peak attitude error). The chain has no attitude.

A signal has settled at t_s, the first sample time after which its error stays inside the
band to the end of the run, only if it stayed there for at least the dwell

    dwell = max(MIN_DWELL_S, DWELL_FRACTION x horizon)

before the horizon ends; otherwise it is "not settled within the horizon" (None). The
dwell is the evidence that it stays: a point that enters the band in the run's last tenth
(``DWELL_FRACTION``) may be a ringing that merely crosses zero there, and a 120 s run that
"settles" at 119.6 s has said nothing. One second (``MIN_DWELL_S``) is the floor for short
runs. On every shipped scenario the dwell lasts at least 1.7 periods of the plant's slowest
flexible mode (``sanity.natural_frequencies``: the spacecraft's above 1.7 Hz against 1 s or
more; the chains' 0.31-0.50 Hz against 6-12 s), so a ringing of the structure cannot cross
the band inside it unseen. The user's horizon is their statement of the time scale they
care about, so the dwell scales with it; a horizon shorter than the settling the analysis
predicts is warned about before the run (``sanity.settling_warning``).

The run's settling time is the latest settling time over every tracked point and, where it
moves, the attitude; None if any of them has not settled within the horizon (or the
manoeuvre moves nothing).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

__all__ = [
    "DWELL_FRACTION",
    "MIN_DWELL_S",
    "SETTLING_FRACTION",
    "Settling",
    "band_of",
    "dwell_s",
    "run_settling",
    "settling_time",
]

SETTLING_FRACTION: Final = 0.02  # the band: 2 % of the manoeuvre's size
MIN_DWELL_S: Final = 1.0  # the shortest dwell inside the band that counts as settled
DWELL_FRACTION: Final = 0.1  # the dwell as a fraction of the horizon
TIME_TOL_S: Final = 1e-9  # sample times are sums of steps: equal to round-off


def dwell_s(horizon_s: float) -> float:
    """The time a signal must stay inside its band before the end: max(1 s, 10 % of the horizon)."""
    return max(MIN_DWELL_S, DWELL_FRACTION * horizon_s)


def band_of(moves: Iterable[float]) -> float:
    """2 % of the largest of the moves (0 if there is none, or nothing moves)."""
    return SETTLING_FRACTION * max((abs(float(m)) for m in moves), default=0.0)


def settling_time(time_s: np.ndarray, error: np.ndarray, band: float, dwell: float | None = None) -> float | None:
    """The first sample time after which ``error <= band`` holds to the end, if that leaves at
    least ``dwell`` (default ``dwell_s`` of the run's span) before the end; else None (and
    None for a band <= 0).

    Args:
        time_s: (N,) sample times (s), increasing.
        error: (N,) the distance from the target (m or rad, >= 0).
        band: the band (same unit as error).
        dwell: the dwell (s).
    """
    if band <= 0 or error[-1] > band:
        return None
    outside = np.flatnonzero(error > band)
    entered = float(time_s[0]) if outside.size == 0 else float(time_s[outside[-1] + 1])
    needed = dwell_s(float(time_s[-1] - time_s[0])) if dwell is None else dwell
    return entered if float(time_s[-1]) - entered >= needed - TIME_TOL_S else None


@dataclass(frozen=True)
class Settling:
    """The run's settling against the manoeuvre's bands.

    Attributes:
        time_s: the run's settling time (s), None if not settled within the horizon.
        band_m: the translation band, 2 % of the largest move (m; 0: nothing moves).
        band_rad: the attitude band, 2 % of the slew (rad); None without an attitude move.
        dwell_s: the time the signals had to stay inside before the end (s).
        horizon_s: the span of the run (s).
    """

    time_s: float | None
    band_m: float
    band_rad: float | None
    dwell_s: float
    horizon_s: float

    @property
    def settled(self) -> bool:
        return self.time_s is not None

    def as_dict(self) -> dict[str, Any]:
        """Flat keys of the metrics' JSON (beside the points' own blocks)."""
        return {
            "settling_time_s": self.time_s,
            "settled": self.settled,
            "settling_band_m": self.band_m,
            "settling_band_rad": self.band_rad,
            "settling_dwell_s": self.dwell_s,
            "settling_horizon_s": self.horizon_s,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Settling:
        """The inverse of ``as_dict`` (from a metrics JSON)."""
        return cls(
            d["settling_time_s"],
            d["settling_band_m"],
            d["settling_band_rad"],
            d["settling_dwell_s"],
            d["settling_horizon_s"],
        )

    def line(self, what: str) -> str:
        """The table's settling line: '  settled (what within 2 % of ...; held >= 4 s) at 3.2 s'."""
        bands = f"{what} within {self.band_m * 1e3:.3g} mm (2 % of the largest move)"
        if self.band_rad is not None:
            bands += f", attitude within {self.band_rad * 1e3:.3g} mrad (2 % of the slew)"
        held = f"held >= {self.dwell_s:.3g} s"
        if self.time_s is None:
            return f"  not settled within {self.horizon_s:g} s ({bands}, {held})"
        return f"  settled at {self.time_s:.3f} s ({bands}, {held})"


def run_settling(
    times: Sequence[float | None], *, band_m: float, band_rad: float | None, time_s: np.ndarray
) -> Settling:
    """The run's settling from the settling times of every tracked signal (the points, and the
    attitude where it moves): their latest, None if one has not settled or none is given."""
    horizon = float(time_s[-1] - time_s[0])
    latest = None if not times or any(t is None for t in times) else max(times)  # type: ignore[type-var]
    return Settling(latest, band_m, band_rad, dwell_s(horizon), horizon)  # type: ignore[arg-type]
