"""Figures from sweep folders (matplotlib, Agg backend; every figure is written as PNG and PDF).

- :func:`plot_surface`: Fig. 4b — the P_c isosurface in (E_c, t_c, γ), the MA grid points, and
  the resampled points coloured by F̄_s = F_s/(π·R̂·w) when a DPA result exists.
- :func:`plot_ma`: slices of the swept field (P_c) over the first two axes at each value of the
  third, with the level contour.
- :func:`plot_compress`: Fig. S5 — held force against strain (mean ± SD over the orientations)
  from a ``compress`` run folder, with the fitted F = c·εⁿ + F_0 and the Hertzian n = 3/2.
- :func:`plot_spread`: Fig. S6 — flatness r_max/R against R²w/(2k_b) from a ``spread`` sweep,
  with the ideal-vesicle threshold (1 in the paper's k_b; √3/2 in the hinges' κ).
- :func:`plot_spread_K`: Fig. S7 — ½K·ΔV²/V* ÷ w·A_c and ΔV/V* against K (``sweep_spread_K``).
- :func:`plot_spread_mesh`: Fig. S8 — R_c relative to the finest mesh against N_v
  (``sweep_spread_mesh``).
- :func:`plot_interfacial`: Fig. S9 / Table S5 — A_c/(4πR²) against w_cc/γ per γ_cc/γ with the
  fitted plane of :func:`cellshell.fits.interfacial_fit` (``sweep_adhere_gamma_cc``).
- :func:`plot_tweezers`: Fig. 5b — E_app (Eq. 3) and the bead contact radius a_c against R from a
  ``tweezers`` sweep over ``cell.R``.
- :func:`plot_dpa_kappa`: Fig. 3 — F̄_s = F_s/(πR̂w) against κ = t_c·√(E_c/(R̂w)) with the BWdG,
  JKR, DMT, Maugis–Dugdale and shell (Eq. 1) references (``sweep_dpa_fig3``).
- :func:`plot_dpa_w`: Fig. 4a — F_s and F̄_s against w with πR̂w, 1.5πR̂w, 2πR̂w and the
  Maugis–Dugdale pull-off (``sweep_dpa_w``).
- :func:`plot_dpa_contact`: Fig. 6 — ψ = R_c/R and ψ' = R_c/R_a against F/(πR̂w) with the DMT,
  JKR and BWdG guide lines, from one configuration-B run folder (``dpa_fig6``).
- :func:`plot_dpa_S4`: Fig. S4 — R_c³ against F per γ with the equivalent JKR modulus (Eq. 5 at
  F = 0), from a sweep of configuration-B runs (``sweep_dpa_figS4``; the per-point tables in
  ``DIR/tables/<key>/contact_radius.parquet``).

The ``*_data`` functions return the numbers each of the last eight draws (one row per point,
per swept value or per held force), read from the sweep folder's parts (or the run folder);
γ, R, w, … come from each point's config.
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

    from cellshell.experiments.compress import fit_indentation_law, fit_power_law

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
    n_i, c_i, e0 = fit_indentation_law(F, e)
    if np.isfinite(n_i):
        es = np.linspace(e0, e.max(), 100)
        ax.plot(es, c_i * (es - e0) ** n_i, "-.", color="C2",
                label=f"fit F = c(ε − ε_0)^n, n = {n_i:.2f}, ε_0 = {e0:.3f}")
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




# --------------------------------------------------------------------------------------------
# Figs. S7–S9, 3, 4a and 5b from sweep folders
# --------------------------------------------------------------------------------------------

#: the paper's numbers drawn as references (Table S5; Fig. 5b and its text)
PAPER_TABLE_S5 = {"a0": (0.0004, 0.001), "a1": (0.0275, 0.001), "a2": (0.345, 0.005)}
TWEEZERS_EXPERIMENT_PA = (600.0, 140.0)     # E_app of mature adhesions, mean ± SD (Pa)
TWEEZERS_PAPER = (7.0, 688.4)               # (R µm, E_app Pa) of the paper's simulation
TWEEZERS_A_C = 1.59                         # µm, the observed bead contact radius
CHU_MEAN_FS_NORM = 1.75                     # Fig. 4a text: mean F̄_s of the DPA data of Chu et al.
#: F̄_s of the BWdG, JKR and DMT limits with their line style and colour
_LIMITS = ((1.0, "BWdG", ":", "0.35"), (1.5, "JKR", "--", "C1"), (2.0, "DMT", "--", "C2"))


def _sweep_rows(sweep_dir: Path, experiment: str, command: str, config: str,
                need: tuple[str, ...]):
    """(ok rows with finite ``need`` columns, units) of a sweep folder of ``experiment``;
    :class:`SweepError` naming what ``plot COMMAND`` expects otherwise."""
    import pandas as pd

    from cellshell.sweep.store import read_results

    hint = f"plot {command} reads a '{experiment}' sweep folder ({config})"
    if not (sweep_dir / "parts").is_dir():
        raise SweepError(f"{sweep_dir}: not a sweep folder (no parts/); {hint}")
    df, units = read_results(sweep_dir)
    if df.empty:
        raise SweepError(f"{sweep_dir}: no point has finished yet; {hint}")
    kinds = sorted({str(k) for k in df["experiment"].dropna()})
    if kinds != [experiment]:
        raise SweepError(f"{sweep_dir}: a sweep of {', '.join(map(repr, kinds)) or 'no experiment'}; {hint}")
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise SweepError(f"{sweep_dir}: no column {', '.join(missing)}; {hint}")
    total = len(df)
    df = df[df["status"] == "ok"].copy()
    for c in need:
        df[c] = pd.to_numeric(df[c], errors="coerce")
    df = df[np.isfinite(df[list(need)].to_numpy(float)).all(axis=1)]
    if df.empty:
        raise SweepError(f"{sweep_dir}: no point ended 'ok' with {', '.join(need)}; {hint}")
    df = df.reset_index(drop=True)
    df.attrs.update(total=total, left_out=total - len(df))
    return df, units


def _footnote(fig, attrs: dict) -> None:
    """'k of n points left out' under the figure when some parts did not end ok with a value."""
    if attrs.get("left_out"):
        fig.text(0.01, -0.01, f"{attrs['left_out']} of {attrs['total']} points left out (status not ok "
                 "or no value)", fontsize=7, color="C3", ha="left", va="top")     # below: saved "tight"


def _from_config(df, *keys: str, default: float = np.nan) -> dict[str, np.ndarray]:
    """Canonical values of dotted ``keys`` from each row's ``config_json`` (NaN where null)."""
    import json

    out: dict[str, list] = {k: [] for k in keys}
    for cj in df["config_json"]:
        c = json.loads(cj)
        for k in keys:
            v = c
            for part in k.split("."):
                v = v.get(part) if isinstance(v, dict) else None
            out[k].append(default if v is None else v)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def _by_value(x: np.ndarray, ys: dict[str, np.ndarray]):
    """One row per distinct x (sorted): x, n, and mean and SD (ddof 1; 0 for one point) of each y."""
    import pandas as pd

    d = pd.DataFrame({"x": x, **ys}).groupby("x")
    out = pd.DataFrame({"x": np.asarray(sorted(d.groups), float)})
    out["n"] = d.size().to_numpy()
    for k in ys:
        out[k] = d[k].mean().to_numpy()
        out[f"{k}_sd"] = d[k].std(ddof=1).fillna(0.0).to_numpy()
    return out


