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


@njit
def add_tangential_springs(x, faces, edges, d0, k, node_lo, node_hi, F):
    """Adds the tangent-plane projection of the spring forces k(d − s·d0) (edges, nN/µm) at the
    nodes [node_lo, node_hi) into F (N, 3) nN; s = Σd/Σd0 is the mesh's mean stretch, so a
    uniformly scaled rest mesh feels nothing; faces give the area-weighted vertex normals."""
    n = node_hi - node_lo
    f = np.zeros((n, 3))
    vn = np.zeros((n, 3))
    ne = edges.shape[0]
    d = np.empty(ne)
    sd = 0.0
    sd0 = 0.0
    for e in range(ne):
        i, j = edges[e, 0], edges[e, 1]
        d[e] = np.sqrt((x[j, 0] - x[i, 0]) ** 2 + (x[j, 1] - x[i, 1]) ** 2 + (x[j, 2] - x[i, 2]) ** 2)
        sd += d[e]
        sd0 += d0[e]
    scale = sd / sd0
    for e in range(ne):
        i, j = edges[e, 0], edges[e, 1]
        dx = x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        dz = x[j, 2] - x[i, 2]
        s = k[e] * (d[e] - scale * d0[e]) / d[e]
        f[i - node_lo, 0] += s * dx
        f[i - node_lo, 1] += s * dy
        f[i - node_lo, 2] += s * dz
        f[j - node_lo, 0] -= s * dx
        f[j - node_lo, 1] -= s * dy
        f[j - node_lo, 2] -= s * dz
    for t in range(faces.shape[0]):
        i0, i1, i2 = faces[t, 0], faces[t, 1], faces[t, 2]
        ax, ay, az = x[i1, 0] - x[i0, 0], x[i1, 1] - x[i0, 1], x[i1, 2] - x[i0, 2]
        bx, by, bz = x[i2, 0] - x[i0, 0], x[i2, 1] - x[i0, 1], x[i2, 2] - x[i0, 2]
        cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx   # 2A·n
        for i in (i0, i1, i2):
            vn[i - node_lo, 0] += cx
            vn[i - node_lo, 1] += cy
            vn[i - node_lo, 2] += cz
    for a in range(n):
        l2 = vn[a, 0] ** 2 + vn[a, 1] ** 2 + vn[a, 2] ** 2
        fn = (f[a, 0] * vn[a, 0] + f[a, 1] * vn[a, 1] + f[a, 2] * vn[a, 2]) / l2 if l2 > 0.0 else 0.0
        for c in range(3):
            F[node_lo + a, c] += f[a, c] - fn * vn[a, c]


__all__ = ["add_tangential_springs"]
