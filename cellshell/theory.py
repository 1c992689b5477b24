"""Analytic references of Smeets et al. (2019): pull-off forces, contact radii, Laplace law,
Maugis–Dugdale contact, Hertz, shell stiffness.

Plain, vectorised numpy functions (scalars or arrays broadcast) in the canonical units:
length µm, force nN, modulus / pressure kPa (= nN/µm²), tension / adhesion energy nN/µm.
Equation numbers refer to the paper (1–6 main text, S1–S32 Supporting Material); the
Maugis–Dugdale equations are those written out in docs/design.md (Maugis 1992; Johnson & Greenwood
1997).

Sign conventions (they differ between sources, so each function states its own):

* ``F`` (Eqs. 4–6, DPA): applied **pulling** force, tensile positive. Pull-off happens at
  F = +F_s > 0.
* ``P`` (Maugis–Dugdale, Hertz): contact **load**, compressive positive. Pull-off happens at
  P = −F_s < 0, so F = −P.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from cellshell.contact.maugis_dugdale import md_branch, md_m_of_abar, md_pulloff_bar

__all__ = [
    "R_hat", "E_hat_cell", "E_hat_pair",
    "F_s_bwdg", "F_s_jkr", "F_s_dmt", "F_s_shell", "F_s_norm", "kappa",
    "R_c_dmt", "R_c_jkr", "hinge_bending_modulus", "reissner_stiffness", "F_bwdg", "psi_prime_bwdg", "psi_prime_bwdg_rest",
    "psi_prime_bwdg_pulloff", "F_s_bwdg_apex",
    "F_dmt", "F_jkr", "R_c_jkr_unstable", "R_c_jkr_pulloff", "E_hat_jkr_rest",
    "P_c_laplace", "R_c_liquid_drop", "P_c_liquid_drop", "R_c_truncated_spheres", "dugdale_line_tension",
    "tabor_mu", "z0_from_h0", "maugis_lambda", "md_scales",
    "md_curve", "md_pulloff", "md_contact", "md_force", "md_pulloff_force",
    "hertz_force", "hertz_integral", "dugdale_integral",
    "inflation_strain",
    "P_STAR_FIXED_LOAD", "TABOR_Z0_FACTOR",
]

#: Eq. 1 prefactor P* for fixed load (dimensionless).
P_STAR_FIXED_LOAD = 13.2
#: h0 ≈ 0.97·z0 relates the Dugdale range to the Lennard-Jones equilibrium spacing.
TABOR_Z0_FACTOR = 0.97


# --------------------------------------------------------------------------------------------
# Effective radius and moduli
# --------------------------------------------------------------------------------------------

def R_hat(R1, R2):
    """Effective radius R̂ = R1·R2/(R1 + R2) [µm] (Introduction; S2: R̂ = (κ_A + κ_B)⁻¹).

    ``R1``, ``R2`` radii [µm]; ``np.inf`` is a flat surface (R̂ = R1).
    """
    R1 = np.asarray(R1, dtype=float)
    R2 = np.asarray(R2, dtype=float)
    return 1.0 / (1.0 / R1 + 1.0 / R2)


def E_hat_cell(E_cell, nu):
    """Composite modulus of two identical cells Ê_cell = E_cell/(2(1 − ν²)) [kPa] (Introduction).

    Equal to :func:`E_hat_pair` with A = B.
    """
    E_cell = np.asarray(E_cell, dtype=float)
    nu = np.asarray(nu, dtype=float)
    return E_cell / (2.0 * (1.0 - nu * nu))


def E_hat_pair(E_A, nu_A, E_B, nu_B):
    """Effective contact modulus Ê = ((1 − ν_A²)/E_A + (1 − ν_B²)/E_B)⁻¹ [kPa] (S2).

    ``E_A``, ``E_B`` Young's moduli [kPa]; ``np.inf`` means rigid (its compliance is 0).
    """
    cA = (1.0 - np.asarray(nu_A, dtype=float) ** 2) / np.asarray(E_A, dtype=float)
    cB = (1.0 - np.asarray(nu_B, dtype=float) ** 2) / np.asarray(E_B, dtype=float)
    return 1.0 / (cA + cB)


# --------------------------------------------------------------------------------------------
# Pull-off (separation) forces
# --------------------------------------------------------------------------------------------

def F_s_bwdg(R_hat, w):
    """BWdG pull-off force of two adhesive droplets F_s = π·R̂·w [nN] (Introduction).

    ``R_hat`` [µm], ``w`` adhesion energy [nN/µm].
    """
    return np.pi * np.asarray(R_hat, dtype=float) * np.asarray(w, dtype=float)


def F_s_jkr(R_hat, w):
    """JKR pull-off force F_s = (3/2)·π·R̂·w [nN] (Introduction)."""
    return 1.5 * F_s_bwdg(R_hat, w)


def F_s_dmt(R_hat, w):
    """DMT pull-off force F_s = 2·π·R̂·w [nN] (Introduction)."""
    return 2.0 * F_s_bwdg(R_hat, w)


def F_s_shell(R_hat, w, E_c, t_c, nu_c, P_star=P_STAR_FIXED_LOAD):
    """Pull-off force of adhering thin elastic shells, Eq. 1 [nN].

    (F_s/P*)³ = w⁴·R̂⁴·(1 − ν_c²)/(E_c·t_c²), so F_s = P*·(w⁴R̂⁴(1 − ν_c²)/(E_c t_c²))^(1/3).

    Units as printed: w⁴R̂⁴ → (nN/µm)⁴·µm⁴ = nN⁴, E_c·t_c² → (nN/µm²)·µm² = nN, so the
    right-hand side is nN³ and F_s is a force with P* **dimensionless** (13.2 for fixed load).
    Eq. 1 therefore needs no re-reading. In the paper's normalisation it collapses onto κ:
    F̄_s = F_s/(πR̂w) = (P*/π)·(1 − ν_c²)^(1/3)·κ^(−2/3) with κ = t_c·sqrt(E_c/(R̂w)).

    ``R_hat`` [µm], ``w`` [nN/µm], ``E_c`` cortex modulus [kPa], ``t_c`` thickness [µm].
    """
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    rhs = w**4 * R_hat**4 * (1.0 - np.asarray(nu_c, dtype=float) ** 2) / (
        np.asarray(E_c, dtype=float) * np.asarray(t_c, dtype=float) ** 2)
    return P_star * np.cbrt(rhs)


def F_s_norm(F_s, R_hat, w):
    """Normalised separation force F̄_s = F_s/(π·R̂·w) [-] (Results): 1 BWdG, 1.5 JKR, 2 DMT."""
    return np.asarray(F_s, dtype=float) / F_s_bwdg(R_hat, w)


def kappa(t_c, E_c, R_hat, w):
    """Dimensionless cortex thickness κ = t_c·sqrt(E_c/(R̂·w)) [-] (Results; docs/design.md).

    The paper prints Ê under the root; docs/design.md takes the cortex modulus E_c, which is what
    reproduces the paper's κ ≈ 0.87 for Table 1 (R̂ = 3, E_c = 15, t_c = 0.3, w = 0.6), and
    what makes Eq. 1 a function of κ alone.
    ``t_c`` [µm], ``E_c`` [kPa], ``R_hat`` [µm], ``w`` [nN/µm].
    """
    return np.asarray(t_c, dtype=float) * np.sqrt(
        np.asarray(E_c, dtype=float) / (np.asarray(R_hat, dtype=float) * np.asarray(w, dtype=float)))


# --------------------------------------------------------------------------------------------
# Contact radius under a pulling force (Eqs. 4–6)
# --------------------------------------------------------------------------------------------

def R_c_dmt(F, R_hat, E_hat, w):
    """DMT contact radius, Eq. 4: R_c³ = (3R̂/(4Ê))·(2πR̂w − F) [µm].

    ``F`` pulling force [nN] (tensile positive), ``R_hat`` [µm], ``E_hat`` [kPa] (Ê_cell),
    ``w`` [nN/µm]. R_c → 0 at the DMT pull-off F = 2πR̂w; NaN beyond.
    """
    F = np.asarray(F, dtype=float)
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    arg = 3.0 * R_hat / (4.0 * np.asarray(E_hat, dtype=float)) * (2.0 * np.pi * R_hat * w - F)
    with np.errstate(invalid="ignore"):
        return np.where(arg >= 0.0, np.cbrt(np.where(arg >= 0.0, arg, 0.0)), np.nan)


def R_c_jkr(F, R_hat, E_hat, w):
    """JKR contact radius (stable '+' branch), Eq. 5 [µm]:

    R_c³ = (3R̂/(4Ê))·(3πR̂w + sqrt(−6πR̂wF + (3πR̂w)²) − F).

    ``F`` pulling force [nN] (tensile positive). The root's argument vanishes at the JKR
    pull-off F = +1.5πR̂w, where R_c³ = (3R̂/(4Ê))·1.5πR̂w; beyond it the result is NaN.
    """
    F = np.asarray(F, dtype=float)
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    s = 3.0 * np.pi * R_hat * w
    disc = s * s - 2.0 * s * F          # −6πR̂wF + (3πR̂w)²
    root = np.sqrt(np.where(disc >= 0.0, disc, 0.0))
    arg = 3.0 * R_hat / (4.0 * np.asarray(E_hat, dtype=float)) * (s + root - F)
    return np.where(disc >= 0.0, np.cbrt(arg), np.nan)


def F_bwdg(psi_prime, R_a, w, gamma):
    """BWdG pulling force of an adhesive vesicle doublet, Eq. 6 [nN]:

    F = π·R_a·ψ'/(1 − ψ'²)·(sqrt(w(4γ − w)) − 2γψ'),  ψ' = R_c/R_a.

    ``psi_prime`` [-] in [0, 1), ``R_a`` deformed apex radius [µm], ``w`` [nN/µm], ``gamma``
    surface tension [nN/µm] (requires w ≤ 4γ, else NaN). F = 0 at ψ' = 0 and at the free
    doublet ψ'_0 = sqrt(w(4γ − w))/(2γ) (= sin θ of Young–Dupré w = 2γ(1 − cos θ)); F > 0
    (pulling) between them, F → −∞ (compression) as ψ' → 1.
    """
    p = np.asarray(psi_prime, dtype=float)
    w = np.asarray(w, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    q = w * (4.0 * gamma - w)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(q >= 0.0, np.sqrt(np.where(q >= 0.0, q, 0.0)), np.nan)
        return np.pi * np.asarray(R_a, dtype=float) * p / (1.0 - p * p) * (s - 2.0 * gamma * p)


def psi_prime_bwdg_rest(w, gamma):
    """ψ' of the free BWdG doublet (F = 0, ψ' > 0): ψ'_0 = sqrt(w(4γ − w))/(2γ) [-] (Eq. 6)."""
    w = np.asarray(w, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.sqrt(w * (4.0 * gamma - w)) / (2.0 * gamma)


def psi_prime_bwdg_pulloff(w, gamma):
    """ψ' at the maximum of Eq. 6 (BWdG pull-off under force control) [-].

    dF/dψ' = 0 reduces to s·ψ'² − 4γψ' + s = 0 with s = sqrt(w(4γ − w)); for w < 2γ its root
    in (0, 1) is ψ'* = sqrt(w/(4γ − w)). NaN for w ≥ 2γ (no maximum inside (0, 1)).
    """
    w = np.asarray(w, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    ok = (w > 0.0) & (w < 2.0 * gamma)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, np.sqrt(w / (4.0 * gamma - w)), np.nan)


def F_s_bwdg_apex(R_a, w, gamma):
    """Maximum of Eq. 6: F_max = π·R_a·w/2 [nN] for w < 2γ (NaN otherwise).

    With R_a = 2R̂ (two equal cells) this is the BWdG pull-off π·R̂·w, independent of γ.
    """
    w = np.asarray(w, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    return np.where((w > 0.0) & (w < 2.0 * gamma), 0.5 * np.pi * np.asarray(R_a, dtype=float) * w, np.nan)


def _psi_prime_bwdg_scalar(F, R_a, w, gamma):
    lo = float(psi_prime_bwdg_pulloff(w, gamma))
    if not np.isfinite(lo) or not np.isfinite(F) or R_a <= 0.0:
        return np.nan
    Fmax = 0.5 * np.pi * R_a * w
    if F > Fmax:
        return np.nan
    if F == Fmax:
        return lo
    g = lambda p: float(F_bwdg(p, R_a, w, gamma)) - F  # noqa: E731  decreasing on (lo, 1)
    hi = 1.0 - 1e-3
    while g(hi) > 0.0:                                  # F → −∞ as ψ' → 1
        hi = 1.0 - 0.1 * (1.0 - hi)
        if 1.0 - hi < 1e-15:
            return np.nan
    return brentq(g, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)


def psi_prime_bwdg(F, R_a, w, gamma):
    """Inverse of Eq. 6 on the stable branch: ψ'(F) [-].

    Under force control the doublet is stable where dF/dψ' < 0, i.e. on ψ' ∈ [ψ'*, 1) with
    ψ'* = sqrt(w/(4γ − w)) the maximum (:func:`psi_prime_bwdg_pulloff`). That branch runs from
    ψ' → 1 (F → −∞, compression) through the free doublet ψ'_0 (F = 0) to ψ'* at
    F = F_max = πR_a·w/2; this function returns the root there (brentq). NaN for F > F_max
    (past pull-off) or w ≥ 2γ. ``F`` [nN] tensile positive, ``R_a`` [µm], ``w``, ``gamma``
    [nN/µm]; broadcasts.
    """
    return np.vectorize(_psi_prime_bwdg_scalar, otypes=[float])(F, R_a, w, gamma)


def F_dmt(R_c, R_hat, E_hat, w):
    """Eq. 4 solved for the force: DMT pulling force at contact radius R_c [nN],

    F = 2πR̂w − 4Ê·R_c³/(3R̂).

    ``R_c`` contact radius [µm] (≥ 0), ``R_hat`` [µm], ``E_hat`` combined modulus Ê_cell [kPa =
    nN/µm²], ``w`` [nN/µm]; F tensile positive. One branch: F falls monotonically from the DMT
    pull-off 2πR̂w at R_c = 0, so under force control every contact is stable (no dashed part).
    """
    R_c = np.asarray(R_c, dtype=float)
    R_hat = np.asarray(R_hat, dtype=float)
    return 2.0 * np.pi * R_hat * np.asarray(w, dtype=float) - 4.0 * np.asarray(E_hat, dtype=float) * R_c**3 / (
        3.0 * R_hat)


def F_jkr(R_c, R_hat, E_hat, w):
    """Eq. 5 solved for the force: JKR pulling force at contact radius R_c, both branches [nN],

    F = sqrt(8πwÊ·R_c³) − 4Ê·R_c³/(3R̂)

    (the Griffith balance (P_H − P)²/(8πÊR_c³) = w with the Hertz load P_H = 4ÊR_c³/(3R̂) and
    P = −F). ``R_c`` [µm] (≥ 0), ``R_hat`` [µm], ``E_hat`` Ê_cell [kPa], ``w`` [nN/µm]; F tensile
    positive. F = 0 at R_c = 0 and at the free contact R_c³ = 9πwR̂²/(2Ê); maximum 1.5πR̂w (the
    JKR pull-off) at :func:`R_c_jkr_pulloff`. Under force control R_c above that is stable (the
    '+' root, :func:`R_c_jkr`), below it unstable (:func:`R_c_jkr_unstable`).
    """
    R_c = np.asarray(R_c, dtype=float)
    E_hat = np.asarray(E_hat, dtype=float)
    a3 = R_c**3
    return np.sqrt(8.0 * np.pi * np.asarray(w, dtype=float) * E_hat * a3) - 4.0 * E_hat * a3 / (
        3.0 * np.asarray(R_hat, dtype=float))


def R_c_jkr_pulloff(R_hat, E_hat, w):
    """Contact radius at the JKR pull-off under force control [µm]: R_c³ = 9πwR̂²/(8Ê)
    (= (3R̂/(4Ê))·1.5πR̂w, Eq. 5 at F = 1.5πR̂w). ``R_hat`` [µm], ``E_hat`` [kPa], ``w`` [nN/µm]."""
    return np.cbrt(9.0 * np.pi * np.asarray(w, dtype=float) * np.asarray(R_hat, dtype=float) ** 2 / (
        8.0 * np.asarray(E_hat, dtype=float)))


def R_c_jkr_unstable(F, R_hat, E_hat, w):
    """JKR contact radius on the unstable ('−') branch of Eq. 5 [µm]:

    R_c³ = (3R̂/(4Ê))·(3πR̂w − sqrt(−6πR̂wF + (3πR̂w)²) − F).

    ``F`` pulling force [nN] (tensile positive), ``R_hat`` [µm], ``E_hat`` Ê_cell [kPa], ``w``
    [nN/µm]. Defined for 0 ≤ F ≤ 1.5πR̂w: it runs from R_c = 0 at F = 0 up to the stable branch
    (:func:`R_c_jkr`) at the pull-off; NaN outside. Drawn dashed in Fig. 6b.
    """
    F = np.asarray(F, dtype=float)
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    s = 3.0 * np.pi * R_hat * w
    disc = s * s - 2.0 * s * F
    root = np.sqrt(np.where(disc >= 0.0, disc, 0.0))
    arg = 3.0 * R_hat / (4.0 * np.asarray(E_hat, dtype=float)) * (s - root - F)
    ok = (disc >= 0.0) & (F >= 0.0)
    return np.where(ok, np.cbrt(np.where(ok, np.maximum(arg, 0.0), 0.0)), np.nan)


def E_hat_jkr_rest(R_c0, R_hat, w):
    """Combined modulus Ê [kPa] of the JKR spheres whose free contact (F = 0) has radius R_c0:
    Eq. 5 at F = 0, R_c0³ = (3R̂/(4Ê))·6πR̂w, so Ê = 9πwR̂²/(2R_c0³) (Fig. S4's modulus axis).

    ``R_c0`` [µm], ``R_hat`` [µm], ``w`` [nN/µm]; kPa = nN/µm² (× 1000 for Pa).
    """
    R_c0 = np.asarray(R_c0, dtype=float)
    with np.errstate(divide="ignore"):
        return 4.5 * np.pi * np.asarray(w, dtype=float) * np.asarray(R_hat, dtype=float) ** 2 / R_c0**3


# --------------------------------------------------------------------------------------------
# Micropipette aspiration: Laplace law and the liquid-drop reference
# --------------------------------------------------------------------------------------------

def P_c_laplace(gamma, R_p, R_c):
    """Laplace law for MA, ΔP_c = 2γ·(1/R_p − 1/R_c) [kPa].

    ``gamma`` tension [nN/µm], ``R_p`` pipette radius [µm], ``R_c`` radius of the cell outside
    the pipette [µm].
    """
    gamma = np.asarray(gamma, dtype=float)
    return 2.0 * gamma * (1.0 / np.asarray(R_p, dtype=float) - 1.0 / np.asarray(R_c, dtype=float))


def _drop_volume(R_c, R_p, L_p):
    """Volume [µm³] of the aspirated liquid drop (see :func:`R_c_liquid_drop`)."""
    h = R_c - math.sqrt(R_c * R_c - R_p * R_p)          # height of the cap cut off by the mouth
    outside = 4.0 / 3.0 * math.pi * R_c**3 - math.pi * h * h * (3.0 * R_c - h) / 3.0
    tongue = 2.0 / 3.0 * math.pi * R_p**3 + math.pi * R_p * R_p * (L_p - R_p)
    return outside + tongue


def _R_c_liquid_drop_scalar(R, R_p, L_p):
    if not (R > 0.0 and R_p > 0.0) or L_p < R_p:
        return np.nan
    V = 4.0 / 3.0 * math.pi * R**3
    if _drop_volume(R_p, R_p, L_p) >= V:                 # not even a hemisphere outside fits
        return np.nan
    # V(R_c) increases with R_c and V(R) > 4/3πR³, so the root lies in (R_p, R).
    return brentq(lambda rc: _drop_volume(rc, R_p, L_p) - V, R_p, R, xtol=1e-13)


def R_c_liquid_drop(R, R_p, L_p=None):
    """Outer radius R_c [µm] of a liquid drop of initial radius R aspirated to length L_p.

    Geometry (pipette mouth = plane z = 0, pipette axis along z, inner radius R_p; walls of zero
    thickness, tip rounding ignored):

    * outside (z ≤ 0): a sphere of radius R_c truncated by the mouth plane along the circle of
      radius R_p, i.e. the sphere minus the cap of height h = R_c − sqrt(R_c² − R_p²) that
      would poke into the pipette: V_out = 4/3πR_c³ − πh²(3R_c − h)/3;
    * inside (z ≥ 0): the tongue, a cylinder of radius R_p and length L_p − R_p capped by a
      hemisphere of radius R_p: V_in = 2/3πR_p³ + πR_p²(L_p − R_p). At the critical point
      L_p = R_p (default) it is just the hemisphere.

    R_c solves V_out + V_in = 4/3πR³ (volume conservation, brentq on (R_p, R)). NaN if
    L_p < R_p or the drop is too small. Broadcasts.
    """
    if L_p is None:
        L_p = R_p
    return np.vectorize(_R_c_liquid_drop_scalar, otypes=[float])(R, R_p, L_p)


def P_c_liquid_drop(gamma, R, R_p):
    """Critical MA pressure of a liquid drop with surface tension γ [kPa].

    ΔP_c = 2γ(1/R_p − 1/R_c) (:func:`P_c_laplace`) evaluated when the tongue is a hemisphere of
    radius R_p (L_p = R_p), with R_c the outer radius after the tongue has taken its share of the
    conserved volume 4/3πR³ (:func:`R_c_liquid_drop`). ``gamma`` [nN/µm], ``R``, ``R_p`` [µm].
    """
    return P_c_laplace(gamma, R_p, R_c_liquid_drop(R, R_p))


def _truncated_R_c(R, ct):
    """Contact radius of a sphere truncated at angle θ (cos θ = ct) with the volume 4/3πR³."""
    if ct >= 1.0:
        return 0.0
    V = 4.0 / 3.0 * math.pi * R**3

    def vol(rho):
        h = rho * (1.0 - ct)                                  # height of the cap cut off
        return 4.0 / 3.0 * math.pi * rho**3 - math.pi * h * h * (3.0 * rho - h) / 3.0 - V

    rho = brentq(vol, R, 4.0 * R, xtol=1e-13)
    return rho * math.sqrt(1.0 - ct * ct)


def dugdale_line_tension(w, gamma, h):
    """Line tension τ [nN] of one tensed cell's Dugdale zone at the Young–Dupré angle (≤ 0).

    Inner (2D) solution at the contact line of a liquid doublet: inside the zone (gap 0 < g < h)
    the stress σ0 = w/h bends the free surface (tension γ) into a circular arc of radius
    γ/σ0 = γh/w, which turns it from the contact plane to exactly θ_Y (cos θ_Y = 1 − w/(2γ))
    where its gap reaches h. Its energy in excess of the sharp corner at the apparent contact
    line (where the free surface, continued, meets the plane) is, per cell and unit length,
    τ = γh·[θ − sin θ·(2 − cos θ)]/(4(1 − cos θ)) ≈ −γhθ/6 for small θ. NaN outside
    0 < w ≤ 4γ.
    """
    def one(w, gamma, h):
        if not (gamma > 0.0 and h >= 0.0 and 0.0 < w <= 4.0 * gamma):
            return np.nan
        c = 1.0 - w / (2.0 * gamma)
        th = math.acos(c)
        return gamma * h * (th - math.sin(th) * (2.0 - c)) / (4.0 * (1.0 - c))
    return np.vectorize(one, otypes=[float])(w, gamma, h)


def _R_c_truncated_scalar(R, w, gamma, h):
    if not (R > 0.0 and gamma > 0.0 and h >= 0.0) or not 0.0 <= w <= 4.0 * gamma:
        return np.nan
    ct_Y = 1.0 - w / (2.0 * gamma)
    if h == 0.0 or w == 0.0:
        return _truncated_R_c(R, ct_Y)
    tau = float(dugdale_line_tension(w, gamma, h))            # per cell, < 0

    def balance(ct):                                          # 2γ cos θ = 2γ − w + 2τ/R_c
        return ct - ct_Y - tau / (gamma * _truncated_R_c(R, ct))

    lo = max(ct_Y - 1.0, -1.0 + 1e-12)
    if balance(lo) > 0.0:
        return np.nan
    return _truncated_R_c(R, brentq(balance, lo, ct_Y, xtol=1e-13))


def R_c_truncated_spheres(R, w, gamma, h=0.0):
    """Apparent contact radius [µm] of an adhered doublet of two liquid cells (liquid / BWdG limit).

    Each cell of rest radius R (volume 4/3πR³, conserved) with surface tension γ [nN/µm]
    becomes a sphere of radius ρ truncated by the contact plane; the Young–Dupré balance at the
    contact line, 2γ·cos θ = 2γ − w (two tensed cortices in the contact, adhesion energy w
    [nN/µm]), fixes the angle θ between free surface and contact plane, cos θ = 1 − w/(2γ).
    Then R_c = ρ·sin θ with ρ from the volume of the truncated sphere. NaN outside
    0 ≤ w ≤ 4γ. Broadcasts.

    A finite adhesive range h [µm] (Dugdale zone) gives each cell's contact line the negative
    line tension τ of :func:`dugdale_line_tension`; the modified Young balance
    2γ cos θ = 2γ − w + 2τ/R_c then widens the contact by O(h/R_c) (first order in h/R_c,
    τ taken at θ_Y). h = 0 is the sharp Young–Dupré limit.
    """
    return np.vectorize(_R_c_truncated_scalar, otypes=[float])(R, w, gamma, h)


# --------------------------------------------------------------------------------------------
# Tabor / Maugis parameters
# --------------------------------------------------------------------------------------------

def z0_from_h0(h0):
    """Equilibrium spacing z0 = h0/0.97 [µm] from the Dugdale range h0 (Maugis 1992)."""
    return np.asarray(h0, dtype=float) / TABOR_Z0_FACTOR


def tabor_mu(R_hat, w, E_hat, z0):
    """Tabor parameter μ = (R̂w²/(Ê²z0³))^(1/3) [-]. ``R_hat``, ``z0`` [µm], ``w`` [nN/µm], ``E_hat`` [kPa]."""
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    E_hat = np.asarray(E_hat, dtype=float)
    return np.cbrt(R_hat * w * w / (E_hat * E_hat * np.asarray(z0, dtype=float) ** 3))


def maugis_lambda(R_hat, w, E_hat, h0):
    """Maugis parameter λ = 2σ0·(R̂/(πwK²))^(1/3) [-], σ0 = w/h0 (S4), K = 4Ê/3.

    λ = 2(9/(16π))^(1/3)/0.97·μ ≈ 1.162·μ. ``h0`` [µm], others as :func:`tabor_mu`.
    """
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    K = 4.0 / 3.0 * np.asarray(E_hat, dtype=float)
    sigma0 = w / np.asarray(h0, dtype=float)
    return 2.0 * sigma0 * np.cbrt(R_hat / (np.pi * w * K * K))


def md_scales(R_hat, E_hat, w):
    """Scales of the Maugis–Dugdale normalisation: (a_s [µm], P_s [nN], δ_s [µm]).

    a = ā·a_s, a_s = (πwR̂²/K)^(1/3); P = P̄·P_s, P_s = πR̂w; δ = Δ̄·δ_s, δ_s = (π²w²R̂/K²)^(1/3);
    K = 4Ê/3.
    """
    R_hat = np.asarray(R_hat, dtype=float)
    w = np.asarray(w, dtype=float)
    K = 4.0 / 3.0 * np.asarray(E_hat, dtype=float)
    return (np.cbrt(np.pi * w * R_hat**2 / K), np.pi * R_hat * w,
            np.cbrt(np.pi**2 * w * w * R_hat / (K * K)))


# --------------------------------------------------------------------------------------------
# Maugis–Dugdale solution (docs/design.md): the contact kernel's law
# (:mod:`cellshell.contact.maugis_dugdale`, one MD implementation), vectorised.
# --------------------------------------------------------------------------------------------

_m_of_abar = np.vectorize(lambda a, lam: md_m_of_abar(a, lam) if (lam > 0 and a > 0) else np.nan,
                          otypes=[float])
_branch = np.vectorize(lambda th, lam: md_branch(th, lam)[2:], otypes=[float, float])


def md_curve(lam, a_bar):
    """Maugis–Dugdale solution at given λ and ā: returns (m, P̄, Δ̄) [-] (docs/design.md).

    Solves (λā²/2)·[(m² − 2)·arcsec m + sqrt(m² − 1)] + (4λ²ā/3)·[sqrt(m² − 1)·arcsec m − m + 1] = 1
    for m = c/a ≥ 1 (unique: the left side increases monotonically from 0 at m = 1), then
    P̄ = ā³ − λā²·[sqrt(m² − 1) + m²·arcsec m] (load, compressive positive, P̄ = P/(πR̂w)) and
    Δ̄ = ā² − (4/3)·λ·ā·sqrt(m² − 1) (approach). ``lam`` > 0, ``a_bar`` > 0; broadcasts.
    """
    lam_b, a_b = np.broadcast_arrays(np.asarray(lam, dtype=float), np.asarray(a_bar, dtype=float))
    m = _m_of_abar(a_b, lam_b)
    D_bar, P_bar = _branch(np.arccos(1.0 / m), lam_b)
    return m, P_bar, D_bar


def md_pulloff(lam):
    """Normalised Maugis–Dugdale pull-off load under load control, P̄_min = min over the curve [-].

    P̄ = P/(πR̂w) (compressive positive), so the pull-off force is F_s = −P̄_min·πR̂w. Includes the
    ā → 0 end of the curve (where the minimum sits for small λ). Limits: −2 (DMT) for λ → 0,
    −1.5 (JKR) for λ → ∞. ``lam`` > 0; broadcasts.
    """
    return np.vectorize(lambda l: md_pulloff_bar(l) if l > 0 else np.nan, otypes=[float])(lam)


def md_contact(a, R_hat, E_hat, w, h0):
    """Dimensional MD state at contact radius ``a`` [µm]: returns (c [µm], P [nN], δ [µm]).

    c = m·a is the outer radius of the Dugdale zone, P the load (compressive positive; equal to
    :func:`hertz_integral` + :func:`dugdale_integral` at (a, c)), δ the approach.
    ``R_hat`` [µm], ``E_hat`` [kPa], ``w`` [nN/µm], ``h0`` [µm].
    """
    a = np.asarray(a, dtype=float)
    lam = maugis_lambda(R_hat, w, E_hat, h0)
    a_s, P_s, d_s = md_scales(R_hat, E_hat, w)
    m, P_bar, D_bar = md_curve(lam, a / a_s)
    return m * a, P_bar * P_s, D_bar * d_s


def md_force(a, R_hat, E_hat, w, h0):
    """MD load P(a) [nN] (compressive positive) at contact radius ``a`` [µm]; see :func:`md_contact`."""
    return md_contact(a, R_hat, E_hat, w, h0)[1]


def md_pulloff_force(R_hat, E_hat, w, h0):
    """MD pull-off force F_s = −P̄_min(λ)·πR̂w [nN] (positive), λ from :func:`maugis_lambda`."""
    lam = maugis_lambda(R_hat, w, E_hat, h0)
    return -md_pulloff(lam) * F_s_bwdg(R_hat, w)


# --------------------------------------------------------------------------------------------
# Hertz and the integrated S2/S3 pressures
# --------------------------------------------------------------------------------------------

def hertz_force(delta, R_hat, E_hat):
    """Hertz load P = (4/3)·Ê·sqrt(R̂)·δ^(3/2) [nN] (compressive positive; 0 for δ ≤ 0).

    ``delta`` approach [µm], ``R_hat`` [µm], ``E_hat`` [kPa].
    """
    d = np.asarray(delta, dtype=float)
    return 4.0 / 3.0 * np.asarray(E_hat, dtype=float) * np.sqrt(np.asarray(R_hat, dtype=float)) * \
        np.where(d > 0.0, d, 0.0) ** 1.5


def hertz_integral(a, R_hat, E_hat):
    """Integral of the Hertz pressure S2 over the contact disc r < a: 4Ê·a³/(3R̂) [nN]."""
    return 4.0 * np.asarray(E_hat, dtype=float) * np.asarray(a, dtype=float) ** 3 / (
        3.0 * np.asarray(R_hat, dtype=float))


def dugdale_integral(a, c, sigma0):
    """Integral of the Dugdale traction S3 over the disc r < c [nN] (negative: adhesive):

    −2σ0·[a·sqrt(c² − a²) + c²·arccos(a/c)],  ``a`` ≤ ``c`` [µm], ``sigma0`` = w/h0 [kPa].
    At a = 0 it is the uniform traction −πσ0c².
    """
    a = np.asarray(a, dtype=float)
    c = np.asarray(c, dtype=float)
    return -2.0 * np.asarray(sigma0, dtype=float) * (
        a * np.sqrt(np.maximum(c * c - a * a, 0.0)) + c * c * np.arccos(np.clip(a / c, -1.0, 1.0)))


# --------------------------------------------------------------------------------------------
# Shell stiffness
# --------------------------------------------------------------------------------------------

def hinge_bending_modulus(k_b):
    """Continuum bending modulus κ (nN·µm) of the hinge energy k_b(1 − cos(θ − θ*)) (S9) on an
    equilateral triangulation: κ = (√3/2)·k_b (Seung & Nelson 1988; the Gaussian modulus differs)."""
    return 0.5 * math.sqrt(3.0) * np.asarray(k_b, float)


def reissner_stiffness(E_c, t_c, nu_c, R):
    """Point-load stiffness k = F/w (nN/µm) of a thin spherical shell of radius R µm (Reissner
    1946): k = 8√(κY)/R with Y = E_c·t_c (S8) and κ the bending modulus of the model's hinges,
    :func:`hinge_bending_modulus` of k_b (S10). Valid for w ≲ t_c and pole regions of size
    ℓ_R = (κ/Y)^(1/4)·√R ≪ R. Two plates indent both poles: F = k·R·ε, ε = (2R − Δz)/(2R)."""
    k_b = E_c * t_c**3 / (12.0 * (1.0 - nu_c**2))
    return 8.0 * np.sqrt(hinge_bending_modulus(k_b) * E_c * t_c) / R


def inflation_strain(p, R, E_c, t_c, nu=1.0 / 3.0):
    """Equibiaxial membrane strain of a thin sphere under pressure p: ε = pR(1 − ν)/(2E_c t_c) [-].

    Membrane stress σ = pR/(2t_c), ε = σ(1 − ν)/E_c; at ν = 1/3, ε = pR/(3E_c t_c) (a Van Gelder
    spring network, S8, has 2D modulus Y = E_c·t_c and ν = 1/3). ``p`` [kPa], ``R``, ``t_c`` [µm],
    ``E_c`` [kPa].
    """
    return np.asarray(p, dtype=float) * np.asarray(R, dtype=float) * (1.0 - np.asarray(nu, dtype=float)) / (
        2.0 * np.asarray(E_c, dtype=float) * np.asarray(t_c, dtype=float))
