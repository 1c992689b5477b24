"""Rigid plane (with patches), plates and bead against theory and the naive reference."""

import math

import numpy as np
import pytest

from cellshell.contact import Bead, Plane, Plates, triangle_curvature
from cellshell.contact.maugis_dugdale import md_load, md_solve_geometric
from cellshell.mesh import icosphere, random_rotation
from cellshell.solver.friction import FrictionBuilder

from .naive import plane_forces_naive

R = 6.0


def _sphere_above_plane(delta, nv=2562, seed=0):
    m = icosphere(nv, R)
    x = m.vertices @ random_rotation(seed).T + np.array([0.0, 0.0, R - delta])
    return x, m.faces, triangle_curvature(x, m.faces)


@pytest.mark.parametrize("seed", [0, 1])
def test_hertz_icosphere_on_rigid_plane(seed):
    """2562-vertex icosphere, R = 6, held rigid at indentation δ into a rigid plane:
    F = (4/3)Ê√R δ^{3/2}, Ê = E/(1−ν²), within 5 % over δ = 0.01 … 0.1 µm."""
    E, nu = 1.0, 0.5
    Eh = E / (1 - nu ** 2)
    errs = []
    for delta in np.geomspace(0.01, 0.1, 5):
        x, faces, kap = _sphere_above_plane(delta, seed=seed)
        F = np.zeros_like(x)
        Plane([0, 0, 0], [0, 0, 1]).add_contact(x, faces, kap, E, nu, F=F)
        ref = 4 / 3 * Eh * math.sqrt(R) * delta ** 1.5
        errs.append(F[:, 2].sum() / ref - 1)
        assert np.abs(F[:, :2].sum(0)).max() < 1e-12 * ref
    assert np.max(np.abs(errs)) < 0.05
    assert np.max(np.abs(errs)) < 1e-9                    # measured ~1e-13


@pytest.mark.parametrize("delta", [-0.02, 0.005, 0.05])
def test_adhesive_plane_matches_md_closed_form(delta):
    """Uniformly adhesive plane: summed over the mesh, the load is S2 + S3's closed form with
    (a, c) of the geometric MD law (separated regime at δ < 0: −πσ0c²)."""
    E, nu, w, h0 = 1.0, 0.5, 0.3, 0.05
    Eh = E / (1 - nu ** 2)
    x, faces, kap = _sphere_above_plane(delta)
    F = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=h0).add_contact(x, faces, kap, E, nu, F=F)
    st, a, c, P = md_solve_geometric(delta, R, Eh, w, h0)
    assert st > 0
    assert F[:, 2].sum() == pytest.approx(md_load(a, c, R, Eh, w / h0), rel=1e-6)


def test_patches_against_naive_reference():
    """Rectangle and disc patches cutting through the contact, vs point-wise indicator
    quadrature in the reference."""
    E, nu, h0 = 1.0, 0.4, 0.05
    x, faces, kap = _sphere_above_plane(0.03, nv=642)
    near = x[faces][:, :, 2].min(1) < 0.3                 # the reference is slow: contact faces
    faces, kap = faces[near], kap[near]
    patches = [{"rect": (-3.0, -3.0, 0.1, 3.0), "w": 0.4}, {"disc": (0.6, 0.0, 0.3), "w": 0.2}]
    pl = Plane([0, 0, 0], [0, 0, 1], patches=patches, h0=h0)
    F = np.zeros_like(x)
    pl.add_contact(x, faces, kap, E, nu, F=F)
    Fn = plane_forces_naive(x, faces, kap, E, nu, pl.p0, pl.nw, pl.t1, pl.t2, patches, 0.0, h0,
                            md_solve_geometric, nsub=16)
    assert np.abs(Fn).max() > 0
    np.testing.assert_allclose(F, Fn, atol=2e-2 * np.abs(Fn).max())
    assert F[:, 2].sum() == pytest.approx(Fn[:, 2].sum(), rel=2e-2, abs=1e-3 * np.abs(Fn).sum())


