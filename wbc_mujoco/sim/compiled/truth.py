"""The ground-truth channels of a session as gathers the kernel can record.

A kind's truth channels are closures over live views of the plant (``kind.truth``). The
compiled loop records what they would return without calling them each period: it writes
a distinct marker value into every element of the MjData fields a channel may read
(``TRUTH_FIELDS``), calls each channel once, and reads back which element each output came
from. A channel whose outputs are not all such markers (it computes something else, or
reads another field) has no compiled form and the run stays in Python. The fields are
restored bit for bit afterwards.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from wbc_mujoco.sim.compiled.kernel import TRUTH_FIELDS
from wbc_mujoco.sim.compiled.parts import Refusal

__all__ = ["TruthGather", "probe_truth"]

_SOURCES = TRUTH_FIELDS[:-1]  # the real fields; the last code is the energy total
_SPACING = 2.0**24  # marker of element j of field f: (f + 1) 2^24 + j + 1/4, exact in a double


@dataclass(frozen=True)
class TruthGather:
    """Truth column j is field ``field[j]``'s element ``index[j]``; channels are column ranges.

    Attributes:
        field: (ncol,) codes into ``TRUTH_FIELDS``.
        index: (ncol,) flat element indices.
        channels: (name, shape of one sample (1, ...), first column, end column) per channel.
    """

    field: np.ndarray
    index: np.ndarray
    channels: tuple[tuple[str, tuple[int, ...], int, int], ...]

    def split(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        """(samples, ncol) recorded columns -> name -> (samples, 1, ...), as ``run_loop`` records them."""
        return {name: rows[:, a:b].reshape(len(rows), *shape) for name, shape, a, b in self.channels}


def probe_truth(data: mujoco.MjData, channels: dict[str, object]) -> TruthGather:
    """Which MjData element each truth channel reports (see the module docstring)."""
    saved = {name: getattr(data, name).copy() for name in _SOURCES}
    lookup: dict[float, tuple[int, int]] = {}
    try:
        for code, name in enumerate(_SOURCES):
            arr = getattr(data, name)
            markers = (code + 1) * _SPACING + np.arange(arr.size) + 0.25
            arr.reshape(-1)[:] = markers
            lookup.update({float(v): (code, j) for j, v in enumerate(markers)})
        lookup[float(data.energy.sum())] = (len(TRUTH_FIELDS) - 1, 0)  # a sum of markers ends in .5
        fields, indices, layout = [], [], []
        for name, channel in channels.items():
            out = np.asarray(channel())  # type: ignore[operator]
            if out.dtype != np.float64 or out.ndim < 1 or out.shape[0] != 1:
                raise Refusal(f"the truth channel {name!r} is not a (1, ...) float array of one simulation")
            start = len(fields)
            for v in out.reshape(-1):
                hit = lookup.get(float(v))
                if hit is None:
                    raise Refusal(f"the truth channel {name!r} is not a gather of {', '.join(_SOURCES)}")
                fields.append(hit[0])
                indices.append(hit[1])
            layout.append((name, out.shape, start, len(fields)))
    finally:
        for name, value in saved.items():
            getattr(data, name)[...] = value
    return TruthGather(
        np.array(fields, dtype=np.int64).reshape(-1) if fields else np.zeros(1, np.int64),
        np.array(indices, dtype=np.int64).reshape(-1) if indices else np.zeros(1, np.int64),
        tuple(layout),
    )
