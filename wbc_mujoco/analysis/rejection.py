"""Disturbance rejection: what each ``[[disturbances]]`` did to the spacecraft (the JSON
summary's ``disturbances``, the run table, ``compare``).

What a disturbance did is the difference between the run and the same run without any
disturbance (flown once more, on the compiled loop where it has one): so a disturbance
during a manoeuvre, or before the spacecraft has quite settled, is measured alone. For a
disturbance starting at t0, over the window up to the next one's start (or the run's end),
from the true motion (``bus_qpos`` and the tips, not the sensors), with d(t) the largest
distance of the bus or a tip from where it is in the undisturbed run:

* ``peak_m``: the largest d; ``peak_rad``: the largest angle between the two runs' bus
  attitudes;
* ``offset_m`` / ``offset_rad``: the same at the window's end: where the spacecraft comes to
  rest against where it would have (a free-floating spacecraft struck by an impulse nothing
  measures need not come back: WBC's own rest condition moves it, see
  docs/disturbances.md);
* ``recovery_s``: the time from t0 after which d stays within 2 % of ``peak_m`` (None: it
  did not come back within that band, or the disturbance acts to the window's end:
  ``acting`` is then true);
* ``rest_s``: the time from t0 after which every point's difference stays within 2 % of
  ``peak_m`` of its value at the window's end (at rest, wherever that is);
* ``residual_m``: the largest |diff - mean diff| of any point over the window's last 5 s
  (the vibration the disturbance leaves).

Each entry also gives the disturbance itself: its type, body, start and (for an impulse)
its impulse in N s and N m s.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Final

import numpy as np

from wbc_mujoco.sim.disturbances import disturbance_names

__all__ = ["BAND", "rejection", "rejection_lines", "undisturbed_run"]

BAND: Final = 0.02  # of the peak displacement: "back" and "at rest"
RESIDUAL_WINDOW_S: Final = 5.0


def _angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,) the angle between two runs' bus attitudes [rad]: planar |theta_a - theta_b|,
    six-DOF the angle of q_b^-1 q_a."""
    if a.shape[1] == 7:
        dot = np.clip(np.abs(np.einsum("ni,ni->n", a[:, 3:7], b[:, 3:7])), 0.0, 1.0)
        return 2.0 * np.arccos(dot)
    return np.abs(a[:, 2] - b[:, 2])


def _points(scenario: Any, traj: Any) -> dict[str, np.ndarray]:
    qpos = traj.truth["bus_qpos"]
    return {"bus": qpos[:, :3] if qpos.shape[1] == 7 else qpos[:, :2], **scenario.plant_kind.tip_positions(traj)}


def _last_outside(deviation: np.ndarray, band: float) -> int | None:
    """Index after the last sample outside the band (0: never out), None: out at the end."""
    out = np.flatnonzero(deviation > band)
    if out.size and out[-1] == deviation.size - 1:
        return None
    return 0 if not out.size else int(out[-1]) + 1


def undisturbed_run(scenario: Any) -> Any:
    """The same scenario without its disturbances (the compiled loop where it has one)."""
    from wbc_mujoco.sim.run import run_scenario

    return run_scenario(dataclasses.replace(scenario, disturbances=()), allow_divergence=True, engine="compiled")


def rejection(scenario: Any, traj: Any, undisturbed: Any = None) -> dict[str, dict[str, Any]] | None:
    """Per disturbance (by name), its rejection metrics (module docstring); None without
    disturbances or for a run that diverged. ``undisturbed``: the run without them, if the
    caller has it (else it is flown here)."""
    disturbances = getattr(scenario, "disturbances", ())
    if not disturbances or traj.diverged:
        return None
    base = undisturbed_run(scenario) if undisturbed is None else undisturbed
    t = traj.time_s
    n = min(t.size, base.time_s.size)  # the undisturbed run may have diverged earlier
    now, then = _points(scenario, traj), _points(scenario, base)
    diff = {name: now[name][:n] - then[name][:n] for name in now}
    angle = _angles(traj.truth["bus_qpos"][:n], base.truth["bus_qpos"][:n])
    starts = sorted(d.start_s for d in disturbances)
    out: dict[str, dict[str, Any]] = {}
    for name, d in zip(disturbance_names(disturbances), disturbances, strict=True):
        i0 = int(np.searchsorted(t[:n], d.start_s - 1e-12))
        if i0 >= n - 1:
            continue
        later = [s for s in starts if s > d.start_s]
        stop = n if not later else min(n, int(np.searchsorted(t, later[0] - 1e-12)))
        window = slice(i0, stop)
        moved = np.max([np.linalg.norm(v[window], axis=1) for v in diff.values()], axis=0)
        rest = np.max([np.linalg.norm(v[window] - v[stop - 1], axis=1) for v in diff.values()], axis=0)
        peak = float(moved.max())
        band = BAND * peak
        acting = d.end_s > t[stop - 1]
        back = None if acting else (_last_outside(moved, band) if peak > 0 else 0)
        still = None if acting else (_last_outside(rest, band) if peak > 0 else 0)
        tw = t[window]
        late = tw >= tw[-1] - RESIDUAL_WINDOW_S
        residual = max(float(np.abs(v[window][late] - v[window][late].mean(axis=0)).max()) for v in diff.values())
        entry: dict[str, Any] = {
            "type": d.type,
            "at": d.at,
            "start_s": d.start_s,
            "acting": bool(acting),
            "peak_m": peak,
            "peak_rad": float(angle[window].max()),
            "offset_m": float(moved[-1]),
            "offset_rad": float(angle[stop - 1]),
            "recovery_s": None if back is None else float(tw[back] - tw[0]),
            "rest_s": None if still is None else float(tw[still] - tw[0]),
            "residual_m": residual,
        }
        if d.type == "impulse":
            force, torque = d.impulse()
            entry["impulse_ns"], entry["angular_impulse_nms"] = force, torque
        out[name] = entry
    return out


def rejection_lines(block: dict[str, dict[str, Any]] | None) -> list[str]:
    """The run table's lines: one per disturbance ("back" and "at rest": within 2 % of its peak)."""
    if not block:
        return []
    lines = []
    for name, e in block.items():
        what = f"{e['type']} at {e['at']}, {e['start_s']:g} s"
        if "impulse_ns" in e:
            what += f", {float(np.linalg.norm(e['impulse_ns'])):.3g} N s"
        if e.get("acting"):
            back, rest = "acting to the end", "the residual is its forced response"
        else:
            back = (
                "not back" if e["recovery_s"] is None else f"back on the undisturbed path after {e['recovery_s']:.3g} s"
            )
            rest = "not at rest" if e["rest_s"] is None else f"at rest after {e['rest_s']:.3g} s"
        lines.append(
            f"  disturbance {name} ({what}): peak {e['peak_m'] * 1e3:.3g} mm / {e['peak_rad'] * 1e3:.3g} mrad;"
            f" {back}, {rest}; offset {e['offset_m'] * 1e3:.3g} mm /"
            f" {e['offset_rad'] * 1e3:.3g} mrad; residual {e['residual_m'] * 1e3:.3g} mm"
        )
    return lines
