"""MJCF of the 6-DOF spacecraft, generated with ``dm_control.mjcf`` and the shared pieces of
``plants/mjcf.py`` (the testbed's root options, springs as spatial tendons).

The bus is a body on a free joint (qpos: position, then wxyz quaternion; qvel: linear
velocity in world axes, then angular velocity in *bus* axes, MuJoCo's convention). Each
panel node is a dumbbell body on its own free joint under the world (see ``lattice``).

Actuators: six motors on the bus centre site with ``refsite`` = a world site, so each gear
selects a force along a *world* axis (force_x/y/z) or a torque about a world axis
(torque_x/y/z), applied at the bus centre whatever the attitude. (A motor on the free joint
itself would give world-axis forces but bus-axis torques.)

Thrusters (``[actuators] forces = torque = "thrusters"``): twelve box jets (or the explicit
set) as site actuators on the bus (``plants/mjcf.add_thrusters``), each with its thrust
sensor; the six motors stay, at zero command, so the model's sensors are the same.

Reaction wheels (``torque = "wheel"``): each rotor a body inside the bus at its centre on a
hinge about its spin axis (``actuators/wheel_set.wheel_axes``; the rotor's frame has z along
the axis, a thin disc's inertia I_w / 2, I_w / 2, I_w), driven by a gear-1 motor whose
ctrlrange repeats the torque limit, with a tachometer (jointvel) and the motor's
actuatorfrc. The bus body keeps m0 and the tensor I0 less the rotors' (the scenario's
figures are the whole bus's, its wheels included).

Hinged panels, beams and modal data (``params.structures``) sit on mounts fixed to the bus
at x = +-attach_offset_x_m, each with a 6-axis load cell (``plants/appendages/structures.py``).

Sensors (all at the bus; nothing measures the panels beyond their root springs and mounts):
    bus_pos, bus_quat          framepos / framequat of the bus centre (world frame).
    applied_{actuator}         actuatorfrc of each motor.
    system_com                 subtreecom of the world: an oracle.
    {root spring}_length       tendonpos  } load cell of each root spring: tension
    {root spring}_rate         tendonvel  } k (L - L0) + b dL/dt ...
    {root spring}_vector       framepos of its far end in its attachment site's frame
                               (the bus frame): the line of action.
"""

from __future__ import annotations

from typing import Final

import mujoco
import numpy as np
from dm_control import mjcf

from wbc_mujoco.actuators.thrusters import ThrusterSet, box_thrusters
from wbc_mujoco.actuators.wheel import WheelParams
from wbc_mujoco.actuators.wheel_set import rotors_inertia, wheel_axes
from wbc_mujoco.plants.appendages.structures import add_structure
from wbc_mujoco.plants.mjcf import (
    BUS_HALF_DEPTH_M,
    BUS_HALF_WIDTH_M,
    POINT_MASS_RADIUS_M,
    RGBA,
    add_load_cell,
    add_spring,
    add_thrusters,
    base_root,
)
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.lattice import (
    Spring6,
    dumbbell_inertia_kgm2,
    node_position,
    site_position,
    spacecraft_springs,
)
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params

__all__ = [
    "ACTUATOR_GEARS",
    "RGBA6",
    "bus_body_inertia",
    "bus_half_size_m",
    "build_spacecraft6",
    "thruster_set6",
]

ROTOR_RADIUS_M: Final = 0.035  # drawing only: the inertia is explicit
ROTOR_RGBA: Final = (0.8, 0.8, 0.2, 1.0)

# Visual only: geoms take no part in dynamics (no contacts, explicit inertials).
RGBA6: Final = {**RGBA, "node": RGBA["mass"], "wx": (0.60, 0.40, 0.80, 1.0), "wy": (0.60, 0.60, 0.60, 1.0)}
# One row per actuator of nm.ACTUATORS: (force x, y, z, torque x, y, z) in refsite (world) axes.
ACTUATOR_GEARS: Final = tuple(tuple(1.0 if i == k else 0.0 for i in range(6)) for k in range(6))


def bus_half_size_m(params: Spacecraft6Params) -> tuple[float, float, float]:
    """Half-sizes (x, y, z) of the bus box the build draws and the default jets sit on [m]."""
    bus = params.bus
    return (bus.attach_offset_x_m + BUS_HALF_WIDTH_M, bus.bar_height_m / 2.0, BUS_HALF_DEPTH_M)


def thruster_set6(params: Spacecraft6Params) -> ThrusterSet | None:
    """The spacecraft's thrusters: the explicit set, or twelve on the faces of the bus box
    (``actuators/thrusters.box_thrusters``); None when it has none."""
    table = params.actuators.thrusters
    if not params.actuators.uses_thrusters or table is None:
        return None
    if table.set:
        return ThrusterSet(table.jets())
    return box_thrusters(bus_half_size_m(params), table.max_thrust_n, table.response_time_s, table.isp_s)


def bus_body_inertia(params: Spacecraft6Params) -> tuple[float, np.ndarray]:
    """(mass, 3x3 tensor) of the bus body: m0 and I0 less the wheels' rotors, if any."""
    wheel = params.actuators.wheel if params.actuators.torque == "wheel" else None
    if wheel is None:
        return params.bus.mass_kg, params.bus.inertia
    return params.bus.mass_kg - len(wheel_axes(wheel)) * wheel.mass_kg, params.bus.inertia - rotors_inertia(wheel)


