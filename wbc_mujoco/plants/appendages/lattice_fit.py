"""A lattice panel given by its physical data: the springs fitted to the modes an engineer knows.

    [[spacecraft.appendages]]
    side = "right"
    panel_mass_kg = 12.0        # the whole panel
    length_m = 3.0
    first_bending_hz = 0.6      # bus clamped, in-plane (y)
    first_axial_hz = 4.0        # bus clamped, along the panel (x)
    damping_ratio = 0.005       # of the first bending mode (default 0)
    # segments = 6              # optional: else the fewest (2 to 16) that reach the two modes

The lattice is the paper's (``plants/planar/lattice.py``): n square segments of side
l = length_m / n, point masses panel_mass_kg / (2 n), horizontals kx, verticals ky, diagonals
kd, root springs from the bus bar (its height is the bus's). The verticals keep Table 1's
ratio to the diagonals (``KY_OVER_KD`` = 0.8); kx and kd are fitted. Every frequency scales
as sqrt(stiffness), so the fit is one root in r = kx / kd (the ratio of the first axial to
the first bending frequency, which rises with kx / kd), then one scale. The clamped
eigenproblem is the lattice's own (K = sum k u u^T of each spring at rest, M diagonal),
independent of MuJoCo; ``wbc-mujoco modes --clamped`` finds the same frequencies (the
tests hold it to 1e-6). The damping of every spring (one value, ``damping_ns_per_m``) is
fitted so that the first bending mode has the damping ratio asked for.

The first bending mode is the mode with the largest effective mass along y (bus clamped),
the first axial the one with the largest along x: the modes a base-shake test finds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import scipy.optimize

from wbc_mujoco.config.checks import MAX_SEGMENTS, check_count, check_non_negative, check_positive
from wbc_mujoco.errors import ParameterError, Problems

__all__ = [
    "KY_OVER_KD",
    "MAX_FITTED_SEGMENTS",
    "PHYSICAL_KEYS",
    "LatticeFit",
    "PanelData",
    "clamped_lattice",
    "fit_lattice",
]

KY_OVER_KD: Final = 0.8  # Table 1: ky / kd = 8 kN/m / 10 kN/m
PHYSICAL_KEYS: Final = ("panel_mass_kg", "length_m", "first_bending_hz", "first_axial_hz", "damping_ratio")
SPRING_KEYS: Final = ("mass_kg", "gap_m", "kx_n_per_m", "ky_n_per_m", "kd_n_per_m", "damping_ns_per_m")
_RATIO_RANGE: Final = (1e-4, 1e4)  # kx / kd searched
_SAMPLES: Final = 41
MAX_FITTED_SEGMENTS: Final = 16  # the automatic search stops here (each count costs 41 eigenproblems)
_MAX_ZETA: Final = 0.5
ROOT_TOL: Final = 1e-10  # relative error of the frequency ratio at an accepted root


@dataclass(frozen=True)
class PanelData:
    """What an engineer knows of a panel (see the module docstring); units in the names."""

    panel_mass_kg: float
    length_m: float
    first_bending_hz: float
    first_axial_hz: float
    damping_ratio: float = 0.0
    segments: int | None = None

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("panel_mass_kg", "length_m", "first_bending_hz", "first_axial_hz"):
            p.check(check_positive, name, getattr(self, name))
        if p.check(check_non_negative, "damping_ratio", self.damping_ratio) and self.damping_ratio >= _MAX_ZETA:
            p.add(ParameterError("damping_ratio", self.damping_ratio, f"must be below {_MAX_ZETA}"))
        if self.segments is not None:
            p.check(check_count, "segments", self.segments, 1, MAX_SEGMENTS)
        p.raise_if_any()


@dataclass(frozen=True)
class LatticeFit:
    """The fitted lattice: what the panel becomes, and what it was fitted to."""

    data: PanelData
    segments: int
    mass_kg: float
    gap_m: float
    kx_n_per_m: float
    ky_n_per_m: float
    kd_n_per_m: float
    damping_ns_per_m: float
    segments_fitted: bool

    def springs(self) -> dict[str, Any]:
        """The AppendageParams fields (side apart)."""
        return {
            "segments": self.segments,
            "mass_kg": self.mass_kg,
            "gap_m": self.gap_m,
            "kx_n_per_m": self.kx_n_per_m,
            "ky_n_per_m": self.ky_n_per_m,
            "kd_n_per_m": self.kd_n_per_m,
            "damping_ns_per_m": self.damping_ns_per_m,
        }

    def as_dict(self) -> dict[str, Any]:
        given = {k: getattr(self.data, k) for k in PHYSICAL_KEYS}
        return {"given": given, "fitted": self.springs(), "segments_fitted": self.segments_fitted}

    def text(self) -> str:
        how = "fitted" if self.segments_fitted else "given"
        return (
            f"{self.segments} segments ({how}) of l = {self.gap_m:.6g} m, m = {self.mass_kg:.6g} kg each mass, "
            f"kx {self.kx_n_per_m:.6g}, ky {self.ky_n_per_m:.6g}, kd {self.kd_n_per_m:.6g} N/m, "
            f"damping {self.damping_ns_per_m:.4g} N s/m, for bending {self.data.first_bending_hz:g} Hz, "
            f"axial {self.data.first_axial_hz:g} Hz, zeta {self.data.damping_ratio:g}"
        )


def clamped_lattice(
    segments: int, gap_m: float, bar_height_m: float, mass_kg: float, kx: float, ky: float, kd: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, S) of the bus-clamped lattice: M, K (2 n_nodes square, DOF (x, y) per node,
    column by column, top row first) and S (n_springs, 2 n_nodes): each spring's unit
    direction on its ends, so the spring-space damping b S^T S is the panel's damping."""

    def pos(j: int, top: bool) -> np.ndarray:
        half = (bar_height_m if j == 0 else gap_m) / 2.0
        return np.array([j * gap_m, half if top else -half])

    def index(j: int, top: bool) -> int | None:
        return None if j == 0 else 2 * ((j - 1) * 2 + (0 if top else 1))

    n = 4 * segments
    rows, stiffness = [], []
    for j in range(1, segments + 1):
        ends = [((j - 1, True), (j, True), kx), ((j - 1, False), (j, False), kx)]
        ends += [((j - 1, False), (j, True), kd), ((j - 1, True), (j, False), kd), ((j, True), (j, False), ky)]
        for a, b, k in ends:
            u = pos(*b) - pos(*a)
            u /= np.linalg.norm(u)
            row = np.zeros(n)
            for node, sign in ((a, -1.0), (b, 1.0)):
                i = index(*node)
                if i is not None:
                    row[i : i + 2] = sign * u
            rows.append(row)
            stiffness.append(k)
    s = np.array(rows)
    return np.eye(n) * mass_kg, s.T @ (np.array(stiffness)[:, None] * s), s


