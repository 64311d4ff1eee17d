"""Closed-loop stability: the linearised MuJoCo plant closed with the controller's own
linear state-space form, integrator states included.

The plant is linearised at the target equilibrium (the spacecraft moved rigidly by the
final reference, or the chain translated by it) over one control period, by central
differences of MuJoCo's own step with the scenario's integrator (RK4 included: we
difference ``mj_step`` itself rather than use ``mjd_transitionFD``, which refuses RK4).
The state is (qpos, qvel, held command): the held command is what the ``applied`` sensor
reports, or the position of a kinematic actuator. The measurement map is differenced
through the package's own sensor reader, so the analysis sees exactly what the
controller sees.

With the plant x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k and the controller
xi_k = A xi_(k-1) + B y_k, u_k = C xi_k + D y_k, the closed loop on (x_k, xi_(k-1)) is

    [ Phi + Gamma (C B + D) H    Gamma C A ]
    [          B H                   A     ]

Its eigenvalues z give growth rates ln|z| / T. Eigenvalues at z = 1 to round-off are the
exact invariants of the loop (total momentum minus the integral of the thrust, and the
equilibria they select); they are reported and left out of the growth rate.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco import naming as nm
from wbc_mujoco.build import build_spacecraft, compile_model
from wbc_mujoco.controllers.linear import Layout
from wbc_mujoco.metrics import rigid_target
from wbc_mujoco.scenario import Scenario
from wbc_mujoco.sensors import ChainSensors, Observation, SpacecraftSensors
from wbc_mujoco.simulate import chain_model, configure

FD_STEP: Final = 1e-6  # central differences: truncation ~1e-12, round-off ~1e-10 (relative)
INVARIANT_TOL: Final = 1e-7  # |z - 1| below this is an exact invariant (FD error is ~1e-10)
STABLE_TOL_PER_S: Final = 1e-6  # a growth rate below this is not growth (e-folding > 11 days)
DEADBEAT_TOL: Final = 1e-12  # |z| below this: states that vanish in one step (no growth rate)
N_LEAST_DAMPED: Final = 6


@dataclass(frozen=True)
class Mode:
    """One closed-loop eigenvalue (complex pairs reported once, with frequency >= 0)."""

    eigenvalue: complex
    growth_rate_per_s: float
    frequency_hz: float
    damping_ratio: float | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "growth_rate_per_s": self.growth_rate_per_s,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "abs_z": abs(self.eigenvalue),
        }


@dataclass(frozen=True)
class StabilityResult:
    """Eigen-analysis of the closed loop.

    Attributes:
        period_s: control period T of the discrete loop.
        eigenvalues: every closed-loop eigenvalue z.
        invariants: how many eigenvalues sit at z = 1 (exact invariants, removed).
        max_growth_rate_per_s: largest ln|z| / T over the rest.
        stable: max growth rate below STABLE_TOL_PER_S.
        least_damped: the modes with the largest growth rates.
    """

    period_s: float
    eigenvalues: np.ndarray
    invariants: int
    max_growth_rate_per_s: float
    stable: bool
    least_damped: tuple[Mode, ...]

    def as_dict(self) -> dict[str, Any]:
        return {
            "stable": self.stable,
            "max_growth_rate_per_s": self.max_growth_rate_per_s,
            "invariants_removed": self.invariants,
            "n_states": int(self.eigenvalues.size),
            "period_s": self.period_s,
            "least_damped": [m.as_dict() for m in self.least_damped],
        }


def _mode(z: complex, period_s: float) -> Mode:
    s = complex(np.log(z)) / period_s  # continuous-time equivalent
    return Mode(
        eigenvalue=z,
        growth_rate_per_s=s.real,
        frequency_hz=abs(s.imag) / (2 * math.pi),
        damping_ratio=-s.real / abs(s) if abs(s) > 0 else None,
    )


def modes_of(matrix: np.ndarray, period_s: float) -> StabilityResult:
    """Growth rates of a closed-loop transition matrix, invariants removed."""
    z = np.linalg.eigvals(matrix)
    invariant = np.abs(z - 1.0) < INVARIANT_TOL
    live = ~invariant & (np.abs(z) > DEADBEAT_TOL)
    modes = sorted(
        (_mode(complex(v), period_s) for v in z[live] if v.imag >= 0), key=lambda m: m.growth_rate_per_s, reverse=True
    )
    top = max((m.growth_rate_per_s for m in modes), default=-math.inf)
    return StabilityResult(
        period_s=period_s,
        eigenvalues=z,
        invariants=int(invariant.sum()),
        max_growth_rate_per_s=top,
        stable=bool(top < STABLE_TOL_PER_S),
        least_damped=tuple(modes[:N_LEAST_DAMPED]),
    )


def close_loop(
    phi: np.ndarray, gamma: np.ndarray, h: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray
) -> np.ndarray:
    """The closed-loop transition matrix on (x_k, xi_(k-1)) (see the module docstring)."""
    top = np.hstack([phi + gamma @ (C @ B + D) @ h, gamma @ C @ A])
    bottom = np.hstack([B @ h, A])
    return np.vstack([top, bottom])


class LinearisedPlant:
    """Central differences of one control period and of the measurement map.

    Args:
        model: the plant, already configured (step size, integrator).
        read: sensordata (B, n) -> Observation, the controller's view.
        layout: how observations flatten into measurement vectors.
        qpos_eq: the equilibrium configuration.
        command_eq: the held command at equilibrium (n_command,).
        period_steps: physics steps per control period.
        kinematic: the command is the x position of mocap body 0 rather than ctrl.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        read: Callable[[np.ndarray], Observation],
        layout: Layout,
        qpos_eq: np.ndarray,
        command_eq: np.ndarray,
        period_steps: int = 1,
        kinematic: bool = False,
    ) -> None:
        if model.nq != model.nv:
            raise ValueError("the analysis needs nq == nv (slide and hinge joints only)")
        self.model, self.read, self.layout = model, read, layout
        self.data = mujoco.MjData(model)
        self.steps, self.kinematic = period_steps, kinematic
        self.nv, self.nu = model.nv, command_eq.size
        self.u0 = np.asarray(command_eq, dtype=float)
        self.x0 = np.concatenate([qpos_eq, np.zeros(self.nv), self.u0])

    def _load(self, x: np.ndarray) -> None:
        d, nv = self.data, self.nv
        mujoco.mj_resetData(self.model, d)
        d.qpos[:] = x[:nv]
        d.qvel[:] = x[nv : 2 * nv]
        self._apply(x[2 * nv :])

    def _apply(self, u: np.ndarray) -> None:
        if self.kinematic:
            self.data.mocap_pos[0, 0] = u[0]
        else:
            self.data.ctrl[:] = u

    def step(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        self._load(x)
        self._apply(u)
        for _ in range(self.steps):
            mujoco.mj_step(self.model, self.data)
        return np.concatenate([self.data.qpos, self.data.qvel, u])

    def measure(self, x: np.ndarray) -> np.ndarray:
        self._load(x)
        mujoco.mj_forward(self.model, self.data)
        return self.layout.vector(self.read(self.data.sensordata[None, :]))[0]

    def jacobians(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phi, Gamma, H of x_(k+1) = Phi x_k + Gamma u_k, y_k = H x_k."""
        x0, u0 = self.x0, self.u0
        n = x0.size
        phi = np.empty((n, n))
        h = np.empty((self.layout.size, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = FD_STEP
            phi[:, j] = (self.step(x0 + e, u0) - self.step(x0 - e, u0)) / (2 * FD_STEP)
            h[:, j] = (self.measure(x0 + e) - self.measure(x0 - e)) / (2 * FD_STEP)
        gamma = np.empty((n, self.nu))
        for j in range(self.nu):
            e = np.zeros(self.nu)
            e[j] = FD_STEP
            gamma[:, j] = (self.step(x0, u0 + e) - self.step(x0, u0 - e)) / (2 * FD_STEP)
        return phi, gamma, h


def target_qpos(model: mujoco.MjModel, scenario: Scenario) -> np.ndarray:
    """qpos of the target equilibrium: the plant moved rigidly by the final reference."""
    qpos = model.qpos0.copy()
    final = scenario.reference.final
    if scenario.spacecraft is None:
        qpos[:] = final[0]  # every slide joint of a chain moves with the actuator
        return qpos
    for joint, value in zip(nm.BUS_JOINTS, final, strict=True):
        qpos[model.joint(joint).qposadr[0]] = value
    for b in range(model.nbody):
        name = model.body(b).name
        if name in ("world", nm.BUS_BODY):
            continue
        p0 = model.body(b).pos[:2]
        for axis, delta in zip("xy", rigid_target(p0, np.zeros(2), final) - p0, strict=True):
            qpos[model.joint(f"{name}_{axis}").qposadr[0]] = delta
    return qpos


def scenario_plant(scenario: Scenario) -> LinearisedPlant:
    """The linearisable plant of a scenario, at its target."""
    sim = scenario.simulation
    kinematic = scenario.actuator == "ideal"
    if scenario.spacecraft is not None:
        model = configure(compile_model(build_spacecraft(scenario.spacecraft)), sim)
        read: Callable[[np.ndarray], Observation] = SpacecraftSensors(model).read
        layout = Layout(3, moment_bus=True)
    else:
        assert scenario.chain is not None
        model = chain_model(scenario.chain, kinematic, sim)
        read = ChainSensors(model).read
        layout = Layout(1)
    # at rest on target: no force held, or the kinematic actuator held at the reference
    command = scenario.reference.final[:1].copy() if kinematic else np.zeros(layout.n)
    return LinearisedPlant(
        model, read, layout, target_qpos(model, scenario), command, sim.control_period_steps, kinematic
    )


def closed_loop_matrix(scenario: Scenario) -> tuple[np.ndarray, float]:
    """The closed-loop transition matrix of a scenario and its control period."""
    plant = scenario_plant(scenario)
    period = scenario.simulation.control_period_s
    plant._load(plant.x0)
    mujoco.mj_forward(plant.model, plant.data)
    at = plant.read(plant.data.sensordata[None, :])
    form = scenario.make_controller().linear_form(period, plant.layout, at)  # type: ignore[attr-defined]
    phi, gamma, h = plant.jacobians()
    return close_loop(phi, gamma, h, form.A, form.B, form.C, form.D), period


def analyse(scenario: Scenario) -> StabilityResult:
    """Eigen-analysis of a scenario's closed loop at its target."""
    matrix, period = closed_loop_matrix(scenario)
    return modes_of(matrix, period)
