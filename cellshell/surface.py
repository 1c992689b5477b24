"""Isosurface of a swept output (e.g. P_c = 250 Pa) in parameter space, and even resampling.

The sweep folder's ``sweep.yaml`` gives the axes; its parts give the field on the grid. Marching
cubes (:func:`skimage.measure.marching_cubes`) runs in *index space*, and each vertex's
fractional index along axis j is mapped back by linear interpolation of that axis' coordinate
(``log10(value)`` for a log axis, the value itself otherwise). Within one grid cell this is the
same linear interpolation marching cubes does along an edge, so non-uniform and log axes are
handled exactly as a uniform grid in those coordinates would be.

Points without a finite value (failed, crashed, diverged, not reached, missing) are NaN. Only
cubes whose 8 corners are finite are triangulated (``mask=``), so a hole stays a hole: no vertex
is ever interpolated towards a NaN corner. :attr:`Surface.holes` reports the NaN points and the
masked cubes next to the surface.

Resampling: many candidates are drawn uniformly by area on the surface, then thinned by
farthest-point sampling; both in coordinates normalised by each axis' range (log axes in log10).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cellshell.sweep.config import SweepError, load_sweep
from cellshell.sweep.grid import axis_is_log, axis_values, config_api, to_canonical


@dataclass
class Volume:
    """A field on a sweep grid. ``data``: shape ``(n_0, n_1, n_2)``, NaN where no finite value;
    ``status``: same shape, the point's status (``"missing"`` without a part)."""

    names: list[str]
    values: list[np.ndarray]
    log: list[bool]
    data: np.ndarray
    status: np.ndarray
    field: str
    unit: str
    units: dict[str, str] = field(default_factory=dict)

    def coords(self, j: int) -> np.ndarray:
        """Marching coordinate of axis ``j`` (log10 for log axes)."""
        v = self.values[j]
        return np.log10(v) if self.log[j] else v

    def to_physical(self, index: np.ndarray) -> np.ndarray:
        """``(M, d)`` fractional grid indices -> ``(M, d)`` parameter values."""
        index = np.atleast_2d(np.asarray(index, float))
        out = np.empty_like(index)
        for j in range(index.shape[1]):
            c = np.interp(index[:, j], np.arange(len(self.values[j])), self.coords(j))
            out[:, j] = 10.0 ** c if self.log[j] else c
        return out


@dataclass
class Surface:
    """Triangulated isosurface. ``verts``: ``(M, 3)`` parameter values (canonical units, axis
    order ``names``); ``index``: ``(M, 3)`` fractional grid indices; ``faces``: ``(F, 3)``."""

    names: list[str]
    log: list[bool]
    values: list[np.ndarray]
    verts: np.ndarray
    index: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    level: float
    field: str
    unit: str
    holes: dict[str, Any]
    units: dict[str, str] = field(default_factory=dict)

    def normalised(self, points: np.ndarray | None = None) -> np.ndarray:
        """Parameter values -> ``[0, 1]`` per axis range (log10 for log axes)."""
        p = self.verts if points is None else np.atleast_2d(points)
        out = np.empty_like(p, dtype=float)
        for j, v in enumerate(self.values):
            c, lo, hi = p[:, j], v.min(), v.max()
            if self.log[j]:
                c, lo, hi = np.log10(c), np.log10(lo), np.log10(hi)
            out[:, j] = (c - lo) / (hi - lo) if hi > lo else 0.0
        return out

    def area(self) -> float:
        """Total area in normalised coordinates."""
        u = self.normalised()
        return float(_tri_areas(u, self.faces).sum())


