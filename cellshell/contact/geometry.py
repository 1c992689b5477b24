"""Contact geometry: per-triangle curvature sphere, 2D convex clipping, fan triangulation.

Curvature sphere ("encompassing sphere" of the rounded triangle, S1 §Contact Mechanics).
Estimator: vertex normals with Max's weights (N. Max, J. Graphics Tools 4(2), 1999),
n_i ∝ Σ_faces (e1 × e2)/(|e1|²|e2|²) over the incident faces (e1, e2 the two edges from i), which
are exact whenever the one-ring of i lies on a sphere; then the normal curvature along each edge,
k_ij = (n_j − n_i)·(x_j − x_i)/|x_j − x_i|², exact (= 1/R) for two points of a sphere with radial
normals. The three k_e = t_eᵀ S t_e (t_e the unit edge directions in the triangle plane) fix the
2×2 shape operator S of the triangle; κ = tr(S)/2 is its mean curvature (signed: > 0 convex).
On an icosphere (vertices on the sphere) this gives 1/R to rounding error on every triangle; on
an ellipsoid it tracks the mean curvature (a plain mean of the three k_e is biased by the edge
directions of stretched triangles).
The triangle's sphere has radius 1/κ, passes through its three vertices and has its centre on
the inner side of the normal line through the circumcentre: C = x_cc − √(R² − ρ²)·n.

2D polygons are (M, 2) float64 arrays with a count, counter-clockwise; clipping is
Sutherland–Hodgman against a convex counter-clockwise clip polygon.
"""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit

MAXV = 96          # vertex capacity of 2D polygon buffers (tri ∩ tri ≤ 6, then ∩ NGON)
LIMIT_RINGS = 2    # vertex rings over which the cap curvature is limited (triangle_curvature)
NGON = 32          # sides of the polygon standing in for the circles r = a and r = c


@njit
def vertex_normals_max(x, faces):
    """Unit vertex normals (N, 3) with Max's (1999) weights; exact for vertices on a sphere."""
    return _vertex_normals_masked(x, faces, np.ones(faces.shape[0], np.bool_))


@njit
def _vertex_normals_masked(x, faces, fmask):
    """:func:`vertex_normals_max` summing only faces with fmask[f] (normals of vertices whose
    faces all have fmask set are exact; the others are not used by the caller)."""
    n = np.zeros((x.shape[0], 3))
    for f in range(faces.shape[0]):
        if not fmask[f]:
            continue
        for s in range(3):
            i = faces[f, s]
            j = faces[f, (s + 1) % 3]
            k = faces[f, (s + 2) % 3]
            ax, ay, az = x[j, 0] - x[i, 0], x[j, 1] - x[i, 1], x[j, 2] - x[i, 2]
            bx, by, bz = x[k, 0] - x[i, 0], x[k, 1] - x[i, 1], x[k, 2] - x[i, 2]
            d = (ax * ax + ay * ay + az * az) * (bx * bx + by * by + bz * bz)
            n[i, 0] += (ay * bz - az * by) / d
            n[i, 1] += (az * bx - ax * bz) / d
            n[i, 2] += (ax * by - ay * bx) / d
    for i in range(x.shape[0]):
        l = math.sqrt(n[i, 0] ** 2 + n[i, 1] ** 2 + n[i, 2] ** 2)
        if l > 0.0:
            n[i, 0] /= l
            n[i, 1] /= l
            n[i, 2] /= l
    return n


@njit
def _vertex_ring(faces, nv, need):
    """need extended to every face that shares a vertex with a needed face."""
    vmask = np.zeros(nv, np.bool_)
    for f in range(faces.shape[0]):
        if need[f]:
            vmask[faces[f, 0]] = vmask[faces[f, 1]] = vmask[faces[f, 2]] = True
    out = np.empty(faces.shape[0], np.bool_)
    for f in range(faces.shape[0]):
        out[f] = vmask[faces[f, 0]] or vmask[faces[f, 1]] or vmask[faces[f, 2]]
    return out


