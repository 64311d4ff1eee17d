"""MJCF of the planar spacecraft of Fig. 8, generated with ``dm_control.mjcf``.

The bus has slide-x, slide-y and hinge-z joints (in that order, so the slides stay along
world x and y whatever the attitude); each point mass is its own body under the world with
slide-x and slide-y joints; springs are spatial tendons (``plants/mjcf.py``).

Sensors (all at the bus; nothing measures the appendage beyond its root springs):
    bus_pos, bus_theta      bus pose (framepos of the bus centre, hinge angle).
    applied_*               the force/torque each actuator actually applied.
    system_com              mass centre of the whole spacecraft (an oracle: see docs/model.md).
    {root spring}_length    load cell of each root spring: its length (magnitude),
    {root spring}_rate      its rate of extension (damping part),
    {root spring}_vector    its far end in the attachment frame (line of action).

Spacecraft-grade actuators (``[actuators]``, ``plants/hardware.py``), only when a
scenario asks for them, so the paper's models are unchanged:
    thr_*                   body-fixed thrusters: site actuators on the bus (``add_thrusters``)
                            with a thrust sensor each, ``thr_*_thrust``;
    wheel_rotor             a reaction wheel rotor on a z hinge at the bus centre, its motor
                            and its speed, torque and momentum sensors (``add_reaction_wheel``).
"""

from __future__ import annotations

import math

from dm_control import mjcf

from wbc_mujoco.actuators.thrusters import ThrusterSet, corner_thrusters
from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.plants.appendages.structures import add_structure
from wbc_mujoco.plants.mjcf import (
    BUS_HALF_DEPTH_M,
    RGBA,
    add_load_cell,
    add_point_mass,
    add_spring,
    add_thrusters,
    base_root,
)
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.lattice import node_position, spacecraft_springs
from wbc_mujoco.plants.planar.params import SpacecraftParams

__all__ = ["add_reaction_wheel", "build_spacecraft", "thruster_set"]

ROTOR_RADIUS_M = 0.035  # drawing only: the inertia is explicit
ROTOR_RGBA = (0.8, 0.8, 0.2, 1.0)


def thruster_set(params: SpacecraftParams) -> ThrusterSet | None:
    """The spacecraft's thrusters: the explicit set, or eight at the corners of the bus box
    (the box ``build_spacecraft`` draws); None when it has none."""
    table = params.actuators.thrusters
    if not params.actuators.uses_thrusters or table is None:
        return None
    if table.set:
        return ThrusterSet(table.jets())
    half_width, half_height = params.bus.half_extent_m
    return corner_thrusters(half_width, half_height, table.max_thrust_n, table.response_time_s, table.isp_s)


def add_reaction_wheel(root: mjcf.RootElement, bus: mjcf.Element, wheel: WheelParams) -> None:
    """The rotor (a thin disc: transverse inertia I_w / 2) on a z hinge at the bus centre,
    its motor (ctrlrange repeats the torque limit, so MuJoCo enforces it whatever writes
    ctrl; the speed limit is the drive's) and its speed, torque and momentum sensors."""
    rotor = bus.add("body", name=nm.WHEEL_ROTOR, pos=[0.0, 0.0, 0.0])
    joint = rotor.add("joint", name=nm.WHEEL_JOINT, type="hinge", axis=[0, 0, 1])
    i_w = wheel.inertia_kgm2
    rotor.add("inertial", pos=[0, 0, 0], mass=wheel.mass_kg, diaginertia=[i_w / 2, i_w / 2, i_w])
    rotor.add(
        "geom",
        name=f"{nm.WHEEL_ROTOR}_geom",
        type="cylinder",
        size=[ROTOR_RADIUS_M, 0.01],
        contype=0,
        conaffinity=0,
        mass=0.0,
        rgba=ROTOR_RGBA,
    )
    root.actuator.add(
        "motor",
        name=nm.WHEEL_MOTOR,
        joint=joint,
        gear=[1.0],
        ctrllimited="true",
        ctrlrange=[-wheel.max_torque_nm, wheel.max_torque_nm],
    )
    root.sensor.add("jointvel", name=nm.SENSOR_WHEEL_SPEED, joint=joint)
    root.sensor.add("actuatorfrc", name=nm.SENSOR_WHEEL_TORQUE, actuator=nm.WHEEL_MOTOR)
    root.sensor.add("subtreeangmom", name=nm.SENSOR_WHEEL_MOMENTUM, body=rotor)


