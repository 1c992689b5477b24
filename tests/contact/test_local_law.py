"""The local contact law (contact.model = local): its analytic limits and its flat-contact energy.

* Hertz: two meshed spheres without adhesion give (4/3)Ê√R̂·δ^{3/2} within 3 %; the gap of the
  rounded triangles is that of the mesh, so the load converges under refinement to the law
  integrated over the exact sphere–sphere gap (2 % at 642 vertices, 0.3 % at 2562).
* DMT: with adhesion, two spheres in contact (δ ≥ g_r) give Hertz − 2πR̂w (the paraboloid
  limit, within 4 % up to δ/R = 0.06; the exact-gap integral within 1 %), and the largest
  pulling force is DMT's 2πR̂w.
* Flat patch: two parallel triangulated sheets (random relative rotation and shift), pulled
  apart from their equilibrium, cost w per area within 2 % at the edge lengths of the 642,
  2562 and 10242-vertex cells of R = 6 µm, with the range h = max(h0, 0.25·ℓ) the package uses.
"""

import math

import numpy as np
import pytest

from cellshell.contact import cell_contact, cell_contact_forces, find_pairs, triangle_curvature
from cellshell.contact.local_law import RAMP, local_load, local_traction
from cellshell.mesh import icosphere, random_rotation

from . import naive

E, NU = 1.0, 0.3
EH = 1 / (2 * (1 - NU ** 2))


def _spheres(nv, R, delta, seed=1):
    m = icosphere(nv, R)
    xa = m.vertices @ random_rotation(seed).T
    xb = m.vertices @ random_rotation(seed + 1).T + np.array([0, 0, 2 * R - delta])
    x = np.vstack([xa, xb])
    faces = np.vstack([m.faces, m.faces + len(xa)])
    fb = np.repeat(np.array([0, 1], np.int64), len(m.faces))
    return x, faces, fb, len(xa)


def _force_on_b(nv, R, delta, w, h, frame="axis"):
    """Contact forces of two meshed spheres δ apart on z; frame "axis" (the line of their
    centroids, ``contact.frame``'s default) or "spheres" (the triangles' sphere centres)."""
    x, faces, fb, na = _spheres(nv, R, delta)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, h + 2 * abs(delta) + 0.1)
    cen = np.array([x[:na].mean(0), x[na:].mean(0)]) if frame == "axis" else None
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [E, E], [NU, NU], w, h,
                                md_mode="local", kappa_min=1e-3, centroids=cen)
    return F, na, st


def exact_gap_load(R, delta, w, h, Eh):
    """The local law over the exact gap of two spheres of radius R (repulsion radius R/2)."""
    return naive.exact_gap_load(naive.two_spheres_gap(R, delta), 0.999 * R, R / 2, Eh, w, h)


@pytest.mark.parametrize("frame", ["axis", "spheres"])
@pytest.mark.parametrize("nv, tol, net", [(642, 0.02, 0.02), (2562, 0.003, 0.002)])
@pytest.mark.parametrize("delta", [0.01, 0.05, 0.2])
def test_hertz_between_meshed_spheres(nv, tol, net, delta, frame):
    """... and the pair forces balance over the tiling: each triangle takes its traction along
    its own normal, so the net force (the tiling's error) falls with the mesh."""
    R = 6.0
    F, na, st = _force_on_b(nv, R, delta, 0.0, 0.05, frame)
    ref = 4 / 3 * EH * math.sqrt(R / 2) * delta ** 1.5
    assert F[na:, 2].sum() == pytest.approx(ref, rel=0.03)       # the bound
    assert F[na:, 2].sum() == pytest.approx(exact_gap_load(R, delta, 0.0, 0.05, EH), rel=tol)
    assert np.abs(F.sum(0)).max() < net * np.abs(F).sum()


@pytest.mark.parametrize("frame", ["axis", "spheres"])
@pytest.mark.parametrize("delta", [0.02, 0.1, 0.3])
def test_dmt_load_between_meshed_spheres(delta, frame):
    R, w, h = 5.0, 0.3, 0.05
    F, na, st = _force_on_b(642, R, delta, w, h, frame)
    Rh = R / 2
    ref = 4 / 3 * EH * math.sqrt(Rh) * delta ** 1.5 - 2 * math.pi * Rh * w
    assert F[na:, 2].sum() == pytest.approx(ref, rel=0.04)
    assert F[na:, 2].sum() == pytest.approx(exact_gap_load(R, delta, w, h, EH), rel=0.01)
    assert local_load(delta, Rh, EH, w, h) == pytest.approx(ref, rel=1e-12)
    # the net force and torque of the pair forces are small (they balance over the tiling)
    x, faces, fb, _ = _spheres(642, R, delta)
    assert np.abs(F.sum(0)).max() < 0.01 * np.abs(F).sum()
    torque = np.cross(x, F).sum(0)
    assert np.abs(torque).max() < 0.01 * np.abs(F).sum() * R


