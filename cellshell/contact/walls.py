"""Rigid bodies with the same MD law (S1–S6): plane with adhesive patches, parallel plates, bead.

A rigid body has 1/E = 0, so Ê = E_cell/(1 − ν_cell²) (the composite of S2 with one rigid side).

* :class:`Plane` — point p0, unit normal n_w pointing into the half-space of the cells. In-plane
  axes: t1 = normalised projection of x̂ (ŷ if n_w ∥ x̂), t2 = n_w × t1; patch coordinates (u, v)
  are relative to p0 along (t1, t2). A triangle α faces the plane if n_α·n_w < 0; its sphere
  (R_α = 1/κ_α, centre C_α) gives δ = R_α − (C_α − p0)·n_w, R̂ = R_α, and x_C = foot of C_α on
  the plane. The integration region is proj α on the plane (the plane covers everything).
  Adhesion: w_background everywhere (default 0: repulsion only) and, on each patch
  (rectangle [u0,u1]×[v0,v1] or disc (uc, vc, r), discs as equal-area 32-gons), its own w_p:
  ∫p = ∫_{proj α} p[w_bg] + Σ_p (∫_{proj α ∩ patch} p[w_p] − ∫_{proj α ∩ patch} p[w_bg]),
  each p[w] with its own MD solution (a, c) for this δ. Patches must not overlap.
  Friction with the fixed wall: diagonal blocks μ_i Λ^c on the three nodes (S25, μ as in
  :mod:`.pairs`). Contact normal accumulated for cell nodes: −n_w (towards the wall).
* :class:`Plates` — two parallel planes facing each other (e.g. compression), each a Plane.
* :class:`Bead` — rigid sphere (radius R_b µm, E_b = inf by default) whose centre is node ``node``
  of the global x, so that it can be held, moved or pulled through the solver. Pair normal from
  C_α to the bead centre, δ = R_α + R_b − |x_b − C_α|, R̂ = (κ_α + 1/R_b)⁻¹; region = proj α.
  The bead node receives −Σ f_i (Newton's third law); the torque about the bead centre is not
  represented (the bead is a point). Friction: pair blocks μ_i Λ^c between each node i and the
  bead node.

With the local law (:mod:`.local_law`) the gap is that of the rounded triangle (flat triangle
less its cap) to the plane or to the bead's paraboloid, and each triangle takes its traction
along its own normal; the bead node gets minus the sum of its faces' forces.
"""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit
from cellshell.contact.geometry import MAXV, NGON, clip_convex, ngon
from cellshell.contact.law import WORK, integrate_law, law_range
from cellshell.contact.local_law import (COS_MIN, MODE_LOCAL, add_face_forces, gap_add_paraboloid, gap_add_triangle,
                                         gap_finish, shift_polygon)
from cellshell.contact.maugis_dugdale import STATE_NONE
from cellshell.contact.pairs import N_SPHERE, face_sphere_into, friction_blocks, md_mode_code
from cellshell.contact.polygon import ccw_copy, frame, heights_into, project
from cellshell.contact.region import quadrature_code
from cellshell.contact.slots import ABS1, AREA, AREA1, LOAD, N_RES, P1, STIFF


@njit
def _mu_from_res(res, mu):
    for s in range(3):
        mu[s] = res[ABS1 + s] if res[ABS1 + s] > 0.0 else 0.0
    t = mu[0] + mu[1] + mu[2]
    if t <= 0.0:
        for s in range(3):
            mu[s] = res[AREA1 + s] if res[AREA1 + s] > 0.0 else 0.0
        t = mu[0] + mu[1] + mu[2]
    if t > 0.0:
        for s in range(3):
            mu[s] /= t


@njit
def _apply_face(tri, res, n, sgn_normal, F, node_area, node_normal, local, t1, t2, gx, gy):
    """Forces of one face on its wall (−∫pλ n, or the local law's :func:`add_face_forces` with
    the flat triangle's slope (gx, gy)) and its contact area and normal."""
    if local:
        add_face_forces(F, tri, res[P1:P1 + 3], -1.0, n, t1, t2, gx, gy)
    for s in range(3):
        i = tri[s]
        for d in range(3):
            if not local:
                F[i, d] -= res[P1 + s] * n[d]
            node_normal[i, d] += sgn_normal * res[AREA1 + s] * n[d]
        node_area[i] += res[AREA1 + s]


