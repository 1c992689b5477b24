"""Preconditioned conjugate gradient for Λ·v = F on the block form of Λ (S27–S28).

Block-Jacobi preconditioner (the inverse of each node's 3×3 diagonal block), warm start from
the previous velocity, stop when the largest force-residual component |(F − Λv)_i,a| is below
F_res (Tables S1–S3: 1–5 pN). Everything runs in one numba kernel: no Python per iteration.
The kernel runs on the solver's form of Λ (:class:`SolverForm`: the cortex viscosity applied
row by row, the contact friction's repeated node pairs summed), with the arithmetic of the
block-form :func:`pcg_kernel` (kept as the reference): the same iterates to rounding.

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
    M = diag.copy()
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        for a in range(3):
            for b in range(3):
                M[i, a, b] += blocks[p, a, b]
                M[j, a, b] += blocks[p, a, b]
    return _invert_blocks(M)


@njit
def _invert_blocks(M):
    """Inverse of each 3×3 block of M (n, 3, 3), by cofactors; a singular block (a node with no
    friction at all) gives the identity, which keeps CG defined."""
    n = M.shape[0]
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


# ---------------------------------------------------------------- the solver's form of Λ
# :func:`pcg` runs on the parts of Λ as the terms added them (no concatenated copy): the leading
# parts of c·I blocks (the cells' cortex viscosity) row by row, each row gathering its pairs in
# pair order instead of scattering updates; the other parts with the repeated node pairs of a
# part summed into one block (:func:`_merge_pairs`: contact friction repeats each node pair ~6×,
# neighbouring face pairs sharing nodes: 15480 → 2696 blocks in the Table 1 doublet); the rank-
# one parts on their nonzero rows only. Every product and sum is that of the plain block form
# (:func:`matvec`, :func:`_block_jacobi`) in the same order, less terms that are exact zeros; only
# the merged sums round differently (the same Λ to rounding).


@njit
def _distinct(pairs, n):
    """True if no node pair repeats in pairs, checked on runs sorted by the first node (mesh edge
    lists); False if unsure (a repeated pair (j, i) of (i, j) may pass: merging is optional)."""
    last = -1
    seen = np.full(n, -1, np.int64)
    for p in range(pairs.shape[0]):
        i = pairs[p, 0]
        if i < last:
            return False
        last = i
        j = pairs[p, 1]
        if seen[j] == i:
            return False
        seen[j] = i
    return True


@njit
def _merge_pairs(pairs, blocks, n):
    """Sum the blocks of repeated node pairs ((j, i) with block B counts as (i, j) with Bᵀ: the
    same Λ). Returns (pairs (U, 2), blocks (U, 3, 3)) in the order of first occurrence, each sum
    in input order (open-addressing hash on the node pair: one pass, blocks read in order)."""
    P = pairs.shape[0]
    size = 1
    while size < 2 * P:
        size *= 2
    mask = size - 1
    keys = np.full(size, -1, np.int64)
    slot = np.empty(size, np.int32)
    upairs = np.empty((P, 2), np.int64)
    ublocks = np.empty((P, 3, 3))
    U = 0
    for p in range(P):
        i, j = pairs[p, 0], pairs[p, 1]
        sw = j < i
        a = j if sw else i
        b = i if sw else j
        key = a * n + b
        h = ((key * 2654435761) >> 7) & mask
        while True:
            kk = keys[h]
            if kk == key or kk < 0:
                break
            h = (h + 1) & mask
        if kk < 0:
            keys[h] = key
            u = U
            U += 1
            slot[h] = u
            upairs[u, 0] = a
            upairs[u, 1] = b
            if sw:
                for r in range(3):
                    for c in range(3):
                        ublocks[u, r, c] = blocks[p, c, r]
            else:
                for r in range(3):
                    for c in range(3):
                        ublocks[u, r, c] = blocks[p, r, c]
        else:
            u = slot[h]
            if sw:
                for r in range(3):
                    for c in range(3):
                        ublocks[u, r, c] += blocks[p, c, r]
            else:
                for r in range(3):
                    for c in range(3):
                        ublocks[u, r, c] += blocks[p, r, c]
    return upairs[:U], ublocks[:U]


@njit
def _rank_one_ranges(lr_u):
    """(lo, hi) per rank-one part: its rows outside [lo, hi) are zero (one cell's nodes)."""
    m, n = lr_u.shape[0], lr_u.shape[1]
    lo = np.zeros(m, np.int64)
    hi = np.zeros(m, np.int64)
    for k in range(m):
        a = 0
        while a < n and lr_u[k, a, 0] == 0.0 and lr_u[k, a, 1] == 0.0 and lr_u[k, a, 2] == 0.0:
            a += 1
        b = n
        while b > a and lr_u[k, b - 1, 0] == 0.0 and lr_u[k, b - 1, 1] == 0.0 and lr_u[k, b - 1, 2] == 0.0:
            b -= 1
        lo[k] = a
        hi[k] = b
    return lo, hi


@njit
def _build_rows(pairs_t, n):
    """Per node the pairs of pairs_t that touch it, in pair order: (ptr (n+1,), other (2P,),
    pid (2P,)); other = j for a pair (i, j) in row i and −1 − i in row j."""
    P = 0
    for k in range(len(pairs_t)):
        P += pairs_t[k].shape[0]
    ptr = np.zeros(n + 1, np.int64)
    for k in range(len(pairs_t)):
        pairs = pairs_t[k]
        for p in range(pairs.shape[0]):
            ptr[pairs[p, 0] + 1] += 1
            ptr[pairs[p, 1] + 1] += 1
    for i in range(n):
        ptr[i + 1] += ptr[i]
    fill = ptr[:n].copy()
    other = np.empty(2 * P, np.int64)
    pid = np.empty(2 * P, np.int64)
    q = 0
    for k in range(len(pairs_t)):
        pairs = pairs_t[k]
        for p in range(pairs.shape[0]):
            i, j = pairs[p, 0], pairs[p, 1]
            other[fill[i]] = j
            pid[fill[i]] = q
            fill[i] += 1
            other[fill[j]] = -1 - i
            pid[fill[j]] = q
            fill[j] += 1
            q += 1
    return ptr, other, pid


@njit
def _iso_prefix(blocks_t):
    """(K, c): the number K of leading parts whose blocks are all c·I exactly, and c of their
    blocks (pairs numbered through the parts)."""
    P = 0
    for k in range(len(blocks_t)):
        P += blocks_t[k].shape[0]
    c = np.empty(P)
    q = 0
    for k in range(len(blocks_t)):
        blocks = blocks_t[k]
        for p in range(blocks.shape[0]):
            if not (blocks[p, 0, 1] == 0.0 and blocks[p, 0, 2] == 0.0 and blocks[p, 1, 0] == 0.0
                    and blocks[p, 1, 2] == 0.0 and blocks[p, 2, 0] == 0.0 and blocks[p, 2, 1] == 0.0
                    and blocks[p, 0, 0] == blocks[p, 1, 1] and blocks[p, 0, 0] == blocks[p, 2, 2]):
                return k, c[:q - p]
            c[q] = blocks[p, 0, 0]
            q += 1
    return len(blocks_t), c


@njit
def _take(c, pid):
    out = np.empty(pid.shape[0])
    for t in range(pid.shape[0]):
        out[t] = c[pid[t]]
    return out


def _first_is_iso(blocks) -> bool:
    """Whether the first block is c·I (a candidate for the gathered parts; :func:`_iso_values`
    checks them all)."""
    b = blocks[0]
    return bool(b[0, 1] == 0.0 and b[0, 2] == 0.0 and b[1, 0] == 0.0 and b[1, 2] == 0.0 and b[2, 0] == 0.0
                and b[2, 1] == 0.0 and b[0, 0] == b[1, 1] == b[2, 2])


_ROWS_CACHE: dict = {}       # (ids and lengths of the gathered parts' pair arrays) → (copies, rows)


def _rows_of(pairs_list, n):
    """:func:`_build_rows` of these pair arrays, reused while they are the same arrays with the
    same contents (a cell's edge list is, step after step)."""
    key = (n,) + tuple((id(p), len(p)) for p in pairs_list)
    hit = _ROWS_CACHE.get(key)
    if hit is not None and all(np.array_equal(c, p) for c, p in zip(hit[0], pairs_list)):
        return hit[1]
    rows = _build_rows(tuple(pairs_list), n)
    if len(_ROWS_CACHE) > 16:
        _ROWS_CACHE.clear()
    _ROWS_CACHE[key] = ([p.copy() for p in pairs_list], rows)
    return rows


class SolverForm:
    """Λ as :func:`pcg` runs on it (built once per matrix, :func:`solver_form`).

    The leading parts whose blocks are all c·I (the cells' cortex viscosity on their edges) are
    applied row by row, each row's pairs in pair order (``ptr``, ``other``, ``cval``: the same
    sums, without the scattered updates); the other parts as tuples of pair and block arrays,
    repeated node pairs summed in parts of ≥ MERGE_MIN blocks (contact friction)."""

    MERGE_MIN = 64

    def __init__(self, L: FrictionMatrix, merge: bool = True, gather: bool = True):
        n = L.diag.shape[0]
        parts = [(np.ascontiguousarray(p, dtype=np.int64), np.ascontiguousarray(b, dtype=np.float64))
                 for p, b in L.parts if len(p)]
        k_iso = 0
        self.ptr, self.other, self.cval = np.zeros(n + 1, np.int64), np.zeros(0, np.int64), np.zeros(0)
        if gather and parts:
            while k_iso < len(parts) and _first_is_iso(parts[k_iso][1]):
                k_iso += 1
            if k_iso:
                k_iso, c = _iso_prefix(tuple(b for _, b in parts[:k_iso]))
            if k_iso:
                self.ptr, self.other, pid = _rows_of([p for p, _ in parts[:k_iso]], n)
                self.cval = _take(c, pid)
        pairs, blocks = [], []
        for p, b in parts[k_iso:]:
            if merge and len(p) >= self.MERGE_MIN and not _distinct(p, n):
                p, b = _merge_pairs(p, b, n)
            pairs.append(p)
            blocks.append(b)
        if not pairs:
            pairs, blocks = [np.zeros((0, 2), np.int64)], [np.zeros((0, 3, 3))]
        self.pairs, self.blocks = tuple(pairs), tuple(blocks)
        self.diag = np.ascontiguousarray(L.diag, dtype=np.float64)
        self.lr_u = np.ascontiguousarray(L.lr_u, dtype=np.float64)
        self.lr_c = np.ascontiguousarray(L.lr_c, dtype=np.float64)
        self.lr_lo, self.lr_hi = _rank_one_ranges(self.lr_u)

    def args(self) -> tuple:
        """The arrays of :func:`pcg_parts` and :func:`matvec_parts`, in their order."""
        return (self.diag, self.ptr, self.other, self.cval, self.pairs, self.blocks, self.lr_u, self.lr_c,
                self.lr_lo, self.lr_hi)


def solver_form(L: FrictionMatrix) -> SolverForm:
    """The PCG's form of L (cached on L)."""
    c = getattr(L, "_solver_form", None)
    if c is None:
        c = SolverForm(L)
        try:
            L._solver_form = c
        except AttributeError:
            pass
    return c


@njit
def _diag_product(diag, i, v0, v1, v2):
    return (diag[i, 0, 0] * v0 + diag[i, 0, 1] * v1 + diag[i, 0, 2] * v2,
            diag[i, 1, 0] * v0 + diag[i, 1, 1] * v1 + diag[i, 1, 2] * v2,
            diag[i, 2, 0] * v0 + diag[i, 2, 1] * v1 + diag[i, 2, 2] * v2)


@njit
def _rows_product(ptr, other, cval, v, out):
    """out += the gathered c·I pairs' part of Λ·v: row i adds c(v_i − v_j) for its pairs (i, j)
    and subtracts c(v_j − v_i) for its pairs (j, i), in pair order (as :func:`matvec`)."""
    for i in range(ptr.shape[0] - 1):
        a0, a1, a2 = out[i, 0], out[i, 1], out[i, 2]
        vi0, vi1, vi2 = v[i, 0], v[i, 1], v[i, 2]
        for t in range(ptr[i], ptr[i + 1]):
            o = other[t]
            c = cval[t]
            if o >= 0:
                a0 += c * (vi0 - v[o, 0])
                a1 += c * (vi1 - v[o, 1])
                a2 += c * (vi2 - v[o, 2])
            else:
                j = -1 - o
                a0 -= c * (v[j, 0] - vi0)
                a1 -= c * (v[j, 1] - vi1)
                a2 -= c * (v[j, 2] - vi2)
        out[i, 0], out[i, 1], out[i, 2] = a0, a1, a2


@njit
def _pairs_product(pairs_t, blocks_t, v, out):
    """out += the pair blocks' part of Λ·v, part after part (as :func:`matvec`)."""
    for k in range(len(pairs_t)):
        pairs = pairs_t[k]
        blocks = blocks_t[k]
        for p in range(pairs.shape[0]):
            i = pairs[p, 0]
            j = pairs[p, 1]
            d0 = v[i, 0] - v[j, 0]
            d1 = v[i, 1] - v[j, 1]
            d2 = v[i, 2] - v[j, 2]
            y0 = blocks[p, 0, 0] * d0 + blocks[p, 0, 1] * d1 + blocks[p, 0, 2] * d2
            y1 = blocks[p, 1, 0] * d0 + blocks[p, 1, 1] * d1 + blocks[p, 1, 2] * d2
            y2 = blocks[p, 2, 0] * d0 + blocks[p, 2, 1] * d1 + blocks[p, 2, 2] * d2
            out[i, 0] += y0
            out[i, 1] += y1
            out[i, 2] += y2
            out[j, 0] -= y0
            out[j, 1] -= y1
            out[j, 2] -= y2


@njit
def _rank_one_product(lr_u, lr_c, lr_lo, lr_hi, v, out):
    """out += Σ_m c_m u_m (u_m·v) over the nonzero rows of u_m (as :func:`matvec`)."""
    for m in range(lr_c.shape[0]):
        lo, hi = lr_lo[m], lr_hi[m]
        s = 0.0
        for i in range(lo, hi):
            s += lr_u[m, i, 0] * v[i, 0] + lr_u[m, i, 1] * v[i, 1] + lr_u[m, i, 2] * v[i, 2]
        s = lr_c[m] * s
        for i in range(lo, hi):
            for a in range(3):
                out[i, a] += s * lr_u[m, i, a]


@njit
def matvec_parts(diag, ptr, other, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, v, out):
    """out = Λ·v on the solver's form (:class:`SolverForm`)."""
    for i in range(v.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = _diag_product(diag, i, v[i, 0], v[i, 1], v[i, 2])
    _rows_product(ptr, other, cval, v, out)
    _pairs_product(pairs_t, blocks_t, v, out)
    _rank_one_product(lr_u, lr_c, lr_lo, lr_hi, v, out)


@njit
def _block_jacobi_parts(diag, ptr, other, cval, pairs_t, blocks_t):
    """:func:`_block_jacobi` on the solver's form."""
    M = diag.copy()
    for i in range(ptr.shape[0] - 1):
        for t in range(ptr[i], ptr[i + 1]):
            for a in range(3):
                M[i, a, a] += cval[t]
    for k in range(len(pairs_t)):
        pairs = pairs_t[k]
        blocks = blocks_t[k]
        for p in range(pairs.shape[0]):
            i, j = pairs[p, 0], pairs[p, 1]
            for a in range(3):
                for b in range(3):
                    M[i, a, b] += blocks[p, a, b]
                    M[j, a, b] += blocks[p, a, b]
    return _invert_blocks(M)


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


@njit
def pcg_parts(diag, ptr, other, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, b, v0, tol, max_iter):
    """:func:`pcg_kernel` on the solver's form (:class:`SolverForm`), its vector updates fused
    into fewer passes (the same operations in the same order)."""
    n = b.shape[0]
    v = v0.copy()
    r = np.empty_like(b)
    matvec_parts(diag, ptr, other, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, v, r)
    res = 0.0
    for i in range(n):
        for a in range(3):
            r[i, a] = b[i, a] - r[i, a]
            e = abs(r[i, a])
            if e > res:
                res = e
    if res < tol:
        return v, 0, res
    Minv = _block_jacobi_parts(diag, ptr, other, cval, pairs_t, blocks_t)
    z = np.empty_like(b)
    rz = _apply_prec_dot(Minv, r, z)
    p = z.copy()
    q = np.empty_like(b)
    for i in range(n):
        q[i, 0], q[i, 1], q[i, 2] = _diag_product(diag, i, p[i, 0], p[i, 1], p[i, 2])
    it = 0
    while it < max_iter:
        it += 1
        # q = Λp (its diagonal part is already in q)
        _rows_product(ptr, other, cval, p, q)
        _pairs_product(pairs_t, blocks_t, p, q)
        _rank_one_product(lr_u, lr_c, lr_lo, lr_hi, p, q)
        pq = _dot(p, q)
        if pq <= 0.0 or not np.isfinite(pq):
            return v, it, np.inf
        alpha = rz / pq
        res = 0.0
        for i in range(n):
            for a in range(3):
                v[i, a] += alpha * p[i, a]
                r[i, a] -= alpha * q[i, a]
                e = abs(r[i, a])
                if e > res:
                    res = e
        if res < tol:
            break
        rz_new = _apply_prec_dot(Minv, r, z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n):
            p0 = z[i, 0] + beta * p[i, 0]
            p1 = z[i, 1] + beta * p[i, 1]
            p2 = z[i, 2] + beta * p[i, 2]
            p[i, 0] = p0
            p[i, 1] = p1
            p[i, 2] = p2
            q[i, 0], q[i, 1], q[i, 2] = _diag_product(diag, i, p0, p1, p2)
    return v, it, res


@njit
def _apply_prec_dot(Minv, r, z):
    """z = Minv·r (block-wise); returns r·z (the arithmetic of :func:`_apply_prec`, :func:`_dot`)."""
    s = 0.0
    for i in range(r.shape[0]):
        r0, r1, r2 = r[i, 0], r[i, 1], r[i, 2]
        z0 = Minv[i, 0, 0] * r0 + Minv[i, 0, 1] * r1 + Minv[i, 0, 2] * r2
        z1 = Minv[i, 1, 0] * r0 + Minv[i, 1, 1] * r1 + Minv[i, 1, 2] * r2
        z2 = Minv[i, 2, 0] * r0 + Minv[i, 2, 1] * r1 + Minv[i, 2, 2] * r2
        z[i, 0] = z0
        z[i, 1] = z1
        z[i, 2] = z2
        s += r0 * z0 + r1 * z1 + r2 * z2
    return s


def pcg(L: FrictionMatrix, F: np.ndarray, v0: np.ndarray | None = None, F_res: float = 5e-3,
        max_iter: int = 2000) -> tuple[np.ndarray, int, float]:
    """Velocities v (N,3) µm/s solving Λ·v = F (F in nN); returns (v, iterations, residual nN).

    Converged when residual < F_res; a residual of inf means Λ was found not positive definite.
    Runs :func:`pcg_parts` on the solver's form of L (:func:`solver_form`): the iterates of
    :func:`pcg_kernel` on the block form, to rounding.
    """
    if v0 is None:
        v0 = np.zeros_like(F)
    return pcg_parts(*solver_form(L).args(), np.ascontiguousarray(F, dtype=np.float64),
                     np.ascontiguousarray(v0, dtype=np.float64), float(F_res), int(max_iter))
