"""The structure's own (open-loop) modes, free-floating or with the bus clamped.

The uncontrolled plant is linearised at rest (``model.qpos0``, every actuator off): the
mass matrix M from ``mj_fullM``, the stiffness K = -d qfrc_passive / dq and the damping
C = -d qfrc_passive / d qvel by central differences (``FD_STEP``) in the tangent space
(``mj_integratePos``, so free joints linearise like slides). Every passive element takes
part: tendon springs, joint springs (``stiffness``/``springref``) and dampers. K is
symmetrised; its asymmetry is round-off at rest (no preload).

* **Free-floating**: K v = w^2 M v on every DOF. Modes with w^2 below ``RIGID_ABS_RAD2_S2``
  are the rigid-body modes (and mechanisms: a wheel rotor, a dumbbell's spin), listed apart.
* **Clamped**: the bus's DOFs (the body of DOF 0, the body the controller acts on) are
  removed: K_ff v = w^2 M_ff v.

``frequency_hz`` is the undamped natural frequency w / 2 pi. The damping ratio is that of
the eigenvalue s of the damped first-order system [[0, I], [-M^-1 K, -M^-1 C]] nearest to
i w: -Re(s) / |s| (exact for non-proportional damping; 0 without dampers).

**Effective mass** (clamped modes): a unit motion of bus axis a moves the structure rigidly,
psi_a (psi_a,b = e_a on the bus, -K_ff^+ K_fb on the rest: the static, hence rigid,
response). A clamped mode phi (phi^T M_ff phi = 1) loads the bus with the participation
L_a = phi^T (M_ff psi_f + M_fb); its effective mass on axis a is L_a^2 (kg along a slide or
a free joint's translation, kg m^2 about a hinge or a free joint's rotation). Summed over
every clamped mode they give the structure's mass along that axis less what moves rigidly
with the bus: ``rigid_mass`` - ``residual_mass``; for point masses on their own slides
(the lattice) the residual is exactly the bus's own mass (or inertia).

**Shape**: each body's kinetic energy in the mode, split by world axis (translation along x,
y, z and rotation about x, y, z, with the body's principal inertia, aligned with the world at
rest in every model here). Panels lie along x in the x-y plane: ``axial`` (x translation),
``bending in-plane`` (y translation, rotation about z), ``bending out-of-plane`` (z
translation, rotation about y), ``torsion`` (rotation about x); a class holding at least
``SHAPE_SHARE`` of the energy off the bus names the mode, ``mixed`` otherwise. The panels
taking part are the groups (body name up to its first ``_``: ``left``, ``right``) holding at
least ``PANEL_SHARE`` of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Final

import mujoco
import numpy as np
import scipy.linalg

__all__ = [
    "FD_STEP",
    "PANEL_SHARE",
    "SHAPE_SHARE",
    "StructureMode",
    "StructureModes",
    "bus_axes",
    "damping_ratios",
    "structure_matrices",
    "structure_modes",
]

FD_STEP: Final = 1e-6  # central differences: truncation ~1e-12, round-off ~1e-10 (relative)
# w^2 at most this (w 1e-3 rad/s): a rigid-body (or mechanism) mode. Measured: the rigid modes
# of Table 1 and its six-DOF and wheel variants come out at |w^2| <= 2.1e-8 (round-off of the
# tendons' lengths), the softest flexible mode of any model here at >= 40 rad^2/s^2.
RIGID_ABS_RAD2_S2: Final = 1e-6
RIGID_REL: Final = 1e-14  # or this fraction of the largest w^2, if that is more
SHAPE_SHARE: Final = 2.0 / 3.0
PANEL_SHARE: Final = 0.05
_SHAPES: Final = ("axial", "bending in-plane", "bending out-of-plane", "torsion")
# energy component (tx, ty, tz, rx, ry, rz) -> shape class
_CLASS_OF: Final = (0, 1, 2, 3, 2, 1)
_FREE_AXES: Final = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class StructureMode:
    """One open-loop mode.

    Attributes:
        frequency_hz: undamped natural frequency.
        damping_ratio: of the damped system's eigenvalue nearest to it.
        effective_mass: axis -> effective mass [kg] (translation) or inertia [kg m^2]
            (rotation) it loads onto the clamped bus; None for a free-floating mode.
        shape: ``axial``, ``bending in-plane``, ``bending out-of-plane``, ``torsion``, ``mixed``.
        panels: the groups taking part, largest share first.
        bus_share: the bus's share of the modal kinetic energy (0 when clamped).
    """

    frequency_hz: float
    damping_ratio: float
    effective_mass: dict[str, float] | None
    shape: str
    panels: tuple[str, ...]
    bus_share: float

    def as_dict(self, rotational: frozenset[str] = frozenset()) -> dict[str, Any]:
        out: dict[str, Any] = {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio}
        if self.effective_mass is None:
            out["effective_mass_kg"] = None
            out["effective_inertia_kgm2"] = None
        else:
            out["effective_mass_kg"] = {a: v for a, v in self.effective_mass.items() if a not in rotational}
            out["effective_inertia_kgm2"] = {a: v for a, v in self.effective_mass.items() if a in rotational}
        return {**out, "shape": self.shape, "panels": list(self.panels), "bus_share": self.bus_share}


@dataclass(frozen=True)
class StructureModes:
    """The modes of one structure.

    Attributes:
        clamped: the bus held fixed.
        axes: the bus axes (``x``, ``y``, ``theta``; a free joint's ``x`` .. ``rz``).
        rotational: the axes that are rotations (their masses are inertias, kg m^2).
        modes: the flexible modes, lowest first.
        rigid_hz: the rigid-body (or mechanism) modes' frequencies, listed apart.
        rigid_mass: axis -> the whole structure's mass (inertia about the bus axis) moved rigidly.
        residual_mass: axis -> rigid_mass less the clamped modes' effective masses (clamped only).
    """

    clamped: bool
    axes: tuple[str, ...]
    rotational: frozenset[str]
    modes: list[StructureMode]
    rigid_hz: list[float]
    rigid_mass: dict[str, float]
    residual_mass: dict[str, float] = field(default_factory=dict)

    def effective_sum(self) -> dict[str, float]:
        """axis -> the effective masses summed over the flexible modes (clamped)."""
        return {a: float(sum((m.effective_mass or {}).get(a, 0.0) for m in self.modes)) for a in self.axes}

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "clamped": self.clamped,
            "axes": list(self.axes),
            "rotational_axes": sorted(self.rotational),
            "rigid_body_modes": [{"frequency_hz": f} for f in self.rigid_hz],
            "modes": [m.as_dict(self.rotational) for m in self.modes],
            "rigid_mass": self.rigid_mass,
        }
        if self.clamped:
            out["effective_mass_sum"] = self.effective_sum()
            out["residual_mass"] = self.residual_mass
        return out


def _forward(model: mujoco.MjModel, data: mujoco.MjData, qpos0: np.ndarray, dq: np.ndarray, dv: np.ndarray) -> None:
    data.qpos[:] = qpos0
    mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
    data.qvel[:] = dv
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)


def structure_matrices(
    model: mujoco.MjModel, qpos0: np.ndarray | None = None, *, fd_step: float = FD_STEP
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C), each (nv, nv), of the uncontrolled structure at rest (module docstring)."""
    data = mujoco.MjData(model)
    qpos0 = model.qpos0.copy() if qpos0 is None else np.asarray(qpos0, dtype=float)
    nv = model.nv
    zero = np.zeros(nv)
    _forward(model, data, qpos0, zero, zero)
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)
    stiffness, damping = np.zeros((nv, nv)), np.zeros((nv, nv))
    for j in range(nv):
        e = np.zeros(nv)
        e[j] = fd_step
        columns = []
        for dq, dv in ((e, zero), (-e, zero), (zero, e), (zero, -e)):
            _forward(model, data, qpos0, dq, dv)
            columns.append(data.qfrc_passive.copy())
        stiffness[:, j] = -(columns[0] - columns[1]) / (2 * fd_step)
        damping[:, j] = -(columns[2] - columns[3]) / (2 * fd_step)
    return mass, 0.5 * (stiffness + stiffness.T), 0.5 * (damping + damping.T)


