"""The bus as it is built (issue 24): ``size_m`` sets the drawn box and the default
thrusters' corners; without it the model is what it was (the committed model files are
checked by ``models --check``); a size that cannot hold the attachments, or a position with
three coordinates, is refused in one line that says how many are needed."""

from __future__ import annotations

import mujoco
import pytest

from wbc_mujoco.actuators.thrusters import ThrusterParams
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.hardware import ActuatorsParams
from wbc_mujoco.plants.mjcf import BUS_HALF_WIDTH_M, compile_model
from wbc_mujoco.plants.planar.build import build_spacecraft, thruster_set
from wbc_mujoco.plants.planar.params import BusParams, SpacecraftParams


def _sc(bus: BusParams) -> SpacecraftParams:
    return SpacecraftParams(bus=bus, actuators=ActuatorsParams(forces="thrusters", torque="thrusters"))


def test_the_bus_size_places_the_corner_thrusters_and_the_drawn_box() -> None:
    sc = _sc(BusParams(mass_kg=250.0, bar_height_m=0.75, attach_offset_x_m=0.8, size_m=(1.6, 1.6)))
    corners = {tuple(abs(c) for c in t.position_m) for t in thruster_set(sc).thrusters}  # type: ignore[union-attr]
    assert corners == {(0.8, 0.8)}
    model = compile_model(build_spacecraft(sc))
    assert model.geom("bus_geom").size[:2].tolist() == pytest.approx([0.8, 0.8])
    assert model.geom("bus_geom").type == mujoco.mjtGeom.mjGEOM_BOX


def test_without_a_size_the_box_is_the_attachment_bars_as_before() -> None:
    sc = _sc(BusParams(bar_height_m=0.4, attach_offset_x_m=0.8))
    corners = {tuple(abs(c) for c in t.position_m) for t in thruster_set(sc).thrusters}  # type: ignore[union-attr]
    assert corners == {(0.8 + BUS_HALF_WIDTH_M, 0.2)}


def test_bad_sizes_and_positions_say_what_is_needed() -> None:
    with pytest.raises(ParameterError, match=r"size_m = \[1.0, 1.6\]: must hold the attachment points"):
        BusParams(bar_height_m=0.75, attach_offset_x_m=0.8, size_m=(1.0, 1.6))
    with pytest.raises(ParameterError, match=r"size_m = \[1.6\]: must list 2 lengths"):
        BusParams(size_m=(1.6,))  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match=r"position_m = \[0.1, 0.2, 0.3, 0.4\]: must list 2 to 3 coordinates"):
        ThrusterParams("a", (0.1, 0.2, 0.3, 0.4), (1.0, 0.0))
    with pytest.raises(ParameterError, match=r"direction = \[1.0, 0.0\]: must have as many components as position_m"):
        ThrusterParams("a", (0.1, 0.2, 0.3), (1.0, 0.0))  # a six-DOF jet's position, a planar direction
