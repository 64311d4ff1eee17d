"""The figure of ``wbc-mujoco stability --plot``: per loop (one column each) the Bode
magnitude and phase of the return ratio L (the loop broken at its command, the others
closed) and its Nichols chart, the margins marked. Matplotlib's object API on the Agg
canvas (no display), written atomically."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Final

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc_mujoco.io import atomic_write

__all__ = ["write_margins_figure"]

DPI: Final = 100


def write_margins_figure(
    title: str,
    responses: dict[str, tuple[np.ndarray, np.ndarray]],
    margins: dict[str, dict[str, Any]],
    path: str | Path,
) -> Path:
    """Draw each loop's (Hz, L) with its margins (``LoopMargins.as_dict``) to a PNG at path."""
    n = len(responses)
    fig = Figure(figsize=(3.4 * n, 8.4), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, n, squeeze=False)
    for col, (loop, (hz, L)) in enumerate(responses.items()):
        m = margins[loop]
        gain_db = 20 * np.log10(np.maximum(np.abs(L), 1e-300))
        phase = np.degrees(np.unwrap(np.angle(L)))
        mag, ph, nic = axes[0, col], axes[1, col], axes[2, col]
        mag.semilogx(hz, gain_db, lw=1, color="C0")
        mag.axhline(0.0, color="0.4", lw=0.8, ls=":")
        ph.semilogx(hz, phase, lw=1, color="C0")
        for k in range(int(np.floor(phase.min() / 360)), int(np.ceil(phase.max() / 360)) + 1):
            ph.axhline(360 * k - 180, color="0.4", lw=0.8, ls=":")
        wrapped = (np.degrees(np.angle(L)) + 360.0) % 360.0 - 360.0  # -360 .. 0
        nic.plot(wrapped, gain_db, ".", ms=1, color="C0")
        nic.plot([-180], [0], "r+", ms=10)
        if m.get("gain_hz") is not None:
            mag.axvline(m["gain_hz"], color="C3", lw=1, label=f"GM {m['gain_db']:.1f} dB")
        if m.get("crossover_hz") is not None:
            ph.axvline(m["crossover_hz"], color="C2", lw=1, label=f"PM {m['phase_deg']:.1f} deg")
        if m.get("delay_hz") is not None:
            mag.axvline(m["delay_hz"], color="C1", lw=1, ls="--", label=f"DM {m['delay_s'] * 1e3:.3g} ms")
        for f in m.get("phase_stabilised_hz", []):
            mag.axvline(f, color="C4", lw=0.5, alpha=0.5)
        mag.set_title(f"{loop}: sensitivity peak {m['modulus_db']:.2f} dB", fontsize=9)
        mag.set_ylabel("|L| [dB]")
        ph.set_ylabel("arg L [deg]")
        ph.set_xlabel("frequency [Hz]")
        nic.set_xlabel("arg L [deg] (wrapped)")
        nic.set_ylabel("|L| [dB]")
        nic.set_ylim(-40, 40)
        for ax in (mag, ph, nic):
            ax.grid(True, which="both", lw=0.3)
        for ax in (mag, ph):
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, loc="best")
    fig.suptitle(f"{title}: Bode (top two) and Nichols (bottom) of each loop; flexible modes in purple", fontsize=9)
    return atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=DPI))
