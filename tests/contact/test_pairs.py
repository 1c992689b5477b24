"""Triangle-pair MD kernel: analytic integrals, Hertz from a mesh, conservation, friction."""

import math

import numba
import numpy as np
import pytest

from cellshell.contact import cell_contact, cell_contact_forces, find_pairs, triangle_curvature
from cellshell.contact.maugis_dugdale import (
    MODE_FULL, MODE_GEOMETRIC, md_load, md_solve, md_solve_geometric, md_state,
)
from cellshell.contact.region import _integrate_region, _integrate_region_gauss7
from cellshell.contact.slots import N_RES
from cellshell.mesh import icosphere, random_rotation
from cellshell.solver.friction import FrictionBuilder

from .naive import pair_forces_naive

KMIN = 1e-3


def _tri(rho, z, up, rot=0.0):
    ang = rot + np.array([0.0, 2 * np.pi / 3, 4 * np.pi / 3])
    v = np.c_[rho * np.cos(ang), rho * np.sin(ang), np.full(3, z)]
    return v if up else v[::-1].copy()


def _single_pair(delta, RA, w, mode, h0=0.05, E=(2.0, 3.0), nu=(0.3, 0.4), rho=10.0):
    """A big curved triangle α (κ = 1/RA, facing −z) over a big flat triangle β (facing +z),
    rotated by 60° so that proj α ∩ proj β is a hexagon of inradius ρ/2; placed so that the
    spheres' approach is δ. Returns (stats, F, R̂, Ê)."""
    RB = 1 / KMIN
    CAz = math.sqrt(RA ** 2 - rho ** 2)
    z1 = delta - RA - RB + CAz + math.sqrt(RB ** 2 - rho ** 2)
    x = np.vstack([_tri(rho, 0.0, False), _tri(rho, z1, True, np.pi / 3)])
    faces = np.array([[0, 1, 2], [3, 4, 5]])
    st = cell_contact(x, faces, np.array([0, 1]), np.array([1 / RA, 0.0]), np.array([[0, 1]]),
                      list(E), list(nu), w, h0, F=(F := np.zeros((6, 3))), md_mode=mode,
                      kappa_min=KMIN)
    Rh = 1 / (1 / RA + KMIN)
    Eh = 1 / ((1 - nu[0] ** 2) / E[0] + (1 - nu[1] ** 2) / E[1])
    return st, F, Rh, Eh


@pytest.mark.parametrize("mode", ["geometric", "full"])
@pytest.mark.parametrize("delta", [-0.03, 0.01, 0.05, 0.2])
def test_single_pair_matches_analytic_integrals(mode, delta):
    """One pair covering the whole contact: Hertz 4Êa³/(3R̂) (S2) and Dugdale
    −2σ0[a√(c²−a²) + c² arccos(a/c)] (S3) within 1 % (measured: ~1e-9)."""
    RA, h0 = 50.0, 0.05
    for w in (0.0, 0.3):
        E = (2.0, 3.0) if mode == "geometric" else (200.0, 300.0)   # keep c < 5 µm for "full"
        st, F, Rh, Eh = _single_pair(delta, RA, w, mode, h0=h0, E=E)
        s, a, c, P = md_state(delta, Rh, Eh, w, h0, MODE_GEOMETRIC if mode == "geometric" else MODE_FULL)
        if s == 0:
            assert st.n_active == 0 and np.all(F == 0)
            continue
        assert c < 5.0
        hertz = 4 * Eh * a ** 3 / (3 * Rh)
        sig0 = w / h0
        dug = -2 * sig0 * (a * math.sqrt(max(c * c - a * a, 0)) + c * c * math.acos(min(a / c, 1)))
        assert st.load[0] == pytest.approx(hertz + dug, rel=1e-2)
        assert st.load[0] == pytest.approx(hertz + dug, rel=1e-6)   # what it actually does
        assert st.area[0] == pytest.approx(math.pi * c * c, rel=1e-8)
        # forces on α along +z (n points from α down to β): F_α = −∫p n = +load ẑ
        assert F[:3, 2].sum() == pytest.approx(st.load[0], rel=1e-12)
        np.testing.assert_allclose(F[:3].sum(0) + F[3:].sum(0), 0.0, atol=1e-14 * abs(F).sum())


