"""ORACLE: full-state discrete LQR. It reads the position and velocity of every mass (a truth
channel), which the bus sensors cannot give; it is a bound on what feedback could do, not a
controller a spacecraft could fly.

For a linear plant x_(k+1) = Phi x_k + Gamma u_k (x = (qpos, qvel) about the target) and the
cost sum_k x_k' Q x_k + u_k' R u_k, the optimal law is u_k = -K x_k with

    K = (R + Gamma' P Gamma)^-1 Gamma' P Phi,
    P = Phi' P Phi - Phi' P Gamma (R + Gamma' P Gamma)^-1 Gamma' P Phi + Q       (DARE),

P the stabilising solution; the optimal cost from x_0 is x_0' P x_0. The DARE is solved here
in numpy by the structure-preserving doubling algorithm (Chu, Fan, Lin & Wang 2004): with
A_0 = Phi, G_0 = Gamma R^-1 Gamma', H_0 = Q and W_k = I + G_k H_k,

    A_(k+1) = A_k W_k^-1 A_k,  G_(k+1) = G_k + A_k W_k^-1 G_k A_k',  H_(k+1) = H_k + A_k' H_k W_k^-1 A_k,

H_k -> P quadratically (each step doubles the horizon of the Riccati recursion it sums), for
a stabilisable (Phi, Gamma) and detectable (Q, Phi). scipy.linalg.solve_discrete_are (scipy
is installed through dm_control) is used only by the tests, as a cross-check.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.checks import check_positive
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.controllers.rigid_motion import RigidMotion, rotate_pairs
from wbc_mujoco.errors import ParameterError, Problems, UsageError
from wbc_mujoco.references import Reference
from wbc_mujoco.sensing.observation import Observation

__all__ = ["LqrOracle", "LqrWeights", "dare_residual", "lqr_gain", "solve_dare"]

DARE_TOL: Final = 1e-13  # relative change of H_k at which doubling stops (round-off level)
DARE_MAX_DOUBLINGS: Final = 64  # 2^64 steps of the Riccati recursion: far past any convergence
RATE_STEP_S: Final = 1e-6  # central difference of the reference's rigid motion (exact on a ramp's straight parts)


@dataclass(frozen=True)
class LqrWeights:
    """Bryson's scales: the deviations and efforts that cost one unit each.

    Attributes:
        position_m: dq of a slide (m).
        angle_rad: dq of a hinge (rad).
        velocity_m_per_s: qvel of a slide (m/s).
        rate_rad_per_s: qvel of a hinge (rad/s).
        force_n: a force actuator's command (N).
        torque_nm: a torque actuator's command (N m).
    """

    position_m: float = 0.01
    angle_rad: float = 0.01
    velocity_m_per_s: float = 0.1
    rate_rad_per_s: float = 0.1
    force_n: float = 50.0
    torque_nm: float = 1.0

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("position_m", "angle_rad", "velocity_m_per_s", "rate_rad_per_s", "force_n", "torque_nm"):
            p.check(check_positive, name, getattr(self, name))
        p.raise_if_any()

    def matrices(self, hinge_dof: np.ndarray, hinge_actuator: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Q on (dq, qvel), R on the commands): Q = diag(1/dq_max^2, 1/v_max^2), R = diag(1/u_max^2).

        Args:
            hinge_dof: (nv,) which coordinates are angles (the others are slides).
            hinge_actuator: (m,) which commands are torques (the others are forces).
        """
        hinge_dof, hinge_actuator = np.asarray(hinge_dof, dtype=bool), np.asarray(hinge_actuator, dtype=bool)
        q = np.concatenate(
            [
                np.where(hinge_dof, self.angle_rad, self.position_m) ** -2.0,
                np.where(hinge_dof, self.rate_rad_per_s, self.velocity_m_per_s) ** -2.0,
            ]
        )
        r = np.where(hinge_actuator, self.torque_nm, self.force_n) ** -2.0
        return np.diag(q), np.diag(r)