def bus_axes(model: mujoco.MjModel) -> tuple[list[int], tuple[str, ...], frozenset[str]]:
    """(the bus's DOFs, their axis names, the rotational ones): the DOFs of the body of DOF 0."""
    if model.nv == 0 or model.nmocap > 0:  # a kinematic actuator: the structure is clamped already
        return [], (), frozenset()
    bus = int(model.dof_bodyid[0])
    prefix = (model.body(bus).name or "") + "_"
    dofs, names, rotational = [], [], set()
    for j in range(model.njnt):
        if int(model.jnt_bodyid[j]) != bus:
            continue
        kind, adr = int(model.jnt_type[j]), int(model.jnt_dofadr[j])
        name = model.joint(j).name or f"joint{j}"
        if kind == mujoco.mjtJoint.mjJNT_FREE:
            axes, rot = list(_FREE_AXES), set(_FREE_AXES[3:])
        elif kind == mujoco.mjtJoint.mjJNT_BALL:
            axes, rot = [f"{name}:{a}" for a in _FREE_AXES[3:]], {f"{name}:{a}" for a in _FREE_AXES[3:]}
        else:
            axis = name.removeprefix(prefix)
            axes, rot = [axis], ({axis} if kind == mujoco.mjtJoint.mjJNT_HINGE else set())
        dofs += list(range(adr, adr + len(axes)))
        names += axes
        rotational |= rot
    return dofs, tuple(names), frozenset(rotational)


