"""The rigid time-optimal bound of a compare file uses the force the actuators can give: on
the eight 10 N corner thrusters of ``fig09_thrusters`` at most 20 N per axis, not the
hundreds of newtons a controller may command of them (issue 25)."""

from __future__ import annotations

import math

from conftest import SCENARIOS

from wbc_mujoco.config.compare import load_compare
from wbc_mujoco.studies.compare import time_optimal_s


def _compare(tmp_path, base: str):  # type: ignore[no-untyped-def]
    path = tmp_path / "c.toml"
    path.write_text(f'title = "t"\nbase = "{SCENARIOS / base}"\n[controllers.force_wbc]\ntype = "force_wbc"\n')
    return load_compare(path)


def test_the_bound_on_thrusters_uses_their_capability_along_the_move(tmp_path):
    compare = _compare(tmp_path, "fig09_thrusters.toml")
    base = compare.base
    dx, dy = (float(v) for v in base.reference.final[:2])  # 0.6 m, 1 m
    distance = math.hypot(dx, dy)
    mass = base.plant_kind.rigid_body(base.plant).mass_kg
    # two 10 N jets push along each axis: the attainable force is a 20 N box, and along the
    # move's line it is cut where the steeper component (y) reaches 20 N
    force = 20.0 / (max(abs(dx), abs(dy)) / distance)
    expected = 2.0 * math.sqrt(distance * mass / force)
    bound = time_optimal_s(compare, {"force_peak_n": 519.0, "torque_peak_nm": None})
    assert math.isclose(bound, expected, rel_tol=1e-9)
    # a peak below the capability is the one used, as before
    low = time_optimal_s(compare, {"force_peak_n": 5.0, "torque_peak_nm": None})
    assert math.isclose(low, 2.0 * math.sqrt(distance * mass / 5.0), rel_tol=1e-12)


def test_the_bound_on_ideal_motors_is_the_commanded_peak(tmp_path):
    compare = _compare(tmp_path, "fig09_xy_translation.toml")
    base = compare.base
    distance = math.hypot(*(float(v) for v in base.reference.final[:2]))
    mass = base.plant_kind.rigid_body(base.plant).mass_kg
    bound = time_optimal_s(compare, {"force_peak_n": 519.0, "torque_peak_nm": None})
    assert math.isclose(bound, 2.0 * math.sqrt(distance * mass / 519.0), rel_tol=1e-12)
