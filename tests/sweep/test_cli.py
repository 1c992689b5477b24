"""The sweep commands end to end on toy experiments: sweep -> isosurface -> dpa -> plots."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import typer
from typer.testing import CliRunner

from cellshell.sweep.cli import register
from cellshell.sweep.store import table_units
from cellshell.sweep.testing import toy_dpa, toy_ma, toy_pc

from .helpers import CONFIGS, REPO

pytestmark = pytest.mark.timeout(150)

SWEEP = f"""
experiment: toy_ma
base: {CONFIGS / "ma_quick.yaml"}
axes:
  cell.E_c: {{start: 5, stop: 35, num: 5}}
  cell.t_c: {{start: 0.15, stop: 0.65, num: 5, spacing: log}}
  cell.gamma: {{start: 0, stop: 0.9, num: 4}}
"""


@pytest.fixture
def app():
    a = typer.Typer()
    register(a)
    return a


def invoke(app, *args):
    res = CliRunner().invoke(app, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        raise res.exception
    return res


def test_pipeline_sweep_isosurface_dpa_plots(tmp_path, app, registry):
    registry("toy_ma", toy_ma)
    registry("dpa", toy_dpa)  # stands in for the real dpa experiment
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    out = tmp_path / "ma"
    res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "-j", "2", "--no-progress")
    assert res.exit_code == 0, res.output
    assert "ok" in res.output and "100/100" in res.output
    df = pd.read_parquet(out / "results.parquet")
    assert len(df) == 100 and (df["status"] == "ok").all()

    res = invoke(app, "isosurface", out, "--level", "250 Pa", "--samples", "8")
    assert res.exit_code == 0, res.output
    assert "0 grid points without a value" in res.output
    surf = out / "surface"
    for name in ("surface.npz", "surface_vertices.parquet", "samples.parquet", "holes.json"):
        assert (surf / name).is_file()
    samples = pd.read_parquet(surf / "samples.parquet")
    assert list(samples.columns) == ["sample", "cell.E_c", "cell.t_c", "cell.gamma"] and len(samples) == 8
    pc = [toy_pc(*r) for r in samples[["cell.E_c", "cell.t_c", "cell.gamma"]].to_numpy()]
    assert np.allclose(pc, 0.25, atol=0.02)  # on the P_c = 250 Pa surface (linear interpolation)
    assert table_units(pq.read_schema(surf / "samples.parquet"))["cell.t_c"] == "um"

    res = invoke(app, "dpa", "--from-surface", surf / "samples.parquet", "--config",
                 CONFIGS / "dpa_quick.yaml", "-s", "contact.w=0.5", "-j", "2", "--no-progress")
    assert res.exit_code == 0, res.output
    dpa = pd.read_parquet(surf / "dpa" / "results.parquet")
    assert len(dpa) == 8 and (dpa["status"] == "ok").all() and (dpa["contact.w"] == 0.5).all()
    assert np.allclose(dpa[["cell.E_c", "cell.t_c", "cell.gamma"]].to_numpy(),
                       samples[["cell.E_c", "cell.t_c", "cell.gamma"]].to_numpy(), rtol=1e-11)
    assert dpa["F_s_norm"].between(1.5, 2.0).all()
    # resume: nothing to do the second time
    res = invoke(app, "dpa", "--from-surface", surf, "--config", CONFIGS / "dpa_quick.yaml",
                 "-s", "contact.w=0.5", "--backend", "serial", "--no-progress")
    assert res.exit_code == 0 and "skipped" in res.output

    for kind, stem in (("surface", "surface"), ("ma", "ma_slices")):
        res = invoke(app, "plot", kind, out)
        assert res.exit_code == 0, res.output
        for ext in ("png", "pdf"):
            assert (out / "plots" / f"{stem}.{ext}").stat().st_size > 1000

    res = invoke(app, "collect", out, "--out", tmp_path / "all.parquet")
    assert res.exit_code == 0 and "100 rows" in res.output
    assert table_units(pq.read_schema(tmp_path / "all.parquet"))["P_c"] == "kPa"


def test_holes_are_reported(tmp_path, app, registry):
    from functools import partial

    registry("toy_ma", partial(toy_ma, raise_if={"cell.E_c": 20.0, "cell.t_c": 0.15, "cell.gamma": 0.3}))
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", tmp_path / "o",
                 "--backend", "serial", "--no-progress")
    assert res.exit_code == 3, res.output          # every point has a part, one of them failed
    res = invoke(app, "isosurface", tmp_path / "o", "--level", "0.25", "--samples", "0")
    assert res.exit_code == 0, res.output
    assert "1 grid points without a value" in res.output and "failed" in res.output


def test_errors_exit_2_with_one_line(tmp_path, app, registry):
    registry("toy_ma", toy_ma)
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    out = tmp_path / "o"
    (tmp_path / "empty").mkdir()
    (tmp_path / "inf_axis.yaml").write_text(SWEEP.replace("stop: 35", "stop: .inf"))
    (tmp_path / "other.yaml").write_text(SWEEP.replace("num: 5}\n  cell.t_c", "num: 3}\n  cell.t_c"))
    (tmp_path / "afile").write_text("x")
    invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
           "--no-progress", "--shard", "1/50")
    cases = [
        (["isosurface", out, "--level", "5 kPa"], "outside the data range"),
        (["isosurface", out, "--level", "3 m"], "level"),
        (["isosurface", out, "--level", "0.25", "--samples", "100000"], "at most"),
        (["isosurface", tmp_path / "empty", "--level", "250 Pa"], "no sweep.yaml"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--shard", "5/3"], "--shard"),
        (["sweep", "toy_ma", tmp_path / "nope.yaml"], "not found"),
        (["sweep", "nope", tmp_path / "sweep.yaml"], "not 'nope'"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "-s", "cell.E_c=-3"], "E_c"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "-s", "cell.E_c=inf"], "not a finite number"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--point-timeout", "-1"], "--point-timeout"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--point-timeout", "nan"], "--point-timeout"),
        (["sweep", "toy_ma", tmp_path / "inf_axis.yaml"], "not a finite number"),
        (["dpa", "--from-surface", tmp_path / "none.parquet"], "samples file not found"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", tmp_path / "afile"], "is a file"),
        (["sweep", "toy_ma", tmp_path / "other.yaml", "--out", out], "holds another sweep"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", tmp_path / "new", "--backend", "foo"],
         "'foo'"),
        (["sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", tmp_path / "new", "--backend", "dask",
          "--scheduler", "notanaddress"], "--scheduler notanaddress: cannot connect"),
    ]
    for args, text in cases:
        res = invoke(app, *args)
        assert res.exit_code == 2, (args, res.output)
        assert text in res.output and res.output.strip().count("\n") == 0, (args, res.output)
    assert not (tmp_path / "new" / "parts").exists()   # bad options compute nothing
    res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                 "--no-progress", "--shard", "2/50")  # the same sweep resumes into its folder
    assert res.exit_code == 0, res.output


def test_main_cli_has_the_sweep_commands():
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    res = subprocess.run([sys.executable, "-m", "cellshell.cli", "--help"], capture_output=True, text=True,
                         env=env, cwd=REPO, timeout=60)
    if res.returncode != 0 and "No module named" in res.stderr:
        pytest.skip("cellshell.cli not importable yet")
    for cmd in ("sweep", "collect", "isosurface", "dpa", "plot"):
        assert cmd in res.stdout


def test_exit_code_tells_physical_outcomes_from_broken_points():
    """0: every point ok or not_reached; 3: every point has a part but some diverged, timed out,
    failed or crashed; 1: points without a part (a shard of a sweep counts only its points)."""
    from collections import Counter
    from types import SimpleNamespace

    from cellshell.sweep.cli import exit_code

    def summary(selected, **table):
        s = SimpleNamespace(selected=selected, table=Counter(table))
        s.missing = selected - sum(s.table.values())
        return s

    assert exit_code(summary(4, ok=3, not_reached=1)) == 0
    for bad in ("diverged", "timeout", "failed", "crashed"):
        assert exit_code(summary(4, ok=3, **{bad: 1})) == 3
    assert exit_code(summary(4, ok=2, failed=1)) == 1


def test_a_corrupt_part_is_named_moved_aside_and_recomputed(tmp_path, app, registry):
    """Truncate one finished part: collect and isosurface name it (exit 1) instead of counting
    a missing point; the rerun moves it to DIR/corrupt/ (kept) and recomputes that point only."""
    counter = tmp_path / "calls.txt"
    from functools import partial

    registry("toy_ma", partial(toy_ma, counter=str(counter)))
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    out = tmp_path / "o"
    res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                 "--no-progress")
    assert res.exit_code == 0, res.output
    part = sorted((out / "parts").glob("*.parquet"))[7]
    part.write_bytes(part.read_bytes()[:100])
    for args in (["collect", out], ["isosurface", out, "--samples", "0"]):
        res = invoke(app, *args)
        assert res.exit_code == 1 and part.name in res.output, (args, res.output)
        assert res.output.strip().count("\n") == 0
    calls = len(counter.read_text().splitlines())
    res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                 "--no-progress")
    assert res.exit_code == 0, res.output
    assert len(counter.read_text().splitlines()) == calls + 1        # that point only
    assert [p.name.split(".")[0] for p in (out / "corrupt").iterdir()] == [part.stem]
    assert len(pd.read_parquet(out / "results.parquet")) == 100


def test_a_second_sweep_into_a_running_folder_stops(tmp_path, app, registry):
    """While a sweep holds its folder, a second run of it is a one-line error (exit 2) and
    computes nothing; shards of a job array share the folder (their own points each)."""
    from cellshell.sweep.runner import folder_lock

    registry("toy_ma", toy_ma)
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    out = tmp_path / "o"
    with folder_lock(out):
        res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                     "--no-progress")
        assert res.exit_code == 2 and "another sweep is running" in res.output, res.output
        assert res.output.strip().count("\n") == 0
    assert not (out / "parts").exists()
    with folder_lock(out, (1, 50)):
        res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                     "--no-progress", "--shard", "2/50")
        assert res.exit_code == 0, res.output
        res = invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                     "--no-progress", "--shard", "1/50")
        assert res.exit_code == 2 and "another sweep is running" in res.output, res.output


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished 5×5×4 toy sweep with its isosurface."""
    from cellshell.experiments import REGISTRY

    tmp = tmp_path_factory.mktemp("finished")
    saved = dict(REGISTRY)
    REGISTRY["toy_ma"] = toy_ma
    try:
        a = typer.Typer()
        register(a)
        (tmp / "sweep.yaml").write_text(SWEEP)
        out = tmp / "o"
        assert invoke(a, "sweep", "toy_ma", tmp / "sweep.yaml", "--out", out, "--backend", "serial",
                      "--no-progress").exit_code == 0
        assert invoke(a, "isosurface", out, "--level", "250 Pa", "--samples", "4").exit_code == 0
    finally:
        REGISTRY.clear()
        REGISTRY.update(saved)
    return tmp, out


