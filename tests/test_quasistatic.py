"""Quasi-static protocols (solver.method: quasistatic): the bracket search, and MA and DPA against
theory and against slow dynamic ramps (642 vertices; the liquid drop at 2562)."""

import math

import numpy as np
import pytest
from joblib import Parallel, delayed

from cellshell.config import ConfigError, load_config
from cellshell.experiments import run_experiment
from cellshell.experiments.base import Status
from cellshell.experiments.protocol import ProtocolEnd
from cellshell.experiments.quasistatic import HELD, LOST, UNDECIDED, Hold, Settled, critical_load, predict
from cellshell.solver.integrate import State
from cellshell.theory import P_c_liquid_drop

QS = ["solver.method=quasistatic"]
ADAPTIVE = ["solver.adaptive=true"]
MA = "configs/ma_quick.yaml"
# the liquid-drop reference of tests/test_ma.py (2562 vertices resolve the tip torus)
LIQUID = ["mesh.vertices=2562", "cell.E_c=0.1", "cell.gamma=0.9", "cell.eta_c=0.2", "ma.R_o=8"]
# a nearly fluid cortex (E_c·t_c = 0.3 % of γ), its triangles kept by the tangential springs
FLUID = ["mesh.vertices=2562", "cell.E_c=0.01", "mesh.tangential_stiffness=0.05", "cell.gamma=0.9",
         "cell.eta_c=0.2", "ma.R_o=8"]
DPA = "configs/dpa_fig3_quick.yaml"
THICK = ["cell.t_c=2.0", "adhere.max_time=10", "adhere.steady_rate=0.01", "adhere.window=2"] + ADAPTIVE


class _End:
    def __init__(self, status=Status.ok):
        self.status, self.message = status, ""


def _trial(critical, undecided_band=0.0, fail_at=None):
    """A synthetic hold: lost above ``critical``, undecided just below it."""
    calls = []

    def trial(load, state):
        calls.append(load)
        if fail_at is not None and load >= fail_at:
            return Hold(load, UNDECIDED, state, _End(Status.diverged))
        if load > critical:
            return Hold(load, LOST, state, _End())
        outcome = UNDECIDED if load > critical - undecided_band else HELD
        return Hold(load, outcome, state, _End())

    return trial, calls


@pytest.mark.parametrize("critical", [0.05, 0.73, 2.2])
def test_critical_load_brackets_the_largest_held_load(critical):
    trial, calls = _trial(critical, undecided_band=0.02)
    lo, hi, holds, status, _ = critical_load(trial, None, 0.25, 10.0, 0.01)
    assert status == Status.ok
    assert (lo.load if lo else 0.0) <= critical < hi.load
    assert hi.load - (lo.load if lo else 0.0) <= 0.01 * hi.load
    assert len(holds) == len(calls) < 20


def test_critical_load_reports_the_limit_and_a_failed_hold():
    trial, _ = _trial(50.0)
    lo, hi, _, status, message = critical_load(trial, None, 0.25, 1.0, 0.01)
    assert status == Status.not_reached and hi is None and lo.load == 1.0 and "limit" in message
    trial, _ = _trial(50.0, fail_at=0.5)
    lo, hi, _, status, _ = critical_load(trial, None, 0.25, 10.0, 0.01)
    assert status == Status.diverged and lo.load == 0.25


def test_predict_extrapolates_the_held_branch_linearly_in_the_load():
    """The continuation predictor: a branch x(L) linear in the load is predicted exactly from
    its two nearest held loads below, whatever loads lie above or were lost; one held load gives
    its own state, none the fallback."""
    x = lambda L: np.array([[1.0 + 2.0 * L, -L, 0.5]])
    held = [Hold(L, HELD, State(x(L), np.zeros((1, 3)), t=L), _End()) for L in (0.1, 0.3, 0.4, 0.9)]
    got = predict(held, 0.6, None)
    assert np.allclose(got.x, x(0.6)) and got.t == 0.4          # from the held 0.3 and 0.4, not 0.9
    assert predict(held[:1], 0.2, None).x is held[0].state.x
    start = State(x(0.0), np.zeros((1, 3)))
    assert predict(held, 0.05, start) is start


