"""Sweep commands of the ``cellshell`` CLI: sweep, collect, isosurface, dpa, and the ``plot`` figures.

``register(app)`` adds them to the main typer app (called from :mod:`cellshell.cli`). Bad input
(config, units, level outside the data, missing files) prints one ``error: ...`` line on stderr
and exits with code 2. ``cellshell sweep`` and ``cellshell dpa`` exit 0 when every selected point
has a part with a physical outcome (``ok`` or ``not_reached``), 3 when every point has a part but
some ended ``diverged``, ``timeout``, ``failed`` or ``crashed`` (rerun them with ``--retry``), and
1 when points have no part (``EXIT_*`` below).
"""

from __future__ import annotations

import math

import sys
from pathlib import Path
from typing import Annotated, NoReturn

import typer

from cellshell.sweep.config import SweepError

SET_HELP = ("Override a base-config value, KEY=VALUE with a dotted key (repeatable), "
            "e.g. -s contact.w=0.5 -s ma.rate='25 Pa/s'. Canonical units or unit strings.")
JOBS_HELP = "Worker processes (default: one per core)."
BACKEND_HELP = "local (joblib/loky pool) | dask (dask.distributed) | serial (in-process)."
SCHED_HELP = ("dask scheduler address (e.g. tcp://10.0.0.1:8786, from dask-jobqueue on SLURM/PBS); "
              "default: a LocalCluster on 127.0.0.1 with JOBS single-threaded workers.")
SHARD_HELP = "Run only points with index % N == K-1 (K = 1..N), e.g. for job arrays: --shard 3/10."
RETRY_HELP = "Rerun points whose part has one of these statuses, comma-separated (e.g. crashed,failed)."


EXIT_OK, EXIT_MISSING, EXIT_ERROR, EXIT_BAD_POINTS = 0, 1, 2, 3
PHYSICAL = ("ok", "not_reached")      # statuses that are outcomes of the physics, not of the run


def exit_code(summary) -> int:
    """The sweep's exit code from its SweepSummary (module docstring)."""
    if summary.missing:
        return EXIT_MISSING
    bad = sum(n for s, n in summary.table.items() if s not in PHYSICAL)
    return EXIT_BAD_POINTS if bad else EXIT_OK


def _fail(message: str, code: int = EXIT_ERROR) -> NoReturn:
    line = message if message.startswith(("config error:", "error:")) else f"error: {message}"
    typer.echo(line, err=True)
    raise typer.Exit(code)