@njit
def _local_gap(x, tri, xc, n, T, z, k, zw, kw, coef, L):
    """The local law's gap field of one rounded triangle (projected T about xc, heights z along
    n filled here, cap curvature k) below a wall surface zw + kw|y|² (a plane: kw = 0; a sphere
    about its apex at the origin: kw = 1/(2R_b)); shifts T to the field's centre. Returns
    (R̂, δ, s_x, s_y, g_x, g_y): s the shift, g the flat triangle's slope."""
    heights_into(x, tri, xc, n, z)
    coef[:] = 0.0
    gx, gy = gap_add_triangle(coef, T, z, -1.0, k, L)
    gap_add_paraboloid(coef, 0.0, 0.0, kw, zw)
    Rg, dg, sx, sy = gap_finish(coef)
    shift_polygon(T, 3, sx, sy)
    return Rg, dg, sx, sy, gx, gy


@njit
def _plane_kernel(x, faces, cand, kappa, face_E, face_nu, p0, nw, t1, t2, w_bg,
                  ptype, pgeom, pw, h0, lam_n, lam_t, kappa_min, kappa_rep, mode, quad, dt_stiff, F, node_area,
                  node_normal, d_nodes, d_blocks, out):
    T1 = np.empty((3, 2))
    C1 = np.empty((3, 2))
    Pp = np.empty((NGON, 2))
    Qp = np.empty((MAXV, 2))
    res = np.empty(N_RES)
    wk = np.empty(WORK)
    B = np.empty((3, 3))
    mu = np.empty(3)
    S = np.empty((faces.shape[0], N_SPHERE))
    n = -nw
    z = np.empty(3)
    coef = np.empty(4)
    L = np.empty((3, 3))
    local = mode == MODE_LOCAL
    rng = law_range(mode, h0)
    for p in range(cand.shape[0]):
        f = cand[p]
        out[p] = 0.0
        for s in range(3):
            d_nodes[3 * p + s] = faces[f, s]
            d_blocks[3 * p + s] = 0.0
        tri = faces[f]
        face_sphere_into(x, faces, f, kappa, kappa_min, S)
        if S[f, 5] * nw[0] + S[f, 6] * nw[1] + S[f, 7] * nw[2] >= 0.0:
            continue
        RA = S[f, 3]
        dist = (S[f, 0] - p0[0]) * nw[0] + (S[f, 1] - p0[1]) * nw[1] + (S[f, 2] - p0[2]) * nw[2]
        delta = RA - dist
        if delta <= -rng:                   # beyond the law's fixed range
            continue
        if mode == MODE_LOCAL:
            # beyond reach: the lowest vertex height above the plane
            # less the cap height along nw bounds the rounded triangle's gap from below
            hmin = math.inf
            for s in range(3):
                v = tri[s]
                hv = (x[v, 0] - p0[0]) * nw[0] + (x[v, 1] - p0[1]) * nw[1] + (x[v, 2] - p0[2]) * nw[2]
                hmin = min(hmin, hv)
            if hmin + S[f, 12] / (S[f, 5] * nw[0] + S[f, 6] * nw[1] + S[f, 7] * nw[2]) >= rng:
                continue
        CA = S[f, :3]
        Eh = face_E[f] / (1.0 - face_nu[f] ** 2)
        xc = CA - dist * nw
        project(x, tri, xc, t1, t2, T1)
        sx = sy = gx = gy = 0.0
        if local:
            if -(S[f, 5] * nw[0] + S[f, 6] * nw[1] + S[f, 7] * nw[2]) < COS_MIN:
                continue                    # nearly edge-on (local_law.COS_MIN)
            RA, delta, sx, sy, gx, gy = _local_gap(x, tri, xc, n, T1, z, S[f, 13], 0.0, 0.0, coef, L)
        ccw_copy(T1, C1)
        res[:] = 0.0
        Rs = 1.0 / max(S[f, 4], kappa_rep)
        st = integrate_law(mode, quad, C1, 3, delta, RA, Rs, Eh, w_bg, h0, T1, T1, res, 1.0, wk)[0]
        # patch origin offset in the x_C-centred frame (less the local law's shift)
        ou = (p0[0] - xc[0]) * t1[0] + (p0[1] - xc[1]) * t1[1] + (p0[2] - xc[2]) * t1[2] - sx
        ov = (p0[0] - xc[0]) * t2[0] + (p0[1] - xc[1]) * t2[1] + (p0[2] - xc[2]) * t2[2] - sy
        for k in range(ptype.shape[0]):
            if ptype[k] == 0:
                Pp[0, 0] = ou + pgeom[k, 0]
                Pp[0, 1] = ov + pgeom[k, 1]
                Pp[1, 0] = ou + pgeom[k, 2]
                Pp[1, 1] = ov + pgeom[k, 1]
                Pp[2, 0] = ou + pgeom[k, 2]
                Pp[2, 1] = ov + pgeom[k, 3]
                Pp[3, 0] = ou + pgeom[k, 0]
                Pp[3, 1] = ov + pgeom[k, 3]
                npp = 4
            else:
                npp = ngon(ou + pgeom[k, 0], ov + pgeom[k, 1], pgeom[k, 2], Pp)
            nq = clip_convex(C1, 3, Pp, npp, Qp)
            if nq < 3:
                continue
            integrate_law(mode, quad, Qp, nq, delta, RA, Rs, Eh, pw[k], h0, T1, T1, res, 1.0, wk)
            if st != STATE_NONE:
                integrate_law(mode, quad, Qp, nq, delta, RA, Rs, Eh, w_bg, h0, T1, T1, res, -1.0, wk)
        area = res[AREA]
        if area <= 1e-12 * RA * h0 and res[ABS1] + res[ABS1 + 1] + res[ABS1 + 2] <= 1e-12 * RA * h0:
            continue                        # nothing within the interaction discs (rounding)
        out[p, 0] = 1.0
        out[p, 1] = delta
        out[p, 2] = res[LOAD]
        out[p, 3] = area
        _mu_from_res(res, mu)
        _apply_face(tri, res, n, 1.0, F, node_area, node_normal, local, t1, t2, gx, gy)
        friction_blocks(n, area if area > 0.0 else 0.0, lam_n, lam_t, dt_stiff * res[STIFF], B)
        for s in range(3):
            d_blocks[3 * p + s] = mu[s] * B