def _tri_areas(u: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = u[faces[:, 0]], u[faces[:, 1]], u[faces[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


# ----------------------------------------------------------------------------- volume
def load_volume(sweep_dir: str | Path, field: str = "P_c") -> Volume:
    """The ``field`` of a sweep folder's parts on its grid (NaN unless status ``ok``; repeats
    averaged). Parts are placed by their axis coordinates, so the base config may have moved."""
    from cellshell.sweep.store import read_results

    sweep_dir = Path(sweep_dir)
    yml = sweep_dir / "sweep.yaml"
    if not yml.is_file():
        raise SweepError(f"{sweep_dir}: no sweep.yaml (is this a sweep output folder?)")
    sweep = load_sweep(yml)
    if not sweep.axes:
        raise SweepError(f"{yml}: not a grid sweep (no axes)")
    units = config_api().units()
    names = list(sweep.axes)
    values = [axis_values(a, units.get(n), n) for n, a in sweep.axes.items()]
    log = [axis_is_log(a, v) for a, v in zip(sweep.axes.values(), values)]
    shape = tuple(len(v) for v in values)
    df, col_units = read_results(sweep_dir)
    data = np.full(shape, np.nan)
    status = np.full(shape, "missing", dtype=object)
    if df.empty:
        raise SweepError(f"{sweep_dir}: no result parts yet (run the sweep first)")
    if field not in df.columns:
        outputs = [c for c in df.columns if "." not in c and df[c].dtype.kind == "f"]
        raise SweepError(f"{sweep_dir}: no column {field!r} in the results; numeric outputs: "
                         f"{', '.join(outputs) or 'none'}")
    if df[field].dtype.kind not in "fiu":
        outputs = [c for c in df.columns if "." not in c and df[c].dtype.kind == "f"]
        raise SweepError(f"--field {field}: not a numeric result column; numeric outputs: "
                         f"{', '.join(outputs) or 'none'}")
    missing = [n for n in names if n not in df.columns]
    if missing:
        raise SweepError(f"{sweep_dir}: results have no column for axis {missing[0]!r}")
    idx = np.empty((len(df), len(names)), dtype=int)
    ok_row = np.ones(len(df), bool)
    for j, n in enumerate(names):
        v = df[n].to_numpy(float)
        k = np.abs(v[:, None] - values[j][None, :]).argmin(axis=1)
        close = np.isclose(v, values[j][k], rtol=1e-9, atol=1e-12)
        idx[:, j] = k
        ok_row &= close
    sums = np.zeros(shape)
    counts = np.zeros(shape, int)
    vals = df[field].to_numpy(float)
    stat = df["status"].to_numpy(object)
    for r in np.flatnonzero(ok_row):
        gi = tuple(idx[r])
        if stat[r] == "ok" and np.isfinite(vals[r]):
            sums[gi] += vals[r]
            counts[gi] += 1
            status[gi] = "ok"
        elif status[gi] != "ok":
            status[gi] = stat[r]
    has = counts > 0
    data[has] = sums[has] / counts[has]
    return Volume(names, values, log, data, status, field, col_units.get(field, ""), col_units)


# ----------------------------------------------------------------------------- marching cubes
def parse_level(level: float | str, unit: str, field: str = "field") -> float:
    """``"250 Pa"`` or ``0.25`` -> float in the field's unit (``unit``)."""
    return to_canonical(level, unit or None, f"--level for {field}")


def level_in_range(volume: Volume, level: float | str) -> float:
    """``level`` in the field's unit, checked to lie within the finite data (SweepError)."""
    lvl = parse_level(level, volume.unit, volume.field)
    d, u = volume.data, volume.unit
    if not np.isfinite(d).any():
        raise SweepError(f"no finite {volume.field} values on the grid (all points failed or missing)")
    lo, hi = float(np.nanmin(d)), float(np.nanmax(d))
    if not (lo <= lvl <= hi):
        raise SweepError(
            f"level {lvl:g} {u} of {volume.field} lies outside the data range "
            f"[{lo:g}, {hi:g}] {u} of the sweep; widen the axes or choose another level"
        )
    return lvl


def isosurface(volume: Volume, level: float | str) -> Surface:
    """Marching cubes of ``volume`` at ``level`` (number in the field's unit, or unit string).

    Raises :class:`SweepError` when the level lies outside the finite data or no finite cube
    crosses it.
    """
    if volume.data.ndim != 3:
        raise SweepError(f"an isosurface needs 3 swept axes; this sweep has {volume.data.ndim}")
    lvl = level_in_range(volume, level)
    d, u = volume.data, volume.unit
    finite = np.isfinite(d)
    lo, hi = float(np.nanmin(d)), float(np.nanmax(d))
    shape = d.shape
    if min(shape) < 2:
        raise SweepError(f"an isosurface needs at least 2 points per axis; grid shape {shape}")
    cube_ok = np.ones(tuple(n - 1 for n in shape), bool)
    for di in (0, 1):
        for dj in (0, 1):
            for dk in (0, 1):
                cube_ok &= finite[di:shape[0] - 1 + di, dj:shape[1] - 1 + dj, dk:shape[2] - 1 + dk]
    scale = hi - lo if hi > lo else 1.0
    work = np.where(finite, (d - lvl) / scale, 1.0)
    # skimage's mask[i, j, k] enables the cube whose *upper* corner is (i, j, k)
    mask = np.zeros(shape, bool)
    mask[1:, 1:, 1:] = cube_ok
    from skimage.measure import marching_cubes

    try:
        verts, faces, normals, _ = marching_cubes(work, 0.0, mask=mask, allow_degenerate=False)
    except (RuntimeError, ValueError):
        raise SweepError(
            f"no grid cube with finite corners crosses {volume.field} = {lvl:g} {u} "
            f"(data range [{lo:g}, {hi:g}] {u}, {int((~finite).sum())} NaN points)"
        ) from None
    verts = verts.astype(float)
    # belt and braces: keep only faces inside fully finite cubes
    cube = np.clip(np.floor(verts[faces].mean(axis=1)).astype(int), 0, np.array(shape) - 2)
    keep = cube_ok[cube[:, 0], cube[:, 1], cube[:, 2]]
    faces = faces[keep]
    used = np.unique(faces)
    remap = -np.ones(len(verts), int)
    remap[used] = np.arange(len(used))
    verts, normals, faces = verts[used], normals[used], remap[faces]
    holes = _holes(volume, cube_ok, faces, verts, lvl)
    return Surface(volume.names, volume.log, volume.values, volume.to_physical(verts), verts,
                   faces.astype(np.int64), normals.astype(float), lvl, volume.field, u, holes,
                   dict(volume.units))


def _holes(volume: Volume, cube_ok: np.ndarray, faces: np.ndarray, verts: np.ndarray,
           level: float) -> dict[str, Any]:
    """NaN grid points, and masked cubes that the surface would enter (neighbour of a cube with
    triangles, or finite corners on both sides of the level)."""
    d = volume.data
    shape = d.shape
    nan_idx = np.argwhere(~np.isfinite(d))
    with_tri = np.zeros_like(cube_ok)
    if len(faces):
        c = np.clip(np.floor(verts[faces].mean(axis=1)).astype(int), 0, np.array(shape) - 2)
        with_tri[c[:, 0], c[:, 1], c[:, 2]] = True
    near = np.zeros_like(cube_ok)
    for ax in range(3):
        for s in (-1, 1):
            near |= np.roll(with_tri, s, axis=ax) & _valid_roll(with_tri.shape, ax, s)
    open_cubes = []
    for cidx in np.argwhere(~cube_ok):
        i, j, k = cidx
        corners = d[i:i + 2, j:j + 2, k:k + 2].ravel()
        fin = corners[np.isfinite(corners)]
        straddles = fin.size >= 2 and fin.min() <= level <= fin.max()
        if straddles or near[i, j, k]:
            open_cubes.append(cidx)
    open_cubes = np.array(open_cubes, int).reshape(-1, 3)
    centres = volume.to_physical(open_cubes + 0.5) if len(open_cubes) else np.empty((0, 3))
    return {
        "nan_points": int(len(nan_idx)),
        "nan_index": nan_idx.tolist(),
        "nan_coords": volume.to_physical(nan_idx).tolist() if len(nan_idx) else [],
        "nan_status": [str(volume.status[tuple(i)]) for i in nan_idx],
        "masked_cubes": int((~cube_ok).sum()),
        "open_cubes": int(len(open_cubes)),
        "open_cube_index": open_cubes.tolist(),
        "open_cube_centres": centres.tolist(),
    }


def _valid_roll(shape: tuple[int, ...], ax: int, s: int) -> np.ndarray:
    """Mask excluding the wrapped-around slab of ``np.roll(a, s, axis=ax)``."""
    m = np.ones(shape, bool)
    sl = [slice(None)] * len(shape)
    sl[ax] = 0 if s > 0 else -1
    m[tuple(sl)] = False
    return m


# ----------------------------------------------------------------------------- sampling
MAX_SAMPLES = 5000          # one DPA simulation per sample: more is a mistake, and the thinning is O(n²)
MAX_CANDIDATES = 200_000


def sample_surface(surface: Surface, n: int, seed: int = 0, oversample: int = 60) -> np.ndarray:
    """``(n, 3)`` points spread evenly on ``surface`` (parameter values, axis order ``names``).

    ``oversample·n`` candidates (at most MAX_CANDIDATES) uniform by area, then farthest-point
    thinning, both in normalised coordinates (:meth:`Surface.normalised`). n ≤ MAX_SAMPLES.
    """
    if n < 1:
        raise SweepError("--samples must be at least 1")
    if n > MAX_SAMPLES:
        raise SweepError(f"--samples {n}: at most {MAX_SAMPLES} (each sample is one DPA simulation)")
    if len(surface.faces) == 0:
        raise SweepError("the surface has no triangles to sample")
    rng = np.random.default_rng(seed)
    u = surface.normalised()
    areas = _tri_areas(u, surface.faces)
    if areas.sum() <= 0:
        raise SweepError("the surface has zero area")
    m = min(max(oversample * n, 200), max(MAX_CANDIDATES, n))
    tri = rng.choice(len(areas), size=m, p=areas / areas.sum())
    r1, r2 = rng.random(m), rng.random(m)
    s1 = np.sqrt(r1)
    bary = np.stack([1 - s1, s1 * (1 - r2), s1 * r2], axis=1)
    f = surface.faces[tri]
    cand_u = np.einsum("mk,mkd->md", bary, u[f])
    cand_i = np.einsum("mk,mkd->md", bary, surface.index[f])
    chosen = [int(np.argmin(np.linalg.norm(cand_u - cand_u.mean(axis=0), axis=1)))]
    dist = np.linalg.norm(cand_u - cand_u[chosen[0]], axis=1)
    for _ in range(1, min(n, m)):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(cand_u - cand_u[nxt], axis=1))
    # map through the grid index (exact for log/non-uniform axes within each cell)
    idx = cand_i[chosen]
    pts = np.empty_like(idx)
    for j, v in enumerate(surface.values):
        c = np.log10(v) if surface.log[j] else v
        cj = np.interp(idx[:, j], np.arange(len(v)), c)
        pts[:, j] = 10.0 ** cj if surface.log[j] else cj
    return pts


# ----------------------------------------------------------------------------- files
def _parquet(df, path: Path, units: dict[str, str], meta: dict[str, Any]) -> None:
    import pyarrow as pa

    from cellshell.sweep.store import META_KEY, UNITS_KEY, write_atomic

    t = pa.Table.from_pandas(df, preserve_index=False)
    md = dict(t.schema.metadata or {})
    md[UNITS_KEY] = json.dumps({c: units.get(c, "") for c in df.columns if c in units},
                               ensure_ascii=False).encode()
    md[META_KEY] = json.dumps(meta, default=str).encode()
    write_atomic(t.replace_schema_metadata(md), path)


def write_surface(surface: Surface, samples: np.ndarray | None, samples_path: str | Path,
                  meta: dict[str, Any] | None = None) -> dict[str, Path]:
    """Write ``samples.parquet`` (``samples_path``) and beside it ``surface.npz``,
    ``surface_vertices.parquet``, ``holes.json`` and ``surface.vtu`` (if meshio is installed)."""
    import pandas as pd

    samples_path = Path(samples_path)
    folder = samples_path.parent
    folder.mkdir(parents=True, exist_ok=True)
    meta = {"field": surface.field, "level": surface.level, "unit": surface.unit,
            "axes": surface.names, "log": surface.log, **(meta or {})}
    units = {n: surface.units.get(n, "") for n in surface.names}
    paths: dict[str, Path] = {}
    npz = folder / "surface.npz"
    np.savez(npz, verts=surface.verts, index=surface.index, faces=surface.faces,
             normals=surface.normals, names=np.array(surface.names), log=np.array(surface.log),
             level=surface.level, field=surface.field, unit=surface.unit,
             **{f"axis{j}": v for j, v in enumerate(surface.values)})
    paths["mesh"] = npz
    vdf = pd.DataFrame(surface.verts, columns=surface.names)
    for j, n in enumerate(surface.names):
        vdf[f"index.{j}"] = surface.index[:, j]
    _parquet(vdf, folder / "surface_vertices.parquet", units, meta)
    paths["vertices"] = folder / "surface_vertices.parquet"
    (folder / "holes.json").write_text(json.dumps(surface.holes, indent=1))
    paths["holes"] = folder / "holes.json"
    try:
        import meshio

        meshio.write(folder / "surface.vtu", meshio.Mesh(surface.verts, [("triangle", surface.faces)]))
        paths["vtu"] = folder / "surface.vtu"
    except Exception:  # noqa: BLE001 - optional output
        pass
    if samples is not None:
        sdf = pd.DataFrame(samples, columns=surface.names)
        sdf.insert(0, "sample", np.arange(len(sdf), dtype=np.int64))
        _parquet(sdf, samples_path, units, meta)
        paths["samples"] = samples_path
    return paths


def load_surface(path: str | Path) -> Surface:
    """Read a ``surface.npz`` written by :func:`write_surface` (holes from ``holes.json``)."""
    path = Path(path)
    if path.is_dir():
        path = path / "surface.npz"
    if not path.is_file():
        raise SweepError(f"surface file not found: {path} (run cellshell isosurface first)")
    try:
        z = np.load(path, allow_pickle=False)
        names = [str(s) for s in z["names"]]
    except (OSError, ValueError, KeyError) as e:
        raise SweepError(f"cannot read {path} as a surface.npz of cellshell isosurface "
                         f"({type(e).__name__})") from None
    holes_p = path.with_name("holes.json")
    holes = json.loads(holes_p.read_text()) if holes_p.is_file() else {}
    units = config_api().units()
    return Surface(names, [bool(b) for b in z["log"]], [z[f"axis{j}"] for j in range(len(names))],
                   z["verts"], z["index"], z["faces"], z["normals"], float(z["level"]),
                   str(z["field"]), str(z["unit"]), holes, {n: units.get(n, "") for n in names})