def _first_modes(m: np.ndarray, k: np.ndarray) -> tuple[float, float]:
    """(first bending, first axial) frequencies [Hz]: the modes with the largest effective
    mass along y and along x (the modes a base-shake test of the panel finds)."""
    w2, v = np.linalg.eigh(k / m[0, 0])  # M = m I: phi^T M phi = m, so L^2 / m is the effective mass
    f = np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi)
    along_x, along_y = v[0::2].sum(axis=0) ** 2, v[1::2].sum(axis=0) ** 2
    return float(f[int(np.argmax(along_y))]), float(f[int(np.argmax(along_x))])


def _ratio(r: float, n: int, gap: float, bar: float, mass: float) -> float:
    m, k, _ = clamped_lattice(n, gap, bar, mass, r, KY_OVER_KD, 1.0)
    bending, axial = _first_modes(m, k)
    return axial / bending


def _solve(data: PanelData, n: int, bar: float, reach: list[float]) -> LatticeFit | None:
    gap, mass = data.length_m / n, data.panel_mass_kg / (2 * n)
    target = data.first_axial_hz / data.first_bending_hz
    grid = np.geomspace(*_RATIO_RANGE, _SAMPLES)
    values = np.array([_ratio(r, n, gap, bar, mass) for r in grid]) - target
    if np.any(np.isfinite(values)):
        reach += [float(np.nanmin(values)) + target, float(np.nanmax(values)) + target]

    def error(x: float) -> float:
        return _ratio(x, n, gap, bar, mass) - target

    r = None
    for i in range(len(grid) - 1):  # a sign change may also be a jump of the dominant mode: check the root
        if not (np.isfinite(values[i]) and np.isfinite(values[i + 1]) and values[i] * values[i + 1] <= 0):
            continue
        root = scipy.optimize.brentq(error, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14)
        if abs(error(root)) <= ROOT_TOL * target:
            r = root
            break
    if r is None:
        return None
    m, k, s = clamped_lattice(n, gap, bar, mass, r, KY_OVER_KD, 1.0)
    scale = (data.first_bending_hz / _first_modes(m, k)[0]) ** 2  # kd
    kd = scale
    damping = _fit_damping(data, m, k * scale, s)
    return LatticeFit(data, n, mass, gap, r * kd, KY_OVER_KD * kd, kd, damping, data.segments is None)


def _fit_damping(data: PanelData, m: np.ndarray, k: np.ndarray, s: np.ndarray) -> float:
    if data.damping_ratio == 0.0:
        return 0.0
    from wbc_mujoco.analysis.structure_modes import damping_ratios  # no MuJoCo: numpy only

    w2, v = np.linalg.eigh(k / m[0, 0])
    first = int(np.argmax(v[1::2].sum(axis=0) ** 2))  # the first bending mode (largest effective mass along y)
    w, shape = math.sqrt(w2[first]), v[:, first : first + 1] / math.sqrt(m[0, 0])
    c_unit = s.T @ s

    def zeta(b: float) -> float:
        return float(damping_ratios(m, k, b * c_unit, np.array([w]), shape)[0]) - data.damping_ratio

    guess = 2 * data.damping_ratio * w * float(m[0, 0])
    high = guess
    while zeta(high) < 0:
        high *= 2.0
    return float(scipy.optimize.brentq(zeta, 0.0, high, xtol=1e-15, rtol=1e-13))


def fit_lattice(data: PanelData, bar_height_m: float) -> LatticeFit:
    """The lattice whose bus-clamped first bending and first axial modes are data's.

    Raises:
        ParameterError: no lattice of the given (or of any) segment count reaches the ratio
            of the two frequencies (the field and the reachable range named).
    """
    counts = [data.segments] if data.segments is not None else list(range(2, MAX_FITTED_SEGMENTS + 1))
    reach: list[float] = []
    for n in counts:
        fit = _solve(data, n, bar_height_m, reach)
        if fit is not None:
            return fit
    ratio = data.first_axial_hz / data.first_bending_hz
    where = (
        f"with {data.segments} segments" if data.segments is not None else f"with 2 to {MAX_FITTED_SEGMENTS} segments"
    )
    raise ParameterError(
        "first_axial_hz",
        data.first_axial_hz,
        f"is {ratio:.4g} x first_bending_hz; a lattice {where} reaches "
        f"{min(reach, default=math.nan):.4g} to {max(reach, default=math.nan):.4g} x (give another segment count)",
    )