@njit
def _bead_kernel(x, faces, cand, kappa, face_E, face_nu, b, Rb, Eb, nub, w, h0, lam_n, lam_t,
                 kappa_min, kappa_rep, mode, quad, dt_stiff, F, node_area, node_normal, fr_pairs,
                 fr_blocks, out):
    T1 = np.empty((3, 2))
    C1 = np.empty((3, 2))
    res = np.empty(N_RES)
    wk = np.empty(WORK)
    B = np.empty((3, 3))
    mu = np.empty(3)
    kb = 1.0 / Rb
    S = np.empty((faces.shape[0], N_SPHERE))
    z = np.empty(3)
    coef = np.empty(4)
    L = np.empty((3, 3))
    F0 = np.empty((3, 3))
    local = mode == MODE_LOCAL
    inv_Eb = 0.0 if not math.isfinite(Eb) else (1.0 - nub * nub) / Eb
    rng = law_range(mode, h0)
    for p in range(cand.shape[0]):
        f = cand[p]
        out[p] = 0.0
        for s in range(3):
            fr_pairs[3 * p + s, 0] = faces[f, s]
            fr_pairs[3 * p + s, 1] = b
            fr_blocks[3 * p + s] = 0.0
        tri = faces[f]
        face_sphere_into(x, faces, f, kappa, kappa_min, S)
        RA = S[f, 3]
        kA = S[f, 4]
        CA = S[f, :3]
        d = x[b] - CA
        dist = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        if RA + Rb - dist <= -rng:
            continue
        n = d / dist
        if n[0] * S[f, 5] + n[1] * S[f, 6] + n[2] * S[f, 7] <= 0.0:
            continue
        delta = RA + Rb - dist
        Rh = 1.0 / (kA + kb)
        Eh = 1.0 / ((1.0 - face_nu[f] ** 2) / face_E[f] + inv_Eb)
        xc = CA + (RA - 0.5 * delta) * n
        t1, t2 = frame(n)
        project(x, tri, xc, t1, t2, T1)
        gx = gy = 0.0
        if local:
            if n[0] * S[f, 5] + n[1] * S[f, 6] + n[2] * S[f, 7] < COS_MIN:
                continue                    # nearly edge-on (local_law.COS_MIN)
            zw = d[0] * n[0] + d[1] * n[1] + d[2] * n[2] - (RA - 0.5 * delta) - Rb
            Rh, delta, _, _, gx, gy = _local_gap(x, tri, xc, n, T1, z, S[f, 13], zw, 0.5 * kb, coef, L)
        ccw_copy(T1, C1)
        res[:] = 0.0
        Rs = 1.0 / (max(kA, kappa_rep) + kb)
        st, a, c = integrate_law(mode, quad, C1, 3, delta, Rh, Rs, Eh, w, h0, T1, T1, res, 1.0, wk)
        if st == STATE_NONE:
            continue
        area = res[AREA]
        if area <= 1e-12 * c * c and res[ABS1] + res[ABS1 + 1] + res[ABS1 + 2] <= 0.0:
            continue
        out[p, 0] = st
        out[p, 1] = delta
        out[p, 2] = res[LOAD]
        out[p, 3] = area
        _mu_from_res(res, mu)
        for s in range(3):
            for dd in range(3):
                F0[s, dd] = F[tri[s], dd]
        _apply_face(tri, res, n, 1.0, F, node_area, node_normal, local, t1, t2, gx, gy)
        for s in range(3):                  # Newton's third law on the bead node
            for dd in range(3):
                F[b, dd] -= F[tri[s], dd] - F0[s, dd]
        friction_blocks(n, area, lam_n, lam_t, dt_stiff * res[STIFF], B)
        for s in range(3):
            fr_blocks[3 * p + s] = mu[s] * B


