"""Rerun recording (``.rrd``) of a planar spacecraft run (the kind's ``recorder``; the
generic entry is ``sinks/recording.write_recording``).

The scene (``world/*``) is described in ``plants/planar/rerun_scene.py``, the blueprint in
``sinks/rerun_blueprint.py``, the colours in ``sinks/palette.py``. The plots, all on the
``sim_time`` timeline:

    plots/displacement/{x,y}/{_reference,bus,tip_left,tip_right}  m   (Figs. 9, 11, 14, 15;
                                                                   each point from its own start)
    plots/displacement/theta/{_reference,bus}                      rad or mrad (by magnitude)
    plots/deflection/{tip_left,tip_right}   distance of each tip from where a rigid panel
                                            carried by the bus would hold it, m or mm
    plots/force/{f_cx,f_cy}, plots/torque/M_c                      N, N m (Figs. 10, 12)
    plots/interface/{f_0x,f_0y}, plots/interface_moment/M_0        N, N m
    plots/waves/{x,y,theta}/{_half_reference,a,b}                   m, rad or mrad (Eqs. 2, 11-14)
    plots/energy                                                   J
    world/thrusters, plots/thrust/*, plots/wheel/*   where the run has thrusters or a wheel
                                                     (``hardware_drawing.py``; an "actuators" tab)

Every series is drawn with min/max aggregation (``SeriesLines(aggregation_policy=MinMax)``),
so a plot zoomed out over many samples per pixel keeps its peaks; references are wide,
translucent and grey, behind the responses.

What is kept: every ``every``-th control period up to the end of the manoeuvre window
(``sinks/window.py``); after it, the quiet tail keeps, of each bin of ``tail_bin`` periods,
the smallest and the largest sample of each series (``tail_bin=1``: everything). The scene
has ``fps`` frames per second of simulated time in the window and ``tail_fps`` after it.
The blueprint is sent last, once the timeline exists. The recording's properties hold the
scenario, its parameters, the package versions and the drawing constants.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Final

import numpy as np
import rerun as rr

from wbc_mujoco.dependencies import check_supported
from wbc_mujoco.io import atomic_write
from wbc_mujoco.plants.planar.params import SpacecraftParams
from wbc_mujoco.plants.planar.rerun_scene import SceneFrame, log_scene, scene_bounds, spring_tensions, tension_colours
from wbc_mujoco.plants.planar.targets import tip_positions
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks import rerun_blueprint as bp
from wbc_mujoco.sinks.hardware_drawing import has_hardware, send_hardware
from wbc_mujoco.sinks.palette import (
    LABELS,
    REFERENCE_ALPHA,
    TENSION_COMPRESSED,
    TENSION_NEUTRAL,
    TENSION_STRETCHED,
    rgba,
)
from wbc_mujoco.sinks.provenance import flatten, no_nulls, scenario_parameters, versions
from wbc_mujoco.sinks.recording import (
    APP_ID,
    DEFAULT_EVERY,
    DEFAULT_FPS,
    DEFAULT_TAIL_BIN,
    DEFAULT_TAIL_FPS,
    TIMELINE,
    check_count,
    check_rate,
)
from wbc_mujoco.sinks.window import Window, envelope_rows, manoeuvre_window, unit_for

__all__ = [
    "DEFAULT_EVERY",
    "DEFAULT_TAIL_BIN",
    "TENSION_COMPRESSED",
    "TENSION_NEUTRAL",
    "TENSION_STRETCHED",
    "blueprint_layout",
    "spring_tensions",
    "tension_colours",
    "write_recording",
]

AGGREGATION: Final = rr.components.AggregationPolicy.MinMax
AXES: Final = ("x", "y", "theta")
# The viewer draws a plot's series in the order of their entity paths, the last on top:
# references (``_reference`` sorts first) lie behind, and the earlier of two coinciding
# responses is the wider, so that bus, left tip and right tip all show where they coincide.
WIDTHS: Final = {"bus": 3.0, "tip_left": 2.0, "tip_right": 1.2, "a": 2.5, "b": 1.5}
LINE_WIDTH: Final = 1.5
REFERENCE_WIDTH: Final = 5.0


def _scalars(rec: rr.RecordingStream, path: str, times: np.ndarray, values: np.ndarray) -> None:
    rec.send_columns(
        path, indexes=[rr.TimeColumn(TIMELINE, duration=times)], columns=rr.Scalars.columns(scalars=values)
    )


def _style(rec: rr.RecordingStream, path: str, colour: str, name: str | None = None) -> None:
    reference = colour in ("reference", "half_reference")
    rec.log(
        path,
        rr.SeriesLines(
            colors=[rgba(colour, REFERENCE_ALPHA if reference else 255)],
            names=[name or LABELS.get(colour, colour)],
            widths=[REFERENCE_WIDTH if reference else WIDTHS.get(colour, LINE_WIDTH)],
            aggregation_policy=AGGREGATION,
        ),
        static=True,
    )


def _rows(n: int, stride: int, start: int = 0) -> np.ndarray:
    """Every stride-th sample index from start to n, always ending with the last one."""
    rows = np.arange(start, n, stride)
    return rows if rows.size and rows[-1] == n - 1 else np.append(rows, n - 1)


def deflection(traj: Trajectory) -> dict[str, np.ndarray]:
    """(N,) distance (m) of each tip from where a rigid panel carried by the bus would hold it."""
    bus = traj.truth["bus_qpos"]
    turn = bus[:, 2] - bus[0, 2]
    c, s = np.cos(turn), np.sin(turn)
    out = {}
    for name, p in tip_positions(traj).items():
        rel = p[0] - bus[0, :2]
        rigid = bus[:, :2] + np.column_stack([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
        out[name] = np.linalg.norm(p - rigid, axis=1)
    return out


def blueprint_layout(traj: Trajectory, params: SpacecraftParams, window: Window) -> tuple[bp.Layout, dict]:
    """The blueprint's layout and the unit factors of the plots (``theta``, ``deflection``)."""
    lo, hi = scene_bounds(traj, params)
    half = (hi - lo) / 2
    theta_peak = float(max(np.abs(traj.position[:, 2]).max(), np.abs(traj.reference[:, 2]).max()))
    bend_peak = max((float(d.max()) for d in deflection(traj).values()), default=0.0)
    theta_factor, theta_unit = unit_for(theta_peak, "rad")
    bend_factor, bend_unit = unit_for(bend_peak, "m")
    ref = traj.reference
    layout = bp.Layout(
        window_end_s=window.end_s,
        centre=(float(lo[0] + half[0]), float(lo[1] + half[1])),
        half_extent=(float(half[0]), float(half[1])),
        grid_m=bp.grid_spacing(half),
        units={"theta": theta_unit, "deflection": bend_unit},
        rising=tuple(bool(ref[-1, i] >= ref[0, i]) for i in range(3)),  # type: ignore[arg-type]
        run_end_s=float(traj.time_s[-1]),
    )
    return layout, {"theta": theta_factor, "deflection": bend_factor}