def _describe(exc: BaseException) -> str:
    """One line for an exception a user's input caused (a file, a column, a value)."""
    if isinstance(exc, OSError) and exc.filename:
        return f"{exc.filename}: {exc.strerror or exc}"
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _one_line(fn):
    """Command wrapper: input errors (files that cannot be read or written, unreadable tables,
    values of the wrong type) become one ``error:`` line and exit 2; CELLSHELL_DEBUG=1 re-raises."""
    import functools

    @functools.wraps(fn)
    def run(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except _errors() as exc:
            _fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        except (OSError, ValueError, KeyError, TypeError) as exc:
            import os

            if os.environ.get("CELLSHELL_DEBUG"):
                raise
            _fail(_describe(exc))
    return run


def _errors() -> tuple[type[BaseException], ...]:
    errs: list[type[BaseException]] = [SweepError]
    try:
        from cellshell.config import ConfigError

        errs.append(ConfigError)
    except ImportError:
        pass
    try:
        from cellshell.units import UnitError

        errs.append(UnitError)
    except ImportError:
        pass
    return tuple(errs)


def _retry(text: str | None) -> tuple[str, ...]:
    if not text:
        return ()
    from cellshell.experiments.base import Status

    out = []
    for s in (p.strip() for p in text.split(",") if p.strip()):
        try:
            out.append(Status(s).value)
        except ValueError:
            _fail(f"--retry: unknown status {s!r}; expected some of {', '.join(x.value for x in Status)}")
    return tuple(out)


def _run_and_report(run, json_summary: bool = False) -> None:
    from rich.console import Console

    from cellshell.sweep.runner import summary_table

    try:
        summary = run()
    except _errors() as exc:
        _fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
    Console(file=sys.stdout).print(summary_table(summary))
    if summary.results is not None:
        typer.echo(f"results: {summary.results}")
    raise typer.Exit(exit_code(summary))


def _refuse_unreadable(directory: Path) -> None:
    """A part that does not read back is named, never taken for a missing point (exit 1)."""
    from cellshell.sweep.store import PartStore

    bad = PartStore(directory).unreadable()
    if bad:
        _fail(f"{len(bad)} part(s) do not read back, e.g. {bad[0]}: rerun the sweep, which moves "
              "them to DIR/corrupt/ and recomputes their points", EXIT_MISSING)


def register(app: typer.Typer) -> None:
    """Add ``sweep``, ``collect``, ``isosurface``, ``dpa`` and ``plot surface|ma`` to ``app``."""

    @app.command("sweep")
    @_one_line
    def sweep_cmd(
        experiment: Annotated[str, typer.Argument(metavar="EXPERIMENT", help="Registered experiment, e.g. ma.")],
        config: Annotated[Path, typer.Argument(metavar="CONFIG", help="Sweep YAML (experiment, base, set, axes).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="DIR",
                                                 help="Sweep folder (default results/<CONFIG stem>).")] = None,
        jobs: Annotated[int | None, typer.Option("--jobs", "-j", min=1, help=JOBS_HELP)] = None,
        backend: Annotated[str, typer.Option("--backend", help=BACKEND_HELP)] = "local",
        scheduler: Annotated[str | None, typer.Option("--scheduler", metavar="ADDRESS", help=SCHED_HELP)] = None,
        shard: Annotated[str | None, typer.Option("--shard", metavar="K/N", help=SHARD_HELP)] = None,
        set_: Annotated[list[str] | None, typer.Option("--set", "-s", metavar="KEY=VALUE", help=SET_HELP)] = None,
        retry: Annotated[str | None, typer.Option("--retry", metavar="STATUSES", help=RETRY_HELP)] = None,
        point_timeout: Annotated[float | None, typer.Option("--point-timeout", metavar="SECONDS",
                                                            help="Kill a point after this wall time (status timeout).")] = None,
        no_guard: Annotated[bool, typer.Option("--no-guard", help="Run points directly in the workers "
                                                                  "(no forked child per point).")] = False,
        no_progress: Annotated[bool, typer.Option("--no-progress", help="No progress bar.")] = False,
    ) -> None:
        """Run EXPERIMENT at every point of the sweep CONFIG; one Parquet part per point in DIR/parts.

        Reruns skip points that have a part, so an interrupted sweep resumes where it stopped.
        At the end (unsharded) the parts are compacted into DIR/results.parquet.
        """
        from cellshell.sweep.config import load_sweep
        from cellshell.sweep.grid import parse_shard
        from cellshell.sweep.runner import run_sweep

        def run():
            if backend not in ("local", "dask", "serial"):
                raise SweepError(f"--backend {backend!r}: expected local, dask or serial")
            if scheduler and backend != "dask":
                raise SweepError("--scheduler needs --backend dask")
            if point_timeout is not None and not (math.isfinite(point_timeout) and point_timeout > 0):
                raise SweepError(f"--point-timeout {point_timeout:g}: expected a wall time > 0 in s")
            sw = load_sweep(config)
            return run_sweep(sw, out or Path("results") / config.stem, experiment=experiment,
                             overrides=list(set_ or []), jobs=jobs, backend=backend, scheduler=scheduler,
                             shard=parse_shard(shard), retry=_retry(retry), point_timeout=point_timeout,
                             guard=not no_guard, progress=not no_progress)

        _run_and_report(run)

    @app.command("collect")
    @_one_line
    def collect_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder.")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="FILE",
                                                 help="Output Parquet (default DIR/results.parquet).")] = None,
    ) -> None:
        """Compact DIR/parts/*.parquet into one Parquet file (units kept in its metadata)."""
        from cellshell.sweep.store import PartStore, collect

        if not PartStore(directory).parts.is_dir():
            _fail(f"{directory}: no parts/ folder (is this a sweep output folder?)")
        _refuse_unreadable(directory)
        path = collect(directory, out)
        import pyarrow.parquet as pq

        typer.echo(f"{pq.read_metadata(path).num_rows} rows -> {path}")

    @app.command("isosurface")
    @_one_line
    def isosurface_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Grid sweep folder (3 axes).")],
        level: Annotated[str, typer.Option("--level", help="Iso-value, number in the field's unit or with "
                                                           "units, e.g. '250 Pa'.")] = "250 Pa",
        samples: Annotated[int, typer.Option("--samples", "-n", min=0, help="Points to resample evenly on "
                                                                           "the surface (0: none).")] = 50,
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="FILE",
                                                 help="Samples Parquet (default DIR/surface/samples.parquet); "
                                                      "surface.npz, surface_vertices.parquet, surface.vtu "
                                                      "and holes.json are written beside it.")] = None,
        field: Annotated[str, typer.Option("--field", help="Result column to contour.")] = "P_c",
        seed: Annotated[int, typer.Option("--seed", help="Seed of the resampling.")] = 0,
    ) -> None:
        """Marching cubes of FIELD = LEVEL on the sweep grid, mapped to parameter space, resampled."""
        from cellshell.surface import MAX_SAMPLES, isosurface, load_volume, sample_surface, write_surface

        if samples > MAX_SAMPLES:
            _fail(f"--samples {samples}: at most {MAX_SAMPLES} (each sample is one DPA simulation)")
        _refuse_unreadable(directory)
        try:
            vol = load_volume(directory, field)
            surf = isosurface(vol, level)
            pts = sample_surface(surf, samples, seed=seed) if samples else None
            target = out if out is not None else directory / "surface" / "samples.parquet"
            if target.is_dir() or target.suffix == "":
                target = target / "samples.parquet"
            paths = write_surface(surf, pts, target, meta={"sweep_dir": str(directory.resolve()),
                                                           "seed": seed})
        except _errors() as exc:
            _fail(str(exc))
        h = surf.holes
        typer.echo(f"{field} = {surf.level:g} {surf.unit}: {len(surf.verts)} vertices, {len(surf.faces)} "
                   f"triangles; {h['nan_points']} grid points without a value, {h['open_cubes']} masked "
                   f"cubes on the surface (holes)")
        for idx, c, st in zip(h["nan_index"][:10], h["nan_coords"], h["nan_status"]):
            where = ", ".join(f"{n}={v:.4g}" for n, v in zip(surf.names, c))
            typer.echo(f"  no value at grid {tuple(idx)} ({where}): {st}")
        for name, p in paths.items():
            typer.echo(f"{name}: {p}")
        if pts is not None and (target.parent / "dpa").is_dir():
            typer.echo(f"warning: {target.parent / 'dpa'} holds DPA runs of the previous samples; run "
                       "cellshell dpa on the new ones into another --out", err=True)

    @app.command("dpa")
    @_one_line
    def dpa_cmd(
        from_surface: Annotated[Path, typer.Option("--from-surface", metavar="FILE",
                                                   help="Samples Parquet from 'cellshell isosurface' "
                                                        "(or its folder).")],
        config: Annotated[Path | None, typer.Option("--config", "-c", metavar="BASE",
                                                    help="Base DPA config (default configs/dpa.yaml if present).")] = None,
        set_: Annotated[list[str] | None, typer.Option("--set", "-s", metavar="KEY=VALUE", help=SET_HELP)] = None,
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="DIR",
                                                 help="Sweep folder (default <FILE folder>/dpa).")] = None,
        jobs: Annotated[int | None, typer.Option("--jobs", "-j", min=1, help=JOBS_HELP)] = None,
        backend: Annotated[str, typer.Option("--backend", help=BACKEND_HELP)] = "local",
        scheduler: Annotated[str | None, typer.Option("--scheduler", metavar="ADDRESS", help=SCHED_HELP)] = None,
        shard: Annotated[str | None, typer.Option("--shard", metavar="K/N", help=SHARD_HELP)] = None,
        retry: Annotated[str | None, typer.Option("--retry", metavar="STATUSES", help=RETRY_HELP)] = None,
        experiment: Annotated[str, typer.Option("--experiment", help="Registered experiment to run at each "
                                                                     "sample.")] = "dpa",
        no_progress: Annotated[bool, typer.Option("--no-progress", help="No progress bar.")] = False,
    ) -> None:
        """Run DPA at every sample of an isosurface (each sample overrides the base config);
        F_s_norm etc. are recorded beside the sample's parameters in DIR/results.parquet."""
        from cellshell.sweep.config import SweepConfig
        from cellshell.sweep.grid import parse_shard
        from cellshell.sweep.runner import run_sweep

        def run():
            src = from_surface
            if src.is_dir():
                src = src / "samples.parquet"
            elif src.suffix == ".npz":
                src = src.with_name("samples.parquet")
            if not src.is_file():
                raise SweepError(f"samples file not found: {src} (run cellshell isosurface first)")
            base = config
            if base is None and Path("configs/dpa.yaml").is_file():
                base = Path("configs/dpa.yaml")
            if base is not None and not base.is_file():
                raise SweepError(f"base config not found: {base}")
            sw = SweepConfig(experiment=experiment, base=None if base is None else str(base.resolve()),
                             samples=str(src.resolve()),
                             description=f"{experiment} at the samples of {src}")
            return run_sweep(sw, out or src.parent / experiment, experiment=experiment,
                             overrides=list(set_ or []), jobs=jobs, backend=backend, scheduler=scheduler,
                             shard=parse_shard(shard), retry=_retry(retry), progress=not no_progress)

        _run_and_report(run)

    plot_app = _plot_group(app)
    _register_set_up_plots(plot_app)
    _register_figure_plots(plot_app)

    @plot_app.command("surface", short_help="Fig. 4b: the isosurface, grid points and DPA samples.")
    @_one_line
    def plot_surface_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Grid sweep folder.")],
        surface: Annotated[Path | None, typer.Option("--surface", metavar="FILE",
                                                     help="surface.npz (default DIR/surface/surface.npz).")] = None,
        dpa: Annotated[Path | None, typer.Option("--dpa", metavar="DPA_DIR",
                                                 help="DPA sweep folder (default DIR/surface/dpa if present).")] = None,
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/surface).")] = None,
    ) -> None:
        """Fig. 4b: isosurface, grid points and samples coloured by F_s_norm (PNG + PDF)."""
        from cellshell.plots import plot_surface

        try:
            paths = plot_surface(directory, surface=surface, dpa_dir=dpa, out=out)
        except _errors() as exc:
            _fail(str(exc))
        for p in paths:
            typer.echo(str(p))

    @plot_app.command("ma", short_help="P_c slices over two axes with the level contour.")
    @_one_line
    def plot_ma_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Grid sweep folder.")],
        level: Annotated[str, typer.Option("--level", help="Contour drawn on the slices ('none': no contour).")] = "250 Pa",
        field: Annotated[str, typer.Option("--field", help="Result column.")] = "P_c",
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/ma_slices).")] = None,
    ) -> None:
        """Slices of P_c over (axis 1, axis 2) at each value of axis 3, with the level contour."""
        from cellshell.plots import plot_ma

        try:
            paths = plot_ma(directory, level=None if level.strip().lower() == "none" else level, field=field, out=out)
        except _errors() as exc:
            _fail(str(exc))
        for p in paths:
            typer.echo(str(p))