def _body_energy(model: mujoco.MjModel, data: mujoco.MjData, phi: np.ndarray, bodies: list[int]) -> np.ndarray:
    """(n_bodies, 6) kinetic energy of each body in mode phi by (tx, ty, tz, rx, ry, rz)."""
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    out = np.zeros((len(bodies), 6))
    for row, b in enumerate(bodies):
        mujoco.mj_jacBodyCom(model, data, jacp, jacr, b)
        v, w = jacp @ phi, jacr @ phi
        out[row, :3] = model.body_mass[b] * v**2
        out[row, 3:] = model.body_inertia[b] * w**2
    return 0.5 * out


def _group(name: str) -> str:
    return name.split("_", 1)[0]


def _classify(energy: np.ndarray, names: list[str]) -> tuple[str, tuple[str, ...]]:
    total = float(energy.sum())
    if total <= 0.0:
        return "mixed", ()
    classes = np.zeros(len(_SHAPES))
    for component, cls in enumerate(_CLASS_OF):
        classes[cls] += energy[:, component].sum()
    best = int(np.argmax(classes))
    shape = _SHAPES[best] if classes[best] >= SHAPE_SHARE * total else "mixed"
    groups: dict[str, float] = {}
    for name, e in zip(names, energy.sum(axis=1), strict=True):
        groups[_group(name)] = groups.get(_group(name), 0.0) + float(e)
    panels = tuple(g for g, e in sorted(groups.items(), key=lambda kv: -kv[1]) if e >= PANEL_SHARE * total)
    return shape, panels


def damping_ratios(
    mass: np.ndarray, stiffness: np.ndarray, damping: np.ndarray, omegas: np.ndarray, shapes: np.ndarray | None = None
) -> np.ndarray:
    """The damping ratio -Re(s) / |s| of the damped eigenvalue s that belongs to each undamped
    mode w [rad/s]: the one whose position part is most like the mode's shape (shapes: (n, m),
    mass-normalised; degenerate modes of different panels are told apart so), among those
    within a factor 2 of w; without shapes, the eigenvalue nearest to i w."""
    if not np.any(damping) or len(omegas) == 0:
        return np.zeros(len(omegas))
    n = len(mass)
    minv = np.linalg.inv(mass)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ stiffness, -minv @ damping]])
    s, vectors = np.linalg.eig(a)
    upper = s.imag >= 0.0
    s, x = s[upper], vectors[:n, upper]
    out = np.zeros(len(omegas))
    for i, w in enumerate(omegas):
        if shapes is None:
            j = int(np.argmin(np.abs(s - 1j * w)))
        else:
            norms = np.sqrt(np.abs(np.einsum("ij,ik,kj->j", x.conj(), mass, x))) + 1e-300
            overlap = np.abs(shapes[:, i] @ mass @ x) / norms
            overlap[(np.abs(s) < 0.5 * w) | (np.abs(s) > 2.0 * w)] = -1.0
            j = int(np.argmax(overlap))
        out[i] = -s[j].real / abs(s[j]) if abs(s[j]) > 0 else 1.0
    return out


