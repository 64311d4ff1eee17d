"""The new user's spacecraft of issue 24 (a 250 kg bus, yaw inertia 110 kg m^2, two 3 m, 12 kg
arrays whose first in-plane bending mode is 0.6 Hz, 0.5 % damping; a 1 m translation and a
0.3 rad slew, no gains), and the family of plants the derived gains are checked over.

The springs are fitted here with the independent numpy lattice (``lattice_reference``), not
by the package: the panel clamped at the bus (its three bus coordinates removed), the
springs in Table 1's ratio kx : ky : kd = 7 : 8 : 10 scaled so that the lowest eigenvalue of
K w = w^2 M w is the asked frequency (w^2 is linear in the scale, so one solve is exact);
the damping of every spring so that the first mode's modal damping ratio
phi' C phi / (2 w phi' M phi) is the asked one (C is K with every spring 1 N s/m).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
from lattice_reference import mass_matrix, stiffness_matrix

from wbc_mujoco.plants.planar.params import AppendageParams, BusParams, SpacecraftParams

RATIO = (7.0, 8.0, 10.0)  # kx : ky : kd, Table 1's


def _clamped(sc: SpacecraftParams) -> tuple[np.ndarray, np.ndarray]:
    """K and M of the panels with the bus held (its x, y, theta removed)."""
    return stiffness_matrix(sc)[3:, 3:], mass_matrix(sc)[3:, 3:]


def clamped_first_mode(sc: SpacecraftParams) -> tuple[float, np.ndarray]:
    """(w1 in rad/s, its mode shape) of the panels clamped at the bus."""
    k, m = _clamped(sc)
    w2, vectors = np.linalg.eig(np.linalg.solve(m, k))
    i = int(np.argmin(w2.real))
    return math.sqrt(w2[i].real), vectors[:, i].real


def first_mode_damping_ratio(sc: SpacecraftParams) -> float:
    """The modal damping ratio of the clamped first mode (the springs' viscous damping)."""
    w, phi = clamped_first_mode(sc)
    unit = tuple(dataclasses.replace(a, kx_n_per_m=1.0, ky_n_per_m=1.0, kd_n_per_m=1.0) for a in sc.appendages)
    c = stiffness_matrix(dataclasses.replace(sc, appendages=unit))[3:, 3:]
    damping = {a.damping_ns_per_m for a in sc.appendages}.pop()
    _, m = _clamped(sc)
    return float(damping * (phi @ c @ phi) / (2.0 * w * (phi @ m @ phi)))


def fitted(sc: SpacecraftParams, first_hz: float, damping_ratio: float) -> SpacecraftParams:
    """sc with every panel's springs scaled (RATIO) to a clamped first mode of first_hz and
    their damping to damping_ratio on that mode (the module docstring)."""

    def scaled(scale: float, damping: float) -> SpacecraftParams:
        apps = tuple(
            dataclasses.replace(
                a,
                kx_n_per_m=RATIO[0] * scale,
                ky_n_per_m=RATIO[1] * scale,
                kd_n_per_m=RATIO[2] * scale,
                damping_ns_per_m=damping,
            )
            for a in sc.appendages
        )
        return dataclasses.replace(sc, appendages=apps)

    w1, _ = clamped_first_mode(scaled(1.0, 0.0))
    scale = (2 * math.pi * first_hz / w1) ** 2
    if not damping_ratio:
        return scaled(scale, 0.0)
    return scaled(scale, damping_ratio / first_mode_damping_ratio(scaled(scale, 1.0)))


def family_plant(
    bus_kg: float, first_hz: float, segments: int, mass_ratio: float, *, panels: tuple[str, ...] = ("left", "right")
) -> SpacecraftParams:
    """A bus of bus_kg (a square bus of side (bus_kg / 250)^(1/3) * 1.6 m, its inertia that of a
    uniform plate, m a^2 / 6), panels of `segments` segments of 0.5 m whose point masses
    total mass_ratio * bus_kg, their springs fitted to a clamped first mode of first_hz
    and 0.5 % damping."""
    gap_m = 0.5
    side = 1.6 * (bus_kg / 250.0) ** (1.0 / 3.0)
    node = mass_ratio * bus_kg / (len(panels) * 2 * segments)
    bus = BusParams(mass_kg=bus_kg, inertia_kgm2=bus_kg * side**2 / 6.0, bar_height_m=gap_m, attach_offset_x_m=side / 2)
    apps = tuple(AppendageParams(side=s, segments=segments, mass_kg=node, gap_m=gap_m) for s in panels)
    name = f"family_{bus_kg:g}kg_{first_hz:g}hz_{segments}seg".replace(".", "p")
    return fitted(SpacecraftParams(name=name, bus=bus, appendages=apps), first_hz, 0.005)


SAT250 = fitted(
    SpacecraftParams(
        name="sat250",
        bus=BusParams(mass_kg=250.0, inertia_kgm2=110.0, bar_height_m=0.75, attach_offset_x_m=0.8),
        appendages=tuple(
            AppendageParams(side=s, segments=4, mass_kg=1.5, gap_m=0.75) for s in ("left", "right")
        ),  # 4 segments of two 1.5 kg masses: 12 kg and 3 m per array
    ),
    0.6,
    0.005,
)


def panel_lines(sc: SpacecraftParams) -> str:
    """The ``[[spacecraft.appendages]]`` tables of sc, every number written out."""
    out = ""
    for a in sc.appendages:
        out += f'\n[[spacecraft.appendages]]\nside = "{a.side}"\nsegments = {a.segments}\nmass_kg = {a.mass_kg!r}\n'
        out += f"gap_m = {a.gap_m!r}\nkx_n_per_m = {a.kx_n_per_m!r}\nky_n_per_m = {a.ky_n_per_m!r}\n"
        out += f"kd_n_per_m = {a.kd_n_per_m!r}\ndamping_ns_per_m = {a.damping_ns_per_m!r}\n"
    return out


def highest_mode_rad_s(sc: SpacecraftParams) -> float:
    """The free spacecraft's stiffest mode (rad/s), from the numpy lattice."""
    w2 = np.linalg.eigvals(np.linalg.solve(mass_matrix(sc), stiffness_matrix(sc))).real
    return float(np.sqrt(w2.max()))


def simulation_lines(sc: SpacecraftParams) -> str:
    """A [simulation] table whose step resolves the stiffest mode (omega dt <= 0.5, the
    sanity rule's 1 with a margin) at a 1 ms control period, or none where 1 ms does."""
    steps = math.ceil(highest_mode_rad_s(sc) * 1e-3 / 0.5)
    return "" if steps <= 1 else f"[simulation]\ntimestep_s = {1e-3 / steps!r}\ncontrol_period_steps = {steps}\n\n"


def scenario_text(sc: SpacecraftParams, *, controller: str = "", horizon_s: float = 30.0, extra: str = "") -> str:
    """A scenario file of sc flying a 1 m translation and a 0.3 rad slew over 5 s, only the
    controller lines given (and a finer step where the stiffest mode needs one)."""
    b = sc.bus
    text = f'title = "{sc.name}"\nhorizon_s = {horizon_s!r}\n\n[spacecraft]\nname = "{sc.name}"\n\n'
    text += simulation_lines(sc)
    text += f"[spacecraft.bus]\nmass_kg = {b.mass_kg!r}\ninertia_kgm2 = {b.inertia!r}\n"
    text += f"bar_height_m = {b.bar_height_m!r}\nattach_offset_x_m = {b.attach_offset_x_m!r}\n"
    text += panel_lines(sc)
    text += f'\n[controller]\ntype = "force_wbc"\n{controller}\n'
    text += '[reference.x]\ntype = "ramp"\namplitude = 1.0\nduration_s = 5.0\n\n'
    text += '[reference.theta]\ntype = "ramp"\namplitude = 0.3\nduration_s = 5.0\n'
    return text + extra


def write_sat250(path: Path, *, controller: str = "", horizon_s: float = 30.0, extra: str = "") -> Path:
    """The user's 250 kg spacecraft at path (no gains unless `controller` gives them)."""
    path.write_text(scenario_text(SAT250, controller=controller, horizon_s=horizon_s, extra=extra))
    return path
