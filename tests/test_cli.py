"""Command line: clean one-line errors (exit 2), ``run`` with a toy experiment, ``config`` commands."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
import yaml
from typer.testing import CliRunner

from cellshell.cli import app
from cellshell.config import canonical_dict, field_units, load_config

runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, list(args))


def _assert_clean_error(result, *words):
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert "Traceback" not in result.output
    err = result.stderr.strip()
    assert len(err.splitlines()) == 1, err
    assert "error:" in err
    for w in words:
        assert w in err, err
    assert result.stdout == ""


@pytest.mark.parametrize("override, words", [
    ("cell.gama=0.4", ["cell.gama", "unknown key", "did you mean 'gamma'"]),
    ("cell.E_c=-5", ["cell.E_c", "-5", "> 0", "kPa"]),
    ("cell.E_c=3 m", ["cell.E_c", "'3 m'", "length", "pressure in kPa"]),
    ("mesh.vertices=1000", ["mesh.vertices", "1000", "642, 2562, 10242, 40962"]),
    ("ma.R_p=7", ["ma.R_p = 7 µm", "cell.R = 6 µm"]),
    ("dpa.mode=sideways", ["dpa.mode", "'sideways'", "'pulloff' or 'contact-radius'"]),
    ("gamma", ["expected KEY=VALUE"]),
])
def test_bad_config_exits_2_with_one_line(override, words, toy_experiment):
    _assert_clean_error(invoke("run", "toy", "-s", override), *words)
    _assert_clean_error(invoke("config", "show", "--set", override), *words)


def test_missing_config_file(tmp_path):
    _assert_clean_error(invoke("run", "relax", "-c", str(tmp_path / "nope.yaml")), "nope.yaml", "not found")


def test_unknown_experiment_lists_known_ones():
    _assert_clean_error(invoke("run", "aspirate"), "unknown experiment 'aspirate'", "dpa", "ma", "relax")


def test_mode_and_forces_only_for_dpa(toy_experiment):
    _assert_clean_error(invoke("run", "toy", "--mode", "pulloff"), "dpa")


def test_run_json_writes_outputs(tmp_path, toy_experiment):
    import pyarrow.parquet as pq

    out = tmp_path / "run"
    result = invoke("run", "toy", "-s", "ma.rate=25 Pa/s", "-s", "cell.E_c=20", "--json", "-o", str(out))
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)  # exactly one JSON object, nothing else
    assert summary == {"status": "ok", "P_c": 0.2, "steps": 5, "missing": None, "mode": "pulloff",
                       "n_forces": 0}
    assert "stray print" in result.stderr
    assert json.loads((out / "summary.json").read_text()) == summary
    assert json.loads((out / "units.json").read_text())["P_c"] == "kPa"
    schema = pq.read_schema(out / "curve.parquet")
    units = json.loads(schema.metadata[b"cellshell.units"])
    assert units == {"t": "s", "dP": "kPa", "L_p": "um"}
    assert json.loads(schema.metadata[b"experiment"]) == "toy"
    resolved = load_config(out / "config.yaml")
    assert resolved.ma.rate == 0.025 and resolved.cell.E_c == 20.0
    assert not (out / "vtk").exists()


def test_run_human_output_and_default_out(tmp_path, monkeypatch, toy_experiment):
    monkeypatch.chdir(tmp_path)
    result = invoke("run", "toy", "--vtk")
    assert result.exit_code == 0, result.output
    assert "status: ok" in result.stdout and "P_c: 0.15 kPa" in result.stdout
    (out,) = (tmp_path / "results").iterdir()
    assert out.name.startswith("toy-")
    assert (out / "vtk" / "cell.pvd").is_file() and (out / "vtk" / "cell_000001.vtu").is_file()


def test_default_out_folders_are_claimed_atomically(tmp_path, monkeypatch):
    """Runs started in the same second (two at once on a 2-core laptop) get separate folders."""
    from concurrent.futures import ThreadPoolExecutor

    from cellshell import cli

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(cli.time, "strftime", lambda fmt: "20261215-000000")
    with ThreadPoolExecutor(8) as pool:
        outs = list(pool.map(lambda _: cli._default_out("dpa"), range(16)))
    assert len(set(outs)) == 16 and all(o.is_dir() for o in outs)
    assert sorted(o.name for o in (tmp_path / "results").iterdir()) == sorted(o.name for o in outs)


def test_run_not_ok_exits_1_and_still_prints_json(tmp_path, toy_experiment):
    result = invoke("run", "toy", "-s", "cell.gamma=0", "--json", "-o", str(tmp_path))
    assert result.exit_code == 1
    summary = json.loads(result.stdout)
    assert summary["status"] == "not_reached" and summary["message"] == "toy: gamma is zero"


def test_run_crash_exits_1_with_failed_summary(tmp_path, toy_experiment):
    result = invoke("run", "toy_crash", "--json", "-o", str(tmp_path))
    assert result.exit_code == 1
    summary = json.loads(result.stdout)
    assert summary == {"status": "failed", "message": "RuntimeError: toy experiment blew up"}
    assert "Traceback" in result.stderr  # a real failure keeps its traceback, on stderr
    assert json.loads((tmp_path / "summary.json").read_text()) == summary


def test_dpa_mode_and_forces_map_to_overrides(tmp_path, toy_experiment):
    # toy_experiment registers the toy under "dpa" too
    result = invoke("run", "dpa", "--mode", "contact-radius", "--forces", "0,1,2.5", "--json", "-o", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["mode"] == "contact-radius"
    cfg = load_config(tmp_path / "config.yaml")
    assert cfg.dpa.mode == "contact-radius" and cfg.dpa.forces == [0.0, 1.0, 2.5]


def test_config_show_round_trips(tmp_path):
    result = invoke("config", "show", "-s", "ma.rate=25 Pa/s", "-s", "contact.h0=40 nm")
    assert result.exit_code == 0
    assert "# [kPa/s]" in result.stdout
    p = tmp_path / "shown.yaml"
    p.write_text(result.stdout, encoding="utf-8")
    expected = load_config(overrides=["contact.h0=0.04"])
    assert canonical_dict(load_config(p)) == canonical_dict(expected)
    assert yaml.safe_load(result.stdout)["contact"]["h0"] == 0.04


def test_config_units_lists_every_key():
    result = invoke("config", "units")
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert len(lines) == len(field_units())
    assert any(line.startswith("cell.E_c") and "kPa" in line for line in lines)
    assert invoke("config", "units", "--markdown").stdout.startswith("| key | default | unit |")


def test_help_texts_mention_units():
    text = invoke("run", "--help").stdout
    assert "250 Pa" in text and "kPa" in text and "µm" in text
    assert "E_c (kPa)" in text  # key list generated from field_units
    assert invoke("--help").exit_code == 0


def test_subprocess_entry_points(repo_root):
    env = {**os.environ, "PYTHONPATH": str(repo_root)}
    bad = subprocess.run([sys.executable, "-m", "cellshell.cli", "run", "relax", "-s", "cell.gama=0.4"],
                         capture_output=True, text=True, env=env, cwd=repo_root, timeout=120)
    assert bad.returncode == 2
    assert bad.stdout == ""
    assert "Traceback" not in bad.stderr
    assert bad.stderr.strip().splitlines()[-1].startswith("config error: cell.gama: unknown key; did you mean 'gamma'?")
    ok = subprocess.run([sys.executable, "cli.py", "config", "show", "-s", "cell.E_c=250 Pa"],
                        capture_output=True, text=True, env=env, cwd=repo_root, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert yaml.safe_load(ok.stdout)["cell"]["E_c"] == 0.25


def test_ci_script_runs_the_readme_test_command(repo_root, tmp_path):
    """.ci/run runs the README's test command and passes pytest's exit codes through, except 5
    (no tests collected), which counts as success: run for real (its install step left out) on
    a passing, a failing and an empty selection."""
    script = repo_root / ".ci" / "run"
    assert os.access(script, os.X_OK)
    text = script.read_text()
    readme = (repo_root / "README.md").read_text(encoding="utf-8")
    assert 'pip install -e ".[test]" && python -m pytest -q' in readme
    assert 'python -m pip install --quiet -e ".[test]"' in text
    (tmp_path / ".ci").mkdir()
    local = tmp_path / ".ci" / "run"
    local.write_text(text.replace('python -m pip install --quiet -e ".[test]"', "true"))
    local.chmod(0o755)
    (tmp_path / "test_pass.py").write_text("def test_ok():\n    assert True\n")
    (tmp_path / "test_fail.py").write_text("def test_bad():\n    assert False\n")
    for args, code in ((["test_pass.py"], 0), (["test_fail.py"], 1), (["test_pass.py", "-k", "nothing"], 0)):
        res = subprocess.run([str(local), "-p", "no:cacheprovider", *args], capture_output=True, text=True,
                             cwd=tmp_path, timeout=300)
        assert res.returncode == code, (args, res.stdout[-500:], res.stderr[-500:])
    assert "exit code 5" in res.stderr


def test_human_summary_shows_units_only_with_values(tmp_path):
    """A missing value prints n/a (not 'None kPa'), a count prints no unit '1'."""
    from cellshell.cli import _human_summary

    text = _human_summary({"status": "not_reached", "P_c": None, "steps": 10, "L_p": 1.5},
                          {"P_c": "kPa", "steps": "1", "L_p": "um"}, tmp_path)
    lines = text.splitlines()
    assert "P_c: n/a" in lines and "steps: 10" in lines and "L_p: 1.5 µm" in lines
