"""The new user's spacecraft of issue 19 (a 120 kg bus, two 4-segment panels of 0.5 kg masses,
3000-4000 N/m springs), described with its plant and manoeuvre only, and its variants."""

from __future__ import annotations

from pathlib import Path

SAT120 = """title = "a 120 kg satellite"
horizon_s = 30.0

[spacecraft.bus]
mass_kg = 120.0
inertia_kgm2 = 12.0
bar_height_m = 0.4
{panels}
[controller]
type = "force_wbc"
{controller}
[reference.x]
type = "ramp"
amplitude = 0.5
duration_s = 2.0
"""

# Table 1's rigid-body bandwidths on this plant without the panel cap of the derivation
# rule (k0 = 1000 N/m * M / M_Table1, kt = 500 N m/rad * J / J_Table1): a 7 Hz-class attitude
# loop against 0.5 kg, 3000 N/m panels, whose 0.93 Hz attitude-panel mode grows.
UNCAPPED = "k0x_n_per_m = 2370.0\nk0y_n_per_m = 2370.0\nkt_nm_per_rad = 2860.0"

PANEL = """
[[spacecraft.appendages]]
side = "{side}"
segments = {segments}
mass_kg = 0.5
gap_m = 0.3
kx_n_per_m = {kx}
ky_n_per_m = {ky}
kd_n_per_m = {kd}
damping_ns_per_m = {damping}
"""


def write_sat120(
    path: Path,
    *,
    segments: int = 4,
    stiffness: tuple[float, float, float] = (3000.0, 3500.0, 4000.0),
    damping: float = 0.5,
    controller: str = "",
    horizon_s: float = 30.0,
    extra: str = "",
) -> Path:
    """The file at path: the plant and manoeuvre, only the controller lines given, and extra
    tables appended."""
    kx, ky, kd = stiffness
    panels = "".join(
        PANEL.format(side=s, segments=segments, kx=kx, ky=ky, kd=kd, damping=damping) for s in ("left", "right")
    )
    text = SAT120.format(panels=panels, controller=controller).replace("horizon_s = 30.0", f"horizon_s = {horizon_s}")
    path.write_text(text + extra)
    return path
