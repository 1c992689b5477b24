"""Optical tweezers (Fig. 5, Table S4): relaxation of the spread shape, the bead contact, the
calibration of w_cb, and Eq. 3 on the experiment's own records (642 vertices)."""

from __future__ import annotations

import copy
import math
import time

import numpy as np
import pytest

from cellshell.config import ConfigError, load_config
from cellshell.contact import Bead
from cellshell.contact.term import BeadContact, PlaneContact, bead_law, mean_edge_length
from cellshell.experiments import run_experiment
from cellshell.experiments import tweezers as T
from cellshell.experiments.base import Status
from cellshell.mechanics.bending import bending_energy_forces
from cellshell.mechanics.springs import spring_energy_forces
from cellshell.model import make_cell
from cellshell.solver.friction import FrictionBuilder

QUICK = "configs/tweezers_quick.yaml"


def test_relax_stresses_makes_the_elastic_forces_vanish():
    cfg = load_config(QUICK)
    cell = make_cell(cfg)
    x = cell.rest_positions(3)
    x = x * [1.3, 1.0, 0.7]                 # an ellipsoid: strained springs and bent hinges
    F = np.zeros_like(x)
    assert spring_energy_forces(x, cell.edges, cell.d0, cell.k_s, F) > 1.0
    assert bending_energy_forces(x, cell.hinges, cell.cos0, cell.sin0, cell.k_b, np.zeros_like(x)) > 1e-3
    V_star, P0 = cell.V_star, cell.P0
    cell.relax_stresses(x)
    F = np.zeros_like(x)
    assert spring_energy_forces(x, cell.edges, cell.d0, cell.k_s, F) == pytest.approx(0.0, abs=1e-20)
    assert np.abs(F).max() < 1e-12
    Fb = np.zeros_like(x)
    assert bending_energy_forces(x, cell.hinges, cell.cos0, cell.sin0, cell.k_b, Fb) < 1e-12   # round-off of 1 − cos
    assert np.abs(Fb).max() < 1e-9
    assert (cell.V_star, cell.P0) == (V_star, P0)       # the cytoplasm keeps its volume (S18–S19)
    # S8 on the new rest shape: k_s = E_c t_c (A_α + A_β)/d*², d* the present lengths
    e = cell.ref.edges
    assert np.allclose(cell.d0, np.linalg.norm(x[e[:, 1]] - x[e[:, 0]], axis=1))


def test_tether_holds_only_within_its_subspace_and_is_implicit():
    x0 = np.zeros((3, 3))
    x = np.array([[0.1, 0.2, 0.3], [0.0, 0.0, 0.0], [-0.2, 0.1, 0.5]])
    n = np.array([0.0, 0.0, 1.0])
    t = T.Tether([0, 2], x0, [2.0, 3.0], np.eye(3) - np.outer(n, n))
    F = np.zeros_like(x)
    fb = FrictionBuilder(3, dt=0.01, implicit=True)
    t.add(x, F, fb, 0.0)
    assert np.allclose(F[0], [-0.2, -0.4, 0.0]) and np.allclose(F[2], [0.6, -0.3, 0.0]) and not F[1].any()
    assert np.allclose(t.force, F.sum(axis=0))
    assert np.allclose(fb.diag[2], 0.01 * 3.0 * np.diag([1.0, 1.0, 0.0]))   # h·k·P
    fe = FrictionBuilder(3, dt=0.01, implicit=False)
    t.add(x, np.zeros_like(x), fe, 0.0)
    assert not fe.diag.any()


def test_eq3_and_the_pull_stiffness():
    F = np.array([0.0, 0.1, 0.2, 0.3])
    x = F / 2.5 + 0.004                                  # k = 2.5 nN/µm, offset ignored
    assert T.pull_stiffness(F, x) == pytest.approx(2.5)
    a_c = 1.59
    # Eq. 3 as printed: E_app = (3/4)·F_app/(2·a_c·x_c)
    assert T.eq3_modulus(2.5, a_c) == pytest.approx(0.75 * 0.1 / (2.0 * a_c * 0.04))
    assert math.isnan(T.pull_stiffness([0.0], [0.0]))


