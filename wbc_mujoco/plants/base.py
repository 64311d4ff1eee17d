"""The plant-kind base: everything that differs between kinds of plant, behind one face.

A kind (the scenario's ``kind``: ``chain``, ``spacecraft``, ``spacecraft6``) is registered
by name in ``plants/__init__.py``. Nothing outside a kind's own package asks which kind it
has, imports its package or probes it with ``hasattr``: it calls a hook this base declares.
A kind must give (abstract here)

* its parameters: the scenario table they come from, parsing and validation, the dotted
  names a sweep or a threshold may vary, and the ``[controller]`` types it accepts;
* its model: params -> MJCF (``dm_control.mjcf``), compiled and configured;
* its sensing: the reader (a ``Reader``: sensordata -> Observation, and its compiled
  form for ``sim/compiled``) and the measurement layout the stability analysis flattens
  observations with;
* its default actuator model (``actuators/``);
* its ground truth: the channels recorded for checks and playback, never shown to the
  controller, and the run's metadata (element names the sinks need);
* its targets: the equilibrium the analysis linearises at, and the held command there;
* its typed metrics.

and may give (a default here: nothing extra, or ``NotSupported``, which a command turns into
one line naming the kind, the hook and why): the extra tables it reads (``[actuators]``,
``[sensors]``), rules joining its parameters and ``[simulation]``, a sensor model, the
actuators as the linear analysis sees them, warnings on what was typed, the plant frozen
rigid (the baselines' designs, compare's bound), the batch hooks (``sim/batch.py``), the
paths of its furthest points, its figure, its Rerun recording, its live view, the command
channel of the environments and the socket, and the traces of compare's overlay figure.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, Protocol

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.errors import NotSupported, ParameterError
from wbc_mujoco.sensing.channels import Channel as CommandChannel
from wbc_mujoco.sensing.channels import command_channel
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.trajectory import Trajectory

if TYPE_CHECKING:
    from wbc_mujoco.controllers.rigid_motion import RigidMotion
    from wbc_mujoco.controllers.rigid_pd import RigidBody

__all__ = ["Channel", "CompareTrace", "Metrics", "PlantKind", "Reader"]

Channel = Callable[[], np.ndarray]  # a ground-truth channel: () -> (B, ...) now
CompareTrace = dict[str, Any]  # compare's overlay data of one run (``PlantKind.compare_trace``)


class Reader(ABC):
    """A kind's sensor reader: (B, nsensordata) -> Observation, and its compiled form."""

    @abstractmethod
    def read(self, sensordata: np.ndarray) -> Observation: ...

    def compiled(self) -> tuple[Any, Any]:
        """(its ``sim.compiled.parts.Part``, the ``ObsLayout`` of its observation vector): the
        same arithmetic in compiled code (``sim/compiled/readers.py``). ``Refusal`` (the run
        goes on in Python) where it has none, or for a subclass (it may read differently)."""
        from wbc_mujoco.sim.compiled.parts import Refusal

        raise Refusal(f"the reader {type(self).__name__} has no compiled form")


class Metrics(Protocol):
    """A kind's typed metrics of one run."""

    @property
    def furthest(self) -> list[str]:
        """The points whose settling the paper's claims are about."""
        ...

    @property
    def settling_time_s(self) -> float | None:
        """The run's settling time (``analysis/settling.py``: against the manoeuvre's bands, with the dwell)."""
        ...

    def as_dict(self) -> dict[str, Any]:
        """The JSON summary's ``metrics`` (its layout is documented in docs/json_summary.md)."""
        ...

    def hardware(self) -> dict[str, dict[str, Any]]:
        """What the run's hardware did, by group (``thrusters``, ``wheel``); empty for none."""
        ...

    def lines(self) -> list[str]:
        """The text table ``wbc-mujoco run`` prints."""
        ...


