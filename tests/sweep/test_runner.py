"""Runner: local (loky) and dask backends agree; failures, crashes and hangs are recorded."""

from __future__ import annotations

import json
from functools import partial

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from cellshell.sweep.runner import run_sweep
from cellshell.sweep.store import collect, table_units
from cellshell.sweep.testing import toy_ma, toy_pc

from .helpers import toy_sweep

# corner points of the 2x2x2 grid used as fault triggers
RAISE_AT = {"cell.E_c": 5.0, "cell.t_c": 0.15, "cell.gamma": 0.0}
EXIT_AT = {"cell.E_c": 35.0, "cell.t_c": 0.65, "cell.gamma": 0.9}
DIVERGE_AT = {"cell.E_c": 35.0, "cell.t_c": 0.15, "cell.gamma": 0.0}

pytestmark = pytest.mark.timeout(120)


def _faulty():
    return partial(toy_ma, raise_if=RAISE_AT, exit_if=EXIT_AT, diverge_if=DIVERGE_AT)


def _check_faulty_table(df):
    assert len(df) == 8 and df["key"].is_unique
    by = {tuple(r[["cell.E_c", "cell.t_c", "cell.gamma"]]): r for _, r in df.iterrows()}
    bad = by[tuple(RAISE_AT.values())]
    assert bad["status"] == "failed" and "RuntimeError: toy experiment asked to fail" in bad["message"]
    dead = by[tuple(EXIT_AT.values())]
    assert dead["status"] == "crashed" and "exited with code 1" in dead["message"]
    assert by[tuple(DIVERGE_AT.values())]["status"] == "diverged"
    ok = df[df["status"] == "ok"]
    assert len(ok) == 5
    expect = [toy_pc(e, t, g) for e, t, g in ok[["cell.E_c", "cell.t_c", "cell.gamma"]].to_numpy()]
    assert np.allclose(ok["P_c"], expect, rtol=0, atol=1e-12)
    assert (ok["steps"] == 100).all() and (df["wall_s"] >= 0).all()
    assert (df["version"] != "").all() and df["finished_at"].str.endswith("+00:00").all()


def test_local_and_dask_give_the_same_table(tmp_path, registry):
    registry("toy", _faulty())
    tables = {}
    for backend in ("local", "dask"):
        s = run_sweep(toy_sweep(), tmp_path / backend, backend=backend, jobs=2, progress=False)
        assert s.missing == 0 and s.ran["ok"] == 5 and s.ran["failed"] == s.ran["crashed"] == 1
        tables[backend] = df = pd.read_parquet(tmp_path / backend / "results.parquet")
        _check_faulty_table(df)
    cols = ["key", "index", "status", "cell.E_c", "cell.t_c", "cell.gamma", "P_c", "L_p", "steps"]
    pd.testing.assert_frame_equal(tables["local"][cols], tables["dask"][cols])
    # the failing point's traceback is kept
    key = tables["local"].loc[tables["local"]["status"] == "failed", "key"].item()
    assert "RuntimeError" in (tmp_path / "local" / "logs" / f"{key}.log").read_text()


def test_part_schema_units_and_collect(tmp_path, registry, capfd):
    registry("toy", partial(toy_ma, say="hello from a point"))
    run_sweep(toy_sweep((2, 1, 1)), tmp_path, backend="serial", progress=False, collect_results=False)
    assert "hello from a point" not in capfd.readouterr().out  # point output goes to its log
    parts = sorted((tmp_path / "parts").glob("*.parquet"))
    log = (tmp_path / "logs" / f"{parts[0].stem}.out").read_text()
    assert log.count("hello from a point") == 2
    assert len(parts) == 2 and not list((tmp_path / "parts").glob(".*tmp"))
    schema = pq.read_schema(parts[0])
    assert str(schema.field("P_c").type) == "double" and str(schema.field("steps").type) == "int64"
    assert str(schema.field("status").type) == "string"
    units = table_units(schema)
    assert units["P_c"] == "kPa" and units["cell.E_c"] == "kPa" and units["cell.t_c"] == "um"
    assert units["cell.gamma"] == "nN/um" and units["wall_s"] == "s"
    assert (tmp_path / "tables" / parts[0].stem / "curve.parquet").is_file()
    out = collect(tmp_path, tmp_path / "all.parquet")
    df = pd.read_parquet(out)
    assert len(df) == 2 and list(df["index"]) == [0, 1]
    assert table_units(pq.read_schema(out))["P_c"] == "kPa"
    cfg = json.loads(df["config_json"][0])
    assert cfg["cell"]["E_c"] == df["cell.E_c"][0] and cfg["mesh"]["vertices"] == 642


