"""The paper's claim about continuous systems (end of Sec. 2.3), as a convergence: one beam of
fixed physical properties cut into 4, 8 and 16 segments (``tools/continuum.py``, which also
flies 2 to 64 for docs/continuum.md) gives WBC the same settling, residual and decay."""

from __future__ import annotations

import sys

import pytest
from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))
import continuum  # noqa: E402


@pytest.mark.slow  # three flights of 20 s on the implicit integrator and their analyses, ~10 s
def test_wbc_on_a_beam_converges_as_its_segments_approach_the_continuum() -> None:
    """Settling within the README's convergence rule (0.5 %) of the finest model's, the
    residual vibration within 0.05 mm (a quarter of itself: the coarse model's second mode
    rings a little longer), the slowest decay within 1e-3 of itself: the lumped model of a
    few segments already predicts what WBC does on the continuum."""
    rows = [continuum.measure(n) for n in (4, 8, 16)]
    finest = rows[-1]
    assert all(r["engine"] == rows[0]["engine"] for r in rows)
    for r in rows:
        assert r["settling_time_s"] is not None, r
        assert abs(r["settling_time_s"] - finest["settling_time_s"]) <= 0.005 * finest["settling_time_s"], r
        assert abs(r["residual_m"] - finest["residual_m"]) <= 5e-5, r
        assert r["max_growth_rate_per_s"] < 0.0, r  # it decays
        assert abs(r["max_growth_rate_per_s"] - finest["max_growth_rate_per_s"]) <= 1e-3 * abs(
            finest["max_growth_rate_per_s"]
        ), r
