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
from numba import njit

from wbc_mujoco.sensing.models import IdentitySensors
from wbc_mujoco.sensing.noise import BLOCK, SensorNoiseModel
from wbc_mujoco.sim.compiled.parts import Refusal
from wbc_mujoco.streams import SENSORS, generators

__all__ = ["MAX_DRAWS_BYTES", "NO_SENSOR_MODEL", "SENSOR_NOISE", "SensorPart", "sensor_part"]

MAX_DRAWS_BYTES: Final = 256 * 2**20  # the normals of a whole run are held at once
NO_SENSOR_MODEL: Final = 0  # the reader reads sensordata as MuJoCo left it
SENSOR_NOISE: Final = 1  # sensing/noise.SensorNoiseModel between them


@njit(nogil=True, cache=True)
def _noise(sd, out, ni, nf, draws, walk, held, ring, count):  # type: ignore[no-untyped-def]
    """One call of ``SensorNoiseModel`` (and its ``SampleHoldDelay``): out = sd with the
    model's columns replaced, operation for operation as the numpy model does them.

    ni: ncols, n_white, n_walk, n_quantised, timed, ranged, ring length, then the columns,
    the white, walking and quantised channel indices, each channel's interval and delay;
    nf: bias, white std, walk std, quantum, low, high (ncols each); draws: the normals of
    every call, as the model's generator gives them; count[0]: the calls so far."""
    nc, nw, nk, nq, timed, ranged, length = ni[0], ni[1], ni[2], ni[3], ni[4], ni[5], ni[6]
    cols = ni[7 : 7 + nc]
    white = ni[7 + nc : 7 + nc + nw]
    walking = ni[7 + nc + nw : 7 + nc + nw + nk]
    quantised = ni[7 + nc + nw + nk : 7 + nc + nw + nk + nq]
    interval = ni[7 + nc + nw + nk + nq : 7 + 2 * nc + nw + nk + nq]
    delay = ni[7 + 2 * nc + nw + nk + nq : 7 + 3 * nc + nw + nk + nq]
    bias, white_std, walk_std = nf[0:nc], nf[nc : 2 * nc], nf[2 * nc : 3 * nc]
    quantum, low, high = nf[3 * nc : 4 * nc], nf[4 * nc : 5 * nc], nf[5 * nc : 6 * nc]
    calls = count[0]
    for j in range(sd.size):
        out[j] = sd[j]
    value = np.empty(nc)
    for c in range(nc):
        value[c] = sd[cols[c]] + bias[c]
    if nw or nk:
        row = draws[calls]
        if nk and calls > 0:  # walk_0 = 0: increments from the second call on
            for a in range(nk):
                walk[walking[a]] += walk_std[walking[a]] * row[nw + a]
        for c in range(nc):
            value[c] += walk[c]
        for a in range(nw):
            value[white[a]] += white_std[white[a]] * row[a]
    for a in range(nq):
        q = quantum[quantised[a]]
        value[quantised[a]] = q * np.rint(value[quantised[a]] / q)
    if ranged:
        for c in range(nc):  # np.clip: maximum then minimum, a NaN stays NaN
            v = value[c]
            v = low[c] if v < low[c] else v
            value[c] = high[c] if v > high[c] else v
    count[0] = calls + 1
    if not timed:
        for c in range(nc):
            out[cols[c]] = value[c]
        return
    if calls == 0:  # the first sample stands in for the past
        for c in range(nc):
            held[c] = value[c]
        for slot in range(length):
            for c in range(nc):
                ring[slot * nc + c] = held[c]
    else:
        for c in range(nc):
            if calls % interval[c] == 0:
                held[c] = value[c]
    for c in range(nc):
        ring[(calls % length) * nc + c] = held[c]
    for c in range(nc):
        out[cols[c]] = ring[((calls - delay[c]) % length) * nc + c]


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
