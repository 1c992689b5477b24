"""Figures from sweep folders (matplotlib, Agg backend; every figure is written as PNG and PDF).

- :func:`plot_surface`: Fig. 4b — the P_c isosurface in (E_c, t_c, γ), the MA grid points, and
  the resampled points coloured by F̄_s = F_s/(π·R̂·w) when a DPA result exists.
- :func:`plot_ma`: slices of the swept field (P_c) over the first two axes at each value of the
  third, with the level contour.
- :func:`plot_compress`: Fig. S5 — held force against strain (mean ± SD over the orientations)
  from a ``compress`` run folder, with the fitted F = c·εⁿ + F_0 and the Hertzian n = 3/2.
- :func:`plot_spread`: Fig. S6 — flatness r_max/R against R²w/(2k_b) from a ``spread`` sweep,
  with the ideal-vesicle threshold (1 in the paper's k_b; √3/2 in the hinges' κ).
"""

from __future__ import annotations

from pathlib import Path
import numpy as np

from cellshell.sweep.config import SweepError

_LABELS = {"cell.E_c": "E_c", "cell.t_c": "t_c", "cell.gamma": "γ", "contact.w": "w", "P_c": "P_c",
           "F_s_norm": "F̄_s = F_s/(πR̂w)", "F_s": "F_s"}


def _pretty_unit(unit: str) -> str:
    try:
        from cellshell.units import pretty_unit

        return pretty_unit(unit)
    except ImportError:  # pragma: no cover
        return unit


def label(name: str, unit: str = "") -> str:
    """Axis label ``"E_c (kPa)"`` for a dotted key or output column."""
    base = _LABELS.get(name, name.split(".")[-1])
    return f"{base} ({_pretty_unit(unit)})" if unit else base


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, stem: Path) -> list[Path]:
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in ("png", "pdf"):
        p = stem.with_suffix(f".{ext}")
        fig.savefig(p, dpi=150, bbox_inches="tight")
        paths.append(p)
    _pyplot().close(fig)
    return paths


def _dpa_results(dpa_dir: Path | None, names: list[str]):
    """DataFrame of a DPA sweep folder (ok rows with F_s_norm), or None."""
    if dpa_dir is None or not Path(dpa_dir).is_dir():
        return None
    from cellshell.sweep.store import read_results

    df, _ = read_results(dpa_dir)
    if df.empty or "F_s_norm" not in df.columns or not all(n in df.columns for n in names):
        return None
    return df


def _check_dpa_on_samples(dpa, samples_p: Path, names: list[str], dpa_dir: Path) -> None:
    """The DPA points must be samples of this surface (SweepError otherwise): an isosurface
    redone at another level or seed leaves the old DPA folder behind, whose points lie elsewhere."""
    import pandas as pd

    s = pd.read_parquet(samples_p)[names].to_numpy(float)
    d = dpa[names].to_numpy(float)
    scale = np.maximum(np.abs(s).max(axis=0), 1e-300)
    dist = np.abs(d[:, None, :] - s[None, :, :]) / scale
    foreign = int((dist.max(axis=2).min(axis=1) > 1e-9).sum())
    if foreign:
        raise SweepError(f"{dpa_dir}: {foreign} of its {len(d)} DPA points are not samples of {samples_p} "
                         "(the isosurface was made again?): run cellshell dpa on these samples into another --out")


