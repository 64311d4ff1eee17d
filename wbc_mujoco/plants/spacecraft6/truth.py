"""Ground truth of a 6-DOF spacecraft run: what MuJoCo knows and the bus does not.

Channels are functions of no arguments returning batch-first arrays from live (B, ...)
views of MjData fields (``bind(name)``: ``SinglePlant.bind`` or ``BatchPlant.bind``), as
the loop records them each control period. Momenta (on request: they cost a few
microseconds a period) are summed here from positions and velocities (every body is on a
free joint with its mass centre at its origin: qvel holds its origin's velocity in world
axes, then its angular velocity in body axes), so they check MuJoCo rather than repeat it.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from wbc_mujoco.plants.appendages.structures import point_bodies, tip_bodies
from wbc_mujoco.plants.base import Channel
from wbc_mujoco.plants.spacecraft6 import naming as nm
from wbc_mujoco.plants.spacecraft6.params import Spacecraft6Params

__all__ = ["node_names", "point_names", "spacecraft6_truth", "tip_nodes"]


def node_names(params: Spacecraft6Params) -> list[str]:
    """Every lattice node body (each on its free joint): side by side, column by column, top row first."""
    return [nm.node_body(a.side, j, row) for a in params.panels for j in range(1, a.segments + 1) for row in nm.ROWS]


def point_names(params: Spacecraft6Params) -> list[str]:
    """The bodies recorded as points: the lattice nodes, then each other appendage's tip (or
    modal bodies: ``structures.point_bodies``)."""
    return node_names(params) + [name for s in params.structures for name in point_bodies(s)]


def tip_nodes(params: Spacecraft6Params) -> dict[str, list[str]]:
    """The nodes of each panel's outermost column; the tip is their mean (both rows, and
    both layers, since a dumbbell's centre is the mean of its two sites); another
    appendage's tip body (the mean of its modal bodies)."""
    tips = {f"tip_{a.side}": [nm.node_body(a.side, a.segments, row) for row in nm.ROWS] for a in params.panels}
    tips.update({f"tip_{s.side}": tip_bodies(s) for s in params.structures})
    return dict(sorted(tips.items(), key=lambda kv: kv[0] != "tip_left"))


