"""Rerun recording (``.rrd``) of a chain run (Figs. 1 and 4): the paper's 1-D chain.

Layout (all on the ``sim_time`` timeline; S = scene frames, P = logged periods):

    world                      static ViewCoordinates: right-handed, z up (seen from +z)
    world/actuator             S  Boxes3D, the actuator m0 at its slot plus its displacement
    world/masses               S  Points3D, m1, m2, ... at their slots plus their displacements
    world/springs              S  LineStrips3D, one per spring, coloured by its tension
                                  k (L - L0) (the tension as ``tension_n``)
    world/target               S  Points3D, the reference r(t) at the actuator's slot
    plots/displacement/{actuator,m1,...,reference}   P  m, each from its start
    plots/force/{f_c,f_0}      P  N: the force asked of the actuator, the first spring's load cell
    plots/waves/{a,b,half_reference}                 P  m (Eqs. 2, 9-11; force WBC only)
    plots/energy               P  J

The paper's chains are long and move little (Fig. 1: 100 m springs, a 1 m move), so the
scene draws each body at a **slot** d apart (d a 1, 2 or 5 x 10^k m spacing of about three
times the largest displacement, named in the view's title) plus its true displacement:
the motion is to scale, the spring lengths are not (their tension is the true one). The
blueprint is the spacecraft kinds': the scene beside a tab of plots on the manoeuvre window
(``sinks/window.py``) and a "whole run" tab; after the window the series keep each bin's
extremes (envelope decimation), so long runs stay small.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Final

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from wbc_mujoco.dependencies import check_supported
from wbc_mujoco.io import atomic_write
from wbc_mujoco.plants.chain.params import ChainParams
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.palette import REFERENCE_ALPHA, TENSION_COMPRESSED, TENSION_NEUTRAL, TENSION_STRETCHED, rgb, rgba
from wbc_mujoco.sinks.provenance import flatten, no_nulls, scenario_parameters, versions
from wbc_mujoco.sinks.recording import APP_ID, DEFAULT_EVERY, DEFAULT_TAIL_BIN, TIMELINE, check_count, check_rate
from wbc_mujoco.sinks.rerun_blueprint import WHOLE_RUN, eye_distance, grid_spacing, time_panel, time_plot
from wbc_mujoco.sinks.window import envelope_rows, manoeuvre_window

__all__ = ["chain_blueprint", "slot_spacing", "write_chain_recording"]

DEFAULT_FPS: Final = 50.0
MASS_COLOURS: Final = ("tip_left", "tip_right", "mass")  # m1, m2, then the rest (the palette's points)
SLOT_OVER_MOVE: Final = 3.0  # a slot is about this many largest displacements wide


def slot_spacing(traj: Trajectory) -> float:
    """The scene's slot spacing d (m): a 1, 2 or 5 x 10^k m near SLOT_OVER_MOVE times the
    largest displacement of any body or of the reference (1 m for a chain that never moves)."""
    moves = [traj.truth["actuator_x"] - traj.truth["actuator_x"][0], traj.reference[:, 0]]
    moves += [x - x[0] for x in traj.truth["mass_x"].T]
    peak = max(float(np.max(np.abs(m), initial=0.0)) for m in moves)
    if not (math.isfinite(peak) and peak > 0):
        return 1.0
    # grid_spacing gives a round spacing of at least a twelfth of twice the half extent
    return grid_spacing(np.array([6.0 * SLOT_OVER_MOVE * peak]))


def _scalars(rec: rr.RecordingStream, path: str, times: np.ndarray, values: np.ndarray, colour: str, name: str) -> None:
    reference = colour in ("reference", "half_reference")
    style = rr.SeriesLines(
        colors=[rgba(colour, REFERENCE_ALPHA if reference else 255)],
        names=[name],
        widths=[5.0 if reference else (3.0 if colour == "bus" else 1.5)],
    )
    rec.log(path, style, static=True)
    rec.send_columns(
        path, indexes=[rr.TimeColumn(TIMELINE, duration=times)], columns=rr.Scalars.columns(scalars=values)
    )


def _tension_colours(tension: np.ndarray, scale: float) -> np.ndarray:
    u = np.clip(tension / scale, -1.0, 1.0)[..., None]
    end = np.where(u >= 0, np.array(TENSION_STRETCHED, dtype=float), np.array(TENSION_COMPRESSED, dtype=float))
    neutral = np.array(TENSION_NEUTRAL, dtype=float)
    return np.rint(neutral + np.abs(u) * (end - neutral)).astype(np.uint8)


def _scene(rec: rr.RecordingStream, traj: Trajectory, params: ChainParams, frames: np.ndarray, slot: float) -> float:
    """The scene at the frame samples; returns the tension colour scale (N)."""
    times = [rr.TimeColumn(TIMELINE, duration=traj.time_s[frames])]
    n_frames = len(frames)
    actuator, masses = traj.truth["actuator_x"], traj.truth["mass_x"]
    true_x = np.column_stack([actuator, masses])  # (N+1, 1 + n) world x
    drawn = slot * np.arange(true_x.shape[1]) + (true_x - true_x[0])  # slots plus displacements
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    zeros = np.zeros(n_frames)
    half = 0.12 * slot
    rec.log("world/actuator", rr.Boxes3D.from_fields(half_sizes=[[half, half, half]], colors=[rgb("bus")]), static=True)
    rec.send_columns(
        "world/actuator",
        indexes=times,
        columns=rr.Boxes3D.columns(centers=np.column_stack([drawn[frames, 0], zeros, zeros])).partition([1] * n_frames),
    )
    n = masses.shape[1]
    colours = [rgb(MASS_COLOURS[min(i, len(MASS_COLOURS) - 1)]) for i in range(n)]
    points = np.stack([drawn[frames, 1:], np.zeros((n_frames, n)), np.zeros((n_frames, n))], axis=-1)
    rec.log("world/masses", rr.Points3D.from_fields(radii=0.08 * slot, colors=colours), static=True)
    rec.send_columns(
        "world/masses",
        indexes=times,
        columns=rr.Points3D.columns(positions=points.reshape(-1, 3)).partition([n] * n_frames),
    )
    stiffness = np.array(params.stiffnesses_n_per_m)
    tension = stiffness * (np.diff(true_x[frames], axis=1) - params.gap_m)  # (F, n) k (L - L0), the true lengths
    scale = float(np.abs(tension).max(initial=0.0)) or 1.0
    ends = np.stack([drawn[frames], np.zeros_like(drawn[frames]), np.zeros_like(drawn[frames])], axis=-1)
    strips = np.stack([ends[:, :-1], ends[:, 1:]], axis=2)  # (F, n, 2, 3)
    rec.log("world/springs", rr.LineStrips3D.from_fields(radii=0.015 * slot), static=True)
    per = [n] * n_frames
    rec.send_columns(
        "world/springs",
        indexes=times,
        columns=[
            *rr.LineStrips3D.columns(
                strips=strips.reshape(-1, 2, 3), colors=_tension_colours(tension, scale).reshape(-1, 3)
            ).partition(per),
            *rr.AnyValues.columns(tension_n=tension.reshape(-1)).partition(per),
        ],
    )
    target = np.column_stack([traj.reference[frames, 0], zeros, zeros])
    rec.log("world/target", rr.Points3D.from_fields(radii=0.05 * slot, colors=[rgb("target")]), static=True)
    rec.send_columns(
        "world/target", indexes=times, columns=rr.Points3D.columns(positions=target).partition([1] * n_frames)
    )
    return scale


def _plots(rec: rr.RecordingStream, traj: Trajectory, series: np.ndarray) -> None:
    ts, commands = traj.time_s[series], series[series < len(traj.command)]
    tc = traj.time_s[commands]
    actuator, masses = traj.truth["actuator_x"], traj.truth["mass_x"]
    _scalars(rec, "plots/displacement/actuator", ts, actuator[series] - actuator[0], "bus", "actuator m0")
    for i in range(masses.shape[1]):
        x = masses[:, i]
        _scalars(rec, f"plots/displacement/m{i + 1}", ts, x[series] - x[0], MASS_COLOURS[min(i, 2)], f"m{i + 1}")
    _scalars(rec, "plots/displacement/reference", ts, traj.reference[series, 0], "reference", "reference")
    _scalars(rec, "plots/force/f_c", tc, traj.command[commands, 0], "x", "f_c")
    _scalars(rec, "plots/force/f_0", ts, traj.interface[series, 0], "theta", "f_0")
    if traj.waves is not None:
        for j, leaf in enumerate(("a", "b")):
            _scalars(rec, f"plots/waves/{leaf}", tc, traj.waves[commands, j, 0], leaf, leaf)
        _scalars(rec, "plots/waves/half_reference", ts, 0.5 * traj.reference[series, 0], "half_reference", "r/2")
    _scalars(rec, "plots/energy", ts, traj.truth["energy_j"][series], "energy", "energy")


def chain_blueprint(window_end_s: float, run_end_s: float, slot: float, bodies: int, waves: bool) -> rrb.Blueprint:
    """The scene beside a manoeuvre tab and a whole-run tab of the same plots (at most four)."""

    def plots(end: float) -> list[rrb.TimeSeriesView]:
        out = [
            time_plot("x (m): bodies, reference", "plots/displacement", end),
            time_plot("force (N): f_c, f_0", "plots/force", end),
        ]
        out += [time_plot("waves (m): a, b, r/2", "plots/waves", end)] if waves else []
        return [*out, time_plot("energy (J)", "plots/energy", end)]

    centre = 0.5 * slot * (bodies - 1)  # the middle of the slots 0 .. (bodies - 1) d
    height = eye_distance((centre + slot, slot))
    scene = rrb.Spatial3DView(
        name=f"chain: slots {slot:g} m apart, motion to scale",
        origin="world",
        eye_controls=rrb.archetypes.EyeControls3D(
            kind=rrb.components.Eye3DKind.Orbital,
            position=[centre, 0.0, height],
            look_target=[centre, 0.0, 0.0],
            eye_up=[0.0, 1.0, 0.0],
        ),
        line_grid=rrb.archetypes.LineGrid3D(visible=True, spacing=slot / 2, plane=rr.components.Plane3D.XY),
    )
    tabs = rrb.Tabs(
        rrb.Grid(*plots(window_end_s), grid_columns=2, name="manoeuvre"),
        rrb.Grid(*plots(run_end_s), grid_columns=2, name=WHOLE_RUN),
        active_tab=0,
        name="plots",
    )
    return rrb.Blueprint(
        rrb.Horizontal(scene, tabs, column_shares=[2, 3]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        time_panel(window_end_s),
    )


def write_chain_recording(
    traj: Trajectory,
    params: ChainParams,
    path: str | Path,
    fps: float = DEFAULT_FPS,
    *,
    every: int = DEFAULT_EVERY,
    tail_bin: int = DEFAULT_TAIL_BIN,
    scenario: Any = None,
) -> Path:
    """Write an .rrd of a chain run, atomically (a crash leaves nothing at path).

    Args:
        traj: a chain run's trajectory.
        params: the chain it ran (stiffnesses, rest length).
        path: destination ``.rrd`` file.
        fps: scene frames per second of simulated time.
        every: log every every-th control period inside the manoeuvre window.
        tail_bin: after the window, keep each bin of this many samples' extremes.
        scenario: the ``Scenario`` it came from, for the recording's properties (optional).
    """
    check_supported("rerun-sdk")
    fps, every, tail_bin = check_rate("fps", fps), check_count("every", every), check_count("tail_bin", tail_bin)
    n = len(traj.time_s)
    window = manoeuvre_window(traj)
    tail = int(np.searchsorted(traj.time_s, window.end_s, side="right"))
    head = np.arange(0, n, int(every))
    values = np.column_stack([traj.truth["actuator_x"], traj.truth["mass_x"], traj.interface[:, 0]])
    series = envelope_rows(values, min(tail, n), int(tail_bin), head)
    stride = max(1, round(1.0 / (fps * traj.period_s)))
    frames = np.unique(np.append(np.arange(0, n, stride), n - 1))
    slot = slot_spacing(traj)

    def write(tmp: Path) -> None:
        rec = rr.RecordingStream(APP_ID)
        try:
            bodies = 1 + traj.truth["mass_x"].shape[1]
            blueprint = chain_blueprint(window.end_s, float(traj.time_s[-1]), slot, bodies, traj.waves is not None)
            rec.save(tmp, default_blueprint=blueprint)
            rec.send_recording_name(str(traj.meta.get("scenario", "run")))
            scale = _scene(rec, traj, params, frames, slot)
            _plots(rec, traj, series)
            rec.send_property("versions", rr.AnyValues(**versions()))
            run = {**traj.meta, "diverged_at_s": traj.diverged_at_s, "divergence_reason": traj.divergence_reason}
            rec.send_property("run", rr.AnyValues(**no_nulls(flatten(run))))
            parameters = scenario_parameters(scenario) if scenario is not None else flatten({"chain": params})
            rec.send_property("scenario", rr.AnyValues(**no_nulls(parameters)))
            rec.send_property(
                "drawing", rr.AnyValues(slot_m=slot, tension_colour_scale_n=scale, scene_every_periods=float(stride))
            )
            rec.flush()
        finally:
            rec.disconnect()

    return atomic_write(path, write)
