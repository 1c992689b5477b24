"""Cortex force terms: gradients of their energies, conservation, numba vs numpy references."""

import numpy as np
import pytest

from cellshell.mechanics.bending import bending_energy_forces, bending_rigidity, dihedral_angles
from cellshell.mechanics.pressure import pressure_energy_forces, tension_energy_forces
from cellshell.mechanics.springs import spring_constants, spring_energy_forces
from cellshell.mesh import geometry, icosphere
from tests import naive

R = 6.0


@pytest.fixture(scope="module")
def perturbed():
    m = icosphere(642, R)
    rng = np.random.default_rng(7)
    x = m.vertices + 0.05 * rng.standard_normal(m.vertices.shape)
    return m, x


def _terms(m):
    x0 = m.vertices
    d0, k = spring_constants(x0, m.faces, m.edges, m.edge_faces, 15.0, 0.3)
    th0 = dihedral_angles(x0, m.hinges)
    kb = bending_rigidity(15.0, 0.3, 1 / 3)
    V0 = geometry.volume(x0, m.faces)
    return {
        "springs": lambda x, F: spring_energy_forces(x, m.edges, d0, k, F),
        "bending": lambda x, F: bending_energy_forces(x, m.hinges, np.cos(th0), np.sin(th0), kb, F),
        "tension": lambda x, F: tension_energy_forces(x, m.faces, 0.4, F),
        "pressure": lambda x, F: pressure_energy_forces(x, m.faces, 0.13, 30.0, V0, F),
    }


@pytest.mark.parametrize("name", ["springs", "bending", "tension", "pressure"])
def test_force_is_minus_energy_gradient(perturbed, name):
    """Every force term equals −∂E/∂x by central finite differences (relative error < 1e-5)."""
    m, x = perturbed
    term = _terms(m)[name]
    F = np.zeros_like(x)
    term(x, F)
    g = np.empty_like(x)
    h = 1e-6
    for i in range(len(x)):
        for a in range(3):
            xp = x.copy(); xp[i, a] += h
            xm = x.copy(); xm[i, a] -= h
            g[i, a] = (term(xp, np.zeros_like(x)) - term(xm, np.zeros_like(x))) / (2 * h)
    err = np.abs(F + g).max() / np.abs(F).max()
    assert err < 1e-5, f"{name}: relative error {err:.2e}"


@pytest.mark.parametrize("name", ["springs", "bending", "tension", "pressure"])
def test_internal_forces_have_no_net_force_or_torque(perturbed, name):
    m, x = perturbed
    F = np.zeros_like(x)
    _terms(m)[name](x, F)
    scale = np.abs(F).max() * len(x)
    assert np.abs(F.sum(axis=0)).max() < 1e-12 * scale
    assert np.abs(np.cross(x, F).sum(axis=0)).max() < 1e-12 * scale * R


def test_kernels_match_numpy_references(perturbed):
    m, x = perturbed
    x0 = m.vertices
    d0, k = spring_constants(x0, m.faces, m.edges, m.edge_faces, 15.0, 0.3)
    F = np.zeros_like(x)
    e = spring_energy_forces(x, m.edges, d0, k, F)
    e_ref, F_ref = naive.springs(x, m.edges, d0, k)
    np.testing.assert_allclose(e, e_ref, rtol=1e-12)
    np.testing.assert_allclose(F, F_ref, atol=1e-12 * np.abs(F_ref).max())

    th0 = dihedral_angles(x0, m.hinges)
    np.testing.assert_allclose(th0, naive.dihedral(x0, m.hinges), atol=1e-12)
    F = np.zeros_like(x)
    e = bending_energy_forces(x, m.hinges, np.cos(th0), np.sin(th0), 0.03, F)
    e_ref, F_ref = naive.bending(x, m.hinges, th0, 0.03)
    np.testing.assert_allclose(e, e_ref, rtol=1e-10)
    np.testing.assert_allclose(F, F_ref, atol=1e-10 * np.abs(F_ref).max())

    A, V, gA, gV = naive.area_volume_gradients(x, m.faces)
    np.testing.assert_allclose(geometry.area(x, m.faces), A, rtol=1e-13)
    np.testing.assert_allclose(geometry.volume(x, m.faces), V, rtol=1e-13)
    np.testing.assert_allclose(geometry.area_gradient(x, m.faces), gA, atol=1e-12)
    np.testing.assert_allclose(geometry.volume_gradient(x, m.faces), gV, atol=1e-12)
    # the area gradient is the cotangent-Laplacian mean-curvature normal (docs/design.md)
    np.testing.assert_allclose(gA, naive.cotan_mean_curvature_normal(x, m.faces), atol=1e-10)
    np.testing.assert_allclose(geometry.mixed_areas(x, m.faces), naive.mixed_areas(x, m.faces), rtol=1e-10)


