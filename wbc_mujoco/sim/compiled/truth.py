"""The ground-truth channels of a session as sums of MjData elements the kernel can record.

A kind's truth channels are closures over live views of the plant (``kind.truth``). The
compiled loop records what they would return without calling them each period: every
output column is a weighted sum of elements of the MjData fields a channel may read
(``TRUTH_FIELDS``), found once, before the run, by probing the channels themselves:

* markers: a distinct value is written into every element of those fields and each
  channel called once; an output that is one of the markers, and under the same markers
  shuffled among the elements still that element's, is that element (a gather, weight 1,
  most channels: a mean of neighbours is the middle one's marker, but not when shuffled);
* the other channels are probed linearly: with every field zero the channel must give
  zero, then each field that moves the output when all its elements are one is probed
  element by element (a one there, zeros elsewhere) for its weights (the tip, the mean of
  two nodes; the energy, a sum);
* at the markers again, each column's weighted sum, taken in the kernel's order, must give
  the channel's own output to round-off (``ROUNDING``); a channel that computes anything
  else (a product, a square) is off by the markers' own size, and one that no MjData
  element moves reads some other state: those have no compiled form and the run stays in
  Python — unless the state is a compiled actuator's, which records its channels itself
  (``provided``: the wheels' ``wheel_limited``).

The sums are bitwise the Python channel's where it adds few terms with weights of one or a
power of two: 0.5 (a + b) = 0.5 a + 0.5 b in floating point (a scaling by a power of two
commutes with rounding), and a sum of ones in index order is numpy's for a few terms (the
tips, the energy); a factor shared by the terms (a wheel's momentum, I (a + b)) or a BLAS
dot may round differently in the last bit. The fields are restored bit for bit afterwards.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import mujoco
import numpy as np

from wbc_mujoco.sim.compiled.kernel import TRUTH_FIELDS
from wbc_mujoco.sim.compiled.parts import Refusal

__all__ = ["ACTUATOR_STATE", "TruthGather", "probe_truth"]

ACTUATOR_STATE: Final = len(TRUTH_FIELDS)  # the kernel's field of a compiled actuator's own state
# a channel's own order of the same sum (I (a + b) against I a + I b, a BLAS dot) is within
# (terms - 1) eps of the sum of |terms|; a product or a square is off by the markers' size
ROUNDING: Final = 64 * float(np.finfo(float).eps)
_SPACING = 2.0**24  # marker of element j of field f: (f + 1) 2^24 + j + 1/4, exact in a double
_SHUFFLE_SEED = 20261222  # any fixed seed: the probe is deterministic
_MAX_TERMS = 64  # more terms than this in one column is not a gather-like channel
Terms = list[tuple[int, int, float]]  # one column's (field code, element, weight)


@dataclass(frozen=True)
class TruthGather:
    """Truth column j is sum over terms t in [start[j], start[j + 1]) of weight[t] times
    element ``index[t]`` of field ``field[t]``; channels are column ranges.

    Attributes:
        field: (nterm,) codes into ``TRUTH_FIELDS``.
        index: (nterm,) flat element indices.
        weight: (nterm,) each term's factor.
        start: (ncol + 1,) each column's first term.
        channels: (name, shape of one sample (1, ...), first column, end column) per channel.
    """

    field: np.ndarray
    index: np.ndarray
    weight: np.ndarray
    start: np.ndarray
    channels: tuple[tuple[str, tuple[int, ...], int, int], ...]

    @property
    def ncol(self) -> int:
        return len(self.start) - 1

    def split(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        """(samples, ncol) recorded columns -> name -> (samples, 1, ...), as ``run_loop`` records them."""
        return {name: rows[:, a:b].reshape(len(rows), *shape) for name, shape, a, b in self.channels}


def _output(name: str, channel: object) -> np.ndarray:
    out = np.asarray(channel())  # type: ignore[operator]
    if out.dtype != np.float64 or out.ndim < 1 or out.shape[0] != 1:
        raise Refusal(f"the truth channel {name!r} is not a (1, ...) float array of one simulation")
    return out


def _weighted(terms: Terms, values: list[np.ndarray]) -> float:
    """A column's sum in the kernel's order (``kernel._record``)."""
    v = 0.0
    for f, j, w in terms:
        v += w * float(values[f][j])
    return v


def _linear_terms(name: str, channel: object, fields: list[np.ndarray], size: int) -> list[Terms]:
    """Each output's (field, element, weight) terms, by probing the channel at zero and at
    unit elements (the fields' flat views ``fields`` are zero on entry and on return)."""
    if np.any(_output(name, channel) != 0.0):
        raise Refusal(f"the truth channel {name!r} is not a sum of {', '.join(TRUTH_FIELDS)} (it is not zero at zero)")
    terms: list[Terms] = [[] for _ in range(size)]
    for code, flat in enumerate(fields):
        flat[:] = 1.0
        moved = np.any(_output(name, channel) != 0.0)
        flat[:] = 0.0
        if not moved:
            continue
        for j in range(flat.size):
            flat[j] = 1.0
            out = _output(name, channel).reshape(-1)
            flat[j] = 0.0
            for col in np.flatnonzero(out):
                terms[col].append((code, j, float(out[col])))
    if any(not t for t in terms):  # zero whatever MjData holds: it reads something else (an actuator's state)
        raise Refusal(f"the truth channel {name!r} does not follow {', '.join(TRUTH_FIELDS)}")
    if any(len(t) > _MAX_TERMS for t in terms):
        raise Refusal(f"the truth channel {name!r} sums more than {_MAX_TERMS} elements per value")
    return terms


def probe_truth(
    data: mujoco.MjData, channels: dict[str, object], provided: dict[str, tuple[int, ...]] | None = None
) -> TruthGather:
    """The elements and weights each truth channel reports (see the module docstring).

    Args:
        data: the plant's MjData (restored afterwards).
        channels: name -> channel.
        provided: the channels a compiled actuator form records itself: name -> their
            elements of its state vector (``ACTUATOR_STATE``, the kernel's last field).
    """
    provided = provided or {}
    saved = {name: getattr(data, name).copy() for name in TRUTH_FIELDS}
    flats = [getattr(data, name).reshape(-1) for name in TRUTH_FIELDS]
    markers = [(code + 1) * _SPACING + np.arange(flat.size) + 0.25 for code, flat in enumerate(flats)]
    lookup = {float(v): (code, j) for code, m in enumerate(markers) for j, v in enumerate(m)}
    # the same values shuffled: a mean of neighbours' markers is the middle one's marker (the
    # six-DOF modal tip, the mean of five consecutive bodies, read as the third body); under
    # the shuffled markers it is not, while a gather reads its own element's again
    shuffle = np.random.default_rng(_SHUFFLE_SEED)
    shuffled = [(code + 1) * _SPACING + shuffle.permutation(flat.size) + 0.25 for code, flat in enumerate(flats)]

    def set_markers(values: list[np.ndarray] = markers) -> None:
        for flat, m in zip(flats, values, strict=True):
            flat[:] = m

    try:
        set_markers(shuffled)
        again_shuffled = {name: _output(name, channel).reshape(-1).copy() for name, channel in channels.items()}
        set_markers()
        outputs = {name: _output(name, channel) for name, channel in channels.items()}
        columns: list[Terms] = []
        layout = []
        for name, channel in channels.items():
            out = outputs[name]
            if name in provided:  # the actuator form's own state, element for element
                if out.size != len(provided[name]):
                    count = len(provided[name])
                    raise Refusal(f"the truth channel {name!r} has {out.size} values, its compiled form {count}")
                cols = [[(ACTUATOR_STATE, j, 1.0)] for j in provided[name]]
                layout.append((name, out.shape, len(columns), len(columns) + len(cols)))
                columns += cols
                continue
            values = out.reshape(-1)
            hits = [lookup.get(float(v)) for v in values]
            gather = all(h is not None for h in hits) and all(
                h is not None and float(v) == float(shuffled[h[0]][h[1]])
                for h, v in zip(hits, again_shuffled[name], strict=True)
            )
            if gather:
                cols = [[(h[0], h[1], 1.0)] for h in hits if h is not None]
            else:
                for flat in flats:
                    flat[:] = 0.0
                cols = _linear_terms(name, channel, flats, values.size)
                set_markers()
                again = np.array([_weighted(t, markers) for t in cols])
                size = np.array([sum(abs(w * markers[f][j]) for f, j, w in t) for t in cols])
                if not np.all(np.abs(again - values) <= ROUNDING * size):
                    raise Refusal(f"the truth channel {name!r} is not a sum of {', '.join(TRUTH_FIELDS)}")
            layout.append((name, out.shape, len(columns), len(columns) + len(cols)))
            columns += cols
    finally:
        for name, value in saved.items():
            getattr(data, name)[...] = value
    terms = [t for col in columns for t in col]
    start = np.cumsum([0] + [len(col) for col in columns]).astype(np.int64)
    pad = not terms  # numba wants non-empty arrays to type; a pad is never read
    return TruthGather(
        np.array([0] if pad else [t[0] for t in terms], dtype=np.int64),
        np.array([0] if pad else [t[1] for t in terms], dtype=np.int64),
        np.array([0.0] if pad else [t[2] for t in terms], dtype=np.float64),
        start,
        tuple(layout),
    )
