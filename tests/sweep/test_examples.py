"""The quick sweep config runs with the real MA experiment (one point of it)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cellshell.config import load_config

from cellshell.sweep.config import load_sweep
from cellshell.sweep.runner import run_sweep

from .helpers import CONFIGS


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_quick_sweep_first_point_quasistatic(tmp_path):
    """The quick sweep runs quasi-statically: P_c is the bracket of held pressures, its width
    within solver.load_rtol, the tongue held below R_p at P_c_lo and past it at P_c_hi."""
    pytest.importorskip("cellshell.experiments.ma")
    sweep = load_sweep(CONFIGS / "sweep_ma_quick.yaml")
    assert sweep.set_["solver.method"] == "quasistatic"
    s = run_sweep(sweep, tmp_path, shard=(1, 64), backend="serial", progress=False)
    assert s.selected == 1 and s.ran["ok"] == 1, s.ran
    row = pd.read_parquet(next((tmp_path / "parts").glob("*.parquet"))).iloc[0]
    cfg = load_config(CONFIGS / "ma_quick.yaml")
    assert row["P_c_lo"] <= row["P_c"] <= row["P_c_hi"]
    assert row["P_c_hi"] - row["P_c_lo"] <= cfg.solver.load_rtol * row["P_c_hi"] + 1e-12
    assert row["L_p"] < row["R_p"]
    holds = pd.read_parquet(tmp_path / "tables" / row["key"] / "curve.parquet")
    lost = holds[holds["outcome"] == "lost"]
    assert lost["dP"].min() == pytest.approx(row["P_c_hi"]) and (lost["L_p"] >= row["R_p"]).all()


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_quick_sweep_first_point_with_real_ma(tmp_path):
    """The same point on the paper's ramp (-s solver.method=dynamic)."""
    pytest.importorskip("cellshell.experiments.ma")
    sweep = load_sweep(CONFIGS / "sweep_ma_quick.yaml")
    # shard 1/64 of the 4x4x4 grid = point 0: E_c = 5 kPa, t_c = 0.15 µm, gamma = 0 (the cheapest)
    s = run_sweep(sweep, tmp_path, shard=(1, 64), backend="serial", progress=False,
                  overrides=["solver.method=dynamic"])
    assert s.selected == 1 and s.ran["ok"] == 1, s.ran
    df = pd.read_parquet(next((tmp_path / "parts").glob("*.parquet")))
    row = df.iloc[0]
    assert (row["cell.E_c"], row["cell.t_c"], row["cell.gamma"], row["mesh.vertices"]) == (5, 0.15, 0, 642)
    # the aspirated length reached R_p = 3.5 µm, and P_c is where the recorded curve L_p(ΔP)
    # crosses it (within one recording interval of the ramp)
    assert row["L_p"] == pytest.approx(3.5, rel=0.02)
    curve = pd.read_parquet(tmp_path / "tables" / row["key"] / "curve.parquet")
    below = curve[curve["L_p"] < 3.5]
    assert len(below) > 10 and curve["L_p"].iloc[-1] >= 3.5
    assert below["dP"].max() <= row["P_c"] <= curve["dP"].iloc[-1]
    cfg = load_config(CONFIGS / "ma_quick.yaml")
    crossing = np.interp(3.5, curve["L_p"].cummax(), curve["dP"])
    assert row["P_c"] == pytest.approx(crossing, abs=cfg.ma.rate * cfg.ma.record_every + 1e-9)
    assert row["steps"] > 0 and row["wall_s"] > 0
