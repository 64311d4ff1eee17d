"""The blueprint of a six-DOF recording (rerun-sdk 0.46): the planar kind's
(``sinks/rerun_blueprint.py``): the 3-D scene beside tabs of plots on the manoeuvre window
and a "whole run" tab, at most six plots a tab, titles short with the quantity and unit
first; the eye framing the run's nodes; plots of round-off floored (``FLOOR_M``)."""

from __future__ import annotations

import math
from typing import Final

import numpy as np
import rerun.blueprint as rrb

from wbc_mujoco.sinks import rerun_blueprint as bp
from wbc_mujoco.sinks.recording import TIMELINE

__all__ = ["FLOOR_M", "LOOPS", "ROUND_OFF_M", "blueprint3d"]

LOOPS: Final = ("x", "y", "z", "rx", "ry", "rz")
ROUND_OFF_M: Final = 1e-9  # figures.RESOLUTION's: a whole run's motion below this is round-off
FLOOR_M: Final = 1e-3  # such a plot's axis: +-1 mm, the line flat on 0 with readable ticks
EYE_DIRECTION: Final = np.array([1.5, -2.4, 1.3])  # from the look target: ahead, to the right, above


def _plots_tab(name: str, *plots: rrb.TimeSeriesView) -> rrb.Grid:
    return rrb.Grid(*plots, grid_columns=2, name=name)


def _eye(bounds: tuple[np.ndarray, np.ndarray] | None) -> rrb.EyeControls3D:
    """An eye looking at the centre of bounds (lo, hi corners of every node over the run)
    from EYE_DIRECTION, far enough that the sphere holding them fits the vertical field of
    view (None: at the origin, as before any run). The origin alone left half of a long
    truss out of the picture (seen in the browser on fig09_3d)."""
    if bounds is None:
        return rrb.EyeControls3D(position=EYE_DIRECTION.tolist(), look_target=(0.0, 0.0, 0.0), eye_up=(0.0, 0.0, 1.0))
    lo, hi = (np.asarray(b, dtype=float) for b in bounds)
    centre, radius = (lo + hi) / 2, max(float(np.linalg.norm(hi - lo)) / 2, 0.1)
    distance = bp.FRAME_MARGIN * radius / math.sin(bp.FOV_Y_RAD / 2)
    position = centre + distance * EYE_DIRECTION / np.linalg.norm(EYE_DIRECTION)
    return rrb.EyeControls3D(position=position.tolist(), look_target=centre.tolist(), eye_up=(0.0, 0.0, 1.0))


def blueprint3d(
    window_end_s: float | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    flat: set[str] = frozenset(),  # type: ignore[assignment]
    hardware_kinds: tuple[bool, bool] = (False, False),
    run_end_s: float | None = None,
) -> rrb.Blueprint:
    """The 3-D scene beside tabs of plots, like the planar kind's (``sinks/rerun_blueprint.py``):
    displacements and attitude, loads, waves and energy on the manoeuvre window (0..window_end_s;
    None: the whole run), and a "whole run" tab; at most ``MAX_PLOTS_PER_TAB`` plots a tab, so
    that each is large enough for its title (at most ``TITLE_MAX`` characters, the quantity
    and its unit first) and its legend."""
    w = window_end_s

    def floored(origin: str) -> tuple[float, float] | None:
        return (-FLOOR_M, FLOOR_M) if origin in flat else None

    displacements = _plots_tab(
        "displacements",
        *(
            bp.time_plot(f"{a} (m): bus, tips, ref", o, w, y_range=floored(o))
            for a, o in ((a, f"plots/displacement/{a}") for a in "xyz")
        ),
        bp.time_plot("attitude (rad): r, error", "plots/attitude", w),
        bp.time_plot("deflection (m): tips", "plots/deflection", w, y_range=floored("plots/deflection")),
    )
    loads = _plots_tab(
        "loads",
        bp.time_plot("f_c (N): input force", "plots/force", w),
        bp.time_plot("M_c (N m): input torque", "plots/torque", w),
        bp.time_plot("f_0 (N): interface", "plots/interface", w),
        bp.time_plot("M_0 (N m): interface", "plots/interface_moment", w),
    )
    waves = _plots_tab(
        "waves and energy",
        *(
            bp.time_plot(title, "plots/waves", w, contents=[f"plots/waves/{loop}/**" for loop in loops])
            for title, loops in (("waves x, y, z (m)", LOOPS[:3]), ("waves rx, ry, rz (rad)", LOOPS[3:]))
        ),
        bp.time_plot("energy (J)", "plots/energy", w),
    )
    whole = _plots_tab(
        bp.WHOLE_RUN,
        *(
            bp.time_plot(f"{a} (m): bus, tips, ref", o, run_end_s, y_range=floored(o))
            for a, o in ((a, f"plots/displacement/{a}") for a in "xyz")
        ),
        bp.time_plot("attitude (rad): r, error", "plots/attitude", run_end_s),
        bp.time_plot("f_c (N): input force", "plots/force", run_end_s),
        bp.time_plot("energy (J)", "plots/energy", run_end_s),
    )
    eye = _eye(bounds)
    hardware = bp.actuators_tab(w, *hardware_kinds) if w is not None else None
    tabs = [displacements, loads, waves] + ([hardware] if hardware is not None else [])
    tabs += [whole] if w is not None else []
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="spacecraft", origin="world", eye_controls=eye),
            rrb.Tabs(*tabs, active_tab=0, name="plots"),
            column_shares=[1, 1],
        ),
        bp.time_panel(w) if w is not None else rrb.TimePanel(timeline=TIMELINE, state="collapsed"),
        collapse_panels=True,  # the 3-D scene needs the room; the side panels open on a click
    )
