"""The paper's claim about continuous systems (end of Sec. 2.3), as a convergence: one beam of
fixed physical properties cut into 4, 8 and 16 segments (``tools/continuum.py``, which also
flies 2 to 64 for docs/continuum.md) gives WBC the same settling, residual and decay; its
clamped modes approach Euler-Bernoulli's in frequency and effective mass; the paper's lattice
fitted to the beam's first mode gives the same settling."""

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
    lattice = continuum.measure(4, "lattice")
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
    # the lumped parameters matched to the dominant mode (Sec. 2.3): the settling, to the
    # README's convergence rule; not the residual (docs/continuum.md: the effective mass differs)
    assert abs(lattice["settling_time_s"] - finest["settling_time_s"]) <= 0.005 * finest["settling_time_s"], lattice
    assert lattice["bending"][0][0] == pytest.approx(continuum.beam_data()["first_bending_hz"], rel=1e-6)


def test_the_beams_clamped_modes_approach_euler_bernoulli() -> None:
    """First two bending modes of one strip (bus clamped) against the cantilever's closed forms:
    frequencies (beta_k L)^2 sqrt(EI / (rho A L^4)) / 2 pi and effective masses 4 sigma_k^2 /
    (beta_k L)^2 of its mass. A chain of rigid segments errs as 1 / n^2: doubling 16 -> 32
    segments divides every error by 3 to 5 (4 in the limit), and at 32 each is within 0.5 %
    (the 16-segment errors, 0.2 to 1.4 %, over 3)."""
    data = continuum.beam_data()
    exact = [
        (data["first_bending_hz"], continuum.EB_EFFECTIVE[0] * data["mass_kg"]),
        (
            data["first_bending_hz"] * (continuum.BETA2_L / continuum.BETA1_L) ** 2,
            continuum.EB_EFFECTIVE[1] * data["mass_kg"],
        ),
    ]
    errors = {}
    for n in (16, 32):
        modes = continuum.clamped_bending(continuum.beam_scenario(n))
        errors[n] = [
            abs(got / want - 1)
            for (f, _, m), (wf, wm) in zip(modes, exact, strict=True)
            for got, want in ((f, wf), (m, wm))
        ]
    for coarse, fine in zip(errors[16], errors[32], strict=True):
        assert 3.0 <= coarse / fine <= 5.0, errors
        assert fine <= 0.005, errors
