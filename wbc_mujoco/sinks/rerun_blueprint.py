"""The blueprint a spacecraft recording opens on (rerun-sdk 0.46).

The scene on the left: a 3-D view of the plane z = 0 from +z, y up, framed on the paths,
with a grid; on the right three tabs of four plots each (two by two), grouped like the
paper's figures: displacements (x, y, theta, the tips' deflection), forces and torque
(f_c, M_c, f_0, M_0), waves and energy. Every plot title starts with the quantity and its
unit. The plots open on the manoeuvre window (``TimeAxis``
``view_range``; a double click returns to it), the fourth tab, "whole run", shows the same
quantities over the whole run; the time panel, collapsed to its play bar, selects the same window, and
playback loops over it. The blueprint, selection and streams panels start collapsed. A
reaction wheel's speed and momentum have a plot each (different units, different axes).
The six-DOF kind builds its tabs from ``time_plot`` and ``time_panel`` too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.blueprint.archetypes import EyeControls3D, LineGrid3D
from rerun.blueprint.components import Corner2D, LinkAxis

__all__ = [
    "MAX_PLOTS_PER_TAB",
    "Layout",
    "actuators_tab",
    "blueprint",
    "eye_distance",
    "tick_end",
    "time_panel",
    "time_plot",
]

TIMELINE: Final = "sim_time"
FOV_Y_RAD: Final = math.radians(55.0)  # the 0.46 viewer's vertical field of view (measured on its screenshots)
SCENE_ASPECT: Final = 0.8  # width / height of the scene view at the default 2 : 3 split
FRAME_MARGIN: Final = 1.3
WHOLE_RUN: Final = "whole run"
LABEL_ROOM: Final = 0.25  # of a decade past its last label: 0.15 still half-cut "+50s" (0..51.5 s, 435 px)
TICKS_PER_DECADE: Final = 6  # labelled 1-s ticks fit a ~400 px plot up to 0..6 s (10 s, 100 s: alike)
MAX_PLOTS_PER_TAB: Final = 6  # more, and each plot is too small for its title and legend
WHEEL_PLOTS: Final = (("wheel speed (rad/s)", "plots/wheel/speed"), ("wheel momentum (N m s)", "plots/wheel/momentum"))


@dataclass(frozen=True)
class Layout:
    """What the blueprint needs to know about the run.

    Attributes:
        window_end_s: the end of the manoeuvre window (plots open on 0..this).
        centre: (2,) centre of the scene's bounds (m).
        half_extent: (2,) half width and height of the scene's bounds (m).
        grid_m: spacing of the scene's grid (m).
        units: plot title units by group: ``theta``, ``deflection``.
        rising: per axis x, y, theta: whether its reference ends above where it starts
            (the legend then goes to the bottom right, off the rise).
        run_end_s: the last sample's time: the "whole run" tab opens on 0..this. Left to
            the viewer, a 0..80 s wheel run's tab opened on -15..45 s.
    """

    window_end_s: float
    centre: tuple[float, float]
    half_extent: tuple[float, float]
    grid_m: float
    units: dict[str, str]
    rising: tuple[bool, bool, bool]
    run_end_s: float | None = None  # the whole run's end (None: the viewer fits the whole-run tab)


def eye_distance(half_extent: tuple[float, float], aspect: float = SCENE_ASPECT) -> float:
    """Height above z = 0 (m) from which the vertical field of view holds the whole extent."""
    half_h = max(half_extent[1], half_extent[0] / aspect)
    return FRAME_MARGIN * half_h / math.tan(FOV_Y_RAD / 2)


def tick_end(end_s: float) -> float:
    """Where a time axis showing 0..end_s should end so that it has labelled ticks.

    The 0.46 viewer labels a time axis at powers of ten only (1 s, 10 s, ...), and a label
    only where they are at least ~60 px apart: a ~400 px plot of 0..8 s showed nothing but
    "+0s" (seen in the browser on fig09_thrusters). A span of more than six of its decade
    is widened to just past the next decade (0..8 s -> 0..10.4 s: "+0s" and "+10s"); one
    ending near a label is widened by LABEL_ROOM of the decade, so the last label is not
    cut ("+40s" read "+4" at the right edge)."""
    decade = 10.0 ** math.floor(math.log10(end_s))
    multiple = end_s / decade
    if multiple > TICKS_PER_DECADE:
        return 10.4 * decade
    return max(end_s, (math.floor(multiple + 1e-9) + LABEL_ROOM) * decade)


def _axis(end_s: float | None) -> rrb.archetypes.TimeAxis | None:
    """The time axis opening on 0..end_s (None: the whole run), widened to ``tick_end``.
    Independent: a view linked to the global axis (LinkAxis.LinkToGlobal) ignores its own
    view_range in 0.46."""
    if end_s is None:
        return None
    window = rr.TimeRange(
        start=rrb.TimeRangeBoundary.absolute(seconds=0.0),
        end=rrb.TimeRangeBoundary.absolute(seconds=tick_end(end_s)),
    )
    return rrb.archetypes.TimeAxis(view_range=window, link=LinkAxis.Independent)


def time_plot(
    name: str,
    origin: str,
    window_end_s: float | None,
    corner: Corner2D = Corner2D.RightTop,
    contents: list[str] | None = None,
    y_range: tuple[float, float] | None = None,
) -> rrb.TimeSeriesView:
    """A plot opening on 0..window_end_s (None: on the whole run); contents None: ``$origin/**``;
    y_range: a fixed value axis (None: the viewer fits it to the data)."""
    return rrb.TimeSeriesView(
        name=name,
        origin=origin,
        plot_legend=rrb.PlotLegend(corner=corner, visible=True),
        axis_x=_axis(window_end_s),
        **({} if y_range is None else {"axis_y": rrb.archetypes.ScalarAxis(range=y_range)}),
        **({} if contents is None else {"contents": contents}),  # None here would send an empty query
    )


def _plot(
    name: str, origin: str, layout: Layout, corner: Corner2D = Corner2D.RightTop, whole: bool = False
) -> rrb.TimeSeriesView:
    """A plot opening on the manoeuvre window (whole: on the whole run)."""
    return time_plot(name, origin, layout.run_end_s if whole else layout.window_end_s, corner)


def time_panel(window_end_s: float, state: str = "collapsed") -> rrb.TimePanel:
    """The time panel on the simulation timeline, selecting 0..window_end_s and looping over it."""
    window = rrb.components.AbsoluteTimeRange(0, round(window_end_s * 1e9))
    return rrb.TimePanel(timeline=TIMELINE, state=state, time_selection=window, loop_mode="selection")


def actuators_tab(window_end_s: float, thrusters: bool, wheel: bool) -> rrb.Grid | None:
    """The "actuators" tab of a run with thrusters or wheels (None: with neither): the thrust,
    and the wheels' speed and momentum on plots of their own: different units, so different
    axes (on one axis the momentum, two orders smaller, reads as a flat line)."""
    plots = [time_plot("thrust (N): total, undelivered", "plots/thrust", window_end_s)] if thrusters else []
    plots += [time_plot(title, origin, window_end_s) for title, origin in WHEEL_PLOTS] if wheel else []
    return rrb.Grid(*plots, grid_columns=len(plots), name="actuators") if plots else None


def _corner(rising: bool) -> Corner2D:
    return Corner2D.RightBottom if rising else Corner2D.RightTop


def scene_view(layout: Layout) -> rrb.Spatial3DView:
    cx, cy = layout.centre
    height = eye_distance(layout.half_extent)
    return rrb.Spatial3DView(
        name=f"spacecraft: x right, y up (grid {layout.grid_m:g} m)",
        origin="world",
        eye_controls=EyeControls3D(
            kind=rrb.components.Eye3DKind.Orbital,
            position=[cx, cy, height],
            look_target=[cx, cy, 0.0],
            eye_up=[0.0, 1.0, 0.0],
        ),
        line_grid=LineGrid3D(visible=True, spacing=layout.grid_m, plane=rr.components.Plane3D.XY, stroke_width=1.0),
    )


def blueprint(layout: Layout, thrusters: bool = False, wheel: bool = False) -> rrb.Blueprint:
    """The blueprint of the module docstring (with an "actuators" tab when the run has
    thrusters or a reaction wheel)."""
    rx, ry, rt = layout.rising
    theta, deflection = layout.units["theta"], layout.units["deflection"]
    displacements = rrb.Grid(
        _plot("x (m): bus, tips, reference", "plots/displacement/x", layout, _corner(rx)),
        _plot("y (m): bus, tips, reference", "plots/displacement/y", layout, _corner(ry)),
        _plot(f"θ ({theta}): bus, reference", "plots/displacement/theta", layout, _corner(rt)),
        _plot(f"tip deflection ({deflection}) from the bus", "plots/deflection", layout),
        grid_columns=2,
        name="displacements",
    )
    forces = rrb.Grid(
        _plot("f_c (N): input force", "plots/force", layout),
        _plot("M_c (N m): input torque", "plots/torque", layout),
        _plot("f_0 (N): interface force", "plots/interface", layout),
        _plot("M_0 (N m): interface moment", "plots/interface_moment", layout),
        grid_columns=2,
        name="forces and torque",
    )
    waves = rrb.Grid(
        _plot("x waves (m): a, b, r/2", "plots/waves/x", layout, _corner(rx)),
        _plot("y waves (m): a, b, r/2", "plots/waves/y", layout, _corner(ry)),
        _plot(f"θ waves ({theta}): a, b, r/2", "plots/waves/theta", layout, _corner(rt)),
        _plot("energy (J)", "plots/energy", layout),
        grid_columns=2,
        name="waves and energy",
    )
    whole = rrb.Grid(
        _plot("x (m): bus, tips, reference", "plots/displacement/x", layout, _corner(rx), whole=True),
        _plot("y (m): bus, tips, reference", "plots/displacement/y", layout, _corner(ry), whole=True),
        _plot(f"θ ({theta}): bus, reference", "plots/displacement/theta", layout, _corner(rt), whole=True),
        _plot(f"tip deflection ({deflection}) from the bus", "plots/deflection", layout, whole=True),
        _plot("f_c (N): input force", "plots/force", layout, whole=True),
        _plot("energy (J)", "plots/energy", layout, whole=True),
        grid_columns=2,
        name=WHOLE_RUN,
    )
    tabs = [displacements, forces, waves]
    hardware = actuators_tab(layout.window_end_s, thrusters, wheel)
    if hardware is not None:
        tabs.append(hardware)
    return rrb.Blueprint(
        rrb.Horizontal(
            scene_view(layout),
            rrb.Tabs(*tabs, whole, active_tab=0, name="plots"),
            column_shares=[2, 3],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        time_panel(layout.window_end_s),
    )


def grid_spacing(half_extent: np.ndarray) -> float:
    """A 1, 2 or 5 x 10^k m spacing giving about ten grid lines across the larger extent."""
    span = 2.0 * float(max(half_extent))
    k = math.floor(math.log10(span / 10.0)) if span > 0 else -1
    return min((m * 10.0**k for m in (1.0, 2.0, 5.0, 10.0) if span / (m * 10.0**k) <= 12), default=10.0 ** (k + 1))
