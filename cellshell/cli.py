"""Command line: ``cellshell run EXPERIMENT``, ``cellshell config show|units`` (+ sweep commands).

Values are in canonical units (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm) or strings with units
(``-s ma.rate='25 Pa/s'``). Config mistakes print one line on stderr and exit with code 2; a run
exits 0 when its status is ``ok`` and 1 otherwise. With ``--json`` stdout carries exactly one
JSON object (the result summary); logs and progress always go to stderr.
"""

from __future__ import annotations

import contextlib
import json
import logging
import re
import sys
import time
import traceback
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

from cellshell import __version__
from cellshell.config import ConfigError, describe_fields, dump_yaml, field_units, load_config, markdown_table
from cellshell.units import UnitError, pretty_unit

UNITS_HELP = ("Values in canonical units (µm, s, nN; pressure/moduli kPa, tension nN/µm, viscosity "
              "kPa·s, friction kPa·s/µm) or strings with units like '250 Pa', '50 nm', '1 Pa*s'.")

SET_HELP = ("Override one config value, KEY=VALUE with a dotted key (repeatable), e.g. "
            "-s cell.gamma=0.4 -s ma.rate='25 Pa/s'. " + UNITS_HELP
            + " All keys and units: 'cellshell config units'.")

CONFIG_HELP = "YAML config file with any subset of sections/keys (defaults: Table 1 + Table S3 S180 set-up)."


def _keys_epilog() -> str:
    """Config keys by section with their units, for the help of commands taking --set."""
    by_section: dict[str, list[str]] = {}
    for key, unit in field_units().items():
        section, name = key.split(".", 1)
        by_section.setdefault(section, []).append(f"{name} ({pretty_unit(unit)})" if unit else name)
    lines = [f"{section}: {', '.join(names)}." for section, names in by_section.items()]
    return "Config keys (canonical unit):\n\n" + "\n\n".join(lines)