def test_sphere_pull_off_is_dmt_from_soft_to_rigid():
    """The largest pull over the approach (force control) is DMT's 2πR̂w within 2 % for any
    stiffness: 2πR̂w·(1 − RAMP/2) in the rigid limit, 2πR̂w less Hertz at δ = g_r when soft."""
    Rh, w, h = 2.5, 0.3, 0.05
    for Eh in (0.5, 50.0, 5e4, 5e8):
        d = np.linspace(-h, 0.5, 20001)
        P = np.array([local_load(di, Rh, Eh, w, h) for di in d])
        F_dmt = 2 * math.pi * Rh * w
        assert F_dmt * (1 - RAMP / 2 - 1e-3) <= -P.min() <= F_dmt * (1 + 1e-9), Eh
    assert -P.min() == pytest.approx(2 * math.pi * Rh * w * (1 - RAMP / 2), rel=1e-3)


def test_traction_law_stores_w_and_is_continuous():
    R, Eh, w, h = 3.0, 56.0, 0.5, 0.1
    sig0, g_r = w / h, RAMP * h
    g = np.linspace(-g_r, h, 200001)
    pa = np.array([local_traction(gi, 1e30, Eh, sig0, h, g_r) for gi in g])   # adhesion only
    assert -np.trapezoid(pa, g) == pytest.approx(w, rel=1e-4)
    # continuous across g = 0 and g = −g_r (the jump is at the range's end only)
    for g0 in (0.0, -g_r):
        lo, hi = (local_traction(g0 + s, R, Eh, sig0, h, g_r) for s in (-1e-14, 1e-14))
        assert abs(lo - hi) < 1e-4 * sig0     # the repulsion starts like √(−g)


def test_stiffness_is_the_derivative_of_the_load():
    """∫∂p/∂δ (the implicit contact stiffness) against a centred difference of the load: equal
    without adhesion. With adhesion the stiffness leaves out the negative part, the traction σ0
    switching on along the outer circle g = h − g_r/2 as δ grows: σ0 times the rate of the
    adhesive area, 2πR̂ for paraboloids and a few % less on the exact sphere gap."""
    R, w, h = 5.0, 0.3, 0.05
    Rh, sig0 = R / 2, w / h
    e = 1e-7
    for ww in (0.0, w):
        for delta in (0.0007, 0.03, 0.2):
            k = sum(_stiff(642, R, delta, ww, h))
            dP = (_force_on_b(642, R, delta + e, ww, h)[2].total_load
                  - _force_on_b(642, R, delta - e, ww, h)[2].total_load) / (2 * e)
            if ww == 0.0:
                assert k == pytest.approx(dP, rel=1e-5), delta
            else:
                assert 0.95 <= (k - dP) / (2 * math.pi * Rh * sig0) <= 1.0, delta


def _stiff(nv, R, delta, w, h):
    """Per-pair normal stiffness, read back from the friction blocks (dt = 1, no friction)."""
    from cellshell.solver.friction import FrictionBuilder

    x, faces, fb, na = _spheres(nv, R, delta)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, h + 2 * abs(delta) + 0.1)
    fr = FrictionBuilder(len(x))
    cell_contact(x, faces, fb, kap, pairs, [E, E], [NU, NU], w, h, fric=fr, md_mode="local",
                 kappa_min=1e-3, dt_stiff=1.0)
    # all pairs share the line of centres (z); the 9 blocks of a pair carry weights summing to 1
    return [b[:, 2, 2].sum() for b in fr._blocks]


# ---------------------------------------------------------------- flat patch

