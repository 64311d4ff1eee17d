"""Which coordinates take part in a closed-loop mode: the answer to "which mode, which loop".

For a mode z of the closed loop (``stability.closed_loop``) the plant part of its
eigenvector v is (dq, dv) in the tangent space (``linearise.py``). The share of a
coordinate i in the mode is its share of the modal kinetic energy,

    e_i = M_ii (|dv_i|^2 + |s dq_i|^2),   share_i = e_i / sum_j e_j,

with M the joint-space mass matrix at the target (``mj_fullM``) and s = ln(z) / T: for an
exact mode dv = s dq and the two terms are equal; together they keep a slow mode (|s| T
small) from resting on round-off in dv. The diagonal of M is used, so the shares are
positive and sum to one; the kinds here have panel point masses on their own slides (M
diagonal off the bus block), where the diagonal is exact up to the bus's own x-theta
coupling.

The coordinates are the plant's own joint names (``plants/<kind>/naming.py``: ``bus_x``,
``left_m3_top_y``, ``chain_m1_x``; a multi-DOF joint adds its axis: ``bus_free:rz``).
A coordinate's group is its name up to the first ``_`` (``bus``, ``left``, ``right``,
``wheel``, ``actuator``, ``chain``); the first joint's group is the body the controller
acts on (the bus, or the chain's actuator). The in-plane shape of the flexible part is
``axial`` where at least ``SHAPE_SHARE`` of its energy is along x (the panels and chains
lie along x), ``transverse`` where it is along y, ``out-of-plane`` along z (six-DOF kinds),
``mixed`` otherwise. A mode whose
eigenvector has no plant part is one of the controller's own states.

Whether the bus sees a mode is not decided here: that is ``verdict.py``'s (``bus_sees``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Final

import mujoco
import numpy as np

from wbc_mujoco.analysis import cache
from wbc_mujoco.analysis.modes import Mode, StabilityResult
from wbc_mujoco.analysis.stability import closed_loop

__all__ = [
    "SHAPE_SHARE",
    "Participation",
    "coordinate_names",
    "describe_modes",
    "group_of",
    "mass_at_target",
    "participation",
    "reported_modes",
]

SHAPES: Final = (("x", "axial"), ("y", "transverse"), ("z", "out-of-plane"))
SHAPE_SHARE: Final = 2.0 / 3.0  # the flexible part's energy along one axis for it to be named by that axis
CONTROLLER_ONLY: Final = 1e-9  # |plant part| / |v| below this: a mode of the controller's own states
_FREE: Final = ("x", "y", "z", "rx", "ry", "rz")
_BALL: Final = ("rx", "ry", "rz")


@dataclass(frozen=True)
class Participation:
    """The coordinates taking part in one mode.

    Attributes:
        groups: group -> share of the modal kinetic energy (bus, left, right, ...), largest first.
        coordinates: the coordinates with the largest shares (name -> share), largest first.
        shape: the flexible part's in-plane shape (``axial``, ``transverse``, ``mixed``), or
            None where the flexible part holds under 1 % of the energy.
        bus_group: the name of the group the controller acts on.
        controller_state: the mode lives in the controller's own states (no plant part).
    """

    groups: dict[str, float]
    coordinates: dict[str, float]
    shape: str | None
    bus_group: str
    controller_state: bool = False

    @property
    def bus_share(self) -> float:
        return self.groups.get(self.bus_group, 0.0)

    def as_dict(self) -> dict[str, Any]:
        return {
            "groups": self.groups,
            "coordinates": self.coordinates,
            "shape": self.shape,
            "bus_group": self.bus_group,
            "controller_state": self.controller_state,
        }

    def text(self) -> str:
        """'bus 97 % (bus_theta 96 %), left 1 %, right 1 %; transverse'."""
        if self.controller_state:
            return "controller states only"
        parts = []
        for group, share in self.groups.items():
            if share < 0.01 and group != self.bus_group:
                continue
            top = next((c for c in self.coordinates if group_of(c) == group), None)
            inner = f" ({top} {_pct(self.coordinates[top])})" if group == self.bus_group and top else ""
            parts.append(f"{group} {_pct(share)}{inner}")
        return ", ".join(parts) + (f"; {self.shape}" if self.shape else "")


def _pct(share: float) -> str:
    return f"{100 * share:.0f} %" if share >= 0.01 else f"{100 * share:.1g} %"


def coordinate_names(model: mujoco.MjModel) -> list[str]:
    """One name per DOF (nv): the joint's name, with the axis for free and ball joints."""
    names = []
    for j in range(model.njnt):
        name = model.joint(j).name or f"joint{j}"
        kind = int(model.jnt_type[j])
        if kind == mujoco.mjtJoint.mjJNT_FREE:
            names += [f"{name}:{a}" for a in _FREE]
        elif kind == mujoco.mjtJoint.mjJNT_BALL:
            names += [f"{name}:{a}" for a in _BALL]
        else:
            names.append(name)
    return names


