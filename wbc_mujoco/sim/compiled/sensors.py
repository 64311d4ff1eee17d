"""The sensor model between MuJoCo's ``sensordata`` and the reader, for the compiled kernel.

``IdentitySensors`` (and a ``SensorNoiseModel`` with nothing on) is no model at all: the
reader reads ``sensordata``. A ``SensorNoiseModel`` runs as ``kernel._noise``, its
arithmetic operation for operation; its randomness is the model's own: the normals of every
call are drawn before the run from a fresh generator of the simulation's seed, in the
model's own blocks (``BLOCK`` calls of every noisy channel per ``standard_normal`` call), so
call k gets the very numbers the Python model's call k gets. Any other sensor model (or a
subclass: it may compute differently) has no compiled form.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.sensing.models import IdentitySensors
from wbc_mujoco.sensing.noise import BLOCK, SensorNoiseModel
from wbc_mujoco.sim.compiled.kernel import NO_SENSOR_MODEL, SENSOR_NOISE
from wbc_mujoco.sim.compiled.parts import Refusal
from wbc_mujoco.streams import SENSORS, generators

__all__ = ["MAX_DRAWS_BYTES", "SensorPart", "sensor_part"]

MAX_DRAWS_BYTES: Final = 256 * 2**20  # the normals of a whole run are held at once


@dataclass(frozen=True)
class SensorPart:
    """The session's sensor model as the kernel runs it (``model`` None: none)."""

    model: SensorNoiseModel | None

    def start(self, n_samples: int, n_sensordata: int) -> tuple[Any, ...]:
        """The kernel's arguments for a run of n_samples readings, from the model as its
        session's reset left it (its seeds): code, ints, floats, draws, walk, held, ring,
        the call count and the buffer of the reported sensordata."""
        pad, count = np.zeros(1), np.zeros(1, np.int64)
        if self.model is None:
            return (NO_SENSOR_MODEL, count, pad, np.zeros((1, 1)), pad, pad, pad, count, pad)
        m = self.model
        timing = m._timing
        nc = m.columns.size
        ints = [nc, m._white.size, m._walking.size, m._quantised.size, int(m.timed), int(m._ranged), timing.length]
        ints += [*m.columns, *m._white, *m._walking, *m._quantised, *timing.interval, *timing.delay]
        floats = np.concatenate([m.bias, m.white_std, m.walk_std, m.quantum, m.low, m.high])
        n = m._white.size + m._walking.size
        if n:
            seeds = m._seeds if m._seeds is not None else np.zeros(1, dtype=int)
            (generator,) = generators(seeds, SENSORS)
            blocks = -(-n_samples // BLOCK)
            draws = np.concatenate([generator.standard_normal((BLOCK, n)) for _ in range(blocks)])
        else:
            draws = np.zeros((1, 1))
        ring = np.zeros(max(1, timing.length * nc))
        state = (np.zeros(max(1, nc)), np.zeros(max(1, nc)), ring, np.zeros(1, np.int64), np.zeros(n_sensordata))
        return (SENSOR_NOISE, np.array(ints, dtype=np.int64), floats, draws, *state)


def sensor_part(session: Any) -> SensorPart:
    """The compiled form of the session's sensor model, or ``Refusal``."""
    sensors = session.sensors
    if type(sensors) is IdentitySensors:
        return SensorPart(None)
    if type(sensors) is not SensorNoiseModel:
        raise Refusal(f"the sensor model {type(sensors).__name__} has no compiled form")
    if sensors.identity:
        return SensorPart(None)
    if session.plant.nsim != 1:
        raise Refusal("the compiled sensor model runs one simulation")
    n = sensors._white.size + sensors._walking.size
    calls = session.n_periods + 1
    if n and (-(-calls // BLOCK) * BLOCK) * n * 8 > MAX_DRAWS_BYTES:
        raise Refusal(f"the sensor noise of {calls} readings x {n} channels is too long to draw before the run")
    return SensorPart(sensors)