def test_dead_worker_without_guard_blames_only_its_point(tmp_path, registry):
    """guard=False: the loky worker itself dies; only the dying point is recorded crashed, and
    a hanging point is killed by the point timeout."""
    hang_at = {"cell.E_c": 5.0, "cell.t_c": 0.15, "cell.gamma": 0.9}
    registry("toy", partial(toy_ma, exit_if=EXIT_AT, hang_if=hang_at, sleep=0.05))
    s = run_sweep(toy_sweep(), tmp_path, backend="local", jobs=2, guard=False, point_timeout=3,
                  progress=False)
    df = pd.read_parquet(s.results)
    assert s.missing == 0 and len(df) == 8
    st = dict(zip(zip(df["cell.E_c"], df["cell.t_c"], df["cell.gamma"]), df["status"]))
    assert st[tuple(EXIT_AT.values())] == "crashed"
    assert st[tuple(hang_at.values())] == "timeout"
    assert sum(v == "ok" for v in st.values()) == 6


def test_rerun_skips_and_retry_reruns(tmp_path, registry, tmp_path_factory):
    counter = tmp_path_factory.mktemp("c") / "calls.txt"
    registry("toy", partial(toy_ma, raise_if=RAISE_AT, counter=str(counter)))
    run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False)
    assert len(counter.read_text().splitlines()) == 8
    s = run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False)
    assert s.skipped == 8 and sum(s.ran.values()) == 0
    assert len(counter.read_text().splitlines()) == 8
    s = run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False, retry=("failed",))
    assert s.ran == {"failed": 1} and len(counter.read_text().splitlines()) == 9


def test_dask_worker_death_is_recorded_crashed(tmp_path, registry):
    registry("toy", partial(toy_ma, exit_if=EXIT_AT))
    s = run_sweep(toy_sweep(), tmp_path, backend="dask", jobs=2, guard=False, progress=False)
    df = pd.read_parquet(s.results)
    assert s.missing == 0 and sorted(df["status"]) == ["crashed"] + ["ok"] * 7
    assert "dask worker died" in df.loc[df["status"] == "crashed", "message"].item()


def test_unloadable_experiment_fails_fast(tmp_path, registry):
    from cellshell.sweep.config import SweepError

    registry("toy", "cellshell.no_such_module:run")
    with pytest.raises(SweepError, match="cannot load experiment 'toy'"):
        run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False)
    assert not list(tmp_path.glob("parts/*.parquet"))


def test_a_point_stops_when_its_sweep_process_is_gone():
    """kill -9 of the sweep leaves its workers' points orphaned: a guarded point whose sweep
    process no longer exists is killed within about a second, not run to its end."""
    import os
    import socket
    import subprocess
    import time

    from cellshell.sweep.runner import OWNER_POLL, Task, run_guarded

    dead = subprocess.Popen(["true"])
    dead.wait()
    task = Task("k", 0, "toy_ma", partial(toy_ma, sleep=30.0), {"cell": {"E_c": 15.0}}, guard=True,
                owner=(socket.gethostname(), dead.pid))
    t0 = time.perf_counter()
    out = run_guarded(task)
    assert out["status"] == "crashed" and "sweep process died" in out["message"]
    assert time.perf_counter() - t0 < 5 * OWNER_POLL
    alive = Task("k", 0, "toy_ma", partial(toy_ma, sleep=0.0), {}, owner=(socket.gethostname(), os.getpid()))
    assert run_guarded(alive)["status"] != "crashed"


def test_a_local_sweep_leaves_joblib_parallel_usable(tmp_path, registry):
    """The local backend runs its own loky pool: joblib.Parallel later in the same process (a
    notebook, a test module's pool) would otherwise pick up loky's process-wide executor and
    fail on it (AttributeError: _temp_folder_manager)."""
    from joblib import Parallel, delayed

    registry("toy", toy_ma)
    s = run_sweep(toy_sweep((2, 1, 1)), tmp_path / "s", backend="local", jobs=2, guard=False, progress=False)
    assert s.ran["ok"] == 2
    assert Parallel(n_jobs=2)(delayed(abs)(-i) for i in range(4)) == [0, 1, 2, 3]


def test_a_killed_writers_temp_file_is_removed_not_read(tmp_path, registry):
    """A temp part left by a writer killed mid-write is not a part, and a rerun removes it;
    a shard (the folder shared with other writers) leaves it alone."""
    registry("toy", toy_ma)
    run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False)
    parts = tmp_path / "parts"
    stale = parts / f".{next(parts.glob('*.parquet')).name}.4242.tmp"
    stale.write_bytes(b"PAR1 cut short")
    s = run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False, shard=(1, 2))
    assert s.skipped == s.selected and stale.exists()
    s = run_sweep(toy_sweep(), tmp_path, backend="serial", progress=False)
    assert s.skipped == 8 and not stale.exists()
    assert len(pd.read_parquet(collect(tmp_path))) == 8