def flat_sheet(ell, L, up, rot=0.0, shift=(0.0, 0.0)):
    """Equilateral triangulation of edge ell of the square [−L/2, L/2]² in the plane z = 0,
    rotated by rot about z and shifted; faces counter-clockwise seen from +z if up."""
    h = ell * math.sqrt(3) / 2
    ni, nj = int(L / ell) + 1, int(L / h) + 1
    P = np.array([((i + 0.5 * (j % 2)) * ell - L / 2, j * h - L / 2) for j in range(nj) for i in range(ni)])
    F = []
    for j in range(nj - 1):
        for i in range(ni - 1):
            a, b, c, d = j * ni + i, j * ni + i + 1, (j + 1) * ni + i, (j + 1) * ni + i + 1
            F += [[a, b, c], [b, d, c]] if j % 2 == 0 else [[a, b, d], [a, d, c]]
    cr, sr = math.cos(rot), math.sin(rot)
    P = P @ np.array([[cr, sr], [-sr, cr]]) + np.asarray(shift)
    F = np.array(F, np.int64)
    return np.c_[P, np.zeros(len(P))], (F if up else F[:, ::-1].copy())


SHEET_AXIS = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])   # "centroids" of sheets A below B: the frame +z


def work_of_separation(ell, seed, w=0.5, h=0.05, E_cc=100.0, R_max=6.0, n=240, frame="axis"):
    """W/(w·area): sheet A (4 × 4 µm, facing +z) under a larger sheet B (facing −z) pulled from
    the equilibrium separation to beyond the range; also returns the equilibrium separation.
    frame "axis": pair frames along +z (open sheets have no meaningful centroids)."""
    rng = np.random.default_rng(seed)
    xa, fa = flat_sheet(ell, 4.0, True)
    xb, fb = flat_sheet(ell, 4.0 + 6 * ell, False, rng.uniform(0, 2 * np.pi), rng.uniform(-ell, ell, 2))
    A = 0.5 * np.linalg.norm(np.cross(xa[fa[:, 1]] - xa[fa[:, 0]], xa[fa[:, 2]] - xa[fa[:, 0]]), axis=1).sum()
    faces = np.vstack([fa, fb + len(xa)])
    body = np.repeat(np.array([0, 1], np.int64), [len(fa), len(fb)])
    s = np.linspace(-0.3 * h - 0.03, 1.05 * h + 0.01, n)
    Fz = np.empty(n)
    for k, sk in enumerate(s):
        x = np.vstack([xa, xb + np.array([0, 0, sk])])
        kap = triangle_curvature(x, faces)
        F = np.zeros_like(x)
        cell_contact(x, faces, body, kap, find_pairs(x, faces, body, h + 0.1), [E_cc, E_cc],
                     [1 / 3, 1 / 3], w, h, F=F, kappa_min=1e-3, kappa_rep=1 / R_max, md_mode="local",
                     centroids=SHEET_AXIS if frame == "axis" else None)
        Fz[k] = F[: len(xa), 2].sum()              # > 0: A pulled towards B
    k = np.nonzero((Fz[:-1] <= 0) & (Fz[1:] > 0))[0][-1]
    s_eq = s[k] - Fz[k] * (s[k + 1] - s[k]) / (Fz[k + 1] - Fz[k])
    m = s > s_eq
    return np.trapezoid(np.r_[0.0, Fz[m]], np.r_[s_eq, s[m]]) / (A * w), s_eq


@pytest.mark.parametrize("ell", [0.9, 0.45, pytest.param(0.23, marks=pytest.mark.slow)])
@pytest.mark.parametrize("frame", ["axis", "spheres"])
def test_flat_patch_work_of_separation_is_w(ell, frame):
    h = max(0.05, 0.25 * ell)
    for seed in range(2):
        W, s_eq = work_of_separation(ell, seed, h=h, frame=frame)
        assert W == pytest.approx(1.0, abs=0.02), (ell, seed, s_eq)
        assert abs(s_eq) < 0.5 * h                  # the sheets barely interpenetrate



def _term_and_reference(x, cells, cfg, margin):
    """Forces of the CellCellContact term at x, and of the same law over pairs within margin µm."""
    from cellshell.contact.term import CellCellContact, remove_rigid_residual

    term = CellCellContact.from_config(cells, cfg.contact)
    F = np.zeros_like(x)
    term.add(x, F, None, 0.0)
    kap = triangle_curvature(x, term.faces, limit=term.limit)
    pairs = find_pairs(x, term.faces, term.face_body, margin)
    Fm, _ = cell_contact_forces(x, term.faces, term.face_body, kap, pairs, term.E_body, term.nu_body,
                                term.w, term.h, md_mode="local", kappa_min=term.kappa_min,
                                kappa_rep=term.kappa_rep, centroids=term.centroids(x))
    remove_rigid_residual(x, Fm)              # as the term does
    return term, kap, F, Fm