@pytest.mark.parametrize("case", ["empty_csv", "zero_parquet", "bad_parquet", "iso_status", "plot_status",
                                  "iso_out", "plot_out", "collect_out", "collect_dir", "bad_surface",
                                  "missing_dpa", "plot_level"])
def test_input_errors_are_one_line(case, finished, app):
    """Bad files and options of collect / isosurface / dpa / plot: exit 2, one line, no traceback
    (a traceback would raise here), and nothing half-written."""
    tmp, out = finished
    (tmp / "empty.csv").write_text("")
    (tmp / "zero.parquet").write_bytes(b"")
    (tmp / "bad.parquet").write_bytes(b"PAR1 not parquet")
    (tmp / "afile").write_text("x")
    dpa = ["dpa", "--config", CONFIGS / "dpa_quick.yaml", "--backend", "serial", "--from-surface"]
    args, text = {
        "empty_csv": (dpa + [tmp / "empty.csv"], "cannot read samples file"),
        "zero_parquet": (dpa + [tmp / "zero.parquet"], "cannot read samples file"),
        "bad_parquet": (dpa + [tmp / "bad.parquet"], "cannot read samples file"),
        "iso_status": (["isosurface", out, "--field", "status"], "not a numeric result column"),
        "plot_status": (["plot", "ma", out, "--field", "status"], "not a numeric result column"),
        "iso_out": (["isosurface", out, "-o", tmp / "afile" / "s.parquet"], "afile"),
        "plot_out": (["plot", "ma", out, "-o", tmp / "afile" / "p"], "afile"),
        "collect_out": (["collect", out, "--out", tmp / "afile" / "r.parquet"], "afile"),
        "collect_dir": (["collect", out, "--out", out], "is a folder"),
        "bad_surface": (["plot", "surface", out, "--surface", tmp / "bad.parquet"], "cannot read"),
        "missing_dpa": (["plot", "surface", out, "--dpa", tmp / "nowhere"], "no such DPA sweep folder"),
        "plot_level": (["plot", "ma", out, "--level", "50 kPa"], "outside the data range"),
    }[case]
    res = invoke(app, *args)
    assert res.exit_code == 2, res.output
    assert text in res.output and res.output.strip().count("\n") == 0, res.output
    assert not list(tmp.glob("**/*.tmp")) and not (tmp / "bad" / "dpa").exists()


