"""Pacing a run to the wall clock (``wbc-mujoco run --realtime``): the step before hardware
in the loop.

Sample k is released to the controller at wall time t0 + k T (t0: the first sample, T the
control period), never earlier; the schedule is absolute, so a late period does not shift
the ones after it. Period k-1 missed its deadline when the loop arrives at sample k after
t0 + k T: the physics of the period, the sensing and the controller's answer (a socket
round trip, for an external one) took longer than T. Per period the pacer keeps

* the release lateness (jitter) ``released - (t0 + k T)`` (>= 0: the sleep's overshoot, or
  the overrun of a missed deadline), and
* the busy time, from one release to the loop's arrival at the next sample.

It sleeps until ``SPIN_S`` before the release and then spins, because a plain sleep on
Linux overshoots by 50-100 us, a tenth of a 1 ms period.
"""

from __future__ import annotations

import time
from typing import Any, Final

import numpy as np

from wbc_mujoco.controllers.base import Controller
from wbc_mujoco.sensing.observation import Observation

__all__ = ["SPIN_S", "Pacer"]

SPIN_S: Final = 200e-6


class Pacer:
    """Wraps a controller; releases each sample at its wall-clock time (see the module docstring).

    Args:
        controller: what the loop would call.
        period_s: the control period T.
    """

    def __init__(self, controller: Controller, period_s: float) -> None:
        self.controller, self.period_s = controller, period_s
        self.reset()

    def __getattr__(self, name: str) -> Any:  # wave_parts etc. of the wrapped controller
        if name == "controller":
            raise AttributeError(name)
        return getattr(self.controller, name)

    def reset(self) -> None:
        self.controller.reset()
        self._t0: float | None = None
        self._released = 0.0
        self.lateness_s: list[float] = []
        self.busy_s: list[float] = []
        self.missed: list[bool] = []

    def __call__(self, t: float, obs: Observation) -> np.ndarray:
        arrived = time.perf_counter()
        if self._t0 is None:
            self._t0 = arrived
        else:
            self.busy_s.append(arrived - self._released)
        target = self._t0 + t
        self.missed.append(arrived > target)
        while (remaining := target - time.perf_counter()) > 0:
            if remaining > SPIN_S:
                time.sleep(remaining - SPIN_S)
        self._released = time.perf_counter()
        self.lateness_s.append(self._released - target)
        return self.controller(t, obs)

    def report(self) -> dict[str, Any]:
        """Deadline misses and timing per period, in microseconds (for the JSON summary)."""
        late = np.array(self.lateness_s) * 1e6
        busy = np.array(self.busy_s) * 1e6

        def stats(values: np.ndarray) -> dict[str, float]:
            if not len(values):
                return {"median": 0.0, "p99": 0.0, "max": 0.0}
            return {k: float(f(values)) for k, f in (("median", np.median), ("max", np.max))} | {
                "p99": float(np.percentile(values, 99))
            }

        misses = int(np.sum(self.missed))
        return {
            "period_us": self.period_s * 1e6,
            "periods": len(self.lateness_s),
            "deadline_misses": misses,
            "release_jitter_us": stats(late),
            "busy_us": stats(busy),
        }

    @staticmethod
    def line(report: dict[str, Any]) -> str:
        j, b = report["release_jitter_us"], report["busy_us"]
        share = 100.0 * report["deadline_misses"] / max(report["periods"], 1)
        return (
            f"realtime: {report['periods']} periods of {report['period_us']:g} us, "
            f"{report['deadline_misses']} deadline misses ({share:.2f} %); release jitter median {j['median']:.0f} us, "
            f"p99 {j['p99']:.0f} us, max {j['max']:.0f} us; busy per period median {b['median']:.0f} us, "
            f"p99 {b['p99']:.0f} us"
        )
