"""Curvature sphere, clipping, fan triangulation, 7-point rule."""

import math

import numpy as np
import pytest

from cellshell.contact.geometry import (
    MAXV, NGON, clip_convex, fan_triangles, ngon, polygon_area, sphere_center,
    triangle_curvature,
)
from cellshell.contact.quadrature import GAUSS7_BARY, GAUSS7_W
from cellshell.mesh import icosphere, random_rotation

from .naive import clip_naive, poly_area, sphere_center_naive, triangle_curvature_naive


@pytest.mark.parametrize("nv", [642, 2562])
@pytest.mark.parametrize("R", [1.0, 6.0])
def test_curvature_sphere_on_icosphere(nv, R):
    m = icosphere(nv, R)
    x = m.vertices @ random_rotation(3).T + np.array([1.0, -2.0, 0.5])
    kap = triangle_curvature(x, m.faces)
    assert np.max(np.abs(kap * R - 1.0)) < 0.02          # the requirement
    assert np.max(np.abs(kap * R - 1.0)) < 1e-10         # what Max's normals actually give


def test_curvature_of_a_face_subset_matches_the_full_pass():
    m = icosphere(642, 2.0)
    rng = np.random.default_rng(0)
    x = m.vertices * (1.0 + 0.05 * rng.standard_normal((len(m.vertices), 1)))
    full = triangle_curvature(x, m.faces)
    only = rng.choice(len(m.faces), 40, replace=False).reshape(20, 2)   # shaped like pairs
    sub = triangle_curvature(x, m.faces, only=only)
    assert np.array_equal(sub[only.ravel()], full[only.ravel()])
    rest = np.setdiff1d(np.arange(len(m.faces)), only)
    assert np.isnan(sub[rest]).all()


def _limited_naive(kap, faces, c, rings):
    """The cap limit by its definition: |κ| at most c times the least |κ| of the faces within
    ``rings`` vertex rings, 0 if one of them has the other sign."""
    out = np.empty_like(kap)
    for f in range(len(faces)):
        near = np.zeros(len(faces), bool)
        near[f] = True
        for _ in range(rings):
            near = np.isin(faces, faces[near]).any(1)
        ring = kap[near]
        out[f] = 0.0 if (ring * kap[f] <= 0).any() else np.sign(kap[f]) * min(abs(kap[f]), c * np.abs(ring).min())
    return out


def test_limited_curvature_keeps_smooth_surfaces_and_flattens_kinks():
    """contact.cap_limit (c = 2): a sphere and an ellipsoid (3:2:1.5) keep their κ at 642 and
    2562 vertices; on a sphere cut flat by a plane at 0.6 R (the contact line of a flattened
    contact) the faces across and next to the line, whose smeared vertex normals give them 3–5
    times the free surface's κ, take the flat side's 0, and the free surface two rings away
    keeps its κ. A face subset gets the values of the full pass."""
    for nv in (642, 2562):
        m = icosphere(nv, 5.0)
        x = m.vertices @ random_rotation(4).T
        np.testing.assert_allclose(triangle_curvature(x, m.faces, limit=2.0), 1 / 5.0, rtol=1e-10)
        e = m.vertices * np.array([3.0, 2.0, 1.5])
        assert np.array_equal(triangle_curvature(e, m.faces, limit=2.0), triangle_curvature(e, m.faces))
        c = m.vertices.copy()
        c[:, 2] = np.minimum(c[:, 2], 3.0)
        k0, kl = triangle_curvature(c, m.faces), triangle_curvature(c, m.faces, limit=2.0)
        z = c[m.faces][:, :, 2]
        kink = z.max(1) == 3.0                                   # faces touching the flat
        assert np.median(k0[kink & (z.min(1) < 3.0)]) > 2.5 / 5.0
        assert np.abs(kl[kink]).max() < 1e-12
        free = z.max(1) < 3.0 - 3.5 * 5.0 * np.sqrt(4 * np.pi / len(m.faces))    # ~ 2 rings off
        np.testing.assert_allclose(kl[free], k0[free], rtol=1e-12)
    m = icosphere(642, 2.0)
    rng = np.random.default_rng(0)
    x = m.vertices * (1.0 + 0.05 * rng.standard_normal((len(m.vertices), 1)))    # rough: signs mix
    kl = triangle_curvature(x, m.faces, limit=1.5)
    np.testing.assert_allclose(kl, _limited_naive(triangle_curvature(x, m.faces), m.faces, 1.5, 2), rtol=1e-12)
    only = rng.choice(len(m.faces), 40, replace=False)
    sub = triangle_curvature(x, m.faces, only=only, limit=1.5)
    assert np.array_equal(sub[only], kl[only]) and np.isnan(np.delete(sub, only)).all()


