"""Output files: VTK time series for ParaView, Parquet tables with units, JSON summaries.

All values are written in canonical units (µm, s, nN; kPa, nN/µm, ...). Tables record the unit of
each column in the Parquet key-value metadata (key ``cellshell.units``, a JSON object column ->
unit, plus a ``unit`` entry on each field of the Arrow schema), so they stay self-describing.
"""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

UNITS_METADATA_KEY = "cellshell.units"


class VTKSeries:
    """A time series of triangle meshes, ``<name>_000000.vtu`` ... plus a ``<name>.pvd`` collection.

    Usage::

        with VTKSeries(out / "vtk", "cell") as series:
            series.write(t, x, faces, point_data={"force": F})

    Open ``<name>.pvd`` in ParaView to step through time (``timestep`` = simulated time in s).
    The ``.pvd`` is rewritten after every frame, so an interrupted run stays viewable. Several
    cells go into one frame by concatenating their vertices (offset faces) and adding a
    ``cell_id`` point array.
    """

    def __init__(self, out_dir: str | Path, name: str):
        self.out_dir = Path(out_dir)
        self.name = name
        self.frames: list[tuple[float, str]] = []
        self.out_dir.mkdir(parents=True, exist_ok=True)

    @property
    def pvd_path(self) -> Path:
        return self.out_dir / f"{self.name}.pvd"

    def write(self, t: float, x: np.ndarray, faces: np.ndarray,
              point_data: Mapping[str, np.ndarray] | None = None,
              cell_data: Mapping[str, np.ndarray] | None = None) -> Path:
        """Write one frame and return its path.

        Args:
            t: simulated time, s.
            x: (N, 3) float vertex positions, µm.
            faces: (F, 3) int vertex indices of the triangles.
            point_data: arrays of shape (N,) or (N, k), one value per vertex (canonical units).
            cell_data: arrays of shape (F,) or (F, k), one value per triangle.
        """
        import meshio

        x = np.ascontiguousarray(x, dtype=np.float64)
        faces = np.ascontiguousarray(faces, dtype=np.int64)
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"x must have shape (N, 3); got {x.shape}")
        if faces.ndim != 2 or faces.shape[1] != 3:
            raise ValueError(f"faces must have shape (F, 3); got {faces.shape}")
        pdata = {k: _checked(k, v, len(x), "vertices") for k, v in (point_data or {}).items()}
        cdata = {k: [_checked(k, v, len(faces), "triangles")] for k, v in (cell_data or {}).items()}
        fname = f"{self.name}_{len(self.frames):06d}.vtu"
        path = self.out_dir / fname
        mesh = meshio.Mesh(x, [("triangle", faces)], point_data=pdata, cell_data=cdata)
        tmp = path.with_name(path.name + ".tmp.vtu")
        meshio.write(tmp, mesh, file_format="vtu")
        os.replace(tmp, path)
        self.frames.append((float(t), fname))
        self._write_pvd()
        return path

    def _write_pvd(self) -> None:
        root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
        coll = ET.SubElement(root, "Collection")
        for t, fname in self.frames:
            ET.SubElement(coll, "DataSet", timestep=repr(t), group="", part="0", file=fname)
        ET.indent(root)
        tmp = self.pvd_path.with_name(self.pvd_path.name + ".tmp")
        ET.ElementTree(root).write(tmp, encoding="utf-8", xml_declaration=True)
        os.replace(tmp, self.pvd_path)

    def close(self) -> Path:
        """Write the ``.pvd`` collection (also done after each frame) and return its path."""
        self._write_pvd()
        return self.pvd_path

    def __enter__(self) -> VTKSeries:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _checked(name: str, v: Any, n: int, what: str) -> np.ndarray:
    a = np.ascontiguousarray(v)
    if a.shape[:1] != (n,):
        raise ValueError(f"data array {name!r} has shape {a.shape}; expected ({n}, ...) for {n} {what}")
    return a


def read_pvd(path: str | Path) -> list[tuple[float, Path]]:
    """(timestep, absolute frame path) pairs of a ``.pvd`` collection, in file order."""
    path = Path(path)
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), path.parent / d.get("file")) for d in root.iter("DataSet")]


# --------------------------------------------------------------------------------------------
# tables

def column_units(table: str, columns: Any, units: Mapping[str, str]) -> dict[str, str]:
    """Unit of each column of an experiment's table ``table``: ``units["<table>.<column>"]``,
    else ``units["<column>"]``, else ``""`` (the same for ``cellshell run`` and for sweeps)."""
    return {str(c): str(units.get(f"{table}.{c}", units.get(str(c), ""))) for c in columns}


def write_parquet(df: Any, path: str | Path, units: Mapping[str, str] | None = None,
                  metadata: Mapping[str, Any] | None = None) -> Path:
    """Write a DataFrame to Parquet with the unit of each column in the key-value metadata.

    ``units``: column -> canonical unit string (columns without a unit get ``""``).
    ``metadata``: extra JSON-able entries (stored under their own keys, JSON-encoded).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    units = dict(units or {})
    table = pa.Table.from_pandas(df, preserve_index=None)  # a RangeIndex is stored as metadata only
    col_units = {name: str(units.get(name, "")) for name in table.column_names}
    fields = [f.with_metadata({**(f.metadata or {}), b"unit": col_units[f.name].encode()})
              for f in table.schema]
    meta = dict(table.schema.metadata or {})
    meta[UNITS_METADATA_KEY.encode()] = json.dumps(col_units).encode()
    for k, v in (metadata or {}).items():
        meta[str(k).encode()] = json.dumps(v).encode()
    table = table.cast(pa.schema(fields, metadata=meta))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path


def read_parquet_units(path: str | Path) -> dict[str, str]:
    """Column -> unit recorded by :func:`write_parquet` (empty dict for foreign files)."""
    import pyarrow.parquet as pq

    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(UNITS_METADATA_KEY.encode())
    return json.loads(raw) if raw else {}


def write_json(obj: Any, path: str | Path) -> Path:
    """Write ``obj`` as indented, strict JSON (atomic replace); NaN/inf are a ValueError (make
    them null first, as :meth:`ExperimentResult.summary` does)."""
    path = Path(path)
    text = json.dumps(obj, indent=2, allow_nan=False) + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)
    return path


__all__ = ["VTKSeries", "read_pvd", "column_units", "write_parquet", "read_parquet_units", "write_json",
           "UNITS_METADATA_KEY"]