def group_of(name: str) -> str:
    """The group of a coordinate: its name up to the first ``_`` (``left_m3_top_y`` -> ``left``)."""
    return name.split("_", 1)[0].split(":", 1)[0]


def _axis(name: str) -> str:
    return name.rsplit(":", 1)[1] if ":" in name else name.rsplit("_", 1)[-1]


def _shape(names: Sequence[str], energy: np.ndarray, bus_group: str) -> str | None:
    flexible = [i for i, n in enumerate(names) if group_of(n) != bus_group and _axis(n) in ("x", "y", "z")]
    total = float(energy.sum())
    part = float(energy[flexible].sum()) if flexible else 0.0
    if total <= 0 or part < 0.01 * total:
        return None
    along = {a: float(sum(energy[i] for i in flexible if _axis(names[i]) == a)) / part for a in ("x", "y", "z")}
    return next((word for axis, word in SHAPES if along[axis] >= SHAPE_SHARE), "mixed")


def participation(
    loop_matrix: np.ndarray,
    period_s: float,
    mass: np.ndarray,
    names: Sequence[str],
    modes: Sequence[Mode],
    top: int = 3,
) -> list[Participation]:
    """The participation of each mode (see the module docstring).

    Args:
        loop_matrix: (n, n) closed-loop transition matrix on (x_k, xi_(k-1)), x = (dq, dv, ...).
        period_s: the control period T.
        mass: (nv, nv) joint-space mass matrix at the target.
        names: nv coordinate names (``coordinate_names``).
        modes: the modes to describe (their eigenvalues are matched to the nearest of the matrix).
        top: how many coordinates to name per mode.
    """
    z, vectors = np.linalg.eig(loop_matrix)
    nv = len(names)
    diag = np.clip(np.diag(mass), 0.0, None)
    bus_group = group_of(names[0]) if names else ""
    groups_order = list(dict.fromkeys(group_of(n) for n in names))
    out = []
    for mode in modes:
        v = vectors[:, int(np.argmin(np.abs(z - mode.eigenvalue)))]
        dq, dv = v[:nv], v[nv : 2 * nv]
        if float(np.linalg.norm(np.concatenate([dq, dv]))) < CONTROLLER_ONLY * float(np.linalg.norm(v)):
            out.append(Participation({}, {}, None, bus_group, controller_state=True))
            continue
        s = complex(np.log(mode.eigenvalue)) / period_s
        energy = diag * (np.abs(dv) ** 2 + abs(s) ** 2 * np.abs(dq) ** 2)
        if float(energy.sum()) <= 0.0:
            energy = diag * np.abs(dq) ** 2
        total = float(energy.sum()) or 1.0
        share = energy / total
        groups = {g: 0.0 for g in groups_order}
        for n, e in zip(names, share, strict=True):
            groups[group_of(n)] += float(e)
        ordered = dict(sorted(groups.items(), key=lambda kv: -kv[1]))
        best = np.argsort(-share)[:top]
        coords = {names[i]: float(share[i]) for i in best if share[i] > 0 and not math.isnan(share[i])}
        out.append(Participation(ordered, coords, _shape(names, energy, bus_group), bus_group))
    return out


def mass_at_target(scenario: Any) -> tuple[np.ndarray, list[str]]:
    """(nv, nv) M at the scenario's target and the nv coordinate names of its plant."""
    kind = scenario.plant_kind
    model = cache.compiled(kind, scenario.plant, scenario.simulation)
    data = mujoco.MjData(model)
    data.qpos[:] = kind.target_qpos(model, scenario.plant, scenario.reference.final)
    mujoco.mj_forward(model, data)
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)  # MuJoCo 4: (model, data, destination)
    return mass, coordinate_names(model)


def reported_modes(result: StabilityResult) -> list[Mode]:
    """The modes a report names: the least damped, then the marginal ones not among them."""
    out = list(result.least_damped)
    out += [m for m in result.marginal if all(abs(m.eigenvalue - o.eigenvalue) > 1e-12 for o in out)]
    return out


def describe_modes(scenario: Any, result: StabilityResult, controller: Any = None) -> list[dict[str, Any]]:
    """Every reported mode (``reported_modes``) with its participation: frequency, damping,
    growth rate (and its error), whether the bus sees it (``verdict.py``) and the
    coordinates that take part. One more linearisation of the nominal loop."""
    loop = closed_loop(scenario, controller=controller)
    mass, names = mass_at_target(scenario)
    modes = reported_modes(result)
    parts = participation(loop.matrix, loop.period_s, mass, names, modes)
    return [{**m.as_dict(), "participation": p.as_dict()} for m, p in zip(modes, parts, strict=True)]
