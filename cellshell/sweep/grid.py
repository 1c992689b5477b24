"""Axis and grid expansion, point keys.

A point is the base experiment config with some dotted keys set; it is named by
``sha1(sorted JSON of its validated canonical config)[:16]`` (signac-style), so the same
parameters always get the same key whatever way they were written (``1e-3`` == ``0.001``,
``"250 Pa"`` == ``0.25`` for a kPa field) and a sweep can be resumed by key.

The ``output`` section (where and how files are written) is left out of the hashed payload:
it does not change the physics.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cellshell.sweep.config import Axis, SweepConfig, SweepError

#: sections of the canonical config that do not enter the point key
UNHASHED_SECTIONS = ("output",)
#: canonical parameters recorded as columns of every result row when present
KEY_PARAMS = (
    "cell.E_c", "cell.t_c", "cell.gamma", "cell.R", "contact.w", "contact.h0",
    "mesh.vertices", "ma.rate", "dpa.rate",
)
#: significant digits kept for floats in keys and axis values (kills linspace round-off)
SIG_DIGITS = 12

# ----------------------------------------------------------------------------- config adapter
@dataclass(frozen=True)
class _Api:
    load: Any
    from_dict: Any
    canonical: Any
    units: Any
    error: type
    apply: Any


def config_api() -> _Api:
    """The functions of :mod:`cellshell.config` the sweep uses (one place to import them)."""
    from cellshell import config as c

    return _Api(load=c.load_config, from_dict=c.config_from_dict, canonical=c.canonical_dict,
                units=c.field_units, error=c.ConfigError, apply=c.apply_overrides)


# ----------------------------------------------------------------------------- helpers
def normalise(obj: Any) -> Any:
    """JSON-ready copy with floats rounded to :data:`SIG_DIGITS` significant digits."""
    if isinstance(obj, dict):
        return {str(k): normalise(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [normalise(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not math.isfinite(x):
            return repr(x)
        x = float(f"{x:.{SIG_DIGITS}g}")
        return 0.0 if x == 0 else x
    return obj


def point_key(canonical: dict[str, Any], repeat: int | None = None) -> str:
    """sha1 of the sorted JSON of ``canonical`` (without :data:`UNHASHED_SECTIONS`), 16 hex."""
    payload = {k: v for k, v in canonical.items() if k not in UNHASHED_SECTIONS}
    payload = normalise(payload)
    if repeat is not None:
        payload = {"config": payload, "repeat": int(repeat)}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def get_dotted(d: dict[str, Any], key: str, default: Any = None) -> Any:
    if key in d:
        return d[key]
    cur: Any = d
    for part in key.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


def set_dotted(d: dict[str, Any], key: str, value: Any) -> None:
    if key in d or ("." in key and all("." in k for k in d) and d):
        d[key] = value  # flat dotted dict
        return
    parts = key.split(".")
    cur = d
    for part in parts[:-1]:
        nxt = cur.get(part)
        if not isinstance(nxt, dict):
            nxt = cur[part] = {}
        cur = nxt
    cur[parts[-1]] = value


def to_canonical(value: Any, unit: str | None, what: str = "value") -> float:
    """A finite number, or a unit string such as ``"250 Pa"``, in ``unit`` (canonical) as a float
    (:func:`cellshell.units.finite_canonical`; :class:`SweepError` naming ``what`` on failure)."""
    from cellshell.units import UnitError, finite_canonical

    if isinstance(value, (np.integer, np.floating)):
        value = float(value)
    try:
        return finite_canonical(value, unit or "")
    except UnitError as e:
        raise SweepError(f"{what}: {e}") from None


def round_sig(x: float) -> float:
    return float(f"{float(x):.{SIG_DIGITS}g}")


def axis_values(axis: Axis, unit: str | None = None, name: str = "axis") -> np.ndarray:
    """The points of one axis, float64 in canonical units (``unit``), rounded to 12 digits."""
    if axis.values is not None:
        vals = [to_canonical(v, unit, f"axes.{name}") for v in axis.values]
    else:
        a = to_canonical(axis.start, unit, f"axes.{name}.start")
        b = to_canonical(axis.stop, unit, f"axes.{name}.stop")
        if axis.spacing == "log":
            if a <= 0 or b <= 0:
                raise SweepError(
                    f"axes.{name}: log spacing needs start and stop > 0 (got {a:g}, {b:g});"
                    " use spacing: linear or explicit values"
                )
            vals = np.geomspace(a, b, axis.num)
        else:
            vals = np.linspace(a, b, axis.num)
    out = np.array([round_sig(v) for v in vals], dtype=float)
    if len(np.unique(out)) != len(out):
        raise SweepError(f"axes.{name}: values are not distinct")
    return out


def axis_is_log(axis: Axis, values: np.ndarray) -> bool:
    """Whether the axis is best handled in log coordinates (declared log, or explicit
    positive values that are geometrically spaced)."""
    if axis.spacing == "log" and axis.values is None:
        return True
    if axis.values is not None and len(values) >= 3 and np.all(values > 0):
        r = values[1:] / values[:-1]
        return bool(np.allclose(r, r[0], rtol=1e-6) and not np.allclose(np.diff(values), values[1] - values[0], rtol=1e-6))
    return False


# ----------------------------------------------------------------------------- points
@dataclass(frozen=True)
class Point:
    """One sweep point. ``config``: canonical config dict (JSON-able); ``coords``: the swept
    values (canonical units); ``grid_index``: position in the grid (``()`` for samples)."""

    index: int
    key: str
    coords: dict[str, float]
    config: dict[str, Any] = field(repr=False)
    grid_index: tuple[int, ...] = ()
    repeat: int = 0


@dataclass
class Grid:
    """The expanded sweep: axis names/values (grid sweeps) and the points, in index order."""

    sweep: SweepConfig
    names: list[str]
    values: list[np.ndarray]
    log: list[bool]
    points: list[Point]
    units: dict[str, str]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.values)


def _override_strings(d: dict[str, Any]) -> list[str]:
    out = []
    for k, v in d.items():
        out.append(f"{k}={v}" if isinstance(v, str) else f"{k}={json.dumps(normalise(v))}")
    return out


def base_canonical(sweep: SweepConfig, overrides: Sequence[str] = ()) -> dict[str, Any]:
    """Canonical dict of the base config with the sweep's ``set`` and CLI ``overrides``."""
    api = config_api()
    base = sweep.base_path
    if base is not None and not base.is_file():
        raise SweepError(f"base config not found: {base}")
    try:
        cfg = api.load(base, [*_override_strings(sweep.set_), *overrides])
        return api.canonical(cfg)
    except api.error as e:
        raise SweepError(str(e).splitlines()[0] if str(e) else type(e).__name__) from None


