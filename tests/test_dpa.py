"""Dual pipette aspiration: pull-off regimes against the analytic limits, symmetry, rate.

Table S2 doublets (R = 10 µm, E_c = E_cc = 30 kPa, w = 0.25 nN/µm) at 642 vertices with the
default local contact law (range h = one edge, 1.5 µm here: docs/validation.md, Contact) and
the CG tolerance of the config, 0.05 pN (see cellshell/solver/pcg.py for why not 5 pN), at
Δt = 1 ms, twice Table S2's: the κ = 9.8 doublet at 0.5 nN/s reads F̄_s = 1.8374 against
1.8372 at 0.5 ms (docs/validation.md, "DPA test set-ups"). Measured at 642 vertices (the
values illustrate what the tests bound; the bounds are theory's):

=====================================  =====  ======  ======  ==========
case                                   κ      R_c0    F̄_s     rate nN/s
=====================================  =====  ======  ======  ==========
E_c = 300 kPa, t_c = 2 µm (stiff)      31     3.19    2.027   1
t_c = 2 µm (Table S2's thickest)       9.8    3.43    1.837   0.5
t_c = 2 µm                             9.8    3.43    1.919   1
=====================================  =====  ======  ======  ==========

* JKR–DMT band (1.5 ≤ F̄_s ≤ 2, 5 % for the mesh): the local law's per-pair pull-off is DMT's
  (σ0 = w/h is small at this range), so the stiff cortex reads 2.03 even at 1 nN/s; Table
  S2's thickest cortex (κ = 9.8) lies in the band at 0.5 nN/s and so does its zero-rate
  extrapolate 2F̄_s(0.5) − F̄_s(1) = 1.755.
* Rate: F_s rises with the rate (the cortex viscosity lags): halving 1 → 0.5 nN/s lowers it by
  4.5 % at κ = 9.8; if the lag is linear in the rate, 0.25 nN/s (the paper's) lies 2.3 % above
  the zero-rate value (docs/validation.md).
* Shell regime (κ = 0.73, t_c = 0.15 µm): measured in docs/validation.md ("DPA test set-ups at
  Δt = 1 ms") and not run here: the thin doublet spreads to R_c0 ≈ 0.8 R, and its large contact
  makes a run take about 450 s, more than the CI budget leaves.
"""

import pytest
from joblib import Parallel, delayed

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.theory import F_s_norm

FIG3 = "configs/dpa_fig3_quick.yaml"
COMMON = ["solver.dt=1 ms", "dpa.rate=0.5", "adhere.max_time=10", "adhere.steady_rate=0.01", "adhere.window=2"]
BAND = (1.5 * 0.95, 2.0 * 1.05)          # JKR … DMT, 5 % for the 642-vertex mesh


def _dpa(overrides):
    res = run_experiment("dpa", load_config(FIG3, COMMON + overrides))
    assert res.status.value == "ok", res.summary()
    return res.values


@pytest.fixture(scope="module")
def runs():
    cases = {                             # the longest first: the two workers end together
        "thick": ["cell.t_c=2.0"],
        "stiff": ["cell.t_c=2.0", "cell.E_c=300", "dpa.rate=1.0"],
        "thick_fast": ["cell.t_c=2.0", "dpa.rate=1.0"],
    }
    out = Parallel(n_jobs=2)(delayed(_dpa)(o) for o in cases.values())
    return dict(zip(cases, out))


def test_thick_stiff_cortex_lies_between_jkr_and_dmt(runs):
    stiff = runs["stiff"]
    assert stiff["kappa"] > 20
    assert BAND[0] <= stiff["F_s_norm"] <= BAND[1], stiff
    assert stiff["F_s_norm"] == pytest.approx(F_s_norm(stiff["F_s"], 5.0, 0.25))


def test_table_s2_thickest_cortex_lies_between_jkr_and_dmt(runs):
    """At the ramp of 0.5 nN/s and extrapolated to zero rate from 1 and 0.5 nN/s."""
    slow, fast = runs["thick"]["F_s_norm"], runs["thick_fast"]["F_s_norm"]
    assert BAND[0] <= slow <= BAND[1]
    assert BAND[0] <= 2 * slow - fast <= BAND[1]


def test_pulloff_is_symmetric(runs):
    for v in runs.values():
        assert v["shift_A"] < 0 < v["shift_B"]
        assert abs(v["shift_A"] + v["shift_B"]) < 1e-3 * abs(v["shift_B"])


def test_pulloff_force_falls_with_the_ramp_rate_by_its_viscous_lag(runs):
    """JKR–DMT regime, 1 → 0.5 nN/s: F_s falls (the cortex lags behind a faster ramp) by less
    than 5 %; see the module docstring."""
    slow, fast = runs["thick"]["F_s"], runs["thick_fast"]["F_s"]
    assert 0.0 < fast / slow - 1 < 0.05


def test_contact_radius_mode_table(tmp_path):
    """Configuration B: each held force starts from the adhered state, its contact compared with
    the adhered one; with ``--vtk`` the adhesion and every force write a ParaView series. A
    thick-cortex Table S2 doublet, which settles within seconds."""
    cfg = load_config(FIG3, ["cell.t_c=2.0", "solver.dt=1 ms", "dpa.mode=contact-radius", "dpa.forces=0,2",
                             "dpa.hold_time=1", "adhere.max_time=10", "adhere.window=2",
                             "adhere.steady_rate=0.05"])
    res = run_experiment("dpa", cfg, out=tmp_path, vtk=True)
    for name in ("adhere", "force_0", "force_1"):
        assert (tmp_path / "vtk" / f"{name}.pvd").is_file(), name
    assert res.status.value == "ok", res.summary()
    t = res.tables["contact_radius"]
    assert list(t["F"]) == [0.0, 2.0]
    assert (t["R_c"] > 0).all() and (t["R_a"] > 0.9 * cfg.cell.R).all() and (t["R_a"] < 1.1 * cfg.cell.R).all()
    assert t["R_c"].iloc[1] <= t["R_c"].iloc[0] * 1.02


def test_pull_phase_shares_the_wall_budget_and_the_cg_tolerance():
    import time

    from cellshell.experiments.dpa import _pull_simulation

    cfg = load_config(FIG3, ["solver.wall_timeout=100"])
    sim = _pull_simulation([], cfg, wall_so_far=40.0)
    assert sim.F_res == cfg.solver.F_res == pytest.approx(5e-5)
    assert time.perf_counter() - sim.wall_start == pytest.approx(40.0, abs=1.0)
