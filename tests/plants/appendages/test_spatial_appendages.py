"""The appendage models on the six-DOF bus (issue 28): hinged plates flapping about y, beams
bending in both planes, modal data in six directions, against the closed forms the planar
tests use (``appendage_reference``) and independent of the code under test; the mounted load
cells give the interface load the bus feels (Newton-Euler on the bus); out-of-plane fields
are refused by name on a planar bus."""

from __future__ import annotations

import json
import math

import mujoco
import numpy as np
import pytest
from appendage_reference import clamped_plate_hz, hub_and_plate_hz
from conftest import ROOT

from wbc_mujoco.analysis.structure_modes import structure_modes
from wbc_mujoco.cli import main
from wbc_mujoco.config.scenario import load_scenario
from wbc_mujoco.controllers.so3 import quat_rotate
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.appendages.beam import BEAM_DEFAULT_SEGMENTS, EULER_BERNOULLI_BETA_L, BeamParams
from wbc_mujoco.plants.appendages.hinged import HingedPanelsParams
from wbc_mujoco.plants.appendages.modal import ModalAppendageParams, ModeData
from wbc_mujoco.plants.appendages.structures import parse_structure
from wbc_mujoco.plants.mjcf import compile_model
from wbc_mujoco.plants.spacecraft6.build import build_spacecraft6
from wbc_mujoco.plants.spacecraft6.kind import KIND
from wbc_mujoco.plants.spacecraft6.params import Bus6Params, Spacecraft6Params

BUS_MASS_KG = 80.0
BUS_INERTIA_KGM2 = ((3.0, 0.0, 0.0), (0.0, 4.0, 0.0), (0.0, 0.0, 5.0))
REL = 1e-7  # the modes' central differences (analysis/structure_modes.py)


def _model(*structures, offset_m: float = 0.3) -> mujoco.MjModel:
    bus = Bus6Params(mass_kg=BUS_MASS_KG, inertia_kgm2=BUS_INERTIA_KGM2, attach_offset_x_m=offset_m)
    return compile_model(
        build_spacecraft6(Spacecraft6Params(name="app6_test", bus=bus, panels=(), structures=structures))
    )


def _hinged(side: str = "right", panels: int = 1, axis: str = "y") -> HingedPanelsParams:
    return HingedPanelsParams(
        side, panels=panels, panel_mass_kg=6.0, panel_length_m=1.5, hinge_stiffness_nm_per_rad=40.0, hinge_axis=axis
    )


def test_a_clamped_plate_on_a_y_hinge_flaps_out_of_plane_at_sqrt_k_over_i_hinge() -> None:
    result = structure_modes(_model(_hinged()), clamped=True)
    (mode,) = result.modes
    assert mode.frequency_hz == pytest.approx(clamped_plate_hz(6.0, 1.5, 40.0), rel=REL)
    assert mode.shape == "bending out-of-plane" and mode.panels == ("right",)
    # it loads the bus along z and about y only: a rod on a hinge, (m d)^2 / I_hinge along z
    d, i_hinge = 1.5 / 2, 6.0 * 1.5**2 / 3
    assert mode.effective_mass["z"] == pytest.approx((6.0 * d) ** 2 / i_hinge, rel=REL)
    for axis in ("x", "y", "rx", "rz"):
        assert mode.effective_mass[axis] == pytest.approx(0.0, abs=1e-9)


def test_a_free_bus_and_plate_match_the_coupled_linear_model_in_the_x_z_plane() -> None:
    """The plate flaps about y: the hub's z and its rotation about y take part, its inertia
    about y the hub's; the other four rigid modes decouple (linearised)."""
    result = structure_modes(_model(_hinged()), clamped=False)
    (mode,) = result.modes
    assert len(result.rigid_hz) == 6
    expected = hub_and_plate_hz(BUS_MASS_KG, BUS_INERTIA_KGM2[1][1], 6.0, 1.5, 40.0, 0.3)
    assert mode.frequency_hz == pytest.approx(expected, rel=REL)


def test_a_z_hinge_on_the_six_dof_bus_swings_in_the_plane_as_the_planar_one() -> None:
    result = structure_modes(_model(_hinged(axis="z")), clamped=False)
    (mode,) = result.modes
    expected = hub_and_plate_hz(BUS_MASS_KG, BUS_INERTIA_KGM2[2][2], 6.0, 1.5, 40.0, 0.3)
    assert mode.frequency_hz == pytest.approx(expected, rel=REL) and mode.shape == "bending in-plane"


