"""The thruster actuator model: wrench command -> allocation -> modulation -> thruster ctrl.

An ``ActuatorModel`` for a controller whose command is the wrench on the bus, world axes,
moment about the bus centre (the ideal motors' command): (f_x, f_y, M_z) on a planar bus,
(f, M) on a six-DOF one. Each control period it

1. allocates the command with the bus attitude the observation reports (the sensed angle,
   or the sensed quaternion in 6-D: an attitude-knowledge error becomes an allocation
   error); with ``moment = False`` the moment is left to another actuator (a reaction
   wheel) and only the force is allocated;
2. modulates the thrusts: pulse-width modulation, a Schmitt trigger, or none
   (``throttled``: each thruster holds its allocated thrust over the period);
3. writes each segment's *true* thrust into the thrusters' ctrl columns and yields its
   steps. True thrust = nominal x (1 + e_i): e_i is each thruster's thrust error, a
   common bias plus a per-thruster normal draw from the run's actuator stream, truncated
   where the thrust would be negative (``thrust_error_problems``);
4. books, per thruster, the true impulse, on-time and firings (valve openings), and the
   period's true average thrust (truth channels, for the metrics and the recording).

``delivered()`` is what the flight software *knows* it delivered over the period, the
``applied`` the controller integrates (``knowledge``):

* ``measured``: the true period-average wrench, as an ideal force measurement reports it
  (thrust errors and valve lag included): the paper's "measured actuator force";
* ``commanded``: what a real spacecraft knows, commanded on-time x nominal thrust; the
  thrust errors and valve lag are invisible to it.

Either is turned into world axes with the allocation's (sensed) attitude, held over the
period; a bus turning within the period moves the true world force by O(omega T).

Valve lag: MuJoCo integrates each thruster's first-order filter (``dyntype="filter"``);
the model tracks the same filter in closed form, segment by segment, impulse
``u D + (x0 - u) tau (1 - exp(-D / tau))`` over a segment of length D at target u from
state x0, so its books agree with the engine to RK4's local error (h/tau)^5 / 120.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Final

import numpy as np

from wbc_mujoco.actuators.allocation import Allocation, ThrustAllocator
from wbc_mujoco.actuators.modulation import PulseWidthModulator, PwmParams, SchmittParams, SchmittTrigger, Segment
from wbc_mujoco.actuators.thrusters import ThrusterSet, rotation, spatial_rotation
from wbc_mujoco.config.checks import check_bool, check_choice, check_finite, check_non_negative
from wbc_mujoco.errors import ParameterError, Problems, UsageError
from wbc_mujoco.sensing.observation import Observation
from wbc_mujoco.streams import ACTUATORS, generators

if TYPE_CHECKING:
    from wbc_mujoco.sim.plant import Plant

__all__ = ["KNOWLEDGE", "ThrusterDrive", "bus_to_world", "thrust_error_problems"]

KNOWLEDGE: Final = ("measured", "commanded")
THETA_COLUMN: Final = 2  # Observation.position: (x, y, theta)


def bus_to_world(obs: Observation, spatial: bool) -> np.ndarray:
    """(B, d, d) the wrench's rotation from bus to world axes by the sensed attitude: the
    planar bus angle, or a six-DOF bus's quaternion (``Observation.attitude``)."""
    if not spatial:
        return rotation(np.asarray(obs.position)[:, THETA_COLUMN])
    if obs.attitude is None:
        raise UsageError("six-DOF thrusters need the sensed attitude quaternion (Observation.attitude)")
    return spatial_rotation(obs.attitude)


def thrust_error_problems(bias: float, std: float) -> list[ParameterError]:
    """The thrust errors' range (both finite, std >= 0): a true thrust is nominal x (1 + e),
    e = bias + a normal of that std truncated where the thrust would be negative. The bias
    must be above -1, and zero thrust at least one std below the mean (std <= 1 + bias), so
    that the truncation cuts at most 16 % of the normal (it stays a perturbation)."""
    if bias <= -1:
        return [ParameterError("thrust_error_bias", bias, "must be above -1 (-100 %)")]
    if std > 1 + bias:
        return [
            ParameterError(
                "thrust_error_std",
                std,
                f"must be at most 1 + thrust_error_bias (= {1 + bias:g}): the errors are a normal truncated "
                "at -100 % (no negative thrust), cut at one standard deviation at the least",
            )
        ]
    return []


