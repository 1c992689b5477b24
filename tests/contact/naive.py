"""Slow, plain-numpy references for the contact kernels (read these first).

They use the most literal formulation available, and where possible a *different* one from the
kernels (root scanning + brentq for MD, exact indicator functions and fine uniform quadrature for
the integrals instead of equal-area polygons), so that agreement means something.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.optimize import brentq

from cellshell.contact.quadrature import GAUSS7_BARY, GAUSS7_W


# ------------------------------------------------------------------ Maugis–Dugdale
def md_m_of_a(abar, lam):
    """Solve MD1 for m given ā (brentq on m ∈ (1, ∞))."""
    def f(m):
        s = math.sqrt(m * m - 1.0)
        asec = math.acos(1.0 / m)
        return (lam * abar ** 2 / 2 * ((m * m - 2) * asec + s)
                + 4 * lam ** 2 * abar / 3 * (s * asec - m + 1) - 1.0)
    hi = 2.0
    while f(hi) < 0:
        hi *= 2.0
    return brentq(f, 1.0 + 1e-15, hi, xtol=1e-15, rtol=1e-15, maxiter=500)


def md_curve_point(abar, lam):
    """(m, P̄, Δ̄) on the MD curve at ā (MD1–MD3)."""
    m = md_m_of_a(abar, lam)
    s = math.sqrt(m * m - 1.0)
    asec = math.acos(1.0 / m)
    P = abar ** 3 - lam * abar ** 2 * (s + m * m * asec)
    D = abar ** 2 - 4.0 / 3.0 * lam * abar * s
    return m, P, D


def md_solve_naive(dbar, lam, n_scan=400):
    """Stable (largest-contact) MD state for Δ̄ by scanning ā, then the separated branch.

    Returns (state, ā, c̄, P̄) like ``md_solve_bar``."""
    grid = np.geomspace(1e-5, 1e3, n_scan)
    D = np.array([md_curve_point(a, lam)[2] for a in grid])
    g = D - dbar
    idx = np.nonzero((g[:-1] < 0) & (g[1:] >= 0))[0]
    if len(idx):
        k = idx[-1]
        a = brentq(lambda x: md_curve_point(x, lam)[2] - dbar, grid[k], grid[k + 1], xtol=1e-14,
                   rtol=1e-14)
        m, P, _ = md_curve_point(a, lam)
        return 2, a, a * m, P
    if g[0] >= 0 and g.min() >= 0:
        # whole contact branch above target: separated branch (a = 0)
        b = 8 * lam / (3 * math.pi)
        disc = b * b + 2 * (dbar + 2 / (math.pi * lam))
        if disc < 0:
            return 0, 0.0, 0.0, 0.0
        c = b + math.sqrt(disc)
        # must not exceed the junction value
        cj = md_junction_naive(lam)
        if c > cj * (1 + 1e-9):
            return 0, 0.0, 0.0, 0.0
        return 1, 0.0, c, -math.pi * lam / 2 * c * c
    return 0, 0.0, 0.0, 0.0


def md_junction_naive(lam):
    """c̄0 from MD1 as ā → 0, m → ∞ with ā·m = c̄: (πλ/4)c̄² + (4λ²/3)(π/2 − 1)c̄ = 1."""
    return brentq(lambda c: math.pi * lam / 4 * c * c + 4 * lam ** 2 / 3 * (math.pi / 2 - 1) * c - 1,
                  0.0, 100.0 / lam + 100.0)


def md_pressure_naive(r, a, c, R, E, sig0):
    """S1–S3 literally."""
    if r < a:
        ph = 2 * E / (math.pi * R) * math.sqrt(a * a - r * r)
        pa = -sig0 / math.pi * math.acos(np.clip((2 * a * a - c * c - r * r) / (c * c - r * r), -1, 1)) \
            if c > a else 0.0
        return ph + pa
    if r < c:
        return -sig0
    return 0.0


# ------------------------------------------------------------------ geometry
def triangle_curvature_naive(x, faces):
    """Max-weighted vertex normals, edge normal curvatures, shape operator, with python loops."""
    n = np.zeros_like(x)
    for f in faces:
        for s in range(3):
            i, j, k = f[s], f[(s + 1) % 3], f[(s + 2) % 3]
            e1, e2 = x[j] - x[i], x[k] - x[i]
            n[i] += np.cross(e1, e2) / (e1 @ e1 * (e2 @ e2))
    n /= np.linalg.norm(n, axis=1)[:, None]
    kap = np.empty(len(faces))
    for fi, f in enumerate(faces):
        e1, e2 = x[f[1]] - x[f[0]], x[f[2]] - x[f[0]]
        nf = np.cross(e1, e2)
        nf /= np.linalg.norm(nf)
        u = e1 / np.linalg.norm(e1)
        v = np.cross(nf, u)
        M, ks = [], []
        for s in range(3):
            i, j = f[s], f[(s + 1) % 3]
            e = x[j] - x[i]
            ks.append((n[j] - n[i]) @ e / (e @ e))
            t = e / np.linalg.norm(e)
            M.append([(t @ u) ** 2, 2 * (t @ u) * (t @ v), (t @ v) ** 2])
        S = np.linalg.solve(np.array(M), np.array(ks))       # shape operator [S11, S12, S22]
        kap[fi] = 0.5 * (S[0] + S[2])
    return kap


def sphere_center_naive(p0, p1, p2, R):
    """Centre of the radius-R sphere through p0..p2 on the inner (−normal) side, by solving
    the circumcentre's linear system."""
    nrm = np.cross(p1 - p0, p2 - p0)
    nrm /= np.linalg.norm(nrm)
    A = np.array([2 * (p1 - p0), 2 * (p2 - p0), nrm])
    b = np.array([p1 @ p1 - p0 @ p0, p2 @ p2 - p0 @ p0, nrm @ p0])
    cc = np.linalg.solve(A, b)
    rho2 = (cc - p0) @ (cc - p0)
    return cc - math.sqrt(max(R * R - rho2, 0.0)) * nrm, nrm


