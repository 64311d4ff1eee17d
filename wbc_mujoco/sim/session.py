"""A steppable closed loop, the plant's side of it: ``reset()``, ``observe()``, ``step(command)``.

The session owns the physics (a plant), the sensor model and the kind's reader in front of
the controller, the actuator model behind it, and the health checks. It never calls a
controller: whoever drives it does (``run_loop``, the sweeps, a dm_env or Gymnasium
environment, an external controller over a socket), one control period per ``step``:

    obs = session.reset()
    while not session.done:
        obs = session.step(controller(session.time_s, obs))

Each step gives the actuator model the command, lets it write the engine's inputs and
advance the physics over the period, then makes the sensors current (``Plant.sense``),
passes ``sensordata`` through the sensor model and the reader, and checks the run's health.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.sensing.models import IdentitySensors, SensorModel
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.health import HealthMonitor, warnings_seen
from wbc_mujoco.sim.plant import Plant

__all__ = ["Channel", "Session"]

Channel = Callable[[], np.ndarray]


class Session:
    """One closed loop's plant side, stepped one control period at a time.

    Args:
        plant: the physics, in its initial state.
        read: the kind's reader, (B, nsensordata) -> Observation.
        actuator: the actuator model (bound to the plant here).
        n_periods: control periods in the run (the horizon).
        period_steps: physics steps per control period.
        period_s: the control period (period_steps * timestep).
        divergence_limit: bound on |bus coordinate| (m, rad) beyond which a sim diverged.
        coordinate_names: names of the bus coordinates, for divergence messages.
        sensors: the sensor model (default: perfect sensors).
        truth: ground-truth channels, name -> () -> (B, ...), for recording and checks;
            the controller never sees them.
    """

    def __init__(
        self,
        plant: Plant,
        read: Callable[[np.ndarray], Observation],
        actuator: ActuatorModel,
        *,
        n_periods: int,
        period_steps: int,
        period_s: float,
        divergence_limit: float = 1e3,
        coordinate_names: tuple[str, ...] = ("x", "y", "theta"),
        sensors: SensorModel | None = None,
        truth: dict[str, Channel] | None = None,
    ) -> None:
        if n_periods < 1:
            raise ParameterError("n_periods", n_periods, "must be at least one control period")
        self.plant = plant
        self.read = read
        self.actuator = actuator
        self.sensors = sensors if sensors is not None else IdentitySensors()
        self.n_periods, self.period_steps, self.period_s = n_periods, period_steps, period_s
        self.divergence_limit = divergence_limit
        self.coordinate_names = coordinate_names
        self.channels = truth or {}
        energy = bool(plant.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY)
        self._energy = energy and actuator.exact_work
        actuator.bind(plant)
        self.k = 0
        self.health: HealthMonitor | None = None
        self._obs: Observation | None = None
        self._started = False

    @property
    def time_s(self) -> float:
        """Simulated time of the current sample, t_k = k T."""
        return self.k * self.period_s

    @property
    def done(self) -> bool:
        """The horizon is reached, or every simulation has diverged."""
        return self.k >= self.n_periods or self.all_diverged

    @property
    def all_diverged(self) -> bool:
        return self.health is not None and self.health.all_diverged

    def reset(self, seed: int | None = None) -> Observation:
        """Start a run: the plant as given the first time (afterwards back to the model's
        initial state), fresh actuator and sensor models, the sensors read at t = 0."""
        if self._started:
            self.plant.reset()
        self._started = True
        self.k = 0
        self.actuator.reset()
        self.sensors.reset(seed)
        self.health = HealthMonitor(
            self.plant, self.n_periods, self.divergence_limit, self.coordinate_names, self._energy
        )
        return self._sense()

    def observe(self) -> Observation:
        """What the sensors report now (the observation of the current sample)."""
        if self._obs is None:
            raise UsageError("call reset() before observe() or step()")
        return self._obs

    def step(self, command: np.ndarray) -> Observation:
        """Apply a (B, n_command) command over one control period; the next observation."""
        obs = self.observe()
        if self.k >= self.n_periods:
            raise UsageError(f"the run is over (horizon of {self.n_periods} periods reached); call reset()")
        for steps in self.actuator.drive(command, obs, self.period_steps):
            self.plant.advance(steps)
        assert self.health is not None
        self.health.hold(self.k, self.plant.ctrl)
        self.k += 1
        return self._sense()

    def advanced_to(self, k: int, obs: Observation) -> None:
        """Another driver of this session's plant (the compiled loop, ``sim/compiled``) ran
        the periods up to sample k, whose observation is obs; the session goes on from there."""
        self.k = k
        self._obs = obs

    def _sense(self) -> Observation:
        self.plant.sense()
        obs = self.read(self.sensors(self.time_s, self.plant.sensordata))
        self._obs = obs
        assert self.health is not None
        self.health.check(self.k, obs)
        return obs

    def truth(self) -> dict[str, np.ndarray]:
        """The ground-truth channels now, name -> (B, ...) (never shown to the controller)."""
        return {name: channel() for name, channel in self.channels.items()}

    def warnings(self) -> list[dict[str, int]]:
        """Per simulation, the MuJoCo warnings seen so far (name -> count)."""
        return warnings_seen(self.plant.warning_counts())
