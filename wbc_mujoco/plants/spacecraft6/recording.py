"""Rerun recording (``.rrd``) of a six-DOF spacecraft run, in 3-D (drawing layout ``spatial``).

Layout (all on the ``sim_time`` timeline; S = scene frames, P = every logged period):

    world                 static ViewCoordinates: right-handed, z up
    world/bus             S  Transform3D: the bus pose (position and attitude quaternion)
    world/bus/box         static Boxes3D, the bus in its own frame
    world/nodes           S  Points3D, both sites (layers) of every panel node
    world/dumbbells       S  LineStrips3D, each node's rigid link between its layers
    world/springs         S  LineStrips3D, one strip per spring (layer springs and webs),
                             coloured by its tension k (L - L0), the tension as ``tension_n``
    world/target          S  Points3D, the position reference r(t)
    world/force           S  Arrows3D, the commanded force f_c from the bus centre
    world/torque          S  Arrows3D, the commanded torque M_c from the bus centre
    world/paths/*         static LineStrips3D, whole paths of the bus and the tips
    plots/displacement/{x,y,z}/{bus,reference,tip_left,tip_right}   P  m (each from its start)
    plots/attitude/{rx,ry,rz}/{bus,reference}   P  rad, the rotation vector of the attitude
    plots/attitude/error_angle                  P  rad, the angle of q_ref(t)^-1 q(t)
    plots/deflection/{tip_left,tip_right}       P  m, out of the panel plane (see below)
    plots/force/f_c{x,y,z}, plots/torque/M_c{x,y,z}                 P  N, N m
    plots/interface/f_0{x,y,z}, plots/interface_moment/M_0{x,y,z}   P  N, N m
    plots/waves/{x,y,z,rx,ry,rz}/{a,b,half_reference}               P  m, rad (Eqs. 2, 11-14)
    plots/energy                                                    P  J

The blueprint (``blueprint3d.py``) is the planar kind's: the scene beside tabs of plots on the
manoeuvre window (``sinks/window.py``) and a "whole run" tab, at most six plots a tab, each
title short and starting with its quantity and unit.

A tip's deflection is its offset from where the rigid spacecraft (the bus pose) would
carry its rest position, along the bus's z axis. The planar recording is ``recording.py``;
this one shares its timeline, application id and spring colour rule (a diverging map from
grey through red for tension and blue for compression, scaled by the largest |T|).
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path
from typing import Any, Final

import numpy as np
import rerun as rr

from wbc_mujoco.config.checks import POINT_MASS_RADIUS_M
from wbc_mujoco.controllers.so3 import attitude_error_world, quat_exp, quat_rotate
from wbc_mujoco.dependencies import check_supported
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.io import atomic_write
from wbc_mujoco.plants.mjcf import BUS_HALF_DEPTH_M, BUS_HALF_WIDTH_M
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.blueprint3d import LOOPS, ROUND_OFF_M, blueprint3d
from wbc_mujoco.plants.spacecraft6.lattice import site_position, spacecraft_springs
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.hardware_drawing import has_hardware, send_hardware
from wbc_mujoco.sinks.palette import (
    REFERENCE_ALPHA,
    TENSION_COMPRESSED,
    TENSION_NEUTRAL,
    TENSION_STRETCHED,
    rgb,
    rgba,
)
from wbc_mujoco.sinks.provenance import flatten, no_nulls, scenario_parameters, versions
from wbc_mujoco.sinks.recording import (
    APP_ID,
    DEFAULT_EVERY,
    DEFAULT_TAIL_BIN,
    DEFAULT_TAIL_FPS,
    TIMELINE,
    check_count,
    check_rate,
)
from wbc_mujoco.sinks.window import envelope_rows, manoeuvre_window

__all__ = ["blueprint3d", "round_off_plots", "site_paths", "tip_deflection", "write_recording3d"]

DEFAULT_FPS: Final = 50.0
SPRING_RADIUS_M: Final = 0.006
LINK_RADIUS_M: Final = 0.008
PATH_RADIUS_M: Final = 0.003
ARROW_RADIUS_M: Final = 0.012
ARROW_PEAK_LENGTH_M: Final = 0.5  # the largest commanded force (and torque) is drawn this long
NEUTRAL, STRETCHED, COMPRESSED = TENSION_NEUTRAL, TENSION_STRETCHED, TENSION_COMPRESSED
# the six-DOF drawing's things -> their names in the one palette (sinks/palette.py), so that a
# quantity has the planar kind's colour: the bus blue, the tips orange and green, the x, y
# and z components their own three, references grey; the torque arrow takes the rotation's colour
SCENE: Final = {"bus": "bus", "node": "mass", "target": "target", "force": "force", "torque": "theta"}
WIDTHS: Final = {"bus": 3.0, "tip_left": 2.0, "tip_right": 1.2, "a": 2.5, "b": 1.5}  # the planar plots' widths
LINE_WIDTH: Final = 1.5
REFERENCE_WIDTH: Final = 5.0
TITLE_MAX: Final = 24  # characters of a plot title: a quarter of a 1920 px screen holds them untruncated


def _colours(tension: np.ndarray, scale: float) -> np.ndarray:
    u = np.clip(tension / scale, -1.0, 1.0)[..., None]
    end = np.where(u >= 0, np.array(STRETCHED, dtype=float), np.array(COMPRESSED, dtype=float))
    return np.rint(np.array(NEUTRAL, dtype=float) + np.abs(u) * (end - np.array(NEUTRAL))).astype(np.uint8)


def site_paths(params: Spacecraft6Params, traj: Trajectory, rows: np.ndarray) -> dict[tuple, np.ndarray]:
    """(F, 3) world path of every site at samples rows: nodes from their centres and axes,
    the bus attachments from the bus pose. Keys are lattice site keys (side, column, row, layer)."""
    bus = traj.truth["bus_qpos"][rows]
    names: list[str] = traj.meta["node_names"]
    xyz, axis = traj.truth["node_xyz"][rows], traj.truth["node_axis"][rows]
    out: dict[tuple, np.ndarray] = {}
    for panel in params.panels:
        for row in nm.ROWS:
            for layer in nm.LAYERS:
                local = np.array(site_position(params, (panel.side, 0, row, layer)))
                out[(panel.side, 0, row, layer)] = bus[:, :3] + quat_rotate(bus[:, 3:7], local)
                half = (0.5 if layer == "upper" else -0.5) * panel.thickness
                for j in range(1, panel.segments + 1):
                    n = names.index(nm.node_body(panel.side, j, row))
                    out[(panel.side, j, row, layer)] = xyz[:, n] + half * axis[:, n]
    return out


def tip_deflection(traj: Trajectory, tip: str) -> np.ndarray:
    """(N+1,) out-of-plane deflection of a tip [m] (see the module docstring)."""
    bus = traj.truth["bus_qpos"]
    q = bus[:, 3:7]
    rigid = bus[:, :3] + quat_rotate(q, traj.truth[tip][0] - bus[0, :3])
    return np.einsum("ni,ni->n", traj.truth[tip] - rigid, quat_rotate(q, np.array([0.0, 0.0, 1.0])))


def round_off_plots(traj: Trajectory) -> set[str]:
    """The displacement and deflection plots whose every series moves less than
    ROUND_OFF_M over the whole run (z of an in-plane manoeuvre, ~1e-15 m): the blueprint
    floors their axes to +-FLOOR_M, so round-off reads as zero instead of full-height noise."""
    bus = traj.truth["bus_qpos"]
    tips = list(traj.meta["tips"])
    spans = {}
    for i, a in enumerate("xyz"):
        moved = [
            bus[:, i] - bus[0, i],
            traj.reference[:, i],
            *(traj.truth[tip][:, i] - traj.truth[tip][0, i] for tip in tips),
        ]
        spans[f"plots/displacement/{a}"] = max(float(np.ptp(v)) for v in moved)
    spans["plots/deflection"] = max((float(np.ptp(tip_deflection(traj, tip))) for tip in tips), default=0.0)
    return {origin for origin, span in spans.items() if span < ROUND_OFF_M}


def _rows(n: int, stride: int) -> np.ndarray:
    rows = np.arange(0, n, stride)
    return rows if rows[-1] == n - 1 else np.append(rows, n - 1)


def _scalars_of(
    rec: rr.RecordingStream,
    path: str,
    times: np.ndarray,
    values: np.ndarray,
    colour: str,
    name: str,
    tail: tuple[float, int] = (math.inf, 1),
) -> None:
    """One series; tail (t, bin): after t, each bin of that many logged samples keeps only
    its smallest and its largest (``sinks/window.envelope_rows``, as the planar kind)."""
    start = int(np.searchsorted(times, tail[0], side="right"))
    rows = envelope_rows(values, start, tail[1], np.arange(start))
    times, values = times[rows], values[rows]
    reference = colour in ("reference", "half_reference")
    style = rr.SeriesLines(
        colors=[rgba(colour, REFERENCE_ALPHA if reference else 255)],
        names=[name],
        widths=[REFERENCE_WIDTH if reference else WIDTHS.get(colour, LINE_WIDTH)],
    )
    rec.log(path, style, static=True)
    rec.send_columns(
        path, indexes=[rr.TimeColumn(TIMELINE, duration=times)], columns=rr.Scalars.columns(scalars=values)
    )


def _scene(
    rec: rr.RecordingStream, traj: Trajectory, params: Spacecraft6Params, frames: np.ndarray
) -> dict[str, float]:
    """The 3-D scene at the frame samples; returns the drawing scales."""
    times = [rr.TimeColumn(TIMELINE, duration=traj.time_s[frames])]
    n_frames = len(frames)
    bus = traj.truth["bus_qpos"]
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.send_columns(
        "world/bus",
        indexes=times,
        columns=rr.Transform3D.columns(translation=bus[frames, :3], quaternion=bus[frames][:, [4, 5, 6, 3]]),
    )
    half = [params.bus.attach_offset_x_m + BUS_HALF_WIDTH_M, params.bus.bar_height_m / 2.0, BUS_HALF_DEPTH_M]
    rec.log("world/bus/box", rr.Boxes3D(half_sizes=[half], colors=[rgb(SCENE["bus"])]), static=True)
    sites = site_paths(params, traj, frames)
    springs = spacecraft_springs(params)
    scale = _springs(rec, sites, springs, times, n_frames) if springs else 1.0
    node_keys = [k for k in sites if k[1] > 0 and k[3] == "upper"]
    if node_keys:
        _nodes(rec, sites, node_keys, times, n_frames)
    if params.structures:  # hinged plates, beams, modal data: their tips only are recorded
        _chords(rec, traj, params, frames, times)
    rec.log(
        "world/target", rr.Points3D.from_fields(radii=POINT_MASS_RADIUS_M, colors=[rgb(SCENE["target"])]), static=True
    )
    rec.send_columns(
        "world/target",
        indexes=times,
        columns=rr.Points3D.columns(positions=traj.reference[frames, :3]).partition([1] * n_frames),
    )
    command = traj.command[np.minimum(frames, len(traj.command) - 1)] if len(traj.command) else np.zeros((n_frames, 6))
    scales = {"tension_colour_scale_n": scale}
    for name, part in (("force", slice(0, 3)), ("torque", slice(3, 6))):
        peak = float(np.linalg.norm(traj.command[:, part], axis=1).max(initial=0.0)) or 1.0
        scales[f"{name}_arrow_m_per_unit"] = ARROW_PEAK_LENGTH_M / peak
        rec.log(f"world/{name}", rr.Arrows3D.from_fields(radii=ARROW_RADIUS_M, colors=[rgb(SCENE[name])]), static=True)
        rec.send_columns(
            f"world/{name}",
            indexes=times,
            columns=rr.Arrows3D.columns(
                origins=bus[frames, :3], vectors=command[:, part] * scales[f"{name}_arrow_m_per_unit"]
            ).partition([1] * n_frames),
        )
    rec.log("world/paths/bus", rr.LineStrips3D([bus[:, :3]], radii=PATH_RADIUS_M, colors=[rgb("bus")]), static=True)
    for tip in traj.meta["tips"]:
        rec.log(
            f"world/paths/{tip}",
            rr.LineStrips3D([traj.truth[tip]], radii=PATH_RADIUS_M, colors=[rgb(tip)]),
            static=True,
        )
    return scales


def _springs(rec: rr.RecordingStream, sites: dict, springs: list, times: list, n_frames: int) -> float:
    """world/springs, coloured by tension; returns the colour scale (N)."""
    strips = np.stack([np.stack([sites[s.end_a], sites[s.end_b]], axis=1) for s in springs], axis=1)  # (F, S, 2, 3)
    length = np.linalg.norm(strips[:, :, 1] - strips[:, :, 0], axis=-1)
    tension = np.array([s.stiffness_n_per_m for s in springs]) * (length - np.array([s.rest_length_m for s in springs]))
    scale = float(np.abs(tension).max()) or 1.0
    rec.log("world/springs", rr.LineStrips3D.from_fields(radii=SPRING_RADIUS_M), static=True)
    per = [len(springs)] * n_frames
    rec.send_columns(
        "world/springs",
        indexes=times,
        columns=[
            *rr.LineStrips3D.columns(
                strips=strips.reshape(-1, 2, 3), colors=_colours(tension, scale).reshape(-1, 3)
            ).partition(per),
            *rr.AnyValues.columns(tension_n=tension.reshape(-1)).partition(per),
        ],
    )
    return scale


def _nodes(rec: rr.RecordingStream, sites: dict, node_keys: list, times: list, n_frames: int) -> None:
    """world/dumbbells and world/nodes: each lattice node's two sites and its rigid link."""
    links = np.stack([np.stack([sites[k], sites[(*k[:3], "lower")]], axis=1) for k in node_keys], axis=1)
    rec.log(
        "world/dumbbells", rr.LineStrips3D.from_fields(radii=LINK_RADIUS_M, colors=[rgb(SCENE["node"])]), static=True
    )
    rec.send_columns(
        "world/dumbbells",
        indexes=times,
        columns=rr.LineStrips3D.columns(strips=links.reshape(-1, 2, 3)).partition([len(node_keys)] * n_frames),
    )
    points = links.reshape(n_frames, -1, 3)
    rec.log("world/nodes", rr.Points3D.from_fields(radii=POINT_MASS_RADIUS_M, colors=[rgb(SCENE["node"])]), static=True)
    rec.send_columns(
        "world/nodes",
        indexes=times,
        columns=rr.Points3D.columns(positions=points.reshape(-1, 3)).partition([points.shape[1]] * n_frames),
    )