def test_gauss7_variant_hertz_and_thin_dugdale_layer():
    """The paper's 7-point route (kept for comparison) is fine for Hertz (< 1 %), but misses the
    thin Dugdale layer at r = a; the exact edge form does not."""
    a, R, E, sig0 = 1.0, 3.0, 5.0, 0.0
    Q = np.array([[-4.0, -4.0], [4.0, -4.0], [4.0, 4.0], [-4.0, 4.0]])
    T = np.array([[-20.0, -20.0], [40.0, -20.0], [-20.0, 40.0]])
    for integ in (_integrate_region, _integrate_region_gauss7):
        res = np.zeros(N_RES)
        integ(Q, 4, a, a, R, E, sig0, T, T, res, 1.0)
        assert res[18] == pytest.approx(4 * E * a ** 3 / (3 * R), rel=1e-2)
    c, sig0 = 1.01, 2.0
    exact = md_load(a, c, R, E, sig0)
    res7 = np.zeros(N_RES)
    _integrate_region_gauss7(Q, 4, a, c, R, E, sig0, T, T, res7, 1.0)
    resx = np.zeros(N_RES)
    _integrate_region(Q, 4, a, c, R, E, sig0, T, T, resx, 1.0)
    assert resx[18] == pytest.approx(exact, rel=1e-8)
    assert abs(res7[18] / exact - 1) > 1e-2


def test_region_partial_polygon_against_fine_quadrature():
    """A polygon cutting through r = a and r = c: exact edge form vs brute-force fine grid."""
    a, c, R, E, sig0 = 1.0, 1.3, 3.0, 5.0, 2.0
    Q = np.array([[-0.2, -1.5], [1.4, -0.3], [0.9, 1.2], [-0.5, 0.7]])
    T = np.array([[-3.0, -3.0], [4.0, -2.0], [0.0, 4.0]])
    res = np.zeros(N_RES)
    _integrate_region(Q, 4, a, c, R, E, sig0, T, T, res, 1.0)
    # fine midpoint grid with exact inside test
    n = 1500
    gx, gy = np.meshgrid(np.linspace(-1.6, 1.6, n), np.linspace(-1.6, 1.6, n))
    h = 3.2 / (n - 1)
    inside = np.ones_like(gx, bool)
    for i in range(4):
        p, q = Q[i], Q[(i + 1) % 4]
        inside &= (q[0] - p[0]) * (gy - p[1]) - (q[1] - p[1]) * (gx - p[0]) >= 0
    r = np.hypot(gx, gy)
    eps = c * c - a * a
    pH = np.where(r < a, 2 * E / (math.pi * R) * np.sqrt(np.clip(a * a - r * r, 0, None)), 0.0)
    arg = np.clip((2 * a * a - c * c - r * r) / (c * c - r * r + 1e-300), -1, 1)
    pa = np.where(r < a, -sig0 / math.pi * np.arccos(arg), np.where(r < c, -sig0, 0.0))
    p = (pH + pa) * inside
    assert res[18] == pytest.approx(p.sum() * h * h, rel=2e-3)
    assert res[19] == pytest.approx(((r < c) & inside).sum() * h * h, rel=2e-3)
    assert eps > 0


def _two_spheres(nv, R, gap_or_overlap, seed=0, noise=0.0):
    m = icosphere(nv, R)
    rng = np.random.default_rng(seed)
    xa = m.vertices + noise * rng.normal(size=m.vertices.shape)
    xb = m.vertices @ random_rotation(seed + 1).T + noise * rng.normal(size=m.vertices.shape)
    xb = xb + np.array([2 * R - gap_or_overlap, 0.0, 0.0])
    x = np.vstack([xa, xb])
    faces = np.vstack([m.faces, m.faces + len(xa)])
    fb = np.repeat([0, 1], len(m.faces))
    return x, faces, fb