def test_critical_load_starts_each_hold_from_the_predictor():
    """Every trial after the second held load starts from the predicted state, not from the last
    held one."""
    starts = []

    def trial(load, st):
        starts.append((load, st))
        x = np.array([[load, 0.0, 0.0]])
        return Hold(load, LOST if load > 0.62 else HELD, State(x, np.zeros((1, 3))), _End())

    start = State(np.zeros((1, 3)), np.zeros((1, 3)))
    critical_load(trial, start, 0.25, 10.0, 0.01)
    assert starts[0][1] is start
    for load, st in starts[2:]:
        assert st.x[0, 0] == pytest.approx(load)               # the linear branch x = load, predicted


def test_settled_waits_for_a_steady_contact_then_for_the_equilibrium_or_the_cap():
    """A quasi-static adhesion phase ends at the first equilibrium (F_max < F_tol) after the
    contact was first steady, or max_time after that, never before it was steady; a phase cut by
    its time cap after a steady report counts as settled."""
    steady = lambda st: Status.ok if st.t >= 2.0 else None
    at = lambda t, F: State(np.zeros((1, 3)), np.zeros((1, 3)), t=t, F_max=F)
    stop = Settled(steady, 1e-4, 10.0)
    assert stop(at(1.0, 1e-6)) is None                          # an equilibrium, but not steady yet
    capped = ProtocolEnd(at(1.5, 1e-3), Status.not_reached, "cap", 0.0)
    assert stop.finish(capped).status == Status.not_reached      # never steady: not settled
    assert stop(at(2.5, 1e-3)) is None and stop(at(12.0, 1e-3)) is None
    assert stop(at(12.6, 1e-3)) == Status.ok                    # the cap after the first steady report
    assert stop.finish(capped).status == Status.ok
    stop = Settled(steady, 1e-4, 10.0)
    assert stop(at(3.0, 1e-3)) is None and stop(at(3.1, 5e-5)) == Status.ok


def _values(path, overrides):
    res = run_experiment("ma" if path == MA else "dpa", load_config(path, overrides))
    assert res.status.value == "ok", res.summary()
    return res.values


@pytest.fixture(scope="module")
def runs():
    cases = {                                 # the longest first
        "liquid_qs": (MA, LIQUID + QS),
        "fluid_qs": (MA, FLUID + QS),
        "liquid_slow": (MA, LIQUID + ADAPTIVE + ["ma.rate=0.0025", "ma.slow_fraction=0.7", "ma.slow_factor=0.05"]),
        "dpa_qs_rotated": (DPA, THICK + QS + ["mesh.rotation_seed=1"]),
        "dpa_qs_tight": (DPA, THICK + QS + ["solver.F_tol=5e-5"]),
        "dpa_qs": (DPA, THICK + QS),
        "ma_slow": (MA, ADAPTIVE + ["ma.rate=0.0025"]),
        "dpa_025": (DPA, THICK + ["dpa.rate=0.25"]),
        "dpa_05": (DPA, THICK + ["dpa.rate=0.5"]),
        "ma_qs": (MA, QS),
        "ma_qs_tight": (MA, QS + ["solver.F_tol=5e-5"]),
    }
    out = Parallel(n_jobs=2)(delayed(_values)(path, o) for path, o in cases.values())
    return dict(zip(cases, out))


def test_quasistatic_P_c_of_an_elastic_cell_matches_a_ramp_ten_times_slower(runs):
    """Table S1 cell: the bracketed P_c (±0.5 %) within 2 % of a 2.5 Pa/s ramp; the tongue settles
    past R_p (an elastic crossing, no fold); halving F_tol moves P_c < 1 %."""
    qs, slow = runs["ma_qs"], runs["ma_slow"]
    assert abs(qs["P_c"] / slow["P_c"] - 1) < 0.02, (qs["P_c"], slow["P_c"])
    assert qs["P_c_hi"] - qs["P_c_lo"] <= 0.01 * qs["P_c_hi"]
    assert qs["fold"] == 0.0
    assert abs(runs["ma_qs_tight"]["P_c"] / qs["P_c"] - 1) < 0.01


