"""Maugis–Dugdale (MD) law between two elastic spherical asperities (S1–S4).

Units: lengths µm, moduli/pressures kPa (nN/µm²), w nN/µm, forces nN. Sign: p > 0 repulsive;
δ is the approach of the two undeformed spheres along the pair normal
(δ = R_A + R_B − |C_B − C_A|; δ > 0 overlap, δ < 0 gap).

Dimensionless form (Maugis 1992; Johnson & Greenwood 1997), K = 4Ê/3, σ0 = w/h0 (S4), m = c/a,
λ = 2σ0 (R̂/(π w K²))^(1/3), ā = a/L with L = (π w R̂²/K)^(1/3), Δ̄ = δ/D with
D = (π² w² R̂/K²)^(1/3), P̄ = P/(π R̂ w):

  (MD1)  (λā²/2)[(m²−2) arcsec m + √(m²−1)] + (4λ²ā/3)[√(m²−1) arcsec m − m + 1] = 1
  (MD2)  P̄ = ā³ − λā²[√(m²−1) + m² arcsec m]
  (MD3)  Δ̄ = ā² − (4/3) λ ā √(m²−1)

How we solve. Parametrise the contact branch by θ = arcsec m ∈ (0, π/2). For fixed θ, (MD1) is
a quadratic A ā² + B ā − 1 = 0 with A, B ≥ 0, so ā(θ) = 2/(B + √(B²+4A)) in closed form
(ā → ∞ as θ → 0, i.e. the Hertz limit c → a; ā → 0 as θ → π/2, the a = 0 junction), and (MD3)
gives Δ̄(θ). A given δ is then one bisection in θ.

The separated regime (a = 0: surfaces within the Dugdale range but not touching). A uniform
traction σ0 on a circle of radius c pulls the two surfaces together by 4σ0c/(πÊ) at r = c and by
2σ0c/Ê at r = 0 (Johnson, Contact Mechanics §3.4); the Dugdale zone ends where the gap is h0:
  δ = c²/(2R̂) − 4σ0c/(πÊ) − h0,   P = −π σ0 c²,   centre gap −δ − 2σ0c/Ê ≥ 0,
i.e. Δ̄ = c̄²/2 − (8λ/3π) c̄ − 2/(πλ), P̄ = −(πλ/2) c̄². It meets the contact branch at a = 0 at
c̄0 = 2/(B0 + √(B0² + πλ)), B0 = (4λ²/3)(π/2 − 1), Δ̄_J = −(4/3)λ c̄0 (the limit of MD1–MD3 as
ā → 0, m → ∞, ā·m → c̄0). So c̄ ∈ [0, c̄0] (separated) followed by ā ∈ (0, ∞) (contact) is ONE
continuous curve in (δ, P), starting at (δ = −h0, P = 0).

Branch choice (single-valued law). The curve is multivalued in δ where it turns back. We take
the stable state under displacement control: the root with the largest contact (largest c̄ on
the separated part, largest ā on the contact part), i.e. the MD unloading curve, and zero force
for δ below the curve's global minimum δ_min (the MD jump-out). Consequences:
* λ < λ_J ≈ 0.94 (c̄0 > 8λ/3π): the minimum lies on the separated part; the law is continuous at
  the a = 0 junction (tested), separated for δ_min ≤ δ < δ_J, and jumps to 0 below
  δ_min = −h0 − (4σ0R̂/πÊ)²/(2R̂) by πσ0(4σ0R̂/πÊ)² (→ 0 in the DMT limit λ → 0).
* λ > λ_J (JKR side): the stable contact branch ends at its own minimum with a > 0 and a finite
  force (JKR-like fixed-grip jump-out); the a = 0 state is never stable.
* w = 0: pure Hertz, a = c = √(R̂δ) for δ > 0.
The law has no memory (no loading/unloading hysteresis): every pair is on the unloading curve.
The range −δ_min can exceed h0 (by the elastic neck); :func:`md_min_delta` gives it so callers
can size the detection margin.

Two modes for the kernels (``md_mode``):
* "full" (MODE_FULL, :func:`md_solve`): the above, a and c from MD1–MD3.
* "geometric" (MODE_GEOMETRIC, :func:`md_solve_geometric`, the default in the kernels): the
  "modified MD" of the paper's code (Mpacts' MD contact models state "geometric contact radius is
  used as inner radius a, so only c is calculated"): a = √(R̂δ) for δ > 0, c = m·a with m from MD1
  (unique: MD1 increases with m), P from MD2 / S2–S3. For −h0 < δ ≤ 0 (separated, a = 0):
  c = c0·√(1 + δ/h0), c0 = c̄0·L the a → 0 limit of MD1 — DMT's rigid-gap Dugdale zone
  c² = 2R̂(h0 + δ) rescaled by c0²/(2R̂h0) (= 1 in the DMT limit) to join the contact branch; zero
  for δ ≤ −h0. Single-valued and continuous for every λ, range h0 in the undeformed gap (as S4
  says: "h0 … beyond which the adhesive traction drops to zero"), and its load curve P(a) is the
  MD curve, so the pull-off force is MD's (DMT 2πR̂w, JKR 1.5πR̂w limits). The elastic neck
  (MD3's adhesive term) is left to the deforming mesh instead of the per-pair asperity, which
  with large R̂ (flattened contacts) and soft Ê would otherwise reach µm-scale gaps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cellshell._numba import njit

PI = math.pi
HALF_PI = 0.5 * math.pi
_TH_LO = 1e-9          # θ range for the contact branch (m = sec θ)
_TH_HI = HALF_PI - 1e-10
_N_BISECT = 80
_N_GOLDEN = 70

STATE_NONE = 0        # no interaction (beyond δ_min)
STATE_SEPARATED = 1   # a = 0, Dugdale zone of radius c only
STATE_CONTACT = 2     # a > 0


# ---------------------------------------------------------------- dimensionless kernels
@njit
def md_branch(theta, lam):
    """Contact branch at θ = arcsec m: returns (ā, m, Δ̄, P̄) from MD1–MD3 (dimensionless)."""
    m = 1.0 / math.cos(theta)
    s = math.tan(theta)
    if theta < 2e-3:   # series, avoids cancellation as m → 1
        t2 = theta * theta
        b1 = theta * t2 * (4.0 / 3.0 + 0.8 * t2)          # (m²−2)θ + √(m²−1)
        b2 = t2 * (0.5 + 0.125 * t2)                        # √(m²−1)θ − m + 1
    else:
        b1 = (m * m - 2.0) * theta + s
        b2 = s * theta - m + 1.0
    A = 0.5 * lam * b1
    B = (4.0 / 3.0) * lam * lam * b2
    abar = 2.0 / (B + math.sqrt(B * B + 4.0 * A))
    dbar = abar * abar - (4.0 / 3.0) * lam * abar * s
    pbar = abar ** 3 - lam * abar * abar * (s + m * m * theta)
    return abar, m, dbar, pbar


@njit
def md_junction(lam):
    """a = 0 junction: (c̄0, Δ̄_J)."""
    B0 = (4.0 / 3.0) * lam * lam * (HALF_PI - 1.0)
    c0 = 2.0 / (B0 + math.sqrt(B0 * B0 + PI * lam))
    return c0, -(4.0 / 3.0) * lam * c0


@njit
def _bisect_branch(lam, dbar_t, th_lo, th_hi):
    # Δ̄(θ) − Δ̄_t > 0 at th_lo, ≤ 0 at th_hi; returns θ of the crossing
    for _ in range(_N_BISECT):
        th = 0.5 * (th_lo + th_hi)
        d = md_branch(th, lam)[2]
        if d > dbar_t:
            th_lo = th
        else:
            th_hi = th
        if th_hi - th_lo < 1e-16:
            break
    return 0.5 * (th_lo + th_hi)


@njit
def _golden_branch(lam, lo, hi, comp, n_iter):
    """Golden-section minimum over θ ∈ [lo, hi] of component ``comp`` of :func:`md_branch`
    (2: Δ̄, 3: P̄); returns (lo, hi, f_min) of the final bracket."""
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    x1 = hi - g * (hi - lo)
    x2 = lo + g * (hi - lo)
    f1 = md_branch(x1, lam)[comp]
    f2 = md_branch(x2, lam)[comp]
    for _ in range(n_iter):
        if hi - lo <= 1e-15 * hi:
            break
        if f1 < f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = md_branch(x1, lam)[comp]
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = md_branch(x2, lam)[comp]
    return lo, hi, min(f1, f2)


@njit
def md_branch_min(lam):
    """Golden-section minimum of Δ̄(θ) over the contact branch: (θ_min, Δ̄_min)."""
    lo, hi, _ = _golden_branch(lam, 1e-3, _TH_HI, 2, _N_GOLDEN)
    th = 0.5 * (lo + hi)
    dj = md_junction(lam)[1]
    d = md_branch(th, lam)[2]
    if th > HALF_PI - 1e-6 or d >= dj - 1e-12 * (1.0 + abs(dj)):
        return HALF_PI, dj
    return th, d


@njit
def md_pulloff_bar(lam):
    """Pull-off load under load control, P̄_min (P̄ = P/(πR̂w), compressive positive): the
    minimum of MD2's P̄ over the contact branch and its a → 0 end, −(π/2)λc̄0² [-]. Limits −2
    (DMT, λ → 0) and −1.5 (JKR, λ → ∞). θ is scanned on a grid dense at both ends (the minimum
    sits at θ ~ 1/λ for large λ and at the a = 0 end for small λ), then refined by golden
    section between the neighbours of the smallest sample."""
    c0 = md_junction(lam)[0]
    best = -0.5 * PI * lam * c0 * c0
    n = 400
    th = np.empty(2 * n)
    for k in range(n):
        f = 10.0 ** (-9.0 + 9.0 * k / (n - 1))
        th[k] = f * HALF_PI
        th[n + k] = HALF_PI - 10.0 ** (-12.0 + 12.0 * k / (n - 1)) * HALF_PI
    th = np.sort(th)
    kb = -1
    pb = math.inf
    for k in range(th.shape[0]):
        if not (0.0 < th[k] < HALF_PI):
            continue
        pk = md_branch(th[k], lam)[3]
        if pk < pb:
            pb = pk
            kb = k
    if kb < 0:
        return best
    lo = th[kb - 1] if kb > 0 else th[kb]
    hi = th[kb + 1] if kb + 1 < th.shape[0] and th[kb + 1] < HALF_PI else th[kb]
    return min(best, pb, _golden_branch(lam, lo, hi, 3, 200)[2])


@njit
def md_solve_bar(dbar_t, lam):
    """Stable MD state for Δ̄_t at Maugis parameter λ > 0.

    Returns (state, ā, c̄, P̄): state 0 none, 1 separated (ā = 0), 2 contact."""
    c0, dj = md_junction(lam)
    if dbar_t >= dj:
        th = _bisect_branch(lam, dbar_t, _TH_LO, _TH_HI)
        abar, m, _, pbar = md_branch(th, lam)
        return STATE_CONTACT, abar, abar * m, pbar
    th_min, dmin = md_branch_min(lam)
    if th_min < HALF_PI:                       # JKR side: minimum inside the contact branch
        if dbar_t < dmin:
            return STATE_NONE, 0.0, 0.0, 0.0
        th = _bisect_branch(lam, dbar_t, _TH_LO, th_min)
        abar, m, _, pbar = md_branch(th, lam)
        return STATE_CONTACT, abar, abar * m, pbar
    # separated branch, larger root of c̄²/2 − b c̄ − 2/(πλ) − Δ̄ = 0, b = 8λ/(3π)
    b = 8.0 * lam / (3.0 * PI)
    disc = b * b + 2.0 * (dbar_t + 2.0 / (PI * lam))
    if disc < 0.0:
        return STATE_NONE, 0.0, 0.0, 0.0
    cbar = b + math.sqrt(disc)
    if cbar > c0:
        cbar = c0
    return STATE_SEPARATED, 0.0, cbar, -0.5 * PI * lam * cbar * cbar


# ---------------------------------------------------------------- dimensional kernels
@njit
def md_scales(R, E, w, h0):
    """(λ, L, D, σ0): Maugis parameter, length scales of ā/c̄ and Δ̄ (µm), σ0 = w/h0 (kPa)."""
    K = 4.0 * E / 3.0
    sig0 = w / h0
    lam = 2.0 * sig0 * (R / (PI * w * K * K)) ** (1.0 / 3.0)
    L = (PI * w * R * R / K) ** (1.0 / 3.0)
    D = (PI * PI * w * w * R / (K * K)) ** (1.0 / 3.0)
    return lam, L, D, sig0


@njit
def md_solve(delta, R, E, w, h0):
    """MD state for approach δ (µm) of asperities with R̂ = R (µm), Ê = E (kPa), w (nN/µm), h0 (µm).

    Returns (state, a, c, P): Hertz radius a, Dugdale radius c (µm), net load P (nN, > 0
    repulsive). w ≤ 0 gives Hertz (a = c = √(Rδ))."""
    if w <= 0.0:
        if delta <= 0.0:
            return STATE_NONE, 0.0, 0.0, 0.0
        a = math.sqrt(R * delta)
        return STATE_CONTACT, a, a, 4.0 * E * a ** 3 / (3.0 * R)
    lam, L, D, _ = md_scales(R, E, w, h0)
    st, abar, cbar, pbar = md_solve_bar(delta / D, lam)
    return st, abar * L, cbar * L, pbar * PI * R * w


MODE_FULL = 0        # MD1–MD3: a and c from δ (stable unloading branch)
MODE_GEOMETRIC = 1   # "modified MD": a = √(R̂δ) geometric, c from MD1 (the default in kernels)


@njit
def _md1_and_slope(th, abar, lam):
    """MD1 residual f(θ) = A ā² + B ā − 1 and df/dθ (m = sec θ)."""
    m = 1.0 / math.cos(th)
    s = math.tan(th)
    if th < 2e-3:
        t2 = th * th
        b1 = th * t2 * (4.0 / 3.0 + 0.8 * t2)
        b2 = t2 * (0.5 + 0.125 * t2)
        d1 = 4.0 * t2 + 4.0 * t2 * t2
        d2 = th + 0.5 * th * t2
    else:
        b1 = (m * m - 2.0) * th + s
        b2 = s * th - m + 1.0
        d1 = 2.0 * (m * m * (s * th + 1.0) - 1.0)
        d2 = m * m * th + s * (1.0 - m)
    ka = 0.5 * lam * abar * abar
    kb = (4.0 / 3.0) * lam * lam * abar
    return ka * b1 + kb * b2 - 1.0, ka * d1 + kb * d2


@njit
def md_m_of_abar(abar, lam):
    """Solve MD1 for m at given ā > 0 (MD1 is increasing in m): safeguarded Newton in
    θ = arcsec m on the bracket (0, π/2)."""
    lo, hi = _TH_LO, _TH_HI
    th = 0.5 * (lo + hi)
    for _ in range(200):
        f, df = _md1_and_slope(th, abar, lam)
        if f < 0.0:
            lo = th
        else:
            hi = th
        step = f / df if df > 0.0 else 0.0
        tn = th - step
        if not (lo < tn < hi) or df <= 0.0:
            tn = 0.5 * (lo + hi)
        if abs(tn - th) < 1e-15 or hi - lo < 1e-16:
            th = tn
            break
        th = tn
    return 1.0 / math.cos(th)


@njit
def md_solve_geometric(delta, R, E, w, h0):
    """"Modified" MD (geometric a): a = √(R̂δ) for δ > 0 and c = m·a with m from MD1; for
    −h0 < δ ≤ 0 (separated, a = 0) c = c0·√(1 + δ/h0) with c0 the a → 0 limit of MD1, which is
    DMT's rigid-gap Dugdale zone c² = 2R̂(h0 + δ) rescaled to meet the contact branch; zero for
    δ ≤ −h0. Continuous and single-valued in δ for every λ; range h0. Returns (state, a, c, P)."""
    if w <= 0.0:
        if delta <= 0.0:
            return STATE_NONE, 0.0, 0.0, 0.0
        a = math.sqrt(R * delta)
        return STATE_CONTACT, a, a, 4.0 * E * a ** 3 / (3.0 * R)
    if delta <= -h0:
        return STATE_NONE, 0.0, 0.0, 0.0
    lam, L, D, sig0 = md_scales(R, E, w, h0)
    if delta <= 0.0:
        c = md_junction(lam)[0] * L * math.sqrt(1.0 + delta / h0)
        return STATE_SEPARATED, 0.0, c, -PI * sig0 * c * c
    a = math.sqrt(R * delta)
    m = md_m_of_abar(a / L, lam)
    c = m * a
    return STATE_CONTACT, a, c, md_load(a, c, R, E, sig0)


@njit
def md_state(delta, R, E, w, h0, mode):
    """Dispatch: MODE_FULL → :func:`md_solve`, MODE_GEOMETRIC → :func:`md_solve_geometric`."""
    if mode == MODE_FULL:
        return md_solve(delta, R, E, w, h0)
    return md_solve_geometric(delta, R, E, w, h0)


@njit
def md_min_delta(R, E, w, h0):
    """Most negative approach δ_min (µm) with a nonzero MD force (the jump-out point)."""
    if w <= 0.0:
        return 0.0
    lam, L, D, _ = md_scales(R, E, w, h0)
    th_min, dmin = md_branch_min(lam)
    if th_min < HALF_PI:
        return dmin * D
    b = 8.0 * lam / (3.0 * PI)
    return (-0.5 * b * b - 2.0 / (PI * lam)) * D


@njit
def md_pressure(r, a, c, R, E, sig0):
    """MD pressure p(r) (kPa, > 0 repulsive), S1–S3: Hertz (S2) + Dugdale traction (S3)."""
    if r >= c:
        return 0.0
    if r >= a:
        return -sig0
    p = 2.0 * E / (PI * R) * math.sqrt(a * a - r * r)
    if c > a and sig0 > 0.0:
        arg = (2.0 * a * a - c * c - r * r) / (c * c - r * r)
        if arg < -1.0:
            arg = -1.0
        elif arg > 1.0:
            arg = 1.0
        p -= sig0 / PI * math.acos(arg)
    return p


@njit
def md_load(a, c, R, E, sig0):
    """Closed-form ∫p dA (nN): 4Êa³/(3R̂) − 2σ0[a√(c²−a²) + c² arccos(a/c)]."""
    ph = 4.0 * E * a ** 3 / (3.0 * R)
    if c <= 0.0 or sig0 <= 0.0:
        return ph
    q = a / c
    if q > 1.0:
        q = 1.0
    return ph - 2.0 * sig0 * (a * math.sqrt(max(c * c - a * a, 0.0)) + c * c * math.acos(q))


# ---------------------------------------------------------------- python face
def composite_modulus(E_A: float, nu_A: float, E_B: float = math.inf, nu_B: float = 0.0) -> float:
    """Ê_AB = ((1−ν_A²)/E_A + (1−ν_B²)/E_B)⁻¹ (kPa); E = inf is rigid."""
    s = 0.0
    for E, nu in ((E_A, nu_A), (E_B, nu_B)):
        if math.isfinite(E):
            s += (1.0 - nu * nu) / E
    if s == 0.0:
        raise ValueError("two rigid bodies have no composite modulus")
    return 1.0 / s


@dataclass(frozen=True)
class ContactLaw:
    """MD law for one pair of materials. E_hat kPa, w nN/µm, h0 µm, lambda_n/lambda_t kPa·s/µm;
    md_mode "geometric" (default, as in the kernels) or "full"."""

    E_hat: float
    w: float
    h0: float = 0.05
    lambda_n: float = 0.0
    lambda_t: float = 0.0
    md_mode: str = "geometric"

    def __post_init__(self):
        if not (self.E_hat > 0 and self.h0 > 0 and self.w >= 0):
            raise ValueError("need E_hat > 0, h0 > 0, w >= 0")
        if self.md_mode not in ("geometric", "full"):
            raise ValueError("md_mode must be 'geometric' or 'full'")

    @property
    def mode(self) -> int:
        return MODE_GEOMETRIC if self.md_mode == "geometric" else MODE_FULL

    @property
    def sigma0(self) -> float:
        """σ0 = w/h0 (kPa), S4."""
        return self.w / self.h0

    def maugis_lambda(self, R: float) -> float:
        """Maugis parameter λ = 2σ0 (R̂/(π w K²))^(1/3) for R̂ = R µm (0 without adhesion)."""
        return md_scales(R, self.E_hat, self.w, self.h0)[0] if self.w > 0 else 0.0

    def solve(self, delta: float, R: float):
        """(state, a, c, P) for approach δ (µm) and R̂ (µm): state 0 none / 1 separated /
        2 contact, a and c µm, P nN (> 0 repulsive)."""
        return md_state(float(delta), float(R), self.E_hat, self.w, self.h0, self.mode)

    def pressure(self, r, a: float, c: float, R: float) -> np.ndarray:
        """p(r) kPa (S1–S3) for radii r µm."""
        r = np.atleast_1d(np.asarray(r, float))
        return np.array([md_pressure(ri, a, c, R, self.E_hat, self.sigma0) for ri in r])

    def energy(self, delta: float, R: float) -> float:
        """Interaction energy U(δ) = ∫_{δ_min}^{δ} P dδ' (nN·µm) of one asperity pair, so that
        P = dU/dδ (a repulsive P > 0 resists approach); U = 0 beyond the range."""
        from scipy.integrate import quad

        d0 = self.min_delta(R)
        if delta <= d0:
            return 0.0
        pts = [p for p in (-self.h0, 0.0) if d0 < p < delta]
        val, _ = quad(lambda d: self.solve(d, R)[3], d0, float(delta), points=pts or None,
                      limit=200, epsabs=0.0, epsrel=1e-11)
        return val

    def min_delta(self, R: float) -> float:
        """δ_min (µm): the law is zero for δ < δ_min (its range is −δ_min); −h0 in geometric
        mode (w > 0), the MD jump-out point in full mode."""
        if self.mode == MODE_GEOMETRIC:
            return -self.h0 if self.w > 0 else 0.0
        return md_min_delta(float(R), self.E_hat, self.w, self.h0)


__all__ = [
    "ContactLaw", "composite_modulus", "md_solve", "md_solve_bar", "md_branch", "md_junction",
    "md_branch_min", "md_min_delta", "md_pressure", "md_load", "md_scales",
    "STATE_NONE", "STATE_SEPARATED", "STATE_CONTACT", "MODE_FULL", "MODE_GEOMETRIC",
    "md_solve_geometric", "md_state", "md_m_of_abar", "md_pulloff_bar",
]
