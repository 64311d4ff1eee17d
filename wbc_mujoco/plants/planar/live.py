"""Streaming a spacecraft run to a Rerun viewer while it runs (``wbc-mujoco run --live``).

The stream uses the recording's entity paths, 3-D scene, blueprint, spring colouring and
styles (``plants/planar/recording.py``, ``rerun_scene.py``, ``sinks/rerun_blueprint.py``), so
the viewer shows the same layout as for an ``.rrd``. It is
fed by a wrapper around the controller (``LiveTap``): each control period it keeps the
time, the sensed bus pose and interface load, the command, the reference, the waves (for a
controller that exposes them) and the energy; about ``fps`` times per second of simulated
time it sends the kept series (``send_columns``) and one frame of the scene (bus, masses,
springs coloured by tension, target, force arrow). Differences from the file: the tips'
displacement and deflection series and the whole paths are left out, theta is in rad, the
blueprint's bounds and window are those of the rest shape carried to the reference's end
(sent with the first frame), and the spring colours and the arrow are scaled by the largest
tension and force seen *so far* (the file knows the whole run).

``target`` is ``spawn`` (start a native viewer, which needs a display) or a viewer's gRPC
address, ``rerun+http://HOST:PORT/proxy`` (e.g. of ``rerun --serve-web`` or a viewer on
another machine).
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np
import rerun as rr

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.dependencies import check_supported
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.planar import recording as rec_sink
from wbc_mujoco.plants.planar import rerun_scene as scene
from wbc_mujoco.plants.planar.lattice import mass_names, node_position
from wbc_mujoco.plants.planar.rerun_scene import spring_tensions, tension_colours
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.session import Session
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks import rerun_blueprint as bp
from wbc_mujoco.sinks.palette import rgb, rgba
from wbc_mujoco.sinks.recording import APP_ID, TIMELINE
from wbc_mujoco.sinks.window import WINDOW_MARGIN, reference_end_s

__all__ = ["LiveStream", "LiveTap"]

SPAWN: Final = "spawn"
REFERENCE_SAMPLES: Final = 400  # of the reference over the horizon, for the blueprint's window and bounds


class LiveStream:
    """A Rerun stream to a viewer for one spacecraft scenario (see the module docstring)."""

    def __init__(self, target: str, scenario: Scenario, fps: float = rec_sink.DEFAULT_FPS) -> None:
        check_supported("rerun-sdk")
        self.scenario, self.fps = scenario, fps
        self.tap: LiveTap | None = None
        self.rec = rr.RecordingStream(APP_ID)
        try:
            if target == SPAWN:
                self.rec.spawn()
            else:
                if not target.startswith(("rerun://", "rerun+http://", "rerun+https://")):
                    raise ParameterError("--live", target, "must be 'spawn' or a viewer's rerun+http://HOST:PORT/proxy")
                self.rec.connect_grpc(target)
        except (RuntimeError, OSError) as err:
            raise ParameterError("--live", target, f"no Rerun viewer could be reached ({err})") from None
        self.rec.send_recording_name(f"{scenario.id} (live)")
        self._series_styles()

    def _series_styles(self) -> None:
        rec = self.rec
        for i, axis in enumerate(rec_sink.AXES):
            base = f"plots/displacement/{axis}"
            rec_sink._style(rec, f"{base}/_reference", "reference")
            rec_sink._style(rec, f"{base}/bus", "bus")
            rec_sink._style(rec, f"plots/waves/{axis}/_half_reference", "half_reference")
            for leaf in ("a", "b"):
                rec_sink._style(rec, f"plots/waves/{axis}/{leaf}", leaf)
            group, leaf = (("force", "f_cx"), ("force", "f_cy"), ("torque", "M_c"))[i]
            rec_sink._style(rec, f"plots/{group}/{leaf}", axis, leaf)
            group, leaf = (("interface", "f_0x"), ("interface", "f_0y"), ("interface_moment", "M_0"))[i]
            rec_sink._style(rec, f"plots/{group}/{leaf}", axis, leaf)
        rec_sink._style(rec, "plots/energy", "energy", "energy")

    def start(self, truth: dict[str, np.ndarray], horizon_s: float) -> None:
        """The scene's statics and the blueprint, from the plant at rest (``truth`` at t = 0)."""
        params, rec, reference = self.scenario.plant, self.rec, self.scenario.reference
        t = np.linspace(0.0, horizon_s, REFERENCE_SAMPLES)
        ref = np.array([reference(ti) for ti in t]).reshape(len(t), -1)
        bus0, xy0 = truth["bus_qpos"][0], truth["mass_xy"][0]
        shape = Trajectory(  # the rest shape, and carried rigidly to the reference's end
            time_s=t[[0, -1]],
            position=np.stack([bus0, bus0 + ref[-1]]),
            applied=np.zeros((2, 3)),
            interface=np.zeros((2, 3)),
            command=np.zeros((0, 3)),
            reference=ref,
            truth={"bus_qpos": np.stack([bus0, bus0 + ref[-1]]), "mass_xy": np.stack([xy0, xy0 + ref[-1, :2]])},
        )
        lo, hi = scene.scene_bounds(shape, params)
        half = (hi - lo) / 2
        end = reference_end_s(t, ref)
        layout = bp.Layout(
            window_end_s=float(min(horizon_s, WINDOW_MARGIN * end)) if end > 0 else float(horizon_s),
            centre=(float(lo[0] + half[0]), float(lo[1] + half[1])),
            half_extent=(float(half[0]), float(half[1])),
            grid_m=bp.grid_spacing(half),
            units={"theta": "rad", "deflection": "m"},
            rising=tuple(bool(ref[-1, i] >= ref[0, i]) for i in range(3)),  # type: ignore[arg-type]
        )
        box, colour = scene._box(params), [rgb("bus")]
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log("world/bus/outline", rr.LineStrips3D([box], radii=scene.OUTLINE_RADIUS_M, colors=colour), static=True)
        bars = [
            [[*node_position(params, a.side, 0, "top"), 0.0], [*node_position(params, a.side, 0, "bottom"), 0.0]]
            for a in params.appendages
        ]
        rec.log("world/bus/bar", rr.LineStrips3D(bars, radii=scene.BAR_RADIUS_M, colors=colour), static=True)
        target = rr.LineStrips3D([box], radii=scene.TARGET_RADIUS_M, colors=[rgba("target", 200)])
        rec.log("world/target/outline", target, static=True)
        centre = rr.Points3D([[0, 0, 0]], radii=scene.MASS_RADIUS_M, colors=[rgb("target")], labels=["r(t)"])
        rec.log("world/target/centre", centre, static=True)
        rec.log("world/springs", rr.LineStrips3D.from_fields(radii=scene.SPRING_RADIUS_M), static=True)
        masses = rr.Points3D.from_fields(radii=scene.MASS_RADIUS_M, colors=[rgb("mass")])
        rec.log("world/masses", masses, static=True)
        force = rr.Arrows3D.from_fields(radii=scene.ARROW_RADIUS_M, colors=[rgb("force")])
        rec.log("world/force", force, static=True)
        rec.send_blueprint(bp.blueprint(layout), make_active=True, make_default=True)

    def wrap(self, controller: Controller, session: Session) -> LiveTap:
        """The wrapper ``run_scenario(wrap=...)`` puts around the controller."""
        self.tap = LiveTap(controller, session, self)
        return self.tap

    def close(self) -> None:
        if self.tap is not None:
            self.tap.flush()
        self.rec.flush()
        self.rec.disconnect()


