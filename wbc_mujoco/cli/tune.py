"""``wbc-mujoco tune SCENARIO``: each loop's gain margins, the least-damped mode the controller
damps, a suggested gain set with a margin of 2 on every loop, confirmed by simulation; and
each loop's frequency-domain margins (gain, phase, delay, modulus: ``analysis/margins.py``)
at the scenario's gains and at the suggestion.

Exit status: 0 the suggestion settles in simulation; 2 bad input (a controller with no
linear form or no gains to scale, named); 6 the suggestion does not settle (or none has
margin 2 on every loop): the analysis and the simulation disagree, or no gain set fits.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

from wbc_mujoco.analysis import tune as tn
from wbc_mujoco.analysis.damped import least_damped_controlled, predicted_settling_s
from wbc_mujoco.analysis.margins import scenario_margins
from wbc_mujoco.analysis.stability import analysable
from wbc_mujoco.cli.commands import check_output_path
from wbc_mujoco.cli.progress import progress_bar
from wbc_mujoco.cli.status import EXIT_OK, EXIT_UNSTABLE
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.io import write_json
from wbc_mujoco.sim.run import run_scenario
from wbc_mujoco.sinks.margins_text import margin_lines
from wbc_mujoco.sinks.summary import controller_record

__all__ = ["tune"]


def _settling(scenario: Scenario) -> tuple[float | None, bool]:
    """(the run's 2 % settling time, whether it diverged), flown by the compiled loop where
    it can run the scenario (bitwise the Python loop's run) and by the Python loop elsewhere."""
    traj = run_scenario(scenario, allow_divergence=True, engine="compiled")
    if traj.diverged:
        return None, True
    return scenario.plant_kind.metrics(traj).settling_time_s, False


def _limit(m: tn.LoopMargin) -> str:
    up = f"unstable above {m.upper_factor:.3g}x" if m.upper else f"none up to {tn.RANGE:g}x"
    low = f", below {m.lower_factor:.3g}x" if m.lower else ""
    if not m.stable_at_one and m.upper is None and m.lower is None:
        return f"unstable everywhere in 1/{tn.RANGE:g}..{tn.RANGE:g}x with the other gains as they are"
    state = "" if m.stable_at_one else "UNSTABLE at 1x; "
    return f"{state}{up}{low}"


def _mode_line(mode: Any) -> str:
    if mode is None:
        return "none (the bus sees no decaying mode)"
    settles = (
        f"settles in ~{predicted_settling_s(mode):.3g} s: ln 50 / |sigma|"
        if mode.growth_rate_per_s < 0
        else "it grows: no settling"
    )
    return (
        f"{mode.frequency_hz:.4g} Hz, growth {mode.growth_rate_per_s:+.4g} 1/s, "
        f"damping ratio {mode.damping_ratio:.3g} ({settles})"
    )


def _margins(scenario: Scenario) -> dict[str, Any]:
    """The frequency-domain margins of every loop (``analysis.margins``), JSON form."""
    found = scenario_margins(scenario)
    return {} if found is None else {name: m.as_dict() for name, m in found.items()}


def _seconds(t: float | None, diverged: bool) -> str:
    return "diverged" if diverged else ("not settled" if t is None else f"{t:.3f} s")


def tune(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    check_output_path("--json", args.json)
    check_output_path("--plot", args.plot, ".png")
    name = controller_record(scenario)["type"]
    if not analysable(scenario):
        raise ParameterError("controller.type", name, "has no linear form (or a sensor is timed): tune needs one")
    gains = tn.loop_gains(scenario)
    if not gains:
        raise ParameterError(
            "controller.type",
            name,
            f'offers no gains to scale on kind = "{scenario.kind}"; tune knows {", ".join(tn.tunable_controllers())}',
        )
    n_grid = 2 * round(math.log(tn.RANGE) / math.log(math.sqrt(2.0))) + 1
    expected = len(gains) * (n_grid + 12) * 3  # margins, suggestion, its checks and curves (an estimate)
    bar = progress_bar(args, f"tune {scenario.id}")
    done = [0]

    def tick() -> None:
        done[0] += 1
        if bar is not None:
            bar(min(0.99, done[0] / expected))

    start = time.perf_counter()
    shared: dict = {}  # the plant linearised once: the gains change only the controller's part
    margins = [tn.margin(scenario, gains, g, tick=tick, shared=shared) for g in gains]
    before_mode = least_damped_controlled(scenario, shared=shared)
    suggestion = tn.suggest(scenario, margins, tick=tick, shared=shared)
    at_suggestion = [tn.margin(scenario, suggestion.gains, g, tick=tick, shared=shared) for g in gains]  # 2nd curves
    after_mode = least_damped_controlled(tn.with_gains(scenario, suggestion.gains), shared=shared)
    analyses, analysis_s = done[0], time.perf_counter() - start
    if bar is not None:
        bar(1.0)
    loop_margins = _margins(scenario)
    loop_margins_after = _margins(tn.with_gains(scenario, suggestion.gains))
    before, before_div = _settling(scenario)
    after, after_div = _settling(tn.with_gains(scenario, suggestion.gains))
    settles = after is not None and not after_div
    result = {
        "scenario": scenario.id,
        "controller": name,
        "tolerance": tn.TOLERANCE,
        "range": tn.RANGE,
        "margin": tn.MARGIN,
        "loops": [m.as_dict() for m in margins],
        "loops_at_suggestion": [m.as_dict() for m in at_suggestion],
        "least_damped_controlled": None if before_mode is None else before_mode.as_dict(),
        "suggestion": {
            **suggestion.as_dict(),
            "least_damped_controlled": None if after_mode is None else after_mode.as_dict(),
        },
        "confirmation": {
            "settling_before_s": before,
            "diverged_before": before_div,
            "settling_after_s": after,
            "diverged_after": after_div,
            "settles": settles,
        },
        "margins": loop_margins,
        "margins_at_suggestion": loop_margins_after,
        "analyses": analyses,
        "analysis_wall_s": analysis_s,
    }
    if args.json:
        write_json(args.json, result)
    if args.plot:
        from wbc_mujoco.sinks.tune_figure import write_tune_figure  # matplotlib only when asked

        write_tune_figure(result, args.plot)
    print(
        f"{scenario.id}: gain margins of {name} "
        f"(bisection to {100 * tn.TOLERANCE:g} %, {analyses} analyses, {analysis_s:.1f} s)"
    )
    for m in margins:
        print(f"  {m.gain:<14} {m.value:10.4g}: {_limit(m)}")
    print("\n".join(margin_lines(loop_margins)))
    print(f"  least-damped mode the controller damps: {_mode_line(before_mode)}")
    print(
        f"  suggested (margin >= {tn.MARGIN:g} on every loop, re-analysed):"
        if suggestion.reached
        else f"  suggested (NO gain set found with margin {tn.MARGIN:g} on every loop; the closest):"
    )
    for m in suggestion.margins:
        g = m.gain
        print(f"    {g} = {suggestion.gains[g]:.4g} ({suggestion.factors[g]:.3g}x): {_limit(m)}")
    print("\n".join(f"  {line}" for line in margin_lines(loop_margins_after)))
    print(f"  least-damped mode the controller damps then: {_mode_line(after_mode)}")
    print(
        f"  simulation: settling {_seconds(before, before_div)} before, "
        f"{_seconds(after, after_div)} with the suggestion"
    )
    confirmed = settles and suggestion.reached
    print("verdict: suggestion confirmed (it settles)" if confirmed else "verdict: suggestion NOT confirmed")
    return EXIT_OK if confirmed else EXIT_UNSTABLE