def test_patch_limits():
    E, nu, h0, w = 1.0, 0.4, 0.05, 0.3
    x, faces, kap = _sphere_above_plane(0.02, nv=642)
    F_uniform = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=h0).add_contact(x, faces, kap, E, nu,
                                                                     F=F_uniform)
    F_cover = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], patches=[{"rect": (-10, -10, 10, 10), "w": w}], h0=h0
          ).add_contact(x, faces, kap, E, nu, F=F_cover)
    np.testing.assert_allclose(F_cover, F_uniform, atol=1e-12 * np.abs(F_uniform).max())
    F_far = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], patches=[{"disc": (30, 30, 2), "w": w}], h0=h0
          ).add_contact(x, faces, kap, E, nu, F=F_far)
    F_hertz = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1]).add_contact(x, faces, kap, E, nu, F=F_hertz)
    np.testing.assert_allclose(F_far, F_hertz, atol=1e-15)
    assert np.all(F_hertz[:, 2] >= -1e-12 * F_hertz[:, 2].max())   # repulsion only


def test_plates_compress_symmetrically():
    E, nu = 2.0, 0.3
    m = icosphere(642, R)
    x = m.vertices.copy()
    kap = triangle_curvature(x, m.faces)
    gap = 2 * R - 0.1
    F = np.zeros_like(x)
    plates = Plates([0, 0, -gap / 2], [0, 0, 1], gap)
    plates.add_contact(x, m.faces, kap, E, nu, F=F)
    up = F[x[:, 2] > 0, 2].sum()
    down = F[x[:, 2] < 0, 2].sum()
    ref = 4 / 3 * E / (1 - nu ** 2) * math.sqrt(R) * 0.05 ** 1.5
    assert down == pytest.approx(ref, rel=1e-9) and up == pytest.approx(-ref, rel=1e-9)


def test_plane_friction_diag_blocks():
    x, faces, kap = _sphere_above_plane(0.05, nv=642)
    fr = FrictionBuilder(len(x))
    out = Plane([0, 0, 0], [0, 0, 1], w_background=0.2, lambda_n=2.0, lambda_t=0.5).add_contact(
        x, faces, kap, 1.0, 0.4, fric=fr)
    D = fr.diag
    np.testing.assert_allclose(D, np.transpose(D, (0, 2, 1)), atol=1e-15)
    assert np.linalg.eigvalsh(D).min() > -1e-15
    A = out[:, 3].sum()
    # Σ of all diag blocks = Σ_faces A^c [λn ẑẑᵀ + λt (I − ẑẑᵀ)]
    np.testing.assert_allclose(D.sum(0), A * np.diag([0.5, 0.5, 2.0]), rtol=1e-10)


def test_bead_hertz_newton_and_friction():
    """Rigid bead (R_b = 2) held as node N: Hertz with R̂ = (1/6 + 1/2)⁻¹ = 1.5; the bead node
    carries −ΣF of the cell; friction pair blocks (cell node, bead node) are symmetric PSD."""
    E, nu, Rb, delta = 1.0, 0.4, 2.0, 0.04
    m = icosphere(2562, R)
    xb = np.array([[0.0, 0.0, R + Rb - delta]])
    x = np.vstack([m.vertices, xb])
    kap = triangle_curvature(m.vertices, m.faces)
    bead = Bead(len(m.vertices), Rb, lambda_n=1.0, lambda_t=0.3)
    F = np.zeros_like(x)
    fr = FrictionBuilder(len(x))
    bead.add_contact(x, m.faces, kap, E, nu, F=F, fric=fr)
    ref = 4 / 3 * E / (1 - nu ** 2) * math.sqrt(1.5) * delta ** 1.5
    assert F[-1, 2] == pytest.approx(ref, rel=1e-6)
    assert np.abs(F.sum(0)).max() < 1e-14 * np.abs(F).sum()
    M = fr.build()
    assert len(M.pairs) > 0 and np.all(M.pairs[:, 1] == len(m.vertices))
    np.testing.assert_allclose(M.blocks, np.transpose(M.blocks, (0, 2, 1)), atol=1e-15)
    assert np.linalg.eigvalsh(M.blocks).min() > -1e-15
    A = M.to_csr()
    assert abs(A - A.T).max() < 1e-14 * abs(A).max()
    # adhesive bead pulls at a small gap (separated regime)
    x2 = x.copy()
    x2[-1, 2] = R + Rb + 0.02
    F2 = np.zeros_like(x2)
    Bead(len(m.vertices), Rb, w=0.3).add_contact(x2, m.faces, kap, E, nu, F=F2)
    assert F2[-1, 2] < 0