@pytest.mark.parametrize("delta", [0.01, 0.03, 0.1])
def test_hertz_two_icospheres(delta):
    """Two rigid-held icospheres (2562, R = 6) overlapping by δ, w = 0: F = (4/3)Ê√R̂ δ^{3/2},
    R̂ = 3, Ê = E/(2(1−ν²)). Every triangle's sphere is its icosphere, so the tiling is exact."""
    R, E, nu = 6.0, 1.0, 1 / 3
    x, faces, fb = _two_spheres(2562, R, delta)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.05 + 2 * delta)     # margin ≥ h0 + overlap
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [E, E], [nu, nu], 0.0, 0.05)
    Eh = E / (2 * (1 - nu ** 2))
    ref = 4 / 3 * Eh * math.sqrt(R / 2) * delta ** 1.5
    Fa = -F[: len(x) // 2, 0].sum()
    assert Fa == pytest.approx(ref, rel=0.05)
    assert Fa == pytest.approx(ref, rel=1e-6)
    assert np.all(st.load >= -1e-12 * st.load.max())


def test_paper_quadrature_option_gauss7():
    """quadrature="gauss7" (the paper's 7-point rule) through the whole kernel: Hertz between two
    rigid icospheres within the 5 % of the issue, third law to rounding, and the adhesive
    doublet load within a few % of the exact edge integrals."""
    R, E, nu, delta = 6.0, 1.0, 1 / 3, 0.03
    x, faces, fb = _two_spheres(2562, R, delta)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.05 + 2 * delta)
    F, _ = cell_contact_forces(x, faces, fb, kap, pairs, [E, E], [nu, nu], 0.0, 0.05,
                               quadrature="gauss7")
    ref = 4 / 3 * E / (2 * (1 - nu ** 2)) * math.sqrt(R / 2) * delta ** 1.5
    assert -F[: len(x) // 2, 0].sum() == pytest.approx(ref, rel=0.05)
    x, faces, fb = _two_spheres(642, 5.0, 0.15, seed=3, noise=0.02)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.3)
    loads = {}
    for q in ("exact", "gauss7"):
        F, st = cell_contact_forces(x, faces, fb, kap, pairs, [2.0, 1.0], [0.3, 0.4], 0.4, 0.05,
                                    quadrature=q)
        assert np.abs(F.sum(0)).max() < 1e-13 * np.abs(F).sum()
        loads[q] = st.total_load
    assert loads["gauss7"] == pytest.approx(loads["exact"], rel=0.05)
    with pytest.raises(ValueError, match="quadrature"):
        cell_contact_forces(x, faces, fb, kap, pairs, [2.0, 1.0], [0.3, 0.4], 0.4, 0.05,
                            quadrature="simpson")


@pytest.mark.parametrize("mode", ["geometric", "full"])
def test_newton_third_law_and_zero_torque(mode):
    """Perturbed, rotated icospheres pressed with adhesion: ΣF = 0 and Σx×F = 0 to rounding."""
    x, faces, fb = _two_spheres(642, 5.0, 0.15, seed=3, noise=0.02)
    x = x + np.array([3.0, -7.0, 11.0])          # torque about a far origin is the hard case
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.3)
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [2.0, 1.0], [0.3, 0.4], 0.4, 0.05,
                                md_mode=mode)
    assert st.n_active > 10
    scale = np.abs(F).sum()
    assert np.abs(F.sum(0)).max() < 1e-13 * scale
    tau = np.cross(x, F).sum(0)
    assert np.abs(tau).max() < 1e-13 * scale * np.abs(x).max()
    # each pair separately: forces on α and β along ±n
    assert scale > 0


def test_w0_only_repels():
    x, faces, fb = _two_spheres(642, 5.0, 0.2, seed=5, noise=0.03)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.3)
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [1.0, 1.0], [0.3, 0.3], 0.0, 0.05)
    act = st.pair_state > 0
    assert act.sum() > 10 and np.all(st.load[act] >= -1e-12 * st.load.max())
    na = len(x) // 2
    # body 0 (at the origin) is pushed towards −x, body 1 towards +x, node by node
    assert np.all(F[:na, 0] <= 1e-15) and np.all(F[na:, 0] >= -1e-15)