def structure_modes(model: mujoco.MjModel, *, clamped: bool, qpos0: np.ndarray | None = None) -> StructureModes:
    """The open-loop modes of a compiled model (see the module docstring)."""
    mass, stiffness, damping = structure_matrices(model, qpos0)
    bus, axes, rotational = bus_axes(model)
    nv = model.nv
    free = [i for i in range(nv) if i not in set(bus)]
    keep = free if clamped else list(range(nv))
    m, k, c = mass[np.ix_(keep, keep)], stiffness[np.ix_(keep, keep)], damping[np.ix_(keep, keep)]
    w2, vectors = scipy.linalg.eigh(k, m) if keep else (np.zeros(0), np.zeros((0, 0)))
    floor = max(RIGID_ABS_RAD2_S2, RIGID_REL * float(np.max(np.abs(w2), initial=0.0)))
    rigid = np.abs(w2) <= floor
    flexible = np.flatnonzero(~rigid)
    omegas = np.sqrt(np.clip(w2[flexible], 0.0, None))
    zetas = damping_ratios(m, k, c, omegas, vectors[:, flexible])

    # the rigid motion of each bus axis: psi (nv, n_axes)
    psi = np.zeros((nv, len(bus)))
    if bus:
        psi[bus, :] = np.eye(len(bus))
        k_ff, k_fb = stiffness[np.ix_(free, free)], stiffness[np.ix_(free, bus)]
        psi[free, :] = -np.linalg.pinv(k_ff, rcond=1e-12) @ k_fb
    rigid_matrix = psi.T @ mass @ psi
    rigid_mass = {a: float(rigid_matrix[i, i]) for i, a in enumerate(axes)}
    coupling = mass[np.ix_(free, free)] @ psi[free, :] + mass[np.ix_(free, bus)] if clamped and bus else None

    data = mujoco.MjData(model)
    _forward(model, data, model.qpos0.copy() if qpos0 is None else np.asarray(qpos0, float), np.zeros(nv), np.zeros(nv))
    bus_body = int(model.dof_bodyid[0]) if bus else -1
    bodies = [b for b in range(1, model.nbody) if b != bus_body and model.body_mass[b] > 0]
    names = [model.body(b).name or f"body{b}" for b in bodies]
    modes = []
    for i, w, zeta in zip(flexible, omegas, zetas, strict=True):
        phi = np.zeros(nv)
        phi[keep] = vectors[:, i]  # eigh normalises phi^T M phi = 1
        energy = _body_energy(model, data, phi, bodies)
        shape, panels = _classify(energy, names)
        effective = None
        if coupling is not None:
            participation = vectors[:, i] @ coupling
            effective = {a: float(participation[j] ** 2) for j, a in enumerate(axes)}
        bus_share = float(phi[bus] @ mass[np.ix_(bus, bus)] @ phi[bus]) if bus else 0.0
        modes.append(StructureMode(float(w / (2 * math.pi)), float(zeta), effective, shape, panels, bus_share))
    rigid_hz = [float(math.sqrt(max(v, 0.0)) / (2 * math.pi)) for v in w2[rigid]]
    out = StructureModes(clamped, axes, rotational, modes, rigid_hz, rigid_mass)
    if clamped:
        sums = out.effective_sum()
        return StructureModes(
            clamped, axes, rotational, modes, rigid_hz, rigid_mass, {a: rigid_mass[a] - sums[a] for a in axes}
        )
    return out
