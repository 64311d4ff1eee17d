"""The 3-D scene of a spacecraft recording: the plane z = 0 seen from +z with y up.

Entities (S = scene frames on ``sim_time``):

    world                 static ViewCoordinates RIGHT_HAND_Z_UP
    world/bus             S  Transform3D: the bus pose (x, y, rotation theta about z)
    world/bus/outline     static LineStrips3D, the bus box (bus colour), in the bus frame
    world/bus/bar         static LineStrips3D, the attachment bar(s)
    world/target          S  Transform3D: the reference pose r(t) = (x, y, theta)
    world/target/outline  static LineStrips3D, the bus box where the reference puts it
    world/target/centre   static Points3D, its centre, labelled r(t)
    world/masses          S  Points3D; radius grows as the cube root of the mass, the tip
                             masses in their tip's colour
    world/springs         S  LineStrips3D coloured by tension, tension itself as ``tension_n``
    world/force           S  Arrows3D, the commanded force f_c from the bus centre
    world/paths/*         static LineStrips3D, whole paths of the bus and the tips
    world/scale           static LineStrips3D, a scale bar with its length as label

Spring colour: u = clip(T / T_scale, -1, 1), interpolated per channel from
``TENSION_NEUTRAL`` (u = 0) to ``TENSION_STRETCHED`` (+1) or ``TENSION_COMPRESSED`` (-1).
T_scale is the TENSION_PERCENTILE-th percentile, over the frames of the manoeuvre window,
of each frame's largest |T|: the springs keep visible colours after the first transient
(frames above it saturate) instead of turning grey once the peak is past.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
import rerun as rr

from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.lattice import node_position, spacecraft_springs
from wbc_mujoco.plants.planar.params import TABLE1_MASS_KG, SpacecraftParams
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.palette import TENSION_COMPRESSED, TENSION_NEUTRAL, TENSION_STRETCHED, rgb, rgba

__all__ = ["SceneFrame", "log_scene", "scene_bounds", "spring_tensions", "tension_colours", "tension_scale"]

TIMELINE: Final = "sim_time"
MASS_RADIUS_M: Final = 0.022  # a Table 1 point mass
SPRING_RADIUS_M: Final = 0.005
BAR_RADIUS_M: Final = 0.012
OUTLINE_RADIUS_M: Final = 0.01
TARGET_RADIUS_M: Final = 0.004
PATH_RADIUS_M: Final = 0.004
ARROW_RADIUS_M: Final = 0.018
ARROW_PEAK_LENGTH_M: Final = 0.5  # the largest commanded force is drawn this long
TENSION_PERCENTILE: Final = 75.0
SCALE_BAR_FRACTION: Final = 0.25  # of the scene's width, rounded down to 1, 2 or 5 x 10^k m
SCALE_BAR_DROP: Final = 0.08  # below the scene, as a fraction of its height


def tension_colours(tension: np.ndarray, scale: float) -> np.ndarray:
    """(..., 3) uint8 colours of tensions (N) on the diverging map of the module docstring."""
    u = np.clip(np.asarray(tension, dtype=float) / scale, -1.0, 1.0)[..., None]
    neutral = np.array(TENSION_NEUTRAL, dtype=float)
    end = np.where(u >= 0, np.array(TENSION_STRETCHED, dtype=float), np.array(TENSION_COMPRESSED, dtype=float))
    return np.rint(neutral + np.abs(u) * (end - neutral)).astype(np.uint8)


def tension_scale(tension: np.ndarray, in_window: np.ndarray) -> float:
    """T_scale (N) of the module docstring from (F, S) tensions and the (F,) window mask."""
    peaks = np.abs(tension).max(axis=1, initial=0.0)
    chosen = peaks[in_window] if in_window.any() else peaks
    scale = float(np.percentile(chosen, TENSION_PERCENTILE)) if chosen.size else 0.0
    return scale if scale > 0 else float(peaks.max(initial=0.0)) or 1.0


def _node_paths(params: SpacecraftParams, traj: Trajectory, rows: np.ndarray) -> dict[tuple[str, int, str], np.ndarray]:
    """(F, 2) world path of every lattice node at samples rows: attachments from the bus pose."""
    bus = traj.truth["bus_qpos"][rows]
    c, s = np.cos(bus[:, 2]), np.sin(bus[:, 2])
    names: list[str] = traj.meta["mass_names"]
    xy = traj.truth["mass_xy"][rows]
    paths = {}
    for app in params.appendages:
        for row in nm.ROWS:
            ax, ay = node_position(params, app.side, 0, row)
            paths[(app.side, 0, row)] = np.column_stack([bus[:, 0] + c * ax - s * ay, bus[:, 1] + s * ax + c * ay])
            for j in range(1, app.segments + 1):
                paths[(app.side, j, row)] = xy[:, names.index(nm.mass_body(app.side, j, row))]
    return paths


def spring_tensions(params: SpacecraftParams, traj: Trajectory, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F, S, 2, 2) spring end points and (F, S) elastic tensions k (L - L0) at samples rows (N)."""
    nodes = _node_paths(params, traj, rows)
    springs = spacecraft_springs(params)
    if not springs:  # panels on hinges (plants/appendages/hinged.py): no lattice springs to draw
        return np.zeros((len(rows), 0, 2, 2)), np.zeros((len(rows), 0))
    strips = np.stack([np.stack([nodes[sp.node_a], nodes[sp.node_b]], axis=1) for sp in springs], axis=1)
    length = np.linalg.norm(strips[:, :, 1] - strips[:, :, 0], axis=-1)
    rest = np.array([math.dist(node_position(params, *sp.node_a), node_position(params, *sp.node_b)) for sp in springs])
    stiffness = np.array([sp.stiffness_n_per_m for sp in springs])
    return strips, stiffness * (length - rest)