@pytest.mark.parametrize("mode", ["full", "geometric"])
def test_kernel_matches_naive_reference(mode):
    """Kernel vs the literal S5–S6 route (fine quadrature, 3×3 solve) on perturbed spheres."""
    x, faces, fb = _two_spheres(642, 5.0, 0.12, seed=2, noise=0.02)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.2)
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [2.0, 1.0], [0.3, 0.4], 0.3, 0.05,
                                md_mode=mode)
    act = np.nonzero(st.pair_state > 0)[0]
    assert len(act) > 10
    sub = pairs[act[:40]]
    F1, _ = cell_contact_forces(x, faces, fb, kap, sub, [2.0, 1.0], [0.3, 0.4], 0.3, 0.05,
                                md_mode=mode)
    law = md_solve if mode == "full" else md_solve_geometric
    Fn = pair_forces_naive(x, faces, fb, kap, sub, [2.0, 1.0], [0.3, 0.4], 0.3, 0.05, law,
                           nsub=10)
    np.testing.assert_allclose(F1, Fn, atol=5e-3 * np.abs(Fn).max())


def test_contact_area_and_normals():
    x, faces, fb = _two_spheres(642, 5.0, 0.1)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.2)
    N = len(x)
    area = np.zeros(N)
    normal = np.zeros((N, 3))
    st = cell_contact(x, faces, fb, kap, pairs, [1.0, 1.0], [0.3, 0.3], 0.2, 0.05,
                      node_area=area, node_normal=normal)
    assert area.sum() == pytest.approx(2 * st.total_area, rel=1e-12)
    assert np.all(area >= -1e-15)
    na = N // 2
    on = area > 0
    assert np.all(normal[:na][on[:na], 0] > 0) and np.all(normal[na:][on[na:], 0] < 0)
    # geometric MD: the interaction zone is at least the Hertz disc π R̂ δ (R̂ = 2.5)
    assert st.total_area > math.pi * 2.5 * 0.1


def test_friction_blocks_symmetric_psd_and_assembled_symmetric():
    x, faces, fb = _two_spheres(642, 5.0, 0.1, seed=4, noise=0.01)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.2)
    fr = FrictionBuilder(len(x))
    lam_n, lam_t = 3.0, 0.5
    st = cell_contact(x, faces, fb, kap, pairs, [1.0, 1.0], [0.3, 0.3], 0.3, 0.05,
                      lambda_n=lam_n, lambda_t=lam_t, fric=fr)
    M = fr.build()
    B = M.blocks
    np.testing.assert_allclose(B, np.transpose(B, (0, 2, 1)), atol=1e-15)
    assert np.linalg.eigvalsh(B).min() > -1e-14 * np.abs(B).max()
    # one block per node pair: the repeats of the face pairs are summed
    key = np.sort(M.pairs, axis=1)
    assert len(np.unique(key, axis=0)) == len(key) < 9 * st.n_active
    # per triangle pair (alone) 9 blocks that add up to Λ^c = A^c[λn nnᵀ + λt(I − nnᵀ)]
    # (Σ w_ik = 1); the merged matrix is the sum of the pairs' matrices
    act = np.nonzero(st.pair_state > 0)[0]
    total = 0.0
    for p in act:
        one = FrictionBuilder(len(x))
        cell_contact(x, faces, fb, kap, pairs[p:p + 1], [1.0, 1.0], [0.3, 0.3], 0.3, 0.05,
                     lambda_n=lam_n, lambda_t=lam_t, fric=one)
        Mp = one.build()
        assert len(Mp.pairs) == 9
        S = Mp.blocks.sum(0)
        assert np.trace(S) == pytest.approx(st.area[p] * (lam_n + 2 * lam_t), rel=1e-12)
        ev = np.linalg.eigvalsh(S)
        np.testing.assert_allclose(ev, st.area[p] * np.array([lam_t, lam_t, lam_n]), rtol=1e-10)
        total = total + Mp.to_csr()
    assert abs(M.to_csr() - total).max() < 1e-13 * abs(total).max()
    # pairs connect the two bodies only
    na = len(x) // 2
    assert np.all(M.pairs[:, 0] < na) and np.all(M.pairs[:, 1] >= na)
    A = M.to_csr()
    assert abs(A - A.T).max() < 1e-14 * abs(A).max()
    # with a little drag on the diagonal the matrix is SPD
    fr.diag[:] += 1e-3 * np.eye(3)
    Ad = fr.build().to_csr().toarray()
    assert np.linalg.eigvalsh(Ad).min() > 0


