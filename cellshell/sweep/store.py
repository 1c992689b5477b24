"""Parquet part store: one file per finished point, written atomically.

Layout of a sweep folder::

    DIR/sweep.yaml                 self-contained copy of the sweep config (paths absolute)
    DIR/sweep.id                   sha1 of the point keys: the folder's sweep (runner.claim_folder)
    DIR/parts/<key>.parquet        one row per finished point (any status)
    DIR/tables/<key>/<name>.parquet  the experiment's curves (e.g. L_p(ΔP)), when it returns any
    DIR/results.parquet            all parts compacted (``cellshell collect``)

Every part has an explicit pyarrow schema and carries its units in the Parquet key-value
metadata (``cellshell.units``: JSON ``{column: unit}``), which :func:`collect` keeps. A part's
existence is what makes a rerun skip its point.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import warnings
from collections.abc import Iterable
from datetime import datetime, timezone
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

import cellshell
from cellshell.io import column_units

UNITS_KEY = b"cellshell.units"
META_KEY = b"cellshell.meta"

#: columns every row has, in this order, with their types (outputs follow, then provenance)
CORE_FIELDS: list[tuple[str, pa.DataType]] = [
    ("key", pa.string()),
    ("index", pa.int64()),
    ("repeat", pa.int64()),
    ("experiment", pa.string()),
    ("status", pa.string()),
    ("message", pa.string()),
    ("steps", pa.int64()),
    ("wall_s", pa.float64()),
]
PROVENANCE_FIELDS: list[tuple[str, pa.DataType]] = [
    ("config_json", pa.string()),
    ("version", pa.string()),
    ("git_commit", pa.string()),
    ("host", pa.string()),
    ("finished_at", pa.string()),
]
CORE_UNITS = {"wall_s": "s", "steps": "1"}


@lru_cache(maxsize=1)
def git_commit() -> str:
    """HEAD commit of the checkout cellshell is imported from ("" if none)."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=Path(cellshell.__file__).resolve().parent,
            capture_output=True, text=True, timeout=5,
        )
        return out.stdout.strip() if out.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        return ""


def utc_now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def _arrow_type(v: Any) -> pa.DataType | None:
    if isinstance(v, bool):
        return pa.bool_()
    if isinstance(v, int):
        return pa.int64()
    if isinstance(v, float):
        return pa.float64()
    if isinstance(v, str):
        return pa.string()
    return None


def _scalar(v: Any) -> Any:
    if hasattr(v, "item") and getattr(v, "ndim", 0) == 0:
        v = v.item()
    if hasattr(v, "value") and isinstance(getattr(v, "value"), str):  # Enum
        v = v.value
    return v


def build_table(row: dict[str, Any], units: dict[str, str], meta: dict[str, Any]) -> pa.Table:
    """One-row table with the explicit schema: core, parameters (float64), outputs, provenance.

    ``row`` holds the core and provenance fields plus ``params`` (dotted name -> float) and
    ``values`` (output name -> scalar); non-scalar outputs are stored as JSON strings.
    """
    fields: list[pa.Field] = []
    data: dict[str, list] = {}
    taken = {n for n, _ in CORE_FIELDS + PROVENANCE_FIELDS}
    for name, typ in CORE_FIELDS:
        fields.append(pa.field(name, typ))
        data[name] = [row.get(name)]
    for name, v in row.get("params", {}).items():
        whole = isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))
        fields.append(pa.field(name, pa.int64() if whole else pa.float64()))   # mesh.vertices stays a count
        data[name] = [None if v is None else (int(v) if whole else float(v))]
        taken.add(name)
    for name, v in row.get("values", {}).items():
        if name in taken:
            continue
        v = _scalar(v)
        typ = _arrow_type(v)
        if typ is None:
            if v is None:
                typ = pa.float64()
            else:
                typ, v = pa.string(), json.dumps(v, default=str)
        if typ == pa.float64() and v is not None and not math.isfinite(v):
            v = None if math.isnan(v) else v
        fields.append(pa.field(name, typ))
        data[name] = [v]
        taken.add(name)
    for name, typ in PROVENANCE_FIELDS:
        fields.append(pa.field(name, typ))
        data[name] = [row.get(name)]
    md = {
        UNITS_KEY: json.dumps({k: u for k, u in {**CORE_UNITS, **units}.items() if k in data},
                              ensure_ascii=False).encode(),
        META_KEY: json.dumps(meta, default=str).encode(),
    }
    schema = pa.schema(fields, metadata=md)
    return pa.Table.from_pydict(data, schema=schema)


