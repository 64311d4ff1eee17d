"""The margins of each loop as terminal lines (from their JSON form, ``LoopMargins.as_dict``)."""

from __future__ import annotations

from typing import Any

__all__ = ["margin_lines", "worst_text"]


def _db(value: float | None, hz: float | None) -> str:
    return "none" if value is None else f"{value:+.1f} dB at {hz:.3g} Hz"


def _phase(value: float | None, hz: float | None) -> str:
    return "none (no crossover)" if value is None else f"{value:.1f} deg at {hz:.3g} Hz"


def _ms(value: float | None) -> str:
    return "none" if value is None else f"{value * 1e3:.3g} ms"


def margin_lines(margins: dict[str, dict[str, Any]]) -> list[str]:
    """Two lines per loop: its margins, then its phase-stabilised flexible modes."""
    lines = ["  margins per loop (broken at its command, the others closed; discrete, with the delays):"]
    for loop, m in margins.items():
        lower = "" if m.get("lower_gain_db") is None else f", lower {_db(m['lower_gain_db'], m['lower_gain_hz'])}"
        phase_text = _phase(m["phase_deg"], m["crossover_hz"])
        lines.append(
            f"    {loop:<6} gain {_db(m['gain_db'], m['gain_hz'])}{lower}   phase {phase_text}"
            f"   delay {_ms(m['delay_s'])}   sensitivity peak {m['modulus_db']:.2f} dB"
            + ("" if m.get("stable", True) else "   (the closed loop is UNSTABLE: the margins do not hold)")
        )
        phase = m.get("phase_stabilised_hz", [])
        n_gain = sum(1 for mode in m.get("modes", []) if mode["stabilised"] == "gain")
        listed = ", ".join(f"{f:.3g}" for f in phase[:8]) + (" ..." if len(phase) > 8 else "")
        lines.append(
            f"           flexible modes: {len(phase)} phase-stabilised"
            + (f" ({listed} Hz)" if phase else "")
            + f", {n_gain} gain-stabilised"
        )
    return lines


def worst_text(worst: dict[str, Any] | None) -> str:
    """One cell: the smallest gain, phase and delay margins and the largest sensitivity peak."""
    if not worst:
        return "-"
    gain = "-" if worst.get("gain_db") is None else f"{worst['gain_db']:.1f}"
    phase = "-" if worst.get("phase_deg") is None else f"{worst['phase_deg']:.0f}"
    delay = "-" if worst.get("delay_s") is None else f"{worst['delay_s'] * 1e3:.3g}"
    modulus = "-" if worst.get("modulus_db") is None else f"{worst['modulus_db']:.1f}"
    return f"{gain} dB / {phase} deg / {delay} ms / {modulus} dB"
