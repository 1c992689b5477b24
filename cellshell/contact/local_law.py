"""Local contact law (``contact.model: local``): a traction–separation law of the local gap
between two rounded triangles, integrated exactly over their overlap polygon.

Why (the sphere model, :mod:`.maugis_dugdale` about x_C, S1–S6): its Hertz and Dugdale discs
are centred on the spheres' closest point x_C. A triangle at the edge of a flattened contact
has a sphere that continues the free surface, so x_C lies an edge length or more off the
triangles and the discs miss them: the contact front carries no adhesion. Here the pressure
at a point y of the polygon depends on the gap at y, so every pair feels the gap where it is.

Gap. In the pair frame (normal n along the line of the curvature-sphere centres, as in S5–S6)
the gap at a point y of the plane ⊥ n is that of the rounded triangles themselves: the
separation along n of the two flat triangles (affine in y) less each triangle's cap, the
paraboloid of its sphere's curvature through its three vertices (:func:`gap_add_triangle`).
The sum is a radial quadratic g(y) = |y − y*|²/(2R̂) − δ about a centre y* of its own
(:func:`gap_finish`), R̂⁻¹ = Σ 2k ≈ κ_α + κ_β, so the closed forms below apply about y*. Why
not the paraboloid about the line of centres: at the edge of a flattened contact the free
triangles sit at r ≈ R sin θ from their spheres' line of centres, where that paraboloid is
wrong by O(R(1 − cos θ)²). On a meshed sphere the gap is the exact one at the vertices, so
the load converges to the law integrated over the exact sphere gap. Pairs with a triangle nearly edge-on along n
(|n·n_f| < COS_MIN) are skipped: their gap along n is ill-posed.

Forces (:func:`add_face_forces`): each triangle takes its traction along its own normal,
n − ∇z per projected area (the gradient of ∫φ(g)dA for flat triangles; ∇z its slope in the
pair frame). With a traction along n only, a sloping Dugdale zone pulls the free surface
toward the plane instead of pulling the contact line outward. The balance of a tension-γ
membrane in the zone is then γ dφ = σ0 cos φ ds, which gives cos θ = exp(−w/2γ) instead of
Young–Dupré's 1 − w/2γ (61.8° instead of 75.5° at w/γ = 1.5). The forces of a pair do not sum
to zero pair by pair; they balance over the tiling of a contact.

Traction p(g) (> 0 repulsive), kPa:

* repulsion, g < 0: p_r = (Ê/π)·√(−g/R̂_s), the local (Winkler) form whose integral over two
  spheres is Hertz's P = (4/3)Ê√R̂·δ^{3/2} for every δ (S2's load; its radius is √2·a).
  R̂_s = R̂ but for flat triangles, whose curvature is floored at 1/R_max for this stiffness
  only (``contact.R_max``, default the cell radius: a flattened cortex patch is as stiff as a
  patch of the undeformed cell), while their gap is that of the flat triangle;
* adhesion (Dugdale, S3–S4): −σ0·s(g) with σ0 = w/h, s = 1 on 0 ≤ g < h − g_r/2 and a linear
  ramp s = 1 + g/g_r on −g_r ≤ g < 0 (zero below), g_r = RAMP·h. ∫ σ0 s dg = σ0·h = w, so a
  flat contact separated from its equilibrium (g ≈ −g_r, where the ramp balances the
  repulsion) costs w per area. Adhesion stops inside the overlap instead of adding to it, so
  two spheres pull off at DMT's 2πR̂w (the maximum of the adhesive force, reached once the
  ramp is passed, δ ≥ g_r) less the repulsion at that approach: 2πR̂w·(1 − RAMP/2) for rigid
  spheres, which cannot pass it. RAMP = 0.04 keeps that within 2 % and the ramp's stiffness
  σ0/g_r is carried implicitly (:mod:`.pairs`).

The range h is max(h0, h0_edge·ℓ) with ℓ the mean rest edge length of the mesh
(:class:`cellshell.contact.term.CellCellContact`): a Dugdale zone narrower than a fraction of an
edge is not resolved and traps the front on mesh rings (cohesive-zone regularisation;
σ0 = w/h keeps w).

Contact area: the region g < h/2 (g < 0 without adhesion; where the energy density −w(1 − g/h)⁺ of a sloping Dugdale
zone is half spent: the equivalent sharp contact line). Stiffness k = ∂p/∂δ (repulsion and
ramp) is integrated too, for the linearly implicit contact of :mod:`.pairs`.

All fields are radial about the gap field's centre y*, so area integrals reduce to edge integrals of
the cumulative G(r) = ∫_0^r f s ds = R̂·H(g(r)), H(g) = ∫_{−δ}^{g} f dg' (closed forms below),
split where g crosses −g_r, 0, h/2 and h − g_r/2: 8-point Gauss–Legendre on each piece inside
the overlap (g < 0, where the repulsion has its square roots); outside it every G is linear in
r², and its pieces are integrated in closed form.
"""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit
from cellshell.contact.polygon import affine_bary, edge_frame, edge_splits, polygon_min_r2, subtended_angle
from cellshell.contact.quadrature import GL8_W, GL8_X
from cellshell.contact.slots import ABS1, AREA, AREA1, LOAD, P1, STIFF