def test_calibrate_finds_the_adhesion_energy_of_a_power_law():
    calls = []

    def measure(w):
        calls.append(w)
        return 2.0 * w ** 0.37                           # a_c ∝ w^0.37 (between JKR's ⅓ and ½)

    w, a, trials, ok, msg = T.calibrate(measure, 0.517, 1.59, 0.01, 8, 5.0)
    assert ok and msg == ""
    assert a == pytest.approx(1.59, rel=0.01)
    assert w == pytest.approx((1.59 / 2.0) ** (1 / 0.37), rel=0.03)
    assert len(trials) == len(calls) <= 5


def test_calibrate_reports_an_unreachable_target_and_a_failed_trial():
    w, a, trials, ok, msg = T.calibrate(lambda w: min(2.0 * w ** 0.5, 1.2), 0.5, 1.59, 0.02, 8, 5.0)
    assert not ok and "tweezers.w_cb_max = 5" in msg and trials[-1][0] == 5.0
    w, a, trials, ok, msg = T.calibrate(lambda w: float("nan"), 0.5, 1.59, 0.02, 8, 5.0)
    assert not ok and "failed" in msg and len(trials) == 1
    w, a, trials, ok, msg = T.calibrate(lambda w: 1.0 + 0.0 * w, 0.5, 1.59, 0.02, 3, 1e6)
    assert not ok and "tweezers.calibrate_iter = 3" in msg


def test_bead_contact_obeys_newtons_third_law_and_pushes_along_its_normal():
    cfg = load_config(QUICK)
    cell = make_cell(cfg)
    xc = cell.rest_positions(5)
    R, Rb = cfg.cell.R, cfg.tweezers.R_b
    d = np.array([0.6, 0.3, 0.74])
    d /= np.linalg.norm(d)
    h = bead_law(cfg.contact, cell, 0.5)[1]
    for depth in (-0.3 * h, 0.5 * h):                    # a bead within the adhesive range, a pressed-in one
        x = np.vstack([xc, (R + Rb - depth) * d])
        kw, _ = bead_law(cfg.contact, cell, 0.5)
        term = BeadContact([cell], Bead(cell.n, Rb, **kw), cfg.contact.E_cc, cfg.contact.nu_cc,
                           load=[0.01, -0.02, 0.03], zeta=0.1)
        F = np.zeros_like(x)
        term.add(x, F, FrictionBuilder(len(x), dt=1e-3, implicit=True), 0.0)
        assert term.contact_area() > 0
        assert np.allclose(F.sum(axis=0), term.load, atol=1e-12)           # only the load is external
        assert np.allclose(F[:cell.n].sum(axis=0), term.force, atol=1e-12)
        f = term.force
        assert np.linalg.norm(f - (f @ d) * d) < 0.02 * np.linalg.norm(f)   # along the contact normal
        assert np.sign(f @ d) == (-1.0 if depth > 0 else 1.0)              # adhesion pulls the cell out


def test_tweezers_config_errors_name_the_field():
    for over, words in ((["tweezers.R_b=7"], "tweezers.R_b = 7 µm must be smaller than cell.R"),
                        (["tweezers.a_c=2"], "tweezers.a_c = 2 µm must be smaller than tweezers.R_b"),
                        (["tweezers.L=20"], "tweezers.L = 20 µm"),
                        (["tweezers.forces=[]"], "tweezers.forces is empty"),
                        (["tweezers.gap=0.1"], "tweezers.gap = 0.1 µm must be smaller than contact.h0")):
        with pytest.raises(ConfigError) as exc:
            load_config(QUICK, over)
        assert words in str(exc.value) and "\n" not in str(exc.value)


@pytest.fixture(scope="module")
def spread():
    cfg = load_config(QUICK)
    sp, status, msg = T.spread_on_patch(cfg, 0, time.perf_counter())
    assert status == Status.ok, msg
    return cfg, sp


def test_spread_cell_covers_its_patch_and_the_bead_pulls_off_under_a_large_force(spread):
    cfg, sp = spread
    assert sp.A_c / cfg.tweezers.L ** 2 > 0.9            # "the full patch will be covered"
    # the contact stays on the patch: no node beyond it (and an edge length) carries substrate contact
    pc = PlaneContact([sp.cell], sp.plane, cfg.contact.E_cc, cfg.contact.nu_cc)
    pc.add(sp.x, np.zeros_like(sp.x), FrictionBuilder(len(sp.x)), 0.0)
    on = pc.node_area > 0
    edge = mean_edge_length(sp.cell.ref)
    assert np.abs(sp.x[on, :2]).max() < 0.5 * cfg.tweezers.L + edge
    assert np.abs(sp.x[on, :2]).max() > 0.5 * cfg.tweezers.L - edge
    cfg = cfg.model_copy(deep=True)
    cfg.tweezers.forces = [30.0]                        # far beyond the bead's pull-off force (~3 nN)
    ad, status, msg = T.adhere_bead(cfg, copy.deepcopy(sp), cfg.tweezers.w_cb, time.perf_counter())
    assert status == Status.ok, msg
    rows, status, message, _ = T.pull(cfg, ad, time.perf_counter())
    assert status == Status.not_reached and "pulled the bead off" in message
    assert len(rows) == 2 and not rows[-1][5]


