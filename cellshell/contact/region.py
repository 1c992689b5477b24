"""Exact integration of the sphere model's MD pressure (S1–S3) about x_C over a pair's
polygon, and the paper's 7-point alternative (see :mod:`.pairs`, item 4, for the choice).

Both add into the slots of :mod:`.slots`; :func:`integrate_pair` dispatches on the quadrature.
"""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit
from cellshell.contact.geometry import MAXV, fan_triangles
from cellshell.contact.maugis_dugdale import md_pressure
from cellshell.contact.polygon import affine_bary, bary, clip_disc, edge_frame, edge_splits, subtended_angle
from cellshell.contact.quadrature import GAUSS7_BARY, GAUSS7_W, GL8_W, GL8_X
from cellshell.contact.slots import ABS1, AREA, AREA1, LOAD, P1

_QB = GAUSS7_BARY.copy()
_QW = GAUSS7_W.copy()
_GL_X = GL8_X.copy()
_GL_W = GL8_W.copy()
_GV_X = np.array([0.5 - 0.5 * math.sqrt(0.6), 0.5, 0.5 + 0.5 * math.sqrt(0.6)])
_GV_W = np.array([5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0])


@njit
def _J(u, eps):
    """∫ arctan(√(ε/u)) du = u·atan(√(ε/u)) + √(εu) − ε·atan(√(u/ε)); J(0) = 0."""
    su = math.sqrt(u)
    se = math.sqrt(eps)
    return u * math.atan2(se, su) + se * su - eps * math.atan2(su, se)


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
    (:func:`_radial_moments_k`). Linear λ gives ∫ f λ = λ(0)·∫f + ∇λ·∫f y."""
    if nQ < 3 or c <= 0.0:
        return
    I = np.zeros((3, 3))      # rows: Hertz, adhesion, area; cols: ∫f, ∫f y_x, ∫f y_y
    ts = np.empty(6)
    eps = c * c - a * a
    if eps < 0.0:
        eps = 0.0
    Ja = _J(a * a, eps) if a > 0.0 else 0.0
    rad2 = np.empty(2)
    rad2[0] = a * a
    rad2[1] = c * c
    for e in range(nQ):
        px, py, dx, dy, Le, nux, nuy, he = edge_frame(Q, nQ, e)
        if Le <= 0.0:
            continue
        A2 = dx * dx + dy * dy
        B2 = 2.0 * (px * dx + py * dy)
        C2 = px * px + py * py
        nt = edge_splits(px, py, dx, dy, rad2, ts)     # split where r(t) = a and r(t) = c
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
                dphi = subtended_angle(px, py, dx, dy, t0, t0 + dt)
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
    affine_bary(T1, L1)
    affine_bary(T2, L2)
    for s in range(3):
        for j, L in ((0, L1), (3, L2)):
            mH = L[s, 0] * I[0, 0] + L[s, 1] * I[0, 1] + L[s, 2] * I[0, 2]
            ma = L[s, 0] * I[1, 0] + L[s, 1] * I[1, 1] + L[s, 2] * I[1, 2]
            m1 = L[s, 0] * I[2, 0] + L[s, 1] * I[2, 1] + L[s, 2] * I[2, 2]
            res[P1 + j + s] += sign * (mH + ma)
            res[ABS1 + j + s] += sign * (mH - ma)
            res[AREA1 + j + s] += sign * m1
    res[LOAD] += sign * (I[0, 0] + I[1, 0])
    res[AREA] += sign * I[2, 0]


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
    nP, _ = clip_disc(Q, nQ, c, P)
    if nP >= 3:
        nt = fan_triangles(P, nP, tris)
        for t in range(nt):
            ar = 0.5 * ((tris[t, 1, 0] - tris[t, 0, 0]) * (tris[t, 2, 1] - tris[t, 0, 1])
                        - (tris[t, 1, 1] - tris[t, 0, 1]) * (tris[t, 2, 0] - tris[t, 0, 0]))
            for q in range(7):
                yx = _QB[q, 0] * tris[t, 0, 0] + _QB[q, 1] * tris[t, 1, 0] + _QB[q, 2] * tris[t, 2, 0]
                yy = _QB[q, 0] * tris[t, 0, 1] + _QB[q, 1] * tris[t, 1, 1] + _QB[q, 2] * tris[t, 2, 1]
                wq = sign * ar * _QW[q]
                bary(T1, yx, yy, lam, 0)
                bary(T2, yx, yy, lam, 3)
                for s in range(6):
                    res[P1 + s] -= sig0 * wq * lam[s]
                    res[ABS1 + s] += sig0 * wq * lam[s]
                    res[AREA1 + s] += wq * lam[s]
                res[LOAD] -= sig0 * wq
                res[AREA] += wq
    # (ii) correction p(r) + σ0 over Q ∩ {r < a}
    if a <= 0.0:
        return
    nP, clipped = clip_disc(Q, nQ, a, P)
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
                        bary(T1, yx, yy, lam, 0)
                        bary(T2, yx, yy, lam, 3)
                        for s in range(6):
                            res[P1 + s] += (p + sig0) * wq * lam[s]
                            res[ABS1 + s] += (abs(p) - sig0) * wq * lam[s]
                        res[LOAD] += (p + sig0) * wq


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


__all__ = ["integrate_pair", "quadrature_code", "QUAD_EXACT", "QUAD_GAUSS7"]