RAMP = 0.04           # g_r / h: width of the adhesion ramp inside the overlap
MODE_LOCAL = 2        # law code of the kernels (next to maugis_dugdale's MODE_FULL, MODE_GEOMETRIC)
_GX = GL8_X.copy()            # 8-point Gauss–Legendre on [0, 1] on each piece of an edge
_GW = GL8_W.copy()


@njit
def local_traction(g, R, E, sig0, h, g_r):
    """p(g) kPa (> 0 repulsive) at local gap g µm; R = R̂ µm, E = Ê kPa, σ0 kPa, h, g_r µm."""
    p = 0.0
    if g < 0.0:
        p = E / math.pi * math.sqrt(-g / R)
    if g >= h - 0.5 * g_r:
        return p
    if g >= 0.0:
        return p - sig0
    if g >= -g_r:
        return p - sig0 * (1.0 + g / g_r)
    return p


@njit
def _adh_S(g, h, g_r):
    """Antiderivative of the adhesion shape s(g), S(−∞) = 0, S(∞) = h."""
    if g < -g_r:
        return 0.0
    if g < 0.0:
        return (g + g_r) ** 2 / (2.0 * g_r)
    hp = h - 0.5 * g_r
    if g < hp:
        return 0.5 * g_r + g
    return 0.5 * g_r + hp


@njit
def _cumulative(u, delta, R, c, sig0, h, g_r, d15, sd, Sd, out):
    """G(r) for r² = u of the four fields [repulsion, adhesion, area (g < h/2, or g < 0 if
    σ0 = 0), stiffness] into out (4,): G = R̂·∫_{−δ}^{g(r)} f dg' (R̂ = R of the gap).
    Pair constants: c = Ê/(π√R̂_s) of the repulsion, d15 = δ^{3/2}, sd = √δ (δ > 0, else 0),
    Sd = S(−δ) of the adhesion shape."""
    r = _cumulative4(u, delta, R, c, sig0, h, g_r, d15, sd, Sd, 0.5 * h if sig0 > 0.0 else 0.0, sig0 / g_r)
    for k in range(4):
        out[k] = r[k]


@njit
def local_outer_radius(delta, R, h, g_r):
    """Radius beyond which the law is zero: g(r) = h − g_r/2 (0 if there is no such r)."""
    u = 2.0 * R * (delta + h - 0.5 * g_r)
    return math.sqrt(u) if u > 0.0 else 0.0


