"""MJCF pieces every plant kind shares (``dm_control.mjcf``): the root with the testbed's
options, point masses, springs as spatial tendons, compiling, the model file text, the
integrator settings of a run, and reading a sensor by name.

Springs are spatial tendons between sites with a stiffness and a rest length, so their
force follows the current geometry exactly under any rotation; MuJoCo 4's polynomial and
plastic spring terms stay zero (linear, elastic). Gravity is zero and contacts are off.
"""

from __future__ import annotations

import os
from typing import Final

os.environ.setdefault("MUJOCO_GL", "disable")  # no display here; dm_control looks at import

import mujoco  # noqa: E402
from dm_control import mjcf  # noqa: E402

from wbc_mujoco.actuators.thrusters import ThrusterSet  # noqa: E402
from wbc_mujoco.config.checks import BUS_HALF_WIDTH_M, POINT_MASS_RADIUS_M  # noqa: E402
from wbc_mujoco.config.simulation import SimulationParams  # noqa: E402
from wbc_mujoco.plants.names import (  # noqa: E402
    loadcell_length,
    loadcell_rate,
    loadcell_vector,
    thrust_sensor,
    thruster_site,
)

__all__ = [
    "add_thrusters",
    "BUS_HALF_DEPTH_M",
    "BUS_HALF_WIDTH_M",
    "MJ_INTEGRATORS",
    "POINT_MASS_INERTIA_KGM2",
    "POINT_MASS_RADIUS_M",
    "RGBA",
    "XML_PRECISION_DIGITS",
    "add_load_cell",
    "add_point_mass",
    "add_spring",
    "base_root",
    "compile_model",
    "configure",
    "model_value",
    "sensor_slice",
    "to_xml",
]

DEFAULT_TIMESTEP_S: Final = 1e-3
DEFAULT_INTEGRATOR: Final = "RK4"
XML_PRECISION_DIGITS: Final = 15  # round-trips the decimal parameters of the scenario files

# Visual sizes only: geoms take no part in dynamics (no contacts, explicit inertials).
BUS_HALF_DEPTH_M: Final = 0.04
TENDON_WIDTH_M: Final = 0.004
THRUSTER_SITE_SIZE_M: Final = 0.005  # drawing only
# A point mass has no rotational inertia, but MuJoCo wants a positive one on every moving
# body. Its bodies only slide, so this value never enters the dynamics.
POINT_MASS_INERTIA_KGM2: Final = 1e-9

RGBA: Final = {
    "bus": (0.35, 0.38, 0.45, 1.0),
    "mass": (0.95, 0.65, 0.15, 1.0),
    "kx": (0.25, 0.55, 0.95, 1.0),
    "ky": (0.30, 0.80, 0.40, 1.0),
    "kd": (0.85, 0.30, 0.30, 1.0),
    "chain": (0.25, 0.55, 0.95, 1.0),
}

