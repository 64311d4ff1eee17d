"""The open-loop modes of a linearised plant: the flexible modes each bus axis feels (what a
notch or an input shaper is designed for) and the modes no bus actuator can move (what a
full-state design must leave alone).

The plant is linearised over one control period at rest with the actuators held at their
rest command (``linearise.py``): x_(k+1) = Phi x_k + Gamma u_k on x = (dq, qvel), the held
command dropped (its rows of Phi are zero, it enters only through the sensors). With
Phi = V diag(z) W (W = V^-1) each eigenvalue z gives s = ln(z) / T, a frequency |s| and a
damping ratio -Re(s) / |s|. The rigid-body modes sit at z = 1 (double, defective: the
finite differences split them by ~1e-5 1/s); every mode with |s| below RIGID_RAD_S is
rigid.

A flexible mode's participation on axis i is the size of its residue in the transfer
from the axis's own command to its own position, |(h_i v_j)(w_j gamma_i)|, relative to
the largest over the flexible modes of that axis; it participates if that is above
PARTICIPATION_TOL. By symmetry many modes leave a bus axis alone (Table 1: the lowest
x mode is at 10.2 Hz, y at 1.72 Hz, theta at 4.85 Hz); their residues are round-off.

A mode is uncontrollable when ||w_j Gamma|| / (||w_j|| ||Gamma||) < UNCONTROLLABLE_TOL: no
bus force or torque reaches it (Table 1, by its symmetry: 10 panel modes from 9.87 Hz up
measure 1e-11 to 1.7e-10; the weakest controllable mode 1.2e-7). Modes of one
frequency (a cluster closer than CLUSTER_TOL in z) are split by an SVD of their inputs, so
a degenerate pair gives one controllable and one uncontrollable mode rather than two mixtures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.linear import Layout

__all__ = [
    "PARTICIPATION_TOL",
    "RIGID_RAD_S",
    "UNCONTROLLABLE_TOL",
    "FlexibleMode",
    "OpenLoop",
    "open_loop",
]

RIGID_RAD_S: Final = 0.1  # |s| below this: a rigid-body mode (FD splits the double z = 1 by ~1e-2 1/s at most)
PARTICIPATION_TOL: Final = 1e-3  # of an axis's strongest residue (round-off residues are ~1e-12 of it)
UNCONTROLLABLE_TOL: Final = 1e-8  # relative input coupling (measured gap: <= 1.7e-10 vs >= 1.2e-7)
CLUSTER_TOL: Final = 1e-9  # |z_i - z_j| below this: one (degenerate) frequency


@dataclass(frozen=True)
class FlexibleMode:
    """One flexible mode as an axis sees it.

    Attributes:
        frequency_rad_s: undamped natural frequency |s| (rad/s).
        damping_ratio: -Re(s) / |s| (0 for the undamped panels, up to round-off and RK4's own damping).
        participation: its residue on this axis over the axis's largest (0..1).
    """

    frequency_rad_s: float
    damping_ratio: float
    participation: float

    @property
    def frequency_hz(self) -> float:
        return self.frequency_rad_s / (2 * math.pi)


class OpenLoop:
    """The modal decomposition of a reduced linearisation (x = (dq, qvel), no held command).

    Args:
        phi: (n, n) Phi on (dq, qvel).
        gamma: (n, m) Gamma on (dq, qvel).
        h_position: (n_axes, n) the rows of H that measure each axis's position.
        period_s: the control period T.
    """

    def __init__(self, phi: np.ndarray, gamma: np.ndarray, h_position: np.ndarray, period_s: float) -> None:
        self.phi, self.gamma, self.h, self.period_s = phi, gamma, h_position, period_s
        self.z, self.V = np.linalg.eig(phi)
        self.W = np.linalg.inv(self.V)
        self.s = np.log(self.z.astype(complex)) / period_s
        self.rigid = np.abs(self.s) < RIGID_RAD_S
        self._split_clusters()

    def _split_clusters(self) -> None:
        """Within each cluster of equal eigenvalues, turn the basis so that the inputs reach
        as few modes as possible (an SVD of W_c Gamma): controllable modes first."""
        order = np.argsort(self.z.real + 1e3 * self.z.imag)
        done: set[int] = set()
        for j in order:
            if j in done or self.rigid[j]:
                continue
            members = [
                k for k in order if k not in done and not self.rigid[k] and abs(self.z[k] - self.z[j]) < CLUSTER_TOL
            ]
            done.update(members)
            if len(members) < 2:
                continue
            u, _, _ = np.linalg.svd(self.W[members] @ self.gamma)
            self.W[members] = u.conj().T @ self.W[members]
            self.V[:, members] = self.V[:, members] @ u

    def controllability(self) -> np.ndarray:
        """(n,) ||w_j Gamma|| / (||w_j|| ||Gamma||) of every mode."""
        scale = np.linalg.norm(self.W, axis=1) * np.linalg.norm(self.gamma)
        return np.linalg.norm(self.W @ self.gamma, axis=1) / scale

    def flexible_modes(self) -> tuple[tuple[FlexibleMode, ...], ...]:
        """Per axis, the flexible modes that participate, lowest frequency first (one entry
        per conjugate pair)."""
        out = []
        flexible = [j for j in range(self.z.size) if not self.rigid[j] and self.s[j].imag > 0]
        for i in range(self.h.shape[0]):
            residues = np.array([abs((self.h[i] @ self.V[:, j]) * (self.W[j] @ self.gamma[:, i])) for j in flexible])
            top = residues.max(initial=0.0)
            modes = [
                FlexibleMode(float(abs(self.s[j])), float(-self.s[j].real / abs(self.s[j])), float(r / top))
                for j, r in zip(flexible, residues, strict=True)
                if top > 0 and r >= PARTICIPATION_TOL * top
            ]
            out.append(tuple(sorted(modes, key=lambda m: m.frequency_rad_s)))
        return tuple(out)

    def uncontrollable(self) -> tuple[np.ndarray, np.ndarray]:
        """(E_U (n, k), L_U (k, n)): a real basis of the modes no input reaches and its dual
        (L_U E_U = I, L_U x their coordinates); k = 0 when every mode is controllable."""
        c = self.controllability()
        cols, rows = [], []
        for j in np.flatnonzero((c < UNCONTROLLABLE_TOL) & ~self.rigid):
            v, w = self.V[:, j], self.W[j]
            if abs(self.z[j].imag) < 1e-14:  # a real mode
                cols.append(v.real)
                rows.append(w.real)
            elif self.z[j].imag > 0:  # a conjugate pair, once: x = a (2 Re w x) + b (-2 Im w x)
                cols += [v.real, v.imag]
                rows += [2 * w.real, -2 * w.imag]
        n = self.z.size
        if not cols:
            return np.zeros((n, 0)), np.zeros((0, n))
        basis, dual = np.array(cols).T, np.array(rows)
        # W = V^-1 carries V's conditioning (the rigid Jordan blocks: 1e8); the rows span the
        # right left-invariant space, so re-normalise them against the basis: L E = I.
        return basis, np.linalg.solve(dual @ basis, dual)


def open_loop(kind: Any, params: Any, sim: SimulationParams, final: np.ndarray | None = None) -> OpenLoop:
    """The modes of a plant kind's plant, linearised at rest (``final`` None) or at the
    equilibrium a final reference asks for, its actuators holding their rest command."""
    final = np.zeros(len(kind.axes)) if final is None else np.asarray(final, dtype=float)
    model = cache.compiled(kind, params, sim)
    plant = LinearisedPlant(
        model,
        kind.reader(model).read,
        kind.layout,
        kind.target_qpos(model, params, final),
        kind.command_at_rest(params, final),
        sim.control_period_steps,
        kind.actuator(params),
    )
    return reduced(plant, kind.layout, sim.control_period_s)


def reduced(plant: LinearisedPlant, layout: Layout, period_s: float) -> OpenLoop:
    """The OpenLoop of a linearised plant, its held-command state dropped."""
    phi, gamma, h = plant.jacobians()
    n = 2 * plant.nv
    rows = [layout.position(i) for i in range(layout.n)]
    return OpenLoop(phi[:n, :n], gamma[:n], h[rows, :n], period_s)