def write_atomic(table: pa.Table, path: Path) -> None:
    """Write ``table`` to ``path`` via a temp file in the same folder and ``os.replace``."""
    if path.is_dir():
        raise IsADirectoryError(21, "is a folder; expected a file path", str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def table_units(schema: pa.Schema) -> dict[str, str]:
    md = schema.metadata or {}
    raw = md.get(UNITS_KEY)
    return json.loads(raw) if raw else {}


class PartStore:
    """The ``parts/`` folder of a sweep directory."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.parts = self.root / "parts"

    def path(self, key: str) -> Path:
        return self.parts / f"{key}.parquet"

    def exists(self, key: str) -> bool:
        return self.path(key).is_file()

    def keys(self) -> set[str]:
        if not self.parts.is_dir():
            return set()
        return {p.stem for p in self.parts.glob("*.parquet")}

    def clear_temps(self) -> list[Path]:
        """Remove the temp files a killed writer left (``.<key>.parquet.<pid>.tmp``; never read
        as parts). Only safe while no other process writes here (the folder's exclusive lock)."""
        if not self.parts.is_dir():
            return []
        stale = sorted(self.parts.glob(".*.tmp"))
        for p in stale:
            p.unlink(missing_ok=True)
        return stale

    def quarantine(self, keys: Iterable[str]) -> list[Path]:
        """Move the parts of ``keys`` that do not read back (truncated, not Parquet, no status)
        to ``DIR/corrupt/`` (never deleted) so that their points are recomputed; returns the
        new paths."""
        moved = []
        stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S")
        for key in keys:
            if self.exists(key) and self.status(key) is None:
                dest = self.root / "corrupt" / f"{key}.{stamp}.parquet"
                dest.parent.mkdir(parents=True, exist_ok=True)
                os.replace(self.path(key), dest)
                moved.append(dest)
        return moved

    def unreadable(self) -> list[Path]:
        """Parts that do not read back (see :meth:`quarantine`)."""
        return [self.path(k) for k in sorted(self.keys()) if self.status(k) is None]

    def status(self, key: str) -> str | None:
        try:
            return pq.read_table(self.path(key), columns=["status"]).column(0)[0].as_py()
        except (OSError, pa.ArrowException, KeyError):
            return None

    def write(self, row: dict[str, Any], units: dict[str, str], meta: dict[str, Any],
              tables: dict[str, Any] | None = None) -> Path:
        """Write one point: its curves to ``tables/<key>/<name>.parquet``, then its row part. A curve
        that cannot be stored does not lose the row: the row's metadata names it and the error
        (``table_errors``), ``tables/<key>/<name>.error.txt`` holds the error, and a warning says so."""
        key = row["key"]
        errors = {}
        for name, df in (tables or {}).items():
            folder = self.root / "tables" / key
            try:
                t = pa.Table.from_pandas(df, preserve_index=False)
                t = t.replace_schema_metadata({**(t.schema.metadata or {}), UNITS_KEY: json.dumps(
                    column_units(name, df.columns, units), ensure_ascii=False).encode()})
                write_atomic(t, folder / f"{name}.parquet")
            except Exception as e:  # noqa: BLE001 (recorded, never lost silently)
                errors[name] = f"{type(e).__name__}: {e}"
                folder.mkdir(parents=True, exist_ok=True)
                (folder / f"{name}.error.txt").write_text(errors[name] + "\n")
                warnings.warn(f"point {key}: table {name!r} not stored ({errors[name]}); the row is kept",
                              stacklevel=2)
        if errors:
            meta = {**meta, "table_errors": errors}
        path = self.path(key)
        write_atomic(build_table(row, units, meta), path)
        return path

    def read_tables(self, keys: Iterable[str] | None = None) -> list[pa.Table]:
        paths = sorted(self.parts.glob("*.parquet")) if keys is None else [self.path(k) for k in keys]
        out = []
        for p in paths:
            try:
                out.append(pq.read_table(p))
            except (OSError, pa.ArrowException):
                continue  # unreadable part: treated as missing
        return out


#: metadata of one part that describes that point only (not kept in a compacted table)
PER_POINT_META = ("grid_index", "table_errors")


def concat_parts(tables: list[pa.Table]) -> pa.Table:
    """Parts with different output columns -> one table (missing columns null), units merged."""
    if not tables:
        schema = pa.schema([pa.field(n, t) for n, t in CORE_FIELDS + PROVENANCE_FIELDS])
        return schema.empty_table()
    units: dict[str, str] = {}
    meta: dict[str, Any] = {}
    for t in tables:
        units.update(table_units(t.schema))
        raw = (t.schema.metadata or {}).get(META_KEY)
        if raw:
            meta.update({k: v for k, v in json.loads(raw).items() if k not in PER_POINT_META})
    stripped = [t.replace_schema_metadata(None) for t in tables]
    out = pa.concat_tables(stripped, promote_options="permissive")
    order = [n for n, _ in CORE_FIELDS] + [
        n for n in out.column_names if n not in dict(CORE_FIELDS) and n not in dict(PROVENANCE_FIELDS)
    ] + [n for n, _ in PROVENANCE_FIELDS]
    out = out.select(order)
    out = out.sort_by([("index", "ascending"), ("repeat", "ascending")])
    md = {UNITS_KEY: json.dumps(units, ensure_ascii=False).encode(),
          META_KEY: json.dumps(meta, default=str).encode()}
    return out.replace_schema_metadata(md)


def read_results(root: str | Path, keys: Iterable[str] | None = None) -> tuple["Any", dict[str, str]]:
    """(DataFrame of all parts of ``root`` sorted by index, units)."""
    t = concat_parts(PartStore(root).read_tables(keys))
    return t.to_pandas(), table_units(t.schema)


def collect(root: str | Path, out: str | Path | None = None) -> Path:
    """Compact ``root/parts/*.parquet`` into one Parquet file (default ``root/results.parquet``)
    keeping the units metadata; readable with ``pandas.read_parquet``."""
    root = Path(root)
    out = root / "results.parquet" if out is None else Path(out)
    t = concat_parts(PartStore(root).read_tables())
    write_atomic(t, out)
    return out