def _register_set_up_plots(plot_app: typer.Typer) -> None:
    """``plot compress RUN_DIR`` (Fig. S5) and ``plot spread SWEEP_DIR`` (Fig. S6)."""

    @plot_app.command("compress", short_help="Fig. S5: plate force against strain of a compress run.")
    @_one_line
    def plot_compress_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Folder of a 'cellshell run compress'.")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/compress).")] = None,
    ) -> None:
        """Fig. S5: F against ε (mean ± SD over orientations), the fitted n and the Hertzian 3/2."""
        from cellshell.plots import plot_compress

        try:
            paths = plot_compress(directory, out=out)
        except _errors() as exc:
            _fail(str(exc))
        for p in paths:
            typer.echo(str(p))

    @plot_app.command("spread", short_help="Fig. S6: flatness against R^2 w/(2 k_b) of a spread sweep.")
    @_one_line
    def plot_spread_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of 'cellshell sweep spread'.")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/spread_flatness).")] = None,
    ) -> None:
        """Fig. S6: r_max/R against R²w/(2k_b) with the ideal-vesicle threshold."""
        from cellshell.plots import plot_spread

        try:
            paths = plot_spread(directory, out=out)
        except _errors() as exc:
            _fail(str(exc))
        for p in paths:
            typer.echo(str(p))