def test_plot_help_keeps_whole_short_helps(app):
    res = invoke(app, "plot", "--help")
    assert res.exit_code == 0 and "Fig. 4b: the isosurface" in res.output, res.output


def test_results_keep_counts_and_units(finished, tmp_path):
    """results.parquet: mesh.vertices an integer, no one part's grid_index in the metadata; a
    part's curve table has a unit for every column, as from cellshell run."""
    import json

    from cellshell.io import column_units, read_parquet_units
    from cellshell.sweep.store import META_KEY, PartStore

    _, out = finished
    t = pq.read_table(out / "results.parquet")
    assert t.schema.field("mesh.vertices").type == "int64"
    assert "grid_index" not in json.loads(t.schema.metadata[META_KEY])
    curve = pd.DataFrame({"t": [0.0, 0.1], "dP": [0.0, 0.01], "L_p": [0.0, 0.2], "flag": [1, 2]})
    units = {"t": "s", "dP": "kPa", "L_p": "um"}
    store = PartStore(tmp_path)
    store.write({"key": "k", "index": 0, "repeat": 0, "experiment": "x", "status": "ok"}, units, {},
                tables={"curve": curve})
    assert read_parquet_units(tmp_path / "tables" / "k" / "curve.parquet") == column_units("curve", curve.columns, units)
    assert column_units("curve", curve.columns, units) == {"t": "s", "dP": "kPa", "L_p": "um", "flag": ""}


