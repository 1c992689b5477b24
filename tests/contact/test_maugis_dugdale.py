"""The MD law (S1–S4; docs/design.md dimensionless form) against the parametric curve and limits."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from cellshell.contact.maugis_dugdale import (
    ContactLaw, composite_modulus, md_branch_min, md_junction, md_load, md_min_delta,
    md_pressure, md_scales, md_solve, md_solve_bar,
)

from .naive import md_curve_point, md_junction_naive, md_pressure_naive, md_solve_naive

PI = math.pi
LAMS = [0.05, 0.3, 0.8, 1.5, 5.0, 20.0]


def _params_for_lambda(lam, R=3.0, E=10.0, w=0.5):
    """h0 giving Maugis parameter λ for R̂, Ê, w (λ = 2(w/h0)(R/(πwK²))^(1/3))."""
    K = 4 * E / 3
    h0 = 2 * w * (R / (PI * w * K * K)) ** (1 / 3) / lam
    return R, E, w, h0


@pytest.mark.parametrize("lam", LAMS)
def test_solver_recovers_parametric_curve(lam):
    # pick ā, solve MD1 for m independently (brentq), get Δ̄, P̄; solve back from Δ̄
    th_min, dmin = md_branch_min(lam)
    abars = np.geomspace(0.05, 30.0, 25)
    checked = 0
    for ab in abars:
        m, P, D = md_curve_point(ab, lam)
        # stable branch only: Δ̄ increasing in ā here
        if md_curve_point(ab * 1.001, lam)[2] <= D or D < dmin:
            continue
        st, ab2, cb2, P2 = md_solve_bar(D, lam)
        assert st == 2
        assert ab2 == pytest.approx(ab, rel=1e-8)
        assert cb2 == pytest.approx(ab * m, rel=1e-8)
        assert P2 == pytest.approx(P, rel=1e-8, abs=1e-10)
        checked += 1
    assert checked >= 15


@pytest.mark.parametrize("lam", LAMS)
def test_junction_closed_form(lam):
    c0, dj = md_junction(lam)
    assert c0 == pytest.approx(md_junction_naive(lam), rel=1e-12)
    # the contact branch tends to (ā → 0, ā·m → c̄0, Δ̄ → Δ̄_J)
    ab = 1e-6
    m, P, D = md_curve_point(ab, lam)
    assert ab * m == pytest.approx(c0, rel=1e-4)
    assert D == pytest.approx(dj, rel=1e-4, abs=1e-6)
    assert P == pytest.approx(-PI * lam / 2 * c0 ** 2, rel=1e-4)


@pytest.mark.parametrize("lam", LAMS)
def test_kernel_matches_naive_scan(lam):
    rng = np.random.default_rng(int(lam * 100))
    c0, dj = md_junction(lam)
    for dbar in np.r_[rng.uniform(-1.2, 3.0, 8), dj + 1e-3, dj - 1e-3]:
        st, ab, cb, P = md_solve_bar(dbar, lam)
        stn, abn, cbn, Pn = md_solve_naive(dbar, lam)
        assert st == stn, (dbar, st, stn)
        assert ab == pytest.approx(abn, rel=1e-6, abs=1e-9)
        assert cb == pytest.approx(cbn, rel=1e-6, abs=1e-9)
        assert P == pytest.approx(Pn, rel=1e-6, abs=1e-9)


def _pull_off(lam):
    """max tensile load on the law's curve (load-controlled pull-off), in units of πR̂w."""
    R, E, w, h0 = _params_for_lambda(lam)
    _, _, D, _ = md_scales(R, E, w, h0)
    d = np.linspace(md_min_delta(R, E, w, h0), 2 * D, 6001)
    P = np.array([md_solve(x, R, E, w, h0)[3] for x in d])
    return P.min() / (PI * R * w)


def test_dmt_limit():
    # λ → 0: pull-off 2πR̂w (DMT)
    assert _pull_off(0.005) == pytest.approx(-2.0, rel=2e-3)


def test_jkr_limit():
    # λ → ∞: pull-off 1.5πR̂w (JKR)
    assert _pull_off(50.0) == pytest.approx(-1.5, rel=2e-3)