def _one(values: np.ndarray) -> float | None:
    """The common value of ``values`` (relative tolerance 1e-9), or None if they differ."""
    v = np.asarray(values, float)
    return float(v[0]) if len(v) and np.allclose(v, v[0], rtol=1e-9, atol=0.0) else None


def _factor(units: dict[str, str], column: str, target: str, assumed: str) -> float:
    """Factor that takes ``column`` (unit from the folder's metadata, else ``assumed``) to ``target``."""
    from cellshell.units import UnitError, to_canonical

    unit = units.get(column) or assumed
    try:
        return to_canonical(f"1 {unit}", target)
    except UnitError as e:
        raise SweepError(f"column {column} is in {unit!r}, not convertible to {target}: {e}") from None


def spread_K_data(sweep_dir: str | Path):
    """Fig. S7 numbers: per K (kPa), the mean and SD of energy_ratio = ½K·ΔV²/V* ÷ w·A_c and of
    volume_change = ΔV/V* over the points (columns K, n, energy_ratio, energy_ratio_sd,
    volume_change, volume_change_sd)."""
    sweep_dir = Path(sweep_dir)
    df, units = _sweep_rows(sweep_dir, "spread", "spread-K", "configs/sweep_spread_K.yaml",
                            ("cell.K", "energy_ratio", "volume_change"))
    k = _factor(units, "cell.K", "kPa", "kPa")
    out = _by_value(df["cell.K"].to_numpy(float) * k, {"energy_ratio": df["energy_ratio"].to_numpy(float),
                                                       "volume_change": df["volume_change"].to_numpy(float)})
    out = out.rename(columns={"x": "K"})
    out.attrs.update(df.attrs)
    return out


