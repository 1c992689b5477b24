"""Analytic references (cellshell.theory): hand-checked numbers, limits, dimensional checks."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from cellshell import theory as th

PI = math.pi


# ----------------------------------------------------------------------------- radii, moduli

def test_R_hat_and_moduli():
    assert th.R_hat(6.0, 6.0) == pytest.approx(3.0)            # 36/12
    assert th.R_hat(6.0, np.inf) == pytest.approx(6.0)         # flat partner
    assert th.R_hat(2.0, 3.0) == pytest.approx(1.2)            # 6/5
    # Ê_cell(1, 1/3) = 1/(2·(1 − 1/9)) = 9/16
    assert th.E_hat_cell(1.0, 1 / 3) == pytest.approx(0.5625)
    assert th.E_hat_pair(15.0, 1 / 3, 15.0, 1 / 3) == pytest.approx(th.E_hat_cell(15.0, 1 / 3))
    # rigid partner: Ê = E/(1 − ν²) = 15/(8/9) = 16.875
    assert th.E_hat_pair(15.0, 1 / 3, np.inf, 0.5) == pytest.approx(16.875)
    # vectorised
    np.testing.assert_allclose(th.E_hat_cell(np.array([1.0, 2.0]), 0.0), [0.5, 1.0])


# ----------------------------------------------------------------------------- pull-off forces

def test_pulloff_limits_hand():
    # R̂ = 3, w = 0.6: πR̂w = 1.8π = 5.65487 nN
    assert th.F_s_bwdg(3.0, 0.6) == pytest.approx(5.654867, rel=1e-6)
    assert th.F_s_jkr(3.0, 0.6) == pytest.approx(1.5 * 5.654867, rel=1e-6)
    assert th.F_s_dmt(3.0, 0.6) == pytest.approx(2.0 * 5.654867, rel=1e-6)
    assert th.F_s_norm(th.F_s_jkr(3.0, 0.6), 3.0, 0.6) == pytest.approx(1.5)


def test_F_s_shell_hand():
    # R̂ = 2 µm, w = 1 nN/µm, ν = 0, E_c = 8 kPa, t_c = 0.5 µm:
    # rhs = 1⁴·2⁴·1/(8·0.25) = 16/2 = 8 nN³ → F_s = 13.2·8^(1/3) = 26.4 nN
    assert th.F_s_shell(2.0, 1.0, 8.0, 0.5, 0.0) == pytest.approx(26.4)
    # Introduction: t_c = 0.2, E_c = 10, w = 1, R = 5 (R̂ = 2.5), ν = 1/3:
    # rhs = 2.5⁴·(8/9)/(10·0.04) = 39.0625·0.8889/0.4 = 86.806 → cbrt 4.4278 → F_s = 58.45 nN,
    # vs 2πR̂w = 15.71 nN: 3.7× the DMT force ("F_s ≫ 2πR̂w").
    F = th.F_s_shell(2.5, 1.0, 10.0, 0.2, 1 / 3)
    assert F == pytest.approx(58.446, rel=1e-4)
    assert F / th.F_s_dmt(2.5, 1.0) == pytest.approx(3.721, rel=1e-3)


def test_F_s_shell_is_a_force_SI():
    # The same physical input in SI (m, N, Pa, N/m) must give the canonical result × 1e-9 N/nN.
    # Holds only because Eq. 1 is dimensionally consistent with a dimensionless P*.
    F_can = th.F_s_shell(2.0, 1.0, 8.0, 0.5, 0.0)                       # nN
    F_si = th.F_s_shell(2.0e-6, 1.0e-3, 8.0e3, 0.5e-6, 0.0)             # N
    assert F_si == pytest.approx(F_can * 1e-9, rel=1e-12)


def test_F_s_shell_collapses_on_kappa():
    # F̄_s = (P*/π)(1 − ν²)^(1/3) κ^(−2/3): F̄_s depends on (R̂, w, E_c, t_c) only through κ.
    rng = np.random.default_rng(0)
    R, w, E, t = rng.uniform(1, 10, 20), rng.uniform(0.1, 1, 20), rng.uniform(1, 50, 20), rng.uniform(0.1, 2, 20)
    nu = 1 / 3
    lhs = th.F_s_norm(th.F_s_shell(R, w, E, t, nu), R, w)
    rhs = 13.2 / PI * (1 - nu**2) ** (1 / 3) * th.kappa(t, E, R, w) ** (-2 / 3)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-12)


def test_kappa_table1():
    # R = 6 → R̂ = 3; κ = 0.3·sqrt(15/(3·0.6)) = 0.3·sqrt(25/3) = 1.5/√3 = √3/2 ≈ 0.866 ("≈ 0.87")
    k = th.kappa(0.3, 15.0, th.R_hat(6.0, 6.0), 0.6)
    assert k == pytest.approx(math.sqrt(3) / 2, rel=1e-12)
    assert round(float(k), 2) == 0.87
    # κ is dimensionless: same number in SI
    assert th.kappa(0.3e-6, 15e3, 3e-6, 0.6e-3) == pytest.approx(k, rel=1e-12)


# ----------------------------------------------------------------------------- Eqs. 4, 5

# Choose R̂ = 3, Ê = 0.75 (so 3R̂/(4Ê) = 3) and w = 1/π (so πR̂w = 3).
R, E, W = 3.0, 0.75, 1.0 / PI


def test_R_c_dmt_hand():
    assert th.R_c_dmt(0.0, R, E, W) == pytest.approx(18 ** (1 / 3))   # 3·(2·3 − 0) = 18
    assert th.R_c_dmt(3.0, R, E, W) == pytest.approx(9 ** (1 / 3))    # 3·(6 − 3) = 9
    assert th.R_c_dmt(6.0, R, E, W) == pytest.approx(0.0, abs=1e-12)   # F = 2πR̂w: R_c → 0
    assert np.isnan(th.R_c_dmt(6.0 + 1e-9, R, E, W))
    assert th.R_c_dmt(6.0 - 1e-9, R, E, W) < 2e-3                       # cbrt(3e-9) = 1.4e-3


def test_R_c_jkr_hand():
    # 3πR̂w = 9
    assert th.R_c_jkr(0.0, R, E, W) == pytest.approx(54 ** (1 / 3))    # 3·(9 + 9 − 0)
    # pull-off: the paper's F is tensile positive, so the root vanishes at F = +1.5πR̂w = 4.5
    # (not −1.5πR̂w): 81 − 2·9·4.5 = 0 and R_c³ = 3·(9 − 4.5) = 13.5 = (3R̂/(4Ê))·1.5πR̂w
    assert th.R_c_jkr(4.5, R, E, W) == pytest.approx(13.5 ** (1 / 3))
    assert np.isnan(th.R_c_jkr(4.5 + 1e-9, R, E, W))
    # compression F = −12: sqrt(81 + 216) = 17.2337; 3·(9 + 17.2337 + 12) = 114.701
    assert th.R_c_jkr(-12.0, R, E, W) ** 3 == pytest.approx(3 * (21 + math.sqrt(297)))
    # general: at F = −F_s_jkr R_c³ = (3R̂/(4Ê))·(4.5 + sqrt(81 + 81) + 4.5)
    assert th.R_c_jkr(-4.5, R, E, W) ** 3 == pytest.approx(3 * (13.5 + math.sqrt(162)))


def test_R_c_standard_forms_and_SI():
    # Eq. 5 with P = −F and K = 4Ê/3 is the textbook JKR a³ = (R̂/K)(P + 3πR̂w + sqrt(6πR̂wP + (3πR̂w)²))
    Rh, Eh, w, P = 2.7, 0.4, 0.35, 1.3
    K = 4 * Eh / 3
    s = 3 * PI * Rh * w
    a3 = Rh / K * (P + s + math.sqrt(2 * s * P + s * s))
    assert th.R_c_jkr(-P, Rh, Eh, w) ** 3 == pytest.approx(a3)
    assert th.R_c_dmt(-P, Rh, Eh, w) ** 3 == pytest.approx(Rh / K * (P + 2 * PI * Rh * w))
    # lengths come out in µm: SI input (m, Pa, N/m, N) gives metres
    for f in (th.R_c_jkr, th.R_c_dmt):
        assert f(-P * 1e-9, Rh * 1e-6, Eh * 1e3, w * 1e-3) == pytest.approx(f(-P, Rh, Eh, w) * 1e-6, rel=1e-10)


def test_dmt_slope_observation_3():
    # Results, obs. 3: with R̂ = R/2 and ψ = R_c/R, Eq. 4 gives dF/dψ = −32 Ê R̂² ψ².
    Rc, Rh, Eh, w = 6.0, 3.0, 0.2, 0.6
    F = lambda psi: 2 * PI * Rh * w - 4 * Eh * (psi * Rc) ** 3 / (3 * Rh)  # noqa: E731  Eq. 4 inverted
    psi = 0.5
    assert th.R_c_dmt(F(psi), Rh, Eh, w) == pytest.approx(psi * Rc)
    dF = (F(psi + 1e-6) - F(psi - 1e-6)) / 2e-6
    assert dF == pytest.approx(-32 * Eh * Rh**2 * psi**2, rel=1e-6)


# ----------------------------------------------------------------------------- Eq. 6 (BWdG)

def test_bwdg_special_points():
    Ra, w, g = 6.0, 0.6, 0.9
    assert th.F_bwdg(0.0, Ra, w, g) == 0.0
    # free doublet ψ'_0 = sqrt(0.6·3.0)/1.8 = sqrt(1.8)/1.8 = 0.745356
    p0 = th.psi_prime_bwdg_rest(w, g)
    assert p0 == pytest.approx(0.745356, rel=1e-6)
    assert th.F_bwdg(p0, Ra, w, g) == pytest.approx(0.0, abs=1e-12)
    # maximum at ψ'* = sqrt(w/(4γ − w)) = sqrt(0.2) = 0.447214:
    # F = π·6·0.447214/0.8·(1.341641 − 1.8·0.447214) = π·6·0.559017·0.536656 = π·6·0.3 = 5.65487
    ps = th.psi_prime_bwdg_pulloff(w, g)
    assert ps == pytest.approx(math.sqrt(0.2))
    assert th.F_bwdg(ps, Ra, w, g) == pytest.approx(1.8 * PI)
    # F_max = πR_a w/2 = πR̂w for R_a = 2R̂: BWdG pull-off, for any γ > w/2
    for gam in (0.31, 0.6, 0.9, 1.4, 10.0):
        grid = np.linspace(0, 0.999, 200001)
        assert np.nanmax(th.F_bwdg(grid, Ra, w, gam)) == pytest.approx(th.F_s_bwdg(Ra / 2, w), rel=1e-6)
        assert th.F_s_bwdg_apex(Ra, w, gam) == pytest.approx(th.F_s_bwdg(Ra / 2, w))
    assert th.F_bwdg(0.9, Ra, w, g) < 0.0          # compression beyond the free doublet
    assert np.isnan(th.F_bwdg(0.3, Ra, 5.0, 1.0))  # w > 4γ: no real contact angle


def test_psi_prime_bwdg_inverse_stable_branch():
    Ra, w, g = 6.0, 0.6, 0.9
    Fmax = 0.5 * PI * Ra * w
    assert th.psi_prime_bwdg(0.0, Ra, w, g) == pytest.approx(th.psi_prime_bwdg_rest(w, g), rel=1e-10)
    assert th.psi_prime_bwdg(Fmax, Ra, w, g) == pytest.approx(math.sqrt(0.2), rel=1e-10)
    assert np.isnan(th.psi_prime_bwdg(Fmax * 1.001, Ra, w, g))
    F = np.linspace(-30.0, Fmax, 41)
    p = th.psi_prime_bwdg(F, Ra, w, g)
    np.testing.assert_allclose(th.F_bwdg(p, Ra, w, g), F, atol=1e-9)
    assert np.all(np.diff(p) < 0)                    # more pull, smaller contact
    assert np.all(p >= math.sqrt(0.2) - 1e-12) and np.all(p < 1)


# ----------------------------------------------------------------------------- MA

def test_laplace_hand():
    # 2·0.9·(1/3.5 − 1/7) = 1.8/7 = 0.257143 kPa
    assert th.P_c_laplace(0.9, 3.5, 7.0) == pytest.approx(1.8 / 7)
    # kPa out: SI (N/m, m) gives Pa
    assert th.P_c_laplace(0.9e-3, 3.5e-6, 7e-6) == pytest.approx(1.8 / 7 * 1e3)


def _brute_volume(Rc, Rp, Lp, n=200_000):
    """Midpoint slices π r(z)² dz of: sphere (radius Rc) below the mouth z = 0, meeting it at
    radius Rp; cylinder 0 < z < Lp − Rp; hemisphere of radius Rp on top."""
    z0 = -math.sqrt(Rc * Rc - Rp * Rp)                  # sphere centre below the mouth
    zo = np.linspace(z0 - Rc, 0.0, n + 1)
    zo = 0.5 * (zo[1:] + zo[:-1])
    v_out = np.sum(PI * (Rc * Rc - (zo - z0) ** 2)) * (Rc - z0) / n
    zi = np.linspace(0.0, Rp, n + 1)
    zi = 0.5 * (zi[1:] + zi[:-1])
    v_hemi = np.sum(PI * (Rp * Rp - zi**2)) * Rp / n
    return v_out + v_hemi + PI * Rp * Rp * (Lp - Rp)


def test_liquid_drop_vs_brute_force_volume():
    g, Rcell, Rp = 0.9, 6.0, 3.5
    V = 4 / 3 * PI * Rcell**3
    Rc_ref = brentq(lambda rc: _brute_volume(rc, Rp, Rp) - V, Rp, Rcell, xtol=1e-10)
    Rc = th.R_c_liquid_drop(Rcell, Rp)
    assert Rc == pytest.approx(Rc_ref, rel=1e-7)
    assert Rc == pytest.approx(5.84901, rel=1e-5)
    # ΔP_c = 1.8·(1/3.5 − 1/5.84901) = 1.8·(0.285714 − 0.170969) = 0.206542 kPa ≈ 207 Pa
    assert th.P_c_liquid_drop(g, Rcell, Rp) == pytest.approx(0.206542, rel=1e-5)
    # longer tongue (cylinder part): R_c shrinks, the Laplace pressure needed drops -> L_p = R_p is critical
    Rc_long = th.R_c_liquid_drop(Rcell, Rp, L_p=5.0)
    assert Rc_long == pytest.approx(brentq(lambda rc: _brute_volume(rc, Rp, 5.0) - V, Rp, Rcell, xtol=1e-10),
                                    rel=1e-7)
    assert Rc_long < Rc
    assert th.P_c_laplace(g, Rp, Rc_long) < th.P_c_liquid_drop(g, Rcell, Rp)
    assert np.isnan(th.R_c_liquid_drop(Rcell, Rp, L_p=3.0))      # L_p < R_p: not this geometry


# ----------------------------------------------------------------------------- Tabor / Maugis

def test_tabor_and_maugis_parameters():
    # μ(1, 1, 1, 1) = 1; λ(R̂ = 1, w = 1, Ê = 0.75 → K = 1, h0 = 1) = 2·π^(−1/3) = 1.365568
    assert th.tabor_mu(1.0, 1.0, 1.0, 1.0) == pytest.approx(1.0)
    assert th.maugis_lambda(1.0, 1.0, 0.75, 1.0) == pytest.approx(1.365568, rel=1e-6)
    assert th.z0_from_h0(0.097) == pytest.approx(0.1)
    # λ = 2(9/(16π))^(1/3)/0.97 · μ = 1.16203 μ for any parameters
    for Rh, w, Eh, h0 in [(3.0, 0.6, 56.25, 0.05), (5.0, 0.25, 16.9, 0.05), (1.0, 2.0, 3.0, 0.2)]:
        lam = th.maugis_lambda(Rh, w, Eh, h0)
        mu = th.tabor_mu(Rh, w, Eh, th.z0_from_h0(h0))
        assert lam / mu == pytest.approx(2 * (9 / (16 * PI)) ** (1 / 3) / 0.97, rel=1e-12)
        assert lam / mu == pytest.approx(1.162, abs=5e-4)
        # dimensionless: SI input gives the same number
        assert th.maugis_lambda(Rh * 1e-6, w * 1e-3, Eh * 1e3, h0 * 1e-6) == pytest.approx(lam, rel=1e-10)


def _md_first_eq_naive(lam, a, m):
    asec = np.arccos(1.0 / m)
    s = np.sqrt(m * m - 1.0)
    return lam * a * a / 2 * ((m * m - 2) * asec + s) + 4 * lam * lam * a / 3 * (s * asec - m + 1)


def test_md_curve_solves_first_equation():
    for lam in (0.05, 0.5, 1.0, 3.0, 30.0):
        a = np.array([0.05, 0.3, 0.8, 1.2, 2.0, 4.0])
        m, P, D = th.md_curve(lam, a)
        assert np.all(m >= 1.0)
        np.testing.assert_allclose(_md_first_eq_naive(lam, a, m), 1.0, rtol=1e-9)
        s = np.sqrt(m * m - 1)
        np.testing.assert_allclose(P, a**3 - lam * a * a * (s + m * m * np.arccos(1 / m)), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(D, a * a - 4 / 3 * lam * a * s, rtol=1e-9, atol=1e-12)


def test_md_curve_limits():
    a = np.array([0.3, 0.7, 1.2, 1.8])
    # λ → ∞: JKR, ā³ = P̄ + 3 ± sqrt(6P̄ + 9) ('−' on the unstable branch ā³ < 1.5)
    _, P, _ = th.md_curve(1e4, a)
    branch = np.where(a**3 >= 1.5, 1.0, -1.0)
    np.testing.assert_allclose(a**3, P + 3 + branch * np.sqrt(6 * P + 9), rtol=1e-3)
    # λ → 0: DMT, ā³ = P̄ + 2 and Δ̄ → ā² (Hertz approach). The approach converges only as √λ:
    # c̄ = ā·m → 2/sqrt(πλ) (from λπc̄²/4 ≈ 1), so ā² − Δ̄ = (4/3)λ·ā·sqrt(m² − 1) → (8/3)·sqrt(λ/π)
    # = 0.01505 at λ = 1e-4.
    lam = 1e-4
    _, P, D = th.md_curve(lam, a)
    np.testing.assert_allclose(a**3, P + 2, rtol=1e-3)
    np.testing.assert_allclose(a * a - D, 8 / 3 * math.sqrt(lam / PI), rtol=1e-2)


def test_md_pulloff_limits():
    assert th.md_pulloff(1e-4) == pytest.approx(-2.0, abs=1e-4)     # DMT
    assert th.md_pulloff(1e-2) == pytest.approx(-2.0, abs=3e-3)
    assert th.md_pulloff(1e4) == pytest.approx(-1.5, abs=1e-6)      # JKR
    assert th.md_pulloff(100.0) == pytest.approx(-1.5, abs=1e-4)
    lam = np.array([0.01, 0.1, 0.3, 1.0, 3.0, 10.0])
    P = th.md_pulloff(lam)
    assert np.all(np.diff(P) > 0)                                   # from −2 up to −1.5
    assert np.all((P > -2.0) & (P < -1.5))


def test_md_pulloff_matches_dense_curve():
    # independent path: root-solve m on a dense ā grid and take the minimum of P̄
    for lam in (0.3, 1.0, 3.0):
        a = np.linspace(0.01, 2.0, 800)
        _, P, _ = th.md_curve(lam, a)
        assert th.md_pulloff(lam) <= P.min() + 1e-12
        assert th.md_pulloff(lam) == pytest.approx(P.min(), abs=1e-4)


def test_md_dimensional_equals_integrated_pressures():
    # P(a) = ∫S2 + ∫S3 over the full circle; scales: P̄·πR̂w, ā·(πwR̂²/K)^(1/3)
    Rh, Eh, w, h0 = 3.0, 2.0, 0.6, 0.05
    a = np.array([0.2, 0.5, 1.0])
    c, P, delta = th.md_contact(a, Rh, Eh, w, h0)
    assert np.all(c >= a)
    np.testing.assert_allclose(P, th.hertz_integral(a, Rh, Eh) + th.dugdale_integral(a, c, w / h0), rtol=1e-9)
    np.testing.assert_allclose(th.md_force(a, Rh, Eh, w, h0), P)
    # Maugis approach δ = a²/R̂ − (2σ0/Ê)·sqrt(c² − a²)
    np.testing.assert_allclose(delta, a * a / Rh - 2 * (w / h0) / Eh * np.sqrt(c * c - a * a), rtol=1e-9)
    # pull-off in nN, positive, between JKR and DMT
    Fs = th.md_pulloff_force(Rh, Eh, w, h0)
    assert th.F_s_jkr(Rh, w) < Fs < th.F_s_dmt(Rh, w)


def test_md_dimensional_limits_match_eqs_4_5():
    # MD load at the Eq. 5 (JKR) / Eq. 4 (DMT) contact radius equals the applied load P = −F.
    # R̂ = 3, Ê = 0.5, w = 0.6: h0 = 1 nm gives λ = 1836 (JKR), h0 = 500 µm gives λ = 0.0037 (DMT;
    # converges only as √λ, error ≈ 0.017 πR̂w).
    Rh, Eh, w = 3.0, 0.5, 0.6
    Fs = th.F_s_bwdg(Rh, w)
    F = np.array([-3.0, 0.0, 2.0])
    assert th.maugis_lambda(Rh, w, Eh, 1e-3) == pytest.approx(1835.9, rel=1e-4)
    P = th.md_force(th.R_c_jkr(F, Rh, Eh, w), Rh, Eh, w, 1e-3)
    np.testing.assert_allclose((P + F) / Fs, 0.0, atol=1e-5)
    P = th.md_force(th.R_c_dmt(F, Rh, Eh, w), Rh, Eh, w, 500.0)
    np.testing.assert_allclose((P + F) / Fs, 0.0, atol=0.03)


# ----------------------------------------------------------------------------- Hertz, S2/S3 integrals

def test_hertz_hand_and_integrals():
    # (4/3)·3·sqrt(4)·1^(3/2) = 8 nN
    assert th.hertz_force(1.0, 4.0, 3.0) == pytest.approx(8.0)
    assert th.hertz_force(-0.1, 4.0, 3.0) == 0.0
    Rh, Eh, a = 2.0, 5.0, 0.7
    # Hertz: δ = a²/R̂ gives P = 4Êa³/(3R̂)
    assert th.hertz_force(a * a / Rh, Rh, Eh) == pytest.approx(th.hertz_integral(a, Rh, Eh))
    # S2 integrated numerically
    pH = lambda r: 2 * Eh / (PI * Rh) * math.sqrt(max(a * a - r * r, 0.0))  # noqa: E731
    assert quad(lambda r: pH(r) * 2 * PI * r, 0, a)[0] == pytest.approx(th.hertz_integral(a, Rh, Eh), rel=1e-8)


def test_dugdale_integral_vs_quadrature():
    s0, a, c = 12.0, 0.7, 1.1

    def pa(r):   # S3
        if r < a:
            return -s0 / PI * math.acos((2 * a * a - c * c - r * r) / (c * c - r * r))
        return -s0

    num = quad(lambda r: pa(r) * 2 * PI * r, 0, a, limit=200)[0] + quad(lambda r: pa(r) * 2 * PI * r, a, c)[0]
    assert th.dugdale_integral(a, c, s0) == pytest.approx(num, rel=1e-7)
    assert th.dugdale_integral(0.0, c, s0) == pytest.approx(-PI * s0 * c * c)   # uniform disc


# ----------------------------------------------------------------------------- shell

def test_inflation_strain_hand():
    # 0.3·6·(2/3)/(2·15·0.2) = 1.2/6 = 0.2 = pR/(3E t) = 1.8/9
    assert th.inflation_strain(0.3, 6.0, 15.0, 0.2) == pytest.approx(0.2)
    assert th.inflation_strain(0.3, 6.0, 15.0, 0.2, nu=0.5) == pytest.approx(0.3 * 6 * 0.5 / 6)
    assert th.inflation_strain(300.0, 6e-6, 15e3, 0.2e-6) == pytest.approx(0.2)   # dimensionless


def test_truncated_sphere_doublet_limits():
    """R_c of two liquid cells: 0 without adhesion, the hemisphere 2^{1/3}R at w = 2γ, the
    volume conserved and the Young–Dupré angle at the contact line in between."""
    from cellshell.theory import R_c_truncated_spheres

    R, g = 6.0, 0.4
    assert R_c_truncated_spheres(R, 0.0, g) == 0.0
    assert R_c_truncated_spheres(R, 2 * g, g) == pytest.approx(2 ** (1 / 3) * R, rel=1e-12)
    for w in (0.1, 0.4, 0.6):
        Rc = float(R_c_truncated_spheres(R, w, g))
        ct = 1 - w / (2 * g)
        rho = Rc / np.sqrt(1 - ct * ct)
        hcap = rho * (1 - ct)
        V = 4 / 3 * np.pi * rho ** 3 - np.pi * hcap ** 2 * (3 * rho - hcap) / 3
        assert V == pytest.approx(4 / 3 * np.pi * R ** 3, rel=1e-10)
    assert np.isnan(R_c_truncated_spheres(R, 5 * g, g))


@pytest.mark.parametrize("ratio", [0.25, 1.0, 1.5])
def test_dugdale_line_tension_against_a_minimised_profile(ratio):
    """τ of one cell's Dugdale zone: Newton-minimise the energy of a discretised 2D profile z(x)
    (tension γ, potential φ(2z)/2 per length with the Dugdale φ(g) = −w(1 − g/h) on
    0 ≤ g ≤ h and a stiff repulsion below 0) between fixed ends, and subtract the sharp corner
    at its best position between the same ends: the excess is the closed form to 1 %."""
    from scipy.linalg import solveh_banded

    from cellshell.theory import dugdale_line_tension

    g, h, K = 1.0, 1.0, 1e3
    w = ratio * g
    th = np.arccos(1 - w / (2 * g))
    L1, L2 = 3.0 * h, 4.0 * h
    Z = (L2 - (g * h / w) * np.tan(th / 2)) * np.tan(th)        # end height on the outer line
    x = np.linspace(-L1, L2, 801)
    dx, n = x[1] - x[0], x.size

    def parts(z):
        dz = np.diff(z)
        s = np.sqrt(dx * dx + dz * dz)
        gm = z[:-1] + z[1:]                                      # the gap 2z at midpoints
        phi = np.where(gm < 0, -w + w / h * gm + 0.5 * K * gm * gm, np.where(gm < h, -w * (1 - gm / h), 0.0))
        dphi = np.where(gm < 0, w / h + K * gm, np.where(gm < h, w / h, 0.0))
        return dz, s, phi, dphi, np.where(gm < 0, K, 0.0)

    def energy(z):
        _, s, phi, _, _ = parts(z)
        return g * s.sum() + 0.5 * dx * phi.sum()

    z = np.clip(x * np.tan(th), 0.0, None)
    z[-1] = Z
    for _ in range(200):                                         # Newton, tridiagonal Hessian
        dz, s, phi, dphi, d2 = parts(z)
        G = np.zeros(n)
        G[1:] += g * dz / s + 0.5 * dx * dphi
        G[:-1] += -g * dz / s + 0.5 * dx * dphi
        if np.abs(G[1:-1]).max() < 1e-11:
            break
        a, b = g * dx * dx / s**3, 0.5 * dx * d2
        diag = np.zeros(n)
        diag[1:] += a + b
        diag[:-1] += a + b
        ab = np.zeros((2, n - 2))
        ab[1], ab[0, 1:] = diag[1:-1], (b - a)[1:-1]
        step, t, E0 = -solveh_banded(ab, G[1:-1]), 1.0, energy(z)
        while t > 1e-8:
            zn = z.copy()
            zn[1:-1] += t * step
            if energy(zn) < E0:
                break
            t *= 0.5
        z = zn
    xa = np.linspace(-L1, L2, 400001)
    E_out = ((g - w / 2) * (xa + L1) + g * np.hypot(L2 - xa, Z)).min()
    assert energy(z) - E_out == pytest.approx(float(dugdale_line_tension(w, g, h)), rel=0.01)
    assert float(dugdale_line_tension(w, g, 0.3 * h)) == pytest.approx(0.3 * float(dugdale_line_tension(w, g, h)))


def test_truncated_spheres_with_a_range_widen_the_contact_at_first_order():
    """R_c(h) → the sharp Young–Dupré value as h → 0, linearly (first order in h/R_c), widened."""
    from cellshell.theory import R_c_truncated_spheres

    R, g = 6.0, 0.4
    for w in (0.1, 0.4, 0.6):
        r0 = float(R_c_truncated_spheres(R, w, g))
        d1, d2 = (float(R_c_truncated_spheres(R, w, g, h)) - r0 for h in (0.01, 0.02))
        assert d1 > 0 and d2 / d1 == pytest.approx(2.0, rel=0.01)