def plot_surface(sweep_dir: str | Path, surface: str | Path | None = None, dpa_dir: str | Path | None = None,
                 out: str | Path | None = None) -> list[Path]:
    """Fig. 4b from a grid sweep folder; returns the PNG and PDF paths.

    ``surface``: ``surface.npz`` (default ``DIR/surface/surface.npz``); ``dpa_dir``: DPA sweep at
    the samples (default ``DIR/surface/dpa`` if present). Log axes are drawn in log10.
    """
    from cellshell.surface import load_surface, load_volume

    sweep_dir = Path(sweep_dir)
    surf = load_surface(surface or sweep_dir / "surface" / "surface.npz")
    if len(surf.names) != 3:
        raise SweepError("plot surface needs a 3-axis sweep")
    vol = load_volume(sweep_dir, surf.field)
    samples_p = Path(surface).parent / "samples.parquet" if surface else sweep_dir / "surface" / "samples.parquet"
    if dpa_dir is not None and not Path(dpa_dir).is_dir():
        raise SweepError(f"--dpa {dpa_dir}: no such DPA sweep folder")
    dpa_dir = Path(dpa_dir) if dpa_dir else samples_p.parent / "dpa"
    plt = _pyplot()
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401 - registers the 3d projection

    def tr(j: int, x: np.ndarray) -> np.ndarray:
        return np.log10(x) if surf.log[j] else x

    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    V = surf.verts
    ax.plot_trisurf(tr(0, V[:, 0]), tr(1, V[:, 1]), tr(2, V[:, 2]), triangles=surf.faces,
                    color="lightsteelblue", alpha=0.35, linewidth=0.1, edgecolor="grey")
    G = np.meshgrid(*vol.values, indexing="ij")
    ok = np.isfinite(vol.data)
    ax.scatter(tr(0, G[0][ok]), tr(1, G[1][ok]), tr(2, G[2][ok]), s=2, c="0.6", depthshade=False,
               label="MA grid")
    if (~ok).any():
        ax.scatter(tr(0, G[0][~ok]), tr(1, G[1][~ok]), tr(2, G[2][~ok]), s=12, marker="x", c="red",
                   depthshade=False, label="no P_c (failed/not reached)")
    dpa = _dpa_results(dpa_dir, surf.names)
    if dpa is not None and samples_p.is_file():
        _check_dpa_on_samples(dpa, samples_p, surf.names, dpa_dir)
    if dpa is not None:
        d = dpa[dpa["status"] == "ok"]
        sc = ax.scatter(tr(0, d[surf.names[0]].to_numpy()), tr(1, d[surf.names[1]].to_numpy()),
                        tr(2, d[surf.names[2]].to_numpy()), c=d["F_s_norm"], cmap="viridis", s=30,
                        depthshade=False, label="DPA samples")
        fig.colorbar(sc, ax=ax, shrink=0.6, pad=0.1, label=label("F_s_norm"))
    elif samples_p.is_file():
        import pandas as pd

        s = pd.read_parquet(samples_p)
        ax.scatter(tr(0, s[surf.names[0]].to_numpy()), tr(1, s[surf.names[1]].to_numpy()),
                   tr(2, s[surf.names[2]].to_numpy()), c="tab:orange", s=20, depthshade=False,
                   label="samples")
    for j, setter in enumerate((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel)):
        text = label(surf.names[j], surf.units.get(surf.names[j], ""))
        setter(f"log10 {text}" if surf.log[j] else text)
    ax.set_title(f"{label(surf.field)} = {surf.level:g} {_pretty_unit(surf.unit)}")
    ax.legend(loc="upper left", fontsize=8)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "surface")


def plot_ma(sweep_dir: str | Path, level: float | str | None = "250 Pa", field: str = "P_c",
            out: str | Path | None = None, max_panels: int = 6) -> list[Path]:
    """Image slices of ``field`` over axes 0 and 1 at (up to ``max_panels``) values of axis 2,
    with the ``level`` contour; for a 1- or 2-axis sweep, curves of the field vs axis 0."""
    from cellshell.surface import level_in_range, load_volume

    sweep_dir = Path(sweep_dir)
    vol = load_volume(sweep_dir, field)
    plt = _pyplot()
    lvl = None if level is None else level_in_range(vol, level)
    fu = vol.unit
    names, vals, d = vol.names, vol.values, vol.data
    if d.ndim != 3:
        fig, ax = plt.subplots(figsize=(5, 4))
        x = vals[0]
        if d.ndim == 1:
            ax.plot(x, d, "o-")
        else:
            for k, v in enumerate(vals[1]):
                ax.plot(x, d[:, k], "o-", label=f"{label(names[1])} = {v:g}")
            ax.legend(fontsize=7)
        if lvl is not None:
            ax.axhline(lvl, color="k", ls="--", lw=1)
        ax.set_xlabel(label(names[0], vol.units.get(names[0], "")))
        ax.set_ylabel(label(field, fu))
        if vol.log[0]:
            ax.set_xscale("log")
        return _save(fig, Path(out) if out else sweep_dir / "plots" / "ma_slices")
    n3 = len(vals[2])
    ks = np.unique(np.linspace(0, n3 - 1, min(max_panels, n3)).round().astype(int))
    ncol = min(3, len(ks))
    nrow = int(np.ceil(len(ks) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.6 * nrow), squeeze=False,
                             sharex=True, sharey=True)
    vmin, vmax = (np.nanmin(d), np.nanmax(d)) if np.isfinite(d).any() else (0, 1)
    im = None
    for a, k in zip(axes.flat, ks):
        sl = d[:, :, k]
        im = a.pcolormesh(vals[0], vals[1], sl.T, shading="nearest", vmin=vmin, vmax=vmax, cmap="magma")
        fin = np.isfinite(sl)
        if lvl is not None and fin.sum() >= 4 and np.nanmin(sl) < lvl < np.nanmax(sl):
            a.contour(vals[0], vals[1], np.ma.masked_invalid(sl).T, levels=[lvl], colors="cyan", linewidths=1.5)
        if (~fin).any():
            X, Y = np.meshgrid(vals[0], vals[1], indexing="ij")
            a.plot(X[~fin], Y[~fin], "x", color="red", ms=5)
        a.set_title(f"{label(names[2])} = {vals[2][k]:.3g} {_pretty_unit(vol.units.get(names[2], ''))}", fontsize=9)
        if vol.log[0]:
            a.set_xscale("log")
        if vol.log[1]:
            a.set_yscale("log")
        a.set_xlim(vals[0].min(), vals[0].max())       # the grid, not the cells' half-widths past it
        a.set_ylim(vals[1].min(), vals[1].max())
    for a in axes.flat[len(ks):]:
        a.set_visible(False)
    for a in axes[-1]:
        a.set_xlabel(label(names[0], vol.units.get(names[0], "")))
    for a in axes[:, 0]:
        a.set_ylabel(label(names[1], vol.units.get(names[1], "")))
    cb = fig.colorbar(im, ax=axes, shrink=0.8)
    cb.set_label(label(field, fu))
    if lvl is not None:
        fig.suptitle(f"{label(field)} on the sweep grid; contour {lvl:g} {_pretty_unit(fu)}")
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "ma_slices")