def plot_spread_K(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S7 from a ``spread`` sweep over ``cell.K``: the hydrostatic-to-adhesion energy ratio
    ½K·ΔV²/V* ÷ w·A_c (black, left) and ΔV/V* (blue, right) against K (log axis)."""
    sweep_dir = Path(sweep_dir)
    d = spread_K_data(sweep_dir)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.errorbar(d.K, d.energy_ratio, yerr=d.energy_ratio_sd, fmt="o-", color="k", capsize=3)
    ax.set_xscale("log")
    if (d.energy_ratio > 0).all():
        ax.set_yscale("log")
    ax.set_xlabel("bulk modulus K (kPa)")
    ax.set_ylabel("½K·ΔV²/V* ÷ w·A_c")
    ax2 = ax.twinx()
    ax2.errorbar(d.K, d.volume_change, yerr=d.volume_change_sd, fmt="s--", color="C0", capsize=3)
    ax2.set_ylabel("ΔV/V*", color="C0")
    ax2.tick_params(axis="y", colors="C0")
    ax.set_title("Fig. S7: hydrostatic against adhesion energy", fontsize=10)
    _footnote(fig, d.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "spread_K")


def spread_mesh_data(sweep_dir: str | Path):
    """Fig. S8 numbers: per N_v, the mean and SD of R_c (µm) and R_c_rel = R_c/R_c,ref with
    R_c,ref the mean R_c at the largest N_v that finished (the paper: 40962 vertices); columns
    N_v, n, R_c, R_c_sd, R_c_rel, R_c_rel_sd (and the same for the apparent R_c_app where the
    sweep has it), and the reference N_v in ``attrs["N_ref"]``."""
    sweep_dir = Path(sweep_dir)
    df, units = _sweep_rows(sweep_dir, "spread", "spread-mesh", "configs/sweep_spread_mesh.yaml",
                            ("mesh.vertices", "R_c"))
    k = _factor(units, "R_c", "um", "um")
    ys = {"R_c": df["R_c"].to_numpy(float) * k}
    if "R_c_app" in df:
        ys["R_c_app"] = df["R_c_app"].to_numpy(float) * _factor(units, "R_c_app", "um", "um")
    out = _by_value(df["mesh.vertices"].to_numpy(float), ys)
    if len(out) < 2:
        raise SweepError(f"{sweep_dir}: finished points at one mesh size only (N_v = {out.x[0]:.0f}); "
                         "plot spread-mesh reads a sweep over mesh.vertices (configs/sweep_spread_mesh.yaml)")
    ref = float(out.R_c.iloc[-1])
    if not ref > 0:
        raise SweepError(f"{sweep_dir}: R_c = {ref:g} µm at the finest mesh (N_v = {out.x.iloc[-1]:.0f}); "
                         "nothing to divide by")
    out["R_c_rel"] = out.R_c / ref
    out["R_c_rel_sd"] = out.R_c_sd / ref
    if "R_c_app" in out:
        out["R_c_app_rel"] = out.R_c_app / out.R_c_app.iloc[-1]
        out["R_c_app_rel_sd"] = out.R_c_app_sd / out.R_c_app.iloc[-1]
    out = out.rename(columns={"x": "N_v"})
    out["N_v"] = out.N_v.astype(int)
    out.attrs.update(df.attrs)
    out.attrs["N_ref"] = int(out.N_v.iloc[-1])
    return out


def plot_spread_mesh(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S8 from a ``spread`` sweep over ``mesh.vertices``: R_c/R_c,ref against N_v (log axis),
    with the line at 1, a ±5 % band, and the paper's meshes (2562 and 10242 vertices) marked."""
    sweep_dir = Path(sweep_dir)
    d = spread_mesh_data(sweep_dir)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.axhspan(0.95, 1.05, color="0.85", label="±5 %")
    ax.axhline(1.0, color="k", lw=0.8)
    for n in (2562, 10242):
        ax.axvline(n, color="C1", ls=":", lw=1)
    ax.errorbar(d.N_v, d.R_c_rel, yerr=d.R_c_rel_sd, fmt="o-", color="k", capsize=3,
                label="R_c (nodes in contact)")
    if "R_c_app_rel" in d and np.isfinite(d.R_c_app_rel).all():
        ax.errorbar(d.N_v, d.R_c_app_rel, yerr=d.R_c_app_rel_sd, fmt="s--", color="C0", capsize=3,
                    label="R_c_app (apparent contact line)")
    ax.plot([], [], color="C1", ls=":", label="meshes of the paper (2562, 10242)")
    ax.set_xscale("log")
    ax.set_xlabel("N_v (vertices; 2N_v − 4 triangles)")
    ax.set_ylabel(f"R_c / R_c(N_v = {d.attrs['N_ref']})")
    ax.set_title(f"Fig. S8: R_c(N_v = {d.attrs['N_ref']}) = {d.R_c.iloc[-1]:.3g} µm", fontsize=10)
    ax.legend(fontsize=8)
    _footnote(fig, d.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "spread_mesh")


def interfacial_data(sweep_dir: str | Path):
    """Fig. S9 / Table S5 numbers: (rows, fit). ``rows``: per point w_cc = contact.w and γ_cc
    (nN/µm), γ = cell.gamma and R = cell.R from the point's config, A_c (µm²),
    x = w_cc/γ, g = γ_cc/γ, y = A_c/(4πR²). ``fit``: :func:`cellshell.fits.interfacial_fit`
    (a0, a1, a2, their SEs, n) of y = a0 + a1·g + a2·x; with γ or R differing between points
    each row is normalised by its own (the fit sees the same x, g, y)."""
    import pandas as pd

    from cellshell.fits import interfacial_fit

    sweep_dir = Path(sweep_dir)
    df, units = _sweep_rows(sweep_dir, "adhere", "interfacial", "configs/sweep_adhere_gamma_cc.yaml",
                            ("contact.w", "contact.gamma_cc", "A_c"))
    c = _from_config(df, "cell.gamma", "cell.R")
    gamma, R = c["cell.gamma"], c["cell.R"]
    if not ((gamma > 0).all() and (R > 0).all()):
        raise SweepError(f"{sweep_dir}: cell.gamma must be > 0 at every point (A_c/(4πR²) is fitted "
                         "against w_cc/γ and γ_cc/γ)")
    w = df["contact.w"].to_numpy(float) * _factor(units, "contact.w", "nN/um", "nN/um")
    g_cc = df["contact.gamma_cc"].to_numpy(float) * _factor(units, "contact.gamma_cc", "nN/um", "nN/um")
    A = df["A_c"].to_numpy(float) * _factor(units, "A_c", "um^2", "um^2")
    rows = pd.DataFrame({"w_cc": w, "gamma_cc": g_cc, "gamma": gamma, "R": R, "A_c": A,
                         "x": w / gamma, "g": g_cc / gamma, "y": A / (4.0 * np.pi * R * R)})
    rows.attrs.update(df.attrs)
    g0, R0 = float(gamma[0]), float(R[0])
    table = pd.DataFrame({"A_c": A * (R0 / R) ** 2, "contact.w": w * g0 / gamma,
                          "contact.gamma_cc": g_cc * g0 / gamma})
    try:
        fit = interfacial_fit(table, g0, R0)
    except ValueError as e:
        raise SweepError(f"{sweep_dir}: {len(table)} finished points: {e}") from None
    return rows, fit


def plot_interfacial(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S9 / Table S5 from an ``adhere`` grid over ``contact.w`` and ``contact.gamma_cc``:
    A_c/(4πR²) against w_cc/γ, one line per γ_cc/γ, the fitted plane a0 + a1·γ_cc/γ + a2·w_cc/γ
    dashed, one face of the liquid doublet (truncated spheres, cos θ = 1 − w/(2γ)) dotted, and
    the fit ± SE beside the paper's Table S5."""
    sweep_dir = Path(sweep_dir)
    rows, fit = interfacial_data(sweep_dir)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.2, 4.6))
    gs = np.unique(rows.g.round(12))
    cmap = plt.get_cmap("viridis")
    xs = np.linspace(0.0, rows.x.max() * 1.05, 50)
    for j, g in enumerate(gs):
        col = cmap(j / max(len(gs) - 1, 1))
        r = rows[np.isclose(rows.g, g, rtol=1e-9)].sort_values("x")
        ax.plot(r.x, r.y, "o-", color=col, ms=4, label=f"γ_cc/γ = {g:.3g}")
        ax.plot(xs, fit["a0"] + fit["a1"] * g + fit["a2"] * xs, "--", color=col, lw=0.9)
    ax.plot([], [], "--", color="0.4", lw=0.9, label="fitted plane")
    gamma, R = _one(rows.gamma), _one(rows.R)
    if gamma is not None and R is not None:        # one face of a liquid doublet, γ_cc = γ
        from cellshell.theory import R_c_truncated_spheres
        xl = xs[(xs > 0) & (xs < 2.0)]
        yl = [np.pi * R_c_truncated_spheres(R, x * gamma, gamma) ** 2 / (4 * np.pi * R * R) for x in xl]
        ax.plot(xl, yl, ":", color="0.3", lw=1.2, label="liquid doublet, γ_cc = γ\n(Young–Dupré)")
    ax.set_xlabel("w_cc/γ")
    ax.set_ylabel("A_c/(4πR²)")
    where = (f"γ = {gamma:g} nN/µm" if gamma is not None else "γ of each point") + ", " + \
        (f"R = {R:g} µm" if R is not None else "R of each point")
    ax.set_title(f"Fig. S9: A_c/(4πR²) ≈ a0 + a1·γ_cc/γ + a2·w_cc/γ ({where})", fontsize=9)
    p = PAPER_TABLE_S5
    text = (f"fit, {fit['n']} points:\n"
            + "\n".join(f"a{k} = {fit[f'a{k}']:.4f} ± {fit[f'a{k}_se']:.4f}" for k in range(3))
            + "\npaper (Table S5):\n"
            + "\n".join(f"a{k} = {p[f'a{k}'][0]:g} ± {p[f'a{k}'][1]:g}" for k in range(3)))
    ax.text(1.03, 0.02, text, transform=ax.transAxes, fontsize=8, va="bottom", family="monospace")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    _footnote(fig, rows.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "interfacial")


def tweezers_data(sweep_dir: str | Path):
    """Fig. 5b numbers per point, sorted by R: R (µm), E_app and E_app_sd (Pa; SD over the
    mesh rotations), a_c (µm), a_c_sd (µm, NaN if not recorded), w_cb (nN/µm, NaN if not
    recorded). The folder's columns are read in their recorded units (kPa, µm, nN/µm assumed)."""
    import pandas as pd

    sweep_dir = Path(sweep_dir)
    df, units = _sweep_rows(sweep_dir, "tweezers", "tweezers", "configs/sweep_tweezers_R.yaml",
                            ("cell.R", "E_app", "a_c"))
    kE = _factor(units, "E_app", "Pa", "kPa")
    ka = _factor(units, "a_c", "um", "um")

    def opt(col: str, target: str, assumed: str) -> np.ndarray:
        """An optional column in ``target`` units (NaN where missing)."""
        if col not in df.columns:
            return np.full(len(df), np.nan)
        return pd.to_numeric(df[col], errors="coerce").to_numpy(float) * _factor(units, col, target, assumed)

    out = pd.DataFrame({
        "R": df["cell.R"].to_numpy(float) * _factor(units, "cell.R", "um", "um"),
        "E_app": df["E_app"].to_numpy(float) * kE,
        "E_app_sd": opt("E_app_sd", "Pa", "kPa"),
        "a_c": df["a_c"].to_numpy(float) * ka,
        "a_c_sd": opt("a_c_sd", "um", "um"),
        "w_cb": opt("w_cb", "nN/um", "nN/um"),
    })
    out = out.sort_values("R").reset_index(drop=True)
    out.attrs.update(df.attrs)
    return out


