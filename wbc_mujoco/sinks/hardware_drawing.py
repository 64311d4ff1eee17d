"""What the sinks draw of the spacecraft-grade actuators, where a run has them: each firing
thruster as an arrow at its site (the recording's scene), the thrust and the wheel's speed
and momentum (recording plots; the figures' thrust panel, one line per force direction, and
wheel panel, speed and momentum on two labelled axes).

    world/thrusters              S  Arrows3D in the plane z = 0: every thruster firing in that
                                    frame, from its nozzle along its plume (opposite its
                                    force), as long as its period-average thrust
                                    (THRUST_ARROW_M_PER_N). Not Arrows2D: the scene is a 3-D
                                    view (y up), where the 0.46 viewer refuses 2-D parts with
                                    "2D visualizers require a pinhole ancestor"
    plots/thrust/{total,undelivered}   P  N: the summed true thrust; |force| the allocation
                                          could not deliver
    plots/wheel/{speed,momentum}       P  rad/s, N m s
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np

from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.palette import hex_colour, rgb

__all__ = [
    "THRUST_ARROW_M_PER_N",
    "has_hardware",
    "jet_groups",
    "send_hardware",
    "thrust_panel",
    "thruster_arrows",
    "thruster_arrows3d",
    "wheel_panel",
]

THRUST_ARROW_M_PER_N: Final = 0.02  # a 10 N thruster's plume is drawn 0.2 m long
THRUSTER_COLOUR: Final = (255, 120, 40)
THRUST_SERIES: Final = {"total": (255, 120, 40), "undelivered": (200, 60, 60)}
WHEEL_COLOURS: Final = ("x", "y", "z", "a")  # the figures' wheels of a set, in turn (palette names)
WHEEL_SERIES: Final = {"speed": (120, 140, 255), "momentum": (200, 120, 230)}


def has_hardware(traj: Trajectory) -> tuple[bool, bool]:
    """(thrusters, wheel): which of them the run recorded."""
    return "thrust_n" in traj.truth, "wheel_speed_rad_s" in traj.truth


def thruster_arrows(traj: Trajectory, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """The firing thrusters at samples rows: origins (M, 2) and vectors (M, 2) of every arrow,
    frame after frame, and how many arrows each frame has.

    The thrust recorded at sample k is the average over the period before it; an arrow is
    drawn where that average is positive, at the nozzle carried by the bus pose of sample k.
    """
    meta = traj.meta["thrusters"]
    position = np.array([t["position_m"] for t in meta])  # (n, 2) bus frame
    direction = np.array([t["direction"] for t in meta])
    bus = traj.truth["bus_qpos"][rows]
    thrust = traj.truth["thrust_n"][rows]
    c, s = np.cos(bus[:, 2])[:, None], np.sin(bus[:, 2])[:, None]
    origin = np.stack(
        [bus[:, :1] + c * position[:, 0] - s * position[:, 1], bus[:, 1:2] + s * position[:, 0] + c * position[:, 1]],
        -1,
    )
    plume = -np.stack([c * direction[:, 0] - s * direction[:, 1], s * direction[:, 0] + c * direction[:, 1]], -1)
    firing = thrust > 0
    vectors = plume * (thrust * THRUST_ARROW_M_PER_N)[..., None]
    return origin[firing], vectors[firing], firing.sum(axis=1).tolist()


def _in_plane(xy: np.ndarray) -> np.ndarray:
    """(M, 2) -> (M, 3) points of the plane z = 0; (M, 3) as they are."""
    return xy if xy.shape[1] == 3 else np.column_stack([xy, np.zeros(len(xy))])


def thruster_arrows3d(traj: Trajectory, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """``thruster_arrows`` of a six-DOF run: (M, 3) origins and vectors, the bus pose
    (position, quaternion w x y z) carrying each nozzle and plume."""
    from wbc_mujoco.controllers.so3 import quat_rotate

    meta = traj.meta["thrusters"]
    position = np.array([t["position_m"] for t in meta])  # (n, 3) bus frame
    direction = np.array([t["direction"] for t in meta])
    bus = traj.truth["bus_qpos"][rows]
    q = np.repeat(bus[:, None, 3:7], len(meta), axis=1)  # (F, n, 4)
    thrust = traj.truth["thrust_n"][rows]
    origin = bus[:, None, :3] + quat_rotate(q, position)
    vectors = -quat_rotate(q, direction) * (thrust * THRUST_ARROW_M_PER_N)[..., None]
    firing = thrust > 0
    return origin[firing], vectors[firing], firing.sum(axis=1).tolist()


def send_hardware(rec: Any, traj: Trajectory, frames: np.ndarray, series: np.ndarray, timeline: str) -> None:
    """Log the thruster arrows (scene frames) and the thrust and wheel series (every logged period)."""
    import rerun as rr

    thrusters, wheel = has_hardware(traj)

    def scalars(path: str, rows: np.ndarray, values: np.ndarray, colour: tuple[int, int, int], name: str) -> None:
        rec.log(path, rr.SeriesLines(colors=[colour], names=[name], widths=[1.5]), static=True)
        rec.send_columns(
            path,
            indexes=[rr.TimeColumn(timeline, duration=traj.time_s[rows])],
            columns=rr.Scalars.columns(scalars=values),
        )

    if thrusters:
        three_d = len(traj.meta["thrusters"][0]["position_m"]) == 3
        origins, vectors, counts = (thruster_arrows3d if three_d else thruster_arrows)(traj, frames)
        rec.log("world/thrusters", rr.Arrows3D.from_fields(radii=0.008, colors=[THRUSTER_COLOUR]), static=True)
        rec.send_columns(
            "world/thrusters",
            indexes=[rr.TimeColumn(timeline, duration=traj.time_s[frames])],
            columns=rr.Arrows3D.columns(origins=_in_plane(origins), vectors=_in_plane(vectors)).partition(counts),
        )
        scalars(
            "plots/thrust/total", series, traj.truth["thrust_n"][series].sum(axis=1), THRUST_SERIES["total"], "total"
        )
        undelivered = np.linalg.norm(traj.truth["thrust_undelivered"][series, : 3 if three_d else 2], axis=1)
        scalars("plots/thrust/undelivered", series, undelivered, THRUST_SERIES["undelivered"], "undelivered")
    if wheel:
        for leaf, channel in (("speed", "wheel_speed_rad_s"), ("momentum", "wheel_momentum_nms")):
            values = np.asarray(traj.truth[channel])[series].reshape(len(series), -1)
            if values.shape[1] == 1:
                scalars(f"plots/wheel/{leaf}", series, values[:, 0], WHEEL_SERIES[leaf], leaf)
                continue
            for i in range(values.shape[1]):  # a set: a series a wheel, in the figures' colours
                colour = rgb(WHEEL_COLOURS[i % len(WHEEL_COLOURS)])
                scalars(f"plots/wheel/{leaf}/w{i + 1}", series, values[:, i], colour, f"{leaf} {i + 1}")


def jet_groups(thrusters: list[dict[str, Any]]) -> list[tuple[str, list[int]]]:
    """The jets of a set grouped by the direction of their force on the bus (bus axes), as
    (label, indices): ``+x``, ``-x``, ``+y``, ... for jets along an axis, in that order, then
    any canted direction as its components; only the directions the set has."""
    groups: dict[tuple[float, ...], list[int]] = {}
    for i, jet in enumerate(thrusters):
        groups.setdefault(tuple(round(float(u), 6) + 0.0 for u in jet["direction"]), []).append(i)

    def label(u: tuple[float, ...]) -> str:
        axes = [i for i, v in enumerate(u) if v != 0.0]
        if len(axes) == 1:
            return f"{'+' if u[axes[0]] > 0 else '-'}{'xyz'[axes[0]]}"
        return "(" + ", ".join(f"{v:.2g}" for v in u) + ")"

    def order(u: tuple[float, ...]) -> tuple[int, int, tuple[float, ...]]:
        axes = [i for i, v in enumerate(u) if v != 0.0]
        return (0, 2 * axes[0] + (u[axes[0]] < 0), u) if len(axes) == 1 else (1, 0, u)

    return [(label(u), groups[u]) for u in sorted(groups, key=order)]


def thrust_panel(ax: Any, traj: Trajectory, stride: int) -> None:
    """The figures' thrust panel: the period-average thrust of each direction's jets, summed
    (one line per direction the set has: the colour its axis, solid for +, dashed for -)."""
    t = traj.time_s[::stride]
    thrust = traj.truth["thrust_n"][::stride]
    for name, jets in jet_groups(traj.meta["thrusters"]):
        axis = name[1] if name[0] in "+-" else None
        style = {"color": hex_colour(axis) if axis else None, "linestyle": "--" if name[0] == "-" else "-"}
        label = f"{name}: {len(jets)} jet{'s' if len(jets) > 1 else ''}"
        # the thrust at sample k is the average over the period before it: a step ending at t_k
        ax.plot(t, thrust[:, jets].sum(axis=1), label=label, linewidth=1.1, drawstyle="steps-pre", **style)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("thrust (N)")
    ax.set_title("thrusters: period-average thrust by force direction (bus axes)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right", ncol=2, framealpha=0.85)


def wheel_panel(ax: Any, traj: Trajectory, stride: int) -> None:
    """The reaction wheels' speed relative to the bus (left axis, rad/s) and absolute
    momentum (right axis, N m s): the speed wide and solid, the momentum thin and dashed on
    top, so that both show where they are proportional; one legend for both axes. One wheel
    has a colour per series (its axis labels take them); a set, a colour per wheel
    (WHEEL_COLOURS, both series: the speed a translucent band, the momentum dashed in it)."""
    t = traj.time_s[::stride]
    speed = np.asarray(traj.truth["wheel_speed_rad_s"])[::stride].reshape(len(t), -1)
    momentum = np.asarray(traj.truth["wheel_momentum_nms"])[::stride].reshape(len(t), -1)
    n = speed.shape[1]
    twin = ax.twinx()
    for i in range(n):
        which = "" if n == 1 else f" {i + 1}"
        colours = ("wheel_speed", "wheel_momentum") if n == 1 else (WHEEL_COLOURS[i % len(WHEEL_COLOURS)],) * 2
        band = {"linewidth": 3.5} if n == 1 else {"linewidth": 3.5, "alpha": 0.45}  # a set's: dashes in a light band
        ax.plot(t, speed[:, i], label=f"speed{which} (rad/s, left)", color=hex_colour(colours[0]), **band)
        twin.plot(
            t,
            momentum[:, i],
            label=f"momentum{which} (N m s, right)",
            color=hex_colour(colours[1]),
            linewidth=1.3,
            linestyle=(0, (4, 2)),
        )
    ax.set_xlabel("time (s)")
    ax.set_ylabel("wheel speed (rad/s)", **({"color": hex_colour("wheel_speed")} if n == 1 else {}))
    twin.set_ylabel("wheel momentum (N m s)", **({"color": hex_colour("wheel_momentum")} if n == 1 else {}))
    ax.set_title("reaction wheel" + ("s" if n > 1 else ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    lines = ax.get_lines() + twin.get_lines()  # a set's: the speeds in the first column, the momenta in the second
    labels = [line.get_label() for line in lines]
    twin.legend(lines, labels, fontsize=8, loc="best", framealpha=0.85, ncol=1 if n == 1 else 2)
