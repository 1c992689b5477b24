"""The linearly implicit contact (S27's "contact friction (or stiffness) elements"): the normal
stiffness the local law puts into the friction blocks, Δt·∫∂p/∂δ dA per face along its normal,
is the stiffness of a rigid push measured by finite differences of the forces."""

import numpy as np
import pytest

from cellshell.contact import Bead, Plane, triangle_curvature
from cellshell.mesh import icosphere, random_rotation
from cellshell.solver.friction import FrictionBuilder

R, E, NU, H = 6.0, 100.0, 1.0 / 3.0, 0.5     # µm, kPa, –, µm (the local law's range at 642 vertices)


def _cell(shift, nv=642, seed=3):
    m = icosphere(nv, R)
    x = m.vertices @ random_rotation(seed).T + np.array([0.0, 0.0, R - shift])
    return x, m.faces


def _plane(w):
    return Plane([0, 0, 0], [0, 0, 1], w_background=w, h0=H, md_mode="local", implicit=True,
                 lambda_n=0.05, lambda_t=0.05)


def _plane_force_and_stiffness(shift, w, dt=1.0):
    """Total z force (nN) of the plane on the cell lowered by ``shift`` µm into it, and the
    zz sum of the blocks' stiffness part ((blocks at dt) − (blocks at 0))/dt (nN/µm)."""
    x, faces = _cell(shift)
    kap = triangle_curvature(x, faces)
    F = np.zeros_like(x)
    fb1, fb0 = FrictionBuilder(len(x), dt=dt, implicit=True), FrictionBuilder(len(x), dt=0.0, implicit=True)
    _plane(w).add_contact(x, faces, kap, E, NU, F=F, fric=fb1)
    _plane(w).add_contact(x, faces, kap, E, NU, F=np.zeros_like(x), fric=fb0)
    return F[:, 2].sum(), (fb1.diag[:, 2, 2] - fb0.diag[:, 2, 2]).sum() / dt


@pytest.mark.parametrize("shift", [0.1, 0.2, 0.35])
def test_plane_blocks_carry_the_stiffness_of_a_rigid_push(shift):
    """Repulsion only (w = 0; the traction is continuous): Σ Δt·∫∂p/∂δ dA = dF_z/d(shift)
    within 3 % (central differences, ε = 1 nm)."""
    eps = 1e-3
    F_plus, _ = _plane_force_and_stiffness(shift + eps, 0.0)
    F_minus, _ = _plane_force_and_stiffness(shift - eps, 0.0)
    F0, k_blocks = _plane_force_and_stiffness(shift, 0.0)
    k_fd = (F_plus - F_minus) / (2 * eps)
    assert F0 > 0 and k_fd > 0
    assert k_blocks == pytest.approx(k_fd, rel=0.03)


def test_adhesive_softening_is_left_out_of_the_blocks():
    """In the Dugdale zone ∂p/∂δ < 0: a face's net stiffness below zero is clipped to 0
    (friction_blocks), so the blocks never make the solve indefinite; where repulsion
    dominates they still carry it (within 10 % of a rigid push at w = 0.3 nN/µm)."""
    _, k_adh = _plane_force_and_stiffness(-0.5 * H, 0.3)        # only adhesion within reach
    assert k_adh == 0.0
    eps, shift = 1e-3, 0.3
    k_fd = (_plane_force_and_stiffness(shift + eps, 0.3)[0] - _plane_force_and_stiffness(shift - eps, 0.3)[0]) / (2 * eps)
    _, k_blocks = _plane_force_and_stiffness(shift, 0.3)
    assert k_blocks >= k_fd * 0.9 and k_blocks == pytest.approx(k_fd, rel=0.1)


def test_bead_pair_blocks_carry_the_stiffness_of_moving_the_bead():
    """A rigid bead (R_b = 1.8 µm) pressed into the cell: the pair blocks (node i, bead) hold
    Δt·∫∂p/∂δ dA n nᵀ; the force on the bead along the line of centres changes by their sum
    when the bead moves along it."""
    m = icosphere(642, R)
    x0 = m.vertices @ random_rotation(4).T
    d = np.array([0.3, -0.5, 0.81])
    d /= np.linalg.norm(d)
    Rb = 1.8
    faces = m.faces

    def run(depth, dt):
        x = np.vstack([x0, (R + Rb - depth) * d])
        kap = triangle_curvature(x, faces)
        F = np.zeros_like(x)
        fb = FrictionBuilder(len(x), dt=dt, implicit=True)
        Bead(len(x0), Rb, h0=H, md_mode="local", implicit=True).add_contact(x, faces, kap, E, NU, F=F, fric=fb)
        K = fb.build()
        return F[-1] @ d, K

    eps, depth = 1e-3, 0.2
    k_fd = (run(depth + eps, 0.0)[0] - run(depth - eps, 0.0)[0]) / (2 * eps)   # the cell pushes back
    _, K1 = run(depth, 1.0)
    _, K0 = run(depth, 0.0)
    assert np.array_equal(K1.pairs, K0.pairs) and (K1.pairs[:, 1] == len(x0)).all()
    k_blocks = float(np.einsum("i,pij,j->", d, K1.blocks - K0.blocks, d))
    assert k_fd > 0
    assert k_blocks == pytest.approx(k_fd, rel=0.03)