def spacecraft6_truth(
    model: mujoco.MjModel,
    params: Spacecraft6Params,
    bind: Callable[[str], np.ndarray],
    nodes: list[str] | None = None,
    momenta: bool = False,
) -> dict[str, Channel]:
    """Ground-truth channels.

    Args:
        model: the compiled model.
        params: its parameters.
        bind: name -> live (B, ...) view of an MjData field.
        nodes: the node bodies to record in node_xyz / node_axis (default: every node).
        momenta: also the linear and angular momentum channels.

    Returns:
        bus_qpos (B, 7): position and wxyz quaternion; node_xyz (B, N, 3) node centres and
        node_axis (B, N, 3) each dumbbell's axis (its upper site is at +h/2 along it);
        tip_{side} (B, 3); bus_spring_force (B, 6) qfrc_passive on the bus dofs (force in
        world axes, torque about the bus centre in bus axes); energy_j (B,); and with
        momenta: linear_momentum (B, 3) [kg m/s]; angular_momentum (B, 3) about the system
        mass centre, world axes [kg m^2/s].
    """
    bus_joint = model.joint(nm.BUS_JOINT)
    bus_q = np.arange(bus_joint.qposadr[0], bus_joint.qposadr[0] + 7)
    bus_v = np.arange(bus_joint.dofadr[0], bus_joint.dofadr[0] + 6)
    node_ids = np.array([model.body(n).id for n in (point_names(params) if nodes is None else nodes)], dtype=int)
    tips = {k: np.array([model.body(n).id for n in v], dtype=int) for k, v in tip_nodes(params).items()}
    moving = np.arange(1, model.nbody)
    jointed = model.body_jntadr[moving] >= 0  # a mount or a tip has no joint (-1 would wrap around)
    free = jointed & (model.jnt_type[model.body_jntadr[moving]] == mujoco.mjtJoint.mjJNT_FREE)
    wheels = {nm.wheel_rotor(k) for k in range(model.nbody)}
    rotors = np.array([b for b in moving if model.body(b).name in wheels], dtype=int)
    # reaction wheels: hinges inside the bus (its frame's velocity, plus spin); the mounted
    # appendages' bodies (hinges, slides: params.structures) are not summed in the momenta
    if momenta and params.structures:
        raise ValueError("momenta: the mounted appendages' bodies are not summed (lattice panels and wheels only)")
    bodies = np.concatenate([moving[free], rotors])  # the free bodies, then the rotors
    carrier = np.concatenate([moving[free], np.full(rotors.size, model.body(nm.BUS_BODY).id)])
    dof = model.jnt_dofadr[model.body_jntadr[carrier]]
    lin = dof[:, None] + np.arange(3)
    ang = dof[:, None] + np.arange(3, 6)
    spin_dof = model.jnt_dofadr[model.body_jntadr[rotors]]
    spin_joint = model.body_jntadr[rotors]
    mass = model.body_mass[bodies]
    principal = model.body_inertia[bodies]  # (nb, 3) in each body's inertial frame
    xpos, xipos, xmat, ximat = bind("xpos"), bind("xipos"), bind("xmat"), bind("ximat")
    qpos, qvel, passive, energy = bind("qpos"), bind("qvel"), bind("qfrc_passive"), bind("energy")
    xaxis = bind("xaxis") if rotors.size else None
    spin_inertia = model.body_inertia[rotors, 2]  # about each rotor's own z, its spin axis

    def velocities() -> tuple[np.ndarray, np.ndarray]:
        v = qvel[:, lin]  # (B, nb, 3) world
        rot = xmat[:, carrier].reshape(-1, len(bodies), 3, 3)
        omega = np.einsum("bnij,bnj->bni", rot, qvel[:, ang])  # body axes -> world axes
        if rotors.size:  # a rotor turns with the bus and spins about its axis
            omega[:, -rotors.size :] += qvel[:, spin_dof][:, :, None] * xaxis[:, spin_joint]  # type: ignore[index]
        return v, omega

    def structure_energy() -> np.ndarray:
        """MuJoCo's energy less the rotors' spin relative to the bus (stored on purpose):
        1/2 I_w ((a . w + phi')^2 - (a . w)^2) for each rotor."""
        total = energy.sum(axis=1)
        if not rotors.size:
            return total
        bus_omega = np.einsum("bij,bj->bi", xmat[:, carrier[-1]].reshape(-1, 3, 3), qvel[:, ang[-1]])  # world
        along = np.einsum("bkj,bj->bk", xaxis[:, spin_joint], bus_omega)  # type: ignore[index]
        rel = qvel[:, spin_dof]
        return total - 0.5 * (spin_inertia * ((along + rel) ** 2 - along**2)).sum(axis=1)

    def linear_momentum() -> np.ndarray:
        return np.einsum("n,bni->bi", mass, velocities()[0])

    def angular_momentum() -> np.ndarray:
        v, omega = velocities()
        com = np.einsum("n,bni->bi", mass, xipos[:, bodies]) / mass.sum()
        arm = xipos[:, bodies] - com[:, None, :]
        orbital = np.einsum("n,bni->bi", mass, np.cross(arm, v))
        frame = ximat[:, bodies].reshape(-1, len(bodies), 3, 3)
        local = np.einsum("bnji,bnj->bni", frame, omega) * principal  # I * (R^T omega)
        spin = np.einsum("bnij,bnj->bi", frame, local)
        return orbital + spin

    channels: dict[str, Channel] = {
        "bus_qpos": lambda: qpos[:, bus_q],
        "node_xyz": lambda: xpos[:, node_ids],
        "node_axis": lambda: xmat[:, node_ids, 2::3],  # third column of each rotation: body z
        "bus_spring_force": lambda: passive[:, bus_v],
        "energy_j": structure_energy,
    }
    if momenta:
        channels.update(linear_momentum=linear_momentum, angular_momentum=angular_momentum)
    for name, ids in tips.items():  # the two nodes of the outer column, or a tip body
        channels[name] = lambda ids=ids: xpos[:, ids].mean(axis=1)  # (a + b) / 2: exactly 0.5 (a + b)
    return channels