def test_term_search_reaches_the_caps_of_the_rounded_triangles():
    """The rounded triangles reach b (their cap height) beyond the flat ones, so the term
    searches within h + 2·b_max: two coarse cells (R = 20 µm, 642 vertices: b ≈ 0.075 µm)
    whose spheres are h − 0.07 µm apart (inside the Dugdale zone, which ends at h − g_r/2) get the forces of a search within h + 1 µm, which a
    search within h + GUARD misses."""
    from cellshell.config import load_config
    from cellshell.contact.pairs import cap_height_max
    from cellshell.model import make_cell

    cfg = load_config("configs/adhere_quick.yaml", ["cell.R=20", "contact.w=0.4"])
    a, b = make_cell(cfg, 0), make_cell(cfg, 642)
    R = cfg.cell.R
    from scipy.spatial.transform import Rotation

    def face_towards(mesh, f, d):          # rotate mesh so that face f's centroid points along d
        c = mesh.vertices[mesh.faces[f]].mean(0)
        return Rotation.align_vectors([d], [c])[0].as_matrix()

    # a face centred on the axis on each cell: their vertices sit r²/(2R) behind the caps' tops
    x = np.vstack([a.ref.vertices @ face_towards(a.ref, 0, [1, 0, 0]).T,
                   b.ref.vertices @ face_towards(b.ref, 3, [-1, 0, 0]).T])
    h = _term_and_reference(x, [a, b], cfg, 0.0)[0].h
    x[642:, 0] += 2 * R + h - 0.07
    term, kap, F, ref = _term_and_reference(x, [a, b], cfg, h + 1.0)
    b_max = cap_height_max(x, term.faces, kap, term.kappa_min)
    assert 2 * b_max > 0.1 and 2 * b_max < 1.0
    scale = np.abs(ref).max()
    assert scale > 0
    np.testing.assert_allclose(F, ref, atol=1e-12 * scale)
    pairs = find_pairs(x, term.faces, term.face_body, h + term.GUARD)
    near, _ = cell_contact_forces(x, term.faces, term.face_body, kap, pairs, term.E_body, term.nu_body,
                                  term.w, h, md_mode="local", kappa_min=term.kappa_min,
                                  kappa_rep=term.kappa_rep, centroids=term.centroids(x))
    assert np.abs(near - ref).max() > 1e-3 * scale


def test_pairs_beyond_reach_carry_no_force():
    """The gap is that of the rounded triangles, so pairs beyond the range carry no force
    whatever their spheres do: on two rough, flattened cells pressed together the forces are the
    same for a search within h + 2·b_max and within 3 µm (with the paraboloid about the line of
    centres, the 3 µm search changed one node's force by 9.7 nN)."""
    from cellshell.config import load_config
    from cellshell.model import make_cell

    cfg = load_config("configs/adhere_quick.yaml", ["contact.w=0.4"])
    a, b = make_cell(cfg, 0), make_cell(cfg, 642)
    rng = np.random.default_rng(3)
    R = cfg.cell.R
    xs = []
    for k, c in enumerate((a, b)):
        v = c.ref.vertices @ random_rotation(7 + k).T
        v *= (1 + 0.03 * rng.standard_normal(len(v)))[:, None]      # rough surfaces: kinks
        v[:, 0] *= 0.7                                                 # flattened towards x
        xs.append(v + np.array([(2 * k - 1) * (0.7 * R - 0.1), 0, 0]))
    x = np.vstack(xs)
    term, kap, F, ref = _term_and_reference(x, [a, b], cfg, 3.0)
    scale = np.abs(ref).max()
    assert 0.1 < scale < 10.0        # < 10 nN: a pair nearly edge-on along n (COS_MIN) gave 9.6e3
    np.testing.assert_allclose(F, ref, atol=1e-12 * scale)


