"""Controllers: pure maps from (time, observation) to an actuator command: the paper's wave-based
controllers and the baselines they are compared with (rigid PD, its filters and shapers, the
ORACLE full-state LQR; the rigid time-optimal bound in ``time_optimal.py``).

Nothing here imports MuJoCo (see ``base.py``).
"""

from wbc_mujoco.controllers.base import Controller, LinearController, ZeroController, has_linear_form
from wbc_mujoco.controllers.classic_wbc import IdealWbc, PidGains, PidWbc
from wbc_mujoco.controllers.filters import FilterBank, Filtered
from wbc_mujoco.controllers.force_wbc import ForceWbc, ForceWbcGains
from wbc_mujoco.controllers.linear import Layout, LinearForm
from wbc_mujoco.controllers.lqr import LqrOracle, LqrWeights
from wbc_mujoco.controllers.rigid_motion import RigidMotion
from wbc_mujoco.controllers.rigid_pd import RigidBody, RigidPd, RigidPdGains
from wbc_mujoco.controllers.shaping import Shaper

__all__ = [
    "Controller",
    "FilterBank",
    "Filtered",
    "ForceWbc",
    "ForceWbcGains",
    "IdealWbc",
    "Layout",
    "LinearController",
    "LinearForm",
    "LqrOracle",
    "LqrWeights",
    "PidGains",
    "PidWbc",
    "RigidBody",
    "RigidMotion",
    "RigidPd",
    "RigidPdGains",
    "Shaper",
    "ZeroController",
    "has_linear_form",
]
