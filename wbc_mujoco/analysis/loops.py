"""The closed loop of a scenario broken at one actuator command, the others closed.

Built from the linearisation's public result (``stability.scenario_plant(...).jacobians()``:
x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k, x holding the computation-delay states) and the
controller's linear form (xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k). On the state
s_k = (x_k, xi_(k-1)):

    s_(k+1) = F s_k + G u_k,   the controller's command  w_k = K s_k,
    F = [[Phi, 0], [B H, A]],  G = [[Gamma], [0]],  K = [(C B + D) H, C A]

and closing every loop (u = w) gives ``stability.close_loop``'s matrix F + G K. Loop i is
broken at its command: u_j = w_j for j != i, u_i = v; the open loop from v to w_i is

    T_i(z) = K_i (z I - F - G E_i K)^-1 G_i       (E_i: the identity with entry i zeroed)

and the return ratio is L_i = -T_i (the loop closes as 1 + L_i = 0: negative feedback).
A gain k on loop i is u_i = k w_i (Gamma's column i scaled: the sensors read the force
applied); a delay of m control periods on loop i is u_i,k = w_i,(k-m) (``delayed``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbc_mujoco.analysis.stability import close_loop, scenario_plant
from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.controllers.base import Controller, has_linear_form
from wbc_mujoco.controllers.linear import LinearForm
from wbc_mujoco.errors import UsageError
from wbc_mujoco.sensing.oracle import is_oracle

__all__ = ["Loops", "scenario_loops"]


@dataclass(frozen=True)
class Loops:
    """The plant and controller of one closed loop, each actuator command a loop.

    Attributes:
        phi, gamma, h: the plant over one control period (``linearise.LinearisedPlant.jacobians``).
        form: the controller's linear form on this plant.
        period_s: the control period T.
        names: one name per command (the kind's axes: x, y, theta; x ... rz; the chain's x).
        n_physics: the plant's physical states (dq, qvel: 2 nv), the rest are delay states.
    """

    phi: np.ndarray
    gamma: np.ndarray
    h: np.ndarray
    form: LinearForm
    period_s: float
    names: tuple[str, ...]
    n_physics: int

    @property
    def F(self) -> np.ndarray:
        A, B = self.form.A, self.form.B
        nx, nc = self.phi.shape[0], A.shape[0]
        return np.block([[self.phi, np.zeros((nx, nc))], [B @ self.h, A]])

    @property
    def G(self) -> np.ndarray:
        return np.vstack([self.gamma, np.zeros((self.form.A.shape[0], self.gamma.shape[1]))])

    @property
    def K(self) -> np.ndarray:
        A, B, C, D = self.form.A, self.form.B, self.form.C, self.form.D
        return np.hstack([(C @ B + D) @ self.h, C @ A])

    def matrix(self, gains: np.ndarray | None = None) -> np.ndarray:
        """The closed-loop transition matrix, each loop's command scaled by ``gains`` (default 1)."""
        gamma = self.gamma if gains is None else self.gamma * np.asarray(gains, dtype=float)[None, :]
        f = self.form
        return close_loop(self.phi, gamma, self.h, f.A, f.B, f.C, f.D)

    def broken(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(F_o, g, k) of loop i open, the others closed: T_i(z) = k (zI - F_o)^-1 g."""
        G, K = self.G, self.K
        keep = np.ones(G.shape[1])
        keep[i] = 0.0
        return self.F + (G * keep[None, :]) @ K, G[:, i], K[i]

    def delayed(self, i: int, periods: int, gain: float = 1.0) -> np.ndarray:
        """The closed-loop matrix with loop i's command delayed by whole control periods
        (and scaled by ``gain``): m delay states d_k = (w_(k-1), ..., w_(k-m)) on loop i."""
        f_o, g, k = self.broken(i)
        if periods == 0:
            return f_o + gain * np.outer(g, k)
        n, m = f_o.shape[0], periods
        out = np.zeros((n + m, n + m))
        out[:n, :n] = f_o
        out[:n, n + m - 1] = gain * g  # u_i,k = w_(k-m)
        out[n, :n] = k  # d_(k+1)[0] = w_k
        for j in range(1, m):
            out[n + j, n + j - 1] = 1.0
        return out


def scenario_loops(scenario: Scenario, controller: Controller | None = None, *, model: Any = None) -> Loops:
    """The loops of a scenario's closed loop at its target (with ``controller``, or its own).

    Raises:
        UsageError: the controller has no linear form.
    """
    controller = scenario.make_controller() if controller is None else controller
    if not has_linear_form(controller):
        raise UsageError(f"{type(controller).__name__} has no linear form: its loops cannot be analysed")
    plant = scenario_plant(scenario, oracle=is_oracle(controller), model=model)
    phi, gamma, h = plant.jacobians()
    period = scenario.simulation.control_period_s
    form = controller.linear_form(period, plant.layout, plant.measure_observation())  # type: ignore[attr-defined]
    names = tuple(scenario.plant_kind.axes)
    if len(names) != gamma.shape[1]:
        names = tuple(f"u{j}" for j in range(gamma.shape[1]))
    return Loops(phi, gamma, h, form, period, names, 2 * plant.nv)
