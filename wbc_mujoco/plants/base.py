"""The plant-kind protocol: everything that differs between kinds of plant, behind one face.

A kind (the scenario's ``kind``: ``chain``, ``spacecraft``, ...) is registered by name in
``plants/__init__.py``. Nothing outside a kind's own package asks which kind it has: it
asks the kind. A kind provides

* its parameters: the scenario table they come from, parsing and validation, the dotted
  names a sweep or a threshold may vary, and the ``[controller]`` types it accepts;
* its model: params -> MJCF (``dm_control.mjcf``), compiled and configured;
* its sensing: the reader (sensordata -> Observation) and the measurement layout the
  stability analysis flattens observations with;
* its default actuator model (``actuators/``);
* its ground truth: the channels recorded for checks and playback, never shown to the
  controller, and the run's metadata (element names the sinks need);
* its targets: the equilibrium the analysis linearises at, and the held command there;
* its typed metrics; and the name of its drawing layout for the sinks.

Optional hooks (the planar spacecraft has them; ``sim/run.py``, ``config/scenario.py`` and
``analysis/stability.py`` use them where present): ``extra_tables`` (top-level tables it
reads besides its own, given to ``parse`` as a second argument: ``[actuators]``,
``[sensors]``), ``check_simulation`` (rules joining its parameters and ``[simulation]``),
``sensor_model`` (the sensor model in front of its reader), ``analysis_actuator`` (the
actuators as the linear analysis sees them), and the batch hooks (``sim/batch.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Protocol

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.trajectory import Trajectory

__all__ = ["Channel", "Metrics", "PlantKind", "Reader"]

Channel = Callable[[], np.ndarray]  # a ground-truth channel: () -> (B, ...) now


class Reader(Protocol):
    """A kind's sensor reader: (B, nsensordata) -> Observation."""

    def read(self, sensordata: np.ndarray) -> Observation: ...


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

    def lines(self) -> list[str]:
        """The text table ``wbc-mujoco run`` prints."""
        ...


class PlantKind(Protocol):
    """One kind of plant (see the module docstring).

    Attributes:
        name: the scenario's ``kind``.
        table: the scenario table that holds its parameters (``spacecraft``, ``chain``).
        axes: the controlled coordinates, which are also the reference's and the command's.
        controllers: the ``[controller]`` types it accepts, name -> spec class.
        layout: the measurement layout of its observations (stability analysis).
        drawing: the name of its drawing layout (``planar``, ``line``) for the sinks.
    """

    name: str
    table: str
    axes: tuple[str, ...]
    controllers: Mapping[str, type]
    layout: Layout
    drawing: str

    def parse(self, table: dict[str, Any]) -> Any:
        """The kind's validated parameters from its scenario table (problems under ``table``)."""
        ...

    def check(self, params: Any, controller: Any) -> list[ParameterError]:
        """Rules that join the plant and the controller tables (empty if they agree)."""
        ...

    def parameter_names(self, params: Any) -> list[str]:
        """The dotted names (``spacecraft.bus.mass_kg``) a sweep may vary."""
        ...

    def get_parameter(self, params: Any, name: str) -> Any: ...

    def with_parameters(self, params: Any, values: dict[str, Any]) -> Any:
        """params with dotted values set, validated (problems name the dotted field)."""
        ...

    def model_name(self, params: Any) -> str: ...

    def build(self, params: Any) -> mjcf.RootElement: ...

    def compile(self, params: Any, sim: SimulationParams) -> mujoco.MjModel:
        """The compiled model with the run's step and integrator."""
        ...

    def reader(self, model: mujoco.MjModel) -> Reader: ...

    def actuator(self, params: Any) -> ActuatorModel:
        """The default actuator model (what the paper's case uses)."""
        ...

    def truth(self, model: mujoco.MjModel, plant: Any, params: Any) -> dict[str, Channel]: ...

    def meta(self, params: Any) -> dict[str, Any]:
        """What the sinks and metrics need to read the truth channels (names, tips, rest)."""
        ...

    def target_qpos(self, model: mujoco.MjModel, params: Any, final: np.ndarray) -> np.ndarray:
        """qpos of the equilibrium the final reference asks for."""
        ...

    def command_at_rest(self, params: Any, final: np.ndarray) -> np.ndarray:
        """The held command at that equilibrium."""
        ...

    def metrics(self, traj: Trajectory) -> Metrics: ...

    def metrics_from_dict(self, d: dict[str, Any]) -> Metrics: ...
