"""All internal forces of one cortex shell in one kernel (the hot path of every step).

Springs (S7–S8), hinge bending (S9–S16), active tension (S17) and volume/osmotic pressure
(S18–S19) in three passes over the mesh, so that the per-step geometry is computed once and
shared (with the liquid drag S20 and the walls, through A_i and ∂V/∂x):

1. faces: the unnormalised normal N_f = (x1 − x0) × (x2 − x0), 1/|N_f| = 1/(2A_f) and the
   corner dot products (x_j − x_i)·(x_k − x_i), kept for pass 2 and the hinges;
2. faces: the tension forces, the volume and ∂V/∂x, the mixed vertex areas; then per node the
   pressure force and the drag;
3. edges (row e of ``hinges`` is edge e): the spring of the edge and the bending of its hinge,
   sharing the edge vector and its length; the hinge's normals are its faces' N_f, its lever
   projections their corner dot products at c1. Two edges at a time, from the two halves of the
   list (their long dependency chains, through a square root and a division, then overlap).

The arithmetic is that of the per-term kernels up to rounding (a multiplication by a reciprocal
in place of some divisions, the hinge normals from the faces' own vertex order, ∂V/∂x summed
before its factor 1/6): the forces agree with the kernel this one replaced (kept as the baseline
of benchmarks/bench_step.py) to ~1e-15 relative, the velocities of the step to ~1e-14. Two things are kept as
they were because the velocities are sensitive to them: the tension forces are summed into F
face by face in face order, and ∂V/∂x in absolute coordinates (tension and pressure nearly
cancel at every node, and the free cell's rigid-body modes, resisted by the liquid drag alone,
turn force differences of 1e-14 into velocity differences of 1e-12). The index arrays are
unsigned and x, F, ∂V/∂x read as flat arrays: numba then indexes without its negative-index
wraparound and stride arithmetic. tests/test_mechanics.py checks the kernel against the sum of
the separate terms.
"""

from __future__ import annotations

import numpy as np

from cellshell._numba import njit
from cellshell.mesh.vec import cross, dot