def make_point(index: int, base: dict[str, Any], coords: dict[str, float], *,
               grid_index: tuple[int, ...] = (), repeat: int = 0, repeats: int = 1) -> Point:
    """Validate ``base`` with ``coords`` set and name the result."""
    api = config_api()
    d = copy.deepcopy(base)
    for k, v in coords.items():
        set_dotted(d, k, v)
    try:
        canonical = api.canonical(api.from_dict(d))
    except api.error as e:
        where = ", ".join(f"{k}={v:g}" for k, v in coords.items())
        raise SweepError(f"point {index} ({where}): {str(e).splitlines()[0]}") from None
    canonical = normalise(canonical)
    key = point_key(canonical, repeat if repeats > 1 else None)
    return Point(index, key, dict(coords), canonical, tuple(grid_index), repeat)


def expand(sweep: SweepConfig, overrides: Sequence[str] = ()) -> Grid:
    """All points of ``sweep`` (grid: C order, last axis fastest, repeats innermost)."""
    units = config_api().units()
    base = base_canonical(sweep, overrides)
    points: list[Point] = []
    if sweep.axes:
        names = list(sweep.axes)
        values = [axis_values(a, units.get(n), n) for n, a in sweep.axes.items()]
        log = [axis_is_log(a, v) for a, v in zip(sweep.axes.values(), values)]
        for gi in itertools.product(*(range(len(v)) for v in values)):
            coords = {n: float(values[j][i]) for j, (n, i) in enumerate(zip(names, gi))}
            for r in range(sweep.repeats):
                points.append(make_point(len(points), base, coords, grid_index=gi, repeat=r,
                                         repeats=sweep.repeats))
    else:
        names, values, log = [], [], []
        samples = read_samples(sweep.samples_path, units)
        for i, row in enumerate(samples):
            for r in range(sweep.repeats):
                points.append(make_point(len(points), base, row, repeat=r, repeats=sweep.repeats))
        names = list(samples[0]) if samples else []
    keys = [p.key for p in points]
    if len(set(keys)) != len(keys):
        raise SweepError("two sweep points have the same canonical config (duplicate axis values?)")
    return Grid(sweep, names, values, log, points, units)


def read_samples(path: Path | None, units: dict[str, str]) -> list[dict[str, float]]:
    """Rows of a samples table (Parquet or CSV): every column with a dotted name is a
    parameter in canonical units; other columns (e.g. ``sample``) are ignored."""
    if path is None or not Path(path).is_file():
        raise SweepError(f"samples file not found: {path}")
    import pandas as pd

    try:
        df = pd.read_csv(path) if str(path).endswith(".csv") else pd.read_parquet(path)
    except (OSError, ValueError) as e:          # empty or corrupt file (pandas/pyarrow errors)
        raise SweepError(f"cannot read samples file {path}: {str(e).splitlines()[0] if str(e) else type(e).__name__}") from None
    cols = [c for c in df.columns if "." in str(c)]
    if not cols or df.empty:
        raise SweepError(f"{path}: no parameter columns (dotted names such as cell.E_c) or no rows")
    return [{c: round_sig(to_canonical(v, units.get(c), c)) for c, v in zip(cols, row)}
            for row in df[cols].itertuples(index=False)]


def parse_shard(text: str | None) -> tuple[int, int] | None:
    """``"K/N"`` (1-based K) -> (K, N); the shard runs points with ``index % N == K - 1``."""
    if not text:
        return None
    try:
        k, n = (int(s) for s in text.split("/"))
    except ValueError:
        raise SweepError(f"--shard {text!r}: expected K/N, e.g. 3/10") from None
    if not (n >= 1 and 1 <= k <= n):
        raise SweepError(f"--shard {text!r}: need 1 <= K <= N")
    return k, n


def select_shard(points: Sequence[Point], shard: tuple[int, int] | None) -> list[Point]:
    if shard is None:
        return list(points)
    k, n = shard
    return [p for p in points if p.index % n == k - 1]