def _add_wheels(root: mjcf.RootElement, bus: mjcf.Element, wheel: WheelParams) -> None:
    for k, axis in enumerate(wheel_axes(wheel)):
        quat = np.zeros(4)
        mujoco.mju_quatZ2Vec(quat, axis)  # the rotor's z along its spin axis
        rotor = bus.add("body", name=nm.wheel_rotor(k), pos=[0.0, 0.0, 0.0], quat=quat.tolist())
        rotor.add("joint", name=nm.wheel_joint(k), type="hinge", axis=[0, 0, 1])
        i_w = wheel.inertia_kgm2
        rotor.add("inertial", pos=[0, 0, 0], mass=wheel.mass_kg, diaginertia=[i_w / 2, i_w / 2, i_w])
        rotor.add(
            "geom",
            name=f"{nm.wheel_rotor(k)}_geom",
            type="cylinder",
            size=[ROTOR_RADIUS_M, 0.005],
            contype=0,
            conaffinity=0,
            rgba=ROTOR_RGBA,
        )
        limit = wheel.max_torque_nm
        root.actuator.add(
            "motor",
            name=nm.wheel_motor(k),
            joint=nm.wheel_joint(k),
            gear=[1.0],
            ctrllimited="true",
            ctrlrange=[-limit, limit],
        )
        root.sensor.add("jointvel", name=nm.wheel_speed_sensor(k), joint=nm.wheel_joint(k))
        root.sensor.add("actuatorfrc", name=nm.wheel_torque_sensor(k), actuator=nm.wheel_motor(k))


def _add_bus(root: mjcf.RootElement, params: Spacecraft6Params) -> mjcf.Element:
    bus = root.worldbody.add("body", name=nm.BUS_BODY, pos=[0, 0, 0])
    bus.add("freejoint", name=nm.BUS_JOINT)
    mass, i = bus_body_inertia(params)
    bus.add(
        "inertial",
        pos=[0, 0, 0],
        mass=mass,
        fullinertia=[i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]],
    )
    size = list(bus_half_size_m(params))
    bus.add("geom", name="bus_geom", type="box", size=size, contype=0, conaffinity=0, rgba=RGBA6["bus"])
    bus.add("site", name=nm.BUS_CENTRE_SITE, pos=[0, 0, 0])
    for panel in params.panels:
        for row in nm.ROWS:
            for layer in nm.LAYERS:
                pos = site_position(params, (panel.side, 0, row, layer))
                bus.add("site", name=nm.attach_site(panel.side, row, layer), pos=list(pos))
    return bus


def _add_nodes(root: mjcf.RootElement, params: Spacecraft6Params) -> None:
    for panel in params.panels:
        half = panel.thickness / 2.0
        for j in range(1, panel.segments + 1):
            for row in nm.ROWS:
                x, y = node_position(params, panel.side, j, row)
                name = nm.node_body(panel.side, j, row)
                body = root.worldbody.add("body", name=name, pos=[x, y, 0.0])
                body.add("freejoint", name=nm.node_joint(panel.side, j, row))
                inertia = list(dumbbell_inertia_kgm2(panel))
                body.add("inertial", pos=[0, 0, 0], mass=panel.mass_kg, diaginertia=inertia)
                body.add(
                    "geom",
                    name=f"{name}_geom",
                    type="capsule",
                    fromto=[0, 0, -half, 0, 0, half],
                    size=[POINT_MASS_RADIUS_M],
                    contype=0,
                    conaffinity=0,
                    rgba=RGBA6["node"],
                )
                for layer in nm.LAYERS:
                    z = half if layer == "upper" else -half
                    body.add("site", name=nm.node_site(panel.side, j, row, layer), pos=[0, 0, z])


def _add_spring(root: mjcf.RootElement, spring: Spring6) -> None:
    add_spring(
        root,
        spring.name,
        nm.node_site(*spring.end_a),
        nm.node_site(*spring.end_b),
        spring.stiffness_n_per_m,
        spring.damping_ns_per_m,
        spring.rest_length_m,
        RGBA6[spring.kind],
    )


def build_spacecraft6(params: Spacecraft6Params) -> mjcf.RootElement:
    """The MJCF of a 6-DOF spacecraft: bus, panels, world-axis actuators, bus-side sensors."""
    root = base_root(params.name)
    root.worldbody.add("site", name=nm.WORLD_SITE, pos=[0, 0, 0])
    bus = _add_bus(root, params)
    _add_nodes(root, params)
    springs = spacecraft_springs(params)
    for spring in springs:
        _add_spring(root, spring)
    for structure in params.structures:  # hinged panels, beams, modal data on their mounts
        add_structure(root, bus, structure, params.bus.attach_offset_x_m)
    for actuator, gear in zip(nm.ACTUATORS, ACTUATOR_GEARS, strict=True):
        root.actuator.add("motor", name=actuator, site=nm.BUS_CENTRE_SITE, refsite=nm.WORLD_SITE, gear=list(gear))
    thrusters = thruster_set6(params)
    if thrusters is not None:
        add_thrusters(root, bus, thrusters)
    if params.actuators.torque == "wheel" and params.actuators.wheel is not None:
        _add_wheels(root, bus, params.actuators.wheel)

    sensor = root.sensor
    sensor.add("framepos", name=nm.SENSOR_BUS_POS, objtype="site", objname=nm.BUS_CENTRE_SITE)
    sensor.add("framequat", name=nm.SENSOR_BUS_QUAT, objtype="site", objname=nm.BUS_CENTRE_SITE)
    for actuator in nm.ACTUATORS:
        sensor.add("actuatorfrc", name=nm.sensor_applied(actuator), actuator=actuator)
    sensor.add("subtreecom", name=nm.SENSOR_SYSTEM_COM, body="world")
    for spring in springs:
        if spring.is_root:
            add_load_cell(root, spring.name, nm.node_site(*spring.end_a), nm.node_site(*spring.end_b))
    return root