@njit
def _triangle_curvature(x, faces, need):
    """κ of the faces with need[f] (NaN elsewhere); vertex normals from the faces that touch a
    vertex of a needed face, which is all the faces around those vertices."""
    vn = _vertex_normals_masked(x, faces, _vertex_ring(faces, x.shape[0], need))
    kap = np.full(faces.shape[0], np.nan)
    M = np.empty((3, 3))
    k = np.empty(3)
    for f in range(faces.shape[0]):
        if not need[f]:
            continue
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ax, ay, az = x[i1, 0] - x[i0, 0], x[i1, 1] - x[i0, 1], x[i1, 2] - x[i0, 2]
        bx, by, bz = x[i2, 0] - x[i0, 0], x[i2, 1] - x[i0, 1], x[i2, 2] - x[i0, 2]
        nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        nl = math.sqrt(nx * nx + ny * ny + nz * nz)
        nx, ny, nz = nx / nl, ny / nl, nz / nl
        al = math.sqrt(ax * ax + ay * ay + az * az)
        ux, uy, uz = ax / al, ay / al, az / al
        vx, vy, vz = ny * uz - nz * uy, nz * ux - nx * uz, nx * uy - ny * ux
        for e in range(3):
            i = faces[f, e]
            j = faces[f, (e + 1) % 3]
            dx, dy, dz = x[j, 0] - x[i, 0], x[j, 1] - x[i, 1], x[j, 2] - x[i, 2]
            num = (vn[j, 0] - vn[i, 0]) * dx + (vn[j, 1] - vn[i, 1]) * dy + (vn[j, 2] - vn[i, 2]) * dz
            den = dx * dx + dy * dy + dz * dz
            l = math.sqrt(den)
            cu = (dx * ux + dy * uy + dz * uz) / l
            cv = (dx * vx + dy * vy + dz * vz) / l
            k[e] = num / den
            M[e, 0] = cu * cu
            M[e, 1] = 2.0 * cu * cv
            M[e, 2] = cv * cv
        # Cramer's rule for M·[S11, S12, S22] = k; only S11 + S22 is needed
        det = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1])
               - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
               + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
        d0 = (k[0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1])
              - M[0, 1] * (k[1] * M[2, 2] - M[1, 2] * k[2])
              + M[0, 2] * (k[1] * M[2, 1] - M[1, 1] * k[2]))
        d2 = (M[0, 0] * (M[1, 1] * k[2] - k[1] * M[2, 1])
              - M[0, 1] * (M[1, 0] * k[2] - k[1] * M[2, 0])
              + k[0] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
        kap[f] = 0.5 * (d0 + d2) / det
    return kap


@njit
def _limit_curvature(faces, nv, kappa, c, rings, need):
    """κ limited to c times the least |κ| of one sign within ``rings`` vertex rings, 0 where a
    face of the other sign is among them, for the faces with need[f] (NaN elsewhere); faces with
    NaN κ take no part (κ must be finite within ``rings`` rings of every needed face)."""
    nf = faces.shape[0]
    act = np.empty(nf, np.bool_)
    pos = np.zeros(nf)           # per face: the least |κ| of convex faces nearby (0: a concave one)
    neg = np.zeros(nf)           # the mirror for concave faces
    for f in range(nf):
        k = kappa[f]
        act[f] = k == k
        if k > 0.0:
            pos[f] = k
        elif k < 0.0:
            neg[f] = -k
    lp = np.empty(nv)
    ln = np.empty(nv)
    for r in range(rings):
        lp[:] = np.inf
        ln[:] = np.inf
        for f in range(nf):
            if act[f]:
                for s in range(3):
                    v = faces[f, s]
                    lp[v] = min(lp[v], pos[f])
                    ln[v] = min(ln[v], neg[f])
        last = r == rings - 1
        for f in range(nf):
            if need[f] if last else act[f]:
                i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
                pos[f] = min(lp[i0], lp[i1], lp[i2])
                neg[f] = min(ln[i0], ln[i1], ln[i2])
    out = np.full(nf, np.nan)
    for f in range(nf):
        if need[f]:
            k = kappa[f]
            out[f] = min(k, c * pos[f]) if k > 0.0 else (-min(-k, c * neg[f]) if k < 0.0 else 0.0)
    return out


def triangle_curvature(x, faces, only=None, limit=0.0) -> np.ndarray:
    """Signed curvature κ (F,) 1/µm of each triangle's encompassing sphere (> 0 convex).

    x (N, 3) µm, faces (F, 3) int64 counter-clockwise from outside. ``only`` (face indices,
    any shape) restricts the work to those faces (the contact candidates); the others are NaN.

    ``limit`` c > 0: the limited curvature of the local law's rounded triangles
    (``contact.cap_limit``, docs/design.md), with ``edge_faces`` (E, 2) the faces of each edge:
    κ at most c times the least hinge curvature k_e of the face's three edges (the turn of the
    face normals across the edge over the circumcentres' distance), and 0 if one of them has the
    other sign. A smooth surface keeps its κ (its k_e lie within a factor c = 2 of κ); at a kink
    (the contact line of a flattened contact), where the smeared vertex normals turn the slope
    jump into a large κ, the faces on the flat side take 0 and those across the line at most c
    times the free surface's, so that a rounded triangle does not bulge beyond what its
    neighbours support (as a slope limiter keeps a reconstruction from overshooting at a
    jump). 0 = none.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    if only is None:
        need = np.ones(len(faces), np.bool_)
    else:
        need = np.zeros(len(faces), np.bool_)
        need[np.asarray(only, dtype=np.int64).ravel()] = True
    if not limit > 0.0:
        return _triangle_curvature(x, faces, need)
    wide = need
    for _ in range(LIMIT_RINGS):
        wide = _vertex_ring(faces, len(x), wide)
    return _limit_curvature(faces, len(x), _triangle_curvature(x, faces, wide), float(limit), LIMIT_RINGS, need)


@njit
def sphere_center(p0, p1, p2, n, R):
    """Centre of the sphere of radius R through p0, p1, p2 on the −n side (n unit normal)."""
    a = p1 - p0
    b = p2 - p0
    axb = np.empty(3)
    axb[0] = a[1] * b[2] - a[2] * b[1]
    axb[1] = a[2] * b[0] - a[0] * b[2]
    axb[2] = a[0] * b[1] - a[1] * b[0]
    aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
    bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
    den = 2.0 * (axb[0] ** 2 + axb[1] ** 2 + axb[2] ** 2)
    # circumcentre offset: ((|a|² b − |b|² a) × (a × b)) / (2|a × b|²)
    u = aa * b - bb * a
    cc = np.empty(3)
    cc[0] = p0[0] + (u[1] * axb[2] - u[2] * axb[1]) / den
    cc[1] = p0[1] + (u[2] * axb[0] - u[0] * axb[2]) / den
    cc[2] = p0[2] + (u[0] * axb[1] - u[1] * axb[0]) / den
    rho2 = (cc[0] - p0[0]) ** 2 + (cc[1] - p0[1]) ** 2 + (cc[2] - p0[2]) ** 2
    h = math.sqrt(R * R - rho2) if R * R > rho2 else 0.0
    return cc - h * n


# ---------------------------------------------------------------- 2D polygons
@njit
def polygon_area(P, n):
    """Signed area of the 2D polygon P[:n] (> 0 counter-clockwise)."""
    s = 0.0
    for i in range(n):
        j = (i + 1) % n
        s += P[i, 0] * P[j, 1] - P[j, 0] * P[i, 1]
    return 0.5 * s


@njit
def clip_convex(P, n, C, m, out):
    """Sutherland–Hodgman: P[:n] ∩ C[:m] (C convex, CCW) into out; returns the vertex count."""
    return clip_convex_work(P, n, C, m, out, np.empty((MAXV, 2)), np.empty((MAXV, 2)))


@njit
def clip_convex_work(P, n, C, m, out, cur, nxt):
    """:func:`clip_convex` with caller-owned (MAXV, 2) work arrays cur, nxt (hot loops)."""
    for i in range(n):
        cur[i, 0] = P[i, 0]
        cur[i, 1] = P[i, 1]
    k = n
    for e in range(m):
        if k == 0:
            break
        ax, ay = C[e, 0], C[e, 1]
        bx, by = C[(e + 1) % m, 0], C[(e + 1) % m, 1]
        ex, ey = bx - ax, by - ay
        kn = 0
        for i in range(k):
            j = (i + 1) % k
            si = ex * (cur[i, 1] - ay) - ey * (cur[i, 0] - ax)
            sj = ex * (cur[j, 1] - ay) - ey * (cur[j, 0] - ax)
            if si >= 0.0:
                nxt[kn, 0] = cur[i, 0]
                nxt[kn, 1] = cur[i, 1]
                kn += 1
            if (si >= 0.0) != (sj >= 0.0):
                t = si / (si - sj)
                nxt[kn, 0] = cur[i, 0] + t * (cur[j, 0] - cur[i, 0])
                nxt[kn, 1] = cur[i, 1] + t * (cur[j, 1] - cur[i, 1])
                kn += 1
        tmp = cur
        cur = nxt
        nxt = tmp
        k = kn
    for i in range(k):
        out[i, 0] = cur[i, 0]
        out[i, 1] = cur[i, 1]
    # drop degenerate result
    if k < 3:
        return 0
    return k


SEP_EPS = 1e-9     # µm: a separating edge must clear the other triangle by this much


@njit
def triangles_separated(A, B):
    """True if the CCW 2D triangles A, B (3, 2) are disjoint with an edge of one clearing the
    other by more than SEP_EPS (then their clip is empty): the cheap exit of the pair kernels,
    most of whose candidate pairs do not overlap in projection."""
    eps2 = SEP_EPS * SEP_EPS
    for t in range(2):
        P = A if t == 0 else B
        O = B if t == 0 else A
        for e in range(3):
            ax, ay = P[e, 0], P[e, 1]
            ex = P[(e + 1) % 3, 0] - ax
            ey = P[(e + 1) % 3, 1] - ay
            lim = eps2 * (ex * ex + ey * ey)
            out = True
            for i in range(3):
                si = ex * (O[i, 1] - ay) - ey * (O[i, 0] - ax)
                if si >= 0.0 or si * si <= lim:
                    out = False
                    break
            if out:
                return True
    return False


@njit
def ngon(cx, cy, r, out):
    """Regular NGON-gon of the same area as the circle (centre cx, cy, radius r), CCW."""
    N = NGON
    t = 2.0 * math.pi / N
    rr = r * math.sqrt(t / math.sin(t))
    for i in range(N):
        out[i, 0] = cx + rr * math.cos(i * t)
        out[i, 1] = cy + rr * math.sin(i * t)
    return N


@njit
def fan_triangles(P, n, out):
    """Fan triangulation of the convex polygon P[:n] from its vertex centroid.

    Writes n triangles into out (n, 3, 2) (degenerate ones included with zero area); returns n."""
    gx = 0.0
    gy = 0.0
    for i in range(n):
        gx += P[i, 0]
        gy += P[i, 1]
    gx /= n
    gy /= n
    for i in range(n):
        j = (i + 1) % n
        out[i, 0, 0] = gx
        out[i, 0, 1] = gy
        out[i, 1, 0] = P[i, 0]
        out[i, 1, 1] = P[i, 1]
        out[i, 2, 0] = P[j, 0]
        out[i, 2, 1] = P[j, 1]
    return n


__all__ = [
    "triangle_curvature", "vertex_normals_max", "sphere_center", "polygon_area", "clip_convex",
    "clip_convex_work", "triangles_separated",
    "ngon", "fan_triangles", "MAXV", "NGON",
]