def plot_tweezers(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. 5b from a ``tweezers`` sweep over ``cell.R``: E_app = 3F_app/(8a_c·x_c) (Eq. 3, Pa,
    error bars: SD over mesh rotations) against R with the experiment's 600 ± 140 Pa band and the
    paper's 688 Pa at R = 7 µm; right panel: a_c against R with the observed 1.59 µm dotted."""
    sweep_dir = Path(sweep_dir)
    d = tweezers_data(sweep_dir)
    plt = _pyplot()
    fig, (ax, axa) = plt.subplots(1, 2, figsize=(9, 3.8), gridspec_kw={"width_ratios": [1.6, 1]})
    m, s = TWEEZERS_EXPERIMENT_PA
    ax.axhspan(m - s, m + s, color="C1", alpha=0.2, label=f"experiment {m:g} ± {s:g} Pa (mature adhesion)")
    ax.axhline(m, color="C1", lw=0.8)
    yerr = np.nan_to_num(d.E_app_sd.to_numpy(), nan=0.0)
    ax.errorbar(d.R, d.E_app, yerr=yerr, fmt="o-", color="k", capsize=3, label="simulation (SD over rotations)")
    ax.plot(*TWEEZERS_PAPER, "*", color="C3", ms=12, label=f"paper: {TWEEZERS_PAPER[1]:g} Pa at R = "
            f"{TWEEZERS_PAPER[0]:g} µm")
    ax.set_xlabel("cell radius R (µm)")
    ax.set_ylabel("E_app (Pa)")
    ax.set_title("Fig. 5b: E_app = 3F_app/(8a_c x_c) (Eq. 3)", fontsize=10)
    ax.legend(fontsize=7)
    aerr = np.nan_to_num(d.a_c_sd.to_numpy(), nan=0.0)
    axa.errorbar(d.R, d.a_c, yerr=aerr, fmt="o-", color="k", capsize=3)
    axa.axhline(TWEEZERS_A_C, color="C0", ls=":", label=f"observed a_c = {TWEEZERS_A_C:g} µm")
    axa.set_xlabel("cell radius R (µm)")
    axa.set_ylabel("bead contact radius a_c (µm)")
    w = d.w_cb.dropna()
    if len(w):
        one = _one(w.to_numpy())
        axa.set_title(f"w_cb = {one:.3g} nN/µm" if one is not None else
                      f"w_cb = {w.min():.3g} … {w.max():.3g} nN/µm", fontsize=9)
    axa.legend(fontsize=7)
    fig.tight_layout()
    _footnote(fig, d.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "tweezers")


def dpa_data(sweep_dir: str | Path, command: str = "dpa-kappa", config: str = "configs/sweep_dpa_fig3.yaml"):
    """Fig. 3 / 4a numbers per finished pull-off point, from its F_s (nN) and its config:
    R_hat = R/2 (two cells of radius R, µm), w = contact.w (nN/µm), F_s_norm = F_s/(πR̂w)
    (:func:`cellshell.theory.F_s_norm`), kappa = t_c·√(E_c/(R̂w)) (:func:`cellshell.theory.kappa`),
    gamma, E_c, t_c, nu_c, and the contact law's Maugis λ (:func:`cellshell.theory.maugis_lambda`
    with Ê = E_cc/(2(1 − ν_cc²)), S2) at its range h (``lam``; the local law's
    h = max(h0, h0_edge·ℓ), ℓ the mean edge length of the icosphere) and at h0 (``lam_h0``),
    with ``MD`` = −P̄_min(λ) at h, the Maugis–Dugdale pull-off of solid spheres."""
    import json

    import pandas as pd

    from cellshell import theory
    from cellshell.contact.term import mean_edge_length
    from cellshell.mesh.icosphere import icosphere

    sweep_dir = Path(sweep_dir)
    df, units = _sweep_rows(sweep_dir, "dpa", command, config, ("F_s",))
    c = _from_config(df, "cell.R", "cell.E_c", "cell.t_c", "cell.nu_c", "cell.gamma", "contact.w",
                     "contact.E_cc", "contact.nu_cc", "contact.h0", "contact.h0_edge", "mesh.vertices")
    model = [json.loads(cj).get("contact", {}).get("model", "local") for cj in df["config_json"]]
    F = df["F_s"].to_numpy(float) * _factor(units, "F_s", "nN", "nN")
    R_hat = theory.R_hat(c["cell.R"], c["cell.R"])
    w = c["contact.w"]
    if not (w > 0).all():
        raise SweepError(f"{sweep_dir}: contact.w = 0 at some point; F_s/(πR̂w) needs adhesion")
    h = np.array([max(h0, e * mean_edge_length(icosphere(int(n), R))) if m == "local" else h0
                  for h0, e, n, R, m in zip(c["contact.h0"], np.nan_to_num(c["contact.h0_edge"], nan=1.0),
                                            c["mesh.vertices"], c["cell.R"], model)])
    E_hat = theory.E_hat_cell(c["contact.E_cc"], c["contact.nu_cc"])
    out = pd.DataFrame({
        "R_hat": R_hat, "w": w, "F_s": F, "F_s_norm": theory.F_s_norm(F, R_hat, w),
        "kappa": theory.kappa(c["cell.t_c"], c["cell.E_c"], R_hat, w), "gamma": c["cell.gamma"],
        "E_c": c["cell.E_c"], "t_c": c["cell.t_c"], "nu_c": c["cell.nu_c"], "E_hat": E_hat, "h": h,
        "h0": c["contact.h0"],
        "lam": theory.maugis_lambda(R_hat, w, E_hat, h),
        "lam_h0": theory.maugis_lambda(R_hat, w, E_hat, c["contact.h0"]),
    })
    lam = np.unique(out.lam.round(9))
    md = dict(zip(lam, -theory.md_pulloff(lam)))
    out["MD"] = [md[v] for v in out.lam.round(9)]
    out.attrs.update(df.attrs)
    return out


def plot_dpa_kappa(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. 3 from a ``dpa`` sweep (``sweep_dpa_fig3``: t_c varied): F̄_s = F_s/(πR̂w) against
    κ = t_c·√(E_c/(R̂w)) (log axis), one line per γ, with BWdG 1, JKR 1.5, DMT 2, shell theory
    (Eq. 1: F̄_s = (P*/π)(1 − ν_c²)^(1/3)·κ^(−2/3)) and the Maugis–Dugdale pull-off at the contact
    law's λ; right panel: the MD pull-off −P̄_min(λ) between DMT (λ → 0) and JKR (λ → ∞) with the
    points at their λ."""
    from cellshell import theory

    sweep_dir = Path(sweep_dir)
    d = dpa_data(sweep_dir)
    plt = _pyplot()
    fig, (ax, axl) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={"width_ratios": [1.7, 1]})
    gammas = np.unique(d.gamma.round(12))
    for j, g in enumerate(gammas):
        r = d[np.isclose(d.gamma, g, rtol=1e-9, atol=1e-12)].sort_values("kappa")
        ax.plot(r.kappa, r.F_s_norm, "o-", color=f"C{j % 10}", label=f"simulation, γ = {g:g} nN/µm")
    k_lo, k_hi = d.kappa.min() / 1.5, d.kappa.max() * 1.5
    ks = np.geomspace(k_lo, k_hi, 80)
    r0 = d.iloc[0]
    t_of_k = ks / np.sqrt(r0.E_c / (r0.R_hat * r0.w))
    shell = theory.F_s_norm(theory.F_s_shell(r0.R_hat, r0.w, r0.E_c, t_of_k, r0.nu_c), r0.R_hat, r0.w)
    ax.plot(ks, shell, "-", color="C7", lw=1, label="shell theory, Eq. 1")
    for y, text, style, color in _LIMITS:
        ax.axhline(y, color=color, ls=style, lw=1)
        ax.annotate(text, (k_lo, y), xytext=(3, 2), textcoords="offset points", ha="left", fontsize=7,
                    color=color)
    lam = _one(d.lam)
    if lam is not None:
        ax.axhline(d.MD.iloc[0], color="C4", ls="-.", lw=1, label=f"Maugis–Dugdale, λ = {lam:.3g}")
    else:
        r = d.sort_values("kappa")
        ax.plot(r.kappa, r.MD, "-.", color="C4", lw=1, label="Maugis–Dugdale at each point's λ")
    ax.set_xscale("log")
    ax.set_xlim(k_lo, k_hi)
    ax.set_ylim(0.0, max(2.3, float(np.nanmax(d.F_s_norm)) * 1.15))
    ax.set_xlabel("κ = t_c·√(E_c/(R̂w))")
    ax.set_ylabel("F̄_s = F_s/(πR̂w)")
    R_hat, E_c, w = _one(d.R_hat), _one(d.E_c), _one(d.w)
    par = ", ".join(s for s in (f"R̂ = {R_hat:g} µm" if R_hat is not None else "",
                                f"E_c = {E_c:g} kPa" if E_c is not None else "",
                                f"w = {w:g} nN/µm" if w is not None else "") if s)
    ax.set_title(f"Fig. 3: {par}" if par else "Fig. 3", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    lams = np.geomspace(1e-2, 1e2, 60)
    axl.plot(lams, -theory.md_pulloff(lams), "-", color="C4", label="Maugis–Dugdale pull-off")
    for y, text, style, color in _LIMITS[1:]:
        axl.axhline(y, color=color, ls=style, lw=1)
        axl.annotate(text, (1e-2, y), xytext=(3, 2), textcoords="offset points", ha="left", fontsize=7,
                     color=color)
    axl.scatter(d.lam, d.F_s_norm, c="k", s=14, zorder=3, label="simulation at the law's λ (range h)")
    for lam0 in np.unique(d.lam_h0.round(6)):
        if not np.isclose(lam0, d.lam, rtol=1e-6).all():
            axl.axvline(lam0, color="C3", ls=":", lw=1)
    if not np.allclose(d.lam, d.lam_h0, rtol=1e-6):
        axl.plot([], [], color="C3", ls=":", label=f"λ at h0 = {1e3 * float(d.h0.iloc[0]):g} nm")
    axl.set_xscale("log")
    axl.set_xlabel("Maugis λ = 2σ0(R̂/(πwK²))^(1/3), σ0 = w/h, K = 4Ê/3")
    axl.set_ylabel("F̄_s")
    axl.set_ylim(ax.get_ylim())
    axl.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    _footnote(fig, d.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "dpa_kappa")


def plot_dpa_w(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. 4a from a ``dpa`` sweep over ``contact.w`` (``sweep_dpa_w``): F_s (nN) against w
    (nN/µm) with πR̂w (BWdG), 1.5πR̂w (JKR), 2πR̂w (DMT) and the Maugis–Dugdale pull-off at the
    contact law's λ(w); right panel: F̄_s = F_s/(πR̂w) with the paper's reading (F̄_s ≈ 2 at small
    w falling to ≈ 3/2; the experiment of Chu et al. averages ≈ 1.75)."""
    sweep_dir = Path(sweep_dir)
    d = dpa_data(sweep_dir, "dpa-w", "configs/sweep_dpa_w.yaml")
    if len(np.unique(d.w.round(12))) < 2:
        raise SweepError(f"{sweep_dir}: finished points at one w only ({d.w.iloc[0]:g} nN/µm); plot dpa-w "
                         "reads a sweep over contact.w (configs/sweep_dpa_w.yaml)")
    d = d.sort_values("w")
    plt = _pyplot()
    fig, (ax, axn) = plt.subplots(1, 2, figsize=(10, 4.2))
    ws = np.linspace(0.0, d.w.max() * 1.08, 60)
    R_hat = _one(d.R_hat)
    lines = [(y, f"{text} {y:g}πR̂w" if y != 1.0 else f"{text} πR̂w", style, color)
             for y, text, style, color in _LIMITS]
    lines.append((CHU_MEAN_FS_NORM, "experiment (Chu et al.), mean F̄_s ≈ 1.75", "-", "C3"))
    for y, text, style, color in lines:
        if R_hat is not None:
            ax.plot(ws, y * np.pi * R_hat * ws, ls=style, color=color, lw=1, label=text)
        else:
            ax.plot(d.w, y * np.pi * d.R_hat * d.w, ls=style, color=color, lw=1, label=text)
        axn.axhline(y, ls=style, color=color, lw=1, label=text.replace("πR̂w", "").strip())
    ax.plot(d.w, d.MD * np.pi * d.R_hat * d.w, "-.", color="C4", lw=1, label="Maugis–Dugdale at the law's λ(w)")
    axn.plot(d.w, d.MD, "-.", color="C4", lw=1, label="Maugis–Dugdale at the law's λ(w)")
    ax.plot(d.w, d.F_s, "o", color="C0", label="simulation")
    axn.plot(d.w, d.F_s_norm, "o-", color="C0", label="simulation")
    ax.set_xlim(0.0, ws[-1])
    ax.set_ylim(0.0, None)
    ax.set_xlabel("adhesion energy w (nN/µm)")
    ax.set_ylabel("pull-off force F_s (nN)")
    ax.set_title("Fig. 4a" + (f": R̂ = {R_hat:g} µm" if R_hat is not None else ""), fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    axn.set_xlabel("adhesion energy w (nN/µm)")
    axn.set_ylabel("F̄_s = F_s/(πR̂w)")
    axn.set_ylim(0.0, max(2.5, float(np.nanmax(d.F_s_norm)) * 1.1))
    axn.set_title("paper: F̄_s ≈ 2 at small w, ≈ 3/2 at larger w", fontsize=9)
    axn.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    _footnote(fig, d.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "dpa_w")


# --------------------------------------------------------------------------------------------
# Figs. 6 and S4: DPA configuration B (contact radius under held pulling forces)
# --------------------------------------------------------------------------------------------

#: Fig. 6's guide lines (caption, top to bottom at F = 0): Ê_cell (Pa) of DMT and of JKR, γ (nN/µm)
#: of BWdG
FIG6_DMT_E_PA = (100.0, 200.0, 300.0, 400.0, 500.0)
FIG6_JKR_E_PA = (400.0, 600.0, 800.0, 1000.0, 1200.0)
FIG6_BWDG_GAMMA = (0.6, 0.8, 1.0, 1.2, 1.4)
#: statuses of a held force whose row carries a measurement (diverged / timed-out holds do not)
_HOLD_OK = ("ok", "not_reached")
_CR_RUN = "configs/dpa_fig6.yaml"
_CR_SWEEP = "configs/sweep_dpa_figS4.yaml"


def _contact_rows(path: Path, where: str, hint: str):
    """The ``contact_radius`` table at ``path`` in canonical units: F (nN), A_c (µm²), R_c, R_a (µm),
    ``separated`` (bool), ``outcome``, ``status`` and ``valid`` (the hold's status is ok or
    not_reached); :class:`SweepError` naming ``hint`` if a column is missing."""
    import pandas as pd

    from cellshell.io import read_parquet_units

    t = pd.read_parquet(path)
    units = read_parquet_units(path)
    missing = [c for c in ("F", "R_c", "R_a") if c not in t.columns]
    if missing:
        raise SweepError(f"{where}: no column {', '.join(missing)} in {path.name}; {hint}")
    out = pd.DataFrame({
        "F": pd.to_numeric(t["F"], errors="coerce").to_numpy(float) * _factor(units, "F", "nN", "nN"),
        "A_c": (pd.to_numeric(t["A_c"], errors="coerce").to_numpy(float) * _factor(units, "A_c", "um^2", "um^2")
                if "A_c" in t.columns else np.full(len(t), np.nan)),
        "R_c": pd.to_numeric(t["R_c"], errors="coerce").to_numpy(float) * _factor(units, "R_c", "um", "um"),
        "R_a": pd.to_numeric(t["R_a"], errors="coerce").to_numpy(float) * _factor(units, "R_a", "um", "um"),
    })
    outcome = t["outcome"].astype(str).to_numpy() if "outcome" in t.columns else np.full(len(t), "")
    sep = t["separated"].astype(bool).to_numpy() if "separated" in t.columns else outcome == "lost"
    out["separated"] = sep | (outcome == "lost")
    out["outcome"] = outcome
    out["status"] = t["status"].astype(str).to_numpy() if "status" in t.columns else np.full(len(t), "ok")
    out["valid"] = out["status"].isin(_HOLD_OK).to_numpy() & np.isfinite(out[["F", "R_c"]].to_numpy()).all(axis=1)
    return out.sort_values("F", kind="stable").reset_index(drop=True)


def dpa_contact_data(run_dir: str | Path):
    """Fig. 6 numbers from the folder of one ``cellshell run dpa --mode contact-radius``
    (``contact_radius.parquet`` and the run's ``config.yaml``), one row per held force, sorted by F:
    F (nN), F_norm = F/(πR̂w) with R̂ = R/2 (two cells of radius R = cell.R) and w = contact.w,
    A_c (µm²), R_c, R_a (µm), psi = ψ = R_c/R, psi_prime = ψ' = R_c/R_a, separated, outcome, status,
    valid (status ok or not_reached; others are left out of the figure).

    ψ is taken relative to the cell radius R, not R̂: the paper compares it with ψ' assuming
    R_a ≈ R, and its observation 3 (dF/dψ = −32Ê_cell·R̂²ψ² from Eq. 4) holds for ψ = R_c/R.
    ``attrs``: R, R_hat, w, gamma, E_c, t_c, vertices, R_c0 (µm, summary.json; NaN if absent),
    total, left_out."""
    import json

    from cellshell import theory
    from cellshell.config import load_config

    run_dir = Path(run_dir)
    hint = f"plot dpa-contact reads the folder of one 'cellshell run dpa --mode contact-radius' ({_CR_RUN})"
    if not run_dir.is_dir():
        raise SweepError(f"{run_dir}: no such folder; {hint}")
    if (run_dir / "parts").is_dir():
        raise SweepError(f"{run_dir}: a sweep folder; {hint} (plot dpa-S4 reads a sweep of them)")
    path = run_dir / "contact_radius.parquet"
    if not path.is_file():
        kind = " (a pull-off run: dpa.mode = pulloff)" if (run_dir / "history.parquet").is_file() else ""
        raise SweepError(f"{path} not found{kind}; {hint}")
    cfg_path = run_dir / "config.yaml"
    if not cfg_path.is_file():
        raise SweepError(f"{cfg_path} not found (R and w are read from the run's config); {hint}")
    cfg = load_config(cfg_path)
    R, w = float(cfg.cell.R), float(cfg.contact.w)
    if not w > 0:
        raise SweepError(f"{run_dir}: contact.w = {w:g} in config.yaml; F/(πR̂w) needs adhesion")
    R_hat = float(theory.R_hat(R, R))
    d = _contact_rows(path, str(run_dir), hint)
    if not d.valid.any():
        raise SweepError(f"{path}: no held force ended ok (statuses {', '.join(sorted(set(d.status)))}); {hint}")
    d.insert(1, "F_norm", d.F / (np.pi * R_hat * w))
    with np.errstate(divide="ignore", invalid="ignore"):
        d["psi"] = d.R_c / R
        d["psi_prime"] = d.R_c / d.R_a
    R_c0 = float("nan")
    if (run_dir / "summary.json").is_file():
        v = json.loads((run_dir / "summary.json").read_text(encoding="utf-8")).get("R_c0")
        R_c0 = float(v) if isinstance(v, (int, float)) else float("nan")
    d.attrs.update(R=R, R_hat=R_hat, w=w, gamma=float(cfg.cell.gamma), E_c=float(cfg.cell.E_c),
                   t_c=float(cfg.cell.t_c), vertices=int(cfg.mesh.vertices), R_c0=R_c0,
                   total=len(d), left_out=int((~d.valid).sum()))
    return d


def fig6_guides(R_hat: float, w: float, F_lo: float = -0.5, n: int = 200):
    """Fig. 6's guide lines as a list of (panel, parameter, x, y, stable): panel ``dmt``, ``jkr``
    (parameter Ê_cell in Pa, y = ψ = R_c/R with R = 2R̂, i.e. R_a ≈ R) or ``bwdg`` (parameter γ
    in nN/µm, y = ψ' with R_a = R), x = F/(πR̂w) from ``F_lo`` up the curve; ``stable`` False for
    the branches that are unstable under force control (dashed: JKR below its pull-off contact,
    BWdG below ψ'* = √(w/(4γ − w)))."""
    from cellshell import theory

    scale = np.pi * R_hat * w
    R = 2.0 * R_hat
    out = []
    for E_pa in FIG6_DMT_E_PA:
        E = E_pa / 1e3
        a = np.linspace(0.0, float(theory.R_c_dmt(F_lo * scale, R_hat, E, w)), n)
        out.append(("dmt", E_pa, theory.F_dmt(a, R_hat, E, w) / scale, a / R, True))
    for E_pa in FIG6_JKR_E_PA:
        E = E_pa / 1e3
        a_star = float(theory.R_c_jkr_pulloff(R_hat, E, w))
        a_hi = float(theory.R_c_jkr(F_lo * scale, R_hat, E, w))
        for a, stable in ((np.linspace(a_star, a_hi, n), True), (np.linspace(0.0, a_star, n), False)):
            out.append(("jkr", E_pa, theory.F_jkr(a, R_hat, E, w) / scale, a / R, stable))
    for g in FIG6_BWDG_GAMMA:
        p_star = float(theory.psi_prime_bwdg_pulloff(w, g))
        p_hi = float(theory.psi_prime_bwdg(F_lo * scale, R, w, g))
        if not (np.isfinite(p_star) and np.isfinite(p_hi)):
            continue                                   # w ≥ 2γ: no pull-off inside ψ' < 1
        for p, stable in ((np.linspace(p_star, p_hi, n), True), (np.linspace(0.0, p_star, n), False)):
            out.append(("bwdg", g, theory.F_bwdg(p, R, w, g) / scale, p, stable))
    return out


def plot_dpa_contact(run_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. 6 from a configuration-B run folder: ψ = R_c/R (filled) and ψ' = R_c/R_a (open)
    against F/(πR̂w), in three panels with the guide lines of (a) DMT, Eq. 4, Ê_cell ∈ {100 … 500}
    Pa, (b) JKR, Eq. 5, Ê_cell ∈ {400 … 1200} Pa (R_a ≈ R for both) and (c) BWdG, Eq. 6,
    γ ∈ {0.6 … 1.4} nN/µm (R_a = R); dashed: unstable under force control. Forces that separated
    the doublet are crosses on ψ = 0; an ``undecided`` hold (quasi-static, no equilibrium within
    ``solver.equilibrium_time``) counts as held, as in the run, and is ringed."""
    run_dir = Path(run_dir)
    d = dpa_contact_data(run_dir)
    a = d.attrs
    v = d[d.valid]
    held, lost = v[~v.separated], v[v.separated]
    open_ = held[held.outcome == "undecided"]
    x_lo = min(-0.5, float(v.F_norm.min()) - 0.1)
    x_hi = max(2.2, float(v.F_norm.max()) + 0.1)
    guides = fig6_guides(a["R_hat"], a["w"], F_lo=x_lo)
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13.5, 4.4), sharey=True)
    panels = {"dmt": (axes[0], "(a) DMT, Eq. 4 (R_a ≈ R)", "Ê_cell = {:g} Pa", FIG6_DMT_E_PA, 2.0),
              "jkr": (axes[1], "(b) JKR, Eq. 5 (R_a ≈ R)", "Ê_cell = {:g} Pa", FIG6_JKR_E_PA, 1.5),
              "bwdg": (axes[2], "(c) BWdG, Eq. 6 (R_a = R)", "γ = {:g} nN/µm", FIG6_BWDG_GAMMA, 1.0)}
    cmap = plt.get_cmap("viridis")
    for panel, par, x, y, stable in guides:
        ax, _, fmt, values, _ = panels[panel]
        col = cmap(values.index(par) / max(len(values) - 1, 1) * 0.85)
        ax.plot(x, y, "-" if stable else "--", color=col, lw=1.1, label=fmt.format(par) if stable else None)
    y_hi = max(1.2, float(np.nanmax(np.r_[held.psi, held.psi_prime, 0.0])) * 1.1)
    for panel, (ax, title, _, _, F_s) in panels.items():
        ax.axvline(F_s, color="0.7", ls=":", lw=0.9)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.legend(fontsize=6.5, loc="upper right")          # the guide lines only
        sim = [ax.plot(held.F_norm, held.psi, "o-", color="k", ms=5, label="ψ = R_c/R (simulation)")[0],
               ax.plot(held.F_norm, held.psi_prime, "s--", color="C3", ms=5, mfc="none",
                       label="ψ' = R_c/R_a (simulation)")[0]]
        if len(lost):
            sim.append(ax.plot(lost.F_norm, np.zeros(len(lost)), "x", color="C3", ms=8, mew=2,
                               label="separated (contact lost)")[0])
        if len(open_):
            sim.append(ax.plot(open_.F_norm, open_.psi, "o", ms=11, mfc="none", mec="0.55",
                               label="undecided: no equilibrium within solver.equilibrium_time, "
                                     "counted as held")[0])
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(0.0 if not len(lost) else -0.05, y_hi)
        ax.set_xlabel("F/(πR̂w)")
        ax.set_title(title, fontsize=10)
    axes[0].set_ylabel("ψ = R_c/R,  ψ' = R_c/R_a")
    fig.suptitle(f"Fig. 6: R = {a['R']:g} µm (R̂ = {a['R_hat']:g} µm), w = {a['w']:g} nN/µm, "
                 f"γ = {a['gamma']:g} nN/µm, E_c = {a['E_c']:g} kPa, t_c = {a['t_c']:g} µm, "
                 f"{a['vertices']} vertices; πR̂w = {np.pi * a['R_hat'] * a['w']:.3g} nN", fontsize=10)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    fig.legend(handles=sim, loc="lower center", ncol=len(sim), fontsize=8, frameon=False)
    if a.get("left_out"):
        fig.text(0.01, -0.03, f"{a['left_out']} of {a['total']} held forces left out (hold diverged or "
                 "timed out)", fontsize=7, color="C3", ha="left", va="top")
    return _save(fig, Path(out) if out else run_dir / "plots" / "dpa_contact")


def dpa_S4_data(sweep_dir: str | Path):
    """Fig. S4 numbers from a sweep of configuration-B runs (``configs/sweep_dpa_figS4.yaml``):
    (curves, moduli). ``curves``: one row per point and held force, from the point's
    ``DIR/tables/<key>/contact_radius.parquet``: key, gamma (nN/µm, from the point's config), F
    (nN), R_c (µm), R_c3 = R_c³ (µm³), separated, outcome, valid. ``moduli``: one row per point,
    sorted by γ: key, gamma, R_hat = R/2 (µm), w (nN/µm), R_c_F0 (µm; the held F = 0 row, else
    the point's R_c0) and E_hat_jkr (Pa), the combined JKR modulus with that contact at F = 0
    (Eq. 5, :func:`cellshell.theory.E_hat_jkr_rest`). Points without a table are left out
    (``attrs``: total, left_out)."""
    import json

    import pandas as pd

    from cellshell import theory

    sweep_dir = Path(sweep_dir)
    hint = f"plot dpa-S4 reads a 'dpa' sweep of contact-radius runs ({_CR_SWEEP})"
    if not (sweep_dir / "parts").is_dir() and (sweep_dir / "contact_radius.parquet").is_file():
        raise SweepError(f"{sweep_dir}: the folder of one run; {hint} (plot dpa-contact reads one run)")
    df, units = _sweep_rows(sweep_dir, "dpa", "dpa-S4", _CR_SWEEP, ())
    modes = {json.loads(cj).get("dpa", {}).get("mode", "pulloff") for cj in df["config_json"]}
    if modes != {"contact-radius"}:
        raise SweepError(f"{sweep_dir}: a sweep of dpa.mode = {', '.join(sorted(modes))}; {hint}")
    c = _from_config(df, "cell.gamma", "cell.R", "contact.w")
    R_c0 = (pd.to_numeric(df["R_c0"], errors="coerce").to_numpy(float) * _factor(units, "R_c0", "um", "um")
            if "R_c0" in df.columns else np.full(len(df), np.nan))
    curves, moduli = [], []
    for i, key in enumerate(df["key"]):
        path = sweep_dir / "tables" / str(key) / "contact_radius.parquet"
        if not path.is_file():
            continue
        t = _contact_rows(path, str(sweep_dir), hint)
        g, R, w = float(c["cell.gamma"][i]), float(c["cell.R"][i]), float(c["contact.w"][i])
        t.insert(0, "gamma", g)
        t.insert(0, "key", str(key))
        t["R_c3"] = t.R_c**3
        curves.append(t)
        free = t[t.valid & ~t.separated & np.isclose(t.F, 0.0, rtol=0.0, atol=1e-12)]
        rc = float(free.R_c.iloc[0]) if len(free) else float(R_c0[i])
        R_hat = float(theory.R_hat(R, R))
        moduli.append((str(key), g, R_hat, w, rc, 1e3 * float(theory.E_hat_jkr_rest(rc, R_hat, w))))
    if not curves:
        raise SweepError(f"{sweep_dir}: no finished point has its table tables/<key>/contact_radius.parquet; {hint}")
    curves = pd.concat(curves, ignore_index=True)
    if not curves.valid.any():
        raise SweepError(f"{sweep_dir}: no held force ended ok in the points' contact_radius tables; {hint}")
    moduli = pd.DataFrame(moduli, columns=["key", "gamma", "R_hat", "w", "R_c_F0", "E_hat_jkr"])
    moduli = moduli.sort_values("gamma", kind="stable").reset_index(drop=True)
    total = df.attrs.get("total", len(df))
    for t in (curves, moduli):
        t.attrs.update(total=total, left_out=total - len(moduli))
    return curves, moduli


def _modulus_ticks(k: float, lo: float, hi: float, min_gap: float = 1.0 / 12.0) -> list[float]:
    """Round moduli Ê (Pa; 1, 2, 3, 4, 5, 6, 8 × 10ⁿ) for an axis at R_c³ = k/Ê (k in Pa·µm³) over
    (lo, hi]: from the top down, each at least ``min_gap``·(hi − lo) below the last kept one, none
    in the bottom half gap (where Ê → ∞ crowds the ticks)."""
    cand = sorted(m * 10.0**e for e in range(0, 8) for m in (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0))
    ticks, last = [], np.inf
    for E in cand:                       # ascending Ê: descending R_c³
        y = k / E
        if lo + 0.5 * min_gap * (hi - lo) < y <= hi and last - y >= min_gap * (hi - lo):
            ticks.append(E)
            last = y
    return ticks


def plot_dpa_S4(sweep_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Fig. S4 from a sweep of configuration-B runs over ``cell.gamma``: R_c³ (µm³) against the
    held pulling force F (nN), one line per γ (crosses at 0: forces that separated the doublet);
    right axis: the combined JKR modulus Ê = 9πwR̂²/(2R_c³) that gives a contact R_c at F = 0
    (Eq. 5), drawn when all points share R̂ and w."""
    sweep_dir = Path(sweep_dir)
    curves, moduli = dpa_S4_data(sweep_dir)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.6, 4.6))
    cmap = plt.get_cmap("plasma")
    n = len(moduli)
    for j, m in moduli.iterrows():
        col = cmap(0.85 * j / max(n - 1, 1))
        t = curves[(curves.key == m.key) & curves.valid]
        h, s = t[~t.separated], t[t.separated]
        E = f" (Ê_JKR = {m.E_hat_jkr:.0f} Pa)" if np.isfinite(m.E_hat_jkr) else ""
        ax.plot(h.F, h.R_c3, "o-", color=col, ms=5, label=f"γ = {m.gamma:g} nN/µm{E}")
        if len(s):
            ax.plot(s.F, np.zeros(len(s)), "x", color=col, ms=8, mew=2)
    if curves.separated.any():
        ax.plot([], [], "x", color="0.3", ms=8, mew=2, label="separated")
    ax.set_xlabel("pulling force F (nN)")
    ax.set_ylabel("R_c³ (µm³)")
    ax.set_ylim(-0.02 * max(float(np.nanmax(curves.R_c3[curves.valid])), 1.0), None)
    R_hat, w = _one(moduli.R_hat), _one(moduli.w)
    lo, hi = ax.get_ylim()
    if R_hat is not None and w is not None:
        k = 1e3 * 4.5 * np.pi * w * R_hat**2          # Pa·µm³: Ê = k/R_c³
        ax2 = ax.twinx()
        ax2.set_ylim(lo, hi)
        ticks = _modulus_ticks(k, max(lo, 0.0), hi)
        ax2.set_yticks([k / E for E in ticks])
        ax2.set_yticklabels([f"{E:g}" for E in ticks])
        ax2.set_ylabel("equivalent JKR Ê at F = 0 (Pa), Eq. 5")
        ax.set_title(f"Fig. S4: R̂ = {R_hat:g} µm, w = {w:g} nN/µm", fontsize=10)
    else:
        ax.set_title("Fig. S4 (R̂ or w differ between points: no modulus axis)", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    _footnote(fig, curves.attrs)
    return _save(fig, Path(out) if out else sweep_dir / "plots" / "dpa_S4")


__all__ = ["plot_surface", "plot_ma", "plot_compress", "plot_spread", "plot_spread_K", "plot_spread_mesh",
           "plot_interfacial", "plot_tweezers", "plot_dpa_kappa", "plot_dpa_w", "plot_dpa_contact",
           "plot_dpa_S4", "spread_K_data", "spread_mesh_data", "interfacial_data", "tweezers_data", "dpa_data",
           "dpa_contact_data", "dpa_S4_data", "fig6_guides", "label"]