@njit(inline="always")
def _edge(xf, hinges, hinge_corners, d0, k_s, cos0, sin0, k_b, fn, cd_, e):
    """Spring (S7) and hinge (S9–S16) of edge e (:func:`cortex_forces`): (E_s, E_b, F_hα, F_hβ,
    F_c1, −F_c2) with the faces' N, 1/|N| (fn) and corner dot products (cd_)."""
    u1 = np.uint64(1)
    u2 = np.uint64(2)
    u3 = np.uint64(3)
    u4 = np.uint64(4)
    j1, j2 = u3 * np.uint64(hinges[e, 0]), u3 * np.uint64(hinges[e, 1])
    ca_, cb_ = np.uint64(hinge_corners[e, 0]), np.uint64(hinge_corners[e, 1])
    qa, qb = u4 * (ca_ // u3), u4 * (cb_ // u3)
    p0, p1, p2 = xf[j1], xf[j1 + u1], xf[j1 + u2]
    ev = (xf[j2] - p0, xf[j2 + u1] - p1, xf[j2 + u2] - p2)
    le2 = dot(ev, ev)
    le = np.sqrt(le2)
    rle2 = 1.0 / le2
    rle = le * rle2
    # spring: k_s (d − d*) along the edge
    s_ = le - d0[e]
    es = 0.5 * k_s[e] * s_ * s_
    fs = k_s[e] * s_ * rle
    # hinge: θ between the normals N_α, N_β of (c1, c2, h_α) and (c2, c1, h_β)
    Na = (fn[qa], fn[qa + u1], fn[qa + u2])
    Nb = (fn[qb], fn[qb + u1], fn[qb + u2])
    ra, rb = fn[qa + u3], fn[qb + u3]
    inv = ra * rb
    cos_t = dot(Na, Nb) * inv
    sin_t = dot(cross(Na, Nb), ev) * rle * inv
    cd = cos_t * cos0[e] + sin_t * sin0[e]   # cos(θ − θ*)
    sd = sin_t * cos0[e] - cos_t * sin0[e]   # sin(θ − θ*)
    eb = k_b * (1.0 - cd)
    sb = -k_b * sd
    wa = -le * ra * ra * sb                   # F_hα = −k_b sin(θ−θ*) ∂θ/∂x_hα = wa·N_α
    wb = -le * rb * rb * sb
    # projections of h_α, h_β on the axis (0 at c1, 1 at c2): the corner dots at c1 / |e|²
    ta = cd_[ca_] * rle2
    tb = cd_[cb_] * rle2
    fa = (wa * Na[0], wa * Na[1], wa * Na[2])
    fb = (wb * Nb[0], wb * Nb[1], wb * Nb[2])
    f1 = (fs * ev[0] - ((1.0 - ta) * fa[0] + (1.0 - tb) * fb[0]),
          fs * ev[1] - ((1.0 - ta) * fa[1] + (1.0 - tb) * fb[1]),
          fs * ev[2] - ((1.0 - ta) * fa[2] + (1.0 - tb) * fb[2]))
    f2 = (fs * ev[0] + (ta * fa[0] + tb * fb[0]),
          fs * ev[1] + (ta * fa[1] + tb * fb[1]),
          fs * ev[2] + (ta * fa[2] + tb * fb[2]))
    return es, eb, fa, fb, f1, f2


@njit(inline="always")
def _edge_scatter(Ff, hinges, e, fa, fb, f1, f2):
    """Adds the forces of :func:`_edge` on the four nodes of hinge e into the flat F."""
    u3 = np.uint64(3)
    j1, j2 = u3 * np.uint64(hinges[e, 0]), u3 * np.uint64(hinges[e, 1])
    ja, jb = u3 * np.uint64(hinges[e, 2]), u3 * np.uint64(hinges[e, 3])
    for k in range(3):
        uk = np.uint64(k)
        Ff[ja + uk] += fa[k]
        Ff[jb + uk] += fb[k]
        Ff[j1 + uk] += f1[k]
        Ff[j2 + uk] -= f2[k]


@njit
def cortex_forces(x, faces, hinges, hinge_corners, d0, k_s, cos0, sin0, k_b, gamma, P0, K, V_star,
                  lambda_l, node_lo, node_hi, F, diag, A, gV):
    """Adds the cortex forces into F (N,3) and liquid drag λ_l·A_i·I into diag (N,3,3).

    faces (F,3) and hinges (E,4) [c1, c2, h_α, h_β] in global node indices; hinge_corners (E,2)
    the corners of c1 in the hinge's faces α and β, as 3·face + corner (0, 1, 2: the vertex's
    place in its row of ``faces``; :func:`hinge_corners`). All three unsigned (uint32: numba
    then indexes without its negative-index wraparound). The springs are the edges (c1, c2) of
    the hinges (rest lengths d0, stiffnesses k_s). x, F C-contiguous (read as flat arrays, node
    i at 3i). Fills A (N,) with mixed Voronoi areas and gV (N,3) with ∂V/∂x for the nodes
    [node_lo, node_hi) of this cell. Returns (E_springs, E_bending, E_tension, E_pressure, V).
    """
    xf = x.reshape(x.size)
    Ff = F.reshape(F.size)
    gf = gV.reshape(gV.size)
    u1 = np.uint64(1)
    u2 = np.uint64(2)
    u3 = np.uint64(3)
    u4 = np.uint64(4)
    for i in range(node_lo, node_hi):
        A[i] = 0.0
        gV[i, 0] = 0.0
        gV[i, 1] = 0.0
        gV[i, 2] = 0.0
    nf = faces.shape[0]
    # pass 1, faces: N_f = (x1 − x0) × (x2 − x0), 1/|N_f| = 1/(2A_f), the corner dot products
    # (x_j − x_i)·(x_k − x_i) (the mixed areas' obtuseness test, the hinges' lever projections)
    fn = np.empty(4 * nf)
    cd_ = np.empty(3 * nf)
    area = 0.0
    for f in range(nf):
        k0, k1, k2 = u3 * np.uint64(faces[f, 0]), u3 * np.uint64(faces[f, 1]), u3 * np.uint64(faces[f, 2])
        a0, a1, a2 = xf[k0], xf[k0 + u1], xf[k0 + u2]
        b0, b1, b2 = xf[k1], xf[k1 + u1], xf[k1 + u2]
        c0, c1, c2 = xf[k2], xf[k2 + u1], xf[k2 + u2]
        e01 = (b0 - a0, b1 - a1, b2 - a2)
        e02 = (c0 - a0, c1 - a1, c2 - a2)
        e12 = (c0 - b0, c1 - b1, c2 - b2)
        cr = cross(e01, e02)
        twoA = np.sqrt(dot(cr, cr))
        area += 0.5 * twoA
        q = u4 * np.uint64(f)
        fn[q] = cr[0]
        fn[q + u1] = cr[1]
        fn[q + u2] = cr[2]
        fn[q + u3] = 1.0 / twoA
        q = u3 * np.uint64(f)
        cd_[q] = dot(e01, e02)                 # corner 0
        cd_[q + u1] = -dot(e01, e12)           # corner 1: (x0 − x1)·(x2 − x1)
        cd_[q + u2] = dot(e02, e12)            # corner 2: (x0 − x2)·(x1 − x2)
    # pass 2, faces: tension, volume and ∂V/∂x (×6), mixed areas
    vol6 = 0.0
    g = 0.5 * gamma
    for f in range(nf):
        i0, i1, i2 = np.uint64(faces[f, 0]), np.uint64(faces[f, 1]), np.uint64(faces[f, 2])
        k0, k1, k2 = u3 * i0, u3 * i1, u3 * i2
        a0, a1, a2 = xf[k0], xf[k0 + u1], xf[k0 + u2]
        e01 = (xf[k1] - a0, xf[k1 + u1] - a1, xf[k1 + u2] - a2)
        e02 = (xf[k2] - a0, xf[k2 + u1] - a1, xf[k2 + u2] - a2)
        e12 = (e02[0] - e01[0], e02[1] - e01[1], e02[2] - e01[2])
        q = u4 * np.uint64(f)
        N = (fn[q], fn[q + u1], fn[q + u2])
        rA = fn[q + u3]
        # tension: F_i −= γ·½ n × (x_k − x_j) for the cycle (i, j, k); n × e12 = n × e02 − n × e01
        gr = g * rA
        n_ = (gr * N[0], gr * N[1], gr * N[2])
        t1 = cross(n_, e01)
        t2 = cross(n_, e02)
        Ff[k0] -= t2[0] - t1[0]
        Ff[k0 + u1] -= t2[1] - t1[1]
        Ff[k0 + u2] -= t2[2] - t1[2]
        Ff[k1] += t2[0]
        Ff[k1 + u1] += t2[1]
        Ff[k1 + u2] += t2[2]
        Ff[k2] -= t1[0]
        Ff[k2 + u1] -= t1[1]
        Ff[k2 + u2] -= t1[2]
        # volume gradient ×6: x_j × x_k (in absolute coordinates, as pressure.py: Σ_{f∋i} N_f is
        # the same sum, but rounds differently, and the velocities of the free cell's rigid modes
        # amplify force differences of 1e-14 to 1e-12)
        b0, b1, b2 = xf[k1], xf[k1 + u1], xf[k1 + u2]
        c0, c1, c2 = xf[k2], xf[k2 + u1], xf[k2 + u2]
        bc = (b1 * c2 - b2 * c1, b2 * c0 - b0 * c2, b0 * c1 - b1 * c0)
        ca = (c1 * a2 - c2 * a1, c2 * a0 - c0 * a2, c0 * a1 - c1 * a0)
        ab = (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)
        vol6 += a0 * bc[0] + a1 * bc[1] + a2 * bc[2]
        gf[k0] += bc[0]
        gf[k0 + u1] += bc[1]
        gf[k0 + u2] += bc[2]
        gf[k1] += ca[0]
        gf[k1 + u1] += ca[1]
        gf[k1 + u2] += ca[2]
        gf[k2] += ab[0]
        gf[k2 + u1] += ab[1]
        gf[k2 + u2] += ab[2]
        # mixed Voronoi areas (cellshell.mesh.geometry.add_mixed_area, 1/(8·2A) as a product)
        q = u3 * np.uint64(f)
        d0_, d1_, d2_ = cd_[q], cd_[q + u1], cd_[q + u2]
        if d0_ >= 0.0 and d1_ >= 0.0 and d2_ >= 0.0:
            l01 = dot(e01, e01)
            l02 = dot(e02, e02)
            l12 = dot(e12, e12)
            r8 = 0.125 * rA
            A[i0] += (l01 * d2_ + l02 * d1_) * r8
            A[i1] += (l01 * d2_ + l12 * d0_) * r8
            A[i2] += (l02 * d1_ + l12 * d0_) * r8
        else:
            a = 0.5 / rA
            A[i0] += a / 2.0 if d0_ < 0.0 else a / 4.0
            A[i1] += a / 2.0 if d1_ < 0.0 else a / 4.0
            A[i2] += a / 2.0 if d2_ < 0.0 else a / 4.0
    V = vol6 / 6.0
    P = P0 - K * (V - V_star) / V_star
    sixth = 1.0 / 6.0
    for i in range(node_lo, node_hi):
        gx, gy, gz = gV[i, 0] * sixth, gV[i, 1] * sixth, gV[i, 2] * sixth
        gV[i, 0] = gx
        gV[i, 1] = gy
        gV[i, 2] = gz
        F[i, 0] += P * gx
        F[i, 1] += P * gy
        F[i, 2] += P * gz
        d = lambda_l * A[i]
        diag[i, 0, 0] += d
        diag[i, 1, 1] += d
        diag[i, 2, 2] += d
    E_p = -P0 * V + 0.5 * K * (V - V_star) ** 2 / V_star
    # pass 3, edges: the spring (S7) and the hinge (S9–S16, bending.py) of each edge; two edges
    # from the two halves of the list at a time (their long dependency chains then overlap)
    E_s = 0.0
    E_b = 0.0
    ne = hinges.shape[0]
    h = ne // 2
    for e in range(h):
        e2 = e + h
        es, eb, fa, fb, f1, f2 = _edge(xf, hinges, hinge_corners, d0, k_s, cos0, sin0, k_b, fn, cd_, e)
        es2, eb2, ga, gb, g1, g2 = _edge(xf, hinges, hinge_corners, d0, k_s, cos0, sin0, k_b, fn, cd_, e2)
        E_s += es
        E_b += eb
        _edge_scatter(Ff, hinges, e, fa, fb, f1, f2)
        _edge_scatter(Ff, hinges, e2, ga, gb, g1, g2)
        E_s += es2
        E_b += eb2
    for e in range(2 * h, ne):
        es, eb, fa, fb, f1, f2 = _edge(xf, hinges, hinge_corners, d0, k_s, cos0, sin0, k_b, fn, cd_, e)
        E_s += es
        E_b += eb
        _edge_scatter(Ff, hinges, e, fa, fb, f1, f2)
    return E_s, E_b, gamma * area, E_p, V


def hinge_corners(faces: np.ndarray, hinges: np.ndarray, edge_faces: np.ndarray) -> np.ndarray:
    """(E, 2) uint32: 3·f + c for the corner c of node c1 = hinges[e, 0] in each of the hinge's
    faces f = edge_faces[e] (the index of its corner dot product in :func:`cortex_forces`)."""
    out = np.empty(edge_faces.shape, np.uint32)
    for s in range(2):
        f = edge_faces[:, s]
        c = np.argmax(faces[f] == hinges[:, :1], axis=1)
        if not np.all(faces[f, c] == hinges[:, 0]):
            raise ValueError("a hinge's node c1 is not a corner of its face")
        out[:, s] = 3 * f + c
    return out
