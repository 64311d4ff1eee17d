"""The planar spacecraft frozen rigid, for the baselines' designs: its mass, its inertia
about the system mass centre and where that centre sits (``rigid_body``), and where every
coordinate goes when it moves rigidly (``rigid_motion``, the MuJoCo-free counterpart of
``kind.target_qpos``)."""

from __future__ import annotations

import mujoco
import numpy as np

from wbc_mujoco.controllers.rigid_motion import RigidMotion
from wbc_mujoco.controllers.rigid_pd import RigidBody, rigid_body_about_com
from wbc_mujoco.plants.appendages.structures import rest_masses
from wbc_mujoco.plants.planar import naming as nm
from wbc_mujoco.plants.planar.lattice import node_position
from wbc_mujoco.plants.planar.params import SpacecraftParams

__all__ = ["rigid_body", "rigid_motion"]


def rigid_body(params: SpacecraftParams) -> RigidBody:
    """M, J about the mass centre and the mass centre (bus frame) of the undeformed spacecraft:
    the bus (m0, I0 at its centre) and every point mass at its rest node."""
    masses, positions, own = [params.bus.mass_kg], [(0.0, 0.0)], [params.bus.inertia]
    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                masses.append(app.mass_kg)
                positions.append(node_position(params, app.side, j, row))
                own.append(0.0)
    for structure in params.structures:  # hinged panels, beams, modal data: their rigid pieces
        for m, x, y, i in rest_masses(structure, params.bus.attach_offset_x_m):
            masses.append(m)
            positions.append((x, y))
            own.append(i)
    return rigid_body_about_com(np.array(masses), np.array(positions), np.array(own))


def rigid_motion(model: mujoco.MjModel, params: SpacecraftParams) -> RigidMotion:
    """The bus joints and each point mass's slides, with its rest position (bus at the origin)."""
    axes = tuple(int(model.joint(j).qposadr[0]) for j in nm.BUS_JOINTS)
    points, rest = [], []
    for app in params.appendages:
        for j in range(1, app.segments + 1):
            for row in nm.ROWS:
                points.append([int(model.joint(nm.mass_joint(app.side, j, row, a)).qposadr[0]) for a in nm.LINEAR_AXES])
                rest.append(model.body(nm.mass_body(app.side, j, row)).pos[:2].copy())
    return RigidMotion(
        qpos0=model.qpos0.copy(),
        axes=axes,
        points=np.array(points, dtype=int).reshape(-1, 2),
        rest_xy=np.array(rest, dtype=float).reshape(-1, 2),
    )