def _chords(
    rec: rr.RecordingStream, traj: Trajectory, params: Spacecraft6Params, frames: np.ndarray, times: list
) -> None:
    """world/panels: each mounted appendage (no lattice: only its tip is recorded) drawn as a
    line from its mount on the bus (x = +-attach_offset_x_m in the bus frame) to its tip,
    carried by the bus pose, as the planar kind draws its beams and hinged panels."""
    bus = traj.truth["bus_qpos"][frames]
    strips = []
    for s in params.structures:
        mount = np.array([(1.0 if s.side == "right" else -1.0) * params.bus.attach_offset_x_m, 0.0, 0.0])
        root = bus[:, :3] + quat_rotate(bus[:, 3:7], mount)
        strips.append(np.stack([root, traj.truth[f"tip_{s.side}"][frames]], axis=1))  # (F, 2, 3)
    chords = np.stack(strips, axis=1)  # (F, A, 2, 3)
    rec.log("world/panels", rr.LineStrips3D.from_fields(radii=LINK_RADIUS_M, colors=[rgb(SCENE["node"])]), static=True)
    rec.send_columns(
        "world/panels",
        indexes=times,
        columns=rr.LineStrips3D.columns(strips=chords.reshape(-1, 2, 3)).partition([len(strips)] * len(frames)),
    )


