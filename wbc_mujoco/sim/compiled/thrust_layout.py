"""The compiled thrusters' numbers: the kernel's actuator code, the slots of the int and
float tables (``ai``, ``af``) that ``thruster_plan.py`` fills, and the drive's state vector
(see ``thrusters.py``)."""

from __future__ import annotations

from typing import Final

from numba import njit

__all__ = ["CHANNELS", "HEADER", "THRUSTERS", "state_size"]

THRUSTERS: Final = 4  # the kernel's actuator code (kernel.IDEAL_MOTORS ... WHEELS are 0 ... 3)
MOD_NONE, MOD_PWM, MOD_SCHMITT = 0, 1, 2

# ai: the header's slots, then the int tables; the float tables' offsets into af are in it too
(A_N, A_D, A_K, A_P, A_F, A_MOD, A_MOMENT, A_PRIORITY, A_MEASURED, A_CARRY, A_CENTRED, A_MIN_ON) = range(12)
(A_SPATIAL, A_ATTITUDE, A_WHEEL, A_WHEEL_COL, A_WHEEL_CTRL, A_LAGGED, A_ILP64) = range(12, 19)
A_N_ORDER, A_N_LDA, A_M_ORDER, A_M_LDA = range(19, 23)
A_IDS, A_BASIS, A_REST, A_FORCE, A_WAI = range(23, 28)  # int tables
(A_NORMALS, A_OFFSETS, A_MATRIX, A_INV, A_OFF, A_OFFT, A_HALF, A_LIMIT) = range(28, 36)  # float tables
A_BCOST, A_CCOST, A_RESTF, A_MAX, A_SCALE, A_TAU, A_DECAY, A_WAF, A_SCALARS = range(36, 45)
HEADER: Final = 45
# the state: the wheel's two (as kernel.WHEELS keeps them), the drive whose schedule is
# current (index + 1), whether PWM's carry is set, then the arrays of ``_state``
S_LIMITED, S_ENERGY, S_CURRENT, S_CARRY_SET, S_ARRAYS = 0, 1, 2, 3, 4
CHANNELS: Final = ("thrust_n", "thruster_impulse_ns", "thruster_on_s", "thruster_firings", "thrust_undelivered")


def state_size(n: int, d: int) -> int:
    return S_ARRAYS + 11 * n + 2 * d + (2 * n + 2)


@njit(nogil=True, cache=True)
def _state(s, n, d):  # type: ignore[no-untyped-def]
    """Views of the state: the books (the model's channels), the shortfall and the known
    wrench, the valves open and their filters, PWM's carry, the trigger's state, and the
    current drive's schedule (each jet's first and end step and level, the segment edges)."""
    o = S_ARRAYS
    thrust, impulse, on_s, firings = (
        s[o : o + n],
        s[o + n : o + 2 * n],
        s[o + 2 * n : o + 3 * n],
        s[o + 3 * n : o + 4 * n],
    )
    o += 4 * n
    undelivered, known = s[o : o + d], s[o + d : o + 2 * d]
    o += 2 * d
    opened, filt, carry = s[o : o + n], s[o + n : o + 2 * n], s[o + 2 * n : o + 3 * n]
    trigger = s[o + 3 * n : o + 4 * n]
    o += 4 * n
    start, stop, level = s[o : o + n], s[o + n : o + 2 * n], s[o + 2 * n : o + 3 * n]
    o += 3 * n
    edges = s[o : o + 2 * n + 2]
    return thrust, impulse, on_s, firings, undelivered, known, opened, filt, carry, trigger, start, stop, level, edges