def _register_figure_plots(plot_app: typer.Typer) -> None:
    """``plot spread-K | spread-mesh | interfacial | tweezers | dpa-kappa | dpa-w | dpa-S4 SWEEP_DIR``
    and ``plot dpa-contact RUN_DIR``: the paper's Figs. S7, S8, S9, 5b, 3, 4a, S4 and 6, each into
    DIR/plots/<stem>.png and .pdf."""

    def draw(func: str, directory: Path, out: Path | None) -> None:
        import cellshell.plots as plots

        try:
            paths = getattr(plots, func)(directory, out=out)
        except _errors() as exc:
            _fail(str(exc))
        for p in paths:
            typer.echo(str(p))

    @plot_app.command("spread-K", short_help="Fig. S7: energy ratio and volume change against K (kPa).")
    @_one_line
    def plot_spread_K_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_spread_K.yaml (spread over cell.K).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/spread_K).")] = None,
    ) -> None:
        """Fig. S7: the ratio of hydrostatic to adhesion energy, 1/2 K dV^2/V* / (w A_c), and the
        volume change dV/V* against the bulk modulus K (kPa, log axis)."""
        draw("plot_spread_K", directory, out)

    @plot_app.command("spread-mesh", short_help="Fig. S8: R_c relative to the finest mesh against N_v.")
    @_one_line
    def plot_spread_mesh_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_spread_mesh.yaml (spread over mesh.vertices).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/spread_mesh).")] = None,
    ) -> None:
        """Fig. S8: the contact radius R_c (um) relative to that of the finest finished mesh against
        the vertex count N_v (log axis), with the line at 1 and a +-5 % band."""
        draw("plot_spread_mesh", directory, out)

    @plot_app.command("interfacial", short_help="Fig. S9 / Table S5: A_c/(4 pi R^2) against w_cc/gamma, the fit.")
    @_one_line
    def plot_interfacial_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_adhere_gamma_cc.yaml (adhere over "
                                                  "contact.w and contact.gamma_cc).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/interfacial).")] = None,
    ) -> None:
        """Fig. S9 / Table S5: A_c/(4 pi R^2) against w_cc/gamma, one line per gamma_cc/gamma (w_cc,
        gamma_cc, gamma in nN/um, A_c in um^2; gamma and R from each point's config), the fitted plane
        a0 + a1 gamma_cc/gamma + a2 w_cc/gamma dashed, its coefficients +- SE beside the paper's."""
        draw("plot_interfacial", directory, out)

    @plot_app.command("tweezers", short_help="Fig. 5b: E_app (Pa) and a_c (um) against R (um).")
    @_one_line
    def plot_tweezers_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_tweezers_R.yaml (tweezers over cell.R).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/tweezers).")] = None,
    ) -> None:
        """Fig. 5b: the apparent modulus E_app = 3 F_app/(8 a_c x_c) (Eq. 3; Pa, error bars: SD over
        mesh rotations) against the cell radius R (um) with the experiment's 600 +- 140 Pa and the
        paper's 688 Pa at R = 7 um; second panel: the bead contact radius a_c (um), observed 1.59 um."""
        draw("plot_tweezers", directory, out)

    @plot_app.command("dpa-kappa", short_help="Fig. 3: F_s/(pi R^ w) against kappa with JKR, DMT, MD, shell.")
    @_one_line
    def plot_dpa_kappa_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_dpa_fig3.yaml (dpa).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/dpa_kappa).")] = None,
    ) -> None:
        """Fig. 3: the normalised pull-off force F_s/(pi R^ w) (F_s nN; R^ = R/2 um and w nN/um from
        each point's config) against kappa = t_c sqrt(E_c/(R^ w)), one line per gamma, with BWdG 1,
        JKR 1.5, DMT 2, shell theory (Eq. 1) and the Maugis-Dugdale pull-off at the contact law's
        lambda; second panel: the Maugis-Dugdale pull-off against lambda."""
        draw("plot_dpa_kappa", directory, out)

    @plot_app.command("dpa-w", short_help="Fig. 4a: F_s (nN) against w (nN/um) with JKR, DMT lines.")
    @_one_line
    def plot_dpa_w_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_dpa_w.yaml (dpa over contact.w).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/dpa_w).")] = None,
    ) -> None:
        """Fig. 4a: the pull-off force F_s (nN) against the adhesion energy w (nN/um) with pi R^ w
        (BWdG), 1.5 pi R^ w (JKR), 2 pi R^ w (DMT), the Maugis-Dugdale pull-off and the experiment's
        mean F_s/(pi R^ w) = 1.75; second panel: F_s/(pi R^ w) against w."""
        draw("plot_dpa_w", directory, out)

    @plot_app.command("dpa-contact", short_help="Fig. 6: psi, psi' against F/(pi R^ w); DMT, JKR, BWdG lines.")
    @_one_line
    def plot_dpa_contact_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Folder of one 'cellshell run dpa "
                                                  "--mode contact-radius' (configs/dpa_fig6.yaml).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/dpa_contact).")] = None,
    ) -> None:
        """Fig. 6: the relative contact radii psi = R_c/R and psi' = R_c/R_a (R_c, R_a in um from
        DIR/contact_radius.parquet) against F/(pi R^ w) (F nN; R = cell.R, R^ = R/2 um and w nN/um
        from DIR/config.yaml), in three panels with the paper's guide lines: DMT (Eq. 4) and JKR
        (Eq. 5) for E^_cell in {100..500} and {400..1200} Pa (R_a ~ R), BWdG (Eq. 6) for gamma in
        {0.6..1.4} nN/um (R_a = R); dashed where unstable; separated forces as crosses."""
        draw("plot_dpa_contact", directory, out)

    @plot_app.command("dpa-S4", short_help="Fig. S4: R_c^3 against F per gamma, equivalent JKR modulus.")
    @_one_line
    def plot_dpa_S4_cmd(
        directory: Annotated[Path, typer.Argument(metavar="DIR", help="Sweep folder of "
                                                  "configs/sweep_dpa_figS4.yaml (dpa contact-radius over cell.gamma).")],
        out: Annotated[Path | None, typer.Option("--out", "-o", metavar="STEM",
                                                 help="Output path without suffix (default DIR/plots/dpa_S4).")] = None,
    ) -> None:
        """Fig. S4: the cube of the contact radius R_c^3 (um^3) against the held pulling force F (nN),
        one line per gamma (each point's table DIR/tables/<key>/contact_radius.parquet, gamma from its
        config); right axis: the combined JKR modulus E^ = 9 pi w R^^2/(2 R_c^3) (Pa) that gives that
        contact at F = 0 (Eq. 5)."""
        draw("plot_dpa_S4", directory, out)


def _plot_group(app: typer.Typer) -> typer.Typer:
    """The app's ``plot`` sub-command group (created if the app has none yet)."""
    for info in getattr(app, "registered_groups", []):
        if info.name == "plot" and info.typer_instance is not None:
            return info.typer_instance
    plot_app = typer.Typer(help="Figures from result folders (matplotlib; PNG and PDF).",
                           no_args_is_help=True, pretty_exceptions_enable=False, rich_markup_mode=None)
    app.add_typer(plot_app, name="plot")
    return plot_app


__all__ = ["register"]
