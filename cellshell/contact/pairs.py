"""Triangle-pair contact between different bodies (S1–S6) and contact friction (S23–S25).

The pair geometry (steps 1, 3, 5–7) is shared by the two contact laws (``md_mode``, config
``contact.model``): the sphere model's MD discs about x_C (steps 2 and 4, the paper's S1–S6 as
written; integrals in :mod:`.region`) and the local traction–separation law of
:mod:`.local_law` (``md_mode="local"``), which replaces steps 2 and 4 and adds the implicit
contact stiffness to step 7; it also takes its gap from the triangles themselves and each
triangle's force along its own normal (steps 3 and 5). :mod:`.law` dispatches between them.

For a candidate pair (α of body A, β of body B), with κ the triangle curvatures (clamped to
≥ ``kappa_min`` so that flat or concave triangles become large, nearly flat spheres):

1. Spheres: R_α = 1/κ_α through α's vertices, centre C_α (see :mod:`.geometry`); same for β.
   n_αβ = (C_β − C_α)/|C_β − C_α| (from α to β), δ = R_α + R_β − |C_β − C_α| (approach),
   R̂ = (κ_α + κ_β)⁻¹, Ê_AB = ((1−ν_A²)/E_A + (1−ν_B²)/E_B)⁻¹. Pairs that do not face each other
   (n·n_α ≤ 0 or n·n_β ≥ 0) are skipped. The local law with ``centroids`` (``contact.frame:
   axis``, the default) takes n along the line of the two bodies' centroids instead: one frame
   for every pair of two bodies, so the projections of a triangle's partners tile it. The
   spheres' frames tilt with the kink triangles of a contact line and do not (a symmetric
   peel's line force 0.77–0.80 of Young–Dupré's at 20–30°; docs/validation.md).
2. (state, a, c) from the MD law (:mod:`.maugis_dugdale`, ``md_mode`` "geometric" | "full") for δ.
3. Contact point x_C = C_α + (R_α − δ/2) n (mid-plane of the overlap or gap, on the line of
   centres). Both triangles are projected on the plane through x_C normal to n (S6 projection),
   Q = proj α ∩ proj β (convex clipping). Cheap exact rejections come first, in this order:
   facing test, disjoint bounding discs (each triangle lies in the ball about its centroid
   through its farthest vertex), empty Q, for the local law a triangle nearly edge-on along n,
   then the MD state, then Q outside the disc r < c (for the local law: the smallest gap over
   Q beyond the range, exact, its gap field being radial about its own centre).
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
   The local law replaces n by n − ∇z of each flat triangle (:func:`.local_law.add_face_forces`):
   its pair forces balance over the tiling of a contact, not pair by pair.
6. Contact area of the pair A^c = |Q ∩ {r < c}| (the interaction zone; includes the Dugdale ring
   and the separated regime). Per node: node_area_i += ∫_{Q∩c} λ_i dA (sums to A^c),
   node_normal_i += (∫_{Q∩c} λ_i dA)·(±n) (+n on α, −n on β: towards the other body).
7. Friction (S23–S25): Λ^c = A^c[λ_n nnᵀ + λ_t(I − nnᵀ)] and pair blocks B_ik = w_ik Λ^c for the
   9 node pairs (i ∈ α, k ∈ β), w_ik = (μ_i^α + μ_k^β)/6 with μ_i = ∫|p|λ_i dA / ∫|p| dA,
   |p| := p_H + |p_a| the traction magnitude (≥ 0 pointwise, so μ ≥ 0, Σ μ = 1 and
   Σ_ik w_ik = 1; area weights ∫_{r<c} λ_i dA / A^c if |p| vanishes). This is S24 with the nodal
   forces replaced by traction magnitudes (identical to S24 when p does not change sign and
   there is no adhesion); blocks are symmetric PSD. With the local law and ``dt_stiff`` > 0,
   Λ^c gains dt·K nnᵀ, K = ∫∂p/∂δ dA ≥ 0 the pair's normal stiffness (:func:`friction_blocks`):
   the linearly implicit step (Λ + dt·K)v = F of S27's "contact friction (or stiffness)
   elements", so the stiff adhesion ramp and repulsion do not limit Δt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import get_num_threads, prange

from cellshell._numba import njit
from cellshell.contact.geometry import MAXV, clip_convex_work, triangles_separated
from cellshell.contact.law import WORK, integrate_law, law_range
from cellshell.contact.local_law import (COS_MIN, MODE_LOCAL, gap_add_triangle, gap_finish,
                                         shift_polygon)
from cellshell.contact.maugis_dugdale import MODE_FULL, MODE_GEOMETRIC, STATE_NONE
from cellshell.contact.polygon import ccw_copy, frame_into, heights_into, project
from cellshell.contact.region import quadrature_code
from cellshell.node_pairs import clear_pairs, pair_slot
from cellshell.contact.slots import ABS1, ABS2, AREA, AREA1, AREA2, LOAD, N_RES, P1, P2, STIFF

N_SPHERE = 14   # columns of the per-face sphere table, see face_sphere_into
@njit
def friction_blocks(n, area, lam_n, lam_t, kdt, B):
    """B = A^c[λ_n nnᵀ + λ_t(I − nnᵀ)] + kdt·nnᵀ (S25; kdt = dt·∂P/∂δ ≥ 0 of the local law makes
    the normal contact linearly implicit, S27's "contact friction (or stiffness) elements")."""
    k = kdt if kdt > 0.0 else 0.0
    for r in range(3):
        for s in range(3):
            nn = n[r] * n[s]
            B[r, s] = area * (lam_n * nn + lam_t * ((1.0 if r == s else 0.0) - nn)) + k * nn


@njit
def face_sphere_into(x, faces, f, kappa, kappa_min, S):
    """S[f] = [C (3), R, κ (clamped), n (3), centroid g (3), ρ, b, k] for face f (scalar code, no
    allocation); ρ = largest vertex distance from g, so the triangle lies in the ball (g, ρ);
    k = min(κ/2, 3R/ℓ²) 1/µm the curvature of the local law's cap over the triangle
    (:func:`cellshell.contact.local_law.gap_add_triangle`; ℓ its longest edge) and b = kℓ²/3 µm
    a bound of that cap's height over the triangle in any projection (≤ R)."""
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
    ll = max(aa, bb, (bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2)
    kc = min(0.5 * k, 3.0 * R / ll)
    S[f, 12] = kc * ll / 3.0
    S[f, 13] = kc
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


@njit
def cap_height_max(x, faces, kappa, kappa_min):
    """Largest cap height bound b (µm) of the local law's rounded triangles
    (:func:`face_sphere_into`, the same arithmetic without the rest of the sphere table); faces
    with NaN κ are skipped. A rounded triangle reaches at most b beyond its flat one, so two of
    them interact up to h + 2·b_max apart."""
    b = 0.0
    for f in range(faces.shape[0]):
        if not kappa[f] == kappa[f]:
            continue
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ax, ay, az = x[i1, 0] - x[i0, 0], x[i1, 1] - x[i0, 1], x[i1, 2] - x[i0, 2]
        bx, by, bz = x[i2, 0] - x[i0, 0], x[i2, 1] - x[i0, 1], x[i2, 2] - x[i0, 2]
        aa = ax * ax + ay * ay + az * az
        bb = bx * bx + by * by + bz * bz
        k = kappa[f] if kappa[f] > kappa_min else kappa_min
        R = 1.0 / k
        ll = max(aa, bb, (bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2)
        kc = min(0.5 * k, 3.0 * R / ll)
        bf = kc * ll / 3.0
        if bf > b:
            b = bf
    return b


# ---------------------------------------------------------------- the pair kernel
# Two passes: _eval_pairs evaluates each pair into its own row of pair_out and rec (most pairs
# end there, out of reach), on numba's threads (_eval_pairs_threads); _scatter_pairs then adds
# the active pairs' forces, areas, normals and friction blocks in pair order, on one thread. So
# the numbers do not depend on the number of threads (NUMBA_NUM_THREADS).
CHUNK = 64       # pairs per chunk of the threaded pass (_eval_pairs_threads)
R_N, R_T1, R_T2, R_GZ, R_RES = 0, 3, 6, 9, 13     # columns of rec: n, t1, t2, ∇z (α, β), res
NREC = R_RES + N_RES


@njit
def _eval_pairs(c0, cstep, x, faces, face_body, S, pairs, E_body, nu_body, w_mat, h0, kappa_rep, mode,
                quad, pair_out, rec, axes, use_axes):
    """The pairs of chunks c0, c0 + cstep, … (CHUNK consecutive pairs each): pair_out[p] (zero
    for a pair without contact) and, for an active pair, rec[p] = [n, t1, t2, ∇z_α, ∇z_β, res]
    (the pair frame, the flat triangles' slopes of the local law and the integrals,
    :mod:`.slots`). S: the sphere table of every face of a pair (:func:`face_sphere_into`, filled
    by :func:`_eval_pairs_threads`). With ``use_axes`` (local law) the pair frame n is axes[A, B]
    (unit, from body A to body B) instead of the line of the spheres' centres."""
    T1 = np.empty((3, 2))
    T2 = np.empty((3, 2))
    C1 = np.empty((3, 2))
    C2 = np.empty((3, 2))
    Q = np.empty((MAXV, 2))
    res = np.empty(N_RES)
    wk = np.empty(WORK)
    n = np.empty(3)
    t1 = np.empty(3)
    t2 = np.empty(3)
    W1 = np.empty((MAXV, 2))
    W2 = np.empty((MAXV, 2))
    L1 = np.empty((3, 3))
    L2 = np.empty((3, 3))
    gap = np.empty(4)
    za = np.empty(3)
    zb = np.empty(3)
    gax = gay = gbx = gby = 0.0
    rng = law_range(mode, h0)
    P = pairs.shape[0]
    for c in range(c0, (P + CHUNK - 1) // CHUNK, cstep):
        for p in range(c * CHUNK, min(P, (c + 1) * CHUNK)):
            for k in range(6):
                pair_out[p, k] = 0.0
            fa = pairs[p, 0]
            fb = pairs[p, 1]
            A = face_body[fa]
            Bb = face_body[fb]
            if A == Bb:
                continue
            dx = S[fb, 0] - S[fa, 0]
            dy = S[fb, 1] - S[fa, 1]
            dz = S[fb, 2] - S[fa, 2]
            dist = math.sqrt(dx * dx + dy * dy + dz * dz)
            if use_axes:
                nx, ny, nz = axes[A, Bb, 0], axes[A, Bb, 1], axes[A, Bb, 2]
            else:
                nx, ny, nz = dx / dist, dy / dist, dz / dist
            ca = nx * S[fa, 5] + ny * S[fa, 6] + nz * S[fa, 7]
            if ca <= 0.0:
                continue
            cb = nx * S[fb, 5] + ny * S[fb, 6] + nz * S[fb, 7]
            if cb >= 0.0:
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
            if delta <= -rng:                               # beyond the law's fixed range
                continue
            ta = faces[fa]
            tb = faces[fb]
            n[0], n[1], n[2] = nx, ny, nz
            CA = S[fa, :3]
            # project about C_A: x_C − C_A ∥ n, so these are the coordinates about x_C as well
            frame_into(n, t1, t2)
            project(x, ta, CA, t1, t2, T1)
            project(x, tb, CA, t1, t2, T2)
            ccw_copy(T1, C1)
            ccw_copy(T2, C2)
            if triangles_separated(C1, C2):
                continue                     # empty Q (most pairs past the bounding discs)
            nQ = clip_convex_work(C1, 3, C2, 3, Q, W1, W2)
            if nQ < 3:
                continue
            Rh = 1.0 / (S[fa, 4] + S[fb, 4])
            if mode == MODE_LOCAL:
                if ca < COS_MIN or -cb < COS_MIN:
                    continue                 # nearly edge-on along n: its gap along n is ill-posed
                # the gap of the rounded triangles themselves (flat triangle + cap, along n)
                heights_into(x, ta, CA, n, za)
                heights_into(x, tb, CA, n, zb)
                gap[:] = 0.0
                gax, gay = gap_add_triangle(gap, T1, za, -1.0, S[fa, 13], L1)
                gbx, gby = gap_add_triangle(gap, T2, zb, 1.0, S[fb, 13], L2)
                Rh, delta, sx, sy = gap_finish(gap)
                shift_polygon(Q, nQ, sx, sy)
                shift_polygon(T1, 3, sx, sy)
                shift_polygon(T2, 3, sx, sy)
            Eh = 1.0 / ((1.0 - nu_body[A] ** 2) / E_body[A] + (1.0 - nu_body[Bb] ** 2) / E_body[Bb])
            res[:] = 0.0
            Rs = 1.0 / (max(S[fa, 4], kappa_rep) + max(S[fb, 4], kappa_rep))
            st, a, c = integrate_law(mode, quad, Q, nQ, delta, Rh, Rs, Eh, w_mat[A, Bb], h0, T1, T2,
                                     res, 1.0, wk)
            if st == STATE_NONE:
                continue
            if res[AREA] <= 1e-12 * c * c and res[ABS1] + res[ABS1 + 1] + res[ABS1 + 2] <= 0.0:
                continue                     # polygon outside the interaction disc (up to rounding)
            pair_out[p, 0] = st
            pair_out[p, 1] = delta
            pair_out[p, 2] = a
            pair_out[p, 3] = c
            pair_out[p, 4] = res[LOAD]
            pair_out[p, 5] = res[AREA]
            for d in range(3):
                rec[p, R_N + d] = n[d]
                rec[p, R_T1 + d] = t1[d]
                rec[p, R_T2 + d] = t2[d]
            rec[p, R_GZ] = gax
            rec[p, R_GZ + 1] = gay
            rec[p, R_GZ + 2] = gbx
            rec[p, R_GZ + 3] = gby
            for k in range(N_RES):
                rec[p, R_RES + k] = res[k]


@njit(parallel=True)
def _eval_pairs_threads(T, x, faces, face_body, S, pairs, E_body, nu_body, w_mat, h0, kappa_rep, mode,
                        quad, pair_out, rec, kappa, kappa_min, done, axes, use_axes):
    """:func:`_eval_pairs` over all pairs on T of numba's threads: the sphere table of every face
    of a pair first (done: a caller-cleared mark per face), then the pairs in chunks of CHUNK
    dealt to the threads in turn (the active pairs of a contact come in runs; a chunk keeps each
    thread's rows apart in memory). Each pair writes only its own rows, so the result does not
    depend on the number of threads."""
    for p in range(pairs.shape[0]):
        done[pairs[p, 0]] = True
        done[pairs[p, 1]] = True
    for f in prange(faces.shape[0]):
        if done[f]:
            face_sphere_into(x, faces, f, kappa, kappa_min, S)
    for t in prange(T):
        _eval_pairs(t, T, x, faces, face_body, S, pairs, E_body, nu_body, w_mat, h0, kappa_rep, mode,
                    quad, pair_out, rec, axes, use_axes)


@njit
def _scatter_pairs(faces, pairs, pair_out, rec, lam_n, lam_t, mode, dt_stiff, F, node_area, node_normal, keys, slot):
    """The active pairs' nodal forces into F, areas and normals, in pair order; returns their
    friction blocks summed per node pair, the pair states and the active pairs: (fr_pairs (U, 2),
    fr_blocks (U, 3, 3), state (P,) int64, active (K,)). Each of the 9 node pairs (i ∈ α, k ∈ β)
    of an active pair adds w_ik·Λ^c; a node pair that recurs in other face pairs (~6× in a
    flattened contact) is one block, its sums in pair order, numbered by first occurrence (an
    open-addressing hash of :mod:`cellshell.node_pairs`, keys and slot: caller-owned tables of a
    power-of-two length ≥ 18K, keys all −1 on entry and on return). (k, i) counts as (i, k): the blocks are
    symmetric. The arithmetic of :func:`.local_law.add_face_forces` (local law) and of S5–S6
    (sphere model), written out on the rows of rec."""
    npairs = pairs.shape[0]
    state = np.empty(npairs, np.int64)
    K = 0
    for p in range(npairs):
        state[p] = int(pair_out[p, 0])
        if pair_out[p, 0] > 0.0:
            K += 1
    active = np.empty(K, np.int64)
    fr_pairs = np.empty((9 * K, 2), np.int64)
    fr_blocks = np.empty((9 * K, 3, 3))
    nn_ = F.shape[0]
    B = np.empty((3, 3))
    mu = np.empty(6)
    n = np.empty(3)
    U = 0
    k_act = 0
    for p in range(npairs):
        if not pair_out[p, 0] > 0.0:
            continue
        active[k_act] = p
        k_act += 1
        fa = pairs[p, 0]
        fb = pairs[p, 1]
        n[0], n[1], n[2] = rec[p, R_N], rec[p, R_N + 1], rec[p, R_N + 2]
        area = pair_out[p, 5]
        # friction weights μ (|p|-weighted barycentric), S24
        for s in range(3):
            m1 = rec[p, R_RES + ABS1 + s]
            m2 = rec[p, R_RES + ABS2 + s]
            mu[s] = m1 if m1 > 0.0 else 0.0
            mu[3 + s] = m2 if m2 > 0.0 else 0.0
        s1 = mu[0] + mu[1] + mu[2]
        s2 = mu[3] + mu[4] + mu[5]
        if s1 <= 0.0 or s2 <= 0.0:      # no pressure (w = 0 at r ≥ a): area weights
            for s in range(3):
                mu[s] = max(rec[p, R_RES + AREA1 + s], 0.0)
                mu[3 + s] = max(rec[p, R_RES + AREA2 + s], 0.0)
            s1 = mu[0] + mu[1] + mu[2]
            s2 = mu[3] + mu[4] + mu[5]
        if mode == MODE_LOCAL:
            # side·P_s·(n − ∇z) on each triangle's vertices (add_face_forces)
            for side, f, c0, g0 in ((-1.0, fa, P1, R_GZ), (1.0, fb, P2, R_GZ + 2)):
                gx = rec[p, g0]
                gy = rec[p, g0 + 1]
                for s in range(3):
                    i = faces[f, s]
                    Ps = rec[p, R_RES + c0 + s]
                    for d in range(3):
                        F[i, d] += side * Ps * (rec[p, R_N + d] - gx * rec[p, R_T1 + d] - gy * rec[p, R_T2 + d])
        for s in range(3):
            i = faces[fa, s]
            k = faces[fb, s]
            a1 = rec[p, R_RES + AREA1 + s]
            a2 = rec[p, R_RES + AREA2 + s]
            for dd in range(3):
                if mode != MODE_LOCAL:
                    F[i, dd] -= rec[p, R_RES + P1 + s] * n[dd]
                    F[k, dd] += rec[p, R_RES + P2 + s] * n[dd]
                node_normal[i, dd] += a1 * n[dd]
                node_normal[k, dd] -= a2 * n[dd]
            node_area[i] += a1
            node_area[k] += a2
        friction_blocks(n, area, lam_n, lam_t, dt_stiff * rec[p, R_RES + STIFF], B)
        for s in range(3):
            mu[s] = mu[s] / s1
            mu[3 + s] = mu[3 + s] / s2
        for s in range(3):
            for u in range(3):
                wik = (mu[s] + mu[3 + u]) / 6.0
                i = faces[fa, s]
                k = faces[fb, u]
                a = i if i < k else k
                b = k if i < k else i
                q, new = pair_slot(keys, slot, a, b, nn_, U)
                if new:
                    fr_pairs[U, 0] = a
                    fr_pairs[U, 1] = b
                    for rr in range(3):
                        for v in range(3):
                            fr_blocks[U, rr, v] = wik * B[rr, v]
                    U += 1
                else:
                    for rr in range(3):
                        for v in range(3):
                            fr_blocks[q, rr, v] += wik * B[rr, v]
    clear_pairs(keys, fr_pairs, U, nn_)          # leave the table empty for the next call
    return fr_pairs[:U], fr_blocks[:U], state, active


class PairBuffers:
    """Arrays :func:`cell_contact` reuses from one call to the next (the sphere table and the
    per-pair records), grown on demand. Hold one per contact term."""

    def __init__(self):
        self.S = np.empty((0, N_SPHERE))
        self.done = np.empty(0, np.bool_)
        self.rec = np.empty((0, NREC))
        self.keys = np.full(1, -1, np.int64)     # the node-pair hash of _scatter_pairs (all −1)
        self.slot = np.empty(1, np.int64)

    def table(self, n_active: int):
        """The node-pair hash of :func:`_scatter_pairs` for n_active active face pairs (at most
        9 node pairs each, at most half full): views of the smallest power-of-two length."""
        size = 1
        while size < 18 * n_active:
            size *= 2
        if self.keys.shape[0] < size:
            self.keys = np.full(size, -1, np.int64)
            self.slot = np.empty(size, np.int64)
        return self.keys[:size], self.slot[:size]

    def get(self, n_faces: int, n_pairs: int):
        if self.S.shape[0] != n_faces:
            self.S = np.empty((n_faces, N_SPHERE))
            self.done = np.empty(n_faces, np.bool_)
        if self.rec.shape[0] < n_pairs:
            m = max(n_pairs, int(1.25 * self.rec.shape[0]))
            self.rec = np.empty((m, NREC))
        return self.S, self.done, self.rec[:n_pairs]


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
    """Contact law code: "geometric" → MODE_GEOMETRIC, "full" → MODE_FULL (the sphere model's
    MD modes), "local" → MODE_LOCAL (:mod:`.local_law`)."""
    codes = {"geometric": MODE_GEOMETRIC, "full": MODE_FULL, "local": MODE_LOCAL}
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
                 quadrature="exact", dt_stiff=0.0, kappa_rep=0.0, buffers=None,
                 centroids=None) -> ContactStats:
    """MD contact forces between triangles of different bodies (S1–S6, S23–S25).

    x (N, 3) µm; faces (F, 3) int64 global node indices; face_body (F,) int64;
    kappa_face (F,) 1/µm (:func:`triangle_curvature`); pairs (P, 2) int64 face pairs
    (:class:`ContactDetector`); E_body (n_bodies,) kPa, nu_body (n_bodies,); w nN/µm scalar or
    (n_bodies, n_bodies); h0 µm; lambda_n, lambda_t kPa·s/µm; kappa_min 1/µm (curvature floor);
    md_mode "geometric" (a = √(R̂δ), c from MD1; default) or "full" (a, c from MD1–MD3), see
    :mod:`.maugis_dugdale`, or "local" (:mod:`.local_law`; h0 is then its range h and the
    quadrature is always exact); quadrature "exact" (edge integrals, default) or "gauss7" (the
    paper's 7-point rule, see the module docstring); dt_stiff s: time step of the linearly
    implicit contact stiffness (local law only; 0 = explicit); kappa_rep 1/µm: curvature floor
    of the local law's repulsion (0 = kappa_min); buffers: a :class:`PairBuffers` to reuse;
    centroids (n_bodies, 3) µm: local law only, the pair frame is then the line of the two bodies'
    centroids (``contact.frame: axis``) instead of that of the triangles' sphere centres.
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
    if buffers is None:
        buffers = PairBuffers()
    S, done, rec = buffers.get(faces.shape[0], P)
    out = np.empty((P, 6))
    mode = md_mode_code(md_mode)
    axes = np.zeros((nb, nb, 3))
    use_axes = centroids is not None and mode == MODE_LOCAL
    if use_axes:
        d = np.asarray(centroids, float)[None, :, :] - np.asarray(centroids, float)[:, None, :]
        norm = np.linalg.norm(d, axis=2, keepdims=True)
        axes = np.divide(d, norm, out=axes, where=norm > 0.0)
    args = (x, faces, face_body, S, pairs, E_body, nu_body, w_mat, float(h0), float(kappa_rep), mode,
            quadrature_code(quadrature), out, rec, kappa_face, float(kappa_min), done, axes, use_axes)
    done[:] = False
    _eval_pairs_threads(get_num_threads(), *args)
    keys, slot = buffers.table(int(np.count_nonzero(out[:, 0] > 0.0)))
    fr_pairs, fr_blocks, state, active = _scatter_pairs(faces, pairs, out, rec, float(lambda_n), float(lambda_t),
                                                        mode, float(dt_stiff), F, node_area, node_normal,
                                                        keys, slot)
    if fric is not None and len(fr_pairs):
        fric.add_pairs(fr_pairs, fr_blocks, distinct=True)
    return ContactStats(len(active), float(out[active, 5].sum()),
                        float(out[active, 4].sum()), state, out[:, 1],
                        out[:, 2], out[:, 3], out[:, 4], out[:, 5])


def cell_contact_forces(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w, h0, **kw):
    """Convenience: returns (F (N,3) nN, stats)."""
    F = np.zeros((np.shape(x)[0], 3))
    st = cell_contact(x, faces, face_body, kappa_face, pairs, E_body, nu_body, w, h0, F=F, **kw)
    return F, st


__all__ = ["cell_contact", "cell_contact_forces", "ContactStats", "PairBuffers", "cap_height_max"]