def plot_compress(run_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S5 from ``run_dir/equilibria.parquet`` (``cellshell run compress``)."""
    import pandas as pd

    from cellshell.experiments.compress import fit_power_law

    run_dir = Path(run_dir)
    path = run_dir / "equilibria.parquet"
    if not path.is_file():
        raise SweepError(f"{path} not found: expected the folder of a 'cellshell run compress'")
    df = pd.read_parquet(path)
    df = df[df.steady]
    if df.empty:
        raise SweepError(f"{path}: no force reached equilibrium")
    g = df.groupby("F").strain
    F = np.array(sorted(g.groups))
    e, sd = g.mean().loc[F].to_numpy(), g.std(ddof=1).fillna(0.0).loc[F].to_numpy()
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.errorbar(e, F, xerr=sd, fmt="o", color="k", capsize=3, label=f"{df.rotation.nunique()} orientations")
    n, c, F0 = fit_power_law(F, e)
    if np.isfinite(n):
        es = np.linspace(max(e.min(), 1e-6), e.max(), 100)
        ax.plot(es, c * es**n + F0, "-", color="C0", label=f"fit F = cε^n + F_0, n = {n:.2f}")
        m = F >= 0
        c32 = np.linalg.lstsq(np.column_stack([e[m] ** 1.5, np.ones(m.sum())]), F[m], rcond=None)[0]
        ax.plot(es, c32[0] * es**1.5 + c32[1], "--", color="C1", label="Hertz, n = 3/2")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("strain ε = (2R − Δz)/(2R)")
    ax.set_ylabel("plate force F (nN)")
    ax.legend(fontsize=8)
    return _save(fig, Path(out) if out else run_dir / "plots" / "compress")


def plot_spread(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S6 from a ``spread`` sweep folder: flatness against R²w/(2k_b) per point."""
    import json

    from cellshell.mechanics.bending import bending_rigidity
    from cellshell.sweep.store import read_results

    sweep_dir = Path(sweep_dir)
    df, _ = read_results(sweep_dir)
    df = df[df.status == "ok"] if "status" in df else df
    if df.empty or "flatness" not in df:
        raise SweepError(f"{sweep_dir}: no finished spread point with a flatness")
    q = []
    for cj in df.config_json:
        c = json.loads(cj)
        k_b = bending_rigidity(c["cell"]["E_c"], c["cell"]["t_c"], c["cell"]["nu_c"])
        q.append(c["cell"]["R"] ** 2 * c["spread"]["w"] / (2.0 * k_b))
    q = np.asarray(q)
    order = np.argsort(q)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(q[order], df.flatness.to_numpy()[order], "o-", color="k")
    ax.axvline(1.0, color="C1", ls="--", lw=1, label="R²w/(2k_b) = 1 (paper)")
    ax.axvline(np.sqrt(3) / 2, color="C0", ls=":", lw=1, label="R²w/(2κ) = 1, κ = (√3/2)k_b")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("R²w/(2k_b)")
    ax.set_ylabel("flatness r_max/R")
    ax.legend(fontsize=8)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "spread_flatness")


__all__ = ["plot_surface", "plot_ma", "plot_compress", "plot_spread", "label"]