MJ_INTEGRATORS: Final = {
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


def base_root(model_name: str) -> mjcf.RootElement:
    root = mjcf.RootElement(model=model_name)
    root.compiler.inertiafromgeom = "false"
    root.compiler.angle = "radian"
    root.option.gravity = [0.0, 0.0, 0.0]
    root.option.timestep = DEFAULT_TIMESTEP_S
    root.option.integrator = DEFAULT_INTEGRATOR
    root.option.flag.contact = "disable"
    root.option.flag.energy = "enable"
    root.visual.headlight.ambient = [0.4, 0.4, 0.4]
    return root


def add_point_mass(
    root: mjcf.RootElement, name: str, joint_x: str, joint_y: str, site: str, pos: tuple[float, float], mass_kg: float
) -> None:
    body = root.worldbody.add("body", name=name, pos=[pos[0], pos[1], 0.0])
    body.add("joint", name=joint_x, type="slide", axis=[1, 0, 0])
    body.add("joint", name=joint_y, type="slide", axis=[0, 1, 0])
    body.add("inertial", pos=[0, 0, 0], mass=mass_kg, diaginertia=[POINT_MASS_INERTIA_KGM2] * 3)
    body.add(
        "geom",
        name=f"{name}_geom",
        type="sphere",
        size=[POINT_MASS_RADIUS_M],
        contype=0,
        conaffinity=0,
        rgba=RGBA["mass"],
    )
    body.add("site", name=site, pos=[0, 0, 0])


def add_spring(
    root: mjcf.RootElement,
    name: str,
    site_a: str,
    site_b: str,
    stiffness: float,
    damping: float,
    rest_length_m: float,
    rgba: tuple[float, ...],
) -> None:
    tendon = root.tendon.add(
        "spatial",
        name=name,
        stiffness=stiffness,
        damping=damping,
        springlength=rest_length_m,
        width=TENDON_WIDTH_M,
        rgba=rgba,
    )
    tendon.add("site", site=site_a)
    tendon.add("site", site=site_b)


def add_load_cell(root: mjcf.RootElement, spring: str, site_a: str, site_b: str) -> None:
    """The load cell of a root spring, sensed at the bus: its length and length rate (the
    load's magnitude and damping part) and the far end in the attachment frame (its line of
    action), ``names.loadcell_*``."""
    root.sensor.add("tendonpos", name=loadcell_length(spring), tendon=spring)
    root.sensor.add("tendonvel", name=loadcell_rate(spring), tendon=spring)
    root.sensor.add(
        "framepos", name=loadcell_vector(spring), objtype="site", objname=site_b, reftype="site", refname=site_a
    )


def add_thrusters(root: mjcf.RootElement, bus: mjcf.Element, thrusters: ThrusterSet) -> None:
    """Each thruster as a site actuator on the bus, with its thrust sensor.

    MuJoCo 4's site transmission applies ``ctrl * gear[:3]`` as a force and ``ctrl *
    gear[3:]`` as a torque, both in the site frame, at the site (a one-entry gear pushes
    along the site's *x* axis; tests/plants/test_thrusters.py checks it). Each site keeps
    the bus frame's orientation and ``gear = (u_x, u_y, u_z, 0, 0, 0)`` (u_z = 0 and the
    nozzle at z = 0 for a planar bus's jet), so ``ctrl`` is the
    thrust in newtons. No ctrlrange: the drive bounds the thrust (a thrust error may put
    the true thrust above nominal). A thruster with a response time is a ``general``
    actuator with ``dyntype="filter"``: its force is a state that follows ctrl with that
    time constant, integrated by RK4 with the rest (local error (h/tau)^5 / 120). Not
    ``filterexact``: MuJoCo 4.0.1 applies its exact update to the RK4-averaged rate, so
    tau = 5 ms at h = 1 ms acts as about 5.6 ms (exact under Euler only).
    """
    for t in thrusters.thrusters:
        position, direction = list(t.position_m), list(t.direction)
        position, direction = position + [0.0] * (3 - len(position)), direction + [0.0] * (3 - len(direction))
        site = bus.add("site", name=thruster_site(t.name), pos=position, size=[THRUSTER_SITE_SIZE_M])
        lagged = t.response_time_s > 0
        root.actuator.add(
            "general",
            name=t.name,
            site=site,
            gear=[*direction, 0.0, 0.0, 0.0],
            ctrllimited="false",
            gainprm=[1.0],
            dyntype="filter" if lagged else "none",
            dynprm=[t.response_time_s if lagged else 1.0],
        )
        root.sensor.add("actuatorfrc", name=thrust_sensor(t.name), actuator=t.name)


def model_value(value: float) -> float:
    """The number a generated model file holds for value (15 significant digits)."""
    return float(f"{value:.{XML_PRECISION_DIGITS}g}")


def to_xml(root: mjcf.RootElement) -> str:
    """The MJCF text of a model, deterministic for given parameters."""
    return root.to_xml_string(precision=XML_PRECISION_DIGITS)


def compile_model(root: mjcf.RootElement) -> mujoco.MjModel:
    """Compile an MJCF root into an MjModel."""
    return mujoco.MjModel.from_xml_string(to_xml(root))


def configure(model: mujoco.MjModel, sim: SimulationParams) -> mujoco.MjModel:
    """Apply the step size and integrator of sim to a compiled model (in place)."""
    model.opt.timestep = sim.timestep_s
    model.opt.integrator = MJ_INTEGRATORS[sim.integrator]
    return model


def sensor_slice(model: mujoco.MjModel, name: str) -> slice:
    """The slice of ``sensordata`` that holds the named sensor."""
    sensor = model.sensor(name)
    adr, dim = int(sensor.adr[0]), int(sensor.dim[0])
    return slice(adr, adr + dim)