class PlantKind(ABC):
    """One kind of plant (see the module docstring).

    Attributes:
        name: the scenario's ``kind``.
        table: the scenario table that holds its parameters (``spacecraft``, ``chain``).
        axes: the controlled coordinates, which are also the reference's and the command's.
        angular_axes: those of ``axes`` that are angles (rad), for the input warnings.
        controllers: the ``[controller]`` types it accepts, name -> spec class.
        layout: the measurement layout of its observations (stability analysis).
        drawing: the name of its drawing layout (``planar``, ``line``, ``spatial``).
        extra_tables: top-level tables it reads besides its own (given to ``parse``).
    """

    name: str
    table: str
    axes: tuple[str, ...]
    angular_axes: tuple[str, ...] = ()
    controllers: Mapping[str, type]
    layout: Layout
    drawing: str
    extra_tables: tuple[str, ...] = ()

    def refuse(self, what: str, reason: str) -> NotSupported:
        """The package's one "not supported" for hook ``what`` of this kind."""
        return NotSupported(f"a {self.name} plant", what, reason)

    # --- required -----------------------------------------------------------------
    @abstractmethod
    def parse(self, table: dict[str, Any]) -> Any:
        """The kind's validated parameters from its scenario table (problems under ``table``)."""

    @abstractmethod
    def parameter_names(self, params: Any) -> list[str]:
        """The dotted names (``spacecraft.bus.mass_kg``) a sweep may vary."""

    @abstractmethod
    def get_parameter(self, params: Any, name: str) -> Any: ...

    @abstractmethod
    def with_parameters(self, params: Any, values: dict[str, Any]) -> Any:
        """params with dotted values set, validated (problems name the dotted field)."""

    @abstractmethod
    def model_name(self, params: Any) -> str: ...

    @abstractmethod
    def build(self, params: Any) -> mjcf.RootElement: ...

    @abstractmethod
    def compile(self, params: Any, sim: SimulationParams) -> mujoco.MjModel:
        """The compiled model with the run's step and integrator."""

    @abstractmethod
    def reader(self, model: mujoco.MjModel) -> Reader: ...

    @abstractmethod
    def actuator(self, params: Any) -> ActuatorModel:
        """The default actuator model (what the paper's case uses)."""

    @abstractmethod
    def truth(self, model: mujoco.MjModel, plant: Any, params: Any) -> dict[str, Channel]: ...

    @abstractmethod
    def meta(self, params: Any) -> dict[str, Any]:
        """What the sinks and metrics need to read the truth channels (names, tips, rest)."""

    @abstractmethod
    def target_qpos(self, model: mujoco.MjModel, params: Any, final: np.ndarray) -> np.ndarray:
        """qpos of the equilibrium the final reference asks for."""

    @abstractmethod
    def command_at_rest(self, params: Any, final: np.ndarray) -> np.ndarray:
        """The held command at that equilibrium."""

    @abstractmethod
    def metrics(self, traj: Trajectory) -> Metrics: ...

    @abstractmethod
    def metrics_from_dict(self, d: dict[str, Any]) -> Metrics: ...

    # --- checks and models, with defaults ---------------------------------------------
    def check(self, params: Any, controller: Any) -> list[ParameterError]:
        """Rules that join the plant and the controller tables (empty if they agree)."""
        return []

    def check_simulation(self, params: Any, sim: SimulationParams) -> list[ParameterError]:
        """Rules that join the plant and the ``[simulation]`` table (empty: none)."""
        return []

    def sanity(self, params: Any, controller: Any) -> list[Any]:
        """Warnings about what was typed (``analysis/sanity.SanityWarning``); none by default."""
        return []

    def sensor_model(self, model: mujoco.MjModel, params: Any, period_s: float) -> Any:
        """The sensor model in front of the reader (``sensing/``), or None: perfect sensors."""
        return None

    def sensors_timed(self, params: Any) -> bool:
        """Whether a sensor has its own sampling or delay (the linear analysis then refuses)."""
        return False

    def analysis_actuator(self, params: Any) -> ActuatorModel:
        """The actuators as the linear analysis sees them (default: the run's own)."""
        return self.actuator(params)

    def command_channel(self, params: Any) -> CommandChannel:
        """The command as the environments and the socket name it (forces per axis)."""
        return command_channel(self.axes, kinematic=False)

    # --- the plant frozen rigid (plants/baselines.py, studies/compare.py) ---------------
    def rigid_body(self, params: Any) -> RigidBody:
        """M (and J, the mass centre) of the plant frozen rigid."""
        raise self.refuse("rigid-body model", "no baseline designed on the rigid plant is offered for it")

    def rigid_motion(self, model: mujoco.MjModel, params: Any) -> RigidMotion:
        """Where every coordinate goes when the plant moves rigidly (the LQR oracle)."""
        raise self.refuse("rigid-motion model", "no oracle baseline is offered for it")

    # --- batches: variants that share one compiled model (sim/batch.py) ---------------
    @property
    def batches(self) -> bool:
        """Whether the kind gives the batch hooks (sweeps, Monte Carlo in one Batch)."""
        return type(self).batch_structure is not PlantKind.batch_structure

    def batch_structure(self, params: Any) -> Any:
        """What must be common to the variants of one batch (its ``==`` decides)."""
        raise self.refuse("batched models", "its variants run one by one")

    def batch_model_fields(self, model: mujoco.MjModel, params: Any) -> dict[str, np.ndarray]:
        raise self.refuse("batched models", "its variants run one by one")

    def batch_reader(self, model: mujoco.MjModel, fields: dict[str, np.ndarray]) -> Reader:
        raise self.refuse("batched models", "its variants run one by one")

    def recorded_masses(self, params: Any, every_mass: bool) -> list[str]:
        raise self.refuse("batched models", "its variants run one by one")

    # --- the sinks: what its runs look like ---------------------------------------------
    def tip_positions(self, traj: Trajectory) -> dict[str, np.ndarray]:
        """(N, d) path of each furthest point (an appendage's tip, the last mass)."""
        raise self.refuse("tip positions", "its trajectories name no tips")

    def compare_trace(self, traj: Trajectory, stride: int) -> CompareTrace:
        """Compare's overlay data of one run, every ``stride``-th sample: ``point`` (N, d) from
        its start, ``reference`` (N, d) where the reference would put it, ``label``, and, for
        a kind with an attitude, ``theta`` and ``theta_reference`` (N,)."""
        raise self.refuse("compare figure", "no overlay is drawn for it")

    def compare_panels(self) -> tuple[tuple[int, int], list[tuple[str, str]]]:
        """The overlay's grid (rows, columns) and its panels in order, (series, y label):
        ``point<i>``, ``command<i>`` or ``theta``."""
        raise self.refuse("compare figure", "no overlay is drawn for it")

    def family_value(self, params: Any, controller: Any, param: str) -> float | None:
        """The value of ``param`` (``m0``, ``k0``) of a run in a family of runs the report
        overlays (the paper's Figs. 3, 5, 6: ids ``..._m0_<v>``); None: not in one."""
        return None

    def is_ideal_reference(self, params: Any) -> bool:
        """Whether the run is the ideal actuator's, drawn dashed beside a family."""
        return False

    def figure(self, traj: Trajectory, title: str = "") -> Any:
        """The run's PNG figure (a matplotlib Figure; ``--plot``)."""
        raise self.refuse("figure", "no figure is drawn for it")

    def recorder(self) -> Callable[..., Any]:
        """The Rerun recording writer (``--rrd``): (traj, params, path, *, every, scenario)."""
        raise self.refuse("Rerun recording", "recordings are made for planar and six-DOF spacecraft")

    def disturbance_targets(self, params: Any) -> dict[str, str]:
        """The bodies a ``[[disturbances]]`` table may act on: name -> body (``bus``, the
        tips, every appendage node); with ``disturbance_planar``, what the kind's plane allows."""
        raise self.refuse("disturbances", "disturbances act on a spacecraft's bus or its appendage nodes")

    disturbance_planar: bool = False

    def live_view(self) -> Callable[..., Any]:
        """The live Rerun view of a run (``--live``): (target, scenario) -> a stream."""
        raise self.refuse("live view", "live views are made for planar spacecraft")