def _plots(rec: rr.RecordingStream, traj: Trajectory, series: np.ndarray, tail: tuple[float, int]) -> None:
    _scalars = partial(_scalars_of, tail=tail)
    t = traj.time_s
    ts, commands = t[series], series[series < len(traj.command)]
    tc = t[commands]
    tips = list(traj.meta["tips"])
    bus = traj.truth["bus_qpos"]
    for i, a in enumerate("xyz"):
        base = f"plots/displacement/{a}"
        _scalars(rec, f"{base}/bus", ts, bus[series, i] - bus[0, i], "bus", "bus")
        _scalars(rec, f"{base}/reference", ts, traj.reference[series, i], "reference", "reference")
        for tip in tips:
            p = traj.truth[tip][:, i]
            _scalars(rec, f"{base}/{tip}", ts, p[series] - p[0], tip, tip.replace("_", " "))
        _scalars(rec, f"plots/force/f_c{a}", tc, traj.command[commands, i], a, f"f_c{a}")
        _scalars(rec, f"plots/torque/M_c{a}", tc, traj.command[commands, 3 + i], a, f"M_c{a}")
        _scalars(rec, f"plots/interface/f_0{a}", ts, traj.interface[series, i], a, f"f_0{a}")
        _scalars(rec, f"plots/interface_moment/M_0{a}", ts, traj.interface[series, 3 + i], a, f"M_0{a}")
        _scalars(rec, f"plots/attitude/r{a}/bus", ts, traj.position[series, 3 + i], a, f"r{a}")
        _scalars(rec, f"plots/attitude/r{a}/reference", ts, traj.reference[series, 3 + i], "reference", f"r{a} ref")
    error = attitude_error_world(quat_exp(traj.reference[series, 3:]), bus[series, 3:7])
    _scalars(rec, "plots/attitude/error_angle", ts, np.linalg.norm(error, axis=1), "theta", "error angle")
    for tip in tips:
        _scalars(rec, f"plots/deflection/{tip}", ts, tip_deflection(traj, tip)[series], tip, tip.replace("_", " "))
    if traj.waves is not None:
        for i, loop in enumerate(LOOPS):
            for j, leaf in enumerate(("a", "b")):
                _scalars(rec, f"plots/waves/{loop}/{leaf}", tc, traj.waves[commands, j, i], leaf, f"{leaf} {loop}")
            half = 0.5 * traj.reference[series, i]
            _scalars(rec, f"plots/waves/{loop}/half_reference", ts, half, "half_reference", f"r/2 {loop}")
    _scalars(rec, "plots/energy", ts, traj.truth["energy_j"][series], "energy", "energy")


