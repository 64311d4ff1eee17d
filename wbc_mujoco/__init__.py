"""wbc-mujoco: a MuJoCo testbed for wave-based control of flexible spacecraft.

Data flows one way: scenario (TOML) -> parameters -> MJCF -> closed loop -> trajectory
-> metrics / summary (see the README).
"""

__version__ = "0.1.0"