def test_term_removes_the_rigid_residual_of_the_contact_forces():
    """The local law's pair forces balance over the tiling of a contact, not pair by pair; the
    term removes their residual net force and torque (internal forces must not move or spin a
    doublet) and leaves a balanced force field unchanged."""
    from cellshell.contact.term import remove_rigid_residual

    rng = np.random.default_rng(5)
    x = rng.normal(size=(200, 3))
    F = rng.normal(size=(200, 3))
    F[::3] = 0.0                                    # nodes without contact force stay without
    G = F.copy()
    remove_rigid_residual(x, G)
    assert np.abs(G.sum(0)).max() < 1e-12 * np.abs(G).sum()
    assert np.abs(np.cross(x, G).sum(0)).max() < 1e-12 * np.abs(G).sum()
    assert (G[::3] == 0.0).all()
    H = G.copy()
    remove_rigid_residual(x, H)
    np.testing.assert_allclose(H, G, atol=1e-12 * np.abs(G).max())


# ---------------------------------------------------------------- the pull of a sloping zone

def wedge_sheet(ell, beta, g0, L=8.0):
    """Sheet A (facing −z) at height g0 for x ≤ 0, rising at angle beta beyond the kink line
    x = 0; returns its nodes, faces and y-extent (µm)."""
    xa, fa = flat_sheet(ell, L, False)
    xa[:, 2] = g0 + np.maximum(xa[:, 0], 0.0) * math.tan(beta)
    hrow = ell * math.sqrt(3) / 2
    return xa, fa, int(L / hrow) * hrow


def wedge_line_force(w, h, g0, Y):
    """In-plane force (nN) of a Dugdale zone on its contact line: −∫p∇g dA = Y·∫p dg from g0
    through the plateau p = −σ0 to its end h − g_r/2 (the w per length of Young–Dupré, less
    the part of the plateau below g0)."""
    return w / h * (h - RAMP * h / 2 - g0) * Y


@pytest.mark.parametrize("ell", [0.3, 0.6])
def test_sloping_zone_pulls_the_contact_line_with_its_line_force(ell):
    """A wedge (sheet A at g0 inside the Dugdale plateau, tilted by β beyond a kink line) over a
    flat sheet B: the traction along each triangle's normal gives the pair forces an in-plane
    sum −∫p∇g dA, the zone's line force, for every edge length; along the pair axis alone it
    would be zero. The pair frame (the curvature spheres' line of centres) tilts by β/2 over
    the slope, which costs a factor ≈ cos(β/2)."""
    w, h, g0 = 0.5, 0.4, 0.05
    rng = np.random.default_rng(1)
    xb, fb = flat_sheet(ell, 8.0 + 6 * ell, True, rng.uniform(0, 2 * np.pi), rng.uniform(-ell, ell, 2))
    for beta, tol in ((math.radians(10), 0.01), (math.radians(20), 0.02)):
        xa, fa, Y = wedge_sheet(ell, beta, g0)
        x = np.vstack([xa, xb])
        faces = np.vstack([fa, fb + len(xa)])
        body = np.repeat(np.array([0, 1], np.int64), [len(fa), len(fb)])
        F = np.zeros_like(x)
        cell_contact(x, faces, body, triangle_curvature(x, faces), find_pairs(x, faces, body, h + 0.1),
                     [100.0, 100.0], [1 / 3, 1 / 3], w, h, F=F, kappa_min=1e-3, kappa_rep=1 / 6, md_mode="local")
        ref = wedge_line_force(w, h, g0, Y)
        assert F[:, 0].sum() == pytest.approx(ref, rel=tol), math.degrees(beta)
        assert abs(F[:, 1].sum()) < 3e-3 * ref       # the kink cuts the rows unevenly


def peel_line_force_on_A(ell, beta, frame, w=0.5, h=0.4, g0=0.05, L=8.0):
    """In-plane force on sheet A of a symmetric peel, over its reference: A (facing −z) at g0/2
    and B (facing +z, another lattice) at −g0/2 for x ≤ 0, both rising away from each other at
    angle β beyond x = 0, the geometry of a doublet's contact line. The zone (g < h − g_r/2)
    raises A by (h − g_r/2 − g0)/2, so its traction along A's normals pulls A's line with half
    of :func:`wedge_line_force`."""
    rng = np.random.default_rng(1)
    tb = math.tan(beta)
    xa, fa = flat_sheet(ell, L, False)
    xa[:, 2] = g0 / 2 + np.maximum(xa[:, 0], 0.0) * tb
    xb, fb = flat_sheet(ell, L + 6 * ell, True, rng.uniform(0, 2 * np.pi), rng.uniform(-ell, ell, 2))
    xb[:, 2] = -g0 / 2 - np.maximum(xb[:, 0], 0.0) * tb
    hrow = ell * math.sqrt(3) / 2
    Y = int(L / hrow) * hrow
    x = np.vstack([xa, xb])
    faces = np.vstack([fa, fb + len(xa)])
    body = np.repeat(np.array([0, 1], np.int64), [len(fa), len(fb)])
    F = np.zeros_like(x)
    cen = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]) if frame == "axis" else None   # A above B
    cell_contact(x, faces, body, triangle_curvature(x, faces), find_pairs(x, faces, body, h + 0.5),
                 [100.0, 100.0], [1 / 3, 1 / 3], w, h, F=F, kappa_min=1e-3, kappa_rep=1 / 6, md_mode="local",
                 centroids=cen)
    return F[: len(xa), 0].sum() / (0.5 * wedge_line_force(w, h, g0, Y))