def write_recording3d(
    traj: Trajectory,
    params: Spacecraft6Params,
    path: str | Path,
    fps: float = DEFAULT_FPS,
    *,
    every: int = DEFAULT_EVERY,
    scenario: Any = None,
) -> Path:
    """Write an .rrd of a six-DOF spacecraft run, atomically (a crash leaves nothing at path).

    Args:
        traj: a trajectory of a six-DOF spacecraft run with every node recorded.
        params: the spacecraft it ran (connectivity, rest lengths, thickness).
        path: destination ``.rrd`` file.
        fps: frames per second of simulated time in the 3-D scene.
        every: log every every-th control period (1: all of them), scene and series alike;
            after the manoeuvre window the scene has DEFAULT_TAIL_FPS frames a second and each
            series keeps the extremes of each bin of DEFAULT_TAIL_BIN periods.
        scenario: the ``Scenario`` it came from, for the recording's properties (optional).
    """
    check_supported("rerun-sdk")
    fps, every = check_rate("fps", fps), check_count("every", every)
    if "node_xyz" not in traj.truth:
        raise ParameterError("traj", "no node_xyz", "needs every node recorded (a single run's truth channels)")
    n = len(traj.time_s)
    series = _rows(n, int(every))
    window_end_s = manoeuvre_window(traj).end_s
    # the planar kind's thinning of the quiet tail after the window: the scene at DEFAULT_TAIL_FPS,
    # each bin of DEFAULT_TAIL_BIN periods of a series its extremes (40 s of fig09_3d: 50 MB before)
    t = traj.time_s
    stride = int(every) * max(1, round(1.0 / (fps * traj.period_s * int(every))))
    tail_stride = int(every) * max(stride, round(1.0 / (DEFAULT_TAIL_FPS * traj.period_s * int(every))))
    head, quiet = _rows(n, stride), _rows(n, tail_stride)
    frames = np.unique(np.concatenate([head[t[head] <= window_end_s], quiet[t[quiet] > window_end_s]]))
    tail = (window_end_s, max(1, math.ceil(DEFAULT_TAIL_BIN / int(every))))

    def write(tmp: Path) -> None:
        rec = rr.RecordingStream(APP_ID)
        try:
            nodes = traj.truth["node_xyz"].reshape(-1, 3)
            bounds = (nodes.min(axis=0), nodes.max(axis=0))
            rec.save(
                tmp,
                default_blueprint=blueprint3d(
                    window_end_s, bounds, round_off_plots(traj), has_hardware(traj), float(traj.time_s[-1])
                ),
            )
            rec.send_recording_name(str(traj.meta.get("scenario", "run")))
            scales = _scene(rec, traj, params, frames)
            _plots(rec, traj, series, tail)
            if any(has_hardware(traj)):
                send_hardware(rec, traj, frames, series, TIMELINE)
            rec.send_property("versions", rr.AnyValues(**versions()))
            run = {k: v for k, v in traj.meta.items() if k not in ("node_names", "tips")}
            run.update(diverged_at_s=traj.diverged_at_s, divergence_reason=traj.divergence_reason)
            rec.send_property("run", rr.AnyValues(**no_nulls(flatten(run))))
            parameters = scenario_parameters(scenario) if scenario is not None else flatten({"spacecraft6": params})
            # a value left out (a derived gain: None, flattened to "null") is not shown: a string
            # there would also clash with the float another recording of this process logs
            rec.send_property("scenario", rr.AnyValues(**no_nulls(parameters)))
            rec.send_property(
                "drawing",
                rr.AnyValues(**scales, series_every_periods=float(every), scene_every_periods=float(stride)),
            )
            rec.flush()
        finally:
            rec.disconnect()

    return atomic_write(path, write)