@pytest.mark.parametrize("w", [0.0, 0.3])
def test_mesh_force_is_gradient_of_law_energy(w):
    """Rigid icosphere translated normal to an (adhesive) plane: the summed contact force equals
    −dU/dz of the asperity energy U(δ) = ∫P dδ (central difference), δ = R − z_c."""
    from cellshell.contact import ContactLaw

    E, nu, h0 = 1.0, 0.5, 0.05
    law = ContactLaw(E_hat=E / (1 - nu ** 2), w=w, h0=h0)
    m = icosphere(642, R)
    kap = triangle_curvature(m.vertices, m.faces)
    pl = Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=h0)
    hstep = 2e-5
    for zc in (R - 0.04, R - 0.01, R + 0.02):
        x = m.vertices + np.array([0, 0, zc])
        F = np.zeros_like(x)
        pl.add_contact(x, m.faces, kap, E, nu, F=F)
        dUdz = (law.energy(R - (zc + hstep), R) - law.energy(R - (zc - hstep), R)) / (2 * hstep)
        assert F[:, 2].sum() == pytest.approx(-dUdz, rel=1e-5, abs=1e-9)


@pytest.mark.parametrize("delta", [-0.02, 0.005, 0.05])
def test_local_law_on_an_adhesive_plane_and_patch(delta):
    """Local law (md_mode="local") on a rigid plane: the mesh (2562 vertices) sums to the law
    integrated over the exact sphere–plane gap within 0.3 % (and to the paraboloid's closed form
    Hertz − 2πR̂σ0∫s of :func:`local_load` within 2 %); a patch with w_p on a background w_bg
    covering the whole contact gives the load at w_p; a bead: the exact two-sphere gap within
    0.5 %, and Newton's third law (the bead node gets −Σ f_i)."""
    from cellshell.contact.local_law import local_load

    from . import naive

    E, nu, w, h = 1.0, 0.5, 0.3, 0.05
    Eh = E / (1 - nu ** 2)
    x, faces, kap = _sphere_above_plane(delta)
    F = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=h, md_mode="local").add_contact(x, faces, kap, E, nu, F=F)
    load = F[:, 2].sum()
    assert load == pytest.approx(naive.exact_gap_load(naive.sphere_plane_gap(R, delta), 0.999 * R, R, Eh, w, h),
                                 rel=3e-3)
    assert load == pytest.approx(local_load(delta, R, Eh, w, h), rel=0.02)
    F = np.zeros_like(x)
    Plane([0, 0, 0], [0, 0, 1], patches=[{"disc": (0.0, 0.0, 3.0), "w": w}], w_background=0.1, h0=h,
          md_mode="local").add_contact(x, faces, kap, E, nu, F=F)
    assert F[:, 2].sum() == pytest.approx(load, rel=2e-3)     # 32-gon patch, contact radius ~1 µm
    # a rigid bead of the same radius below the sphere: the gap of two spheres of radius R
    xb = np.vstack([x, [0.0, 0.0, -R]])
    F = np.zeros_like(xb)
    Bead(len(x), R, w=w, h0=h, md_mode="local").add_contact(xb, faces, kap, E, nu, F=F)
    assert F[:-1, 2].sum() == pytest.approx(
        naive.exact_gap_load(naive.two_spheres_gap(R, delta), 0.999 * R, R / 2, Eh, w, h), rel=5e-3)
    np.testing.assert_allclose(F.sum(0), 0.0, atol=1e-12 * np.abs(F).sum())


