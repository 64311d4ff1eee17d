"""MuJoCo's C API, callable from numba-compiled code: the physics half of the compiled loop.

``mujoco`` loads its ``libmujoco`` shared library; loading the same file again through
llvmlite returns that very library (the dynamic loader keeps one copy), and its symbols
become visible to numba's linker, so ``types.ExternalFunction("mj_step", ...)`` calls the
engine that owns the ``MjModel`` / ``MjData`` the Python bindings made. Their raw pointers
are ``model._address`` / ``data._address``. A pointer is passed as a pointer-sized unsigned
integer (``uintp``), which every 64-bit C ABI passes exactly as a pointer. The external
symbols are resolved by name when compiled code is loaded, so the kernels can be cached on
disk (``cache=True``) and reused by the next process.

``sense`` and ``advance`` are ``sim/plant.py``'s ``SinglePlant.sense`` / ``advance`` call for
call: current sensors from the position and velocity stages, then a step that reuses them
(``mj_forwardSkip`` from the velocity stage and the integrator), bitwise ``mj_step``.
"""

from __future__ import annotations

import glob
import os
from typing import Final

import llvmlite.binding as llvm
import mujoco
from numba import njit, types

from wbc_mujoco.sim.compiled.parts import clear_stale_cache  # noqa: F401  (before any cached function loads)

__all__ = ["INTEGRATOR_CODES", "advance", "library_path", "sense", "step_many"]

_PTR = types.uintp
_PAIR = types.void(_PTR, _PTR)
# mjtIntegrator values as the kernel switches on them (read from the bindings, not assumed)
INTEGRATOR_CODES: Final = {
    "euler": int(mujoco.mjtIntegrator.mjINT_EULER),
    "rk4": int(mujoco.mjtIntegrator.mjINT_RK4),
}
_EULER: Final = INTEGRATOR_CODES["euler"]
_RK4: Final = INTEGRATOR_CODES["rk4"]
_STAGE_VEL: Final = int(mujoco.mjtStage.mjSTAGE_VEL)


def library_path() -> str:
    """The libmujoco file the ``mujoco`` package loaded (Linux, macOS or Windows naming)."""
    here = os.path.dirname(mujoco.__file__)
    for pattern in ("libmujoco.so*", "libmujoco*.dylib", "mujoco*.dll"):
        found = sorted(glob.glob(os.path.join(here, pattern)))
        if found:
            return found[-1]
    raise OSError(f"no libmujoco shared library beside the mujoco package in {here}")


llvm.load_library_permanently(library_path())

mj_step = types.ExternalFunction("mj_step", _PAIR)
mj_fwdPosition = types.ExternalFunction("mj_fwdPosition", _PAIR)
mj_sensorPos = types.ExternalFunction("mj_sensorPos", _PAIR)
mj_energyPos = types.ExternalFunction("mj_energyPos", _PAIR)
mj_fwdVelocity = types.ExternalFunction("mj_fwdVelocity", _PAIR)
mj_sensorVel = types.ExternalFunction("mj_sensorVel", _PAIR)
mj_energyVel = types.ExternalFunction("mj_energyVel", _PAIR)
mj_forwardSkip = types.ExternalFunction("mj_forwardSkip", types.void(_PTR, _PTR, types.intc, types.intc))
mj_RungeKutta = types.ExternalFunction("mj_RungeKutta", types.void(_PTR, _PTR, types.intc))
mj_Euler = types.ExternalFunction("mj_Euler", _PAIR)
mj_implicit = types.ExternalFunction("mj_implicit", _PAIR)


@njit(nogil=True, cache=True)
def sense(m: int, d: int, energy: bool) -> None:
    """Every position- and velocity-dependent field and sensor describes the current state."""
    mj_fwdPosition(m, d)
    mj_sensorPos(m, d)
    if energy:
        mj_energyPos(m, d)
    mj_fwdVelocity(m, d)
    mj_sensorVel(m, d)
    if energy:
        mj_energyVel(m, d)


@njit(nogil=True, cache=True)
def advance(m: int, d: int, nstep: int, integrator: int) -> None:
    """Apply ctrl and integrate nstep steps, the first reusing the stages ``sense`` computed."""
    mj_forwardSkip(m, d, _STAGE_VEL, 0)
    if integrator == _RK4:
        mj_RungeKutta(m, d, 4)
    elif integrator == _EULER:
        mj_Euler(m, d)
    else:  # implicit and implicitfast
        mj_implicit(m, d)
    for _ in range(nstep - 1):
        mj_step(m, d)


@njit(nogil=True, cache=True)
def step_many(m: int, d: int, nstep: int) -> None:
    """nstep plain ``mj_step`` calls with no Python between them: the engine's floor."""
    for _ in range(nstep):
        mj_step(m, d)
