"""Dual pipette aspiration: pull-off regimes against the analytic limits, symmetry, rate.

Table S2 doublets (R = 10 µm, E_c = E_cc = 30 kPa, w = 0.25 nN/µm) at 642 vertices with the
default local contact law (range h = one edge, 1.5 µm here: docs/validation.md, Contact) and
the CG tolerance of the config, 0.05 pN (see cellshell/solver/pcg.py for why not 5 pN).
Measured at 642 vertices before the kernel dropped pairs beyond reach (docs/validation.md,
"Pairs beyond reach"), so the values are to be re-measured (they illustrate what the tests
bound; the bounds are theory's):

=====================================  =====  ======  ======  ==========
case                                   κ      R_c0    F̄_s     rate nN/s
=====================================  =====  ======  ======  ==========
E_c = 300 kPa, t_c = 2 µm (stiff)      31     3.25    2.006   0.25
t_c = 2 µm (Table S2's thickest)       9.8    3.51    1.867   0.25
t_c = 2 µm                             9.8    3.51    1.917   0.5
t_c = 0.15 µm                          0.73   8.66    3.89    0.5
t_c = 0.15 µm, γ = 0.3 nN/µm           0.73   8.37    3.18    0.5
=====================================  =====  ======  ======  ==========

* JKR–DMT band (1.5 ≤ F̄_s ≤ 2, 5 % for the mesh): the local law's per-pair pull-off is DMT's
  (σ0 = w/h is small at this range), so the stiff cortex reads 2.006; Table S2's thickest
  cortex (κ = 9.8), which the sphere model left below JKR (1.32) with its front trapped on the
  first ring, now lies in the band too.
* Shell regime: F̄_s > 2 at κ = 0.73, lowered by tension. The thin doublets spread far
  (R_c0 ≈ 0.85 R) before they settle, and a pull at 0.5 nN/s took ~7 min a run; the tests pull
  them at 1 nN/s (the table: 0.5 nN/s). F_s rises with the rate (the cortex viscosity lags),
  so these values lie above the quasi-static ones and the bounds hold more easily there.
* Rate: in the JKR–DMT regime, halving the rate from 0.5 to 0.25 nN/s changes F_s by 2.6 %.
"""

import pytest
from joblib import Parallel, delayed

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.theory import F_s_norm

FIG3 = "configs/dpa_fig3_quick.yaml"
COMMON = ["dpa.rate=0.25", "adhere.max_time=10", "adhere.steady_rate=0.01", "adhere.window=2"]
THIN = ["dpa.rate=1.0", "adhere.max_time=60"]      # thin doublets spread for ~8 s, pull faster


def _dpa(overrides):
    res = run_experiment("dpa", load_config(FIG3, COMMON + overrides))
    assert res.status.value == "ok", res.summary()
    return res.values


@pytest.fixture(scope="module")
def runs():
    cases = {
        "stiff": ["cell.t_c=2.0", "cell.E_c=300"],
        "thick": ["cell.t_c=2.0"],
        "thick_fast": ["cell.t_c=2.0", "dpa.rate=0.5"],
        "thin": ["cell.t_c=0.15"] + THIN,
        "thin_tension": ["cell.t_c=0.15", "cell.gamma=0.3"] + THIN,
    }
    out = Parallel(n_jobs=2)(delayed(_dpa)(o) for o in cases.values())
    return dict(zip(cases, out))


def test_thick_stiff_cortex_lies_between_jkr_and_dmt(runs):
    stiff, thin = runs["stiff"], runs["thin"]
    assert stiff["kappa"] > 20
    assert 1.5 * 0.95 <= stiff["F_s_norm"] <= 2.0 * 1.05, stiff
    assert stiff["F_s_norm"] < 0.8 * thin["F_s_norm"]
    assert stiff["F_s_norm"] == pytest.approx(F_s_norm(stiff["F_s"], 5.0, 0.25))


def test_table_s2_thickest_cortex_lies_between_jkr_and_dmt(runs):
    assert 1.5 * 0.95 <= runs["thick"]["F_s_norm"] <= 2.0 * 1.05


def test_thin_cortex_is_in_the_shell_regime_and_tension_lowers_it(runs):
    thin, tense = runs["thin"], runs["thin_tension"]
    assert thin["kappa"] < 1
    assert thin["F_s_norm"] > 2.0, thin
    assert tense["F_s_norm"] < thin["F_s_norm"]


def test_pulloff_is_symmetric(runs):
    for v in runs.values():
        assert v["shift_A"] < 0 < v["shift_B"]
        assert abs(v["shift_A"] + v["shift_B"]) < 1e-3 * abs(v["shift_B"])


def test_halving_the_ramp_rate_changes_F_s_by_less_than_3_percent(runs):
    """JKR–DMT regime, 0.5 → 0.25 nN/s (the paper's rate); see the module docstring."""
    assert abs(runs["thick"]["F_s"] / runs["thick_fast"]["F_s"] - 1) < 0.03


def test_contact_radius_mode_table(tmp_path):
    """Configuration B: each held force starts from the adhered state, its contact compared with
    the adhered one; with ``--vtk`` the adhesion and every force write a ParaView series."""
    cfg = load_config("configs/dpa_quick.yaml", ["dpa.mode=contact-radius", "dpa.forces=0,2",
                                                 "dpa.hold_time=1", "adhere.max_time=15", "adhere.window=2",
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