def test_tension_and_pressure_match_S17_S19_on_a_sphere():
    """On an icosphere F^γ = −2γκ_i A_i n_i with κ_i ≈ 1/R, and ∂V/∂x_i ≈ A_i n_i."""
    m = icosphere(2562, R)
    x = m.vertices
    F = np.zeros_like(x)
    tension_energy_forces(x, m.faces, 0.4, F)
    A = geometry.mixed_areas(x, m.faces)
    n = geometry.vertex_normals(x, m.faces)
    np.testing.assert_allclose(np.einsum("ij,ij->i", F, n), -2 * 0.4 / R * A, rtol=0.02)
    # ∂V/∂x_i is the barycentric area × normal: equal to the Voronoi area A_i but at the 12
    # five-fold vertices of the icosahedron, where the two vertex areas differ by ~13%
    gVn = np.einsum("ij,ij->i", geometry.volume_gradient(x, m.faces), n)
    assert np.mean(np.abs(gVn / A - 1) < 0.02) > 0.99
    np.testing.assert_allclose(gVn, A, rtol=0.15)
    np.testing.assert_allclose(gVn.sum(), A.sum(), rtol=2e-3)
    H = geometry.mean_curvature(x, m.faces)
    np.testing.assert_allclose(H, 1 / R, rtol=1e-3)


def test_fused_cortex_kernel_equals_the_separate_terms(perturbed):
    """The hot-path kernel (cellshell.mechanics.cortex) = springs + bending + tension + pressure,
    and its areas/volume gradient/drag equal the geometry kernels."""
    from cellshell.model import Cell, CellMaterial
    from cellshell.solver.friction import FrictionBuilder

    m, x = perturbed
    cell = Cell(m, CellMaterial(gamma=0.4, K=30.0, eta_l=0.001))
    F_sep = np.zeros_like(x)
    e_sep = cell.energy_forces(x, F_sep)
    F = np.zeros_like(x)
    fb = FrictionBuilder(len(x))
    cell.add(x, F, fb, 0.0)
    np.testing.assert_allclose(F, F_sep, atol=1e-12 * np.abs(F_sep).max())
    A, gV = cell.geometry(x)
    np.testing.assert_allclose(A, geometry.mixed_areas(x, m.faces), rtol=1e-12)
    np.testing.assert_allclose(gV, geometry.volume_gradient(x, m.faces), atol=1e-12)
    np.testing.assert_allclose(fb.diag[:, 0, 0], cell.lambda_l * A, rtol=1e-12)
    assert set(e_sep) == {"springs", "bending", "tension", "pressure"}


def test_tangential_springs_move_nodes_along_the_surface_only():
    """mesh.tangential_stiffness: zero on a uniformly stretched sphere, orthogonal to every
    vertex normal, and restoring against a slide of the nodes within the surface."""
    from cellshell.mechanics.tangential import add_tangential_springs

    m = icosphere(642, 6.0)
    x0 = m.vertices
    d0, k = spring_constants(x0, m.faces, m.edges, m.edge_faces, 0.4, 1.0)
    F = np.zeros_like(x0)
    add_tangential_springs(1.2 * x0, m.faces, m.edges, d0, k, 0, len(x0), F)
    assert np.abs(F).max() < 1e-12                        # uniform stretch: springs are radial
    # slide the nodes within the surface (rotate about a tangent-dependent axis, stay on the sphere)
    rng = np.random.default_rng(0)
    t = np.cross(x0, rng.standard_normal(x0.shape))
    t *= 0.1 / np.linalg.norm(t, axis=1, keepdims=True)
    x = x0 + t
    x *= 6.0 / np.linalg.norm(x, axis=1, keepdims=True)
    F = np.zeros_like(x)
    add_tangential_springs(x, m.faces, m.edges, d0, k, 0, len(x), F)
    n = geometry.vertex_normals(x, m.faces)
    assert np.abs(np.einsum("ij,ij->i", F, n)).max() < 1e-12 * np.abs(F).max()
    assert np.einsum("ij,ij->", F, x - x0) < 0            # pushes the nodes back
