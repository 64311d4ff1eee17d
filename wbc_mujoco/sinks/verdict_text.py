"""The verdict a user cannot miss: one line, the last of ``wbc-mujoco run`` and ``stability``.

    verdict: stable
    verdict: marginal — not damped by the controller (4.49 Hz, bus cannot see it)
    verdict: marginal (0.5 Hz within its error of |z| = 1)
    verdict: UNSTABLE (+0.0217 1/s at 0.91 Hz, theta loop: left 40 %, right 40 %, bus 21 % ...)
    verdict: DIVERGED at t = 3.2 s (bus x = 1003 beyond the divergence limit [bus_x])
    verdict: not analysed (no linear form: the controller has none, or a sensor samples or delays on its own)

"marginal — not damped by the controller" is said exactly where every marginal mode is one
the bus does not see (``verdict.py``'s ``bus_sees``): the controller can neither damp nor
excite it, and only the structure's own damping can. The loop of an unstable mode is named
by the bus coordinate with the largest share of its energy (``analysis/participation.py``).
Everything here reads the JSON summary's dicts, so a summary read back prints the same.
"""

from __future__ import annotations

from typing import Any, Final

from wbc_mujoco.analysis.participation import Participation, group_of
from wbc_mujoco.analysis.verdict import MARGINAL, UNSTABLE

__all__ = ["TRANSIENT_NOTE", "described_mode", "is_unstable", "loop_of", "mode_text", "verdict_line"]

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


def _hz(values: list[float]) -> str:
    """'4.49 Hz', '4.49, 5.1 Hz' or, beyond three, '16 modes, 45.2-75.6 Hz'."""
    values = sorted(values)
    if len(values) > 3:
        return f"{len(values)} modes, {values[0]:.3g}-{values[-1]:.3g} Hz"
    return ", ".join(f"{f:.3g}" for f in values) + " Hz"


def verdict_line(
    stability: dict[str, Any] | None, modes: list[dict[str, Any]] | None = None, run: dict[str, Any] | None = None
) -> str:
    """The one-line verdict (module docstring) from the summary's ``stability``, ``modes``, ``run``."""
    if run is not None and run.get("diverged"):
        cause = run.get("divergence_reason") or "diverged"
        quantity = f" [{run['divergence_quantity']}]" if run.get("divergence_quantity") else ""
        return f"verdict: DIVERGED at t = {run['diverged_at_s']:.4g} s ({cause}{quantity})"
    if stability is None:
        return f"verdict: not analysed ({NOT_ANALYSED})"
    if is_unstable(stability):
        top = stability["least_damped"][0]
        described = described_mode(top, modes)
        p = _participation(described)
        where = ""
        if p is not None:
            loop = loop_of(p)
            where = f", {loop + ': ' if loop else ''}{p.text()}"
        return f"verdict: UNSTABLE ({top['growth_rate_per_s']:+.3g} 1/s at {top['frequency_hz']:.3g} Hz{where})"
    if stability.get("verdict") == MARGINAL:
        marginal = stability.get("marginal") or []
        unseen = [m["frequency_hz"] for m in marginal if m.get("bus_sees") is False]
        if marginal and len(unseen) == len(marginal):
            it = "it" if len(unseen) == 1 else "them"
            return f"verdict: marginal — not damped by the controller ({_hz(unseen)}, bus cannot see {it})"
        seen = [m["frequency_hz"] for m in marginal if m.get("bus_sees") is not False]
        extra = f"; {len(unseen)} more the bus cannot see" if unseen else ""
        return f"verdict: marginal ({_hz(seen)} within the analysis's error of |z| = 1{extra})"
    return "verdict: stable"
