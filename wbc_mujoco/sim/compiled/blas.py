"""numpy's own BLAS, callable from numba-compiled code: ``x @ M`` rounded as numpy rounds it.

numpy hands a float64 vector-matrix product (``x @ M``, x one row) to its BLAS's ``dgemv``,
whose kernel (chosen for the CPU when the library loads) sums in an order of its own and
may fuse a multiply with its add: on this project's AMD EPYC a three-term product of the
thruster allocation came out as fma(a2, b2, fma(a0, b0, a1 b1)), neither index order nor
any sum of rounded products, and another CPU's kernel differs again. Compiled code that
must round as numpy does (the allocation's argmin over vertices of equal cost, a PWM pulse
rounded to whole steps) therefore calls *that* function of *that* library, with the
arguments numpy's matmul passes it (``gemv_args``); the result is then numpy's on any CPU.

The library is the one numpy was built with and loaded (its wheels bundle OpenBLAS as
``numpy.libs/libscipy_openblas64_*``, ``numpy/.dylibs``); its ``cblas_dgemv`` is registered
with the linker under a fixed name (``wbc_numpy_dgemv64`` for 64-bit integers, ``...32``
for 32-bit), so the kernels that call it can be cached on disk. Where none is found the
names point at a stub that is never called: ``numpy_blas()`` says why, and the pieces that
need it are refused (``Refusal``), their runs stay in Python.
"""

from __future__ import annotations

import ctypes
import glob
import os
import sys
from functools import cache
from typing import Final

import llvmlite.binding as llvm
import numpy as np
from numba import njit, types

from wbc_mujoco.sim.compiled.parts import clear_stale_cache  # noqa: F401  (before any cached function loads)

__all__ = ["COL_MAJOR", "ROW_MAJOR", "gemv", "gemv_args", "numpy_blas"]

ROW_MAJOR: Final = 101  # CBLAS_ORDER
COL_MAJOR: Final = 102
_TRANS: Final = 112  # CblasTrans: numpy's matmul always passes it
_NAMES: Final = (  # (symbol, 64-bit integers): scipy-openblas64 (numpy's wheels), plain ILP64, LP64
    ("scipy_cblas_dgemv64_", True),
    ("cblas_dgemv64_", True),
    ("scipy_cblas_dgemv", False),
    ("cblas_dgemv", False),
)


def _candidates() -> list[str]:
    """Shared libraries that may be numpy's BLAS: those its wheels bundle, then (Linux) any
    BLAS this process has mapped."""
    here = os.path.dirname(os.path.abspath(np.__file__))
    found = []
    bundled = (os.path.join(os.path.dirname(here), "numpy.libs"), os.path.join(here, ".dylibs"))
    for folder in bundled:
        found += sorted(glob.glob(os.path.join(folder, "*blas*")))
    if sys.platform.startswith("linux"):
        try:
            with open("/proc/self/maps", encoding="utf-8") as maps:
                mapped = {line.split()[-1] for line in maps if "blas" in line.rsplit("/", 1)[-1].lower()}
            found += sorted(p for p in mapped if p.startswith("/") and p not in found)
        except OSError:
            pass
    return found


@cache
def _find() -> tuple[int, bool] | str:
    """(the address of numpy's cblas_dgemv, whether its integers are 64-bit), or why not."""
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name, ilp64 in _NAMES:
            try:
                function = getattr(lib, name)
            except AttributeError:
                continue
            return int(ctypes.cast(function, ctypes.c_void_p).value or 0), ilp64
    return "numpy's BLAS (its cblas_dgemv) was not found for compiled code"


_STUB_TYPE = ctypes.CFUNCTYPE(None)
_STUB = _STUB_TYPE(lambda: None)  # never called: the pieces that need BLAS are refused without it


def _register() -> None:
    found = _find()
    stub = int(ctypes.cast(_STUB, ctypes.c_void_p).value or 0)
    address, ilp64 = found if isinstance(found, tuple) else (stub, True)
    llvm.add_symbol("wbc_numpy_dgemv64", address if ilp64 else stub)
    llvm.add_symbol("wbc_numpy_dgemv32", stub if ilp64 else address)


_register()


def numpy_blas() -> tuple[bool, None] | tuple[None, str]:
    """(whether numpy's BLAS takes 64-bit integers, None), or (None, why compiled code cannot call it)."""
    found = _find()
    return (found[1], None) if isinstance(found, tuple) else (None, found)


def gemv_args(matrix: np.ndarray) -> tuple[int, int, np.ndarray]:
    """(order, lda, its elements in memory order) of ``x @ matrix`` as numpy's matmul passes
    them to ``cblas_dgemv(order, Trans, p, q, 1, A, lda, x, 1, 0, y, 1)``, matrix (p, q):
    column-major where the p axis is contiguous, else row-major (the q axis contiguous)."""
    p, q = matrix.shape
    along_p, along_q = matrix.strides
    size = matrix.itemsize
    if along_p == size and along_q % size == 0 and along_q // size >= p:
        return COL_MAJOR, along_q // size, np.asarray(matrix).ravel(order="F")
    if along_q == size and along_p % size == 0 and along_p // size >= q:
        return ROW_MAJOR, along_p // size, np.asarray(matrix).ravel(order="C")
    raise ValueError(f"a {p} x {q} matrix of strides {matrix.strides} is not one BLAS takes without a copy")


_I64, _I32, _PTR = types.int64, types.int32, types.uintp
_dgemv64 = types.ExternalFunction(
    "wbc_numpy_dgemv64",
    types.void(types.intc, types.intc, _I64, _I64, types.float64, _PTR, _I64, _PTR, _I64, types.float64, _PTR, _I64),
)
_dgemv32 = types.ExternalFunction(
    "wbc_numpy_dgemv32",
    types.void(types.intc, types.intc, _I32, _I32, types.float64, _PTR, _I32, _PTR, _I32, types.float64, _PTR, _I32),
)


@njit(nogil=True, cache=True)
def gemv(ilp64, order, lda, a, x, y):  # type: ignore[no-untyped-def]
    """y (q) = x (p) @ M, M's elements ``a`` as ``gemv_args`` gives them: numpy's call."""
    p, q = x.size, y.size
    if ilp64:
        _dgemv64(order, _TRANS, p, q, 1.0, a.ctypes.data, lda, x.ctypes.data, 1, 0.0, y.ctypes.data, 1)
    else:
        one = np.int32(1)
        _dgemv32(
            order, _TRANS, np.int32(p), np.int32(q), 1.0, a.ctypes.data, np.int32(lda), x.ctypes.data, one, 0.0,
            y.ctypes.data, one,
        )  # fmt: skip
