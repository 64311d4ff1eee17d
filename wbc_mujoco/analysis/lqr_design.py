"""The ORACLE LQR's gain, from the plant's own linearisation at its target.

The plant kind's plant is linearised over one control period at the equilibrium the final
reference asks for (``linearise.py``): x_(k+1) = Phi x_k + Gamma u_k, x = (dq, qvel, held
command). A free-floating plant is the same wherever it is, so that equilibrium is taken
at the origin, turned to the final attitude: there the finite differences of the command
(1e-14 m of motion) are not lost in the round-off of a translated position (1e-16 of
0.6 m, which costs Gamma's position rows 3 digits). The held command only enters the
sensors (its rows of Phi are zero and the next (dq, qvel) does not depend on it), so the
design drops it: Phi_r, Gamma_r on (dq, qvel), and the oracle's gain on it is zero.

The weights follow Bryson's rule: Q = diag(1 / dq_max^2, 1 / v_max^2) over every coordinate
(a hinge's with the angle scales), R = diag(1 / u_max^2) over the actuators (a hinge's
with the torque scale): "a deviation of dq_max costs as much as a force of u_max".

A symmetric spacecraft has modes no bus actuator reaches (``modes.OpenLoop.uncontrollable``):
the DARE has no stabilising solution on a plant with undamped uncontrollable modes. The
design is therefore made on the complement S of that invariant subspace U: with E_U, L_U
the uncontrollable basis and its dual, E_S an orthonormal basis of null(L_U) (invariant
under Phi_r, as L_U holds left eigenvectors) and P_S = E_S' (I - E_U L_U) its dual
(P_S E_S = I, P_S E_U = 0),

    Phi_s = P_S Phi_r E_S,  Gamma_s = P_S Gamma_r,  Q_s = E_S' Q E_S,  K = K_s P_S,

K_s the LQR gain of (Phi_s, Gamma_s, Q_s, R). In the coordinates (S, U) the closed loop
Phi_r - Gamma_r K is block triangular: its eigenvalues are those of Phi_s - Gamma_s K_s and
those of U, untouched (no bus force moves them; nor, by the same symmetry, excites them).
Where every mode is controllable (the chain, an asymmetric spacecraft) S is everything and
K is the LQR gain of (Phi_r, Gamma_r, Q, R) itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.flexible_modes import reduced
from wbc_mujoco.analysis.linearise import LinearisedPlant
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.lqr import LqrOracle, LqrWeights, dare_residual, lqr_gain
from wbc_mujoco.references import Reference

__all__ = ["LqrDesign", "design_lqr", "weight_matrices"]

HINGE: Final = int(mujoco.mjtJoint.mjJNT_HINGE)


@dataclass(frozen=True)
class LqrDesign:
    """What the design found, for the tests and the report.

    Attributes:
        oracle: the controller.
        gain: (m, 2 nv) K on (dq, qvel).
        phi_r, gamma_r: the reduced linearisation (dq, qvel).
        phi_s, gamma_s, q_s, r: the problem the DARE was solved for (on S).
        p_s: its solution.
        basis_s, dual_s: E_S and P_S.
        uncontrollable: dimension of U.
    """

    oracle: LqrOracle
    gain: np.ndarray
    phi_r: np.ndarray
    gamma_r: np.ndarray
    phi_s: np.ndarray
    gamma_s: np.ndarray
    q_s: np.ndarray
    r: np.ndarray
    p_s: np.ndarray
    basis_s: np.ndarray
    dual_s: np.ndarray
    uncontrollable: int

    @property
    def residual(self) -> float:
        """The DARE's own relative residual (``lqr.dare_residual``)."""
        return dare_residual(self.p_s, self.phi_s, self.gamma_s, self.q_s, self.r)


def weight_matrices(
    weights: LqrWeights, model: mujoco.MjModel, torque_commands: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(Q on (dq, qvel), R on the commands) of a model of slide and hinge joints.

    ``torque_commands``: which command axes are torques (the kind's angular axes); default:
    one command per model actuator, a torque where it drives a hinge."""
    hinge_dof = model.jnt_type[model.dof_jntid] == HINGE
    if torque_commands is None:
        torque_commands = model.jnt_type[model.actuator_trnid[:, 0]] == HINGE
    return weights.matrices(hinge_dof, torque_commands)


def design_lqr(
    kind: Any,
    params: Any,
    sim: SimulationParams,
    reference: Reference,
    weights: LqrWeights,
    track_rate: bool = True,
) -> LqrDesign:
    """The ORACLE LQR of a plant kind's plant, at the target of the final reference, that
    follows the reference as a rigid motion (``kind.rigid_motion``; with its rate unless
    ``track_rate`` is false)."""
    final = reference.final
    model = cache.compiled(kind, params, sim)
    at = final.copy()
    at[: min(2, at.size)] = 0.0  # the target's attitude, at the origin (module docstring)
    plant = LinearisedPlant(
        model,
        kind.reader(model).read,
        kind.layout,
        kind.target_qpos(model, params, at),
        kind.command_at_rest(params, final),
        sim.control_period_steps,
        kind.analysis_actuator(params),  # at the target nothing saturates: thrusters as their average
    )
    loop = reduced(plant, kind.layout, sim.control_period_s)
    phi_r, gamma_r = loop.phi, loop.gamma
    q, r = weight_matrices(weights, model, np.array([axis in kind.angular_axes for axis in kind.axes]))
    e_u, l_u = loop.uncontrollable()
    n = phi_r.shape[0]
    if e_u.shape[1]:
        _, _, vh = np.linalg.svd(l_u)
        e_s = vh[l_u.shape[0] :].T  # orthonormal basis of null(L_U)
        p_s = e_s.T @ (np.eye(n) - e_u @ l_u)
    else:
        e_s, p_s = np.eye(n), np.eye(n)
    phi_s, gamma_s, q_s = p_s @ phi_r @ e_s, p_s @ gamma_r, e_s.T @ q @ e_s
    k_s, solution = lqr_gain(phi_s, gamma_s, q_s, r)
    gain = k_s @ p_s
    motion = kind.rigid_motion(model, params)
    oracle = LqrOracle(
        gain,
        command_target=kind.command_at_rest(params, final),
        motion=motion,
        reference=reference,
        track_rate=track_rate,
    )
    return LqrDesign(oracle, gain, phi_r, gamma_r, phi_s, gamma_s, q_s, r, solution, e_s, p_s, e_u.shape[1])