def build_spacecraft(params: SpacecraftParams) -> mjcf.RootElement:
    """The MJCF of a planar spacecraft: bus, panels, actuators and bus-side sensors."""
    root = base_root(params.name)
    bus_params = params.bus

    bus = root.worldbody.add("body", name=nm.BUS_BODY, pos=[0, 0, 0])
    bus.add("joint", name=nm.BUS_JOINT_X, type="slide", axis=[1, 0, 0])
    bus.add("joint", name=nm.BUS_JOINT_Y, type="slide", axis=[0, 1, 0])
    bus.add("joint", name=nm.BUS_JOINT_THETA, type="hinge", axis=[0, 0, 1])
    wheel = params.actuators.wheel if params.actuators.torque == "wheel" else None
    if wheel is None:
        bus.add("inertial", pos=[0, 0, 0], mass=bus_params.mass_kg, diaginertia=[bus_params.inertia] * 3)
    else:  # m0 and I0 are the whole bus's, its wheel included: the bus body keeps the rest
        i_w = wheel.inertia_kgm2
        inertia = [bus_params.inertia - i_w / 2, bus_params.inertia - i_w / 2, bus_params.inertia - i_w]
        bus.add("inertial", pos=[0, 0, 0], mass=bus_params.mass_kg - wheel.mass_kg, diaginertia=inertia)
    bus.add(
        "geom",
        name="bus_geom",
        type="box",
        contype=0,
        conaffinity=0,
        rgba=RGBA["bus"],
        size=[*bus_params.half_extent_m, BUS_HALF_DEPTH_M],
    )
    bus.add("site", name=nm.BUS_CENTRE_SITE, pos=[0, 0, 0])
    for app in params.appendages:
        for row in nm.ROWS:
            x, y = node_position(params, app.side, 0, row)
            bus.add("site", name=nm.attach_site(app.side, row), pos=[x, y, 0.0])

    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                add_point_mass(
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
        add_spring(
            root,
            spring.name,
            nm.node_site(*spring.node_a),
            nm.node_site(*spring.node_b),
            spring.stiffness_n_per_m,
            spring.damping_ns_per_m,
            math.dist(pa, pb),
            RGBA[spring.kind],
        )

    for structure in params.structures:  # hinged panels, beams, modal data on their mounts
        add_structure(root, bus, structure, bus_params.attach_offset_x_m)

    for actuator, joint in zip(nm.ACTUATORS, nm.BUS_JOINTS, strict=True):
        root.actuator.add("motor", name=actuator, joint=joint, gear=[1.0])
    thrusters = thruster_set(params)
    if thrusters is not None:
        add_thrusters(root, bus, thrusters)
    if wheel is not None:
        add_reaction_wheel(root, bus, wheel)

    sensor = root.sensor
    sensor.add("framepos", name=nm.SENSOR_BUS_POS, objtype="site", objname=nm.BUS_CENTRE_SITE)
    sensor.add("jointpos", name=nm.SENSOR_BUS_THETA, joint=nm.BUS_JOINT_THETA)
    for actuator in nm.ACTUATORS:
        sensor.add("actuatorfrc", name=nm.sensor_applied(actuator), actuator=actuator)
    sensor.add("subtreecom", name=nm.SENSOR_SYSTEM_COM, body="world")
    for spring in springs:
        if spring.is_root:
            add_load_cell(root, spring.name, nm.node_site(*spring.node_a), nm.node_site(*spring.node_b))
    return root
