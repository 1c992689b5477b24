"""2D helpers of the pair kernels: the pair frame, projection of a triangle on it,
barycentric coordinates (pointwise and as affine maps), orientation and disc tests."""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit
from cellshell.contact.geometry import NGON, clip_convex, ngon, polygon_area

@njit
def bary(T, yx, yy, out, off):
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
def frame_into(n, t1, t2):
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
def frame(n):
    """Two unit vectors t1, t2 with (t1, t2, n) right-handed orthonormal."""
    t1 = np.empty(3)
    t2 = np.empty(3)
    frame_into(n, t1, t2)
    return t1, t2


@njit
def project(x, tri, xc, t1, t2, T):
    for s in range(3):
        d0 = x[tri[s], 0] - xc[0]
        d1 = x[tri[s], 1] - xc[1]
        d2 = x[tri[s], 2] - xc[2]
        T[s, 0] = d0 * t1[0] + d1 * t1[1] + d2 * t1[2]
        T[s, 1] = d0 * t2[0] + d1 * t2[1] + d2 * t2[2]


@njit
def heights_into(x, tri, xc, n, z):
    """z[s] = (x[tri[s]] − xc)·n: the heights of a triangle's vertices along n (µm)."""
    for s in range(3):
        z[s] = ((x[tri[s], 0] - xc[0]) * n[0] + (x[tri[s], 1] - xc[1]) * n[1]
                + (x[tri[s], 2] - xc[2]) * n[2])


@njit
def outside_disc(T, nT, r):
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
def ccw_copy(T, out):
    if polygon_area(T, 3) >= 0.0:
        for s in range(3):
            out[s, 0] = T[s, 0]
            out[s, 1] = T[s, 1]
    else:
        for s in range(3):
            out[s, 0] = T[2 - s, 0]
            out[s, 1] = T[2 - s, 1]


@njit
def clip_disc(Q, nQ, r, out):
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



@njit
def affine_bary(T, out):
    """λ_s(y) = out[s, 0] + out[s, 1] y_x + out[s, 2] y_y for the 2D triangle T."""
    ux, uy = T[1, 0] - T[0, 0], T[1, 1] - T[0, 1]
    vx, vy = T[2, 0] - T[0, 0], T[2, 1] - T[0, 1]
    d = ux * vy - uy * vx
    # λ1 = (w × v)/d, λ2 = (u × w)/d with w = y − T0; λ0 = 1 − λ1 − λ2
    out[1, 1] = vy / d
    out[1, 2] = -vx / d
    out[2, 1] = -uy / d
    out[2, 2] = ux / d
    out[1, 0] = -(T[0, 0] * out[1, 1] + T[0, 1] * out[1, 2])
    out[2, 0] = -(T[0, 0] * out[2, 1] + T[0, 1] * out[2, 2])
    for j in range(3):
        out[0, j] = (1.0 if j == 0 else 0.0) - out[1, j] - out[2, j]


@njit
def edge_frame(Q, nQ, e):
    """Edge e of the CCW polygon Q[:nQ]: (px, py, dx, dy, L, νx, νy, h) with y(t) = p + t·d,
    L = |d|, ν the outward unit normal and h = y·ν its distance from the origin (L = 0: a
    degenerate edge, ν and h 0)."""
    px, py = Q[e, 0], Q[e, 1]
    dx = Q[(e + 1) % nQ, 0] - px
    dy = Q[(e + 1) % nQ, 1] - py
    L = math.sqrt(dx * dx + dy * dy)
    if L <= 0.0:
        return px, py, dx, dy, 0.0, 0.0, 0.0, 0.0
    nux, nuy = dy / L, -dx / L
    return px, py, dx, dy, L, nux, nuy, px * nux + py * nuy


@njit
def polygon_min_r2(Q, nQ):
    """Least squared distance (µm²) from the origin to the convex CCW polygon Q[:nQ] (0 if the
    origin lies inside)."""
    inside = True
    m = math.inf
    for e in range(nQ):
        px, py = Q[e, 0], Q[e, 1]
        dx = Q[(e + 1) % nQ, 0] - px
        dy = Q[(e + 1) % nQ, 1] - py
        if dx * py - dy * px > 0.0:        # the origin lies right of the CCW edge: outside
            inside = False
        d2 = dx * dx + dy * dy
        t = -(px * dx + py * dy) / d2 if d2 > 0.0 else 0.0
        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        qx, qy = px + t * dx, py + t * dy
        m = min(m, qx * qx + qy * qy)
    return 0.0 if inside else m


@njit
def subtended_angle(px, py, dx, dy, t0, t1):
    """Signed angle at the origin subtended by the piece t ∈ [t0, t1] of y(t) = p + t·d
    (= h∫dl/r² over the piece)."""
    x0 = px + t0 * dx
    y0 = py + t0 * dy
    x1 = px + t1 * dx
    y1 = py + t1 * dy
    return math.atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1)


@njit
def edge_splits(px, py, dx, dy, radii2, ts):
    """Split the edge y(t) = p + t·d, t ∈ [0, 1], where |y|² crosses each of radii2 (µm², those
    ≤ 0 ignored): writes the sorted parameters 0 = t_0 ≤ … ≤ t_{n−1} = 1 into ts (length
    ≥ 2·len(radii2) + 2) and returns n."""
    A2 = dx * dx + dy * dy
    B2 = 2.0 * (px * dx + py * dy)
    C2 = px * px + py * py
    nt = 1
    ts[0] = 0.0
    for k in range(radii2.shape[0]):
        if radii2[k] <= 0.0:
            continue
        disc = B2 * B2 - 4.0 * A2 * (C2 - radii2[k])
        if disc <= 0.0:
            continue
        sq = math.sqrt(disc)
        for root in ((-B2 - sq) / (2.0 * A2), (-B2 + sq) / (2.0 * A2)):
            if 0.0 < root < 1.0:
                ts[nt] = root
                nt += 1
    ts[nt] = 1.0
    nt += 1
    for i in range(2, nt - 1):          # insertion sort of the few interior roots (ts[0] = 0 and
        v = ts[i]                       # ts[nt−1] = 1 are in place already)
        j = i - 1
        while j >= 1 and ts[j] > v:
            ts[j + 1] = ts[j]
            j -= 1
        ts[j + 1] = v
    return nt