app = typer.Typer(
    name="cellshell",
    help="Cells as triangulated elastic, contractile shells (Smeets et al. 2019): micropipette and "
         "dual pipette aspiration, compression between plates, spreading on a plane, optical tweezers. " + UNITS_HELP,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
config_app = typer.Typer(help="Inspect the resolved configuration and its units.", no_args_is_help=True,
                         pretty_exceptions_enable=False, rich_markup_mode=None)
app.add_typer(config_app, name="config")

log = logging.getLogger("cellshell")


def fail(message: str, code: int = 2) -> NoReturn:
    """Print one error line on stderr and exit (no traceback). ConfigError text is printed as is."""
    line = message if message.startswith("config error:") else f"error: {message}"
    typer.echo(line, err=True)
    raise typer.Exit(code)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"cellshell {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                                help="Print the version and exit.")] = False) -> None:
    """Cells as triangulated elastic, contractile shells (Smeets et al. 2019)."""


def _load(config: Path | None, overrides: list[str]):
    try:
        return load_config(config, overrides)
    except (ConfigError, UnitError) as exc:
        fail(str(exc))


def _default_out(experiment: str) -> Path:
    """Claim a new folder results/<experiment>-<stamp>[-n] (created here, atomically, so two runs
    started in the same second never share one)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    Path("results").mkdir(exist_ok=True)
    out, n = Path("results") / f"{experiment}-{stamp}", 2
    while True:
        try:
            out.mkdir()
            return out
        except FileExistsError:
            out = Path("results") / f"{experiment}-{stamp}-{n}"
            n += 1


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "table"


def _write_outputs(out: Path, experiment: str, result: Any) -> None:
    from cellshell.io import column_units, write_json, write_parquet

    write_json(result.summary(), out / "summary.json")
    units = dict(getattr(result, "units", {}) or {})
    if units:
        write_json(units, out / "units.json")
    meta = {"experiment": experiment, "cellshell_version": __version__}
    for name, df in (getattr(result, "tables", {}) or {}).items():
        write_parquet(df, out / f"{_safe_name(name)}.parquet", column_units(name, df.columns, units),
                      {**meta, "table": name})


def _human_summary(summary: dict[str, Any], units: dict[str, str], out: Path) -> str:
    lines = [f"status: {summary.get('status')}"]
    if summary.get("message"):
        lines.append(f"message: {summary['message']}")
    for k, v in summary.items():
        if k in ("status", "message"):
            continue
        unit = units.get(k, "")
        if v is None:                       # NaN in the result: no value, so no unit either
            lines.append(f"{k}: n/a")
            continue
        shown = f"{v:.6g}" if isinstance(v, float) else str(v)
        lines.append(f"{k}: {shown}{' ' + pretty_unit(unit) if unit not in ('', '1') else ''}")
    lines.append(f"output: {out}")
    return "\n".join(lines)


EXPERIMENT_HELP = "relax | ma | adhere | dpa | compress | spread | tweezers (or any registered experiment)."
OUT_HELP = "Output folder (default results/<experiment>-<timestamp>)."
JSON_HELP = "Print exactly one JSON object (the result summary) on stdout; logs go to stderr."
VTK_HELP = "Write VTK frames (.vtu + .pvd for ParaView, lengths in µm); frame spacing: output.vtk_every (s)."
MODE_HELP = "dpa only: pulloff | contact-radius (same as -s dpa.mode=...)."
FORCES_HELP = ("dpa, compress and tweezers: forces in nN, comma-separated, e.g. 0,1,2 (same as -s <experiment>.forces=...; "
               "dpa: pulling, compress: on the top plate, positive compresses, tweezers: on the bead, outward).")


@app.command("run", epilog=_keys_epilog())
def run(
    experiment: Annotated[str, typer.Argument(metavar="EXPERIMENT", help=EXPERIMENT_HELP)],
    config: Annotated[Path | None, typer.Option("--config", "-c", metavar="FILE", help=CONFIG_HELP)] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", "-s", metavar="KEY=VALUE", help=SET_HELP)] = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", metavar="DIR", help=OUT_HELP)] = None,
    json_out: Annotated[bool, typer.Option("--json", help=JSON_HELP)] = False,
    vtk: Annotated[bool, typer.Option("--vtk", help=VTK_HELP)] = False,
    mode: Annotated[str | None, typer.Option("--mode", metavar="MODE", help=MODE_HELP)] = None,
    forces: Annotated[str | None, typer.Option("--forces", metavar="F1,F2,...", help=FORCES_HELP)] = None,
    verbose: Annotated[bool, typer.Option("--verbose", "-v", help="Debug logging on stderr.")] = False,
) -> None:
    """Run one experiment and write summary.json, <table>.parquet (with units) and config.yaml to OUT.

    Exit code 0 when the status is ok, 1 otherwise (not_reached, diverged, timeout, failed), 2 for
    a bad command line or config.
    """
    from cellshell import experiments

    if experiment not in experiments.REGISTRY:
        fail(f"unknown experiment {experiment!r}; known: {', '.join(sorted(experiments.REGISTRY))}")
    overrides = list(set_ or [])
    if mode is not None and experiment != "dpa":
        fail(f"--mode applies to the dpa experiment only (got experiment {experiment!r})")
    if forces is not None and experiment not in ("dpa", "compress", "tweezers"):
        fail(f"--forces applies to the dpa, compress and tweezers experiments only (got experiment {experiment!r})")
    if mode is not None:
        overrides.append(f"dpa.mode={mode}")
    if forces is not None:
        overrides.append(f"{experiment}.forces={forces}")
    cfg = _load(config, overrides)

    try:
        out = _default_out(experiment) if out is None else out
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        fail(f"cannot create output folder {str(out or Path('results'))!r}: {exc.strerror or exc}")
    (out / "config.yaml").write_text(dump_yaml(cfg), encoding="utf-8")

    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s: %(message)s", "%H:%M:%S"))
    old_level = log.level
    log.addHandler(handler)
    log.setLevel(logging.DEBUG if verbose else logging.INFO)
    log.info("running %s -> %s", experiment, out)
    try:
        # nothing but the summary may reach stdout with --json: stray prints go to stderr
        with contextlib.redirect_stdout(sys.stderr) if json_out else contextlib.nullcontext():
            result = experiments.run_experiment(experiment, cfg, out=out, vtk=vtk)
            _write_outputs(out, experiment, result)
        summary, units, code = result.summary(), dict(result.units or {}), 0 if result.status == "ok" else 1
    except (ConfigError, UnitError) as exc:
        fail(str(exc))
    except Exception as exc:  # a failing run still leaves a summary (and a traceback on stderr)
        traceback.print_exc(file=sys.stderr)
        summary = {"status": "failed", "message": f"{type(exc).__name__}: {exc}"}
        units, code = {}, 1
        from cellshell.io import write_json
        write_json(summary, out / "summary.json")
    finally:
        log.removeHandler(handler)
        log.setLevel(old_level)

    if json_out:
        typer.echo(json.dumps(summary))
    else:
        typer.echo(_human_summary(summary, units, out))
    raise typer.Exit(code)


@config_app.command("show", epilog=_keys_epilog())
def config_show(
    config: Annotated[Path | None, typer.Option("--config", "-c", metavar="FILE", help=CONFIG_HELP)] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", "-s", metavar="KEY=VALUE", help=SET_HELP)] = None,
) -> None:
    """Print the resolved config as YAML in canonical units (units and meaning as comments)."""
    cfg = _load(config, list(set_ or []))
    typer.echo(dump_yaml(cfg), nl=False)


@config_app.command("units")
def config_units(
    markdown: Annotated[bool, typer.Option("--markdown", help="Print the config reference table (docs/config.md).")] = False,
) -> None:
    """List every config key with its canonical unit, default and meaning."""
    if markdown:
        typer.echo(markdown_table(), nl=False)
        return
    docs = describe_fields()
    kw = max(len(d.key) for d in docs)
    uw = max(len(pretty_unit(d.unit)) for d in docs)
    for d in docs:
        unit = pretty_unit(d.unit) if d.unit else "-"
        typer.echo(f"{d.key:<{kw}}  {unit:<{uw}}  {d.description}")


try:  # sweep, isosurface, dpa, collect, plot (provided by cellshell.sweep)
    from cellshell.sweep.cli import register as _reg_sweep
except ImportError as _exc:  # not written yet, or broken: say so on stderr, keep the core CLI working
    if getattr(_exc, "name", None) not in ("cellshell.sweep.cli", "cellshell.sweep"):
        print(f"warning: sweep commands unavailable: {_exc}", file=sys.stderr)
else:
    _reg_sweep(app)


def main() -> None:
    """Console-script entry point (``cellshell``)."""
    app(prog_name="cellshell")


if __name__ == "__main__":
    main()