def test_curvature_sign_and_ellipsoid():
    m = icosphere(642, 1.0)
    inv = m.faces[:, ::-1]                               # inside-out: concave
    assert np.all(triangle_curvature(m.vertices, inv) < 0)
    # ellipsoid (a, b, c): at the pole of the c-axis the normal curvatures are c/a², c/b²
    a, b, c = 3.0, 2.0, 1.5
    x = m.vertices * np.array([a, b, c])
    kap = triangle_curvature(x, m.faces)
    cen = x[m.faces].mean(1)
    pole = np.argmax(cen[:, 2])
    assert kap[pole] == pytest.approx(0.5 * (c / a ** 2 + c / b ** 2), rel=0.02)   # 1.3 % here


def test_curvature_matches_naive_on_perturbed_mesh():
    m = icosphere(642, 5.0)
    rng = np.random.default_rng(1)
    x = m.vertices + 0.05 * rng.normal(size=m.vertices.shape)
    np.testing.assert_allclose(triangle_curvature(x, m.faces),
                               triangle_curvature_naive(x, m.faces), rtol=1e-10, atol=1e-12)


def test_sphere_center():
    m = icosphere(642, 4.0)
    x = m.vertices + np.array([1.0, 2.0, 3.0])
    rng = np.random.default_rng(0)
    for f in rng.choice(len(m.faces), 20, replace=False):
        p0, p1, p2 = x[m.faces[f]]
        n = np.cross(p1 - p0, p2 - p0)
        n /= np.linalg.norm(n)
        C = sphere_center(p0, p1, p2, n, 4.0)
        np.testing.assert_allclose(C, [1.0, 2.0, 3.0], atol=1e-9)
        Cn, _ = sphere_center_naive(p0, p1, p2, 2.5 * 4.0)
        np.testing.assert_allclose(sphere_center(p0, p1, p2, n, 10.0), Cn, atol=1e-9)


def _rand_tri(rng):
    T = rng.uniform(-1, 1, (3, 2))
    return T if poly_area(T) > 0 else T[::-1].copy()


def test_clip_matches_naive_random():
    rng = np.random.default_rng(7)
    out = np.empty((MAXV, 2))
    for _ in range(200):
        A, B = _rand_tri(rng), _rand_tri(rng)
        k = clip_convex(A, 3, B, 3, out)
        ref = clip_naive(A, B)
        ra = poly_area(ref) if len(ref) >= 3 else 0.0
        assert (polygon_area(out, k) if k else 0.0) == pytest.approx(ra, abs=1e-12)
        if k:
            # each vertex inside both triangles (up to rounding)
            for P in (A, B):
                for e in range(3):
                    a, b = P[e], P[(e + 1) % 3]
                    s = (b[0] - a[0]) * (out[:k, 1] - a[1]) - (b[1] - a[1]) * (out[:k, 0] - a[0])
                    assert s.min() > -1e-12


def test_clip_analytic_square_triangle():
    out = np.empty((MAXV, 2))
    T = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]])
    S = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    k = clip_convex(T, 3, S, 4, out)
    assert polygon_area(out, k) == pytest.approx(1.0)       # unit square inside
    S2 = S + 1.5
    assert clip_convex(T, 3, S2, 4, out) == 0                # disjoint


def test_ngon_equal_area_and_fan():
    G = np.empty((NGON, 2))
    ngon(0.3, -0.2, 1.7, G)
    assert polygon_area(G, NGON) == pytest.approx(math.pi * 1.7 ** 2, rel=1e-13)
    tris = np.empty((NGON, 3, 2))
    nt = fan_triangles(G, NGON, tris)
    ar = sum(0.5 * ((t[1, 0] - t[0, 0]) * (t[2, 1] - t[0, 1]) - (t[1, 1] - t[0, 1]) * (t[2, 0] - t[0, 0])) for t in tris[:nt])
    assert ar == pytest.approx(math.pi * 1.7 ** 2, rel=1e-13)


def test_gauss7_degree5_exact():
    assert GAUSS7_W.sum() == pytest.approx(1.0, abs=1e-15)
    assert np.allclose(GAUSS7_BARY.sum(1), 1.0)
    # reference triangle (0,0),(1,0),(0,1), area 1/2: ∫ x^i y^j = i! j! / (i+j+2)!
    V = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    P = GAUSS7_BARY @ V
    for i in range(6):
        for j in range(6 - i):
            q = 0.5 * np.sum(GAUSS7_W * P[:, 0] ** i * P[:, 1] ** j)
            ex = math.factorial(i) * math.factorial(j) / math.factorial(i + j + 2)
            assert q == pytest.approx(ex, rel=1e-13)
    # and not degree 6
    q = 0.5 * np.sum(GAUSS7_W * P[:, 0] ** 6)
    assert abs(q - math.factorial(6) / math.factorial(8)) > 1e-6