@njit
def gap_add_triangle(coef, T, z, sign, k, L):
    """Add one rounded triangle's surface to the gap field g(y) = K|y|² + B·y + C,
    coef = [K, B_x, B_y, C] (y µm in the pair plane ⊥ n): sign × its flat triangle (projected
    vertices T (3, 2), heights z (3,) along n, µm; sign +1 for the surface on the +n side, −1
    for the other) less its cap k(ρ² − |y − c|²), zero on the projected circumcircle (c, ρ): with
    k = κ/2 (κ 1/µm its sphere's curvature) the paraboloid of curvature κ through the three
    vertices (:func:`cellshell.contact.pairs.face_sphere_into` caps k so that the cap stays
    below the sphere's). L (3, 3): work array (the affine barycentric maps of T). Returns the
    flat triangle's slope ∇z = (g_x, g_y)."""
    affine_bary(T, L)
    gx = L[0, 1] * z[0] + L[1, 1] * z[1] + L[2, 1] * z[2]
    gy = L[0, 2] * z[0] + L[1, 2] * z[1] + L[2, 2] * z[2]
    coef[3] += sign * (L[0, 0] * z[0] + L[1, 0] * z[1] + L[2, 0] * z[2])
    coef[1] += sign * gx
    coef[2] += sign * gy
    ux, uy = T[1, 0] - T[0, 0], T[1, 1] - T[0, 1]
    vx, vy = T[2, 0] - T[0, 0], T[2, 1] - T[0, 1]
    d = 2.0 * (ux * vy - uy * vx)
    if d != 0.0:
        uu = ux * ux + uy * uy
        vv = vx * vx + vy * vy
        ox = (vy * uu - uy * vv) / d
        oy = (ux * vv - vx * uu) / d
        cx, cy = T[0, 0] + ox, T[0, 1] + oy
        coef[0] += k
        coef[1] -= 2.0 * k * cx
        coef[2] -= 2.0 * k * cy
        coef[3] += k * (cx * cx + cy * cy - ox * ox - oy * oy)
    return gx, gy


@njit
def gap_add_paraboloid(coef, cx, cy, k, z0):
    """Add k|y − c|² + z0 to the gap field coef (a sphere's surface about its apex c, k = 1/(2R),
    or a plane at height z0 with k = 0)."""
    coef[0] += k
    coef[1] -= 2.0 * k * cx
    coef[2] -= 2.0 * k * cy
    coef[3] += k * (cx * cx + cy * cy) + z0


@njit
def gap_finish(coef):
    """The gap field as the law's radial form g = |y − y*|²/(2R̂) − δ: returns (R̂, δ, y*_x, y*_y)
    (K is floored at 1e-6/µm², a nearly flat field)."""
    K = coef[0] if coef[0] > 1e-6 else 1e-6
    yx = -0.5 * coef[1] / K
    yy = -0.5 * coef[2] / K
    return 0.5 / K, K * (yx * yx + yy * yy) - coef[3], yx, yy


@njit
def shift_polygon(P, nP, yx, yy):
    """P[:nP] −= y* (coordinates about the centre of the gap field)."""
    for i in range(nP):
        P[i, 0] -= yx
        P[i, 1] -= yy


@njit
def add_face_forces(F, tri, P, side, n, t1, t2, gx, gy):
    """Forces (nN) of the local law on the vertices tri of one triangle of a pair, into F:
    side·P_s·(n − ∇z), side −1 for the triangle on the −n side (pushed along −n by a repulsive
    p), +1 for the other; P (3,) = ∫pλ_s dA and ∇z = g_x t1 + g_y t2 the slope of the flat
    triangle in the pair frame (from :func:`gap_add_triangle`).
    The traction acts on the triangle along its own normal (n − ∇z per projected area, the
    gradient of ∫φ(g)dA for a flat triangle): its in-plane part is the pull of a sloping
    Dugdale zone on the contact line (w per unit length, Young–Dupré), which a traction along
    n alone loses. The caps (:func:`gap_add_triangle`) enter the gap only. The pair forces
    balance over a tiling of the contact (not pair by pair)."""
    for s in range(3):
        i = tri[s]
        for d in range(3):
            F[i, d] += side * P[s] * (n[d] - gx * t1[d] - gy * t2[d])


COS_MIN = 0.1         # pairs with a triangle closer to edge-on (|n·n_f| below) are skipped
WORK = 64             # length of the caller-owned work array of integrate_local


@njit(inline="always")
def _cumulative4(u, delta, R, c, sig0, h, g_r, d15, sd, Sd, ha, sr):
    """:func:`_cumulative` as a tuple (no array traffic in the quadrature loops), the same
    arithmetic: ha = h/2 (0 if σ0 = 0), sr = σ0/g_r."""
    g = 0.5 * u / R - delta
    rep = 0.0
    stf = 0.0
    if delta > 0.0:
        if g < 0.0:
            q = math.sqrt(-g)
            rep = c * (2.0 / 3.0) * (d15 - q * q * q)
            stf = c * (sd - q)
            lo = -delta if -delta > -g_r else -g_r
            if g > lo:
                stf += sr * (g - lo)
        else:
            rep = c * (2.0 / 3.0) * d15
            stf = c * sd + sr * (delta if delta < g_r else g_r)
    if g < -g_r:
        S = 0.0
    elif g < 0.0:
        S = (g + g_r) ** 2 / (2.0 * g_r)
    else:
        hp = h - 0.5 * g_r
        S = 0.5 * g_r + (g if g < hp else hp)
    adh = -sig0 * (S - Sd)
    ga = g if g < ha else ha
    area = ga + delta if ga + delta > 0.0 else 0.0
    return R * rep, R * adh, R * area, R * stf