def clip_naive(P, C):
    """Sutherland–Hodgman with python lists; C convex CCW."""
    out = [tuple(p) for p in P]
    for i in range(len(C)):
        a, b = np.asarray(C[i]), np.asarray(C[(i + 1) % len(C)])
        inp, out = out, []
        if not inp:
            break
        side = lambda p: (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        for j in range(len(inp)):
            p, q = np.asarray(inp[j]), np.asarray(inp[(j + 1) % len(inp)])
            sp, sq = side(p), side(q)
            if sp >= 0:
                out.append(tuple(p))
            if (sp >= 0) != (sq >= 0):
                t = sp / (sp - sq)
                out.append(tuple(p + t * (q - p)))
    return np.array(out).reshape(-1, 2)


def poly_area(P):
    x, y = P[:, 0], P[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def bary2(T, y):
    A = np.array([[T[1, 0] - T[0, 0], T[2, 0] - T[0, 0]], [T[1, 1] - T[0, 1], T[2, 1] - T[0, 1]]])
    l12 = np.linalg.solve(A, y - T[0])
    return np.array([1 - l12[0] - l12[1], l12[0], l12[1]])


def fine_quadrature(P, nsub=12):
    """Points (M, 2) and weights (M,) covering the convex polygon P with nsub² sub-triangles
    per fan triangle (7-point rule each)."""
    pts, wts = [], []
    g = P.mean(0)
    for i in range(len(P)):
        v0, v1, v2 = g, P[i], P[(i + 1) % len(P)]
        ar = 0.5 * ((v1 - v0)[0] * (v2 - v0)[1] - (v1 - v0)[1] * (v2 - v0)[0])
        for a, b in itertools.product(range(nsub), range(nsub)):
            for up in (0, 1):
                if up == 0 and a + b < nsub:
                    uv = [(a, b), (a + 1, b), (a, b + 1)]
                elif up == 1 and a + b + 1 < nsub:
                    uv = [(a + 1, b), (a + 1, b + 1), (a, b + 1)]
                else:
                    continue
                corners = [v0 + (u / nsub) * (v1 - v0) + (v / nsub) * (v2 - v0) for u, v in uv]
                C = np.array(corners)
                pts.append(GAUSS7_BARY @ C)
                wts.append(GAUSS7_W * ar / nsub ** 2)
    return np.vstack(pts), np.concatenate(wts)


# ------------------------------------------------------------------ detection
def find_pairs_naive(x, faces, face_body, margin):
    lo = x[faces].min(1) - margin / 2
    hi = x[faces].max(1) + margin / 2
    out = []
    for f in range(len(faces)):                      # all g > f, one row at a time
        g = np.arange(f + 1, len(faces))
        ok = (face_body[g] != face_body[f]) & np.all(lo[f] <= hi[g], 1) & np.all(lo[g] <= hi[f], 1)
        out.extend((f, int(k)) for k in g[ok])
    return np.array(out, dtype=np.int64).reshape(-1, 2)


# ------------------------------------------------------------------ pair forces
def _frame(n):
    e = np.zeros(3)
    e[np.argmin(np.abs(n))] = 1.0
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def pair_forces_naive(x, faces, face_body, kappa, pairs, E_body, nu_body, w, h0, md_solve,
                      kappa_min=1e-3, nsub=12):
    """Nodal MD forces (N, 3) by the literal S5–S6 route: fine quadrature of the exact p(r) over
    proj α ∩ proj β, then solve the 3×3 system [1 1 1; y_i] f = [∫p; ∫p y] for the nodal force
    magnitudes (no barycentric shortcut). ``md_solve`` is the (separately tested) law."""
    F = np.zeros_like(x)
    for fa, fb in pairs:
        A, B = face_body[fa], face_body[fb]
        if A == B:
            continue
        geo = []
        for f in (fa, fb):
            k = max(kappa[f], kappa_min)
            C, nrm = sphere_center_naive(*x[faces[f]], 1.0 / k)
            geo.append((C, 1.0 / k, k, nrm))
        (CA, RA, kA, nA), (CB, RB, kB, nB) = geo
        d = CB - CA
        n = d / np.linalg.norm(d)
        if n @ nA <= 0 or n @ nB >= 0:
            continue
        delta = RA + RB - np.linalg.norm(d)
        Rh = 1 / (kA + kB)
        Eh = 1 / ((1 - nu_body[A] ** 2) / E_body[A] + (1 - nu_body[B] ** 2) / E_body[B])
        st, a, c, _ = md_solve(delta, Rh, Eh, w, h0)
        if st == 0:
            continue
        xc = CA + (RA - delta / 2) * n
        t1, t2 = _frame(n)
        proj = lambda X: np.c_[(X - xc) @ t1, (X - xc) @ t2]
        T1, T2 = proj(x[faces[fa]]), proj(x[faces[fb]])
        c1 = T1 if poly_area(T1) > 0 else T1[::-1]
        c2 = T2 if poly_area(T2) > 0 else T2[::-1]
        Q = clip_naive(c1, c2)
        if len(Q) < 3 or poly_area(Q) <= 0:
            continue
        pts, wts = fine_quadrature(Q, nsub)
        p = np.array([md_pressure_naive(np.hypot(*q), a, c, Rh, Eh, w / h0) for q in pts])
        Ptot = np.sum(wts * p)
        Mom = (wts * p) @ pts
        for T, tri, sgn in ((T1, faces[fa], -1.0), (T2, faces[fb], 1.0)):
            M = np.vstack([np.ones(3), T[:, 0], T[:, 1]])
            f = np.linalg.solve(M, np.r_[Ptot, Mom])
            for s in range(3):
                F[tri[s]] += sgn * f[s] * n
    return F


def plane_forces_naive(x, faces, kappa, E, nu, p0, nw, t1, t2, patches, w_bg, h0, md_solve,
                       kappa_min=1e-3, nsub=16):
    """Plane wall: fine quadrature over proj α with the patch indicator evaluated per point."""
    F = np.zeros_like(x)
    for f, tri in enumerate(faces):
        k = max(kappa[f], kappa_min)
        C, nrm = sphere_center_naive(*x[tri], 1.0 / k)
        if nrm @ nw >= 0:
            continue
        dist = (C - p0) @ nw
        delta = 1.0 / k - dist
        Eh = E / (1 - nu ** 2)
        xc = C - dist * nw
        T = np.c_[(x[tri] - xc) @ t1, (x[tri] - xc) @ t2]
        Tc = T if poly_area(T) > 0 else T[::-1]
        pts, wts = fine_quadrature(Tc, nsub)
        uv = pts + np.array([(xc - p0) @ t1, (xc - p0) @ t2])
        wloc = np.full(len(pts), w_bg)
        for pt in patches:
            if "rect" in pt:
                u0, v0, u1, v1 = pt["rect"]
                inside = (uv[:, 0] >= u0) & (uv[:, 0] <= u1) & (uv[:, 1] >= v0) & (uv[:, 1] <= v1)
            else:
                uc, vc, r = pt["disc"]
                inside = np.hypot(uv[:, 0] - uc, uv[:, 1] - vc) <= r
            wloc[inside] = pt["w"]
        p = np.zeros(len(pts))
        for wv in np.unique(wloc):
            st, a, c, _ = md_solve(delta, 1.0 / k, Eh, wv, h0)
            if st == 0:
                continue
            sel = wloc == wv
            p[sel] = [md_pressure_naive(np.hypot(*q), a, c, 1.0 / k, Eh, wv / h0) for q in pts[sel]]
        lam = np.array([bary2(T, q) for q in pts])
        fi = (wts * p) @ lam
        for s in range(3):
            F[tri[s]] += fi[s] * nw
    return F


# ------------------------------------------------------------------ local law on exact gaps
def exact_gap_load(gap, r_max, Rs, Eh, w, h):
    """∫_0^{r_max} p(g(r)) 2πr dr (nN) of the local law for an axisymmetric gap g(r) (µm,
    increasing in r; e.g. two spheres D − 2√(R² − r²), a sphere on a plane R − δ − √(R² − r²)),
    repulsion radius Rs µm, Ê kPa, w nN/µm, range h µm: adaptive quadrature split where g
    crosses the law's breakpoints (brentq)."""
    from scipy.integrate import quad

    from cellshell.contact.local_law import RAMP, local_traction

    g_r = RAMP * h
    sig0 = w / h
    cuts = [brentq(lambda r, gb=gb: gap(r) - gb, 0.0, r_max)
            for gb in ((0.0, -g_r, h - g_r / 2) if w > 0 else (0.0,)) if gap(0.0) < gb < gap(r_max)]
    edges = [0.0] + sorted(cuts) + [r_max]
    f = lambda r: local_traction(gap(r), Rs, Eh, sig0, h, g_r) * 2 * math.pi * r   # noqa: E731
    return sum(quad(f, a, b, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]) if b > a)


def two_spheres_gap(R, delta):
    """Gap (µm) along the line of centres at radius r of two spheres of radius R at approach δ."""
    return lambda r: (2 * R - delta) - 2 * math.sqrt(max(R * R - r * r, 0.0))


def sphere_plane_gap(R, delta):
    """Gap (µm) at radius r between a sphere of radius R at approach δ and a plane."""
    return lambda r: (R - delta) - math.sqrt(max(R * R - r * r, 0.0))
