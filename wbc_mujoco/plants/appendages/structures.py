"""The appendage models that are not the lattice, on a planar spacecraft's bus: hinged
panels, beams and modal data, chosen by the panel table's ``model``.

    [[spacecraft.appendages]]
    model = "hinged"            # or "beam", "modal"; "lattice" (the default) is the paper's
    side = "left"
    ...                         # the model's own fields (HingedPanelsParams, BeamParams, ...)

    [[spacecraft.appendages.modes]]   # model = "modal" only: one table per mode (ModeData)

Each sits on a **mount**: a body without joints fixed to the bus at the attachment point
(x = +-attach_offset_x_m), in the bus frame, with a 6-axis load cell at its site (``force``
and ``torque`` sensors, ``mount_force``/``mount_torque``): the wrench the bus exerts on the
appendage, in bus axes, what a spacecraft fits at an interface. It is the only thing sensed
of the appendage. Each model also ends in a **tip** (a body without mass or joints at its
free end, the modal model's at its modal bodies), the point the metrics follow.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any, Final

from wbc_mujoco.config.schema import construct, fields, unknown_keys
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants import fixed_free
from wbc_mujoco.plants.appendages.beam import BeamParams, add_beam, beam_body
from wbc_mujoco.plants.appendages.hinged import HingedPanelsParams, add_hinged_panels, panel_body
from wbc_mujoco.plants.appendages.modal import (
    ROTATIONS,
    ModalAppendageParams,
    ModeData,
    add_modal_appendage,
    mode_body,
)

if TYPE_CHECKING:
    from dm_control import mjcf

__all__ = [
    "MODELS",
    "Structure",
    "add_structure",
    "first_mode_rad_s",
    "lumped_design",
    "mount_body",
    "mount_sensors",
    "parse_structure",
    "point_bodies",
    "rest_masses",
    "tip_bodies",
]

Structure = HingedPanelsParams | BeamParams | ModalAppendageParams
MODELS: Final = {"hinged": HingedPanelsParams, "beam": BeamParams, "modal": ModalAppendageParams}
# what a six-DOF bus's table defaults to where it differs from the planar one: a deployable
# array's hinge line across it, along y, its panels lying in the x-y plane (``hinged.py``);
# a beam bending in both planes (``beam.py``)
SPATIAL_DEFAULTS: Final = {"hinged": {"hinge_axis": "y"}, "beam": {"bending": "both"}}
PLANAR_MODAL_DIRECTIONS: Final = ("x", "y", "z", "rz")


def mount_body(side: str) -> str:
    return f"{side}_mount"


def mount_sensors(side: str) -> tuple[str, str]:
    """(force, torque) sensor names of a side's mount load cell."""
    return f"{side}_mount_force", f"{side}_mount_torque"


def tip_body(side: str) -> str:
    return f"{side}_tip"


def parse_structure(raw: dict[str, Any], where: str, *, spatial: bool = False) -> Structure:
    """The appendage of a panel table whose ``model`` is not ``lattice`` (problems under where),
    for a six-DOF bus (``spatial``: its defaults, ``SPATIAL_DEFAULTS``) or a planar one (which
    refuses what turns out of its plane by name)."""
    model = raw["model"]
    if model not in MODELS:
        allowed = ", ".join(["lattice", *MODELS])
        raise ParameterError(f"{where}.model", model, f"must be one of {allowed}")
    cls = MODELS[model]
    body = {**(SPATIAL_DEFAULTS.get(model, {}) if spatial else {}), **{k: v for k, v in raw.items() if k != "model"}}
    out = _modal(body, where) if cls is ModalAppendageParams else construct(cls, body, where, fields(cls))
    if not spatial:
        _check_planar(out, where)
    return out


def _check_planar(s: Structure, where: str) -> None:
    """A planar bus's appendage moves in its plane: hinges about z, modes along x, y, z or about z."""
    if isinstance(s, HingedPanelsParams) and s.hinge_axis != "z":
        raise ParameterError(f"{where}.hinge_axis", s.hinge_axis, "must be z on a planar bus (its plane's normal)")
    if isinstance(s, BeamParams) and s.bending != "in-plane":
        raise ParameterError(f"{where}.bending", s.bending, "must be in-plane on a planar bus")
    if isinstance(s, ModalAppendageParams):
        bad = [
            ParameterError(
                f"{where}.modes[{i}].direction",
                m.direction,
                f"must be one of {', '.join(PLANAR_MODAL_DIRECTIONS)} on a planar bus",
            )
            for i, m in enumerate(s.modes)
            if m.direction not in PLANAR_MODAL_DIRECTIONS
        ]
        if bad:
            raise ParameterError.several(bad)


def _modal(raw: dict[str, Any], where: str) -> ModalAppendageParams:
    problems = Problems()
    for err in unknown_keys(raw, fields(ModalAppendageParams), where):
        problems.add(err)
    modes_raw = raw.get("modes")
    if not isinstance(modes_raw, list) or not modes_raw or not all(isinstance(m, dict) for m in modes_raw):
        problems.add(ParameterError(f"{where}.modes", modes_raw, f"must be an array of tables [[{where}.modes]]"))
        problems.raise_if_any()
    modes = [
        problems.attempt(lambda m=m, i=i: construct(ModeData, m, f"{where}.modes[{i}]", fields(ModeData)))
        for i, m in enumerate(modes_raw)
    ]
    problems.raise_if_any()
    rest = {k: v for k, v in raw.items() if k in fields(ModalAppendageParams) and k != "modes"}
    return construct(lambda **kw: ModalAppendageParams(modes=tuple(modes), **kw), rest, where, list(rest))


