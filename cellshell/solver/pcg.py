"""Preconditioned conjugate gradient for Λ·v = F on the block form of Λ (S27–S28).

Block-Jacobi preconditioner (the inverse of each node's 3×3 diagonal block), warm start from
the previous velocity, stop when the largest force-residual component |(F − Λv)_i,a| is below
F_res (Tables S1–S3: 1–5 pN). Everything runs in one numba kernel: no Python per iteration.

Dead band of the warm start (why the doublet configs use F_res = 0.05 pN, not 5 pN): the
solve returns the previous velocity untouched whenever Λ·v_prev − F is below F_res at every
node, so a velocity of up to F_res/λ survives in the modes with little friction λ. For the
rigid motion of a cell that friction is the liquid drag alone, λ_l·A_i = 3η_l/(2R)·A_i per
node (S20–S21): 7.4·10⁻⁵ nN·s/µm for Table S2 at 2562 vertices, so 5 pN hides velocities of
up to ~70 µm/s. The doublet then behaves as if it had inertia; measured: ``docs/validation.md``
(CG tolerance).
"""

from __future__ import annotations

import numpy as np

from cellshell._numba import njit
from cellshell.solver.friction import FrictionMatrix


@njit
def _dot(a, b):
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i, 0] * b[i, 0] + a[i, 1] * b[i, 1] + a[i, 2] * b[i, 2]
    return s


@njit
def matvec(diag, pairs, blocks, lr_u, lr_c, v, out):
    """out = Λ·v for Λ in block form plus rank-one parts Σ c_m u_m u_mᵀ (cellshell.solver.friction)."""
    n = diag.shape[0]
    for i in range(n):
        for a in range(3):
            out[i, a] = diag[i, a, 0] * v[i, 0] + diag[i, a, 1] * v[i, 1] + diag[i, a, 2] * v[i, 2]
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        d0 = v[i, 0] - v[j, 0]
        d1 = v[i, 1] - v[j, 1]
        d2 = v[i, 2] - v[j, 2]
        for a in range(3):
            y = blocks[p, a, 0] * d0 + blocks[p, a, 1] * d1 + blocks[p, a, 2] * d2
            out[i, a] += y
            out[j, a] -= y
    for m in range(lr_c.shape[0]):
        s = lr_c[m] * _dot(lr_u[m], v)
        for i in range(n):
            for a in range(3):
                out[i, a] += s * lr_u[m, i, a]


@njit
def _block_jacobi(diag, pairs, blocks):
    """Inverse of each node's 3×3 diagonal block of Λ (D_i + Σ_{p∋i} B_p), by cofactors."""
    n = diag.shape[0]
    M = diag.copy()
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        for a in range(3):
            for b in range(3):
                M[i, a, b] += blocks[p, a, b]
                M[j, a, b] += blocks[p, a, b]
    Minv = np.empty_like(M)
    for i in range(n):
        m00, m01, m02 = M[i, 0, 0], M[i, 0, 1], M[i, 0, 2]
        m10, m11, m12 = M[i, 1, 0], M[i, 1, 1], M[i, 1, 2]
        m20, m21, m22 = M[i, 2, 0], M[i, 2, 1], M[i, 2, 2]
        c00 = m11 * m22 - m12 * m21
        c01 = m12 * m20 - m10 * m22
        c02 = m10 * m21 - m11 * m20
        det = m00 * c00 + m01 * c01 + m02 * c02
        if det == 0.0 or not np.isfinite(det):
            # singular block (a node with no friction at all): identity keeps CG defined
            for a in range(3):
                for b in range(3):
                    Minv[i, a, b] = 1.0 if a == b else 0.0
            continue
        inv = 1.0 / det
        Minv[i, 0, 0] = c00 * inv
        Minv[i, 1, 0] = c01 * inv
        Minv[i, 2, 0] = c02 * inv
        Minv[i, 0, 1] = (m02 * m21 - m01 * m22) * inv
        Minv[i, 1, 1] = (m00 * m22 - m02 * m20) * inv
        Minv[i, 2, 1] = (m01 * m20 - m00 * m21) * inv
        Minv[i, 0, 2] = (m01 * m12 - m02 * m11) * inv
        Minv[i, 1, 2] = (m02 * m10 - m00 * m12) * inv
        Minv[i, 2, 2] = (m00 * m11 - m01 * m10) * inv
    return Minv


@njit
def _apply_prec(Minv, r, z):
    for i in range(r.shape[0]):
        for a in range(3):
            z[i, a] = Minv[i, a, 0] * r[i, 0] + Minv[i, a, 1] * r[i, 1] + Minv[i, a, 2] * r[i, 2]


@njit
def _maxabs(r):
    m = 0.0
    for i in range(r.shape[0]):
        for a in range(3):
            v = abs(r[i, a])
            if v > m:
                m = v
    return m


@njit
def pcg_kernel(diag, pairs, blocks, lr_u, lr_c, b, v0, tol, max_iter):
    """Solve Λv = b; returns (v, iterations, max residual). v0 is the warm start. The
    preconditioner inverts the node blocks of the block part only (the rank-one parts add one
    isolated eigenvalue each, which CG resolves in about one iteration)."""
    v = v0.copy()
    r = np.empty_like(b)
    matvec(diag, pairs, blocks, lr_u, lr_c, v, r)
    for i in range(b.shape[0]):
        for a in range(3):
            r[i, a] = b[i, a] - r[i, a]
    res = _maxabs(r)
    if res < tol:
        return v, 0, res
    Minv = _block_jacobi(diag, pairs, blocks)
    z = np.empty_like(b)
    _apply_prec(Minv, r, z)
    p = z.copy()
    q = np.empty_like(b)
    rz = _dot(r, z)
    it = 0
    while it < max_iter:
        it += 1
        matvec(diag, pairs, blocks, lr_u, lr_c, p, q)
        pq = _dot(p, q)
        if pq <= 0.0 or not np.isfinite(pq):
            return v, it, np.inf
        alpha = rz / pq
        for i in range(b.shape[0]):
            for a in range(3):
                v[i, a] += alpha * p[i, a]
                r[i, a] -= alpha * q[i, a]
        res = _maxabs(r)
        if res < tol:
            break
        _apply_prec(Minv, r, z)
        rz_new = _dot(r, z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(b.shape[0]):
            for a in range(3):
                p[i, a] = z[i, a] + beta * p[i, a]
    return v, it, res


def pcg(L: FrictionMatrix, F: np.ndarray, v0: np.ndarray | None = None, F_res: float = 5e-3,
        max_iter: int = 2000) -> tuple[np.ndarray, int, float]:
    """Velocities v (N,3) µm/s solving Λ·v = F (F in nN); returns (v, iterations, residual nN).

    Converged when residual < F_res; a residual of inf means Λ was found not positive definite.
    """
    if v0 is None:
        v0 = np.zeros_like(F)
    return pcg_kernel(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, np.ascontiguousarray(F),
                      np.ascontiguousarray(v0), float(F_res), int(max_iter))
