"""Sweep files (``scenarios/sweeps/*.toml``): a base scenario and the runs made from it.

A sweep names a base scenario and either a grid over parameters (every combination, in
the order the parameters are listed, the last varying fastest) or a Monte Carlo
dispersion (``runs`` draws per parameter from a uniform or normal distribution, with an
explicit seed). Parameters are the scenario's own dotted field paths, e.g.
``spacecraft.appendages.left.kx_n_per_m``, ``spacecraft.bus.mass_kg``,
``controller.k0x_n_per_m``. Every error is one line: ``FILE: FIELD = VALUE: allowed``.

Drawn values are rounded to 15 significant digits, the precision of the generated model
files, so that a run's recorded parameters, the batch's per-simulation model fields and
a freshly compiled model of the same variant all hold exactly the same number.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np

from wbc_mujoco.config.checks import check_bool, check_count, check_number, check_positive
from wbc_mujoco.config.parameters import apply_parameters, get_parameter, parameter_names
from wbc_mujoco.config.scenario import Scenario, load_scenario
from wbc_mujoco.config.schema import read_toml, suggest
from wbc_mujoco.config.simulation import check_horizon
from wbc_mujoco.errors import ParameterError
from wbc_mujoco.plants.mjcf import model_value

__all__ = ["DISTRIBUTIONS", "Sweep", "draw_montecarlo", "load_sweep", "parse_sweep", "quantise"]

DISTRIBUTIONS: Final = ("uniform", "normal")
DEFAULT_CHUNK_SIZE: Final = 32
MAX_RUNS: Final = 1_000_000
TOP_LEVEL: Final = ["title", "base", "horizon_s", "chunk_size", "analysis", "grid", "montecarlo"]


def quantise(value: float) -> float:
    """The double nearest to value written with 15 significant digits (what a model file holds)."""
    return model_value(value)


@dataclass(frozen=True)
class Sweep:
    """A validated sweep file.

    Attributes:
        id: the file stem.
        title: one line for the summary.
        base: the base scenario (its horizon already overridden if the file says so).
        mode: ``grid`` or ``montecarlo``.
        names: the swept dotted parameters, in file order.
        values: one dict name -> value per run, run i at index i.
        chunk_size: runs per chunk (the unit of work, of output and of resumption).
        seed: the Monte Carlo seed (None for a grid).
        source: the sweep file.
        analysis: make each run's eigen-analysis (the table's ``stable`` and
            ``max_growth_rate_per_s``); ``analysis = false`` in the file leaves them empty.
    """

    id: str
    title: str
    base: Scenario
    mode: str
    names: tuple[str, ...]
    values: tuple[dict[str, Any], ...]
    chunk_size: int
    seed: int | None = None
    source: Path | None = None
    analysis: bool = True

    @property
    def n_runs(self) -> int:
        return len(self.values)

    def scenario(self, run: int) -> Scenario:
        return apply_parameters(self.base, self.values[run])

    def chunks(self) -> list[range]:
        """Run indices of each chunk: consecutive, fixed by the file alone."""
        return [range(i, min(i + self.chunk_size, self.n_runs)) for i in range(0, self.n_runs, self.chunk_size)]

    def fingerprint(self) -> str:
        """A hash of everything that decides the results (base scenario, runs, chunking)."""
        # which keys the file gave (a set: its repr's order changes with each process's hash
        # seed) only says where a value came from, never what it is
        base = dataclasses.replace(self.base, source=None, id="", title="", given=frozenset())
        payload = json.dumps(
            {
                "base": repr(base),
                "names": self.names,
                "values": [repr(v) for v in self.values],
                "chunk": self.chunk_size,
            }
            | ({} if self.analysis else {"analysis": False})  # absent when on: older sweeps keep their hash
        )
        return hashlib.sha256(payload.encode()).hexdigest()[:16]


def _unknown(where: str, value: object, what: str, allowed: list[str], name: str) -> ParameterError:
    close = suggest(name, allowed)
    hint = f"did you mean '{close}'? " if close else ""
    return ParameterError(where, value, f"unknown {what}; {hint}allowed: {', '.join(allowed)}")


def _check_name(name: str, allowed: list[str], where: str, value: object) -> None:
    if name not in allowed:
        raise _unknown(f"{where}.{name}", value, "parameter", allowed, name)


def _grid(table: Any, base: Scenario, allowed: list[str]) -> tuple[tuple[str, ...], list[dict[str, Any]]]:
    if not isinstance(table, dict) or not table:
        raise ParameterError("grid", table, 'must be a table of parameter = [values], e.g. "controller.k0x_n_per_m"')
    for name, values in table.items():
        _check_name(name, allowed, "grid", values)
        if not isinstance(values, list) or not values:
            raise ParameterError(f'grid."{name}"', values, "must be a non-empty list of values")
    names = tuple(table)
    runs = [dict(zip(names, combo, strict=True)) for combo in itertools.product(*(table[n] for n in names))]
    if len(runs) > MAX_RUNS:
        raise ParameterError("grid", len(runs), f"at most {MAX_RUNS} runs")
    return names, runs


def _number(where: str, value: object) -> float:
    return check_number(where, value)  # the one rule (config/checks.py): 10**400 too, not an OverflowError


def _draw(where: str, spec: Any, base_value: Any, n: int, rng: np.random.Generator) -> np.ndarray:
    """n draws of one parameter; spec = {distribution, low/high | mean/std | relative}."""
    if not isinstance(spec, dict):
        raise ParameterError(where, spec, 'must be a table, e.g. { distribution = "uniform", relative = 0.2 }')
    allowed = ["distribution", "low", "high", "mean", "std", "relative"]
    for key in spec:
        if key not in allowed:
            raise _unknown(f"{where}.{key}", spec[key], "field", allowed, key)
    kind = spec.get("distribution")
    if kind not in DISTRIBUTIONS:
        raise ParameterError(f"{where}.distribution", kind, f"must be one of {', '.join(DISTRIBUTIONS)}")
    if isinstance(base_value, bool) or isinstance(base_value, int) and not isinstance(base_value, float):
        raise ParameterError(where, base_value, "is an integer or switch: vary it with a [grid], not a distribution")
    if "relative" in spec:
        relative = _number(f"{where}.relative", spec["relative"])
        if not relative > 0:
            raise ParameterError(f"{where}.relative", relative, "must be > 0 (a fraction of the base value)")
        if base_value is None:
            raise ParameterError(where, None, "has no value in the base scenario: give low/high or mean/std")
        if any(k in spec for k in ("low", "high", "mean", "std")):
            raise ParameterError(f"{where}.relative", relative, "give relative or absolute bounds, not both")
    if kind == "uniform":
        if "relative" in spec:
            if relative >= 1:
                raise ParameterError(f"{where}.relative", relative, "must be < 1 for a uniform spread of +-relative")
            low, high = base_value * (1 - relative), base_value * (1 + relative)
        else:
            low, high = _number(f"{where}.low", spec.get("low")), _number(f"{where}.high", spec.get("high"))
            if not low < high:
                raise ParameterError(f"{where}.high", high, f"must be greater than low ({low:g})")
        return rng.uniform(low, high, n)
    if "relative" in spec:
        mean, std = float(base_value), relative * abs(float(base_value))
    else:
        if base_value is None and "mean" not in spec:
            raise ParameterError(f"{where}.mean", None, "needed: the base scenario has no value")
        mean = _number(f"{where}.mean", spec.get("mean", base_value))
        std = _number(f"{where}.std", spec.get("std"))
        if not std > 0:
            raise ParameterError(f"{where}.std", std, "must be > 0")
    return rng.normal(mean, std, n)


def draw_montecarlo(
    table: Any, base: Scenario, allowed: list[str], where: str = "montecarlo"
) -> tuple[tuple[str, ...], list[dict[str, Any]], int]:
    """(names, one dict of drawn values per run, seed) of a Monte Carlo table
    ``{runs, seed, parameters}``; every problem named under ``where``."""
    if not isinstance(table, dict):
        raise ParameterError(where, table, "must be a table with runs, seed and parameters")
    for key in table:
        if key not in ("runs", "seed", "parameters"):
            raise _unknown(f"{where}.{key}", table[key], "field", ["runs", "seed", "parameters"], key)
    runs = table.get("runs")
    check_count(f"{where}.runs", runs, 1, MAX_RUNS)  # type: ignore[arg-type]
    seed = table.get("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError(f"{where}.seed", seed, "must be given, an integer >= 0 (the same seed, the same runs)")
    params = table.get("parameters")
    if not isinstance(params, dict) or not params:
        raise ParameterError(f"{where}.parameters", params, "must be a table of parameter = { distribution, ... }")
    rng = np.random.default_rng(seed)
    draws: dict[str, np.ndarray] = {}
    for name, spec in params.items():
        _check_name(name, allowed, f"{where}.parameters", spec)
        at = f'{where}.parameters."{name}"'
        draws[name] = _draw(at, spec, get_parameter(base, name), runs, rng)  # type: ignore[arg-type]
    names = tuple(draws)
    values = [{n: quantise(float(draws[n][i])) for n in names} for i in range(runs)]  # type: ignore[arg-type]
    return names, values, seed


def parse_sweep(doc: dict[str, Any], sweep_id: str, source: Path) -> Sweep:
    """A sweep from a parsed TOML document; raises ParameterError (or ScenarioError for the base)."""
    for key in doc:
        if key not in TOP_LEVEL:
            raise _unknown(key, doc[key], "field", TOP_LEVEL, key)
    if not isinstance(doc.get("title", sweep_id), str):
        raise ParameterError("title", doc["title"], "must be a string")
    base_name = doc.get("base")
    if not isinstance(base_name, str) or not base_name:
        raise ParameterError("base", base_name, "must name the base scenario file (relative to this file)")
    base_path = (source.parent / base_name).resolve()
    if not base_path.is_file():
        raise ParameterError("base", base_name, f"no such scenario file ({base_path})")
    base = load_scenario(base_path)
    if not base.plant_kind.batches:
        raise ParameterError("base", base_name, f"sweeps are made of plants with batchable models, not {base.kind}")
    if "horizon_s" in doc:
        check_positive("horizon_s", doc["horizon_s"])
        base = dataclasses.replace(base, horizon_s=float(doc["horizon_s"]))
    chunk_size = doc.get("chunk_size", DEFAULT_CHUNK_SIZE)
    check_count("chunk_size", chunk_size, 1, 4096)
    analysis = doc.get("analysis", True)
    check_bool("analysis", analysis)
    if ("grid" in doc) == ("montecarlo" in doc):
        raise ParameterError(
            "grid/montecarlo", sorted(k for k in doc if k in ("grid", "montecarlo")), "give exactly one"
        )
    allowed = parameter_names(base)
    seed = None
    if "grid" in doc:
        mode = "grid"
        names, values = _grid(doc["grid"], base, allowed)
    else:
        mode = "montecarlo"
        names, values, seed = draw_montecarlo(doc["montecarlo"], base, allowed)
    for run, run_values in enumerate(values):  # every run must be a valid scenario
        try:
            variant = apply_parameters(base, run_values)
            check_horizon(variant.horizon_s, variant.simulation, variant.reference)
            found = variant.plant_kind.check_simulation(variant.plant, variant.simulation)
            if found:
                raise ParameterError.several(found)
        except ParameterError as err:
            raise ParameterError(err.field, err.value, f"{err.allowed} (run {run})") from None
    return Sweep(
        id=sweep_id,
        title=str(doc.get("title", sweep_id)),
        base=base,
        mode=mode,
        names=names,
        values=tuple(values),
        chunk_size=chunk_size,  # type: ignore[arg-type]
        seed=seed,
        source=source,
        analysis=analysis,
    )


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file.

    Raises:
        ScenarioError: one line naming the file, the field and what is allowed.
    """
    path = Path(path)
    doc = read_toml(path, "sweep")
    try:
        return parse_sweep(doc, path.stem, path)
    except ParameterError as err:
        raise err.from_file(path) from None