def _pose(x: float, y: float, theta: float) -> rr.Transform3D:
    return rr.Transform3D(translation=[x, y, 0.0], quaternion=[0.0, 0.0, np.sin(theta / 2), np.cos(theta / 2)])


class LiveTap:
    """Calls the controller unchanged and streams what it saw and did (see the module docstring)."""

    def __init__(self, controller: Controller, session: Session, stream: LiveStream) -> None:
        self.controller, self.session, self.stream = controller, session, stream
        scenario = stream.scenario
        self.reference = scenario.reference
        self.every = max(1, round(1.0 / (stream.fps * session.period_s)))
        self.masses = mass_names(scenario.plant)
        self.rows: list[list[float]] = []
        self.waves: list[np.ndarray] = []
        self.tension_max, self.force_max = 0.0, 0.0
        self.started = False

    def __getattr__(self, name: str) -> Any:  # wave_parts etc. of the wrapped controller
        if name == "controller":
            raise AttributeError(name)
        return getattr(self.controller, name)

    def reset(self) -> None:
        self.controller.reset()
        self.rows, self.waves = [], []

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        u = self.controller(t, obs)
        truth = self.session.truth()
        if not self.started:
            self.stream.start(truth, self.session.n_periods * self.session.period_s)
            self.bus0 = truth["bus_qpos"][0].copy()
            self.started = True
        r = self.reference(t)
        self.rows.append([t, *obs.position[0], *r, *obs.interface[0], *u[0], float(truth["energy_j"][0])])
        if callable(getattr(self.controller, "wave_parts", None)):
            a, b, _ = self.controller.wave_parts()  # type: ignore[attr-defined]
            self.waves.append(np.concatenate([a[0], b[0], 0.5 * r]))
        if len(self.rows) % self.every == 1 or self.every == 1:
            self._frame(t, truth, u[0], r)
        if len(self.rows) >= 4 * self.every:
            self.flush()
        return u

    def _frame(self, t: float, truth: dict[str, np.ndarray], u: np.ndarray, r: np.ndarray) -> None:
        rec, params = self.stream.rec, self.stream.scenario.plant
        one = Trajectory(
            time_s=np.array([t]),
            position=truth["bus_qpos"][:1],
            applied=np.zeros((1, 3)),
            interface=np.zeros((1, 3)),
            command=np.zeros((0, 3)),
            reference=r[None, :],
            truth={"bus_qpos": truth["bus_qpos"][:1], "mass_xy": truth["mass_xy"][:1]},
            meta={"mass_names": self.masses},
        )
        strips, tension = spring_tensions(params, one, np.array([0]))
        self.tension_max = max(self.tension_max, float(np.abs(tension).max()))
        self.force_max = max(self.force_max, float(np.linalg.norm(u[:2])))
        bus = truth["bus_qpos"][0]
        rec.set_time(TIMELINE, duration=t)
        rec.log("world/bus", _pose(*bus[:3]))
        rec.log("world/target", _pose(r[0] + self.bus0[0], r[1] + self.bus0[1], r[2] + self.bus0[2]))
        colours = tension_colours(tension[0], self.tension_max or 1.0)
        rec.log("world/springs", rr.LineStrips3D(scene._flat(strips[0]), colors=colours))
        rec.log("world/masses", rr.Points3D(scene._flat(truth["mass_xy"][0])))
        scale = scene.ARROW_PEAK_LENGTH_M / (self.force_max or 1.0)
        rec.log("world/force", rr.Arrows3D(origins=[[*bus[:2], 0.0]], vectors=[[*(u[:2] * scale), 0.0]]))

    def flush(self) -> None:
        """Send the kept series (one ``send_columns`` per series)."""
        if not self.rows:
            return
        rec, data = self.stream.rec, np.array(self.rows)
        times = [rr.TimeColumn(TIMELINE, duration=data[:, 0])]

        def send(path: str, values: np.ndarray) -> None:
            rec.send_columns(path, indexes=times, columns=rr.Scalars.columns(scalars=values))

        for i, axis in enumerate(rec_sink.AXES):
            send(f"plots/displacement/{axis}/bus", data[:, 1 + i])
            send(f"plots/displacement/{axis}/_reference", data[:, 4 + i])
        for i, (group, leaf) in enumerate((("interface", "f_0x"), ("interface", "f_0y"), ("interface_moment", "M_0"))):
            send(f"plots/{group}/{leaf}", data[:, 7 + i])
        for i, (group, leaf) in enumerate((("force", "f_cx"), ("force", "f_cy"), ("torque", "M_c"))):
            send(f"plots/{group}/{leaf}", data[:, 10 + i])
        send("plots/energy", data[:, 13])
        if self.waves:
            waves = np.array(self.waves)
            for i, axis in enumerate(rec_sink.AXES):
                for j, leaf in enumerate(("a", "b", "_half_reference")):
                    send(f"plots/waves/{axis}/{leaf}", waves[:, 3 * j + i])
        self.rows, self.waves = [], []
