"""Contact radius against pulling force (Eqs. 4–6, Fig. 6, Fig. S4): the JKR and DMT spheres and
the BWdG vesicle law of :mod:`cellshell.theory`, against checks written here from other forms
(the textbook load P = −F, the Griffith balance, the Maugis–Dugdale solution in its JKR and DMT
limits, and the two force balances of a pulled liquid cell)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from cellshell import theory as th

PI = math.pi
#: Fig. 6 set-up: R = 6 µm (R̂ = 3), w = 0.6 nN/µm; Ê = 600 Pa = 0.6 kPa
R_HAT, W, E_HAT = 3.0, 0.6, 0.6


# ----------------------------------------------------------------------------- JKR
def test_jkr_zero_force_contact():
    """P = 0 in a³ = (3R̂/(4Ê))·(P + 3πwR̂ + √(6πwR̂P + (3πwR̂)²)): a³ = (3R̂/(4Ê))·6πwR̂ =
    9πwR̂²/(2Ê); for Fig. 6 (Ê = 600 Pa) 127.23 µm³, R_c = 5.030 µm, ψ = R_c/R = 0.838."""
    a3 = 3 * R_HAT / (4 * E_HAT) * 6 * PI * W * R_HAT
    assert a3 == pytest.approx(4.5 * PI * W * R_HAT**2 / E_HAT) == pytest.approx(127.2345, rel=1e-6)
    assert th.R_c_jkr(0.0, R_HAT, E_HAT, W) ** 3 == pytest.approx(a3, rel=1e-12)
    assert th.F_jkr(a3 ** (1 / 3), R_HAT, E_HAT, W) == pytest.approx(0.0, abs=1e-12)
    assert th.E_hat_jkr_rest(a3 ** (1 / 3), R_HAT, W) == pytest.approx(E_HAT, rel=1e-12)
    assert th.R_c_jkr(0.0, R_HAT, E_HAT, W) / (2 * R_HAT) == pytest.approx(0.8383, abs=1e-4)


def test_jkr_textbook_load_form():
    """Eq. 5 (F pulling) is the textbook JKR curve with the compressive load P = −F, on both
    branches (±√), at loads from compression to the pull-off."""
    K = 4 * E_HAT / 3
    s = 3 * PI * W * R_HAT
    for P in (-1.5 * PI * R_HAT * W, -4.0, -1.0, 0.0, 2.0, 10.0):
        root = math.sqrt(max(2 * s * P + s * s, 0.0))
        plus = R_HAT / K * (P + s + root)
        assert th.R_c_jkr(-P, R_HAT, E_HAT, W) ** 3 == pytest.approx(plus, rel=1e-9)
        if P <= 0:
            minus = R_HAT / K * (P + s - root)
            assert th.R_c_jkr_unstable(-P, R_HAT, E_HAT, W) ** 3 == pytest.approx(minus, rel=1e-9, abs=1e-12)
        else:
            assert np.isnan(th.R_c_jkr_unstable(-P, R_HAT, E_HAT, W))      # compression: no '−' root


def test_jkr_pulloff_and_branches_meet():
    """Pull-off 1.5πR̂w, where both branches meet at R_c³ = 9πwR̂²/(8Ê); the unstable one falls
    to 0 at F = 0; F_jkr inverts both."""
    Fs = 1.5 * PI * R_HAT * W
    res = minimize_scalar(lambda a: -th.F_jkr(a, R_HAT, E_HAT, W), bounds=(1e-6, 10.0), method="bounded",
                          options={"xatol": 1e-10})
    assert -res.fun == pytest.approx(Fs, rel=1e-9) == pytest.approx(th.F_s_jkr(R_HAT, W), rel=1e-12)
    a_star = (9 * PI * W * R_HAT**2 / (8 * E_HAT)) ** (1 / 3)
    assert res.x == pytest.approx(a_star, rel=1e-5)
    assert th.R_c_jkr_pulloff(R_HAT, E_HAT, W) == pytest.approx(a_star, rel=1e-12)
    assert th.R_c_jkr(Fs, R_HAT, E_HAT, W) == pytest.approx(a_star, rel=1e-9)
    assert th.R_c_jkr_unstable(Fs, R_HAT, E_HAT, W) == pytest.approx(a_star, rel=1e-9)
    assert th.R_c_jkr_unstable(0.0, R_HAT, E_HAT, W) == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(th.R_c_jkr_unstable(Fs * (1 + 1e-9), R_HAT, E_HAT, W))
    F = np.linspace(-5.0, Fs, 31)
    np.testing.assert_allclose(th.F_jkr(th.R_c_jkr(F, R_HAT, E_HAT, W), R_HAT, E_HAT, W), F, atol=1e-9)
    F = np.linspace(0.0, Fs, 31)
    np.testing.assert_allclose(th.F_jkr(th.R_c_jkr_unstable(F, R_HAT, E_HAT, W), R_HAT, E_HAT, W), F, atol=1e-9)
    assert np.all(np.diff(th.R_c_jkr_unstable(F, R_HAT, E_HAT, W)) > 0)  # grows with F up to the fold


def test_jkr_griffith_balance():
    """F_jkr is the Griffith balance G = (P_H − P)²/(8πÊa³) = w with the Hertz load
    P_H = 4Êa³/(3R̂) and P = −F (energy release rate of the JKR crack)."""
    a = np.linspace(0.5, 7.0, 14)
    P = -th.F_jkr(a, R_HAT, E_HAT, W)
    P_H = 4 * E_HAT * a**3 / (3 * R_HAT)
    G = (P_H - P) ** 2 / (8 * PI * E_HAT * a**3)
    np.testing.assert_allclose(G, W, rtol=1e-12)


@pytest.mark.parametrize("lam, rtol", [(1000.0, 2e-4)])
def test_jkr_is_the_maugis_dugdale_limit(lam, rtol):
    """The contact law's Maugis–Dugdale solution (cellshell.contact.maugis_dugdale) at large λ:
    P̄(ā) → −F_jkr/(πR̂w) with a = ā·(πwR̂²/K)^(1/3)."""
    a_s, P_s, _ = th.md_scales(R_HAT, E_HAT, W)
    a_bar = np.array([0.4, 0.8, 1.2, 1.6, 2.0])
    _, P_bar, _ = th.md_curve(lam, a_bar)
    np.testing.assert_allclose(-P_bar * P_s, th.F_jkr(a_bar * a_s, R_HAT, E_HAT, W), rtol=rtol, atol=rtol * P_s)


# ----------------------------------------------------------------------------- DMT
def test_dmt_load_form_and_inverse():
    """DMT a³ = (3R̂/(4Ê))(P + 2πwR̂), P = −F; F_dmt inverts it; pull-off 2πR̂w at a = 0."""
    for P in (-2 * PI * R_HAT * W, -5.0, 0.0, 3.0):
        a3 = 3 * R_HAT / (4 * E_HAT) * (P + 2 * PI * W * R_HAT)
        assert th.R_c_dmt(-P, R_HAT, E_HAT, W) ** 3 == pytest.approx(a3, rel=1e-9, abs=1e-12)
        assert th.F_dmt(a3 ** (1 / 3), R_HAT, E_HAT, W) == pytest.approx(-P, rel=1e-9, abs=1e-12)
    assert th.F_dmt(0.0, R_HAT, E_HAT, W) == pytest.approx(th.F_s_dmt(R_HAT, W), rel=1e-12)
    # free contact a³ = 1.5πwR̂²/Ê: Fig. 6a at Ê = 100 Pa gives 254.5 µm³, ψ = 6.337/6 = 1.056 (top line)
    assert th.R_c_dmt(0.0, R_HAT, 0.1, W) / (2 * R_HAT) == pytest.approx(1.0562, abs=1e-4)


def test_dmt_is_the_maugis_dugdale_limit():
    """Maugis–Dugdale at small λ tends to P̄ = ā³ − 2, the DMT curve (O(λ) off at λ = 10⁻³)."""
    a_s, P_s, _ = th.md_scales(R_HAT, E_HAT, W)
    a_bar = np.array([0.5, 1.0, 1.5, 2.0])
    _, P_bar, _ = th.md_curve(1e-3, a_bar)
    np.testing.assert_allclose(-P_bar * P_s, th.F_dmt(a_bar * a_s, R_HAT, E_HAT, W), atol=0.02 * P_s)


# ----------------------------------------------------------------------------- BWdG (Eq. 6)
def _force_balance(R_c, R_a, w, gamma):
    """Eq. 6 from two axial cuts of a pulled tensed liquid cell, not from its closed form: at the
    equator F = 2πR_aγ − πR_a²ΔP; just outside the contact line, where the free surface meets the
    contact plane at the Young–Dupré angle θ (2γ cos θ = 2γ − w), F = 2πR_cγ sin θ − πR_c²ΔP.
    Eliminating ΔP: F = (2πR_cγ sin θ − 2πγR_c²/R_a)/(1 − R_c²/R_a²)."""
    theta = math.acos(1.0 - w / (2.0 * gamma))
    return (2 * PI * R_c * gamma * math.sin(theta) - 2 * PI * gamma * R_c**2 / R_a) / (1 - (R_c / R_a) ** 2)


@pytest.mark.parametrize("gamma", [0.6, 0.8, 1.0, 1.4])
def test_bwdg_force_balance(gamma):
    R_a = 2 * R_HAT
    for psi in (0.1, 0.4, 0.6, 0.8, 0.95):
        assert th.F_bwdg(psi, R_a, W, gamma) == pytest.approx(_force_balance(psi * R_a, R_a, W, gamma), rel=1e-12)


@pytest.mark.parametrize("gamma", [0.6, 0.8, 1.0, 1.2, 1.4])
def test_bwdg_young_dupre_rest_and_liquid_pulloff(gamma):
    """F = 0 at ψ'_0 = sin θ_Y = √(w(4γ − w))/(2γ); the maximum over ψ' is the liquid
    pull-off πR̂w (R_a = 2R̂), at ψ'* = √(w/(4γ − w)). Fig. 6c's lines at F = 0, top to bottom."""
    R_a = 2 * R_HAT
    theta = math.acos(1 - W / (2 * gamma))
    p0 = math.sin(theta)
    assert p0 == pytest.approx(math.sqrt(W * (4 * gamma - W)) / (2 * gamma), rel=1e-12)
    assert th.psi_prime_bwdg_rest(W, gamma) == pytest.approx(p0, rel=1e-12)
    assert th.F_bwdg(p0, R_a, W, gamma) == pytest.approx(0.0, abs=1e-12)
    assert th.psi_prime_bwdg(0.0, R_a, W, gamma) == pytest.approx(p0, rel=1e-9)
    res = minimize_scalar(lambda p: -th.F_bwdg(p, R_a, W, gamma), bounds=(1e-6, p0), method="bounded",
                          options={"xatol": 1e-12})
    assert -res.fun == pytest.approx(PI * R_HAT * W, rel=1e-10) == pytest.approx(th.F_s_bwdg(R_HAT, W))
    assert res.x == pytest.approx(math.sqrt(W / (4 * gamma - W)), rel=1e-5)
    # normalised: F/(πR̂w) of the BWdG law does not depend on R̂ when R_a = 2R̂
    p = np.linspace(0.05, 0.95, 10)
    np.testing.assert_allclose(th.F_bwdg(p, 2 * 7.0, W, gamma) / (PI * 7.0 * W),
                               th.F_bwdg(p, R_a, W, gamma) / (PI * R_HAT * W), rtol=1e-12)


def test_fig6c_guides_ordered_at_zero_force():
    """From top to bottom at F = 0: γ = 0.6 … 1.4 (caption); values 0.866 … 0.619."""
    p0 = [float(th.psi_prime_bwdg_rest(W, g)) for g in (0.6, 0.8, 1.0, 1.2, 1.4)]
    assert np.all(np.diff(p0) < 0)
    assert p0[0] == pytest.approx(math.sqrt(3) / 2, rel=1e-12) and p0[-1] == pytest.approx(math.sqrt(3.0) / 2.8)


def test_units_si_scale():
    """µm, nN, kPa in; SI (m, N, Pa, N/m) gives metres and newtons out."""
    a = 4.0
    assert th.F_jkr(a * 1e-6, R_HAT * 1e-6, E_HAT * 1e3, W * 1e-3) == pytest.approx(
        th.F_jkr(a, R_HAT, E_HAT, W) * 1e-9, rel=1e-10)
    assert th.F_dmt(a * 1e-6, R_HAT * 1e-6, E_HAT * 1e3, W * 1e-3) == pytest.approx(
        th.F_dmt(a, R_HAT, E_HAT, W) * 1e-9, rel=1e-10)
    assert th.R_c_jkr_unstable(1e-9, R_HAT * 1e-6, E_HAT * 1e3, W * 1e-3) == pytest.approx(
        th.R_c_jkr_unstable(1.0, R_HAT, E_HAT, W) * 1e-6, rel=1e-9)
    assert th.E_hat_jkr_rest(a * 1e-6, R_HAT * 1e-6, W * 1e-3) == pytest.approx(
        th.E_hat_jkr_rest(a, R_HAT, W) * 1e3, rel=1e-10)
