"""Tangential mesh regularisation for fluid cortices (``mesh.tangential_stiffness``).

A cortex with E_c·t_c ≪ γ has almost no in-plane stiffness, so its Lagrangian nodes drift
within the surface: in an adhering liquid doublet they gather in the contact and leave the
front with triangles several times larger (docs/validation.md, Contact). In a fluid membrane
the node positions within the surface carry no physics, so we move them there: a second
spring network on the cortex edges (the S7–S8 springs with the 2D modulus Y_t in place of
E_c·t_c, rest lengths those of the rest mesh times its current mean stretch) whose force on each node is projected onto the node's
tangent plane, f_i ← (I − n_i n_iᵀ) f_i with n_i the area-weighted vertex normal. It moves
nodes along the surface only, so it changes the shape only through the discretisation, by
O(ℓ²κ); it is not conservative and stays out of the energy. 0 (the default) switches it off.
"""

from __future__ import annotations

import numpy as np

from cellshell._numba import njit
from cellshell.mechanics.springs import spring_energy_forces
from cellshell.mesh.geometry import vertex_normals


@njit
def add_tangential_springs(x, faces, edges, d0, k, node_lo, node_hi, F):
    """Adds the tangent-plane projection of the spring forces k(d − s·d0) (edges, nN/µm; the
    S7 kernel :func:`spring_energy_forces`) at the nodes [node_lo, node_hi) into F (N, 3) nN;
    s = Σd/Σd0 is the mesh's mean stretch, so a uniformly scaled rest mesh feels nothing; the
    tangent planes are those of the area-weighted vertex normals of ``faces``."""
    sd = 0.0
    for e in range(edges.shape[0]):
        i, j = edges[e, 0], edges[e, 1]
        sd += np.sqrt((x[j, 0] - x[i, 0]) ** 2 + (x[j, 1] - x[i, 1]) ** 2 + (x[j, 2] - x[i, 2]) ** 2)
    f = np.zeros_like(x)
    spring_energy_forces(x, edges, (sd / d0.sum()) * d0, k, f)
    vn = vertex_normals(x, faces)
    for a in range(node_lo, node_hi):
        fn = f[a, 0] * vn[a, 0] + f[a, 1] * vn[a, 1] + f[a, 2] * vn[a, 2]
        for c in range(3):
            F[a, c] += f[a, c] - fn * vn[a, c]


__all__ = ["add_tangential_springs"]
