"""The ``[controller]`` specs of the baselines WBC is compared with, for any plant kind that
can freeze itself rigid (``kind.rigid_body``, ``kind.rigid_motion``): each kind registers
a subclass that names it (``plants/planar/controllers.py``, ``plants/chain/controllers.py``).

* ``rigid_pd``: the PD tuned for the plant frozen rigid (``controllers/rigid_pd.py``), with
  optionally a notch or a low-pass on each axis's first flexible mode (``filters.py``) and/or
  a ZV, ZVD or EI shaper of the reference for that mode, or a cascade for its two lowest
  (``shaping.py``).
* ``lqr_oracle``: the full-state LQR (ORACLE) from the plant's own linearisation
  (``analysis/lqr_design.py``).

Every model-based design is made on the parameters the spec is given (the nominal plant);
the modes are those of ``analysis/modes.py`` (the plant linearised at rest, actuators held).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Final

from wbc_mujoco.config.checks import check_bool, check_choice, check_count, check_non_negative, check_positive
from wbc_mujoco.config.simulation import SimulationParams
from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.controllers.filters import FilterBank, Filtered, low_pass, notch, tustin
from wbc_mujoco.controllers.lqr import LqrWeights
from wbc_mujoco.controllers.rigid_pd import RigidPd, RigidPdGains
from wbc_mujoco.controllers.shaping import Shaper, cascade, ei, shape_reference, zv, zvd
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants.specs import ControllerSpec
from wbc_mujoco.references import Reference

if TYPE_CHECKING:
    from wbc_mujoco.analysis.flexible_modes import FlexibleMode

__all__ = ["FILTERS", "FILTER_PLACES", "SHAPERS", "LqrOracleSpec", "RigidPdSpec"]

FILTERS: Final = ("none", "notch", "low_pass")
FILTER_PLACES: Final = ("command", "measurement")
SHAPERS: Final = ("none", "zv", "zvd", "ei")
MAX_SHAPED_MODES: Final = 2
MAX_DAMPING: Final = 0.99  # a shaper is designed for an underdamped mode


@dataclass(frozen=True)
class RigidPdSpec(ControllerSpec):
    """The rigid PD baseline (defaults: no filter, no shaper).

    Attributes:
        natural_frequency_rad_s: closed-loop wn of the translation axes (Kp = M wn^2).
        damping_ratio: closed-loop zeta (Kd = 2 zeta wn M).
        derivative_filter_s: tau of the derivative's low-pass (0: a plain backward difference).
        filter: ``notch`` or ``low_pass`` on each axis's first flexible mode, or ``none``.
        filter_on: where the filter sits: the ``command`` it sends or the ``measurement``.
        notch_damping: the notch's pole damping zeta_p (its width, about 2 zeta_p w at -3 dB).
        low_pass_ratio: the low-pass corner over the axis's first flexible frequency.
        shaper: ``zv``, ``zvd``, ``ei`` on the reference, or ``none``.
        shaper_modes: 1 (the first flexible mode of each axis) or 2 (a cascade for its two lowest).
        ei_vibration: the EI shaper's design residual V.
    """

    natural_frequency_rad_s: float = 2.0
    damping_ratio: float = 0.7
    derivative_filter_s: float = 0.0
    filter: str = "none"
    filter_on: str = "command"
    notch_damping: float = 0.3
    low_pass_ratio: float = 0.5
    shaper: str = "none"
    shaper_modes: int = 1
    ei_vibration: float = 0.05

    def __post_init__(self) -> None:
        p = Problems()
        for name in ("natural_frequency_rad_s", "damping_ratio", "notch_damping", "low_pass_ratio"):
            p.check(check_positive, name, getattr(self, name))
        p.check(check_non_negative, "derivative_filter_s", self.derivative_filter_s)
        p.check(check_choice, "filter", self.filter, FILTERS)
        p.check(check_choice, "filter_on", self.filter_on, FILTER_PLACES)
        p.check(check_choice, "shaper", self.shaper, SHAPERS)
        p.check(check_count, "shaper_modes", self.shaper_modes, 1, MAX_SHAPED_MODES)
        if p.check(check_non_negative, "ei_vibration", self.ei_vibration) and self.ei_vibration >= 1:
            p.add(ParameterError("ei_vibration", self.ei_vibration, "must be below 1 (a fraction of the vibration)"))
        p.raise_if_any()

    def tunable(self, plant: Any) -> dict[str, float]:
        """The gain ``wbc-mujoco tune`` scales: wn (Kp = M wn^2 and Kd = 2 zeta wn M follow)."""
        return {"natural_frequency_rad_s": float(self.natural_frequency_rad_s)}

    # --- what a kind's subclass provides ------------------------------------------------
    def kind(self) -> Any:
        raise NotImplementedError

    def frequencies(self, n_axes: int) -> tuple[float, ...]:
        """wn per axis (a subclass may give the attitude its own)."""
        return (self.natural_frequency_rad_s,) * n_axes

    def com_offset(self, body: Any) -> tuple[float, float] | None:
        return None

    # --- the design ---------------------------------------------------------------------
    @property
    def uses_modes(self) -> bool:
        return self.filter != "none" or self.shaper != "none"

    def _shaper(self, modes: tuple[FlexibleMode, ...]) -> Shaper | None:
        if self.shaper == "none" or not modes:
            return None
        parts = []
        for mode in modes[: self.shaper_modes]:
            zeta = min(max(mode.damping_ratio, 0.0), MAX_DAMPING)
            if self.shaper == "zv":
                parts.append(zv(mode.frequency_rad_s, zeta))
            elif self.shaper == "zvd":
                parts.append(zvd(mode.frequency_rad_s, zeta))
            else:
                parts.append(ei(mode.frequency_rad_s, self.ei_vibration))
        return cascade(*parts)

    def _bank(self, modes: tuple[tuple[FlexibleMode, ...], ...], period_s: float) -> FilterBank | None:
        if self.filter == "none":
            return None
        sections = []
        for axis in modes:
            if not axis:
                sections.append([])
                continue
            w = axis[0].frequency_rad_s
            if self.filter == "notch":
                sections.append([tustin(notch(w, self.notch_damping), period_s, w)])
            else:
                wc = self.low_pass_ratio * w
                sections.append([tustin(low_pass(wc), period_s, wc)])
        return FilterBank(sections)

    def make(self, plant: Any, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        from wbc_mujoco.analysis.flexible_modes import open_loop  # the designs linearise the plant: MuJoCo

        sim = simulation if simulation is not None else SimulationParams()
        kind = self.kind()
        body = kind.rigid_body(plant)
        n = len(body.axis_inertias)
        gains = RigidPdGains.pole_placement(
            body, self.frequencies(n), self.damping_ratio, derivative_filter_s=self.derivative_filter_s
        )
        modes = open_loop(kind, plant, sim).flexible_modes() if self.uses_modes else ((),) * n
        shaped = shape_reference(reference, [self._shaper(m) for m in modes]) if self.shaper != "none" else reference
        pd = RigidPd(gains, shaped, self.com_offset(body))
        bank = self._bank(modes, sim.control_period_s)
        if bank is None:
            return pd
        if self.filter_on == "command":
            return Filtered(pd, command=bank)
        return Filtered(pd, measurement=bank)


@dataclass(frozen=True)
class LqrOracleSpec(ControllerSpec):
    """The ORACLE full-state LQR, Bryson's scales as fields (``controllers/lqr.LqrWeights``);
    ``track_rate``: follow the reference's rigid motion in velocity too (false: in position only)."""

    position_m: float = 0.01
    angle_rad: float = 0.01
    velocity_m_per_s: float = 0.1
    rate_rad_per_s: float = 0.1
    force_n: float = 50.0
    torque_nm: float = 1.0
    track_rate: bool = True

    def __post_init__(self) -> None:
        p = Problems()
        p.attempt(self.weights)  # every scale at once
        p.check(check_bool, "track_rate", self.track_rate)
        p.raise_if_any()

    def weights(self) -> LqrWeights:
        return LqrWeights(**{f.name: getattr(self, f.name) for f in fields(LqrWeights)})

    def kind(self) -> Any:
        raise NotImplementedError

    def make(self, plant: Any, reference: Reference, simulation: SimulationParams | None = None) -> Controller:
        from wbc_mujoco.analysis.lqr_design import design_lqr  # the design linearises the plant: MuJoCo

        sim = simulation if simulation is not None else SimulationParams()
        return design_lqr(self.kind(), plant, sim, reference, self.weights(), self.track_rate).oracle
