"""Dual pipette aspiration: pull-off regimes against the analytic limits, symmetry, rate.

Table S2 doublets (R = 10 µm, E_c = E_cc = 30 kPa, w = 0.25 nN/µm) at 642 vertices with the
default local contact law (range h = one edge, 1.5 µm here: docs/validation.md, Contact) and
the CG tolerance of the config, 0.05 pN (see cellshell/solver/pcg.py for why not 5 pN), with
the adaptive step (solver.adaptive, dx_tol = 0.1 nm), which one run checks against Table S2's
fixed step. Measured at 642 vertices (the values illustrate what the tests bound; the bounds
are theory's):

===========================================  =====  ======  ======  ==========
case                                         κ      R_c0    F̄_s     rate nN/s
===========================================  =====  ======  ======  ==========
E_c = 300 kPa, t_c = 2 µm (stiff)            31     3.19    2.03    1
t_c = 2 µm (Table S2's thickest)             9.8    3.43    1.792   0.25
t_c = 2 µm                                   9.8    3.43    1.844   0.5
t_c = 2 µm, fixed Δt = 1 ms                  9.8    3.43    1.837   0.5
t_c = 0.15 µm                                0.73   9.09    3.46    0.5
t_c = 0.15 µm, γ = 0.3 nN/µm                 0.73   7.58    2.95    1
===========================================  =====  ======  ======  ==========

* JKR–DMT band (1.5 ≤ F̄_s ≤ 2, 5 % for the mesh): the local law's per-pair pull-off is DMT's
  (σ0 = w/h is small at this range), so the stiff cortex reads 2.03; Table S2's thickest
  cortex (κ = 9.8) lies in the band at the paper's 0.25 nN/s and so does its zero-rate
  extrapolate 2F̄_s(0.25) − F̄_s(0.5) = 1.74.
* Rate: F_s rises with the rate (the cortex viscosity lags): doubling 0.25 → 0.5 nN/s raises
  it by 2.9 % at κ = 9.8, and 0.5 → 1 nN/s by 20 % at κ = 0.73 (docs/validation.md), so the
  shell-regime values are upper bounds of the quasi-static ones.
* Shell regime: F̄_s > 2 at κ = 0.73, lowered by tension.
"""

import pytest
from joblib import Parallel, delayed

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.theory import F_s_norm

FIG3 = "configs/dpa_fig3_quick.yaml"
COMMON = ["solver.adaptive=true", "dpa.rate=0.5", "adhere.max_time=10", "adhere.steady_rate=0.01",
          "adhere.window=2"]
THIN = ["cell.t_c=0.15", "adhere.max_time=60"]     # the thin doublets spread for ~8 s
BAND = (1.5 * 0.95, 2.0 * 1.05)          # JKR … DMT, 5 % for the 642-vertex mesh


def _dpa(overrides):
    res = run_experiment("dpa", load_config(FIG3, COMMON + overrides))
    assert res.status.value == "ok", res.summary()
    return res.values


@pytest.fixture(scope="module")
def runs():
    cases = {                             # the longest first: the two workers end together
        "thick_fixed": ["cell.t_c=2.0", "solver.adaptive=false", "solver.dt=1 ms"],
        "thin": THIN,
        "thin_tension": THIN + ["cell.gamma=0.3", "dpa.rate=1.0"],
        "thick_slow": ["cell.t_c=2.0", "dpa.rate=0.25"],
        "thick": ["cell.t_c=2.0"],
        "thick_tight": ["cell.t_c=2.0", "solver.dx_tol=5e-5"],
        "stiff": ["cell.t_c=2.0", "cell.E_c=300", "dpa.rate=1.0"],
    }
    out = Parallel(n_jobs=2)(delayed(_dpa)(o) for o in cases.values())
    return dict(zip(cases, out))


def test_thick_stiff_cortex_lies_between_jkr_and_dmt(runs):
    stiff = runs["stiff"]
    assert stiff["kappa"] > 20
    assert BAND[0] <= stiff["F_s_norm"] <= BAND[1], stiff
    assert stiff["F_s_norm"] == pytest.approx(F_s_norm(stiff["F_s"], 5.0, 0.25))


