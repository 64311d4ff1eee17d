"""MJCF generation with ``dm_control.mjcf``: the planar spacecraft of Fig. 8 and 1-D chains.

The spacecraft is planar. The bus has slide-x, slide-y and hinge-z joints (in that order,
so the slides stay along world x and y whatever the attitude); each point mass is its own
body under the world with slide-x and slide-y joints. Springs are spatial tendons between
sites, with a stiffness and a rest length, so their force follows the current geometry
exactly under any rotation. Gravity is zero and contacts are disabled.

Sensors (all at the bus; nothing measures the appendage beyond its root springs):
    bus_pos, bus_theta      bus pose (framepos of the bus centre, hinge angle).
    applied_*               the force/torque each actuator actually applied.
    system_com              mass centre of the whole spacecraft.
    {root spring}_length    load cell of each root spring: its length (magnitude),
    {root spring}_rate      its rate of extension (damping part),
    {root spring}_vector    its far end in the attachment frame (line of action).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Final

os.environ.setdefault("MUJOCO_GL", "disable")  # no display here; dm_control looks at import

import mujoco  # noqa: E402
from dm_control import mjcf  # noqa: E402

from wbc_mujoco import naming as nm  # noqa: E402
from wbc_mujoco.naming import Row, Side  # noqa: E402
from wbc_mujoco.params import AppendageParams, ChainParams, SpacecraftParams  # noqa: E402

DEFAULT_TIMESTEP_S: Final = 1e-3
DEFAULT_INTEGRATOR: Final = "RK4"
XML_PRECISION_DIGITS: Final = 15  # round-trips the decimal parameters of the scenario files

# Visual sizes only: geoms take no part in dynamics (no contacts, explicit inertials).
POINT_MASS_RADIUS_M: Final = 0.02
BUS_HALF_WIDTH_M: Final = 0.04
BUS_HALF_DEPTH_M: Final = 0.04
TENDON_WIDTH_M: Final = 0.004
# A point mass has no rotational inertia, but MuJoCo wants a positive one on every moving
# body. Its bodies only slide, so this value never enters the dynamics.
POINT_MASS_INERTIA_KGM2: Final = 1e-9

_RGBA = {
    "bus": (0.35, 0.38, 0.45, 1.0),
    "mass": (0.95, 0.65, 0.15, 1.0),
    "kx": (0.25, 0.55, 0.95, 1.0),
    "ky": (0.30, 0.80, 0.40, 1.0),
    "kd": (0.85, 0.30, 0.30, 1.0),
    "chain": (0.25, 0.55, 0.95, 1.0),
}


@dataclass(frozen=True)
class SpringSpec:
    """One spring of the lattice, as the builder and the independent checks see it.

    Attributes:
        name: tendon name.
        kind: ``kx``, ``ky`` or ``kd``.
        node_a: (side, column, row) of the first end; column 0 is the bus attachment.
        node_b: (side, column, row) of the second end.
        stiffness_n_per_m: spring constant.
        damping_ns_per_m: viscous damping along the spring.
    """

    name: str
    kind: str
    node_a: tuple[Side, int, Row]
    node_b: tuple[Side, int, Row]
    stiffness_n_per_m: float
    damping_ns_per_m: float

    @property
    def is_root(self) -> bool:
        return self.node_a[1] == 0


def _side_sign(side: Side) -> float:
    return -1.0 if side == "left" else 1.0


def node_position(params: SpacecraftParams, side: Side, column: int, row: Row) -> tuple[float, float]:
    """Rest position (x, y) in metres of a lattice node; column 0 is the bus attachment."""
    sign = _side_sign(side)
    row_sign = 1.0 if row == "top" else -1.0
    if column == 0:
        return sign * params.bus.attach_offset_x_m + 0.0, row_sign * params.bus.bar_height_m / 2.0
    app = params.appendage(side)
    assert app is not None
    return sign * (params.bus.attach_offset_x_m + column * app.gap_m), row_sign * app.gap_m / 2.0


def appendage_springs(app: AppendageParams) -> list[SpringSpec]:
    """Springs of one panel, root springs first: 5 per segment (Fig. 8)."""
    s, b = app.side, app.damping_ns_per_m
    springs = []
    for j in range(1, app.segments + 1):
        for row in nm.ROWS:
            springs.append(
                SpringSpec(nm.spring_horizontal(s, j, row), "kx", (s, j - 1, row), (s, j, row), app.kx_n_per_m, b)
            )
        springs.append(
            SpringSpec(nm.spring_diagonal(s, j, "up"), "kd", (s, j - 1, "bottom"), (s, j, "top"), app.kd_n_per_m, b)
        )
        springs.append(
            SpringSpec(nm.spring_diagonal(s, j, "down"), "kd", (s, j - 1, "top"), (s, j, "bottom"), app.kd_n_per_m, b)
        )
        springs.append(SpringSpec(nm.spring_vertical(s, j), "ky", (s, j, "top"), (s, j, "bottom"), app.ky_n_per_m, b))
    return springs


def spacecraft_springs(params: SpacecraftParams) -> list[SpringSpec]:
    return [spring for app in params.appendages for spring in appendage_springs(app)]


def _base_root(model_name: str) -> mjcf.RootElement:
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


def _add_point_mass(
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
        rgba=_RGBA["mass"],
    )
    body.add("site", name=site, pos=[0, 0, 0])


def _add_spring(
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


def build_spacecraft(params: SpacecraftParams) -> mjcf.RootElement:
    """The MJCF of a planar spacecraft: bus, panels, actuators and bus-side sensors."""
    root = _base_root(params.name)
    bus_params = params.bus

    bus = root.worldbody.add("body", name=nm.BUS_BODY, pos=[0, 0, 0])
    bus.add("joint", name=nm.BUS_JOINT_X, type="slide", axis=[1, 0, 0])
    bus.add("joint", name=nm.BUS_JOINT_Y, type="slide", axis=[0, 1, 0])
    bus.add("joint", name=nm.BUS_JOINT_THETA, type="hinge", axis=[0, 0, 1])
    bus.add("inertial", pos=[0, 0, 0], mass=bus_params.mass_kg, diaginertia=[bus_params.inertia] * 3)
    bus.add(
        "geom",
        name="bus_geom",
        type="box",
        contype=0,
        conaffinity=0,
        rgba=_RGBA["bus"],
        size=[bus_params.attach_offset_x_m + BUS_HALF_WIDTH_M, bus_params.bar_height_m / 2.0, BUS_HALF_DEPTH_M],
    )
    bus.add("site", name=nm.BUS_CENTRE_SITE, pos=[0, 0, 0])
    for app in params.appendages:
        for row in nm.ROWS:
            x, y = node_position(params, app.side, 0, row)
            bus.add("site", name=nm.attach_site(app.side, row), pos=[x, y, 0.0])

    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                _add_point_mass(
                    root,
                    nm.mass_body(app.side, j, row),
                    nm.mass_joint(app.side, j, row, "x"),
                    nm.mass_joint(app.side, j, row, "y"),
                    nm.mass_site(app.side, j, row),
                    node_position(params, app.side, j, row),
                    app.mass_kg,
                )

    springs = spacecraft_springs(params)
    for spring in springs:
        pa, pb = node_position(params, *spring.node_a), node_position(params, *spring.node_b)
        _add_spring(
            root,
            spring.name,
            nm.node_site(*spring.node_a),
            nm.node_site(*spring.node_b),
            spring.stiffness_n_per_m,
            spring.damping_ns_per_m,
            math.dist(pa, pb),
            _RGBA[spring.kind],
        )

    for actuator, joint in zip(nm.ACTUATORS, nm.BUS_JOINTS, strict=True):
        root.actuator.add("motor", name=actuator, joint=joint, gear=[1.0])

    sensor = root.sensor
    sensor.add("framepos", name=nm.SENSOR_BUS_POS, objtype="site", objname=nm.BUS_CENTRE_SITE)
    sensor.add("jointpos", name=nm.SENSOR_BUS_THETA, joint=nm.BUS_JOINT_THETA)
    for actuator in nm.ACTUATORS:
        sensor.add("actuatorfrc", name=nm.sensor_applied(actuator), actuator=actuator)
    sensor.add("subtreecom", name=nm.SENSOR_SYSTEM_COM, body="world")
    for spring in springs:
        if not spring.is_root:
            continue
        sensor.add("tendonpos", name=nm.loadcell_length(spring.name), tendon=spring.name)
        sensor.add("tendonvel", name=nm.loadcell_rate(spring.name), tendon=spring.name)
        sensor.add(
            "framepos",
            name=nm.loadcell_vector(spring.name),
            objtype="site",
            objname=nm.node_site(*spring.node_b),
            reftype="site",
            refname=nm.node_site(*spring.node_a),
        )
    return root


def build_chain(params: ChainParams, ideal_actuator: bool = False) -> mjcf.RootElement:
    """The MJCF of a 1-D chain along x: actuator m0 - k1 - m1 - k2 - m2 ...

    Args:
        params: the chain.
        ideal_actuator: if True the actuator is a mocap body the controller places
            exactly (Fig. 1, x0 = c); otherwise it is a mass on a slide joint driven by a
            force motor (Fig. 4).
    """
    root = _base_root(params.name)
    actuator = root.worldbody.add("body", name=nm.CHAIN_ACTUATOR_BODY, pos=[0, 0, 0], mocap=ideal_actuator)
    if not ideal_actuator:
        actuator.add("joint", name=nm.CHAIN_ACTUATOR_JOINT, type="slide", axis=[1, 0, 0])
        actuator.add("inertial", pos=[0, 0, 0], mass=params.actuator_mass_kg, diaginertia=[POINT_MASS_INERTIA_KGM2] * 3)
    actuator.add(
        "geom",
        name="actuator_geom",
        type="box",
        size=[BUS_HALF_WIDTH_M] * 3,
        contype=0,
        conaffinity=0,
        rgba=_RGBA["bus"],
    )
    actuator.add("site", name=nm.CHAIN_ACTUATOR_SITE, pos=[0, 0, 0])

    for i, mass in enumerate(params.masses_kg, start=1):
        body = root.worldbody.add("body", name=nm.chain_mass(i), pos=[i * params.gap_m, 0, 0])
        body.add("joint", name=nm.chain_joint(i), type="slide", axis=[1, 0, 0])
        body.add("inertial", pos=[0, 0, 0], mass=mass, diaginertia=[POINT_MASS_INERTIA_KGM2] * 3)
        body.add(
            "geom",
            name=f"{nm.chain_mass(i)}_geom",
            type="sphere",
            size=[POINT_MASS_RADIUS_M * 2],
            contype=0,
            conaffinity=0,
            rgba=_RGBA["mass"],
        )
        body.add("site", name=nm.chain_site(i), pos=[0, 0, 0])
    for i, k in enumerate(params.stiffnesses_n_per_m, start=1):
        site_a = nm.CHAIN_ACTUATOR_SITE if i == 1 else nm.chain_site(i - 1)
        _add_spring(
            root, nm.chain_spring(i), site_a, nm.chain_site(i), k, params.damping_ns_per_m, params.gap_m, _RGBA["chain"]
        )

    if not ideal_actuator:
        root.actuator.add("motor", name=nm.CHAIN_ACTUATOR_MOTOR, joint=nm.CHAIN_ACTUATOR_JOINT, gear=[1.0])
    sensor = root.sensor
    sensor.add("framepos", name=nm.CHAIN_SENSOR_ACTUATOR_POS, objtype="site", objname=nm.CHAIN_ACTUATOR_SITE)
    if not ideal_actuator:
        sensor.add("actuatorfrc", name=nm.CHAIN_SENSOR_APPLIED, actuator=nm.CHAIN_ACTUATOR_MOTOR)
    sensor.add("subtreecom", name=nm.SENSOR_SYSTEM_COM, body="world")
    sensor.add("tendonpos", name=nm.chain_sensor_spring_length(1), tendon=nm.chain_spring(1))
    sensor.add("tendonvel", name=nm.loadcell_rate(nm.chain_spring(1)), tendon=nm.chain_spring(1))
    return root


def model_value(value: float) -> float:
    """The number a generated model file holds for value (15 significant digits)."""
    return float(f"{value:.{XML_PRECISION_DIGITS}g}")


def to_xml(root: mjcf.RootElement) -> str:
    """The MJCF text of a model, deterministic for given parameters."""
    return root.to_xml_string(precision=XML_PRECISION_DIGITS)


def compile_model(root: mjcf.RootElement) -> mujoco.MjModel:
    """Compile an MJCF root into an MjModel."""
    return mujoco.MjModel.from_xml_string(to_xml(root))