@pytest.mark.parametrize("ell, betas", [(0.3, (10, 20, 30)), (0.6, (10, 20))])
def test_a_symmetric_peel_pulls_its_contact_line_with_young_dupre_force(ell, betas):
    """Two sheets leaving a flat contact symmetrically, as at a doublet's contact line: in the
    axis frame the zone's in-plane pull on each sheet is its line force within 3 %. In the
    curvature spheres' frames the two kink triangles' centres tilt each pair's frame, the
    projections of a triangle's pairs no longer tile it, and the pull was 0.77–0.80 of it at
    20–30° (ℓ = 0.3 µm; docs/validation.md: the cause of the receding steep contacts)."""
    for deg in betas:
        assert peel_line_force_on_A(ell, math.radians(deg), "axis") == pytest.approx(1.0, abs=0.03), deg


@pytest.mark.parametrize("R", [3.0, 5e5])                 # a curved and a flat (floored) gap field
@pytest.mark.parametrize("delta, g_lo, g_hi, in_area", [(0.1, 0.02, 0.2, True), (-0.05, 0.06, 0.2, True),
                                                       (0.1, 0.25, 0.4, False)])
def test_outside_the_overlap_the_integrals_are_exact(R, delta, g_lo, g_hi, in_area):
    """Where 0 ≤ g < h − g_r/2 the traction is the Dugdale −σ0 and the area density 1 (g < h/2)
    or 0: over a triangle wholly there ∫p dA = −σ0|T|, ∫pλ_s dA = −σ0|T|/3 and the area |T| or 0,
    to rounding (the closed form of those pieces in integrate_local). Rounding: the edge integrals
    of a triangle r ≈ 10³ µm from the centre of a flat gap field cancel to ~eps·r²/|T| ≈ 1e-8."""
    from cellshell.contact.local_law import WORK, integrate_local
    from cellshell.contact.slots import AREA, AREA1, LOAD, N_RES, P1

    h, w = 0.45, 0.2
    g_r, sig0 = RAMP * h, w / h
    # a triangle between the radii where g = g_lo and g = g_hi (g = r²/2R − δ)
    r_lo, r_hi = math.sqrt(2 * R * (delta + g_lo)), math.sqrt(2 * R * (delta + g_hi))
    s = min(0.3 * (r_hi - r_lo), 0.5)
    c = np.array([r_lo + 0.5 * (r_hi - r_lo), 0.0])
    T = c + s * np.array([[-0.5, -0.4], [0.4, -0.3], [0.0, 0.5]])
    assert np.all(np.hypot(*T.T) > r_lo) and np.all(np.hypot(*T.T) < r_hi)
    e1, e2 = T[1] - T[0], T[2] - T[0]
    area = 0.5 * abs(e1[0] * e2[1] - e1[1] * e2[0])
    Q = np.zeros((8, 2))
    Q[:3] = T
    res = np.zeros(N_RES)
    integrate_local(Q, 3, delta, R, R, 10.0, sig0, h, g_r, T.copy(), T.copy(), res, 1.0, np.zeros(WORK))
    tol = 1e-14 * (1.0 + np.hypot(*T.T).max() ** 2 / area)
    assert res[LOAD] == pytest.approx(-sig0 * area, rel=tol)
    np.testing.assert_allclose(res[P1:P1 + 3], -sig0 * area / 3, rtol=tol)
    assert res[AREA] == pytest.approx(area if in_area else 0.0, rel=tol, abs=tol * area)
    np.testing.assert_allclose(res[AREA1:AREA1 + 3], area / 3 if in_area else 0.0, rtol=tol, atol=tol * area)