def _newton_on_the_bus(model: mujoco.MjModel, seed: int) -> None:
    """With the motors off and the bus not turning, m0 a = -f0 and I0 alpha = -M0 (bus
    centre): the reader's interface load is the whole load the appendages put on the bus."""
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    bus = model.joint("bus_free")
    quat = rng.standard_normal(4)
    data.qpos[3:7] = quat / np.linalg.norm(quat)  # the bus turned: the load is rotated to world axes
    data.qpos[7:] += 0.02 * rng.standard_normal(model.nq - 7)  # every appendage joint deflected
    data.qvel[6:] = 0.1 * rng.standard_normal(model.nv - 6)  # and moving; the bus at rest (no gyroscopic term)
    mujoco.mj_forward(model, data)
    obs = KIND.reader(model).read(data.sensordata[None].copy())
    m0 = model.body_mass[model.body("bus").id]
    i0 = np.array(BUS_INERTIA_KGM2)  # the bus's own tensor, bus axes
    assert bus.qposadr[0] == 0
    assert obs.interface[0, :3] == pytest.approx(-m0 * data.qacc[:3], rel=1e-9, abs=1e-9)
    moment = quat_rotate(data.qpos[3:7], -(i0 @ data.qacc[3:6]))  # qacc's angular part in bus axes
    assert obs.interface_moment_bus[0] == pytest.approx(moment, rel=1e-9, abs=1e-9)


def test_the_mounted_load_cells_give_newton_euler_on_the_bus_hinged() -> None:
    _newton_on_the_bus(_model(_hinged("left", panels=2), _hinged("right", panels=2, axis="z")), seed=3)


def test_a_planar_bus_refuses_a_hinge_out_of_its_plane_by_name() -> None:
    raw = {"model": "hinged", "side": "left", "hinge_axis": "y"}
    with pytest.raises(ParameterError) as err:
        parse_structure(raw, "spacecraft.appendages.left")
    assert err.value.field == "spacecraft.appendages.left.hinge_axis"
    assert parse_structure({"model": "hinged", "side": "left"}, "w", spatial=True).hinge_axis == "y"
    assert parse_structure({"model": "hinged", "side": "left"}, "w").hinge_axis == "z"


MODES6 = (
    ("z", 0.6, 0.005, 7.0),
    ("y", 1.1, 0.005, 6.0),
    ("rx", 1.5, 0.01, 2.0),  # torsion: an effective inertia, kg m^2
    ("ry", 2.2, 0.01, 3.0),
    ("rz", 0.8, 0.005, 20.0),
    ("x", 6.0, 0.02, 8.0),
)


def _modal(side: str = "right") -> ModalAppendageParams:
    modes = tuple(ModeData(f, zeta, m, direction) for direction, f, zeta, m in MODES6)
    return ModalAppendageParams(side, modes, residual_mass_kg=2.0, residual_inertia_kgm2=0.5, attach_x_m=0.1)


def test_modal_data_in_six_directions_gives_its_frequencies_damping_and_effective_masses() -> None:
    """Bus clamped, each spring-mass is a mode of its own frequency k = m w^2 and damping,
    loading the bus with its effective mass (inertia) along (about) its direction; a slide's
    body also loads the rotations its arm r reaches (r^2 m), a hinge's only its own axis."""
    result = structure_modes(_model(_modal()), clamped=True)
    by_frequency = sorted(MODES6, key=lambda mode: mode[1])
    assert [m.frequency_hz for m in result.modes] == pytest.approx([f for _, f, _, _ in by_frequency], rel=REL)
    assert [m.damping_ratio for m in result.modes] == pytest.approx([z for _, _, z, _ in by_frequency], rel=1e-6)
    for mode, (direction, _, _, mass) in zip(result.modes, by_frequency, strict=True):
        assert mode.effective_mass[direction] == pytest.approx(mass, rel=REL), direction
    r = 0.3 + 0.1  # the interface: the mount at attach_offset_x_m, the modes attach_x_m beyond it
    arms = {"z": "ry", "y": "rz"}  # a slide at (r, 0, 0) along z moves with ry, along y with rz
    for mode, (direction, _, _, mass) in zip(result.modes, by_frequency, strict=True):
        for axis, value in mode.effective_mass.items():
            expected = mass if axis == direction else (mass * r * r if arms.get(direction) == axis else 0.0)
            assert value == pytest.approx(expected, rel=1e-6, abs=1e-9), (direction, axis)
    sums = result.effective_sum()
    assert sums["z"] == pytest.approx(7.0, rel=REL) and sums["rx"] == pytest.approx(2.0, rel=REL)
    assert sums["ry"] == pytest.approx(3.0 + 7.0 * r * r, rel=REL)


def test_the_mounted_load_cells_give_newton_euler_on_the_bus_modal() -> None:
    _newton_on_the_bus(_model(_modal("left"), _hinged("right")), seed=5)


