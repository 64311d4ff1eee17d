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
Where the actuator model knows what it delivered better than the sensors (``delivered()``:
thrusters whose valves pulse within the period, while ``actuatorfrc`` holds the last
substep only), that is the observation's ``applied``.

Computation delay: with ``delay_steps`` D = n T + d (T the period in steps), the command
computed from the sensors at t_k reaches the actuators D steps later. The actuators are
then driven in the same periods shifted by D: the actuation stream is D idle steps, then
each command's drive in turn, and each control period consumes T steps of that stream,
splitting a drive's segments where a period ends. In period k the ctrl is u_(k-n-1) for
its first d steps and u_(k-n) after (``analysis/linearise.py`` linearises exactly this).
"""

from __future__ import annotations

import dataclasses
from collections import deque
from collections.abc import Callable, Iterator, Sequence

import mujoco
import numpy as np

from wbc_mujoco.actuators.base import ActuatorModel
from wbc_mujoco.config.checks import check_array
from wbc_mujoco.errors import ParameterError, UsageError
from wbc_mujoco.sensing.models import IdentitySensors, SensorModel
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.sim.health import HealthMonitor, warnings_seen
from wbc_mujoco.sim.plant import Plant
from wbc_mujoco.streams import seeds_for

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
            the controller never sees them. The actuator model's own ``channels()`` join them.
        delay_steps: computation delay between sensing and actuation, in physics steps.
        seeds: (B,) each simulation's seed for the actuator and sensor models (default 0).
        command_size: values per simulation in a command (``step`` refuses another
            width in one line); None: any.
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
        delay_steps: int = 0,
        seeds: Sequence[int] | np.ndarray | None = None,
        command_size: int | None = None,
        energy_balance: bool = True,
    ) -> None:
        if n_periods < 1:
            raise ParameterError("n_periods", n_periods, "must be at least one control period")
        if isinstance(delay_steps, bool) or not isinstance(delay_steps, (int, np.integer)) or delay_steps < 0:
            raise ParameterError("delay_steps", delay_steps, "must be a whole number of physics steps >= 0")
        self.plant = plant
        self.read = read
        self.actuator = actuator
        self.sensors = sensors if sensors is not None else IdentitySensors()
        self.n_periods, self.period_steps, self.period_s = n_periods, period_steps, period_s
        self.divergence_limit = divergence_limit
        self.coordinate_names = coordinate_names
        self.delay_steps = int(delay_steps)
        self.command_size = command_size
        self.seeds = seeds_for(0 if seeds is None else seeds, plant.nsim, "seeds")
        energy = bool(plant.model.opt.enableflags & mujoco.mjtEnableBit.mjENBL_ENERGY)
        # the work sum holds the ctrl of each period's end over the whole period: exact only undelayed
        # (and not where something outside the actuators works on the plant: a disturbance)
        self._energy = energy_balance and energy and actuator.exact_work and self.delay_steps == 0
        actuator.bind(plant)
        self.channels = {**(truth or {}), **getattr(actuator, "channels", dict)()}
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

    def reset(self, seeds: Sequence[int] | np.ndarray | None = None) -> Observation:
        """Start a run: the plant as given the first time (afterwards back to the model's
        initial state), fresh actuator and sensor models (from ``seeds``, (B,), if given,
        else the session's), the sensors read at t = 0."""
        if self._started:
            self.plant.reset()
        self._started = True
        self.k = 0
        if seeds is not None:  # one seed for every simulation, or one each
            self.seeds = seeds_for(seeds, self.plant.nsim, "seed")
        self.actuator.reset(self.seeds)
        self.sensors.reset(self.seeds)
        self._queue: deque[Iterator[int]] = deque()
        self._drive: Iterator[int] | None = None
        self._left = 0  # steps left of the current drive's current segment
        self._idle = self.delay_steps  # steps before the first command arrives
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
        # one value per axis and simulation; a NaN goes on to the health check (a divergence)
        command = check_array("command", command, self.plant.nsim, self.command_size, finite=False)
        if self.delay_steps == 0:
            for steps in self.actuator.drive(command, obs, self.period_steps):
                self.plant.advance(steps)
        else:
            self._queue.append(self.actuator.drive(command, obs, self.period_steps))
            self._consume(self.period_steps)
        assert self.health is not None
        self.health.hold(self.k, self.plant.ctrl)
        self.k += 1
        return self._sense()

    def _consume(self, steps: int) -> None:
        """Advance the physics ``steps`` steps along the delayed actuation stream."""
        while steps:
            if self._idle:
                take = min(self._idle, steps)
                self._idle -= take
            else:
                while not self._left:
                    if self._drive is None:
                        self._drive = self._queue.popleft()
                    self._left = next(self._drive, 0)  # the drive writes its inputs here
                    if not self._left:
                        self._drive = None  # done (its books closed): the next command's turn
                take = min(self._left, steps)
                self._left -= take
            self.plant.advance(take)
            steps -= take

    def advanced_to(self, k: int, obs: Observation) -> None:
        """Another driver of this session's plant (the compiled loop, ``sim/compiled``) ran
        the periods up to sample k, whose observation is obs; the session goes on from there."""
        self.k = k
        self._obs = obs

    def _sense(self) -> Observation:
        self.plant.sense()
        # a sensor model that overflows (a bias of 1e308, a quantum of 1e-320) gives inf or
        # NaN, which the health check below reports as a divergence: numpy need not warn
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            obs = self.read(self.sensors(self.time_s, self.plant.sensordata))
        delivered = self.actuator.delivered()
        if delivered is not None:
            obs = dataclasses.replace(obs, applied=delivered)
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