@pytest.mark.parametrize("lam", [0.05, 0.3, 0.8])
def test_continuity_at_a0_junction(lam):
    """Below λ_J ≈ 0.94 the separated (a = 0) branch meets the contact branch continuously."""
    R, E, w, h0 = _params_for_lambda(lam)
    _, L, D, sig0 = md_scales(R, E, w, h0)
    c0, dj = md_junction(lam)
    dJ = dj * D
    eps = 1e-7 * D
    lo = md_solve(dJ - eps, R, E, w, h0)
    hi = md_solve(dJ + eps, R, E, w, h0)
    assert lo[0] == 1 and hi[0] == 2
    assert lo[1] == 0.0 and hi[1] < 1e-2 * L
    assert lo[3] == pytest.approx(hi[3], rel=1e-4)
    assert lo[2] == pytest.approx(hi[2], rel=1e-3)
    # and the law is continuous from the separated branch through the junction (no jumps; the
    # √-shaped start at δ_min itself, where dP/dδ is infinite, is left out)
    dmin = md_min_delta(R, E, w, h0)
    d = np.linspace(dmin + 0.2 * (dJ - dmin), 1.5 * D, 4001)
    P = np.array([md_solve(x, R, E, w, h0)[3] for x in d])
    assert np.max(np.abs(np.diff(P))) < 20 * np.median(np.abs(np.diff(P))) + 1e-12


def test_separated_branch_gap_condition():
    """a = 0: the gap at r = c is h0, δ = c²/(2R̂) − 4σ0c/(πÊ) − h0; centre gap ≥ 0; P = −πσ0c²."""
    R, E, w, h0 = _params_for_lambda(0.3)
    sig0 = w / h0
    c0, dj = md_junction(0.3)
    _, L, D, _ = md_scales(R, E, w, h0)
    for dbar in np.linspace(dj - 0.3, dj - 1e-3, 5):
        st, a, c, P = md_solve(dbar * D, R, E, w, h0)
        assert st == 1 and a == 0.0
        assert dbar * D == pytest.approx(c * c / (2 * R) - 4 * sig0 * c / (PI * E) - h0, rel=1e-10)
        assert -dbar * D - 2 * sig0 * c / E >= -1e-12
        assert P == pytest.approx(-PI * sig0 * c * c, rel=1e-10)


def test_jkr_side_ends_in_contact_and_range():
    """λ > λ_J: the stable branch ends with a > 0 at δ_min; nothing below; δ_min < −h0."""
    R, E, w, h0 = _params_for_lambda(5.0)
    dmin = md_min_delta(R, E, w, h0)
    st, a, c, P = md_solve(dmin * (1 - 1e-9), R, E, w, h0)
    assert st == 2 and a > 0 and P < 0
    assert md_solve(dmin * (1 + 1e-6), R, E, w, h0)[0] == 0
    assert dmin < -h0


def test_hertz_when_w_zero():
    R, E = 4.0, 7.0
    for d in (1e-3, 0.02, 0.3):
        st, a, c, P = md_solve(d, R, E, 0.0, 0.05)
        assert a == pytest.approx(math.sqrt(R * d)) and c == a
        assert P == pytest.approx(4 / 3 * E * math.sqrt(R) * d ** 1.5, rel=1e-12)
    assert md_solve(-1e-3, R, E, 0.0, 0.05)[0] == 0


@pytest.mark.parametrize("lam", [0.1, 1.0, 10.0])
def test_pressure_profile_integrates_to_load(lam):
    """∫p(r) 2πr dr (S1–S3) equals the closed forms (Hertz 4Êa³/3R̂, Dugdale part) and P̄."""
    R, E, w, h0 = _params_for_lambda(lam)
    sig0 = w / h0
    _, _, D, _ = md_scales(R, E, w, h0)
    for dbar in (0.2, 1.0, 3.0):
        st, a, c, P = md_solve(dbar * D, R, E, w, h0)
        assert st == 2
        hertz = quad(lambda r: md_pressure(r, a, a, R, E, 0.0) * 2 * PI * r, 0, a, limit=200)[0]
        assert hertz == pytest.approx(4 * E * a ** 3 / (3 * R), rel=1e-8)
        full = quad(lambda r: md_pressure(r, a, c, R, E, sig0) * 2 * PI * r, 0, c, points=[a],
                    limit=400)[0]
        dug = -2 * sig0 * (a * math.sqrt(c * c - a * a) + c * c * math.acos(a / c))
        assert full == pytest.approx(4 * E * a ** 3 / (3 * R) + dug, rel=1e-7)
        assert md_load(a, c, R, E, sig0) == pytest.approx(P, rel=1e-9)
        for r in np.linspace(0, 1.1 * c, 9):
            assert md_pressure(r, a, c, R, E, sig0) == pytest.approx(
                md_pressure_naive(r, a, c, R, E, sig0), rel=1e-12, abs=1e-12)


