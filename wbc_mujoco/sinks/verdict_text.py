"""The verdict a user cannot miss: one line, the last of ``wbc-mujoco run`` and ``stability``.

    verdict: stable, settled at 3.22 s
    verdict: stable, not settled within 30 s (predicted 103 s)
    verdict: marginal, settled at 3.22 s — 26 undamped flexible modes (9.87-75.6 Hz) neither
             decay nor grow measurably: the bus can neither see nor damp 10 of them, the
             controller damps the other 16 too little to measure; the structure has no damping of its own
    verdict: UNSTABLE (+0.0217 1/s at 0.91 Hz, theta loop: left 40 %, right 40 %, bus 21 % ...)
    verdict: DIVERGED at t = 3.2 s (bus x = 1003 beyond the divergence limit [bus_x])
    verdict: not analysed (no linear form: the controller has none, or a sensor samples or delays on its own)

The word is the analysis's (``analysis/verdict.py``: stable, marginal, unstable); after it
the run's settling (``analysis/settling.py``: "settled at" or "not settled within" the
horizon, with the settling the analysis predicts, ln 50 / |sigma| of the least-damped mode
the controller damps, ``analysis/damped.py``); ``stability``, which runs nothing, has no
settling part. A marginal verdict says why in words: how many modes neither decay nor grow
measurably, how many of them the bus cannot see (``verdict.py``'s ``bus_sees``: the
controller can neither damp nor excite them) and how many the controller damps too little
to measure, "flexible" where every one of them lives off the bus (``participation.py``), and
"undamped ... the structure has no damping of its own" where the model has none
(``analysis.damped.structurally_damped``). The loop of an unstable mode is named by the bus
coordinate with the largest share of its energy (``analysis/participation.py``).
Everything here reads the JSON summary's dicts, so a summary read back prints the same.
"""

from __future__ import annotations

import math
from typing import Any, Final

from wbc_mujoco.analysis.damped import LOOP_SHARE
from wbc_mujoco.analysis.participation import Participation, group_of
from wbc_mujoco.analysis.verdict import MARGINAL, UNSTABLE, stability_word

__all__ = [
    "TRANSIENT_NOTE",
    "described_mode",
    "is_unsettled",
    "is_unstable",
    "loop_of",
    "marginal_reason",
    "mode_text",
    "settling_text",
    "verdict_line",
    "verdict_word",
]

TRANSIENT_NOTE: Final = "(the analysis says UNSTABLE: transient only)"
NOT_ANALYSED: Final = "no linear form: the controller has none, or a sensor samples or delays on its own"


def _participation(mode: dict[str, Any] | None) -> Participation | None:
    if mode is None or mode.get("participation") is None:
        return None
    return Participation(**mode["participation"])


def loop_of(p: Participation) -> str | None:
    """'theta loop' from the bus coordinate with the largest share (None: the bus has none)."""
    bus = [(share, name) for name, share in p.coordinates.items() if group_of(name) == p.bus_group]
    if not bus:
        return None
    name = max(bus)[1]
    axis = name.rsplit(":", 1)[1] if ":" in name else name.rsplit("_", 1)[-1]
    return f"{axis} loop"


def mode_text(mode: dict[str, Any]) -> str:
    """': left 40 %, right 40 %, bus 21 % (bus_theta 21 %); transverse' ('' without participation)."""
    p = _participation(mode)
    return "" if p is None else f": {p.text()}"


def described_mode(mode: dict[str, Any], described: list[dict[str, Any]] | None) -> dict[str, Any] | None:
    """The described mode (with participation) that is this mode (same frequency and growth)."""
    for d in described or []:
        if abs(d["frequency_hz"] - mode["frequency_hz"]) <= 1e-9 * max(1.0, mode["frequency_hz"]) and abs(
            d["growth_rate_per_s"] - mode["growth_rate_per_s"]
        ) <= 1e-12 + 1e-9 * abs(mode["growth_rate_per_s"]):
            return d
    return None


def is_unstable(stability: dict[str, Any] | None) -> bool:
    """The analysis calls the loop unstable (the three-way verdict where judged, else ``stable``)."""
    if stability is None:
        return False
    verdict = stability.get("verdict")
    return verdict == UNSTABLE if verdict is not None else not stability["stable"]


def verdict_word(stability: dict[str, Any] | None) -> str | None:
    """stable / marginal / unstable of an analysis's JSON (``verdict.stability_word``)."""
    if stability is None:
        return None
    return stability_word(stability.get("verdict"), stability.get("max_growth_rate_per_s"))


