"""Triangle-pair Maugis–Dugdale contact between different bodies (S1–S6) and contact friction
(S23–S25).

For a candidate pair (α of body A, β of body B), with κ the triangle curvatures (clamped to
≥ ``kappa_min`` so that flat or concave triangles become large, nearly flat spheres):

1. Spheres: R_α = 1/κ_α through α's vertices, centre C_α (see :mod:`.geometry`); same for β.
   n_αβ = (C_β − C_α)/|C_β − C_α| (from α to β), δ = R_α + R_β − |C_β − C_α| (approach),
   R̂ = (κ_α + κ_β)⁻¹, Ê_AB = ((1−ν_A²)/E_A + (1−ν_B²)/E_B)⁻¹. Pairs that do not face each other
   (n·n_α ≤ 0 or n·n_β ≥ 0) are skipped.
2. (state, a, c) from the MD law (:mod:`.maugis_dugdale`, ``md_mode``) for δ.
3. Contact point x_C = C_α + (R_α − δ/2) n (mid-plane of the overlap or gap, on the line of
   centres). Both triangles are projected on the plane through x_C normal to n (S6 projection),
   Q = proj α ∩ proj β (convex clipping). Cheap exact rejections come first, in this order:
   facing test, disjoint bounding discs (each triangle lies in the ball about its centroid
   through its farthest vertex), empty Q, then the MD state, then Q outside the disc r < c.
   In a flattened doublet contact ~3/4 of the candidate pairs end at the bounding discs.
4. p(r) of S1–S3 about x_C is integrated over Q exactly up to 8-point Gauss–Legendre on the
   polygon edges: for a radial p the area integrals ∫_Q p dA and ∫_Q p y dA reduce (divergence
   theorem) to edge integrals of the closed-form cumulative G(r) = ∫_0^r p s ds, with each edge
   split where it crosses r = a and r = c (:func:`_integrate_region`). Why not the paper's
   7-point rule on sub-triangles: S3's interior traction, −(2σ0/π)·atan(√((c²−a²)/(a²−r²))),
   has a boundary layer of width ~(c−a) at r = a; for c/a = 1.01 a fan with 2×2-subdivided
   7-point triangles missed the Dugdale load by 3–6 %, while the edge form is exact to 1e-9
   (Hertz alone: 0.25 % vs 1e-13). The paper's rule is available end to end as
   ``quadrature="gauss7"`` (config ``contact.quadrature``; :func:`_integrate_region_gauss7`,
   the discontinuities at a and c put on polygon edges by equal-area 32-gons). Decision: the
   default stays "exact", because the issue's own 1 % test of the S3 integral fails for the
   7-point rule in thin Dugdale zones, and the exact form is also faster (0.27 against
   0.38 ms for a 642-vertex adhesive pair of spheres); on that pair the two totals differ by
   0.4 %. Weighted quadrature areas A_q of S5–S6 are thus replaced by the exact moments.
5. Nodal forces, S5–S6: f_i = −(∫_Q p λ_i^α dA) n on α and f_k = +(∫_Q p λ_k^β dA) n on β, λ the
   barycentric coordinates in each projected triangle. This is the unique solution of S5–S6
   (Σ_i λ_i = 1 and Σ_i λ_i y_i = y reproduce the net force and the moment), = F·λ_i(x_P) with
   x_P the centre of pressure when F ≠ 0, and stays well defined when F → 0 (Hertz and
   Dugdale cancelling). Newton's third law and zero net torque hold to rounding (tested).
6. Contact area of the pair A^c = |Q ∩ {r < c}| (the interaction zone; includes the Dugdale ring
   and the separated regime). Per node: node_area_i += ∫_{Q∩c} λ_i dA (sums to A^c),
   node_normal_i += (∫_{Q∩c} λ_i dA)·(±n) (+n on α, −n on β: towards the other body).
7. Friction (S23–S25): Λ^c = A^c[λ_n nnᵀ + λ_t(I − nnᵀ)] and pair blocks B_ik = w_ik Λ^c for the
   9 node pairs (i ∈ α, k ∈ β), w_ik = (μ_i^α + μ_k^β)/6 with μ_i = ∫|p|λ_i dA / ∫|p| dA,
   |p| := p_H + |p_a| the traction magnitude (≥ 0 pointwise, so μ ≥ 0, Σ μ = 1 and
   Σ_ik w_ik = 1; area weights ∫_{r<c} λ_i dA / A^c if |p| vanishes). This is S24 with the nodal
   forces replaced by traction magnitudes (identical to S24 when p does not change sign and
   there is no adhesion); blocks are symmetric PSD.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cellshell._numba import njit
from cellshell.contact.geometry import (
    MAXV, NGON, clip_convex, clip_convex_work, fan_triangles, ngon, polygon_area, sphere_center,
)
from cellshell.contact.maugis_dugdale import MODE_FULL, MODE_GEOMETRIC, STATE_NONE, md_pressure, md_state
from cellshell.contact.quadrature import GAUSS7_BARY, GAUSS7_W

_QB = GAUSS7_BARY.copy()
_QW = GAUSS7_W.copy()
N_RES = 20   # layout of the integration result vector, see _integrate_region
N_SPHERE = 12   # columns of the per-face sphere table, see _face_sphere_into


# ---------------------------------------------------------------- small helpers
@njit
def _bary(T, yx, yy, out, off):
    """Barycentric coordinates of (yx, yy) in the 2D triangle T (3, 2) into out[off:off+3]."""
    ux, uy = T[1, 0] - T[0, 0], T[1, 1] - T[0, 1]
    vx, vy = T[2, 0] - T[0, 0], T[2, 1] - T[0, 1]
    wx, wy = yx - T[0, 0], yy - T[0, 1]
    d = ux * vy - uy * vx
    l1 = (wx * vy - wy * vx) / d
    l2 = (ux * wy - uy * wx) / d
    out[off] = 1.0 - l1 - l2
    out[off + 1] = l1
    out[off + 2] = l2


@njit
def _frame_into(n, t1, t2):
    """Fill t1, t2 with unit vectors such that (t1, t2, n) is right-handed orthonormal."""
    ax = abs(n[0])
    ay = abs(n[1])
    az = abs(n[2])
    # t1 = n × e, e the axis along n's smallest component
    if ax <= ay and ax <= az:
        t1[0], t1[1], t1[2] = 0.0, n[2], -n[1]
    elif ay <= az:
        t1[0], t1[1], t1[2] = -n[2], 0.0, n[0]
    else:
        t1[0], t1[1], t1[2] = n[1], -n[0], 0.0
    l = math.sqrt(t1[0] ** 2 + t1[1] ** 2 + t1[2] ** 2)
    t1[0] /= l
    t1[1] /= l
    t1[2] /= l
    t2[0] = n[1] * t1[2] - n[2] * t1[1]
    t2[1] = n[2] * t1[0] - n[0] * t1[2]
    t2[2] = n[0] * t1[1] - n[1] * t1[0]


@njit
def _frame(n):
    """Two unit vectors t1, t2 with (t1, t2, n) right-handed orthonormal."""
    t1 = np.empty(3)
    t2 = np.empty(3)
    _frame_into(n, t1, t2)
    return t1, t2


@njit
def _project(x, tri, xc, t1, t2, T):
    for s in range(3):
        d0 = x[tri[s], 0] - xc[0]
        d1 = x[tri[s], 1] - xc[1]
        d2 = x[tri[s], 2] - xc[2]
        T[s, 0] = d0 * t1[0] + d1 * t1[1] + d2 * t1[2]
        T[s, 1] = d0 * t2[0] + d1 * t2[1] + d2 * t2[2]


@njit
def _outside_disc(T, nT, r):
    """True if the bounding box of the 2D polygon T[:nT] lies outside the disc of radius r."""
    lox = hix = T[0, 0]
    loy = hiy = T[0, 1]
    for s in range(1, nT):
        lox = min(lox, T[s, 0])
        hix = max(hix, T[s, 0])
        loy = min(loy, T[s, 1])
        hiy = max(hiy, T[s, 1])
    dx = lox if lox > 0.0 else (-hix if hix < 0.0 else 0.0)
    dy = loy if loy > 0.0 else (-hiy if hiy < 0.0 else 0.0)
    return dx * dx + dy * dy >= r * r


@njit
def _ccw_copy(T, out):
    if polygon_area(T, 3) >= 0.0:
        for s in range(3):
            out[s, 0] = T[s, 0]
            out[s, 1] = T[s, 1]
    else:
        for s in range(3):
            out[s, 0] = T[2 - s, 0]
            out[s, 1] = T[2 - s, 1]


@njit
def _clip_disc(Q, nQ, r, out):
    """Q ∩ (equal-area NGON of radius r about the origin); returns (count, clipped?)."""
    rin2 = (r * math.cos(math.pi / NGON)) ** 2
    inside = True
    for i in range(nQ):
        if Q[i, 0] ** 2 + Q[i, 1] ** 2 > rin2:
            inside = False
            break
    if inside:
        for i in range(nQ):
            out[i, 0] = Q[i, 0]
            out[i, 1] = Q[i, 1]
        return nQ, False
    G = np.empty((NGON, 2))
    ngon(0.0, 0.0, r, G)
    return clip_convex(Q, nQ, G, NGON, out), True


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_X = 0.5 * (_GL_X + 1.0)          # nodes on [0, 1]
_GL_W = 0.5 * _GL_W
_GV_X = np.array([0.5 - 0.5 * math.sqrt(0.6), 0.5, 0.5 + 0.5 * math.sqrt(0.6)])
_GV_W = np.array([5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0])


@njit
def _J(u, eps):
    """∫ arctan(√(ε/u)) du = u·atan(√(ε/u)) + √(εu) − ε·atan(√(u/ε)); J(0) = 0."""
    su = math.sqrt(u)
    se = math.sqrt(eps)
    return u * math.atan2(se, su) + se * su - eps * math.atan2(su, se)


@njit
def _radial_moments(r, a, c, R, E, sig0):
    eps = c * c - a * a
    if eps < 0.0:
        eps = 0.0
    Ja = _J(a * a, eps) if a > 0.0 else 0.0
    return _radial_moments_k(r, a, c, R, E, sig0, eps, Ja)


@njit
def _radial_moments_k(r, a, c, R, E, sig0, eps, Ja):
    """Cumulative radial integrals G(r) = ∫_0^r f(s) s ds and Φ(r) = G(r)/r² for the Hertz
    pressure f = p_H (S2), the adhesive traction f = p_a (S3, −σ0 in a < r < c; for r < a
    p_a = −(2σ0/π)·atan(√((c²−a²)/(a²−r²))), the closed form of S3's arccos) and f = 1 (r < c).
    Returns (G_H, G_a, G_1, Φ_H, Φ_a, Φ_1); every piece is evaluated without cancellation."""
    kH = 2.0 * E / (3.0 * math.pi * R)
    r2 = r * r
    # Hertz
    if r < a:
        b = math.sqrt(a * a - r2)
        phiH = kH * (a * a + a * b + b * b) / (a + b)
        GH = phiH * r2
    else:
        GH = kH * a ** 3
        phiH = GH / r2 if r2 > 0.0 else 0.0
    # adhesion (eps = c² − a², Ja = J(a², eps) precomputed by the caller)
    Ga_a = -(sig0 / math.pi) * Ja
    if r < a:
        if r < 0.1 * a:
            phia = 0.0
            for k in range(3):
                v = _GV_X[k] * r2
                phia += _GV_W[k] * math.atan2(math.sqrt(eps), math.sqrt(a * a - v))
            phia *= -sig0 / math.pi
            Ga = phia * r2
        else:
            Ga = -(sig0 / math.pi) * (Ja - _J(a * a - r2, eps))
            phia = Ga / r2
    elif r < c:
        Ga = Ga_a - 0.5 * sig0 * (r2 - a * a)
        phia = Ga / r2 if r2 > 0.0 else -0.5 * sig0
    else:
        Ga = Ga_a - 0.5 * sig0 * eps
        phia = Ga / r2 if r2 > 0.0 else 0.0
    # area
    if r < c:
        G1 = 0.5 * r2
        phi1 = 0.5
    else:
        G1 = 0.5 * c * c
        phi1 = G1 / r2 if r2 > 0.0 else 0.0
    return GH, Ga, G1, phiH, phia, phi1


@njit
def _affine_bary(T, out):
    """λ_s(y) = out[s, 0] + out[s, 1] y_x + out[s, 2] y_y for the 2D triangle T."""
    l = np.empty(3)
    _bary(T, 0.0, 0.0, l, 0)
    for s in range(3):
        out[s, 0] = l[s]
    _bary(T, 1.0, 0.0, l, 0)
    for s in range(3):
        out[s, 1] = l[s] - out[s, 0]
    _bary(T, 0.0, 1.0, l, 0)
    for s in range(3):
        out[s, 2] = l[s] - out[s, 0]


@njit
def _integrate_region(Q, nQ, a, c, R, E, sig0, T1, T2, res, sign):
    """Integrate the MD pressure about the origin over the convex CCW polygon Q[:nQ].

    Adds sign × the integrals into res (N_RES,): [0:3] ∫pλ¹, [3:6] ∫pλ², [6:9] ∫|p|λ¹,
    [9:12] ∫|p|λ², [12:15] ∫_{r<c} λ¹, [15:18] ∫_{r<c} λ², [18] ∫p, [19] |Q ∩ {r<c}|;
    "|p|" is the traction magnitude p_H + |p_a| (compression and adhesion not netted).
    λ¹, λ² are barycentric coordinates in the 2D triangles T1, T2 (3, 2).

    Exact reduction to the boundary (divergence theorem for a radial f(r) about the origin):
    ∫_Q f dA = Σ_e h_e ∫_e G(r)/r² dl and ∫_Q f y dA = Σ_e ν_e ∫_e G(r) dl, G(r) = ∫_0^r f s ds,
    ν_e the outward unit normal and h_e = y·ν_e of edge e. Each edge is split where it crosses
    r = a and r = c, and each piece integrated with 8-point Gauss–Legendre; G is closed form
    (:func:`_radial_moments`). Linear λ gives ∫ f λ = λ(0)·∫f + ∇λ·∫f y."""
    if nQ < 3 or c <= 0.0:
        return
    I = np.zeros((3, 3))      # rows: Hertz, adhesion, area; cols: ∫f, ∫f y_x, ∫f y_y
    ts = np.empty(6)
    eps = c * c - a * a
    if eps < 0.0:
        eps = 0.0
    Ja = _J(a * a, eps) if a > 0.0 else 0.0
    for e in range(nQ):
        px, py = Q[e, 0], Q[e, 1]
        dx = Q[(e + 1) % nQ, 0] - px
        dy = Q[(e + 1) % nQ, 1] - py
        Le = math.sqrt(dx * dx + dy * dy)
        if Le <= 0.0:
            continue
        nux, nuy = dy / Le, -dx / Le
        he = px * nux + py * nuy
        # split points: r(t) = a, r(t) = c
        A2 = dx * dx + dy * dy
        B2 = 2.0 * (px * dx + py * dy)
        C2 = px * px + py * py
        nt = 1
        ts[0] = 0.0
        for rad in (a, c):
            if rad <= 0.0:
                continue
            disc = B2 * B2 - 4.0 * A2 * (C2 - rad * rad)
            if disc <= 0.0:
                continue
            sq = math.sqrt(disc)
            for root in ((-B2 - sq) / (2.0 * A2), (-B2 + sq) / (2.0 * A2)):
                if 0.0 < root < 1.0:
                    ts[nt] = root
                    nt += 1
        ts[nt] = 1.0
        nt += 1
        ts[:nt].sort()
        for k in range(nt - 1):
            t0 = ts[k]
            dt = ts[k + 1] - t0
            if dt <= 0.0:
                continue
            tm = t0 + 0.5 * dt
            rm2 = (px + tm * dx) ** 2 + (py + tm * dy) ** 2
            if rm2 >= a * a:
                # outside the Hertz disc: Φ = K/r² + const, and he∫dl/r² = Δφ (subtended
                # angle) exactly; G is a polynomial in t of degree ≤ 2 (GL exact)
                x0 = px + t0 * dx
                y0 = py + t0 * dy
                x1 = px + (t0 + dt) * dx
                y1 = py + (t0 + dt) * dy
                dphi = math.atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1)
                GH, Ga, G1, _, _, _ = _radial_moments_k(a, a, c, R, E, sig0, eps, Ja)
                lp = dt * Le
                t1 = t0 + dt
                r2int = Le * (A2 * (t1 ** 3 - t0 ** 3) / 3.0 + 0.5 * B2 * (t1 * t1 - t0 * t0)
                              + C2 * dt)                  # ∫ r² dl over the piece
                I[0, 0] += GH * dphi
                I[0, 1] += nux * GH * lp
                I[0, 2] += nuy * GH * lp
                if rm2 < c * c:
                    g0 = Ga + 0.5 * sig0 * a * a          # G_a = g0 − σ0 r²/2, G_1 = r²/2
                    I[1, 0] += g0 * dphi - 0.5 * sig0 * he * lp
                    I[2, 0] += 0.5 * he * lp
                    I[1, 1] += nux * (g0 * lp - 0.5 * sig0 * r2int)
                    I[1, 2] += nuy * (g0 * lp - 0.5 * sig0 * r2int)
                    I[2, 1] += nux * 0.5 * r2int
                    I[2, 2] += nuy * 0.5 * r2int
                else:
                    Gc = Ga - 0.5 * sig0 * (c * c - a * a)
                    I[1, 0] += Gc * dphi
                    I[2, 0] += 0.5 * c * c * dphi
                    I[1, 1] += nux * Gc * lp
                    I[1, 2] += nuy * Gc * lp
                    I[2, 1] += nux * 0.5 * c * c * lp
                    I[2, 2] += nuy * 0.5 * c * c * lp
                continue
            for q in range(_GL_X.shape[0]):
                t = t0 + dt * _GL_X[q]
                wq = dt * _GL_W[q] * Le
                yx = px + t * dx
                yy = py + t * dy
                GH, Ga, G1, fH, fa, f1 = _radial_moments_k(math.sqrt(yx * yx + yy * yy), a, c,
                                                           R, E, sig0, eps, Ja)
                I[0, 0] += wq * he * fH
                I[1, 0] += wq * he * fa
                I[2, 0] += wq * he * f1
                I[0, 1] += wq * nux * GH
                I[1, 1] += wq * nux * Ga
                I[2, 1] += wq * nux * G1
                I[0, 2] += wq * nuy * GH
                I[1, 2] += wq * nuy * Ga
                I[2, 2] += wq * nuy * G1
    L1 = np.empty((3, 3))
    L2 = np.empty((3, 3))
    _affine_bary(T1, L1)
    _affine_bary(T2, L2)
    for s in range(3):
        for j, L in ((0, L1), (3, L2)):
            mH = L[s, 0] * I[0, 0] + L[s, 1] * I[0, 1] + L[s, 2] * I[0, 2]
            ma = L[s, 0] * I[1, 0] + L[s, 1] * I[1, 1] + L[s, 2] * I[1, 2]
            m1 = L[s, 0] * I[2, 0] + L[s, 1] * I[2, 1] + L[s, 2] * I[2, 2]
            res[j + s] += sign * (mH + ma)
            res[6 + j + s] += sign * (mH - ma)
            res[12 + j + s] += sign * m1
    res[18] += sign * (I[0, 0] + I[1, 0])
    res[19] += sign * I[2, 0]


@njit
def _integrate_region_gauss7(Q, nQ, a, c, R, E, sig0, T1, T2, res, sign):
    """Paper-style alternative (kept for comparison in tests): 7-point rule on a fan of Q.

    Integrate the MD pressure about the origin over the convex CCW polygon Q[:nQ].

    Adds sign × the integrals into res (N_RES,): [0:3] ∫pλ¹, [3:6] ∫pλ², [6:9] ∫|p|λ¹,
    [9:12] ∫|p|λ², [12:15] ∫_{r<c} λ¹, [15:18] ∫_{r<c} λ², [18] ∫p, [19] |Q ∩ {r<c}|.
    λ¹, λ² are barycentric coordinates in the 2D triangles T1, T2 (3, 2)."""
    if nQ < 3 or c <= 0.0:
        return
    P = np.empty((MAXV, 2))
    tris = np.empty((MAXV, 3, 2))
    lam = np.empty(6)
    # (i) constant traction −σ0 over Q ∩ {r < c} (also the area moments)
    nP, _ = _clip_disc(Q, nQ, c, P)
    if nP >= 3:
        nt = fan_triangles(P, nP, tris)
        for t in range(nt):
            ar = 0.5 * ((tris[t, 1, 0] - tris[t, 0, 0]) * (tris[t, 2, 1] - tris[t, 0, 1])
                        - (tris[t, 1, 1] - tris[t, 0, 1]) * (tris[t, 2, 0] - tris[t, 0, 0]))
            for q in range(7):
                yx = _QB[q, 0] * tris[t, 0, 0] + _QB[q, 1] * tris[t, 1, 0] + _QB[q, 2] * tris[t, 2, 0]
                yy = _QB[q, 0] * tris[t, 0, 1] + _QB[q, 1] * tris[t, 1, 1] + _QB[q, 2] * tris[t, 2, 1]
                wq = sign * ar * _QW[q]
                _bary(T1, yx, yy, lam, 0)
                _bary(T2, yx, yy, lam, 3)
                for s in range(6):
                    res[s] -= sig0 * wq * lam[s]
                    res[6 + s] += sig0 * wq * lam[s]
                    res[12 + s] += wq * lam[s]
                res[18] -= sig0 * wq
                res[19] += wq
    # (ii) correction p(r) + σ0 over Q ∩ {r < a}
    if a <= 0.0:
        return
    nP, clipped = _clip_disc(Q, nQ, a, P)
    if nP < 3:
        return
    nsub = 2 if clipped else 1
    nt = fan_triangles(P, nP, tris)
    inv = 1.0 / nsub
    for t in range(nt):
        ox, oy = tris[t, 0, 0], tris[t, 0, 1]
        ux, uy = tris[t, 1, 0] - ox, tris[t, 1, 1] - oy
        vx, vy = tris[t, 2, 0] - ox, tris[t, 2, 1] - oy
        ar = 0.5 * (ux * vy - uy * vx) * inv * inv
        for i in range(nsub):
            for j in range(nsub - i):
                for up in range(2):
                    if up == 0:
                        u0, v0, u1, v1, u2, v2 = i, j, i + 1, j, i, j + 1
                    else:
                        if i + j + 1 >= nsub:
                            continue
                        u0, v0, u1, v1, u2, v2 = i + 1, j, i + 1, j + 1, i, j + 1
                    for q in range(7):
                        uu = (_QB[q, 0] * u0 + _QB[q, 1] * u1 + _QB[q, 2] * u2) * inv
                        vv = (_QB[q, 0] * v0 + _QB[q, 1] * v1 + _QB[q, 2] * v2) * inv
                        yx = ox + uu * ux + vv * vx
                        yy = oy + uu * uy + vv * vy
                        wq = sign * ar * _QW[q]
                        p = md_pressure(math.sqrt(yx * yx + yy * yy), a, c, R, E, sig0)
                        _bary(T1, yx, yy, lam, 0)
                        _bary(T2, yx, yy, lam, 3)
                        for s in range(6):
                            res[s] += (p + sig0) * wq * lam[s]
                            res[6 + s] += (abs(p) - sig0) * wq * lam[s]
                        res[18] += (p + sig0) * wq


QUAD_EXACT, QUAD_GAUSS7 = 0, 1


def quadrature_code(quadrature) -> int:
    """"exact" → QUAD_EXACT (edge-integral form, the default), "gauss7" → QUAD_GAUSS7 (the
    paper's 7-point rule on a fan of the polygon)."""
    codes = {"exact": QUAD_EXACT, "gauss7": QUAD_GAUSS7}
    if quadrature not in codes:
        raise ValueError(f"quadrature must be one of {sorted(codes)}")
    return codes[quadrature]


@njit
def integrate_pair(quad, Q, nQ, a, c, R, E, sig0, T1, T2, res, sign):
    """:func:`_integrate_region` (quad = QUAD_EXACT) or :func:`_integrate_region_gauss7`."""
    if quad == QUAD_GAUSS7:
        _integrate_region_gauss7(Q, nQ, a, c, R, E, sig0, T1, T2, res, sign)
    else:
        _integrate_region(Q, nQ, a, c, R, E, sig0, T1, T2, res, sign)


@njit
def _friction_blocks(n, area, lam_n, lam_t, B):
    for r in range(3):
        for s in range(3):
            nn = n[r] * n[s]
            B[r, s] = area * (lam_n * nn + lam_t * ((1.0 if r == s else 0.0) - nn))


@njit
def _face_sphere(x, tri, kap, kappa_min):
    p0 = x[tri[0]]
    p1 = x[tri[1]]
    p2 = x[tri[2]]
    nrm = np.cross(p1 - p0, p2 - p0)
    nrm /= math.sqrt(nrm[0] ** 2 + nrm[1] ** 2 + nrm[2] ** 2)
    k = kap if kap > kappa_min else kappa_min
    R = 1.0 / k
    return sphere_center(p0, p1, p2, nrm, R), R, k, nrm


@njit
def _face_sphere_into(x, faces, f, kappa, kappa_min, S):
    """S[f] = [C (3), R, κ (clamped), n (3), centroid g (3), ρ] for face f (scalar code, no
    allocation); ρ = largest vertex distance from g, so the triangle lies in the ball (g, ρ)."""
    i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
    ax, ay, az = x[i1, 0] - x[i0, 0], x[i1, 1] - x[i0, 1], x[i1, 2] - x[i0, 2]
    bx, by, bz = x[i2, 0] - x[i0, 0], x[i2, 1] - x[i0, 1], x[i2, 2] - x[i0, 2]
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    c2 = cx * cx + cy * cy + cz * cz
    cl = math.sqrt(c2)
    nx, ny, nz = cx / cl, cy / cl, cz / cl
    aa = ax * ax + ay * ay + az * az
    bb = bx * bx + by * by + bz * bz
    ux, uy, uz = aa * bx - bb * ax, aa * by - bb * ay, aa * bz - bb * az
    ox = (uy * cz - uz * cy) / (2.0 * c2)
    oy = (uz * cx - ux * cz) / (2.0 * c2)
    oz = (ux * cy - uy * cx) / (2.0 * c2)
    k = kappa[f] if kappa[f] > kappa_min else kappa_min
    R = 1.0 / k
    rho2 = ox * ox + oy * oy + oz * oz
    h = math.sqrt(R * R - rho2) if R * R > rho2 else 0.0
    S[f, 0] = x[i0, 0] + ox - h * nx
    S[f, 1] = x[i0, 1] + oy - h * ny
    S[f, 2] = x[i0, 2] + oz - h * nz
    S[f, 3] = R
    S[f, 4] = k
    S[f, 5] = nx
    S[f, 6] = ny
    S[f, 7] = nz
    gx = (x[i0, 0] + x[i1, 0] + x[i2, 0]) / 3.0
    gy = (x[i0, 1] + x[i1, 1] + x[i2, 1]) / 3.0
    gz = (x[i0, 2] + x[i1, 2] + x[i2, 2]) / 3.0
    rho2 = 0.0
    for v in (i0, i1, i2):
        d2 = (x[v, 0] - gx) ** 2 + (x[v, 1] - gy) ** 2 + (x[v, 2] - gz) ** 2
        if d2 > rho2:
            rho2 = d2
    S[f, 8] = gx
    S[f, 9] = gy
    S[f, 10] = gz
    S[f, 11] = math.sqrt(rho2)


# ---------------------------------------------------------------- the pair kernel
@njit
def _cell_contact_kernel(x, faces, face_body, kappa, pairs, E_body, nu_body, w_mat, h0,
                         lam_n, lam_t, kappa_min, mode, quad, F, node_area, node_normal,
                         fr_pairs, fr_blocks, pair_out):
    """pair_out (P, 6): [state, δ, a, c, ∫p (nN, > 0 repulsive), A^c]; fr_* (9P, ...): the
    9 friction blocks of the k-th active pair in rows 9k..9k+8. Returns the number of active
    pairs."""
    npairs = pairs.shape[0]
    T1 = np.empty((3, 2))
    T2 = np.empty((3, 2))
    C1 = np.empty((3, 2))
    C2 = np.empty((3, 2))
    Q = np.empty((MAXV, 2))
    res = np.empty(N_RES)
    B = np.empty((3, 3))
    S = np.empty((faces.shape[0], N_SPHERE))
    done = np.zeros(faces.shape[0], np.bool_)
    n = np.empty(3)
    t1 = np.empty(3)
    t2 = np.empty(3)
    W1 = np.empty((MAXV, 2))
    W2 = np.empty((MAXV, 2))
    mu = np.empty(6)
    n_active = 0
    for p in range(npairs):
        pair_out[p] = 0.0
        fa = pairs[p, 0]
        fb = pairs[p, 1]
        A = face_body[fa]
        Bb = face_body[fb]
        if A == Bb:
            continue
        ta = faces[fa]
        tb = faces[fb]
        if not done[fa]:
            _face_sphere_into(x, faces, fa, kappa, kappa_min, S)
            done[fa] = True
        if not done[fb]:
            _face_sphere_into(x, faces, fb, kappa, kappa_min, S)
            done[fb] = True
        dx = S[fb, 0] - S[fa, 0]
        dy = S[fb, 1] - S[fa, 1]
        dz = S[fb, 2] - S[fa, 2]
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        nx, ny, nz = dx / dist, dy / dist, dz / dist
        if nx * S[fa, 5] + ny * S[fa, 6] + nz * S[fa, 7] <= 0.0:
            continue
        if nx * S[fb, 5] + ny * S[fb, 6] + nz * S[fb, 7] >= 0.0:
            continue
        # exact early rejection: the projections on the plane ⊥ n lie in the discs (g_α, ρ_α)
        # and (g_β, ρ_β); if those are disjoint, Q is empty
        ex = S[fb, 8] - S[fa, 8]
        ey = S[fb, 9] - S[fa, 9]
        ez = S[fb, 10] - S[fa, 10]
        en = ex * nx + ey * ny + ez * nz
        rr = S[fa, 11] + S[fb, 11]
        if ex * ex + ey * ey + ez * ez - en * en >= rr * rr:
            continue
        RA = S[fa, 3]
        delta = RA + S[fb, 3] - dist
        if mode == MODE_GEOMETRIC and delta <= -h0:     # beyond the geometric MD range
            continue
        n[0], n[1], n[2] = nx, ny, nz
        CA = S[fa, :3]
        # project about C_A: x_C − C_A ∥ n, so these are the coordinates about x_C as well
        _frame_into(n, t1, t2)
        _project(x, ta, CA, t1, t2, T1)
        _project(x, tb, CA, t1, t2, T2)
        _ccw_copy(T1, C1)
        _ccw_copy(T2, C2)
        nQ = clip_convex_work(C1, 3, C2, 3, Q, W1, W2)
        if nQ < 3:
            continue
        Rh = 1.0 / (S[fa, 4] + S[fb, 4])
        Eh = 1.0 / ((1.0 - nu_body[A] ** 2) / E_body[A] + (1.0 - nu_body[Bb] ** 2) / E_body[Bb])
        w = w_mat[A, Bb]
        st, a, c, _ = md_state(delta, Rh, Eh, w, h0, mode)
        if st == STATE_NONE:
            continue
        if _outside_disc(Q, nQ, c):
            continue
        sig0 = w / h0
        res[:] = 0.0
        integrate_pair(quad, Q, nQ, a, c, Rh, Eh, sig0, T1, T2, res, 1.0)
        area = res[19]
        if area <= 1e-12 * c * c:       # polygon outside the interaction disc (up to rounding)
            continue
        pair_out[p, 0] = st
        pair_out[p, 1] = delta
        pair_out[p, 2] = a
        pair_out[p, 3] = c
        pair_out[p, 4] = res[18]
        pair_out[p, 5] = area
        for s in range(3):
            i = ta[s]
            k = tb[s]
            for dd in range(3):
                F[i, dd] -= res[s] * n[dd]
                F[k, dd] += res[3 + s] * n[dd]
                node_normal[i, dd] += res[12 + s] * n[dd]
                node_normal[k, dd] -= res[15 + s] * n[dd]
            node_area[i] += res[12 + s]
            node_area[k] += res[15 + s]
        # friction weights μ (|p|-weighted barycentric), S24
        for s in range(3):
            m1 = res[6 + s] if res[6 + s] > 0.0 else 0.0
            m2 = res[9 + s] if res[9 + s] > 0.0 else 0.0
            mu[s] = m1
            mu[3 + s] = m2
        s1 = mu[0] + mu[1] + mu[2]
        s2 = mu[3] + mu[4] + mu[5]
        if s1 <= 0.0 or s2 <= 0.0:      # no pressure (w = 0 at r ≥ a): area weights
            for s in range(3):
                mu[s] = max(res[12 + s], 0.0)
                mu[3 + s] = max(res[15 + s], 0.0)
            s1 = mu[0] + mu[1] + mu[2]
            s2 = mu[3] + mu[4] + mu[5]
        _friction_blocks(n, area, lam_n, lam_t, B)
        q = 9 * n_active
        for s in range(3):
            for u in range(3):
                wik = (mu[s] / s1 + mu[3 + u] / s2) / 6.0
                fr_pairs[q, 0] = ta[s]
                fr_pairs[q, 1] = tb[u]
                for r in range(3):
                    for v in range(3):
                        fr_blocks[q, r, v] = wik * B[r, v]
                q += 1
        n_active += 1
    return n_active


@dataclass(frozen=True)
class ContactStats:
    """Per-call summary. pair_state/delta/a/c/load/area are (P,) arrays over the input pairs:
    state 0 none, 1 separated, 2 contact; δ, a, c µm; load = ∫p dA nN (> 0 repulsive); area µm²."""

    n_active: int
    total_area: float
    total_load: float
    pair_state: np.ndarray
    delta: np.ndarray
    a: np.ndarray
    c: np.ndarray
    load: np.ndarray
    area: np.ndarray


def md_mode_code(md_mode) -> int:
    """"geometric" → MODE_GEOMETRIC, "full" → MODE_FULL."""
    codes = {"geometric": MODE_GEOMETRIC, "full": MODE_FULL}
    if md_mode not in codes:
        raise ValueError(f"md_mode must be one of {sorted(codes)}")
    return codes[md_mode]


def _as_body_matrix(w, n_bodies):
    w = np.asarray(w, dtype=np.float64)
    if w.ndim == 0:
        return np.full((n_bodies, n_bodies), float(w))
    if w.shape != (n_bodies, n_bodies):
        raise ValueError("w must be a scalar or (n_bodies, n_bodies)")
    return np.ascontiguousarray(w)


def cell_contact(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w, h0,
                 lambda_n=0.0, lambda_t=0.0, F=None, fric=None, node_area=None,
                 node_normal=None, kappa_min=1e-3, md_mode="geometric",
                 quadrature="exact") -> ContactStats:
    """MD contact forces between triangles of different bodies (S1–S6, S23–S25).

    x (N, 3) µm; faces (F, 3) int64 global node indices; face_body (F,) int64;
    kappa_face (F,) 1/µm (:func:`triangle_curvature`); pairs (P, 2) int64 face pairs
    (:class:`ContactDetector`); E_body (n_bodies,) kPa, nu_body (n_bodies,); w nN/µm scalar or
    (n_bodies, n_bodies); h0 µm; lambda_n, lambda_t kPa·s/µm; kappa_min 1/µm (curvature floor);
    md_mode "geometric" (a = √(R̂δ), c from MD1; default) or "full" (a, c from MD1–MD3), see
    :mod:`.maugis_dugdale`; quadrature "exact" (edge integrals, default) or "gauss7" (the
    paper's 7-point rule, see the module docstring).
    Adds into F (N, 3) nN, node_area (N,) µm², node_normal (N, 3) µm² (area-weighted, towards the
    other body, not normalised) and fric (a FrictionBuilder; pair blocks nN·s/µm) when given.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    face_body = np.ascontiguousarray(face_body, dtype=np.int64)
    kappa_face = np.ascontiguousarray(kappa_face, dtype=np.float64)
    pairs = np.ascontiguousarray(pairs, dtype=np.int64).reshape(-1, 2)
    E_body = np.ascontiguousarray(E_body, dtype=np.float64).ravel()
    nu_body = np.ascontiguousarray(nu_body, dtype=np.float64).ravel()
    nb = E_body.shape[0]
    if face_body.max(initial=0) >= nb:
        raise ValueError("face_body refers to a body without E/nu")
    w_mat = _as_body_matrix(w, nb)
    N = x.shape[0]
    if F is None:
        F = np.zeros((N, 3))
    if node_area is None:
        node_area = np.zeros(N)
    if node_normal is None:
        node_normal = np.zeros((N, 3))
    P = pairs.shape[0]
    fr_pairs = np.empty((9 * P, 2), np.int64)
    fr_blocks = np.empty((9 * P, 3, 3))
    out = np.empty((P, 6))
    n_act = _cell_contact_kernel(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w_mat,
                                 float(h0), float(lambda_n), float(lambda_t), float(kappa_min),
                                 md_mode_code(md_mode), quadrature_code(quadrature), F,
                                 node_area, node_normal, fr_pairs, fr_blocks, out)
    active = out[:, 0] > 0
    if fric is not None and n_act:
        fric.add_pairs(fr_pairs[:9 * n_act], fr_blocks[:9 * n_act])
    return ContactStats(int(active.sum()), float(out[active, 5].sum()),
                        float(out[active, 4].sum()), out[:, 0].astype(np.int64), out[:, 1],
                        out[:, 2], out[:, 3], out[:, 4], out[:, 5])


def cell_contact_forces(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w, h0, **kw):
    """Convenience: returns (F (N,3) nN, stats)."""
    F = np.zeros((np.shape(x)[0], 3))
    st = cell_contact(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w, h0, F=F, **kw)
    return F, st


__all__ = ["cell_contact", "cell_contact_forces", "ContactStats"]