def test_a_planar_bus_refuses_a_mode_about_x_or_y_by_name() -> None:
    raw = {"model": "modal", "side": "right", "modes": [{"frequency_hz": 1.0, "damping_ratio": 0.0,
           "effective_mass_kg": 1.0, "direction": "z"}, {"frequency_hz": 2.0, "damping_ratio": 0.0,
           "effective_mass_kg": 1.0, "direction": "ry"}]}  # fmt: skip
    with pytest.raises(ParameterError) as err:
        parse_structure(raw, "spacecraft.appendages.right")
    assert [p.field for p in err.value.problems] == ["spacecraft.appendages.right.modes[1].direction"]
    assert parse_structure(raw, "w", spatial=True).modes[1].direction == "ry"


def test_the_modal_scenario_s_modes_command_returns_its_data(tmp_path, capsys) -> None:  # noqa: ANN001
    """``wbc-mujoco modes --clamped`` on modal_array_slew_3d: the given frequencies, twice (one
    array a side), and per axis the effective masses summed as given; about y and z the
    slides along z and y also load their arm's r^2 m (r = 0.3 m, the mounts)."""
    path = tmp_path / "modes.json"
    assert main(["modes", str(ROOT / "scenarios" / "modal_array_slew_3d.toml"), "--clamped", "--json", str(path)]) == 0
    written = json.loads(path.read_text())
    scenario = load_scenario(ROOT / "scenarios" / "modal_array_slew_3d.toml")
    given = sorted(m.frequency_hz for s in scenario.plant.structures for m in s.modes)
    assert [m["frequency_hz"] for m in written["modes"]] == pytest.approx(given, rel=REL)
    sums = written["effective_mass_sum"]
    r2 = 0.3**2
    expected = {"x": 16.0, "y": 14.0, "z": 14.0, "rx": 4.0, "ry": 40.0 + 14.0 * r2, "rz": 14.0 * r2}
    assert sums == pytest.approx(expected, rel=REL)
    assert "bus clamped: 10 flexible modes" in capsys.readouterr().out


def _beam(segments: int, side: str = "right", width_m: float = 0.02, thickness_m: float = 0.01) -> BeamParams:
    """A slender aluminium bar (L / w = 100), axially rigid, bending in both planes."""
    return BeamParams(
        side, 70e9, 2.0, width_m, thickness_m, density_kg_m3=2700.0, segments=segments, axial=False, bending="both"
    )


def _beam_errors(segments: int) -> tuple[np.ndarray, np.ndarray]:
    """The relative errors of the first three clamped bending modes against Euler-Bernoulli,
    in the plane (about z) and out of it (about y)."""
    p = _beam(segments)
    result = structure_modes(_model(p), clamped=True)
    errors = []
    for shape, out in (("bending in-plane", False), ("bending out-of-plane", True)):
        modes = [m for m in result.modes if m.shape == shape][:3]
        errors.append(
            [m.frequency_hz * 2 * math.pi / p.bending_rad_s(k + 1, out_of_plane=out) - 1 for k, m in enumerate(modes)]
        )
    return np.array(errors[0]), np.array(errors[1])


def test_a_six_dof_beam_converges_to_euler_bernoulli_in_both_planes() -> None:
    """The Hencky chain's error falls as 1 / n^2 in each plane (halving the segments'
    length quarters it, as in the plane); at the default segment count the two planes differ
    only by the sections' rotary inertia, the Rayleigh correction of mode k, at most
    (beta_k / L)^2 (w^2 - t^2) / 12 (for a pinned bar exactly 1 - 1 / sqrt(1 + x) <= x / 2)."""
    coarse_in, coarse_out = _beam_errors(BEAM_DEFAULT_SEGMENTS // 2)
    fine_in, fine_out = _beam_errors(BEAM_DEFAULT_SEGMENTS)
    assert np.all(fine_in < 0) and np.all(fine_out < 0)  # a chain of rigid segments is softer
    for coarse, fine in ((coarse_in, fine_in), (coarse_out, fine_out)):
        assert np.all((3.5 < coarse / fine) & (coarse / fine < 4.5))
    p = _beam(BEAM_DEFAULT_SEGMENTS)
    rayleigh = (np.array(EULER_BERNOULLI_BETA_L) / p.length_m) ** 2 * (p.width_m**2 - p.thickness_m**2) / 12
    assert np.all(np.abs(fine_out - fine_in) <= rayleigh)


def test_a_square_beam_bends_alike_in_both_planes() -> None:
    """w = t: the two planes are one problem turned by 90 degrees, every bending mode a pair."""
    p = _beam(BEAM_DEFAULT_SEGMENTS // 2, width_m=0.01, thickness_m=0.01)
    frequencies = sorted(m.frequency_hz for m in structure_modes(_model(p), clamped=True).modes)
    assert frequencies[0::2] == pytest.approx(frequencies[1::2], rel=REL)


def test_the_mounted_load_cells_give_newton_euler_on_the_bus_beam() -> None:
    _newton_on_the_bus(_model(_beam(4, "left"), _modal("right")), seed=11)
