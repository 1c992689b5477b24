"""Slow, obviously-correct numpy references of the cortex kernels, to test the fast ones against.

Written independently of the numba kernels (vectorised numpy or plain loops, other formulas
where there are several), so that agreement is evidence, not tautology.
"""

import numpy as np


def springs(x, edges, d0, k):
    d = x[edges[:, 1]] - x[edges[:, 0]]
    L = np.linalg.norm(d, axis=1)
    f = (k * (L - d0) / L)[:, None] * d
    F = np.zeros_like(x)
    np.add.at(F, edges[:, 0], f)
    np.add.at(F, edges[:, 1], -f)
    return 0.5 * np.sum(k * (L - d0) ** 2), F


def dihedral(x, hinges):
    c1, c2, ha, hb = hinges.T
    na = np.cross(x[c2] - x[c1], x[ha] - x[c1])
    nb = np.cross(x[c1] - x[c2], x[hb] - x[c2])
    na /= np.linalg.norm(na, axis=1)[:, None]
    nb /= np.linalg.norm(nb, axis=1)[:, None]
    e = x[c2] - x[c1]
    e /= np.linalg.norm(e, axis=1)[:, None]
    return np.arctan2(np.einsum("ij,ij->i", np.cross(na, nb), e), np.einsum("ij,ij->i", na, nb))


def bending(x, hinges, theta0, k_b):
    """Bridson et al. (2003) form of the dihedral-angle gradient: wings get |E|·N/|N|², the
    edge nodes the split by the wings' projections on the edge."""
    c1, c2, ha, hb = hinges.T
    th = dihedral(x, hinges)
    E = x[c2] - x[c1]
    lE = np.linalg.norm(E, axis=1)
    N1 = np.cross(x[ha] - x[c1], x[ha] - x[c2])     # ∝ normal of α
    N2 = np.cross(x[hb] - x[c2], x[hb] - x[c1])     # ∝ normal of β
    u1 = (lE / np.einsum("ij,ij->i", N1, N1))[:, None] * N1
    u2 = (lE / np.einsum("ij,ij->i", N2, N2))[:, None] * N2
    p1 = np.einsum("ij,ij->i", x[ha] - x[c2], E) / lE
    p2 = np.einsum("ij,ij->i", x[hb] - x[c2], E) / lE
    q1 = np.einsum("ij,ij->i", x[ha] - x[c1], E) / lE
    q2 = np.einsum("ij,ij->i", x[hb] - x[c1], E) / lE
    uc1 = (p1 / lE)[:, None] * u1 + (p2 / lE)[:, None] * u2
    uc2 = -(q1 / lE)[:, None] * u1 - (q2 / lE)[:, None] * u2
    s = (-k_b * np.sin(th - theta0))[:, None]
    # dθ/dx = −u (sign fixed by the convention: θ > 0 convex)
    F = np.zeros_like(x)
    for idx, u in ((ha, u1), (hb, u2), (c1, uc1), (c2, uc2)):
        np.add.at(F, idx, s * (-u))
    return np.sum(k_b * (1 - np.cos(th - theta0))), F


def area_volume_gradients(x, faces):
    a, b, c = x[faces[:, 0]], x[faces[:, 1]], x[faces[:, 2]]
    n = np.cross(b - a, c - a)
    A = 0.5 * np.linalg.norm(n, axis=1)
    nh = n / (2 * A)[:, None]
    gA = np.zeros_like(x)
    gV = np.zeros_like(x)
    for s, (p, q, r) in enumerate(((a, b, c), (b, c, a), (c, a, b))):
        np.add.at(gA, faces[:, s], 0.5 * np.cross(nh, r - q))
        np.add.at(gV, faces[:, s], np.cross(q, r) / 6.0)
    V = np.sum(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0
    return A.sum(), V, gA, gV


def mixed_areas(x, faces):
    A = np.zeros(len(x))
    for f in faces:
        p = x[f]
        ang = []
        for s in range(3):
            u, w = p[(s + 1) % 3] - p[s], p[(s + 2) % 3] - p[s]
            ang.append(np.arccos(np.dot(u, w) / np.linalg.norm(u) / np.linalg.norm(w)))
        area = 0.5 * np.linalg.norm(np.cross(p[1] - p[0], p[2] - p[0]))
        for s in range(3):
            j, k = (s + 1) % 3, (s + 2) % 3
            if max(ang) <= np.pi / 2:
                A[f[s]] += (np.sum((p[j] - p[s]) ** 2) / np.tan(ang[k]) + np.sum((p[k] - p[s]) ** 2) / np.tan(ang[j])) / 8
            else:
                A[f[s]] += area / 2 if ang[s] > np.pi / 2 else area / 4
    return A


def cotan_mean_curvature_normal(x, faces):
    """½·Σ_j (cot α_ij + cot β_ij)(x_i − x_j) / 2 = ∂A/∂x_i (the cotangent Laplacian form)."""
    g = np.zeros_like(x)
    for f in faces:
        for s in range(3):
            i, j, k = f[s], f[(s + 1) % 3], f[(s + 2) % 3]
            u, w = x[i] - x[k], x[j] - x[k]
            cot = np.dot(u, w) / np.linalg.norm(np.cross(u, w))   # angle at k, opposite edge ij
            g[i] += 0.5 * cot * (x[i] - x[j])
            g[j] += 0.5 * cot * (x[j] - x[i])
    return g