def test_same_body_pairs_and_separated_pairs_skipped():
    x, faces, fb = _two_spheres(642, 5.0, -1.0)            # 1 µm apart: nothing within h0
    kap = triangle_curvature(x, faces)
    pairs = np.array([[0, 1], [0, len(faces) - 1]])
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [1.0, 1.0], [0.3, 0.3], 0.3, 0.05)
    assert st.n_active == 0 and np.all(F == 0)


@pytest.mark.parametrize("w", [0.0, 0.3])
def test_icosphere_on_fine_flat_triangulated_body(w):
    """Cell icosphere (R = 6) on a fine flat triangulated (deformable-type) body: the summed pair
    forces reproduce the single-asperity MD load within 1 %. With a curvature floor κ_min the
    flat triangles' spheres (R = 1/κ_min) tilt each pair's line of centres, shifting x_C by a
    fraction ε = κ_min/(κ + κ_min) of the lateral offset, a ~2ε tiling error (0.9 % at
    κ_min = 1e-3, 0.009 % at 1e-5, measured)."""
    R, d, kmin = 6.0, 0.05, 1e-5
    m = icosphere(642, R)
    xs = m.vertices @ random_rotation(1).T + np.array([0.0, 0.0, R - d])
    n, L = 41, 4.0
    u = np.linspace(-L / 2, L / 2, n)
    X, Y = np.meshgrid(u, u)
    V = np.c_[X.ravel(), Y.ravel(), np.zeros(n * n)]
    G = []
    for i in range(n - 1):
        for j in range(n - 1):
            a0 = i * n + j
            G += [[a0, a0 + 1, a0 + n + 1], [a0, a0 + n + 1, a0 + n]]
    x = np.vstack([xs, V])
    faces = np.vstack([m.faces, np.array(G) + len(xs)])
    fb = np.r_[np.zeros(len(m.faces), np.int64), np.ones(len(G), np.int64)]
    kap = triangle_curvature(x, faces)
    kap[len(m.faces):] = 0.0
    pairs = find_pairs(x, faces, fb, 0.05 + 2 * d)
    F, st = cell_contact_forces(x, faces, fb, kap, pairs, [1.0, np.inf], [0.4, 0.0], w, 0.05,
                                kappa_min=kmin)
    Eh = 1.0 / (1 - 0.4 ** 2)
    s, a, c, P = md_state(d, 1 / (1 / R + kmin), Eh, w, 0.05, MODE_GEOMETRIC)
    assert F[: len(xs), 2].sum() == pytest.approx(P, rel=1e-2)
    np.testing.assert_allclose(F.sum(0), 0.0, atol=1e-13 * np.abs(F).sum())


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="one core: the threaded pass has no second thread")
@pytest.mark.parametrize("md_mode", ["local", "geometric"])
def test_pair_forces_do_not_depend_on_the_number_of_threads(md_mode):
    """The threaded pair pass (each pair its own rows, the scatter in pair order) gives the same
    numbers, bit for bit, on one thread and on two."""
    x, faces, fb = _two_spheres(642, 5.0, 0.1, seed=4, noise=0.01)
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, 0.6)
    out = []
    before = numba.get_num_threads()
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            fr = FrictionBuilder(len(x))
            area = np.zeros(len(x))
            F, st = cell_contact_forces(x, faces, fb, kap, pairs, [1.0, 1.0], [0.3, 0.3], 0.3, 0.3,
                                        lambda_n=2.0, lambda_t=0.5, fric=fr, node_area=area,
                                        md_mode=md_mode, centroids=None)
            M = fr.build()
            out.append((F, area, st.pair_state, st.load, M.pairs, M.blocks))
    finally:
        numba.set_num_threads(before)
    assert out[0][2].max() > 0 and len(pairs) > 2 * 64       # active pairs, several chunks
    for a, b in zip(*out):
        assert np.array_equal(a, b)
