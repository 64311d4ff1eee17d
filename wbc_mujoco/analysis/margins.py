"""Gain, phase, delay and modulus margins of each loop of the discrete closed loop.

Each loop i is broken at its actuator command, the others closed (``loops.py``), and its
return ratio L_i(z) = -K_i (z I - F_o)^-1 G_i is evaluated on the unit circle z = e^(j w T),
0 < w T <= pi, from the state space (``Response``: a complex Schur form of F_o, its
defective blocks split off and the rest summed over residues, checked against a triangular
solve; at the 50-300 states of these loops a transfer-function polynomial, as
python-control's discrete margins build, loses every digit). The grid is log-spaced from
``F_MIN_HZ`` to the Nyquist frequency, with points added close to every open-loop pole
whose peak is narrow (an undamped flexible mode is a spike narrower than any uniform
grid), and each event found on it is refined by Brent's method:

* **gain margin**: at a phase crossover (Im L = 0, Re L < 0) the loop closes with gain
  k = 1 / |L|; ``gain_db`` is the smallest k > 1 (20 log10 k), ``lower_gain_db`` the largest
  k < 1 (a conditionally stable loop goes unstable when its gain falls that far; below
  ``LOWER_FLOOR``, -60 dB, it is an undamped mode that only a loop opened to zero leaves
  undamped, and is not reported);
* **phase margin**: 180 deg + arg L at each gain crossover (|L| = 1), wrapped to
  [-180, 180); ``phase_deg`` is the one smallest in size, ``crossover_hz`` its frequency,
  ``crossovers_hz`` every one. A negative one sits at a crossover beside an undamped mode
  (the locus passes the mode's pole on the circle): there a phase LEAD of that size closes
  the loop on -1, a lag of 360 deg less does;
* **delay margin**: a delay tau multiplies L by e^(-j w tau), so loop i closes on -1 at
  tau = ((arg L + pi) mod 2 pi) / w at each crossover; ``delay_s`` is the smallest. It is
  exact for delays of whole control periods (z^-m = e^(-j w m T) on the circle) and, for a
  fraction of a period (a zero-order hold shifted within the period), to first order;
* **modulus margin**: the peak of the sensitivity |1 / (1 + L)| (``modulus_db``, dB, and
  ``modulus_hz``); the distance of L from -1 is its inverse;
* **flexible modes**: each structural mode of the plant (an oscillatory eigenvalue of Phi on
  the physical states, above the rigid modes) that loop i's command reaches, with the peak
  |L| within ``MODE_BAND`` of its frequency: **gain-stabilised** below 0 dB (the loop cannot
  destabilise it whatever its phase), **phase-stabilised** at or above (its stability rests
  on the loop's phase there).

The margins say what they say only where the nominal closed loop is stable (``stable``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq, minimize_scalar

from wbc_mujoco.analysis.flexible_modes import RIGID_RAD_S, UNCONTROLLABLE_TOL, OpenLoop
from wbc_mujoco.analysis.loops import Loops, scenario_loops
from wbc_mujoco.analysis.modes import STABLE_TOL_PER_S, modes_of
from wbc_mujoco.analysis.stability import analysable

__all__ = [
    "F_MIN_HZ",
    "MODE_BAND",
    "FlexModeGain",
    "LoopMargins",
    "Response",
    "frequency_response",
    "loop_margins",
    "margins_of",
    "scenario_margins",
    "worst",
]

F_MIN_HZ: Final = 1e-3  # the lowest frequency looked at (a crossover below it is not found)
POINTS_PER_DECADE: Final = 150
NARROW: Final = 0.02  # a pole whose peak is narrower than this, (1 - |z|) / arg z: points added next to it
POLE_OFFSETS: Final = np.logspace(-6, -1.7, 10)  # relative offsets of the added points either side
MODE_BAND: Final = 0.03  # a mode's peak is looked for within +-3 % of its frequency
REAL_TOL: Final = 1e-6  # a phase crossover: |Im L| below this fraction of |L| at the root
MODULUS_TOL: Final = 1e-9
CLUSTER: Final = 1e-3  # |z - 1| or |z| below this: solved directly (defective blocks)
CHECKS: Final = 7
MODAL_TOL: Final = 1e-7  # the residue sum against the triangular solve, relative (or absolute below 1)
LOWER_FLOOR: Final = 1e-3  # a lower gain margin below -60 dB: an undamped mode only zero gain leaves open


class Response:
    """The return ratio L(e^(j theta)) = -k (e^(j theta) I - F_o)^-1 g of one broken loop.

    The complex Schur form T = Q^H F_o Q is split by a Sylvester solve into the block of the
    eigenvalues at z = 1 and z = 0 (rigid modes, integrators, delay states: defective, so
    solved directly, a few states) and the rest (the structure and the controller's modes:
    distinct, summed over their residues, O(n) per frequency). Where that split is not
    accurate (checked against the triangular solve at ``CHECKS`` frequencies to
    ``MODAL_TOL``) every frequency is a triangular solve of the whole form.
    """

    def __init__(self, f_o: np.ndarray, g: np.ndarray, k: np.ndarray) -> None:
        self._g, self._k = g.astype(complex), k.astype(complex)
        t, q = sla.schur(f_o.astype(complex), output="complex")
        self.t, self.b, self.c = t, q.conj().T @ self._g, self._k @ q
        self.poles = np.diag(t)
        self.eye = np.eye(t.shape[0])
        self.modal = self._split(f_o)

    def _split(self, f_o: np.ndarray) -> tuple[Any, ...] | None:
        def special(x: complex) -> bool:
            return abs(x - 1.0) < CLUSTER or abs(x) < CLUSTER

        t, q, m = sla.schur(f_o.astype(complex), output="complex", sort=special)
        b, c = q.conj().T @ self._g, self._k @ q
        try:
            x = sla.solve_sylvester(t[:m, :m], -t[m:, m:], -t[:m, m:]) if 0 < m < t.shape[0] else np.zeros((m, 0))
            mu, w = np.linalg.eig(t[m:, m:])
            b1, b2 = b[:m] - x @ b[m:], b[m:]
            c1, c2 = c[:m], c[:m] @ x + c[m:]
            residues = (c2 @ w) * np.linalg.solve(w, b2)
        except (np.linalg.LinAlgError, ValueError):
            return None
        split = (t[:m, :m], b1, c1, mu, residues)
        probe = np.linspace(0.05, 3.1, CHECKS)
        direct = np.array([self._solve(th) for th in probe])
        if not np.all(np.abs(self._modal_many(probe, split) - direct) <= MODAL_TOL * np.maximum(np.abs(direct), 1.0)):
            return None
        return split

    @staticmethod
    def _modal_many(theta: np.ndarray, split: tuple[Any, ...]) -> np.ndarray:
        t11, b1, c1, mu, residues = split
        z = np.exp(1j * np.asarray(theta, dtype=float))
        m = t11.shape[0]
        x = np.empty((m, z.size), dtype=complex)
        for i in range(m - 1, -1, -1):
            rest = x[i + 1 :].T @ t11[i, i + 1 :] if i + 1 < m else 0.0
            x[i] = (b1[i] + rest) / (z - t11[i, i])
        flexible = (1.0 / (z[:, None] - mu[None, :])) @ residues
        return -((c1 @ x if m else 0.0) + flexible)

    def _solve(self, theta: float) -> complex:
        z = complex(math.cos(theta), math.sin(theta))
        x = sla.solve_triangular(z * self.eye - self.t, self.b, check_finite=False)
        return complex(-(self.c @ x))

    def __call__(self, theta: float) -> complex:
        if self.modal is not None:
            return complex(self._modal_many(np.array([theta]), self.modal)[0])
        return self._solve(theta)

    def many(self, theta: np.ndarray) -> np.ndarray:
        """L at every theta at once (back substitution vectorised over the frequencies)."""
        if self.modal is not None:
            return self._modal_many(theta, self.modal)
        z = np.exp(1j * np.asarray(theta, dtype=float))
        n = self.t.shape[0]
        x = np.empty((n, z.size), dtype=complex)
        for i in range(n - 1, -1, -1):
            rest = x[i + 1 :].T @ self.t[i, i + 1 :] if i + 1 < n else 0.0  # (the transposed product: 15x faster)
            x[i] = (self.b[i] + rest) / (z - self.t[i, i])  # row i of (zI - T) x = b
        return -(self.c @ x)


@dataclass(frozen=True)
class FlexModeGain:
    """A flexible mode as one loop sees it: its frequency, the peak loop gain near it and
    how it is stabilised (``"gain"``: the loop gain there is below 0 dB; ``"phase"``)."""

    frequency_hz: float
    loop_gain_db: float
    stabilised: str

    def as_dict(self) -> dict[str, Any]:
        return {"frequency_hz": self.frequency_hz, "loop_gain_db": self.loop_gain_db, "stabilised": self.stabilised}


@dataclass(frozen=True)
class LoopMargins:
    """The margins of one loop (module docstring); None where the loop has no such event
    between F_MIN_HZ and the Nyquist frequency (no phase crossover: an infinite gain margin)."""

    loop: str
    stable: bool
    gain_db: float | None
    gain_hz: float | None
    lower_gain_db: float | None
    lower_gain_hz: float | None
    phase_deg: float | None
    crossover_hz: float | None
    crossovers_hz: tuple[float, ...]
    delay_s: float | None
    delay_hz: float | None
    modulus_db: float
    modulus_hz: float
    modes: tuple[FlexModeGain, ...] = field(default=(), repr=False)

    @property
    def gain_factor(self) -> float | None:
        return None if self.gain_db is None else 10 ** (self.gain_db / 20)

    @property
    def lower_gain_factor(self) -> float | None:
        return None if self.lower_gain_db is None else 10 ** (self.lower_gain_db / 20)

    def as_dict(self) -> dict[str, Any]:
        return {
            "gain_db": self.gain_db,
            "gain_hz": self.gain_hz,
            "phase_deg": self.phase_deg,
            "crossover_hz": self.crossover_hz,
            "delay_s": self.delay_s,
            "modulus_db": self.modulus_db,
            "stable": self.stable,
            "lower_gain_db": self.lower_gain_db,
            "lower_gain_hz": self.lower_gain_hz,
            "crossovers_hz": list(self.crossovers_hz),
            "delay_hz": self.delay_hz,
            "modulus_hz": self.modulus_hz,
            "phase_stabilised_hz": [m.frequency_hz for m in self.modes if m.stabilised == "phase"],
            "modes": [m.as_dict() for m in self.modes],
        }


def _grid(period_s: float, poles: np.ndarray) -> np.ndarray:
    lo = 2 * math.pi * F_MIN_HZ * period_s
    n = max(2, int(POINTS_PER_DECADE * math.log10(math.pi / lo)))
    theta = [np.geomspace(lo, math.pi, n)]
    for p in poles:
        a = abs(float(np.angle(p)))
        if lo < a < math.pi and (1.0 - abs(p)) < NARROW * a:
            theta.append(a * (1 - POLE_OFFSETS))
            theta.append(a * (1 + POLE_OFFSETS))
    out = np.unique(np.concatenate(theta))
    return out[(out >= lo) & (out <= math.pi)]


def _roots(fun: Any, theta: np.ndarray, values: np.ndarray) -> list[float]:
    """Where ``values`` (fun on theta) changes sign, refined."""
    out = []
    for j in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        a, b = float(theta[j]), float(theta[j + 1])
        fa, fb = fun(a), fun(b)  # the scalar evaluation, which may differ from the grid's in the last bits
        if fa == 0.0 or fb == 0.0:
            out.append(a if fa == 0.0 else b)
        elif fa * fb < 0:
            out.append(float(brentq(fun, a, b, xtol=1e-14 * a, rtol=1e-13)))
    return out


def _modes(loops: Loops, i: int, response: Response, theta: np.ndarray, gain: np.ndarray) -> tuple[FlexModeGain, ...]:
    n = loops.n_physics
    plant = OpenLoop(loops.phi[:n, :n], loops.gamma[:n, [i]], loops.h[:1, :n], loops.period_s)
    reached = plant.controllability() >= UNCONTROLLABLE_TOL
    out = []
    seen: set[float] = set()
    for j in np.flatnonzero(reached & ~plant.rigid & (plant.z.imag > 0)):
        a = float(np.angle(plant.z[j]))
        hz = round(a / (2 * math.pi * loops.period_s), 9)
        if hz in seen or abs(plant.s[j]) < RIGID_RAD_S:
            continue
        seen.add(hz)
        band = (theta >= a * (1 - MODE_BAND)) & (theta <= a * (1 + MODE_BAND))
        peak = float(gain[band].max()) if band.any() else abs(response(a))
        db = 20 * math.log10(max(peak, 1e-300))
        out.append(FlexModeGain(hz, db, "phase" if peak >= 1.0 else "gain"))
    return tuple(sorted(out, key=lambda m: m.frequency_hz))


def loop_margins(loops: Loops, i: int, *, stable: bool | None = None, modes: bool = True) -> LoopMargins:
    """The margins of loop i (the module docstring)."""
    f_o, g, k = loops.broken(i)
    T = loops.period_s
    hz = 1.0 / (2 * math.pi * T)  # theta -> Hz
    if stable is None:
        stable = modes_of(loops.matrix(), T).max_growth_rate_per_s < STABLE_TOL_PER_S
    response = Response(f_o, g, k)
    theta = _grid(T, response.poles)
    values = response.many(theta)
    gain = np.abs(values)
    # gain crossovers: |L| = 1
    log_gain = np.log(np.maximum(gain, 1e-300))
    crossings = _roots(lambda th: math.log(max(abs(response(th)), 1e-300)), theta, log_gain)
    phases = [math.degrees(np.angle(response(th))) for th in crossings]
    pm = [((p + 180.0 + 180.0) % 360.0) - 180.0 for p in phases]  # 180 + arg L, wrapped to [-180, 180)
    delays = [((math.radians(p) + math.pi) % (2 * math.pi)) * T / th for p, th in zip(phases, crossings, strict=True)]
    # phase crossovers: Im L = 0 with Re L < 0, and the Nyquist point
    candidates = _roots(lambda th: response(th).imag, theta, values.imag)
    factors: list[tuple[float, float]] = []
    for th in [*candidates, math.pi]:
        value = response(th)
        if value.real < 0 and abs(value.imag) <= REAL_TOL * abs(value):
            factors.append((1.0 / abs(value), th))
    up = min((f for f in factors if f[0] > 1.0), default=None)
    down = max((f for f in factors if LOWER_FLOOR < f[0] < 1.0), default=None)
    # modulus margin: the smallest |1 + L|, refined between the grid's neighbours
    j = int(np.argmin(np.abs(1.0 + values)))
    lo, hi = theta[max(j - 1, 0)], theta[min(j + 1, theta.size - 1)]
    best_theta, best = theta[j], float(abs(1.0 + values[j]))
    if hi > lo:
        res = minimize_scalar(lambda th: abs(1.0 + response(th)), bounds=(lo, hi), method="bounded",
                              options={"xatol": MODULUS_TOL * lo})  # fmt: skip
        if res.fun < best:
            best_theta, best = float(res.x), float(res.fun)
    at = int(np.argmin(np.abs(pm))) if pm else None
    dm = int(np.argmin(delays)) if delays else None
    return LoopMargins(
        loop=loops.names[i],
        stable=bool(stable),
        gain_db=None if up is None else 20 * math.log10(up[0]),
        gain_hz=None if up is None else up[1] * hz,
        lower_gain_db=None if down is None else 20 * math.log10(down[0]),
        lower_gain_hz=None if down is None else down[1] * hz,
        phase_deg=None if at is None else pm[at],
        crossover_hz=None if at is None else crossings[at] * hz,
        crossovers_hz=tuple(th * hz for th in crossings),
        delay_s=None if dm is None else delays[dm],
        delay_hz=None if dm is None else crossings[dm] * hz,
        modulus_db=-20 * math.log10(max(best, 1e-300)),
        modulus_hz=best_theta * hz,
        modes=_modes(loops, i, response, theta, gain) if modes else (),
    )


def margins_of(loops: Loops, *, modes: bool = True) -> dict[str, LoopMargins]:
    """Every loop's margins, by loop name."""
    stable = modes_of(loops.matrix(), loops.period_s).max_growth_rate_per_s < STABLE_TOL_PER_S
    return {name: loop_margins(loops, i, stable=stable, modes=modes) for i, name in enumerate(loops.names)}