def add_structure(root: mjcf.RootElement, bus: mjcf.Element, s: Structure, attach_x_m: float) -> None:
    """The mount with its load cell at x = +-attach_x_m, the appendage on it, and its tip."""
    sign = 1.0 if s.side == "right" else -1.0
    at = attach_x_m + (s.attach_x_m if isinstance(s, ModalAppendageParams) else 0.0)
    mount = bus.add("body", name=mount_body(s.side), pos=[sign * at, 0.0, 0.0])
    site = mount.add("site", name=f"{mount_body(s.side)}_site", pos=[0.0, 0.0, 0.0])
    force, torque = mount_sensors(s.side)
    root.sensor.add("force", name=force, site=site)
    root.sensor.add("torque", name=torque, site=site)
    if isinstance(s, HingedPanelsParams):
        add_hinged_panels(root, mount, s, 0.0, load_cell=False)
        last, length = panel_body(s.side, s.panels), s.panel_length_m
    elif isinstance(s, BeamParams):
        add_beam(root, mount, s, 0.0, load_cell=False)
        last, length = beam_body(s.side, s.segments), s.length_m / s.segments
    else:
        add_modal_appendage(root, mount, dataclasses.replace(s, attach_x_m=0.0), load_cell=False)
        return
    root.find("body", last).add("body", name=tip_body(s.side), pos=[length, 0.0, 0.0])


def point_bodies(s: Structure) -> list[str]:
    """The bodies whose positions are recorded (``mass_xy``): the tip, or the modal bodies."""
    return tip_bodies(s)


def tip_bodies(s: Structure) -> list[str]:
    if isinstance(s, ModalAppendageParams):
        return [mode_body(s.side, j) for j in range(1, len(s.modes) + 1)]
    return [tip_body(s.side)]


def rest_masses(s: Structure, attach_x_m: float) -> list[tuple[float, float, float, float]]:
    """(mass [kg], x, y [m] of its centre in the bus frame, own inertia about z [kg m^2]) of
    each rigid piece at rest."""
    sign = 1.0 if s.side == "right" else -1.0
    if isinstance(s, HingedPanelsParams):
        length = s.panel_length_m
        return [
            (s.panel_mass_kg, sign * (attach_x_m + (j - 0.5) * length), 0.0, s.inertia_centre_kgm2[2])
            for j in range(1, s.panels + 1)
        ]
    if isinstance(s, BeamParams):
        d, m = s.length_m / s.segments, s.total_mass_kg / s.segments
        own = m * (d * d + s.thickness_m**2) / 12
        return [(m, sign * (attach_x_m + (j - 0.5) * d), 0.0, own) for j in range(1, s.segments + 1)]
    at = sign * (attach_x_m + s.attach_x_m)
    out = [
        (0.0, at, 0.0, mode.effective_mass_kg)
        if mode.direction in ROTATIONS
        else (mode.effective_mass_kg, at, 0.0, 0.0)
        for mode in s.modes
    ]
    if s.residual_mass_kg > 0:
        out.append((s.residual_mass_kg, at, 0.0, s.residual_inertia_kgm2))
    return out


def first_mode_rad_s(s: Structure) -> float:
    """An estimate of the appendage's lowest clamped mode (rad/s), for the derived gains' cap."""
    if isinstance(s, HingedPanelsParams):
        return math.sqrt(s.hinge_stiffness_nm_per_rad / (s.panel_mass_kg * s.panel_length_m**2 / 3)) / s.panels
    if isinstance(s, BeamParams):
        return s.bending_rad_s(1)
    return min(2 * math.pi * m.frequency_hz for m in s.modes)


def lumped_design(s: Structure) -> tuple[float, float]:
    """(k, m): the lumped stiffness and mass of the appendage, for Z0 = sqrt(k m) (Sec. 3.1:
    "representative values of the lumped stiffness and mass"), where the file gives no design
    lattice and the spacecraft has no lattice panel to take one from.

    The appendage as a fixed-free chain of n equal masses m on equal springs k, its first
    mode the appendage's own, ``first_mode_rad_s``: w1 = 2 sqrt(k / m) sin(pi / (2 (2 n + 1))),
    so k = m (w1 / (2 sin(pi / (4 n + 2))))^2, with m its mass over n (a beam's segments, the
    hinged plates; for modal data one mass, the lowest mode's effective mass: k = m w1^2).
    The lattice of Table 1 is read the same way by the rule's bandwidth cap."""
    if isinstance(s, BeamParams):
        n, m = s.segments, s.total_mass_kg / s.segments
    elif isinstance(s, HingedPanelsParams):
        n, m = s.panels, s.panel_mass_kg
    else:
        n, m = 1, min(s.modes, key=lambda mode: mode.frequency_hz).effective_mass_kg
    return fixed_free.stiffness_for(first_mode_rad_s(s), m, n), m
