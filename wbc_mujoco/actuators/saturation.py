"""Force and torque limits of the ideal motors: the command -> what the motors can give.

The paper (Sec. 2.3) argues that force WBC does not wind up under saturation because it
integrates the force actually *achieved* (the measured f_c), not the one requested. To
test that, the limit acts between the command and MuJoCo: ``SaturatedMotors`` writes the
limited command to ``ctrl``, so MuJoCo's ``actuatorfrc`` sensors report the achieved force
bit for bit (``report = "achieved"``, what the controller then integrates). For the
contrast, ``report = "commanded"`` feeds back the *requested* force instead, the windup a
controller suffers when it integrates what it asked for.

Per-axis limits clip each force axis and the torque independently, exactly what a motor's
``forcerange`` does. ``force_mode = "norm"`` instead limits the magnitude of the planar
force vector, keeping its direction (one gimballed or vectoring thruster, or an allocator
that scales the request to fit).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np

from wbc_mujoco.config.checks import check_choice, check_positive
from wbc_mujoco.errors import ParameterError, Problems, UsageError
from wbc_mujoco.sensing.observation import Observation

if TYPE_CHECKING:
    from wbc_mujoco.sim.plant import Plant

__all__ = ["FORCE_MODES", "REPORTS", "SaturatedMotors", "SaturationParams", "saturate"]

FORCE_MODES: Final = ("axis", "norm")
REPORTS: Final = ("achieved", "commanded")


@dataclass(frozen=True)
class SaturationParams:
    """Limits of the ideal motors (the ``[actuators.saturation]`` table); None: no limit.

    Attributes:
        max_force_n: limit of each force axis (``axis``) or of the force vector (``norm``).
        max_torque_nm: limit of the torque.
        force_mode: ``axis`` (clip each component) or ``norm`` (scale the vector).
        report: what the applied-force reading reports, ``achieved`` or ``commanded``.
    """

    max_force_n: float | None = None
    max_torque_nm: float | None = None
    force_mode: str = "axis"
    report: str = "achieved"

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("max_force_n", "max_torque_nm"):
            if getattr(self, name) is not None:
                p.check(check_positive, name, getattr(self, name))
        p.check(check_choice, "force_mode", self.force_mode, FORCE_MODES)
        p.check(check_choice, "report", self.report, REPORTS)
        p.raise_if_any()


def saturate(
    command: np.ndarray, params: SaturationParams, force_axes: np.ndarray, torque_axes: np.ndarray
) -> np.ndarray:
    """The achieved (B, n) force/torque of a (B, n) command under the limits (a new array)."""
    out = np.array(command, dtype=float, copy=True)
    f_max, t_max = params.max_force_n, params.max_torque_nm
    if f_max is not None and force_axes.size:
        forces = out[:, force_axes]
        if params.force_mode == "axis":
            out[:, force_axes] = np.clip(forces, -f_max, f_max)
        else:
            norm = np.linalg.norm(forces, axis=1, keepdims=True)
            with np.errstate(over="ignore"):  # a zero force: f_max / tiny is inf, and the factor 1
                out[:, force_axes] = forces * np.minimum(1.0, f_max / np.maximum(norm, np.finfo(float).tiny))
    if t_max is not None and torque_axes.size:
        out[:, torque_axes] = np.clip(out[:, torque_axes], -t_max, t_max)
    return out


class SaturatedMotors:
    """Ideal motors behind force and torque limits (an ``ActuatorModel``).

    Args:
        params: the limits.
        force_axes: command entries that are forces, e.g. (0, 1) for the planar bus.
        torque_axes: command entries that are torques, e.g. (2,).
        columns: the command entries (and ctrl columns) these motors drive; None: all.
    """

    exact_work: Final = True

    def __init__(
        self,
        params: SaturationParams,
        force_axes: Sequence[int],
        torque_axes: Sequence[int] = (),
        columns: Sequence[int] | None = None,
    ) -> None:
        if set(force_axes) & set(torque_axes):
            raise ParameterError("torque_axes", tuple(torque_axes), f"must not repeat a force axis {tuple(force_axes)}")
        self.params = params
        self.force_axes = np.asarray(force_axes, dtype=int)
        self.torque_axes = np.asarray(torque_axes, dtype=int)
        self.columns = None if columns is None else np.asarray(columns, dtype=int)
        self._ctrl: np.ndarray | None = None
        self._asked: np.ndarray | None = None

    def bind(self, plant: Plant) -> None:
        self._ctrl = plant.ctrl

    def reset(self, seeds: np.ndarray | None = None) -> None:
        self._asked = None

    def drive(self, command: np.ndarray, obs: Observation | None, period_steps: int) -> Iterator[int]:
        if self._ctrl is None:
            raise UsageError("bind() the motors to a plant first")
        achieved = saturate(command, self.params, self.force_axes, self.torque_axes)
        if self.columns is None:
            self._ctrl[:] = achieved
        else:
            self._ctrl[:, self.columns] = achieved[:, self.columns]
        self._asked = np.array(command, dtype=float, copy=True)
        yield period_steps

    def delivered(self) -> np.ndarray | None:
        """None when the sensors report the achieved force; the request under ``commanded``."""
        if self.params.report == "achieved" or self._asked is None:
            return None
        return self._asked