def test_local_law_plane_ignores_a_tilted_flat_triangle_beyond_reach():
    """A flat triangle (κ floored at 1e-3/µm, R = 1000 µm) tilted by 0.5 rad, 2 µm above an
    adhesive plane: its sphere dips ~120 µm below the plane, and the second-order gap about the
    sphere's foot, r²/(2R) − δ at r = R·sin 0.5, would be ≈ Rφ⁴/8 ≈ 8 µm short and read an
    overlap (the law's gap is the triangle's own). The triangle is ≥ 2 µm above the plane, beyond h = 0.05 µm, so it must feel
    nothing; the same triangle lowered to 10 nm must adhere."""
    c, s = math.cos(0.5), math.sin(0.5)
    tri = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    rot = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    faces = np.array([[0, 2, 1]])                          # outward normal towards −z (facing the plane)
    plane = Plane([0, 0, 0], [0, 0, 1], w_background=0.3, h0=0.05, md_mode="local")
    for z0, touches in ((2.0, False), (0.01, True)):
        x = tri @ rot.T
        x[:, 2] += z0 - x[:, 2].min()
        F = np.zeros_like(x)
        out = plane.add_contact(x, faces, np.full(1, -1.0), 1.0, 0.3, F=F)
        assert (np.abs(F).max() > 0) == touches, (z0, F)
        assert bool(out[0, 0]) == touches


@pytest.mark.parametrize("ell", [0.3, 0.6])
def test_sloping_zone_on_a_plane_pulls_with_its_line_force(ell):
    """Local law: a sheet at g0 above an adhesive plane, tilted by β beyond a kink line, feels
    the in-plane force −∫p∇g dA of its Dugdale zone, σ0·(h − g_r/2 − g0) per length of the kink
    line (the Young–Dupré pull of spreading), within 0.2 % at 10° and 20° and both edge lengths
    (the plane's frame does not tilt)."""
    from .test_local_law import wedge_line_force, wedge_sheet

    w, h, g0 = 0.5, 0.4, 0.05
    for beta in (math.radians(10), math.radians(20)):
        xa, fa, Y = wedge_sheet(ell, beta, g0)
        F = np.zeros_like(xa)
        Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=h, md_mode="local", kappa_rep=1 / 6).add_contact(
            xa, fa, triangle_curvature(xa, fa), 100.0, 1 / 3, F=F)
        assert F[:, 0].sum() == pytest.approx(wedge_line_force(w, h, g0, Y), rel=2e-3)
        assert abs(F[:, 1].sum()) < 3e-3 * F[:, 0].sum()


def test_tangential_residual_of_wall_forces_is_removed():
    """A flat wall at rest pushes along its normal: the net tangential force goes, the normal
    force and the rows without force stay."""
    from cellshell.contact.term import remove_tangential_residual

    rng = np.random.default_rng(2)
    Fc = np.zeros((30, 3))
    Fc[5:20] = rng.normal(size=(15, 3)) + [0.3, -0.2, 1.0]
    n = np.array([0.0, 0.0, 1.0])
    Fz = Fc[:, 2].sum()
    remove_tangential_residual(Fc, n, np.arange(5, 20))
    assert np.allclose(Fc.sum(axis=0)[:2], 0.0, atol=1e-12)
    assert Fc[:, 2].sum() == pytest.approx(Fz)
    assert not Fc[:5].any() and not Fc[20:].any()
