"""DPA measurements (cellshell.experiments.measure) on synthetic point sets."""

import math

import numpy as np
import pytest

from cellshell.experiments import measure as ms


def fibonacci_sphere(n):
    """Unit-sphere points, z uniform on (−1, 1) (equal-area sampling)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = math.pi * (3.0 - math.sqrt(5.0)) * i
    r = np.sqrt(1.0 - z * z)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def rotation(seed):
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def bin_bound(R_eq, half_axis, extent, bins):
    """Lower bound of R_a for a spheroid r(s) = R_eq·sqrt(1 − s²/c²) sampled uniformly in s:
    the equator's bin averages r ≈ R_eq(1 − s²/(2c²)) over a width h = extent/bins, worst case
    when the equator sits at a bin edge: R_eq·(1 − h²/(6c²))."""
    h = extent / bins
    return R_eq * (1.0 - h * h / (6.0 * half_axis**2))


def test_truncated_sphere_apex_radius():
    R, cut = 6.0, 3.0                        # sphere cut by the plane z = 3 (contact plane)
    p = R * fibonacci_sphere(8000)
    p = p[p[:, 2] <= cut]
    Q, t = rotation(1), np.array([1.0, -2.0, 0.5])
    x = p @ Q.T + t
    x_cc, n_cc = Q @ np.array([0.0, 0.0, cut]) + t, Q @ np.array([0.0, 0.0, 1.0])
    R_a, r_k, centers = ms.apex_radius(x, x_cc, n_cc)
    assert r_k.shape == (25,) and centers.shape == (25,)
    # extent 9 µm, h = 0.36 µm: R − h²/(6R) = 6 − 0.1296/36 = 5.9964 ≤ R_a ≤ 6
    lower = bin_bound(R, R, R + cut, 25)
    assert lower == pytest.approx(5.9964, abs=1e-4)
    assert lower - 1e-4 * R <= R_a <= R + 1e-12
    # axial distances are positive (measured into the cell from the contact plane)
    assert centers.min() > 0.0 and centers.max() < R + cut
    # sign of n_cc and its length do not matter
    assert ms.apex_radius(x, x_cc, -2.5 * n_cc)[0] == pytest.approx(R_a)
    # finer bins tighten the bound: h = 0.09, R − h²/(6R) = 5.99978
    assert ms.apex_radius(x, x_cc, n_cc, bins=100)[0] >= bin_bound(R, R, R + cut, 100) - 1e-4 * R


@pytest.mark.parametrize("a_eq, c_ax", [(5.0, 7.0), (7.0, 4.0)])
def test_spheroid_equatorial_radius(a_eq, c_ax):
    # sphere scaled by (a, a, c): equatorial radius a about the z axis (prolate and oblate)
    p = fibonacci_sphere(6000) * np.array([a_eq, a_eq, c_ax])
    Q, t = rotation(2), np.array([-3.0, 4.0, 10.0])
    x = p @ Q.T + t
    x_cc, n_cc = Q @ np.array([0.0, 0.0, -c_ax]) + t, Q @ np.array([0.0, 0.0, 1.0])   # bottom pole
    R_a, r_k, _ = ms.apex_radius(x, x_cc, n_cc)
    # (5, 7): h = 14/25 = 0.56, a(1 − h²/(6c²)) = 5(1 − 0.3136/294) = 4.99467
    lower = bin_bound(a_eq, c_ax, 2 * c_ax, 25)
    assert lower - 1e-4 * a_eq <= R_a <= a_eq + 1e-12
    assert np.all(np.isfinite(r_k))


def test_contact_axis_mirror_symmetric():
    rng = np.random.default_rng(3)
    p = rng.normal(size=3)
    p /= np.linalg.norm(p)                       # mirror plane x·p = d
    d = 0.7
    n_A = rng.normal(size=(300, 3))
    n_A /= np.linalg.norm(n_A, axis=1, keepdims=True)
    x_A = rng.normal(size=(300, 3)) * 2.0 - 3.0 * p   # A on the side x·p < d (mostly)
    area = np.where(rng.random(300) < 0.3, rng.uniform(0.01, 0.1, 300), 0.0)
    reflect_pt = lambda x: x - 2.0 * ((x @ p) - d)[:, None] * p  # noqa: E731
    reflect_vec = lambda v: v - 2.0 * (v @ p)[:, None] * p       # noqa: E731
    x_B, n_B = reflect_pt(x_A), reflect_vec(n_A)
    x_cc, n_cc = ms.contact_axis(x_A, x_B, area, area, n_A, n_B)
    # Σ_A A n − Σ_B A R(n) = 2 Σ_A A (n·p) p  ∥ p
    assert abs(abs(n_cc @ p) - 1.0) < 1e-12
    assert np.sign(n_cc @ p) == np.sign(area @ (n_A @ p))
    # centre on the symmetry plane, in-plane part = A's area-weighted mean in-plane position
    assert x_cc @ p == pytest.approx(d, abs=1e-12)
    mean_A = area @ x_A / area.sum()
    np.testing.assert_allclose(x_cc - (x_cc @ p) * p, mean_A - (mean_A @ p) * p, atol=1e-12)


def test_contact_axis_is_origin_independent():
    # step II read as a sum of both cells: translating everything translates x_cc
    # (the printed minus sign would not be translation covariant)
    rng = np.random.default_rng(4)
    x_A, x_B = rng.normal(size=(50, 3)), rng.normal(size=(40, 3)) + [0, 0, 2]
    n_A = np.tile([0.0, 0.0, 1.0], (50, 1))
    n_B = np.tile([0.0, 0.0, -1.0], (40, 1))
    a_A, a_B = rng.random(50), rng.random(40)
    x_cc, n_cc = ms.contact_axis(x_A, x_B, a_A, a_B, n_A, n_B)
    shift = np.array([10.0, -5.0, 3.0])
    x_cc2, n_cc2 = ms.contact_axis(x_A + shift, x_B + shift, a_A, a_B, n_A, n_B)
    np.testing.assert_allclose(x_cc2, x_cc + shift, atol=1e-12)
    np.testing.assert_allclose(n_cc, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(n_cc2, n_cc)
    with pytest.raises(ValueError):
        ms.contact_axis(x_A, x_B, 0 * a_A, 0 * a_B, n_A, n_B)


def test_doublet_end_to_end():
    # two spheres of radius 6 truncated by the plane z = 0 (flat contact disc of radius 4),
    # centres at z = ∓sqrt(36 − 16); flat discs carry the contact area
    R, Rc = 6.0, 4.0
    h = math.sqrt(R * R - Rc * Rc)
    s = R * fibonacci_sphere(6000)
    cap = s[s[:, 2] <= h]                                 # A's shell below z = 0 after shifting
    k = np.arange(400) + 0.5                              # sunflower disc, equal-area nodes
    rr = np.sqrt(k / 400) * Rc
    th = math.pi * (3.0 - math.sqrt(5.0)) * k
    disc = np.column_stack([rr * np.cos(th), rr * np.sin(th), np.zeros(400)])
    x_A = np.vstack([cap - [0, 0, h], disc])
    x_B = x_A * [1, 1, -1]
    area_A = np.r_[np.zeros(len(cap)), np.full(400, math.pi * Rc * Rc / 400)]
    n_A = np.vstack([np.zeros_like(cap), np.tile([0.0, 0.0, 1.0], (400, 1))])
    n_B = n_A * [1, 1, -1]
    Q, t = rotation(7), np.array([2.0, 2.0, 2.0])
    x_A, x_B, n_A, n_B = x_A @ Q.T + t, x_B @ Q.T + t, n_A @ Q.T, n_B @ Q.T
    x_cc, n_cc = ms.contact_axis(x_A, x_B, area_A, area_A, n_A, n_B)
    np.testing.assert_allclose(n_cc, Q @ [0, 0, 1], atol=1e-12)
    assert abs((x_cc - t) @ n_cc) < 1e-12                  # centre in the contact plane
    assert np.linalg.norm(x_cc - t) < 0.05                 # and at the disc centre (sunflower nodes)
    assert ms.contact_radius(area_A.sum()) == pytest.approx(Rc)   # A_c = π·4²
    for x in (x_A, x_B):
        R_a, _, _ = ms.apex_radius(x, x_cc, n_cc)
        assert bin_bound(R, R, R + h, 25) - 1e-4 * R <= R_a <= R + 1e-12
    u = ms.pull_direction(x_A, x_B)
    np.testing.assert_allclose(u, n_cc, atol=1e-12)


def test_contact_radius_and_helpers():
    assert ms.contact_radius(4 * math.pi) == pytest.approx(2.0)
    np.testing.assert_allclose(ms.contact_radius(np.array([0.0, math.pi])), [0.0, 1.0])
    x = fibonacci_sphere(4000) * 6.0
    np.testing.assert_allclose(ms.centroid(x), 0.0, atol=1e-2)
    assert ms.centroid(x, weights=(x[:, 0] > 0).astype(float))[0] > 0
    idx = ms.top_nodes(x, [0, 0, 1], 0.05)
    assert idx.size == 200
    z = x[:, 2]
    assert z[idx].min() >= np.sort(z)[-200] - 1e-12


@pytest.mark.parametrize("theta_deg", [20.0, 60.0, 80.0])
def test_apparent_contact_of_truncated_spheres(theta_deg):
    """Two spheres ρ = 7 µm whose centres are d = ρ·cos θ from a common plane, their nodes past
    the plane flattened onto it (the contact), rotated and shifted: the free-surface fit gives
    back R_c = ρ·sin θ and θ, whatever the band once it clears the flattened zone."""
    rho, th = 7.0, math.radians(theta_deg)
    d = rho * math.cos(th)
    u = fibonacci_sphere(3000) * rho
    x_A = u + [0.0, 0.0, -d]
    x_B = u + [0.0, 0.0, d]
    x_A[:, 2] = np.minimum(x_A[:, 2], 0.0)
    x_B[:, 2] = np.maximum(x_B[:, 2], 0.0)
    x_A[x_A[:, 2] == 0.0, 2] -= 0.01                 # a 20 nm gap between the contact faces
    x_B[x_B[:, 2] == 0.0, 2] += 0.01
    Q, shift = rotation(3), np.array([1.0, -2.0, 0.5])
    for band in (0.05, 0.5):
        r = ms.apparent_contact(x_A @ Q.T + shift, x_B @ Q.T + shift, band)
        assert r["R_c"] == pytest.approx(rho * math.sin(th), rel=1e-9)
        assert r["theta"] == pytest.approx(th, rel=1e-9)
        assert r["rho_A"] == pytest.approx(rho, rel=1e-12) and r["d"] == pytest.approx(d, abs=1e-9)
    with pytest.raises(ValueError, match="free nodes"):
        ms.apparent_contact(x_A, x_B, 2 * rho)
