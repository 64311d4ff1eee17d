"""External disturbances on the spacecraft: the ``[[disturbances]]`` tables of a scenario.

Each is a force and a torque, world axes, applied at the mass centre of one body (the bus,
or a named appendage node: ``tip_left``, ``tip_right``, or any node the kind names) through
MuJoCo's ``xfrc_applied``, so nothing on the spacecraft measures it: the bus's sensors see
only what it does to the bus and to the root springs, as they would a docking or capture
load, a thruster plume, or a wheel's imbalance.

Shapes (``type``), each from ``start_s``:

* ``impulse``: ``force_n`` / ``torque_nm`` held for ``duration_s`` (a short rectangle: the
  impulse is amplitude x duration, reported in the metrics);
* ``step``: held for ``duration_s`` (default: to the end of the run);
* ``sinusoid``: amplitude x sin(2 pi phase + phase_deg), the phase of a tone at
  ``frequency_hz`` or, with ``frequency_end_hz``, of a linear sweep from one to the other
  over ``duration_s`` (a chirp, phase 2 pi (f0 t + (f1 - f0) t^2 / (2 D))); two tables at
  90 deg make a rotating force (a wheel's static imbalance);
* ``random``: band-limited white noise, each component a normal of standard deviation
  ``force_n`` / ``torque_nm`` drawn afresh every 1 / (2 ``bandwidth_hz``) s and held: a
  one-sided PSD of about sigma^2 / bandwidth up to ``bandwidth_hz`` (seeded: the run's
  seed, its own stream ``DISTURBANCES``).

The value is held over each physics step (the step's start), like an actuator's ctrl.
``DisturbedPlant`` wraps a plant: it writes ``xfrc_applied`` before each step (splitting an
``advance`` where a piecewise-constant disturbance starts or stops, step by step while a
sinusoid or a random one is on), and clears it on reset. A disturbed run's energy balance
is not checked (the disturbance's work is not an actuator's). The compiled loop writes
the same values from a table of every physics step made by ``_write`` in ``advance``'s own
chunks before the run (``sim/compiled/loop._disturbance_table``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.checks import (
    check_choice,
    check_finite,
    check_list,
    check_name,
    check_non_negative,
    check_positive,
)
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.streams import generators

__all__ = ["DISTURBANCES", "TYPES", "DisturbanceParams", "DisturbedPlant", "parse_disturbances"]

TYPES: Final = ("impulse", "step", "sinusoid", "random")
DISTURBANCES: Final = 2  # its random stream (streams.py: SENSORS 0, ACTUATORS 1)


@dataclass(frozen=True)
class DisturbanceParams:
    """One ``[[disturbances]]`` table (module docstring).

    Attributes:
        type: ``impulse``, ``step``, ``sinusoid`` or ``random``.
        at: the body it acts on: ``bus`` or an appendage node the kind names.
        force_n: (x, y, z) force [N], world axes (the random one's standard deviations).
        torque_nm: (x, y, z) torque [N m], world axes.
        start_s: when it starts [s].
        duration_s: how long it lasts [s] (required for an impulse and a sweep; None: to the end).
        frequency_hz: a sinusoid's frequency (its start frequency, for a sweep) [Hz].
        frequency_end_hz: a sweep's end frequency [Hz] (None: a pure tone).
        bandwidth_hz: a random one's band [Hz].
        phase_deg: a sinusoid's phase at its start [deg].
        name: its name in the metrics (default: ``{type}_{index}``).
    """

    type: str
    at: str = "bus"
    force_n: tuple[float, ...] = (0.0, 0.0, 0.0)
    torque_nm: tuple[float, ...] = (0.0, 0.0, 0.0)
    start_s: float = 0.0
    duration_s: float | None = None
    frequency_hz: float | None = None
    frequency_end_hz: float | None = None
    bandwidth_hz: float | None = None
    phase_deg: float = 0.0
    name: str | None = None

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "type", self.type, TYPES)
        p.check(check_name, "at", self.at)
        for field in ("force_n", "torque_nm"):
            vector = p.attempt(check_list, field, getattr(self, field), 3, 3, "components (x, y, z), world axes")
            if vector is not None and all(p.check(check_finite, f"{field}[{i}]", v) for i, v in enumerate(vector)):
                object.__setattr__(self, field, tuple(float(v) for v in vector))
        p.check(check_non_negative, "start_s", self.start_s)
        p.check(check_finite, "phase_deg", self.phase_deg)
        if self.duration_s is not None:
            p.check(check_positive, "duration_s", self.duration_s)
        for field in ("frequency_hz", "frequency_end_hz", "bandwidth_hz"):
            if getattr(self, field) is not None:
                p.check(check_positive, field, getattr(self, field))
        if self.name is not None:
            p.check(check_name, "name", self.name)
        if not p:
            if self.type == "impulse" and self.duration_s is None:
                p.add(
                    ParameterError("duration_s", None, "an impulse needs its length (e.g. 0.1 s: amplitude x length)")
                )
            if self.type == "sinusoid" and self.frequency_hz is None:
                p.add(ParameterError("frequency_hz", None, "a sinusoid needs its frequency [Hz]"))
            if self.type == "sinusoid" and self.frequency_end_hz is not None and self.duration_s is None:
                p.add(
                    ParameterError(
                        "duration_s", None, "a sweep needs its length (from frequency_hz to frequency_end_hz)"
                    )
                )
            if self.type == "random" and self.bandwidth_hz is None:
                p.add(ParameterError("bandwidth_hz", None, "a random disturbance needs its band [Hz]"))
            for field in ("frequency_hz", "frequency_end_hz"):
                if getattr(self, field) is not None and self.type != "sinusoid":
                    p.add(ParameterError(field, getattr(self, field), 'is for type = "sinusoid" only'))
            if self.phase_deg and self.type != "sinusoid":
                p.add(ParameterError("phase_deg", self.phase_deg, 'is for type = "sinusoid" only'))
            if self.bandwidth_hz is not None and self.type != "random":
                p.add(ParameterError("bandwidth_hz", self.bandwidth_hz, 'is for type = "random" only'))
            if not any(self.force_n) and not any(self.torque_nm):
                p.add(ParameterError("force_n", list(self.force_n), "a disturbance needs a force or a torque"))
        p.raise_if_any()

    @property
    def end_s(self) -> float:
        return math.inf if self.duration_s is None else self.start_s + self.duration_s

    @property
    def held(self) -> bool:
        """Piecewise constant (an impulse or a step): written only where it starts and stops."""
        return self.type in ("impulse", "step")

    def shape(self, t: np.ndarray) -> np.ndarray:
        """(n,) the deterministic shape's factor at times t (1 while a held one is on)."""
        on = (t >= self.start_s) & (t < self.end_s)
        if self.type != "sinusoid":
            return on.astype(float)
        tau = t - self.start_s
        f0 = float(self.frequency_hz)  # type: ignore[arg-type]
        sweep = 0.0 if self.frequency_end_hz is None else (self.frequency_end_hz - f0) / float(self.duration_s)  # type: ignore[arg-type]
        phase = 2.0 * math.pi * (f0 * tau + 0.5 * sweep * tau**2) + math.radians(self.phase_deg)
        return np.where(on, np.sin(phase), 0.0)

    def impulse(self) -> tuple[list[float], list[float]]:
        """An impulse's (N s, N m s); of a step, per second."""
        d = self.duration_s or 1.0
        return [f * d for f in self.force_n], [m * d for m in self.torque_nm]


def parse_disturbances(raw: object, targets: dict[str, str], planar: bool | None) -> tuple[DisturbanceParams, ...]:
    """The ``[[disturbances]]`` array, each problem under ``disturbances[i].field``.

    Args:
        raw: the file's value.
        targets: the names ``at`` may take -> body names (the kind's ``disturbance_targets``).
        planar: True for a planar spacecraft (force in x, y and torque about z only).
    """
    from wbc_mujoco.config.schema import construct, fields

    if not isinstance(raw, list) or not all(isinstance(e, dict) for e in raw):
        raise ParameterError("disturbances", raw, "must be an array of tables [[disturbances]]")
    problems = Problems()
    out = []
    for i, entry in enumerate(raw):
        where = f"disturbances[{i}]"
        made = problems.attempt(lambda e=entry, w=where: construct(DisturbanceParams, e, w, fields(DisturbanceParams)))
        if made is None:
            continue
        if made.at not in targets:
            problems.add(ParameterError(f"{where}.at", made.at, f"must be one of {', '.join(sorted(targets))}"))
        if planar and (made.force_n[2] or made.torque_nm[0] or made.torque_nm[1]):
            problems.add(
                ParameterError(
                    f"{where}.force_n",
                    [*made.force_n, *made.torque_nm],
                    "a planar spacecraft takes (x, y) force and z torque only",
                )
            )
        out.append(made)
    names = [d.name or f"{d.type}_{i}" for i, d in enumerate(out)]
    if len(set(names)) != len(names):
        problems.add(ParameterError("disturbances", names, "names must differ"))
    problems.raise_if_any()
    return tuple(out)


def disturbance_names(disturbances: tuple[DisturbanceParams, ...]) -> list[str]:
    return [d.name or f"{d.type}_{i}" for i, d in enumerate(disturbances)]


class DisturbedPlant:
    """A plant whose bodies feel the disturbances (module docstring); everything else is
    the wrapped plant's.

    Args:
        plant: the plant (single or batch).
        disturbances: the tables.
        bodies: each disturbance's body id.
        seeds: (B,) each simulation's seed (the random ones' streams).
    """

    def __init__(self, plant: Any, disturbances: tuple[DisturbanceParams, ...], bodies: list[int], seeds: Any) -> None:
        self.inner = plant
        self.disturbances = disturbances
        self.bodies = np.asarray(bodies, dtype=int)
        self.timestep_s = float(plant.model.opt.timestep)
        self._xfrc = plant.bind("xfrc_applied")
        self._seeds = np.asarray(seeds, dtype=int).reshape(-1)
        self.reset_disturbances()

    # --- the plant protocol, forwarded ------------------------------------------------------
    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)

    def reset(self) -> None:
        self.inner.reset()
        self.reset_disturbances()

    def sense(self) -> None:
        self.inner.sense()

    def reseed(self, seeds: Any) -> None:
        self._seeds = np.asarray(seeds, dtype=int).reshape(-1)
        self.reset_disturbances()

    def reset_disturbances(self) -> None:
        self.step_index = 0
        self._xfrc[...] = 0.0
        random = any(d.type == "random" for d in self.disturbances)
        self._gens = generators(self._seeds, DISTURBANCES) if random else []
        self._draws: dict[int, tuple[int, np.ndarray]] = {}

    def _steps(self, d: DisturbanceParams) -> tuple[int, float]:
        """(first step, first step after) of a disturbance: on at step k where start <= k < stop
        (whole steps: a value is held over each step, like an actuator's ctrl)."""
        start = math.ceil(d.start_s / self.timestep_s - 1e-9)
        stop = math.inf if d.duration_s is None else math.ceil(d.end_s / self.timestep_s - 1e-9)
        return start, stop

    def _random_value(self, index: int, d: DisturbanceParams, k: int) -> np.ndarray:
        """(B, 6) the random disturbance's held sample at step k (redrawn every hold)."""
        hold = max(1, round(1.0 / (2.0 * float(d.bandwidth_hz)) / self.timestep_s))  # type: ignore[arg-type]
        sample = (k - self._steps(d)[0]) // hold
        last = self._draws.get(index)
        if last is None or last[0] != sample:
            normals = np.stack([g.standard_normal(6) for g in self._gens])  # one draw per simulation
            last = (sample, normals)
            self._draws[index] = last
        return last[1] * np.array([*d.force_n, *d.torque_nm])

    def _write(self, k: int) -> None:
        self._xfrc[...] = 0.0
        t = k * self.timestep_s
        for index, (d, body) in enumerate(zip(self.disturbances, self.bodies, strict=True)):
            start, stop = self._steps(d)
            if not start <= k < stop:
                continue
            if d.type == "random":
                self._xfrc[:, body, :] += self._random_value(index, d, k)
            else:
                factor = 1.0 if d.held else float(d.shape(np.array([max(t, d.start_s)]))[0])
                self._xfrc[:, body, :] += factor * np.array([*d.force_n, *d.torque_nm])

    def _varying(self, k: int) -> bool:
        return any(not d.held and self._steps(d)[0] <= k < self._steps(d)[1] for d in self.disturbances)

    def _next_change(self, k: int) -> float:
        """The next step after k where a disturbance starts or stops."""
        return min((x for d in self.disturbances for x in self._steps(d) if x > k), default=math.inf)

    def advance(self, nstep: int) -> None:
        while nstep:
            k = self.step_index
            self._write(k)
            until = self._next_change(k)
            take = 1 if self._varying(k) else (nstep if math.isinf(until) else min(nstep, int(until) - k))
            self.inner.advance(take)
            self.step_index += take
            nstep -= take
