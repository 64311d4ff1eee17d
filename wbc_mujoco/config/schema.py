"""The TOML schema machinery every file type shares: reading a file, unknown keys with a
"did you mean", and building a frozen dataclass from a table with every problem reported
under its field path (``spacecraft.appendages.left.kx_n_per_m``)."""

from __future__ import annotations

import dataclasses
import difflib
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any, Final, TypeVar

from wbc_mujoco.errors import ParameterError, Problems, ScenarioFileError

__all__ = [
    "COMMANDS",
    "check_keys",
    "construct",
    "fields",
    "file_kind",
    "replace_within",
    "path",
    "read_toml",
    "suggest",
    "table",
    "unknown_keys",
]

T = TypeVar("T")


def fields(cls: type) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def path(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def suggest(key: str, allowed: list[str]) -> str | None:
    """The allowed name a user most likely meant: one the key begins (``k0x`` for
    ``k0x_n_per_m``), else the closest spelling; None if nothing is close. Dotted names
    (``spacecraft.bus.mas_kg``) are matched on their last part, among the same table's."""
    if "." in key:
        table, last = key.rsplit(".", 1)
        siblings = {a.rsplit(".", 1)[1]: a for a in allowed if "." in a and a.rsplit(".", 1)[0] == table}
        best = suggest(last, list(siblings)) if siblings else None
        return None if best is None else siblings[best]
    low = key.lower()
    starts = [a for a in allowed if a.lower().startswith(low) or low.startswith(a.lower())]
    if len(low) >= 2 and starts:
        return min(starts, key=lambda a: abs(len(a) - len(low)))
    close = difflib.get_close_matches(low, allowed, n=1, cutoff=0.6)
    return close[0] if close else None


def unknown_keys(table: dict[str, Any], allowed: list[str], where: str) -> list[ParameterError]:
    """One problem per unknown key, each with the closest allowed name as a suggestion."""
    found = []
    for key in table:
        if key not in allowed:
            close = suggest(str(key), allowed)
            hint = f"did you mean '{close}'? " if close else ""
            found.append(
                ParameterError(path(where, str(key)), table[key], f"unknown field; {hint}allowed: {', '.join(allowed)}")
            )
    return found


def check_keys(table: dict[str, Any], allowed: list[str], where: str) -> None:
    found = unknown_keys(table, allowed, where)
    if found:
        raise ParameterError.several(found)


def table(doc: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    """doc[key] (an empty table if absent), or a ParameterError if it is not a table."""
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(path(where, key), value, "must be a table")
    return value


def construct(cls: Callable[..., T], table: dict[str, Any], where: str, allowed: list[str]) -> T:
    """cls(**table), every problem (unknown keys, bad values) under the field path ``where``."""
    problems = Problems()
    for err in unknown_keys(table, allowed, where):
        problems.add(err)
    known = {k: v for k, v in table.items() if k in allowed}
    try:
        obj = cls(**known)
    except ParameterError as err:
        problems.add(err, where)
    except TypeError as err:  # a required field is missing
        missing = str(err).split(":")[-1].strip() if "required" in str(err) else str(err)
        problems.add(ParameterError(where, "(missing)", f"required field missing: {missing}"))
    problems.raise_if_any()
    return obj


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """The parsed TOML document of a scenario or sweep file, or a ScenarioFileError."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioFileError(f"{path}: no such {what} file", path) from None
    except IsADirectoryError:
        raise ScenarioFileError(f"{path}: is a directory, not a {what} file", path) from None
    except UnicodeDecodeError as err:
        raise ScenarioFileError(f"{path}: not UTF-8 text ({err.reason} at byte {err.start})", path) from None
    except OSError as err:
        raise ScenarioFileError(f"{path}: cannot read: {err.strerror or err}", path) from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioFileError(f"{path}: not valid TOML: {err}", path) from None
    if not doc:
        raise ScenarioFileError(f"{path}: empty {what} file (it needs at least horizon_s)", path)
    found = file_kind(doc, expected=what)
    if found != what:
        raise ScenarioFileError(f"{path}: this is a {found} file, not a {what} file: {COMMANDS[found]} {path}", path)
    return doc


COMMANDS: Final = {
    "scenario": "run it with wbc-mujoco run",
    "sweep": "run it with wbc-mujoco sweep",
    "compare": "run it with wbc-mujoco compare",
}


_SWEEP_KEYS: Final = ("grid", "montecarlo", "chunk_size")


def file_kind(doc: dict[str, Any], expected: str | None = None) -> str:
    """What a parsed file is, by its top-level keys: a compare file lists ``controllers``; a
    sweep file has a ``[grid]``, ``[montecarlo]`` or ``chunk_size``; a file that only names a
    ``base`` scenario is either (the ``expected`` one, whose own checks then say what it
    lacks; a sweep when nothing is expected); anything else is a scenario (whose own checks
    then report what is wrong with it)."""
    if "controllers" in doc:
        return "compare"
    if any(key in doc for key in _SWEEP_KEYS):
        return "sweep"
    if "base" in doc:
        return expected if expected in ("sweep", "compare") else "sweep"
    return "scenario"


def replace_within(obj: Any, changes: dict[str, Any], prefix: str) -> Any:
    """``dataclasses.replace(obj, **changes)`` (validated by its ``__post_init__``), a
    ``ParameterError`` naming its field under ``prefix``; obj itself when nothing changes."""
    if not changes:
        return obj
    try:
        return dataclasses.replace(obj, **changes)
    except ParameterError as err:
        raise err.within(prefix) from None
