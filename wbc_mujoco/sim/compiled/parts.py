"""What the compiled kernel is given for each piece of the loop: a code and its numbers.

The kernel (``kernel.py``) switches on small integer codes, one per compiled form of a
reader, a controller or an actuator model, and each form takes its constants from a
float64 and an int64 array. Keeping the kernel's signature fixed this way lets numba cache
one compiled kernel on disk for every combination, instead of one per combination and per
process.

The observation travels through the kernel as one float64 vector, laid out as

    [position (n) | applied (n) | interface (n) | moment about the bus centre (nmoment)
     | system com (ncom) | attitude quaternion (nattitude) | ORACLE qpos, qvel (nstate)]

``ObsLayout`` gives the offsets; the moment slot is there for every kind (one value in the
plane, three in six DOF), used where the kind's observation has one; the attitude slot
only where the kind senses a quaternion (six DOF).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "CHAIN_READER",
    "MOUNTED_READER",
    "COMPILED_SOURCES",
    "PLANAR_READER",
    "SPACECRAFT6_READER",
    "ObsLayout",
    "Part",
    "Refusal",
    "clear_stale_cache",
    "single_calibration",
]

_HERE = Path(__file__).resolve().parent
_STAMP = "wbc-compiled-sources.sha256"
# the files that hold compiled functions (the kernel inlines them all)
COMPILED_SOURCES = (
    "baselines.py", "blas.py", "capi.py", "controllers.py", "kernel.py", "readers.py", "sensors.py", "so3.py",
    "thrusters.py", "wheels.py",
)  # fmt: skip
# the codes of the compiled readers (``readers.read``), given by each kind's reader (``compiled()``)
PLANAR_READER = 0
CHAIN_READER = 1
SPACECRAFT6_READER = 2
MOUNTED_READER = 3  # the planar reader with the mounts' load cells (plants/appendages)


def clear_stale_cache(here: Path = _HERE, sources: tuple[str, ...] = COMPILED_SOURCES) -> bool:
    """Drop numba's on-disk cache of this package when any of its compiled sources changed.

    numba keys a cached function on its own file only, and the kernel inlines the readers
    and controllers of other files: an edit there would leave a stale kernel in the cache.
    A stamp of every compiled source's hash beside the cache makes any edit clear it all
    (numba then compiles afresh, once). Returns whether it cleared anything.
    """
    files = sorted(p for p in here.glob("*.py") if p.name in sources)
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in files)).hexdigest()
    cache = here / "__pycache__"
    stamp = cache / _STAMP
    try:
        if stamp.read_text(encoding="ascii") == digest:
            return False
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        stale = [*cache.glob("*.nbi"), *cache.glob("*.nbc")]
        for path in stale:
            path.unlink(missing_ok=True)
        stamp.write_text(digest, encoding="ascii")
    except OSError:  # a read-only install: numba caches elsewhere, and its sources do not change
        return False
    return bool(stale)


clear_stale_cache()


class Refusal(Exception):
    """A piece of the loop has no compiled form; the message says which and why."""


@dataclass(frozen=True)
class Part:
    """One compiled form's selection and constants.

    Attributes:
        code: which compiled form the kernel runs.
        f: its float64 constants.
        i: its int64 constants.
    """

    code: int
    f: np.ndarray
    i: np.ndarray

    @staticmethod
    def of(code: int, f: list[float] | np.ndarray, i: list[int] | np.ndarray) -> Part:
        f_arr = np.ascontiguousarray(f, dtype=np.float64).reshape(-1)
        i_arr = np.ascontiguousarray(i, dtype=np.int64).reshape(-1)
        # numba wants a non-empty array to type; a 1-element pad is never read
        return Part(code, f_arr if f_arr.size else np.zeros(1), i_arr if i_arr.size else np.zeros(1, np.int64))


@dataclass(frozen=True)
class ObsLayout:
    """Offsets of the observation vector for n axes, ncom mass-centre coordinates, a moment
    about the bus centre of nmoment values and an attitude quaternion of nattitude (0 or 4)."""

    n: int
    ncom: int
    moment_bus: bool
    nmoment: int = 1
    nattitude: int = 0
    nstate: int = 0  # an ORACLE's ground truth (qpos, qvel) at the end

    @property
    def position(self) -> slice:
        return slice(0, self.n)

    @property
    def applied(self) -> slice:
        return slice(self.n, 2 * self.n)

    @property
    def interface(self) -> slice:
        return slice(2 * self.n, 3 * self.n)

    @property
    def moment(self) -> int | slice:
        """The moment's index (one value, as the planar reader's (B,) moment) or slice."""
        start = 3 * self.n
        return start if self.nmoment == 1 else slice(start, start + self.nmoment)

    @property
    def com(self) -> slice:
        start = 3 * self.n + self.nmoment
        return slice(start, start + self.ncom)

    @property
    def attitude(self) -> slice | None:
        start = 3 * self.n + self.nmoment + self.ncom
        return slice(start, start + self.nattitude) if self.nattitude else None

    @property
    def state(self) -> int:
        """Where the ORACLE's (qpos, qvel) starts."""
        return 3 * self.n + self.nmoment + self.ncom + self.nattitude

    @property
    def size(self) -> int:
        return 3 * self.n + self.nmoment + self.ncom + self.nattitude + self.nstate


def single_calibration(values: np.ndarray, what: str) -> np.ndarray:
    """A reader's calibration of one simulation: (n,), or (1, n) from a batch of one."""
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 2 and arr.shape[0] == 1:
        arr = arr[0]
    if arr.ndim != 1:
        raise Refusal(f"the reader's {what} calibration is per simulation of a batch (compiled runs are one each)")
    return arr
