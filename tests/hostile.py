"""Shared by the property-based tests of hostile input (issue 25): hypothesis strategies of
hostile numbers and names, a small TOML writer (documents of tables, arrays of tables and
scalars), and the CLI contract every outcome must keep.

The contract of ``wbc-mujoco`` (``docs/input_validation.md``): exit 0, 2 (bad input), 3
(diverged) or 4 (the external controller failed); on stderr only one-line messages
(``error:``, ``warning:``, ``note:``), never a traceback; no NaN in a JSON written; no
half-written file left beside the outputs.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from wbc_mujoco import cli

__all__ = ["FAST", "RUNS", "hostile_numbers", "main", "numbers", "to_toml"]

# seeded (the same examples every run: CI is reproducible), no deadline (a run's first call
# compiles MuJoCo models), few examples: the whole property set runs in well under a minute
FAST = settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
RUNS = settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

HOSTILE = [math.nan, math.inf, -math.inf, 1e300, -1e300, 1e308, 1e-320, -1.0, 0.0, 2**64, -(2**63)]
hostile_numbers = st.sampled_from(HOSTILE)
numbers = hostile_numbers | st.floats(-5.0, 5.0) | st.integers(-3, 50)
junk = (
    st.sampled_from(["", "x", "[", "1e3", "nan", "motors "]) | st.booleans() | st.lists(st.integers(0, 3), max_size=3)
)


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v) if -(2**63) <= v < 2**63 else repr(float(v))  # TOML integers are 64-bit
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(v)


def to_toml(doc: dict[str, Any]) -> str:
    """TOML text of doc: top-level scalars first, then one [table] per dict (dotted names for
    nested dicts) and one [[name]] per list of dicts."""
    lines: list[str] = []

    def table(prefix: str, body: dict[str, Any]) -> None:
        scalars = {k: v for k, v in body.items() if not isinstance(v, dict) and not _tables(v)}
        if prefix:
            lines.append(f"[{prefix}]")
        lines.extend(f"{json.dumps(k)} = {_value(v)}" for k, v in scalars.items())
        for k, v in body.items():
            name = f"{prefix}.{json.dumps(k)}" if prefix else json.dumps(k)
            if isinstance(v, dict):
                table(name, v)
            elif _tables(v):
                for entry in v:
                    lines.append(f"[[{name}]]")
                    lines.extend(f"{json.dumps(a)} = {_value(b)}" for a, b in entry.items())

    table("", doc)
    return "\n".join(lines) + "\n"


def _tables(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(e, dict) for e in v)


def main(argv: list[str], outputs: Path | None = None) -> tuple[int, list[str]]:
    """cli.main(argv) in this process; its exit status and stderr lines, the contract checked:
    a known status, one-line messages only, no traceback; and, in ``outputs``, no leftover
    temporary file and only strictly valid JSON (no NaN)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = cli.main(argv)
        except SystemExit as stop:  # argparse's own refusal (a word where a number goes): one line too
            code = int(stop.code or 0)
    lines = err.getvalue().splitlines()
    assert code in (0, 2, 3, 4), (code, lines)
    assert "Traceback" not in err.getvalue(), err.getvalue()
    prefixes = ("error: ", "warning: ", "note: ", "listening on ", "wbc-mujoco ")
    assert all(line.startswith(prefixes) for line in lines if line), lines
    if code == 2:
        assert any(line.startswith("error: ") or ": error: " in line for line in lines), lines
    if code == 3:
        assert any("diverged at t = " in line for line in lines), lines
    if outputs is not None:
        for path in outputs.iterdir():
            assert not path.name.startswith(".") and ".tmp" not in path.name, path  # nothing half-written
            if path.suffix == ".json":
                json.loads(path.read_text(), parse_constant=_no_constant)
    return code, lines


def _no_constant(name: str) -> None:
    raise AssertionError(f"{name} in a JSON output")
