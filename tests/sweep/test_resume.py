"""A sweep killed with SIGKILL part-way resumes: finished points are kept and not recomputed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pandas as pd
import pytest

from .helpers import CONFIGS, REPO

SCRIPT = textwrap.dedent("""
    import sys
    from functools import partial
    from cellshell.experiments import register
    from cellshell.sweep.testing import toy_ma

    if __name__ == "__main__":
        register("toy_ma", partial(toy_ma, sleep=0.25, counter=sys.argv[1]))
        import typer
        from cellshell.sweep.cli import register as add_commands

        app = typer.Typer()
        add_commands(app)
        app(["sweep", "toy_ma", sys.argv[2], "--out", sys.argv[3], "--jobs", "2"], prog_name="cellshell")
""")

SWEEP = f"""
experiment: toy_ma
base: {CONFIGS / "ma_quick.yaml"}
axes:
  cell.E_c: {{start: 5, stop: 35, num: 3}}
  cell.t_c: {{start: 0.15, stop: 0.65, num: 3}}
  cell.gamma: {{start: 0, stop: 0.9, num: 2}}
"""


def _start(tmp_path, counter):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    return subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(counter), str(tmp_path / "sweep.yaml"), str(tmp_path / "out")],
        env=env, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
    )


@pytest.mark.timeout(150)
def test_sigkill_then_resume(tmp_path):
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    parts = tmp_path / "out" / "parts"
    first = tmp_path / "calls1.txt"
    proc = _start(tmp_path, first)
    deadline = time.time() + 90
    while time.time() < deadline and len(list(parts.glob("*.parquet"))) < 5:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the whole job: parent and its workers
    proc.wait(10)
    before = {p.name: p.stat().st_mtime_ns for p in parts.glob("*.parquet")}
    assert 5 <= len(before) < 18, "kill came too late to test a resume"
    # a write cut by the kill may leave its temp file; it is not a part (not *.parquet)
    assert all(p.name.endswith(".tmp") for p in parts.glob(".*"))

    second = tmp_path / "calls2.txt"
    proc = _start(tmp_path, second)
    out, err = proc.communicate(timeout=90)
    assert proc.returncode == 0, err.decode()[-2000:]
    after = {p.name: p.stat().st_mtime_ns for p in parts.glob("*.parquet")}
    assert len(after) == 18
    assert not list(parts.glob(".*"))  # the resumed run removed what the killed writers left
    assert all(after[n] == t for n, t in before.items())  # finished parts untouched
    # the rerun computed exactly the points that had no part
    assert len(second.read_text().splitlines()) == 18 - len(before)
    df = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert len(df) == 18 and (df["status"] == "ok").all() and df["key"].is_unique
    assert sorted(df["index"]) == list(range(18))
    assert "skipped (had a part)" in out.decode()