def scene_bounds(traj: Trajectory, params: SpacecraftParams) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (2,) corners of a box holding every mass, the bus box, the target's path and
    the scale bar below them (m)."""
    xy = traj.truth["mass_xy"].reshape(-1, 2)
    bus = traj.truth["bus_qpos"][:, :2]
    reach = params.bus.half_extent_m[0]
    ref = traj.reference[:, :2] + bus[0]
    lo = np.minimum.reduce([xy.min(axis=0), bus.min(axis=0) - reach, ref.min(axis=0)])
    hi = np.maximum.reduce([xy.max(axis=0), bus.max(axis=0) + reach, ref.max(axis=0)])
    lo[1] -= SCALE_BAR_DROP * float(hi[1] - lo[1] or 1.0) + 0.05  # room for the scale bar and its label
    return lo, hi


def nice_length(span: float) -> float:
    """The largest 1, 2 or 5 x 10^k not above span (span > 0)."""
    k = math.floor(math.log10(span))
    return max(m * 10.0**k for m in (1.0, 2.0, 5.0) if m * 10.0**k <= span)


def _flat(xy: np.ndarray) -> np.ndarray:
    """(..., 2) -> (..., 3) on z = 0."""
    return np.concatenate([xy, np.zeros((*xy.shape[:-1], 1))], axis=-1)


def _mass_style(params: SpacecraftParams, traj: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    names: list[str] = traj.meta["mass_names"]
    radii = np.full(len(names), MASS_RADIUS_M)
    colours = np.tile(np.array(rgb("mass"), dtype=np.uint8), (len(names), 1))
    for app in params.appendages:
        r = MASS_RADIUS_M * (app.mass_kg / TABLE1_MASS_KG) ** (1 / 3)
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                radii[names.index(nm.mass_body(app.side, j, row))] = r
    for tip, idx in traj.meta["tips"].items():
        colours[idx] = rgb(tip)
    return radii, colours


def _box(params: SpacecraftParams) -> list[list[float]]:
    hx, hy = params.bus.half_extent_m
    return [[-hx, -hy, 0], [hx, -hy, 0], [hx, hy, 0], [-hx, hy, 0], [-hx, -hy, 0]]


def _pose_columns(pose: np.ndarray) -> rr.ComponentColumnList:
    """Transform3D columns of (F, 3) planar poses (x, y, theta)."""
    n = len(pose)
    half = pose[:, 2] / 2
    return rr.Transform3D.columns(
        translation=np.column_stack([pose[:, :2], np.zeros(n)]),
        quaternion=np.column_stack([np.zeros(n), np.zeros(n), np.sin(half), np.cos(half)]),
    )


@dataclass(frozen=True)
class SceneFrame:
    """What the scene needs besides the run: the frames and how to draw them."""

    frames: np.ndarray  # sample indices of the scene frames
    in_window: np.ndarray  # (F,) bool: frame inside the manoeuvre window


def _log_chords(
    rec: rr.RecordingStream, traj: Trajectory, params: SpacecraftParams, frames: np.ndarray, times: list
) -> None:
    """world/panels: for a spacecraft whose panels have no lattice (a beam, hinged panels),
    each panel drawn as a line from its root on the bus edge (on the tip's side, at the
    tip's starting height in the bus frame) to its tip, carried by the bus pose: without
    it the scene showed a bus and two dots."""
    bus = traj.truth["bus_qpos"]
    tips = np.stack([traj.truth["mass_xy"][:, idx].mean(axis=1) for idx in traj.meta["tips"].values()], axis=1)
    c0, s0 = np.cos(bus[0, 2]), np.sin(bus[0, 2])
    rel = tips[0] - bus[0, :2]
    start = np.column_stack([c0 * rel[:, 0] + s0 * rel[:, 1], -s0 * rel[:, 0] + c0 * rel[:, 1]])  # bus frame
    root = np.column_stack([np.sign(start[:, 0]) * params.bus.half_extent_m[0], start[:, 1]])
    b = bus[frames]
    c, s = np.cos(b[:, 2])[:, None], np.sin(b[:, 2])[:, None]
    world = np.stack([b[:, :1] + c * root[:, 0] - s * root[:, 1], b[:, 1:2] + s * root[:, 0] + c * root[:, 1]], -1)
    strips = np.stack([world, tips[frames]], axis=2)  # (F, T, 2, 2)
    rec.log("world/panels", rr.LineStrips3D.from_fields(radii=BAR_RADIUS_M, colors=[rgb("mass")]), static=True)
    rec.send_columns(
        "world/panels",
        indexes=times,
        columns=rr.LineStrips3D.columns(strips=_flat(strips).reshape(-1, 2, 3)).partition(
            [strips.shape[1]] * len(frames)
        ),
    )


def log_scene(rec: rr.RecordingStream, traj: Trajectory, params: SpacecraftParams, scene: SceneFrame) -> dict:
    """Send the scene; returns the drawing constants for the recording's properties."""
    frames = scene.frames
    times = [rr.TimeColumn(TIMELINE, duration=traj.time_s[frames])]
    n_frames = len(frames)
    bus = traj.truth["bus_qpos"]
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.send_columns("world/bus", indexes=times, columns=_pose_columns(bus[frames]))
    rec.log(
        "world/bus/outline", rr.LineStrips3D([_box(params)], radii=OUTLINE_RADIUS_M, colors=[rgb("bus")]), static=True
    )
    bars = [
        [[*node_position(params, app.side, 0, "top"), 0.0], [*node_position(params, app.side, 0, "bottom"), 0.0]]
        for app in params.appendages
    ]
    rec.log("world/bus/bar", rr.LineStrips3D(bars, radii=BAR_RADIUS_M, colors=[rgb("bus")]), static=True)

    target = traj.reference[frames].copy()
    target[:, :2] += bus[0, :2]
    target[:, 2] += bus[0, 2]
    rec.send_columns("world/target", indexes=times, columns=_pose_columns(target))
    rec.log(
        "world/target/outline",
        rr.LineStrips3D([_box(params)], radii=TARGET_RADIUS_M, colors=[rgba("target", 200)]),
        static=True,
    )
    rec.log(
        "world/target/centre",
        rr.Points3D([[0, 0, 0]], radii=MASS_RADIUS_M, colors=[rgb("target")], labels=["r(t)"]),
        static=True,
    )

    strips, tension = spring_tensions(params, traj, frames)
    scale = tension_scale(tension, scene.in_window)
    n_springs = tension.shape[1]
    per_frame = [n_springs] * n_frames
    if not n_springs:  # a beam or hinged panels: only the tips are recorded; each panel its chord
        _log_chords(rec, traj, params, frames, times)
    else:
        rec.log("world/springs", rr.LineStrips3D.from_fields(radii=SPRING_RADIUS_M), static=True)
        rec.send_columns(
            "world/springs",
            indexes=times,
            columns=[
                *rr.LineStrips3D.columns(
                    strips=_flat(strips).reshape(-1, 2, 3), colors=tension_colours(tension, scale).reshape(-1, 3)
                ).partition(per_frame),
                *rr.AnyValues.columns(tension_n=tension.reshape(-1)).partition(per_frame),
            ],
        )
    masses = traj.truth["mass_xy"][frames]
    radii, colours = _mass_style(params, traj)
    rec.log("world/masses", rr.Points3D.from_fields(radii=radii, colors=colours), static=True)
    rec.send_columns(
        "world/masses",
        indexes=times,
        columns=rr.Points3D.columns(positions=_flat(masses).reshape(-1, 3)).partition([masses.shape[1]] * n_frames),
    )

    command = traj.command[:, :2] if len(traj.command) else np.zeros((1, 2))
    force = command[np.minimum(frames, len(command) - 1)]
    arrow_scale = ARROW_PEAK_LENGTH_M / (float(np.linalg.norm(command, axis=1).max(initial=0.0)) or 1.0)
    rec.log("world/force", rr.Arrows3D.from_fields(radii=ARROW_RADIUS_M, colors=[rgb("force")]), static=True)
    rec.send_columns(
        "world/force",
        indexes=times,
        columns=rr.Arrows3D.columns(origins=_flat(bus[frames, :2]), vectors=_flat(force * arrow_scale)).partition(
            [1] * n_frames
        ),
    )
    tips = {name: traj.truth["mass_xy"][:, idx].mean(axis=1) for name, idx in traj.meta["tips"].items()}
    for name, path in {"bus": bus[:, :2], **tips}.items():
        rec.log(
            f"world/paths/{name}",
            rr.LineStrips3D([_flat(path)], radii=PATH_RADIUS_M, colors=[rgba(name, 180)]),
            static=True,
        )
    lo, hi = scene_bounds(traj, params)
    bar = nice_length(SCALE_BAR_FRACTION * float(hi[0] - lo[0]))
    y = float(lo[1]) + 0.05
    tick = 0.02 * float(hi[0] - lo[0])
    x0 = float(lo[0])
    scale_bar = [[x0, y + tick, 0], [x0, y, 0], [x0 + bar, y, 0], [x0 + bar, y + tick, 0]]
    rec.log(
        "world/scale",
        rr.LineStrips3D([scale_bar], radii=PATH_RADIUS_M, colors=[rgb("scale")], labels=[f"{bar:g} m"]),
        static=True,
    )
    return {"tension_colour_scale_n": scale, "force_arrow_m_per_n": arrow_scale, "scale_bar_m": bar}