def test_pressure_continuous_at_a():
    R, E, w, h0 = _params_for_lambda(1.0)
    st, a, c, P = md_solve(0.3, R, E, w, h0)
    sig0 = w / h0
    assert md_pressure(a * (1 - 1e-10), a, c, R, E, sig0) == pytest.approx(-sig0, rel=1e-4)
    assert md_pressure(a * (1 + 1e-10), a, c, R, E, sig0) == -sig0


def test_contact_law_face_and_composite_modulus():
    assert composite_modulus(1.0, 0.5) == pytest.approx(1 / 0.75)
    assert composite_modulus(2.0, 0.0, 2.0, 0.0) == pytest.approx(1.0)
    law = ContactLaw(E_hat=5.0, w=0.4, h0=0.05)
    assert law.sigma0 == pytest.approx(8.0)
    st, a, c, P = law.solve(0.05, 3.0)
    assert st == 2 and c > a > 0
    assert law.min_delta(3.0) < 0
    with pytest.raises(ValueError):
        ContactLaw(E_hat=-1.0, w=0.1)


# ------------------------------------------------------------------ geometric ("modified") mode
from cellshell.contact.maugis_dugdale import md_solve_geometric  # noqa: E402

from .naive import md_m_of_a  # noqa: E402


@pytest.mark.parametrize("lam", [0.05, 0.8, 5.0, 20.0])
def test_geometric_mode_satisfies_md1(lam):
    """a = √(R̂δ), and (ā, m = c/a) satisfy MD1 (m from an independent brentq); P from MD2."""
    R, E, w, h0 = _params_for_lambda(lam)
    _, L, D, sig0 = md_scales(R, E, w, h0)
    for d in np.geomspace(1e-4, 3.0, 9) * D:
        st, a, c, P = md_solve_geometric(d, R, E, w, h0)
        assert st == 2 and a == pytest.approx(math.sqrt(R * d), rel=1e-14)
        m = md_m_of_a(a / L, lam)
        assert c / a == pytest.approx(m, rel=1e-9)
        s = math.sqrt(m * m - 1)
        Pbar = (a / L) ** 3 - lam * (a / L) ** 2 * (s + m * m * math.acos(1 / m))
        assert P == pytest.approx(Pbar * PI * R * w, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("lam", [0.05, 0.8, 5.0])
def test_geometric_mode_continuous_with_range_h0(lam):
    R, E, w, h0 = _params_for_lambda(lam)
    _, L, D, sig0 = md_scales(R, E, w, h0)
    c0 = md_junction(lam)[0] * L
    lo = md_solve_geometric(-1e-12, R, E, w, h0)
    hi = md_solve_geometric(1e-12, R, E, w, h0)
    assert lo[0] == 1 and hi[0] == 2
    assert lo[2] == pytest.approx(c0, rel=1e-5) and hi[2] == pytest.approx(c0, rel=1e-5)
    assert lo[3] == pytest.approx(hi[3], rel=1e-5)
    assert md_solve_geometric(-h0 * (1 + 1e-9), R, E, w, h0)[0] == 0
    assert md_solve_geometric(-h0 * (1 - 1e-9), R, E, w, h0)[3] == pytest.approx(0.0, abs=1e-6 * PI * R * w)
    d = np.linspace(-h0, 0.5 * D, 4001)
    P = np.array([md_solve_geometric(x, R, E, w, h0)[3] for x in d])
    step = np.abs(np.diff(P))
    assert step.max() < 0.02 * PI * R * w            # no jumps on this grid


@pytest.mark.parametrize("lam, ref", [(0.005, -2.0), (50.0, -1.5)])
def test_geometric_mode_pull_off_limits(lam, ref):
    R, E, w, h0 = _params_for_lambda(lam)
    _, L, D, _ = md_scales(R, E, w, h0)
    d = np.r_[np.linspace(-h0, 0, 50), np.geomspace(1e-8, 3.0, 4000) * D]
    P = np.array([md_solve_geometric(x, R, E, w, h0)[3] for x in d])
    assert P.min() / (PI * R * w) == pytest.approx(ref, rel=2e-3)


def test_contact_law_modes():
    g = ContactLaw(E_hat=5.0, w=0.4, h0=0.05)
    f = ContactLaw(E_hat=5.0, w=0.4, h0=0.05, md_mode="full")
    assert g.min_delta(3.0) == -0.05
    assert f.min_delta(3.0) == md_min_delta(3.0, 5.0, 0.4, 0.05)
    assert g.solve(0.02, 3.0)[1] == pytest.approx(math.sqrt(3.0 * 0.02))
    assert f.solve(0.02, 3.0) == md_solve(0.02, 3.0, 5.0, 0.4, 0.05)
    with pytest.raises(ValueError):
        ContactLaw(E_hat=1.0, w=0.1, md_mode="nope")