def is_unsettled(metrics: dict[str, Any] | None) -> bool:
    """A run that ran to its horizon and did not settle within it (a diverged run has no metrics)."""
    return metrics is not None and metrics.get("settling_time_s") is None


def _hz(values: list[float]) -> str:
    """'4.49 Hz', '4.49, 5.1 Hz' or, beyond three, '45.2-75.6 Hz'."""
    values = sorted(values)
    if len(values) > 3:
        return f"{values[0]:.3g}-{values[-1]:.3g} Hz"
    return ", ".join(f"{f:.3g}" for f in values) + " Hz"


def _flexible(marginal: list[dict[str, Any]], described: list[dict[str, Any]] | None) -> bool:
    """Every marginal mode lives off the bus: its described participation gives the bus under
    ``LOOP_SHARE`` of its energy (False where one is not described)."""
    for mode in marginal:
        p = _participation(described_mode(mode, described))
        if p is None or p.controller_state or p.bus_share >= LOOP_SHARE:
            return False
    return bool(marginal)


def marginal_reason(
    stability: dict[str, Any], modes: list[dict[str, Any]] | None = None, structurally_damped: bool | None = None
) -> str:
    """Why a loop is marginal, in words (the module docstring); '' for no marginal mode."""
    marginal = stability.get("marginal") or []
    if not marginal:
        return ""
    unseen = [m for m in marginal if m.get("bus_sees") is False]
    seen = len(marginal) - len(unseen)
    n = len(marginal)
    undamped = "undamped " if structurally_damped is False else ""
    flexible = "flexible " if _flexible(marginal, modes) else ""
    what = f"{n} {undamped}{flexible}mode{'s' if n > 1 else ''} ({_hz([m['frequency_hz'] for m in marginal])})"
    verb = "neither decays nor grows" if n == 1 else "neither decay nor grow"
    if seen == 0:
        why = f"the bus can neither see nor damp {'it' if n == 1 else 'them'}"
    elif not unseen:
        why = f"the controller damps {'it' if n == 1 else 'them'} too little to measure"
    else:
        why = (
            f"the bus can neither see nor damp {len(unseen)} of them, "
            f"the controller damps the other {seen} too little to measure"
        )
    text = f"{what} {verb} measurably: {why}"
    if structurally_damped is False:
        text += "; the structure has no damping of its own"
    return text


def settling_text(metrics: dict[str, Any] | None, run: dict[str, Any] | None, controlled: dict[str, Any] | None) -> str:
    """', settled at 3.22 s' / ', not settled within 30 s (predicted 103 s)' ('' without a run)."""
    if metrics is None or run is None:
        return ""
    settled = metrics.get("settling_time_s")
    if settled is not None:
        return f", settled at {settled:.2f} s"
    predicted = None if controlled is None else controlled.get("predicted_settling_s")
    shown = f" (predicted {predicted:.3g} s)" if predicted is not None and math.isfinite(predicted) else ""
    return f", not settled within {run['horizon_s']:g} s{shown}"


def verdict_line(
    stability: dict[str, Any] | None,
    modes: list[dict[str, Any]] | None = None,
    run: dict[str, Any] | None = None,
    *,
    metrics: dict[str, Any] | None = None,
    controlled: dict[str, Any] | None = None,
    structurally_damped: bool | None = None,
) -> str:
    """The one-line verdict (module docstring) from the summary's ``stability``, ``modes``,
    ``run``, ``metrics``, ``least_damped_controlled`` and ``structurally_damped``."""
    if run is not None and run.get("diverged"):
        cause = run.get("divergence_reason") or "diverged"
        quantity = f" [{run['divergence_quantity']}]" if run.get("divergence_quantity") else ""
        return f"verdict: DIVERGED at t = {run['diverged_at_s']:.4g} s ({cause}{quantity})"
    settling = settling_text(metrics, run, controlled)
    if stability is None:
        return f"verdict: not analysed ({NOT_ANALYSED}){settling}"
    if is_unstable(stability):
        top = stability["least_damped"][0]
        described = described_mode(top, modes)
        p = _participation(described)
        where = ""
        if p is not None:
            loop = loop_of(p)
            where = f", {loop + ': ' if loop else ''}{p.text()}"
        return f"verdict: UNSTABLE ({top['growth_rate_per_s']:+.3g} 1/s at {top['frequency_hz']:.3g} Hz{where})"
    word = verdict_word(stability)
    if word == MARGINAL:
        reason = marginal_reason(stability, modes, structurally_damped)
        return f"verdict: marginal{settling}" + (f" — {reason}" if reason else "")
    return f"verdict: {word}{settling}"