def test_table_s2_thickest_cortex_lies_between_jkr_and_dmt(runs):
    """At the paper's ramp of 0.25 nN/s and extrapolated to zero rate from 0.5 and 0.25 nN/s."""
    slow, fast = runs["thick_slow"]["F_s_norm"], runs["thick"]["F_s_norm"]
    assert BAND[0] <= slow <= BAND[1]
    assert BAND[0] <= 2 * slow - fast <= BAND[1]


def test_thin_cortex_is_in_the_shell_regime_and_tension_lowers_it(runs):
    thin, tense = runs["thin"], runs["thin_tension"]
    assert thin["kappa"] < 1
    assert thin["F_s_norm"] > 2.0, thin
    assert tense["F_s_norm"] < thin["F_s_norm"]          # even pulled twice as fast
    assert runs["stiff"]["F_s_norm"] < 0.8 * thin["F_s_norm"]


def test_pulloff_is_symmetric(runs):
    for v in runs.values():
        assert v["shift_A"] < 0 < v["shift_B"]
        assert abs(v["shift_A"] + v["shift_B"]) < 1e-3 * abs(v["shift_B"])


def test_pulloff_force_falls_with_the_ramp_rate_by_its_viscous_lag(runs):
    """JKR–DMT regime, 0.5 → 0.25 nN/s: F_s falls (the cortex lags behind a faster ramp) by less
    than 5 %; see the module docstring."""
    slow, fast = runs["thick_slow"]["F_s"], runs["thick"]["F_s"]
    assert 0.0 < fast / slow - 1 < 0.05


def test_the_adaptive_step_agrees_with_the_fixed_step_and_with_half_its_tolerance(runs):
    """F_s and R_c0 of the adaptive step against Table S2's Δt doubled (1 ms, converged to
    0.02 % against 0.5 ms: docs/validation.md) within 1 %, and halving dx_tol moves F_s < 1 %."""
    fixed, adaptive, tight = runs["thick_fixed"], runs["thick"], runs["thick_tight"]
    assert abs(adaptive["F_s"] / fixed["F_s"] - 1) < 0.01, (fixed["F_s"], adaptive["F_s"])
    assert abs(adaptive["R_c0"] / fixed["R_c0"] - 1) < 0.01
    assert abs(tight["F_s"] / adaptive["F_s"] - 1) < 0.01, (adaptive["F_s"], tight["F_s"])
    assert adaptive["steps"] < 0.1 * fixed["steps"]


def test_contact_radius_mode_table(tmp_path):
    """Configuration B: each held force starts from the adhered state, its contact compared with
    the adhered one; with ``--vtk`` the adhesion and every force write a ParaView series. A
    thick-cortex Table S2 doublet, which settles within seconds."""
    cfg = load_config(FIG3, ["cell.t_c=2.0", "solver.adaptive=true", "dpa.mode=contact-radius", "dpa.forces=0,2",
                             "dpa.hold_time=1", "adhere.max_time=10", "adhere.window=2",
                             "adhere.steady_rate=0.05"])
    res = run_experiment("dpa", cfg, out=tmp_path, vtk=True)
    for name in ("adhere", "force_0", "force_1"):
        assert (tmp_path / "vtk" / f"{name}.pvd").is_file(), name
    assert res.status.value == "ok", res.summary()
    t = res.tables["contact_radius"]
    assert list(t["F"]) == [0.0, 2.0]
    assert (t["R_c"] > 0).all() and (t["R_a"] > 0.9 * cfg.cell.R).all() and (t["R_a"] < 1.1 * cfg.cell.R).all()
    # the pull on the top 5 % of nodes shrinks the contact: 3.43 → 3.25 µm at 2 nN (F_s ≈ 6.7 nN)
    assert t["R_c"].iloc[1] < 0.97 * t["R_c"].iloc[0]
    assert not t["separated"].any()


def test_pull_phase_shares_the_wall_budget_and_the_cg_tolerance():
    import time

    from cellshell.experiments.dpa import _pull_simulation

    cfg = load_config(FIG3, ["solver.wall_timeout=100"])
    sim = _pull_simulation([], cfg, wall_so_far=40.0)
    assert sim.F_res == cfg.solver.F_res == pytest.approx(5e-5)
    assert time.perf_counter() - sim.wall_start == pytest.approx(40.0, abs=1.0)