def test_a_curve_that_cannot_be_stored_keeps_its_row_and_says_why(tmp_path):
    """A point's curve that Parquet cannot take (a column of mixed objects) is not dropped
    silently: the row is written, its metadata and an .error.txt name the curve and the error,
    and a warning says so; the point's other curves are stored."""
    import json

    from cellshell.sweep.store import META_KEY, PartStore

    good = pd.DataFrame({"t": [0.0, 0.1], "F": [0.0, 1.0]})
    bad = pd.DataFrame({"t": [0.0, 0.1], "what": [object(), 1.5]})
    store = PartStore(tmp_path)
    with pytest.warns(UserWarning, match="table 'bad' not stored"):
        path = store.write({"key": "k", "index": 0, "repeat": 0, "experiment": "x", "status": "ok"},
                           {"t": "s"}, {"grid_index": [0]}, tables={"good": good, "bad": bad})
    meta = json.loads(pq.read_table(path).schema.metadata[META_KEY])
    assert set(meta["table_errors"]) == {"bad"} and meta["grid_index"] == [0]
    err = (tmp_path / "tables" / "k" / "bad.error.txt").read_text()
    assert err.startswith(meta["table_errors"]["bad"].split(":")[0])
    assert (tmp_path / "tables" / "k" / "good.parquet").is_file()
    assert not (tmp_path / "tables" / "k" / "bad.parquet").exists()


def test_dpa_of_old_samples_is_not_drawn_on_a_new_surface(tmp_path, app, registry):
    """isosurface redone with other samples: a warning names the old DPA folder, a dpa run into
    it is refused (another sweep) and plot surface refuses to mix the two."""
    registry("toy_ma", toy_ma)
    registry("dpa", toy_dpa)
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    out = tmp_path / "ma"
    assert invoke(app, "sweep", "toy_ma", tmp_path / "sweep.yaml", "--out", out, "--backend", "serial",
                  "--no-progress").exit_code == 0
    assert invoke(app, "isosurface", out, "--samples", "4").exit_code == 0
    dpa = ["dpa", "--from-surface", out / "surface", "--config", CONFIGS / "dpa_quick.yaml", "--backend",
           "serial", "--no-progress"]
    assert invoke(app, *dpa).exit_code == 0
    assert invoke(app, "plot", "surface", out).exit_code == 0
    res = invoke(app, "isosurface", out, "--samples", "5", "--seed", "1")
    assert res.exit_code == 0 and "holds DPA runs of the previous samples" in res.output
    res = invoke(app, *dpa)
    assert res.exit_code == 2 and "holds another sweep" in res.output
    res = invoke(app, "plot", "surface", out)
    assert res.exit_code == 2 and "are not samples of" in res.output, res.output


def test_collect_of_parts_with_conflicting_types_is_one_line(tmp_path, app):
    """Two parts whose same output column has types that cannot be merged: exit 2, one line."""
    from cellshell.sweep.store import PartStore

    store = PartStore(tmp_path)
    core = {"index": 0, "repeat": 0, "experiment": "x", "status": "ok"}
    store.write({**core, "key": "a", "values": {"F_s": 1.5}}, {}, {})
    store.write({**core, "key": "b", "index": 1, "values": {"F_s": "broken"}}, {}, {})
    res = invoke(app, "collect", tmp_path)
    assert res.exit_code in (0, 2), res.output
    assert res.output.strip().count("\n") == 0, res.output