def worst(margins: dict[str, LoopMargins]) -> dict[str, Any]:
    """The smallest of each margin over the loops, with the loop it belongs to (the
    modulus margin: the largest sensitivity peak)."""

    def pick(key: str, largest: bool = False) -> tuple[float | None, str | None]:
        found = [(getattr(m, key), name) for name, m in margins.items() if getattr(m, key) is not None]
        if not found:
            return None, None
        return max(found) if largest else min(found)

    out: dict[str, Any] = {}
    for key, largest in (("gain_db", False), ("phase_deg", False), ("delay_s", False), ("modulus_db", True)):
        value, loop = pick(key, largest)
        out[key] = value
        out[f"{key}_loop"] = loop
    return out


def scenario_margins(scenario: Any, controller: Any = None, *, modes: bool = True) -> dict[str, LoopMargins] | None:
    """Every loop's margins of a scenario's closed loop (None: no linear form, or a timed
    sensor, as ``stability.analyse``)."""
    own = scenario.make_controller() if controller is None else controller
    if not analysable(scenario, own):
        return None
    return margins_of(scenario_loops(scenario, own), modes=modes)


def frequency_response(loops: Loops, i: int, points: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """(Hz, L) of loop i on a log grid from F_MIN_HZ to the Nyquist frequency (the figure's)."""
    T = loops.period_s
    theta = np.geomspace(2 * math.pi * F_MIN_HZ * T, math.pi, points)
    return theta / (2 * math.pi * T), Response(*loops.broken(i)).many(theta)