class ThrusterDrive:
    """Body-fixed thrusters behind the actuator-model protocol (module docstring).

    Args:
        thrusters: the set; thruster ``name`` is the MuJoCo actuator of that name.
        modulation: ``PwmParams``, ``SchmittParams`` or None (throttled, held).
        knowledge: ``measured`` or ``commanded`` (what ``delivered()`` reports).
        thrust_error_bias: common thrust error, a fraction of nominal (0.05: 5 % high).
        thrust_error_std: standard deviation of each thruster's own error (fraction).
        moment: allocate the moment too (False: a wheel holds the attitude).
        priority: at saturation, the ``moment`` first or the wrench's ``direction``
            (actuators/allocation.py).
    """

    exact_work: Final = False  # site forces: their work is not ctrl . dL

    def __init__(
        self,
        thrusters: ThrusterSet,
        modulation: PwmParams | SchmittParams | None = None,
        knowledge: str = "measured",
        thrust_error_bias: float = 0.0,
        thrust_error_std: float = 0.0,
        moment: bool = True,
        priority: str = "moment",
    ) -> None:
        p = Problems()
        p.check(check_choice, "knowledge", knowledge, KNOWLEDGE)
        bias_ok = p.check(check_finite, "thrust_error_bias", thrust_error_bias)
        if p.check(check_non_negative, "thrust_error_std", thrust_error_std) and bias_ok:
            for err in thrust_error_problems(thrust_error_bias, thrust_error_std):
                p.add(err)
        p.check(check_bool, "moment", moment)
        if not isinstance(modulation, (PwmParams, SchmittParams, type(None))):
            p.add(ParameterError("modulation", modulation, "must be PwmParams, SchmittParams or None"))
        p.raise_if_any()
        self.thrusters = thrusters
        self.modulation, self.knowledge, self.moment = modulation, knowledge, moment
        self.error_bias, self.error_std = float(thrust_error_bias), float(thrust_error_std)
        self.allocator = ThrustAllocator(thrusters, priority=priority)
        self.matrix = self.allocator.matrix
        self.size = thrusters.wrench_size
        self.moment_rows = [i for i in range(self.size) if i not in thrusters.force_rows]
        self.tau_s = thrusters.response_time_s
        self._ctrl: np.ndarray | None = None
        self._seeds: np.ndarray | None = None

    def bind(self, plant: Plant) -> None:
        """Take the plant's live ctrl, the thrusters' columns and the physics step."""
        model = plant.model
        self.ids = np.array([model.actuator(name).id for name in self.thrusters.names])
        self.timestep_s = float(model.opt.timestep)
        self.nsim = plant.nsim
        self._ctrl = plant.ctrl
        self.modulator: PulseWidthModulator | SchmittTrigger | None = None
        if isinstance(self.modulation, PwmParams):
            self.modulator = PulseWidthModulator(self.thrusters.max_thrust_n, self.timestep_s, self.modulation)
        elif isinstance(self.modulation, SchmittParams):
            self.modulator = SchmittTrigger(self.thrusters.max_thrust_n, self.modulation)
        self.reset()

    def reset(self, seeds: np.ndarray | None = None) -> None:
        """Fresh books and modulator; each simulation's thrust errors from its seed."""
        if self._ctrl is None:
            return
        if seeds is not None:
            self._seeds = np.asarray(seeds, dtype=int)
        seeds_now = self._seeds if self._seeds is not None else np.zeros(self.nsim, dtype=int)
        n, b = self.thrusters.count, self.nsim
        draws = np.stack([self._draws(g, n) for g in generators(seeds_now, ACTUATORS)])
        self.scale = 1.0 + self.error_bias + self.error_std * draws  # (B, n) true / nominal thrust
        if self.modulator is not None:
            self.modulator.reset()
        self.thrust_n = np.zeros((b, n))  # true period-average thrust, last period [N]
        self.impulse_ns = np.zeros((b, n))  # true impulse since reset [N s]
        self.on_s = np.zeros((b, n))  # commanded on-time since reset [s]
        self.firings = np.zeros((b, n))  # valve openings since reset
        self.undelivered = np.zeros((b, self.size))  # allocation shortfall, last period (request frame)
        self._known = np.zeros((b, self.size))
        self._open = np.zeros((b, n), dtype=bool)
        self._filter = np.zeros((b, n))  # the valves' first-order state [N]

    def _draws(self, generator: np.random.Generator, n: int) -> np.ndarray:
        """(n,) standard normal draws, each redrawn while its thrust would be negative: the
        thrust errors are a normal truncated at -100 % (``thrust_error_problems`` keeps a
        redraw's chance at most 16 %); a draw that needs none is the plain normal's."""
        draws = generator.standard_normal(n)
        bad = 1.0 + self.error_bias + self.error_std * draws < 0
        while bad.any():
            draws[bad] = generator.standard_normal(int(bad.sum()))
            bad = 1.0 + self.error_bias + self.error_std * draws < 0
        return draws

    def channels(self) -> dict[str, Callable[[], np.ndarray]]:
        """Ground truth this model keeps, name -> () -> (B, ...), recorded every period."""
        return {
            "thrust_n": lambda: self.thrust_n,
            "thruster_impulse_ns": lambda: self.impulse_ns,
            "thruster_on_s": lambda: self.on_s,
            "thruster_firings": lambda: self.firings,
            "thrust_undelivered": lambda: self.undelivered,
        }

    def allocate(self, command: np.ndarray, obs: Observation, to_world: np.ndarray | None = None) -> Allocation:
        wrench = np.array(command, dtype=float, copy=True)
        if not self.moment:
            wrench[:, self.moment_rows] = 0.0
        if to_world is None:
            to_world = bus_to_world(obs, self.thrusters.spatial)
        return self.allocator(wrench, to_world=to_world)

    def _segment(self, steps: int, nominal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(true impulse, nominal impulse) (B, n) of one segment; advances the valve filters."""
        duration = steps * self.timestep_s
        true = nominal * self.scale
        lagged = self.tau_s > 0
        impulse = true * duration
        if lagged.any():
            decay = np.exp(-duration / np.where(lagged, self.tau_s, 1.0))
            tail = (self._filter - true) * self.tau_s * (1.0 - decay)
            impulse = np.where(lagged, impulse + tail, impulse)
            self._filter = np.where(lagged, true + (self._filter - true) * decay, true)
        opened = (nominal > 0) & ~self._open
        self.firings += opened
        self._open = nominal > 0
        self.on_s += self._open * duration
        return impulse, nominal * duration

    def drive(self, command: np.ndarray, obs: Observation, period_steps: int) -> Iterator[int]:
        """Write the thrusters' true ctrl for each segment of the period and yield its steps."""
        if self._ctrl is None:
            raise UsageError("bind() the thruster model to a plant first")
        to_world = bus_to_world(obs, self.thrusters.spatial)
        allocation = self.allocate(command, obs, to_world)
        self.undelivered = allocation.undelivered
        segments: list[Segment] = (
            [(period_steps, allocation.thrust_n)]
            if self.modulator is None
            else self.modulator.schedule(allocation.thrust_n, period_steps)
        )
        true_ns, nominal_ns = np.zeros_like(self.thrust_n), np.zeros_like(self.thrust_n)
        for steps, nominal in segments:
            true, known = self._segment(steps, nominal)
            true_ns += true
            nominal_ns += known
        period_s = period_steps * self.timestep_s
        self.thrust_n = true_ns / period_s
        self.impulse_ns = self.impulse_ns + true_ns
        average = self.thrust_n if self.knowledge == "measured" else nominal_ns / period_s
        self._known = np.einsum("bij,bj->bi", to_world, average @ self.matrix.T)
        for steps, nominal in segments:
            self._ctrl[:, self.ids] = nominal * self.scale
            yield steps

    def delivered(self) -> np.ndarray:
        """(B, d) the wrench the spacecraft knows it delivered over the last period (world
        axes, moment about the bus centre; ``knowledge``)."""
        return self._known