def _prep(x, faces, kappa_face, face_E, face_nu, faces_subset):
    x = np.ascontiguousarray(x, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    kappa_face = np.ascontiguousarray(kappa_face, dtype=np.float64)
    nf = faces.shape[0]
    face_E = np.ascontiguousarray(np.broadcast_to(np.asarray(face_E, float), (nf,)))
    face_nu = np.ascontiguousarray(np.broadcast_to(np.asarray(face_nu, float), (nf,)))
    cand = (np.arange(nf, dtype=np.int64) if faces_subset is None
            else np.ascontiguousarray(faces_subset, dtype=np.int64))
    return x, faces, kappa_face, face_E, face_nu, cand


def _zeros_like_outputs(N, F, node_area, node_normal):
    return (np.zeros((N, 3)) if F is None else F,
            np.zeros(N) if node_area is None else node_area,
            np.zeros((N, 3)) if node_normal is None else node_normal)


def _stiffness_step(wall, fric) -> float:
    """Step (s) by which the local law's normal stiffness joins the friction blocks: the
    builder's Δt for an implicit wall of the local law (it only enters those blocks), else 0."""
    if not wall.implicit or fric is None or wall.mode != md_mode_code("local"):
        return 0.0
    return float(fric.dt)


class Plane:
    """Rigid plane through p0 (µm) with unit normal towards the cells; optional patches.

    patches: list of dicts {"rect": (u0, v0, u1, v1), "w": w} or {"disc": (uc, vc, r), "w": w}
    in the plane frame (µm, nN/µm). w_background nN/µm (default 0). h0 µm; lambda_n, lambda_t
    kPa·s/µm (S25); md_mode "geometric" | "full" (see :mod:`.maugis_dugdale`) or "local" (see
    :mod:`.local_law`, h0 is then its range h); quadrature "exact" | "gauss7" (see
    :mod:`.pairs`); implicit: the local law's normal stiffness joins the friction blocks
    times the step ``fric.dt`` (s, the linearly implicit contact) and kappa_rep 1/µm the
    curvature floor of the repulsion (local law; 0 = none, kappa_min); limit: the cap limit c of
    the local law's rounded triangles (``contact.cap_limit``, 0 = none; applied where κ is
    computed, :func:`cellshell.contact.term.faces_within_reach`)."""

    def __init__(self, point, normal, patches=(), w_background=0.0, h0=0.05, lambda_n=0.0,
                 lambda_t=0.0, kappa_min=1e-3, md_mode="geometric", quadrature="exact",
                 implicit=False, kappa_rep=0.0, limit=0.0):
        self.mode = md_mode_code(md_mode)
        self.implicit, self.kappa_rep = bool(implicit), float(kappa_rep)
        self.limit = float(limit or 0.0) if self.mode == MODE_LOCAL else 0.0
        self.quad = quadrature_code(quadrature)
        self.p0 = np.asarray(point, float).copy()
        nw = np.asarray(normal, float)
        self.nw = nw / np.linalg.norm(nw)
        e = np.array([1.0, 0, 0]) if abs(self.nw[0]) < 0.9 else np.array([0, 1.0, 0])
        t1 = e - (e @ self.nw) * self.nw
        self.t1 = t1 / np.linalg.norm(t1)
        self.t2 = np.cross(self.nw, self.t1)
        types, geoms, ws = [], [], []
        for pt in patches:
            if "rect" in pt:
                u0, v0, u1, v1 = pt["rect"]
                types.append(0)
                geoms.append([min(u0, u1), min(v0, v1), max(u0, u1), max(v0, v1)])
            elif "disc" in pt:
                types.append(1)
                geoms.append(list(pt["disc"]) + [0.0])
            else:
                raise ValueError("patch needs 'rect' or 'disc'")
            ws.append(float(pt["w"]))
        self.ptype = np.array(types, np.int64)
        self.pgeom = np.array(geoms, float).reshape(-1, 4)
        self.pw = np.array(ws, float)
        self.w_background = float(w_background)
        self.h0, self.lambda_n, self.lambda_t = float(h0), float(lambda_n), float(lambda_t)
        self.kappa_min = float(kappa_min)

    def add_contact(self, x, faces, kappa_face, face_E, face_nu, F=None, fric=None,
                    node_area=None, node_normal=None, faces_subset=None):
        """Add MD wall forces (nN) into F (N,3); friction diag blocks into fric. face_E kPa and
        face_nu scalars or (F,). Returns (P, 4) per candidate face: [active, δ, ∫p, A^c]."""
        x, faces, kappa_face, face_E, face_nu, cand = _prep(x, faces, kappa_face, face_E,
                                                            face_nu, faces_subset)
        F, node_area, node_normal = _zeros_like_outputs(x.shape[0], F, node_area, node_normal)
        P = cand.shape[0]
        dn = np.empty(3 * P, np.int64)
        db = np.empty((3 * P, 3, 3))
        out = np.empty((P, 4))
        _plane_kernel(x, faces, cand, kappa_face, face_E, face_nu, self.p0, self.nw, self.t1,
                      self.t2, self.w_background, self.ptype, self.pgeom, self.pw, self.h0,
                      self.lambda_n, self.lambda_t, self.kappa_min, self.kappa_rep, self.mode,
                      self.quad, _stiffness_step(self, fric), F, node_area, node_normal, dn, db, out)
        if fric is not None:
            m = np.repeat(out[:, 0] > 0, 3)
            if m.any():
                fric.add_diag(dn[m], db[m])
        return out


class Plates:
    """Two parallel rigid plates at distance ``gap`` along unit ``axis`` starting at ``point``
    (lower plate's normal +axis, upper plate's −axis); keyword arguments go to both Planes."""

    def __init__(self, point, axis, gap, **kw):
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        p0 = np.asarray(point, float)
        self.lower = Plane(p0, axis, **kw)
        self.upper = Plane(p0 + gap * axis, -axis, **kw)

    def add_contact(self, *args, **kw):
        return self.lower.add_contact(*args, **kw), self.upper.add_contact(*args, **kw)


class Bead:
    """Rigid (or elastic) sphere of radius R µm centred at global node ``node``.

    E kPa (inf rigid), nu, w nN/µm, h0 µm, lambda_n/lambda_t kPa·s/µm; md_mode, quadrature and
    implicit, limit as for :class:`Plane`."""

    def __init__(self, node, R, w=0.0, h0=0.05, E=math.inf, nu=0.0, lambda_n=0.0,
                 lambda_t=0.0, kappa_min=1e-3, md_mode="geometric", quadrature="exact",
                 implicit=False, kappa_rep=0.0, limit=0.0):
        self.mode = md_mode_code(md_mode)
        self.implicit, self.kappa_rep = bool(implicit), float(kappa_rep)
        self.limit = float(limit or 0.0) if self.mode == MODE_LOCAL else 0.0
        self.quad = quadrature_code(quadrature)
        self.node, self.R = int(node), float(R)
        self.w, self.h0, self.E, self.nu = float(w), float(h0), float(E), float(nu)
        self.lambda_n, self.lambda_t, self.kappa_min = float(lambda_n), float(lambda_t), kappa_min

    def add_contact(self, x, faces, kappa_face, face_E, face_nu, F=None, fric=None,
                    node_area=None, node_normal=None, faces_subset=None):
        """Forces into F (cell nodes and the bead node), friction pair blocks (i, bead) into
        fric. faces must not include faces touching the bead node. Returns (P, 4)."""
        x, faces, kappa_face, face_E, face_nu, cand = _prep(x, faces, kappa_face, face_E,
                                                            face_nu, faces_subset)
        F, node_area, node_normal = _zeros_like_outputs(x.shape[0], F, node_area, node_normal)
        P = cand.shape[0]
        fp = np.empty((3 * P, 2), np.int64)
        fb = np.empty((3 * P, 3, 3))
        out = np.empty((P, 4))
        _bead_kernel(x, faces, cand, kappa_face, face_E, face_nu, self.node, self.R, self.E,
                     self.nu, self.w, self.h0, self.lambda_n, self.lambda_t, self.kappa_min,
                     self.kappa_rep, self.mode, self.quad, _stiffness_step(self, fric), F, node_area,
                     node_normal, fp, fb, out)
        if fric is not None:
            m = np.repeat(out[:, 0] > 0, 3)
            if m.any():
                fric.add_pairs(fp[m], fb[m])
        return out


__all__ = ["Plane", "Plates", "Bead"]