def _matrices(phi: Any, gamma: Any, q: Any, r: Any) -> tuple[np.ndarray, ...]:
    phi, gamma, q, r = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (phi, gamma, q, r))
    n, m = phi.shape[0], gamma.shape[1]
    p = Problems()
    for name, mat, shape in (("phi", phi, (n, n)), ("gamma", gamma, (n, m)), ("q", q, (n, n)), ("r", r, (m, m))):
        if mat.shape != shape or not np.all(np.isfinite(mat)):
            p.add(ParameterError(name, mat.shape, f"must be a finite {shape[0]} x {shape[1]} matrix"))
    p.raise_if_any()
    if not np.allclose(q, q.T) or np.linalg.eigvalsh(0.5 * (q + q.T)).min() < -1e-12 * max(1.0, np.abs(q).max()):
        p.add(ParameterError("q", "not symmetric >= 0", "must be symmetric positive semidefinite"))
    if not np.allclose(r, r.T) or np.linalg.eigvalsh(0.5 * (r + r.T)).min() <= 0:
        p.add(ParameterError("r", "not symmetric > 0", "must be symmetric positive definite"))
    p.raise_if_any()
    return phi, gamma, 0.5 * (q + q.T), 0.5 * (r + r.T)


def solve_dare(phi: np.ndarray, gamma: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The stabilising solution P of the DARE, by doubling (numpy only).

    Raises:
        ParameterError: bad shapes, Q not >= 0, R not > 0, or no stabilising solution found
            (an unstabilisable or undetectable mode makes H_k grow without bound).
    """
    phi, gamma, h, r = _matrices(phi, gamma, q, r)
    a = phi
    g = gamma @ np.linalg.solve(r, gamma.T)
    eye = np.eye(a.shape[0])
    with np.errstate(over="ignore", invalid="ignore"):  # divergence is detected, not warned about
        for _ in range(DARE_MAX_DOUBLINGS):
            w = eye + g @ h
            wa, wg = np.linalg.solve(w, a), np.linalg.solve(w, g)
            h_next = h + a.T @ h @ wa
            g, a = g + a @ wg @ a.T, a @ wa
            h_next = 0.5 * (h_next + h_next.T)
            size = np.linalg.norm(h_next)
            if not np.isfinite(size):
                break
            if np.linalg.norm(h_next - h) <= DARE_TOL * size:
                k = np.linalg.solve(r + gamma.T @ h_next @ gamma, gamma.T @ h_next @ phi)
                if np.max(np.abs(np.linalg.eigvals(phi - gamma @ k))) < 1.0:  # the stabilising one
                    return h_next
                break
            h = h_next
    raise ParameterError("phi, gamma", "no convergence", "need a stabilisable (Phi, Gamma) and detectable (Q, Phi)")


def dare_residual(p: np.ndarray, phi: np.ndarray, gamma: np.ndarray, q: np.ndarray, r: np.ndarray) -> float:
    """||Phi' P Phi - P - Phi' P Gamma (R + Gamma' P Gamma)^-1 Gamma' P Phi + Q|| / ||P|| (Frobenius)."""
    pg = p @ gamma
    rhs = phi.T @ p @ phi - phi.T @ pg @ np.linalg.solve(r + gamma.T @ pg, pg.T @ phi) + q
    return float(np.linalg.norm(rhs - p) / np.linalg.norm(p))


def lqr_gain(phi: np.ndarray, gamma: np.ndarray, q: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, P): the optimal gain of u = -K x and the DARE solution (optimal cost x0' P x0)."""
    p = solve_dare(phi, gamma, q, r)
    phi, gamma, _, r = _matrices(phi, gamma, q, r)
    k = np.linalg.solve(r + gamma.T @ p @ gamma, gamma.T @ p @ phi)
    return k, p


class LqrOracle:
    """ORACLE full-state feedback u = u* - K (x - x*(t)), x = (qpos, qvel), batch-first.

    Reads ``obs.qpos`` and ``obs.qvel`` of a ``sensing.oracle.OracleObservation`` (the
    simulation fills them from ground truth for a controller with ``oracle = True``).

    The target is fixed (``qpos_target``), or follows the reference as a rigid motion
    (``motion`` and ``reference``): x*(t) = (motion.qpos(r(t)), its rate, with r' a central
    difference over ``rate_step_s``), so the oracle flies the same manoeuvre as every
    other controller. K is designed at the final target; a planar body that is still
    turning towards it sees its deviation turned into the final frame, R(theta_f - r_theta),
    and its force turned back (the free-floating plant is the same in every orientation),
    which is the identity at the target: the linear form is unchanged.

    Args:
        gain: (m, nq + nv) K, e.g. from ``lqr_gain`` on the plant linearised at the target.
        qpos_target: (nq,) a fixed target configuration (an equilibrium of the plant).
        qvel_target: (nv,) the fixed target velocity (default 0).
        command_target: (m,) the command that holds the target (default 0: free-floating).
        motion: the plant's rigid motions (tracking), with ``reference``.
        reference: the reference the target follows.
        force_pair: the command's (fx, fy) indices, turned with the body (planar).
        rate_step_s: the central difference's half step (s).
        track_rate: follow the motion's rate too (false: its positions only, at zero velocity).
    """

    oracle: Final = True  # reads the ground-truth state, not the bus sensors

    def __init__(
        self,
        gain: np.ndarray,
        qpos_target: np.ndarray | None = None,
        qvel_target: np.ndarray | None = None,
        command_target: np.ndarray | None = None,
        *,
        motion: RigidMotion | None = None,
        reference: Reference | None = None,
        force_pair: tuple[int, int] = (0, 1),
        rate_step_s: float = RATE_STEP_S,
        track_rate: bool = True,
    ) -> None:
        self.gain = np.atleast_2d(np.asarray(gain, dtype=float))
        p = Problems()
        if (motion is None) == (qpos_target is None) or (motion is None) != (reference is None):
            raise ParameterError("qpos_target", qpos_target, "give a fixed qpos_target, or a motion and a reference")
        self.motion, self.reference = motion, reference
        target = motion.qpos0 if motion is not None else qpos_target
        self.qpos_target = np.asarray(target, dtype=float)
        nq, m = self.qpos_target.size, self.gain.shape[0]
        self.qvel_target = np.zeros(self.gain.shape[1] - nq) if qvel_target is None else np.asarray(qvel_target)
        self.command_target = np.zeros(m) if command_target is None else np.asarray(command_target, dtype=float)
        if self.gain.shape[1] != nq + self.qvel_target.size or not np.all(np.isfinite(self.gain)):
            p.add(
                ParameterError(
                    "gain", self.gain.shape, f"must be finite, m x (nq + nv) = m x {nq + self.qvel_target.size}"
                )
            )
        if self.command_target.shape != (m,):
            p.add(ParameterError("command_target", self.command_target.shape, f"must have one entry per command ({m})"))
        p.raise_if_any()
        self._target = np.concatenate([self.qpos_target, self.qvel_target])
        self._nq = nq
        self._h = rate_step_s
        self._track_rate = track_rate
        self._force_pair = np.array([force_pair], dtype=int)
        turns = motion is not None and motion.planar
        self._pairs = np.vstack([motion.pairs, motion.pairs + nq]) if turns else None  # type: ignore[union-attr]
        self._final_angle = float(reference.final[2]) if turns else 0.0  # type: ignore[union-attr]

    def reset(self) -> None:
        """Stateless: nothing to forget."""

    def target(self, t: float) -> np.ndarray:
        """(nq + nv,) x*(t): the rigid motion at r(t) and its rate (or the fixed target)."""
        if self.motion is None or self.reference is None:
            return self._target
        r = self.reference(t)
        rate = (
            (self.reference(t + self._h) - self.reference(t - self._h)) / (2 * self._h) if self._track_rate else 0 * r
        )
        return np.concatenate([self.motion.qpos(r), self.motion.velocity(r, rate)])

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        """(B, m) command from the (B, nq) and (B, nv) ground truth."""
        qpos, qvel = getattr(obs, "qpos", None), getattr(obs, "qvel", None)
        if qpos is None or qvel is None:
            raise UsageError("the LQR oracle reads the full state: run it with oracle observations (sim/oracle.py)")
        x = np.concatenate([qpos, qvel], axis=1) - self.target(t)
        if self._pairs is None or self.reference is None:
            return self.command_target - x @ self.gain.T
        angle = self._final_angle - float(self.reference(t)[2])
        if angle == 0.0:  # at the final attitude (and all along a translation)
            return self.command_target - x @ self.gain.T
        u = -rotate_pairs(x, self._pairs, angle) @ self.gain.T
        return self.command_target + rotate_pairs(u, self._force_pair, -angle)

    def linear_form(self, period_s: float, layout: Layout | None = None, at: object = None) -> LinearForm:
        """No state; u = -K (qpos, qvel) on the ground-truth entries of an ORACLE layout
        (``Layout.full_state``), or on y = (qpos, qvel) itself when no layout is given."""
        m, nx = self.gain.shape
        if layout is None:
            return LinearForm(np.zeros((0, 0)), np.zeros((0, nx)), np.zeros((m, 0)), -self.gain.copy())
        if layout.full_state != nx:
            raise UsageError(f"the LQR oracle needs an ORACLE layout with {nx} ground-truth entries")
        D = np.zeros((m, layout.size))
        D[:, [layout.state(j) for j in range(nx)]] = -self.gain
        return LinearForm(np.zeros((0, 0)), np.zeros((0, layout.size)), np.zeros((m, 0)), D)