@njit
def integrate_local(Q, nQ, delta, R, Rs, E, sig0, h, g_r, T1, T2, res, sign, wk):
    """Integrate the local law about the origin (the gap field's centre) over the convex CCW
    polygon Q[:nQ] (R = R̂ of the gap, Rs of the repulsion, µm); adds sign × the integrals
    into the slots of res (:mod:`.slots`):
    ∫pλ, ∫|p|λ, ∫_{g<h/2} λ for the triangles T1, T2 (3, 2), ∫p, the contact area, ∫∂p/∂δ.

    ∫_Q f dA = Σ_e h_e ∫_e G/r² dl and ∫_Q f y dA = Σ_e ν_e ∫_e G dl (divergence theorem for a
    radial f), ν_e the outward normal and h_e = y·ν_e of edge e. wk: float64 work array of
    length ≥ WORK (no allocation in the pair loops). The twelve moments are kept in registers
    (the hot loop of a contact step)."""
    if nQ < 3:
        return
    ts = wk[20:30]
    # squared radii where the law changes form: g = −g_r, 0, h/2, h − g_r/2
    br = wk[30:34]
    br[0] = 2.0 * R * (delta - g_r)
    br[1] = 2.0 * R * delta
    br[2] = 2.0 * R * (delta + (0.5 * h if sig0 > 0.0 else 0.0))
    br[3] = 2.0 * R * (delta + h - 0.5 * g_r)
    u_out = br[3]
    if u_out <= 0.0 or polygon_min_r2(Q, nQ) >= u_out:
        return          # the whole polygon lies where the law is zero: exactly nothing to add
    c = E / (math.pi * math.sqrt(Rs))
    d15 = delta * math.sqrt(delta) if delta > 0.0 else 0.0
    sd = math.sqrt(delta) if delta > 0.0 else 0.0
    Sd = _adh_S(-delta, h, g_r)
    ha = 0.5 * h if sig0 > 0.0 else 0.0
    sr = sig0 / g_r
    Gc0, Gc1, Gc2, Gc3 = _cumulative4(u_out, delta, R, c, sig0, h, g_r, d15, sd, Sd, ha, sr)
    # outside the overlap (0 ≤ g < h − g_r/2) every G is linear in u = r²: G = A + B·u, with the
    # adhesion's S(g) = g_r/2 + g and the area's R̂(min(g, h/2) + δ) (:func:`_cumulative4`); the
    # repulsion and stiffness are their constants Gc0, Gc3 there. Pieces there are integrated
    # in closed form.
    u0 = br[1] if br[1] > 0.0 else 0.0        # g = 0
    a1 = -sig0 * R * (0.5 * g_r - delta - Sd)
    b1 = -0.5 * sig0
    a2B = R * (ha + delta) if ha + delta > 0.0 else 0.0    # area beyond g = h/2
    # I[f] = (h_e∫G_f/r² dl, ∫ν_x G_f dl, ∫ν_y G_f dl) for f = repulsion, adhesion, area, stiffness
    I00 = I01 = I02 = I10 = I11 = I12 = I20 = I21 = I22 = I30 = I31 = I32 = 0.0
    for e in range(nQ):
        px, py, dx, dy, Le, nux, nuy, he = edge_frame(Q, nQ, e)
        if Le <= 0.0:
            continue
        nt = edge_splits(px, py, dx, dy, br, ts)
        for k in range(nt - 1):
            t0 = ts[k]
            dt = ts[k + 1] - t0
            if dt <= 0.0:
                continue
            tm = t0 + 0.5 * dt
            um = (px + tm * dx) ** 2 + (py + tm * dy) ** 2
            lp = dt * Le
            if um >= u0:
                # outside the overlap every G = A + B·u exactly (above; beyond u_out all four are
                # constant): h_e∫G/u dl = A·Δφ + B·h_e·l, ∫ν G dl = ν(A·l + B·∫u dl)
                if um >= u_out:
                    adh_a, adh_b, area_a, area_b = Gc1, 0.0, Gc2, 0.0
                elif um < br[2]:
                    adh_a, adh_b, area_a, area_b = a1, b1, 0.0, 0.5     # area R̂(g + δ) = u/2
                else:
                    adh_a, adh_b, area_a, area_b = a1, b1, a2B, 0.0
                dphi = subtended_angle(px, py, dx, dy, t0, t0 + dt)
                t1 = t0 + dt
                Ju = Le * ((px * px + py * py) * dt + (px * dx + py * dy) * (t1 * t1 - t0 * t0)
                           + (dx * dx + dy * dy) * (t1 * t1 * t1 - t0 * t0 * t0) / 3.0)
                I00 += Gc0 * dphi
                I01 += nux * Gc0 * lp
                I02 += nuy * Gc0 * lp
                I10 += adh_a * dphi + adh_b * he * lp
                I11 += nux * (adh_a * lp + adh_b * Ju)
                I12 += nuy * (adh_a * lp + adh_b * Ju)
                I20 += area_a * dphi + area_b * he * lp
                I21 += nux * (area_a * lp + area_b * Ju)
                I22 += nuy * (area_a * lp + area_b * Ju)
                I30 += Gc3 * dphi
                I31 += nux * Gc3 * lp
                I32 += nuy * Gc3 * lp
                continue
            for q in range(_GX.shape[0]):
                t = t0 + dt * _GX[q]
                wq = dt * _GW[q] * Le
                yx = px + t * dx
                yy = py + t * dy
                u = yx * yx + yy * yy
                G0, G1, G2, G3 = _cumulative4(u, delta, R, c, sig0, h, g_r, d15, sd, Sd, ha, sr)
                wh = wq * he
                wx = wq * nux
                wy = wq * nuy
                if u > 0.0:
                    I00 += wh * G0 / u
                    I10 += wh * G1 / u
                    I20 += wh * G2 / u
                    I30 += wh * G3 / u
                I01 += wx * G0
                I02 += wy * G0
                I11 += wx * G1
                I12 += wy * G1
                I21 += wx * G2
                I22 += wy * G2
                I31 += wx * G3
                I32 += wy * G3
    L1 = wk[34:43].reshape((3, 3))
    L2 = wk[43:52].reshape((3, 3))
    affine_bary(T1, L1)
    affine_bary(T2, L2)
    for s in range(3):
        for j in range(2):
            L = L1 if j == 0 else L2
            mr = L[s, 0] * I00 + L[s, 1] * I01 + L[s, 2] * I02
            ma = L[s, 0] * I10 + L[s, 1] * I11 + L[s, 2] * I12
            m1 = L[s, 0] * I20 + L[s, 1] * I21 + L[s, 2] * I22
            res[P1 + 3 * j + s] += sign * (mr + ma)
            res[ABS1 + 3 * j + s] += sign * (mr - ma)
            res[AREA1 + 3 * j + s] += sign * m1
    res[LOAD] += sign * (I00 + I10)
    res[AREA] += sign * I20
    res[STIFF] += sign * I30


def local_load(delta, R, E, w, h, ramp=RAMP):
    """Closed-form ∫p dA (nN) of the local law over the whole plane for two spheres
    (R = R̂ µm, E = Ê kPa, w nN/µm, approach δ µm): Hertz's load minus 2πR̂·σ0·∫_{−δ}^{∞} s."""
    g_r = ramp * h
    sig0 = w / h
    out = np.empty(4)
    dp = max(delta, 0.0)
    _cumulative(1e300, delta, R, E / (math.pi * math.sqrt(R)), sig0, h, g_r, dp ** 1.5,
                math.sqrt(dp), _adh_S(-delta, h, g_r), out)
    return 2.0 * math.pi * (out[0] + out[1])


__all__ = ["RAMP", "MODE_LOCAL", "WORK", "COS_MIN", "add_face_forces", "gap_add_triangle", "gap_add_paraboloid",
           "gap_finish", "shift_polygon", "local_traction", "integrate_local", "local_outer_radius", "local_load"]
