"""The sweep table's two file formats: CSV (the default) and Parquet (for large studies).

Both are written per chunk (``chunks/chunk_NNNNN.csv`` or ``.parquet``), atomically, and
merged in chunk order into ``results.csv`` / ``results.parquet``. Both read back bit for
bit: CSV writes floats with ``repr``; Parquet stores float64, int64 and booleans as such,
with an explicit schema (the same for every chunk, so chunks concatenate), and nulls for
empty cells. A run's row is the same dict in either format; only the swept integers read
back as int from Parquet (CSV has no types: they come back as float).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Final

from wbc_mujoco.io import atomic_write, atomic_write_text

__all__ = ["SUFFIXES", "TABLE_FORMATS", "format_rows", "merge_chunks", "read_table", "write_chunk"]

TABLE_FORMATS: Final = ("csv", "parquet")
SUFFIXES: Final = {"csv": ".csv", "parquet": ".parquet"}
BOOL_COLUMNS: Final = ("diverged", "stable", "settled")
TEXT_COLUMNS: Final = ("gain_check",)  # one word (studies/sweep.py)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def format_rows(header: Sequence[str], rows: Sequence[dict[str, Any]], with_header: bool) -> str:
    """CSV text; floats as repr (they read back bit for bit), None as an empty cell."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    if with_header:
        writer.writerow(header)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in header])
    return buf.getvalue()


def _value_type(values: Sequence[Any]) -> Any:
    import pyarrow as pa

    if all(isinstance(v, bool) for v in values):
        return pa.bool_()
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return pa.int64()
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return pa.float64()
    return pa.string()


def schema(header: Sequence[str], parameters: dict[str, Sequence[Any]]) -> Any:
    """The Parquet schema: run int64, flags bool, swept parameters by their values, the rest float64."""
    import pyarrow as pa

    fields = []
    for name in header:
        if name == "run":
            kind = pa.int64()
        elif name in parameters:
            kind = _value_type(parameters[name])
        elif name in BOOL_COLUMNS:
            kind = pa.bool_()
        elif name in TEXT_COLUMNS:
            kind = pa.string()
        else:
            kind = pa.float64()
        fields.append(pa.field(name, kind, nullable=True))
    return pa.schema(fields)


def _finite(value: Any) -> Any:
    return None if isinstance(value, float) and not math.isfinite(value) else value


def write_chunk(path: Path, header: Sequence[str], rows: Sequence[dict[str, Any]], table_schema: Any = None) -> Path:
    """One chunk's rows to path (its suffix says the format), atomically."""
    if path.suffix == SUFFIXES["csv"]:
        return atomic_write_text(path, format_rows(header, rows, with_header=True))
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = {name: [_finite(row.get(name)) for row in rows] for name in header}
    table = pa.table(columns, schema=table_schema)
    return atomic_write(path, lambda tmp: pq.write_table(table, tmp))


def merge_chunks(chunks: Sequence[Path], out: Path, header: Sequence[str], table_schema: Any = None) -> Path:
    """The chunks, in order, as one table at out (atomically); every chunk has the same header."""
    if out.suffix == SUFFIXES["csv"]:
        text = "".join(p.read_text(encoding="utf-8").split("\n", 1)[1] for p in chunks)
        return atomic_write_text(out, format_rows(header, [], with_header=True) + text)
    import pyarrow as pa
    import pyarrow.parquet as pq

    parts = [pq.read_table(p, schema=table_schema) for p in chunks]
    table = pa.concat_tables(parts) if parts else pa.table({n: [] for n in header}, schema=table_schema)
    return atomic_write(out, lambda tmp: pq.write_table(table, tmp))


def read_table(path: str | Path) -> list[dict[str, Any]]:
    """A results table back as rows: numbers as float (run as int), flags as bool, words as
    str, empty as None."""
    path = Path(path)
    if path.suffix == SUFFIXES["parquet"]:
        import pyarrow.parquet as pq

        return pq.read_table(path).to_pylist()  # type: ignore[no-any-return]
    out = []
    with open(path, newline="", encoding="utf-8") as fh:
        for raw in csv.DictReader(fh):
            row: dict[str, Any] = {}
            for key, text in raw.items():
                if key == "run":
                    row[key] = int(text)
                elif text in ("true", "false"):
                    row[key] = text == "true"
                elif text == "":
                    row[key] = None
                elif key in TEXT_COLUMNS:
                    row[key] = text
                else:
                    row[key] = float(text)
            out.append(row)
    return out