def write_recording(
    traj: Trajectory,
    params: SpacecraftParams,
    path: str | Path,
    fps: float = DEFAULT_FPS,
    *,
    every: int = DEFAULT_EVERY,
    tail_bin: int = DEFAULT_TAIL_BIN,
    tail_fps: float = DEFAULT_TAIL_FPS,
    scenario: Any = None,
) -> Path:
    """Write an .rrd of a spacecraft run, atomically (a crash leaves nothing at path).

    Args:
        traj: a trajectory from ``simulate_spacecraft``.
        params: the spacecraft it ran (for the lattice's connectivity and rest lengths).
        path: destination ``.rrd`` file.
        fps: scene frames per second of simulated time in the manoeuvre window (at most one
            frame per logged period).
        every: log every every-th control period in the window (1: all of them).
        tail_bin: after the window, keep each bin's smallest and largest sample (periods).
        tail_fps: scene frames per second of simulated time after the window.
        scenario: the ``Scenario`` it came from, for the recording's properties (optional).
    """
    check_supported("rerun-sdk")  # the API and the .rrd format change between minor releases
    fps, tail_fps = check_rate("fps", fps), check_rate("tail_fps", tail_fps)
    every, tail_bin = check_count("every", every), check_count("tail_bin", tail_bin)
    t = traj.time_s
    n = len(t)
    window = manoeuvre_window(traj)
    tail = int(np.searchsorted(t, window.end_s, side="right"))  # first sample after the window
    head = _rows(n, every)
    stride = every * max(1, round(1.0 / (fps * traj.period_s * every)))
    tail_stride = every * max(1, round(1.0 / (tail_fps * traj.period_s * every)))
    frames = np.unique(np.concatenate([_rows(n, stride)[_rows(n, stride) < tail], _rows(n, tail_stride, tail)]))
    layout, factors = blueprint_layout(traj, params, window)
    n_commands = len(traj.command)

    def series(rec: rr.RecordingStream, entity: str, values: np.ndarray, colour: str, name: str | None = None) -> None:
        rows = envelope_rows(values, min(tail, len(values)), tail_bin, head[head < len(values)])
        rows = rows[rows < len(values)]
        _style(rec, entity, colour, name)
        _scalars(rec, entity, t[rows], values[rows])

    def send(rec: rr.RecordingStream) -> None:
        rec.send_recording_name(str(traj.meta.get("scenario", "run")))
        drawing = log_scene(rec, traj, params, SceneFrame(frames, t[frames] <= window.end_s))
        tips = tip_positions(traj)
        for i, axis in enumerate(AXES):
            base = f"plots/displacement/{axis}"
            scale = factors["theta"] if axis == "theta" else 1.0
            series(rec, f"{base}/_reference", scale * traj.reference[:, i], "reference")
            series(rec, f"{base}/bus", scale * traj.position[:, i], "bus")
            if axis != "theta":
                for name, p in tips.items():
                    series(rec, f"{base}/{name}", p[:, i] - p[0, i], name)  # from its own start
        for name, d in deflection(traj).items():
            series(rec, f"plots/deflection/{name}", factors["deflection"] * d, name)
        if n_commands:
            for i, (group, leaf) in enumerate((("force", "f_cx"), ("force", "f_cy"), ("torque", "M_c"))):
                series(rec, f"plots/{group}/{leaf}", traj.command[:, i], AXES[i], leaf)
        for i, (group, leaf) in enumerate((("interface", "f_0x"), ("interface", "f_0y"), ("interface_moment", "M_0"))):
            series(rec, f"plots/{group}/{leaf}", traj.interface[:, i], AXES[i], leaf)
        if traj.waves is not None:
            for i, axis in enumerate(AXES):
                base, scale = f"plots/waves/{axis}", factors["theta"] if axis == "theta" else 1.0
                series(rec, f"{base}/_half_reference", scale * 0.5 * traj.reference[:, i], "half_reference")
                for j, leaf in enumerate(("a", "b")):
                    series(rec, f"{base}/{leaf}", scale * traj.waves[:, j, i], leaf)
        series(rec, "plots/energy", traj.truth["energy_j"], "energy", "energy")
        drawing.update(
            series_every_periods=float(every),
            tail_bin_periods=float(tail_bin),
            scene_every_periods=float(stride),
            tail_scene_every_periods=float(tail_stride),
            window_end_s=window.end_s,
            reference_end_s=window.reference_end_s,
            theta_factor=factors["theta"],
            deflection_factor=factors["deflection"],
        )
        if window.settled_s is not None:
            drawing["settled_s"] = window.settled_s
        hardware = has_hardware(traj)
        if any(hardware):
            send_hardware(rec, traj, frames, head, TIMELINE)
        _properties(rec, traj, params, scenario, drawing)
        rec.flush()  # the batched data reach the file first: the blueprint must follow the timeline it names
        rec.send_blueprint(bp.blueprint(layout, *hardware), make_active=True, make_default=True)

    def write(tmp: Path) -> None:
        rec = rr.RecordingStream(APP_ID)
        try:
            rec.save(tmp)
            send(rec)
            rec.flush()
        finally:
            rec.disconnect()

    return atomic_write(path, write)


def _properties(
    rec: rr.RecordingStream, traj: Trajectory, params: SpacecraftParams, scenario: Any, drawing: dict
) -> None:
    """Recording properties: what ran (scenario and every parameter), with what, and how drawn."""
    rec.send_property("versions", rr.AnyValues(**versions()))
    run = {k: v for k, v in traj.meta.items() if k not in ("mass_names", "tips")}
    run["diverged"] = traj.diverged_at_s is not None
    if traj.diverged_at_s is not None:
        run.update(diverged_at_s=traj.diverged_at_s, divergence_reason=traj.divergence_reason)
    rec.send_property("run", rr.AnyValues(**no_nulls(flatten(run))))
    parameters = scenario_parameters(scenario) if scenario is not None else flatten({"spacecraft": params})
    rec.send_property("scenario", rr.AnyValues(**no_nulls(parameters)))
    rec.send_property("drawing", rr.AnyValues(**{k: float(v) for k, v in drawing.items()}))
