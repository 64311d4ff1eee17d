"""Rerun recording (``.rrd``) of a spacecraft run: a sink that consumes a Trajectory.

Layout (all on the ``sim_time`` timeline):

    world/springs      LineStrips2D, one strip per spring, at the playback rate
    world/masses       Points2D, the point masses
    world/bus          LineStrips2D, the bus bar between its attachment points
    world/target       Points2D, the reference position of the bus
    world/paths/*      static LineStrips2D, whole paths of the bus and the tips
    plots/position/*   bus x, y, theta and their references (every control period)
    plots/tips/*       tip x, y
    plots/command/*    f_cx, f_cy, M_c
    plots/interface/*  sensed f0x, f0y, M0
    plots/energy       mechanical energy

Scalars go in with ``send_columns`` (one call per series); the 2-D scene is decimated to
``fps`` frames per second. A blueprint opens on the scene beside the plots.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Final

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from wbc_mujoco import naming as nm
from wbc_mujoco.build import node_position, spacecraft_springs
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.io import atomic_write
from wbc_mujoco.metrics import tip_positions
from wbc_mujoco.params import SpacecraftParams
from wbc_mujoco.trajectory import Trajectory

TIMELINE: Final = "sim_time"
DEFAULT_FPS: Final = 50.0
MASS_RADIUS_M: Final = 0.02
SPRING_RADIUS_M: Final = 0.004
BUS_RADIUS_M: Final = 0.03
_COLOURS = {
    "kx": (64, 140, 242),
    "ky": (77, 204, 102),
    "kd": (217, 77, 77),
    "mass": (242, 166, 38),
    "bus": (90, 97, 115),
    "target": (255, 255, 255),
}


def _node_paths(params: SpacecraftParams, traj: Trajectory) -> dict[tuple[str, int, str], np.ndarray]:
    """(N, 2) world path of every lattice node: bus attachments from the bus pose, masses from truth."""
    bus = traj.truth["bus_qpos"]
    c, s = np.cos(bus[:, 2]), np.sin(bus[:, 2])
    names: list[str] = traj.meta["mass_names"]
    xy = traj.truth["mass_xy"]
    paths = {}
    for app in params.appendages:
        for row in nm.ROWS:
            ax, ay = node_position(params, app.side, 0, row)
            paths[(app.side, 0, row)] = np.column_stack([bus[:, 0] + c * ax - s * ay, bus[:, 1] + s * ax + c * ay])
            for j in range(1, app.segments + 1):
                paths[(app.side, j, row)] = xy[:, names.index(nm.mass_body(app.side, j, row))]
    return paths


def _scalars(rec: rr.RecordingStream, path: str, times: np.ndarray, values: np.ndarray) -> None:
    rec.send_columns(
        path, indexes=[rr.TimeColumn(TIMELINE, duration=times)], columns=rr.Scalars.columns(scalars=values)
    )


def _blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(name="spacecraft", origin="world"),
            rrb.Vertical(
                rrb.TimeSeriesView(name="bus position and reference", origin="plots/position"),
                rrb.TimeSeriesView(name="tips", origin="plots/tips"),
                rrb.TimeSeriesView(name="command f_c, M_c", origin="plots/command"),
                rrb.TimeSeriesView(name="interface f0, M0", origin="plots/interface"),
                rrb.TimeSeriesView(name="energy", origin="plots/energy"),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=TIMELINE, expanded=True),
        collapse_panels=False,
    )


def write_recording(traj: Trajectory, params: SpacecraftParams, path: str | Path, fps: float = DEFAULT_FPS) -> Path:
    """Write an .rrd of a spacecraft run, atomically.

    Args:
        traj: a trajectory from ``simulate_spacecraft``.
        params: the spacecraft it ran (for the lattice's connectivity).
        path: destination ``.rrd`` file.
        fps: frames per second of the 2-D scene (the plots keep every control period).
    """
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
        raise ParameterError("fps", fps, "must be a finite number > 0")
    t = traj.time_s
    stride = max(1, round(1.0 / (fps * traj.period_s)))
    frames = np.arange(0, len(t), stride)
    if frames[-1] != len(t) - 1:
        frames = np.append(frames, len(t) - 1)
    ft = t[frames]
    nodes = _node_paths(params, traj)
    springs = spacecraft_springs(params)
    tips = tip_positions(traj)

    def write(tmp: Path) -> None:
        rec = rr.RecordingStream("wbc-mujoco")
        rec.save(tmp, default_blueprint=_blueprint())
        rec.send_recording_name(str(traj.meta.get("scenario", "run")))
        times = [rr.TimeColumn(TIMELINE, duration=ft)]
        strips = np.stack(
            [np.stack([nodes[sp.node_a][frames], nodes[sp.node_b][frames]], axis=1) for sp in springs], axis=1
        )  # (frames, springs, 2 ends, 2)
        colours = np.array([_COLOURS[sp.kind] for sp in springs], dtype=np.uint8)
        rec.log("world/springs", rr.LineStrips2D.from_fields(radii=SPRING_RADIUS_M), static=True)
        rec.send_columns(
            "world/springs",
            indexes=times,
            columns=rr.LineStrips2D.columns(
                strips=strips.reshape(-1, 2, 2),
                colors=np.tile(colours, (len(frames), 1)),
            ).partition([len(springs)] * len(frames)),
        )
        masses = np.stack([traj.truth["mass_xy"][frames, i] for i in range(traj.truth["mass_xy"].shape[1])], axis=1)
        rec.log("world/masses", rr.Points2D.from_fields(radii=MASS_RADIUS_M, colors=[_COLOURS["mass"]]), static=True)
        rec.send_columns(
            "world/masses",
            indexes=times,
            columns=rr.Points2D.columns(positions=masses.reshape(-1, 2)).partition([masses.shape[1]] * len(frames)),
        )
        side = params.appendages[0].side
        bar = np.stack([nodes[(side, 0, "top")][frames], nodes[(side, 0, "bottom")][frames]], axis=1)
        rec.log("world/bus", rr.LineStrips2D.from_fields(radii=BUS_RADIUS_M, colors=[_COLOURS["bus"]]), static=True)
        rec.send_columns(
            "world/bus", indexes=times, columns=rr.LineStrips2D.columns(strips=bar).partition([1] * len(frames))
        )
        rec.log("world/target", rr.Points2D.from_fields(radii=MASS_RADIUS_M, colors=[_COLOURS["target"]]), static=True)
        rec.send_columns(
            "world/target",
            indexes=times,
            columns=rr.Points2D.columns(positions=traj.reference[frames, :2]).partition([1] * len(frames)),
        )
        rec.log("world/paths/bus", rr.LineStrips2D([traj.truth["bus_qpos"][:, :2]], radii=0.003), static=True)
        for name, p in tips.items():
            rec.log(f"world/paths/{name}", rr.LineStrips2D([p], radii=0.003), static=True)

        for i, axis in enumerate(("x", "y", "theta")):
            _scalars(rec, f"plots/position/{axis}", t, traj.position[:, i])
            _scalars(rec, f"plots/position/{axis}_ref", t, traj.reference[:, i])
            _scalars(rec, f"plots/interface/{('f0x', 'f0y', 'M0')[i]}", t, traj.interface[:, i])
            _scalars(rec, f"plots/command/{('fcx', 'fcy', 'Mc')[i]}", t[:-1], traj.command[:, i])
        for name, p in tips.items():
            _scalars(rec, f"plots/tips/{name}_x", t, p[:, 0])
            _scalars(rec, f"plots/tips/{name}_y", t, p[:, 1])
        _scalars(rec, "plots/energy", t, traj.truth["energy_j"])
        rec.flush()
        rec.disconnect()

    return atomic_write(path, write)