@pytest.fixture(scope="module")
def quick():
    cfg = load_config(QUICK)
    return cfg, run_experiment("tweezers", cfg)


def test_quick_tweezers_run_meets_eq3_and_balances_its_forces(quick):
    cfg, res = quick
    assert res.status == Status.ok, res.message
    pulls = res.tables["pulls"]
    assert pulls.steady.all() and len(pulls) == 1 + len(cfg.tweezers.forces)
    a_c = res.values["a_c"]
    assert a_c == pytest.approx(pulls.a_c.iloc[0])
    # Eq. 3 on the run's own records: E_app = 3/(8·a_c) · dF/dx_c (least squares)
    A = np.column_stack([pulls.x_c, np.ones(len(pulls))])
    k = np.linalg.lstsq(A, pulls.F.to_numpy(), rcond=None)[0][0]
    assert res.values["E_app"] == pytest.approx(3.0 * k / (8.0 * a_c), rel=1e-9)
    # small forces: x_c linear in F (each force's compliance within 10 % of the fit's)
    held = pulls[pulls.F > 0]
    assert np.allclose(held.x_c / held.F, 1.0 / k, rtol=0.1)
    # force balance at each held force: the bead pulls the cell with F, the substrate holds it
    assert np.allclose(held.Fx_bead, held.F, rtol=0.01)
    assert np.allclose(held.Fx_substrate, -held.F, rtol=0.02)
    assert res.values["coverage"] > 0.9


def test_calibration_run_reaches_its_target_contact_radius():
    # 642 vertices give a_c ≈ 3.1 µm at the paper's w_cb (the cell wraps the bead); ask for 1.7 µm
    cfg = load_config(QUICK, ["tweezers.calibrate=true", "tweezers.w_cb=0.517", "tweezers.a_c=1.7", "tweezers.a_c_rtol=0.03",
                              "tweezers.forces=[0.1]"])
    res = run_experiment("tweezers", cfg)
    assert res.status == Status.ok, res.message
    assert res.values["a_c"] == pytest.approx(1.7, rel=0.03)
    cal = res.tables["calibration"]
    assert cal.w_cb.iloc[0] == pytest.approx(0.517) and res.values["w_cb"] < 0.517
    assert res.values["w_cb"] == pytest.approx(cal.w_cb.iloc[-1])


def test_quasistatic_pulls_reach_the_dynamic_equilibria():
    """From the same adhered bead (prepared quasi-statically: spreading and bead adhesion on to
    their equilibria), the forces held to F_max < F_tol give the x_c of the forces held to a
    speed, within 1 %; and the quasi-static run as a whole returns ok."""
    qs_cfg = load_config(QUICK, ["solver.method=quasistatic"])
    dyn_cfg = load_config(QUICK)
    started = time.perf_counter()
    sp, st, msg = T.spread_on_patch(qs_cfg, 0, started)
    assert sp is not None, msg
    rows = {}
    for name, cfg in (("qs", qs_cfg), ("dynamic", dyn_cfg)):
        ad, st, msg = T.adhere_bead(qs_cfg, copy.deepcopy(sp), qs_cfg.tweezers.w_cb, started)
        assert ad is not None, msg
        rows[name], status, msg, _ = T.pull(cfg, ad, started)
        assert status == Status.ok, msg
    x_qs, x_dyn = (np.array([r[1] for r in rows[n]]) for n in ("qs", "dynamic"))
    assert all(r[5] for r in rows["qs"])                          # every force steady
    assert np.allclose(x_qs, x_dyn, rtol=0.01, atol=1e-4), (x_qs, x_dyn)
    res = run_experiment("tweezers", qs_cfg)
    assert res.status == Status.ok, res.message
    assert res.tables["pulls"].steady.all()
