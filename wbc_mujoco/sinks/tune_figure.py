"""The figure of ``wbc-mujoco tune``: the largest growth rate against each gain's factor.

One panel per loop, the factor on the scenario's gain on a log axis, the growth rate on a
symmetric-log axis (it spans 1e-6 to 1 1/s): the curve with the other gains as the
scenario has them, and the curve with the other gains at the suggestion (where one loop is
unstable at the scenario's gains, the first curve is unstable everywhere: the second shows
the loop's own limits); the bisected limits are marked, and the suggested factor. Drawn with
Matplotlib's object API on the Agg canvas (no display), written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Final

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S
from wbc_mujoco.io import atomic_write

__all__ = ["write_tune_figure"]

DPI: Final = 110
LINEAR_BELOW: Final = 1e-4  # 1/s: the symlog axis is linear within +-this


def write_tune_figure(result: dict[str, Any], path: str | Path) -> Path:
    """Draw ``tune``'s JSON result (its ``loops`` and ``suggestion``) to a PNG at path."""
    loops = result["loops"]
    fig = Figure(figsize=(4.2 * len(loops), 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(loops), squeeze=False)[0]
    suggested = (result.get("suggestion") or {}).get("factors", {})
    second = {c["gain"]: c for c in result.get("loops_at_suggestion", [])}
    for ax, loop in zip(axes, loops, strict=True):
        factors = [p[0] for p in loop["points"]]
        growth = [p[1] for p in loop["points"]]
        ax.plot(factors, growth, "o-", ms=3, lw=1, color="C0", label="others as the scenario's")
        if loop["gain"] in second and loop["gain"] in suggested:
            at = suggested[loop["gain"]]
            pts = second[loop["gain"]]["points"]
            ax.plot(
                [p[0] * at for p in pts], [p[1] for p in pts], "s--", ms=2, lw=1, color="C2", label="others suggested"
            )
        ax.axhline(STABLE_TOL_PER_S, color="0.5", lw=0.8, ls=":")
        ax.axvline(1.0, color="0.3", lw=0.8, ls="--", label="scenario's gain")
        for key, colour in (("upper_factor", "C3"), ("lower_factor", "C3")):
            if loop.get(key) is not None:
                ax.axvline(loop[key], color=colour, lw=1.2, label="limit (bisected)" if key == "upper_factor" else None)
        if loop["gain"] in suggested:
            ax.axvline(suggested[loop["gain"]], color="C2", lw=1.2, label="suggested")
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=LINEAR_BELOW)
        ax.set_xlabel(f"factor on {loop['gain']} (1 = {loop['value']:.4g})")
        ax.set_ylabel("largest growth rate [1/s]")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(f"{result['scenario']}: gain margins (unstable above the dotted line)", fontsize=9)
    return atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=DPI))