def test_quasistatic_P_c_of_a_liquid_drop_follows_laplace_and_a_slow_ramp(runs):
    qs, slow = runs["liquid_qs"], runs["liquid_slow"]
    P_ref = P_c_liquid_drop(0.9, 6.0, 3.5)
    assert abs(qs["P_c"] / P_ref - 1) < 0.03, (qs["P_c"], P_ref)
    assert abs(qs["P_c"] / slow["P_c"] - 1) < 0.02, (qs["P_c"], slow["P_c"])


def test_a_fluid_cortex_aspirates_through_a_fold_at_laplace(runs):
    """Laplace's P_c is a fold for a liquid drop: past L_p = R_p the tongue flows in. A nearly
    fluid cortex (E_c·t_c/γ = 0.003) reports fold = 1 at P_c within 3 % of Laplace; the drop of
    E_c·t_c/γ = 0.03 above still has an elastic equilibrium past R_p (fold = 0)."""
    fl = runs["fluid_qs"]
    assert fl["fold"] == 1.0
    assert abs(fl["P_c"] / P_c_liquid_drop(0.9, 6.0, 3.5) - 1) < 0.03, fl["P_c"]
    assert runs["liquid_qs"]["fold"] == 0.0


def test_quasistatic_F_s_matches_the_zero_rate_extrapolate_and_not_the_tolerance(runs):
    """JKR–DMT regime (Table S2, κ = 9.8): the largest held force within 3 % of the dynamic F_s
    extrapolated to zero rate from 0.5 and 0.25 nN/s, and independent of F_tol (halved: < 1 %)
    and of the mesh orientation (< 3 %)."""
    qs = runs["dpa_qs"]
    zero_rate = 2 * runs["dpa_025"]["F_s"] - runs["dpa_05"]["F_s"]
    assert abs(qs["F_s"] / zero_rate - 1) < 0.03, (qs["F_s"], zero_rate)
    assert qs["F_s"] < qs["F_s_hi"] <= qs["F_s"] * 1.01 + 1e-12
    assert abs(runs["dpa_qs_tight"]["F_s"] / qs["F_s"] - 1) < 0.01
    assert abs(runs["dpa_qs_rotated"]["F_s"] / qs["F_s"] - 1) < 0.03
    assert math.isclose(qs["F_s_norm"], qs["F_s"] / (math.pi * 5.0 * 0.25))


def test_quasistatic_MA_below_its_P_c_ends_not_reached_with_the_reason():
    res = run_experiment("ma", load_config(MA, QS + ["ma.P_max=0.1"]))
    assert res.status.value == "not_reached" and "ΔP_max = 0.1 kPa" in res.message
    assert (res.tables["curve"]["L_p"] < 3.5).all()


@pytest.mark.parametrize("override,words", [
    ("solver.method=static", "solver.method: got 'static'; expected 'dynamic' or 'quasistatic'"),
    ("solver.F_tol=0", "solver.F_tol: got 0; expected a force in nN > 0"),
    ("solver.load_rtol=1.5", "solver.load_rtol"),
])
def test_bad_quasistatic_settings_are_one_line_errors(override, words):
    with pytest.raises(ConfigError) as e:
        load_config(MA, [override])
    assert words in str(e.value) and "\n" not in str(e.value)


def test_quasistatic_configuration_B_holds_each_force_to_its_equilibrium():
    """Table S2 doublet (κ = 9.8), pulled on the top 5 % of nodes: held at 0 and 3 nN it keeps a
    contact that shrinks under the pull (3.43 → 3.15 µm), at 12 nN it comes apart."""
    cfg = load_config(DPA, THICK + QS + ["dpa.mode=contact-radius", "dpa.forces=0,3,12"])
    res = run_experiment("dpa", cfg)
    assert res.status.value == "ok", res.summary()
    t = res.tables["contact_radius"]
    assert t["outcome"].iloc[0] == "held" and t["outcome"].iloc[1] in ("held", "undecided")
    assert list(t["separated"]) == [False, False, True]
    assert t["R_c"].iloc[1] < 0.95 * t["R_c"].iloc[0]
    assert abs(t["R_c"].iloc[0] / res.values["R_c0"] - 1) < 0.01
