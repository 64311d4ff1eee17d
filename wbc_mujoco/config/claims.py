"""What a scenario says it should show: the outcome its test asserts (``[expect]``) and what
the paper claims of it (``[paper]``), with the thresholds and report tables the report
draws from them. Everything the report knows about a case comes from here, not from code.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Final

from wbc_mujoco.config.checks import check_bool, check_choice, check_non_negative, check_positive
from wbc_mujoco.config.schema import construct, fields
from wbc_mujoco.errors import ParameterError, Problems

__all__ = [
    "DEFAULT_ENERGY_LEFT",
    "DEFAULT_TARGET_TOLERANCE_M",
    "OUTCOMES",
    "REPORT_TABLES",
    "Expectation",
    "PaperClaim",
    "Threshold",
]

OUTCOMES: Final = ("settles", "bus_settles", "rests", "vibrates", "unstable")
DEFAULT_TARGET_TOLERANCE_M: Final = 5e-3
DEFAULT_ENERGY_LEFT: Final = 1e-4
REPORT_TABLES: Final = ("", "chain_sweeps", "moment_axis")


@dataclass(frozen=True)
class Threshold:
    """Where the closed loop turns unstable as parameters move (``[paper.threshold]``), found by
    bisection on the eigen-analysis (geometric, in [low, high]).

    Attributes:
        name: key of the threshold in the report's JSON.
        parameters: dotted parameters set together to the value (e.g. the actuator mass and
            the mass the PID is tuned for).
        low, high: the bracket.
        found: the report's line when a change is found; ``{value}`` is the threshold,
            ``{low}``/``{high}`` the bracket (Python format fields).
        none: the line when nothing changes in the bracket.
    """

    name: str
    parameters: tuple[str, ...]
    low: float
    high: float
    found: str
    none: str

    def __post_init__(self) -> None:
        p = Problems()
        if not isinstance(self.name, str) or not self.name:
            p.add(ParameterError("name", self.name, "must be a non-empty string"))
        if (
            not isinstance(self.parameters, (list, tuple))
            or not self.parameters
            or not all(isinstance(x, str) for x in self.parameters)
        ):
            p.add(ParameterError("parameters", self.parameters, "must be a non-empty list of dotted parameter names"))
        else:
            object.__setattr__(self, "parameters", tuple(self.parameters))
        low_ok = p.check(check_positive, "low", self.low)
        if p.check(check_positive, "high", self.high) and low_ok and self.low >= self.high:
            p.add(ParameterError("high", self.high, f"must be above low ({self.low:g})"))
        for name in ("found", "none"):
            text = getattr(self, name)
            try:
                text.format(value=1.0, low=1.0, high=2.0)
            except (AttributeError, KeyError, ValueError, IndexError):
                p.add(ParameterError(name, text, "must be a string with only {value}, {low}, {high} format fields"))
        p.raise_if_any()

    def line(self, value: float | None) -> str:
        text = self.none if value is None else self.found
        return text.format(value=value, low=self.low, high=self.high)


@dataclass(frozen=True)
class Expectation:
    """What the scenario's own test asserts (the ``[expect]`` table).

    Attributes:
        outcome: ``settles``: every point ends within target_tolerance_m of its target
            and settles. ``bus_settles``: the bus does, and the structure comes to rest as
            a rigid body, rotated by a final attitude error. ``rests``: no mode grows and
            the spacecraft comes to rest after each disturbance (every point within 2 % of
            its peak displacement of where it ends, the energy below energy_left_max of its
            peak), wherever that is: an impulse nothing measures may leave it off its target
            (the scenario's own test says where). ``vibrates``: no mode grows, but a
            residual vibration outlasts the run, at the frequency and decay rate of a lightly
            damped mode of the analysis.
            ``unstable``: the closed loop has a growing mode, and the simulation's energy
            grows at the analysed rate.
        target_tolerance_m: final-error bound for the points that must reach the target (m).
        energy_left_max: for ``settles``, ``bus_settles`` and ``rests``, the mechanical energy left at
            the end, as a fraction of the run's peak. 1e-4 (a residual vibration below 1 %
            of the peak deflection) suits continuous actuators; on/off thrusters keep a
            limit cycle of their minimum impulse bit, and noisy sensors keep the structure
            ringing, and their scenarios say how much they leave.
    """

    outcome: str = "settles"
    target_tolerance_m: float = DEFAULT_TARGET_TOLERANCE_M
    energy_left_max: float = DEFAULT_ENERGY_LEFT

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "outcome", self.outcome, OUTCOMES)
        p.check(check_positive, "target_tolerance_m", self.target_tolerance_m)
        if p.check(check_positive, "energy_left_max", self.energy_left_max) and self.energy_left_max >= 1:
            p.add(ParameterError("energy_left_max", self.energy_left_max, "must be below 1 (a fraction of the peak)"))
        p.raise_if_any()


@dataclass(frozen=True)
class PaperClaim:
    """What the paper says of this case (the ``[paper]`` table), for the report.

    Attributes:
        figure: e.g. "Fig. 9".
        claim: the paper's words.
        stable: the paper says the closed loop is stable (True) or unstable (False).
        settles: the paper says the system settles at its target.
        settling_time_max_s: the paper's bound on the settling time of the furthest points.
        attitude_error_max_rad: the paper's bound on the final attitude error.
        threshold: a stability threshold the report finds for this case (``[paper.threshold]``).
        table: a report table the case belongs to (``chain_sweeps``: the force-WBC k0 and
            m0 families; ``moment_axis``: the final attitude error by moment axis).
        variant_of: in the moment-axis table, the id of the case this one is a variant of.
        variant: the column this case fills there.
    """

    figure: str = ""
    claim: str = ""
    stable: bool | None = None
    settles: bool | None = None
    settling_time_max_s: float | None = None
    attitude_error_max_rad: float | None = None
    threshold: Threshold | None = None
    table: str = ""
    variant_of: str = ""
    variant: str = ""

    def __post_init__(self) -> None:
        p = Problems()
        p.check(check_choice, "table", self.table, REPORT_TABLES)
        for name in ("figure", "claim", "variant_of", "variant"):
            if not isinstance(getattr(self, name), str):
                p.add(ParameterError(name, getattr(self, name), "must be a string"))
        for name in ("stable", "settles"):
            if getattr(self, name) is not None:
                p.check(check_bool, name, getattr(self, name))
        for name in ("settling_time_max_s", "attitude_error_max_rad"):
            if getattr(self, name) is not None:
                p.check(check_non_negative, name, getattr(self, name))
        p.raise_if_any()


def parse_paper(doc: dict[str, Any]) -> PaperClaim:
    """[paper], with its optional [paper.threshold] table."""
    body = {k: v for k, v in doc.items() if k != "threshold"}
    threshold = None
    problems = Problems()
    if "threshold" in doc:
        raw = doc["threshold"]
        if not isinstance(raw, dict):
            problems.add(ParameterError("paper.threshold", raw, "must be a table"))
        else:
            threshold = problems.attempt(lambda: construct(Threshold, raw, "paper.threshold", fields(Threshold)))
    allowed = [f for f in fields(PaperClaim) if f != "threshold"]
    claim = problems.attempt(lambda: construct(PaperClaim, body, "paper", allowed))
    problems.raise_if_any()
    assert claim is not None
    return claim if threshold is None else dataclasses.replace(claim, threshold=threshold)
