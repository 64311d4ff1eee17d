"""The report's family figures: chain runs that differ in one parameter (Figs. 3, 5, 6),
the actuator and the last mass of each overlaid, with the ideal actuator dashed when it is
at hand; and the collector that writes them beside each run's own figure
(``figures.write_run_figure``)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Final

import numpy as np
from matplotlib.figure import Figure

from wbc_mujoco.config.scenario import Scenario
from wbc_mujoco.sim.trajectory import Trajectory
from wbc_mujoco.sinks.figures import (
    DIVERGED_CLIP,
    REFERENCE_STYLE,
    _active_end_s,
    _clip_limits,
    _cut_time,
    _finish,
    _new_figure,
    _save,
    _stride,
    write_run_figure,
)

__all__ = ["Member", "ReportFigures", "family_figure", "family_of", "member"]

_FAMILY: Final = re.compile(r"^(?P<family>.+)_(?P<param>m0|k0)_(?P<value>\d+(?:\.\d+)?)$")
_PARAM_LABEL: Final = {"m0": ("m0", "kg"), "k0": ("k0", "N/m")}


@dataclass
class Member:
    """What a family plot needs of one chain run, decimated."""

    label: str
    value: float
    time_s: np.ndarray
    actuator: np.ndarray
    last_mass: np.ndarray
    diverged_at_s: float | None


def member(scenario: Scenario, traj: Trajectory, label: str = "", value: float = 0.0) -> Member:
    s = _stride(len(traj.time_s))
    x0 = traj.truth["actuator_x"]
    xn = traj.truth["mass_x"][:, -1]
    return Member(label, value, traj.time_s[::s], (x0 - x0[0])[::s], (xn - xn[0])[::s], traj.diverged_at_s)


def family_of(scenario: Scenario) -> tuple[str, str, float] | None:
    """(family id, parameter, value) of a chain scenario named ``..._m0_<v>`` or ``..._k0_<v>``.

    The value is read from the scenario's own parameters, not from its name.
    """
    match = _FAMILY.match(scenario.id)
    if match is None:
        return None
    value = scenario.plant_kind.family_value(scenario.plant, scenario.controller, match["param"])
    return None if value is None else (match["family"], match["param"], float(value))


def family_figure(members: list[Member], param: str, title: str, ideal: Member | None = None) -> Figure:
    """The actuator and the last mass of every member, overlaid (Figs. 3, 5, 6).

    A diverging member is drawn until it leaves DIVERGED_CLIP times the step of the
    others; the time axis ends when the settling members are quiet.
    """
    fig, axes = _new_figure(2, 1)
    name, unit = _PARAM_LABEL[param]
    finals = [abs(float(m.actuator[-1])) for m in members if m.diverged_at_s is None and len(m.time_s)]
    step = max(finals, default=1.0) or 1.0
    ends = []
    for m in members:
        if len(m.time_s) < 2:
            continue
        if m.diverged_at_s is None:
            ends.append(_active_end_s(m.time_s, [m.actuator, m.last_mass]))
            continue
        out = np.flatnonzero(np.maximum(np.abs(m.actuator), np.abs(m.last_mass)) > DIVERGED_CLIP * step)
        ends.append(float(m.time_s[out[0]] if out.size else m.time_s[-1]))
    for row, (what, attr) in enumerate((("actuator x0", "actuator"), ("last mass", "last_mass"))):
        ax = axes[row, 0]
        for m in sorted(members, key=lambda m: m.value):
            suffix = f", diverged at {m.diverged_at_s:.3g} s" if m.diverged_at_s is not None else ""
            ax.plot(m.time_s, getattr(m, attr), label=f"{name} = {m.value:g} {unit}{suffix}", linewidth=1.2)
        if ideal is not None:
            ax.plot(ideal.time_s, getattr(ideal, attr), label="ideal actuator", **REFERENCE_STYLE)
        _clip_limits(ax, step)
        _finish(ax, "displacement (m)", f"{what}: response for each {name}")
        run_end = max((float(m.time_s[-1]) for m in members if len(m.time_s)), default=1.0)
        _cut_time([ax], max(ends, default=1.0), run_end)
    fig.suptitle(title, fontsize=11)
    return fig


@dataclass
class ReportFigures:
    """Figures for ``wbc-mujoco report``, made as the scenarios run (nothing is run twice).

    ``add`` draws a spacecraft run, or a chain run outside a family, at once; chain runs
    of a family (ids ``..._m0_<v>`` / ``..._k0_<v>``) are kept decimated and overlaid by
    ``finish``, with the ideal (kinematic) actuator's run dashed when one was run.
    """

    directory: Path
    written: list[tuple[str, Path]] = field(default_factory=list)
    _families: dict[str, tuple[str, str, list[Member]]] = field(default_factory=dict)
    _ideal: Member | None = None

    def add(self, scenario: Scenario, traj: Trajectory) -> None:
        if scenario.plant_kind.is_ideal_reference(scenario.plant):
            self._ideal = member(scenario, traj, "ideal actuator")
        family = family_of(scenario)
        if family is not None:
            fam_id, param, value = family
            self._families.setdefault(fam_id, (param, scenario.title, []))[2].append(
                member(scenario, traj, scenario.id, value)
            )
            return
        path = write_run_figure(scenario, traj, self.directory / f"{scenario.id}.png")
        self.written.append((f"{scenario.id}: {scenario.title}", path))

    def finish(self) -> list[tuple[str, Path]]:
        """Write the family figures; every figure written, as (caption, path), in order."""
        for fam_id, (param, title, members) in self._families.items():
            name, unit = _PARAM_LABEL[param]
            values = ", ".join(f"{m.value:g}" for m in sorted(members, key=lambda m: m.value))
            common = ", ".join(part for part in title.split(", ") if not part.startswith(f"{param} ="))
            caption = f"{fam_id}: {common}; {name} = {values} {unit}"
            fig = family_figure(members, param, caption, self._ideal)
            self.written.append((caption, _save(fig, self.directory / f"{fam_id}.png")))
        self._families.clear()
        return self.written
