"""Preconditioned conjugate gradient for Λ·v = F on the block form of Λ (S27–S28).

Block-Jacobi preconditioner (the inverse of each node's 3×3 diagonal block), warm start from
the previous velocity, stop when the largest force-residual component |(F − Λv)_i,a| is below
F_res (Tables S1–S3: 1–5 pN). Everything runs in one numba kernel: no Python per iteration.
The kernel runs on the solver's form of Λ (:class:`SolverForm`: the cortex viscosity applied
row by row, the contact friction's repeated node pairs summed), with the arithmetic of the
block-form :func:`pcg_kernel` (kept as the reference): the same iterates to rounding. A lone
cell (no pair blocks besides its viscosity, at most one rank-one part) takes :func:`_pcg_rows`,
its vector updates fused into three passes over the nodes per iteration (the same numbers as
the unfused loop).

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
from cellshell.node_pairs import pair_slot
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


@njit(inline="always")
def _invert3(m00, m01, m02, m10, m11, m12, m20, m21, m22, Minv, i):
    """Minv[i] = the inverse of the 3×3 block m by cofactors; a singular block (a node with no
    friction at all) gives the identity, which keeps CG defined."""
    c00 = m11 * m22 - m12 * m21
    c01 = m12 * m20 - m10 * m22
    c02 = m10 * m21 - m11 * m20
    det = m00 * c00 + m01 * c01 + m02 * c02
    if det == 0.0 or not np.isfinite(det):
        for a in range(3):
            for b in range(3):
                Minv[i, a, b] = 1.0 if a == b else 0.0
        return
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


@njit
def _invert_blocks(M):
    """Inverse of each 3×3 block of M (n, 3, 3), by cofactors; a singular block (a node with no
    friction at all) gives the identity, which keeps CG defined."""
    n = M.shape[0]
    Minv = np.empty_like(M)
    for i in range(n):
        _invert3(M[i, 0, 0], M[i, 0, 1], M[i, 0, 2], M[i, 1, 0], M[i, 1, 1], M[i, 1, 2],
                 M[i, 2, 0], M[i, 2, 1], M[i, 2, 2], Minv, i)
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
# the merged sums round differently (the same Λ to rounding). The row structure is unsigned
# (uint64 ptr, uint32 nbr) so that numba indexes it without its negative-index wraparound checks,
# which took half the time of the row products; a cell's edges and viscosity blocks come
# read-only (cellshell.model.Cell) and their rows are built once (:func:`_gather_frozen`).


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
    in input order (the node-pair hash of :mod:`cellshell.node_pairs`: one pass, blocks read in
    order)."""
    P = pairs.shape[0]
    size = 1
    while size < 2 * P:
        size *= 2
    keys = np.full(size, -1, np.int64)
    slot = np.empty(size, np.int64)
    upairs = np.empty((P, 2), np.int64)
    ublocks = np.empty((P, 3, 3))
    U = 0
    for p in range(P):
        i, j = pairs[p, 0], pairs[p, 1]
        sw = j < i
        a = j if sw else i
        b = i if sw else j
        u, new = pair_slot(keys, slot, a, b, n, U)
        if new:
            U += 1
            upairs[u, 0] = a
            upairs[u, 1] = b
            for r in range(3):
                for c in range(3):
                    ublocks[u, r, c] = blocks[p, c, r] if sw else blocks[p, r, c]
        else:
            for r in range(3):
                for c in range(3):
                    ublocks[u, r, c] += blocks[p, c, r] if sw else blocks[p, r, c]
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
    """Per node the pairs of pairs_t that touch it, in pair order: (ptr (n+1,) uint64, nbr (2P,)
    uint32, pid (2P,)); nbr the other node of the pair (j for a pair (i, j) in row i, i in row j).
    Unsigned, so that the kernels index without numba's negative-index wraparound (half the
    time of the row products)."""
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
    nbr = np.empty(2 * P, np.uint32)
    pid = np.empty(2 * P, np.int64)
    q = 0
    for k in range(len(pairs_t)):
        pairs = pairs_t[k]
        for p in range(pairs.shape[0]):
            i, j = pairs[p, 0], pairs[p, 1]
            nbr[fill[i]] = j
            pid[fill[i]] = q
            fill[i] += 1
            nbr[fill[j]] = i
            pid[fill[j]] = q
            fill[j] += 1
            q += 1
    return ptr.astype(np.uint64), nbr, pid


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
    """Whether the first block is c·I (a candidate for the gathered parts; :func:`_iso_prefix`
    checks them all)."""
    b = blocks[0]
    return bool(b[0, 1] == 0.0 and b[0, 2] == 0.0 and b[1, 0] == 0.0 and b[1, 2] == 0.0 and b[2, 0] == 0.0
                and b[2, 1] == 0.0 and b[0, 0] == b[1, 1] == b[2, 2])


def _frozen(a) -> bool:
    """Whether a cannot change: read-only, and so is the array that owns its memory."""
    while isinstance(a, np.ndarray):
        if a.flags.writeable:
            return False
        if a.base is None:
            return True
        a = a.base
    return False


_ROWS_CACHE: dict = {}       # (ids and lengths of the gathered parts' pair arrays) → (copies, rows)
_FORM_CACHE: dict = {}       # (n, ids of frozen parts' arrays) → (the arrays, (K, ptr, nbr, cval))
_NO_ROWS: dict = {}          # n → (ptr, nbr, cval) of no gathered pairs


def _readonly(*arrays):
    for a in arrays:
        a.setflags(write=False)
    return arrays


_NO_PAIRS = _readonly(np.zeros((0, 2), np.int64), np.zeros((0, 3, 3)))


def _no_rows(n):
    rows = _NO_ROWS.get(n)
    if rows is None:
        if len(_NO_ROWS) > 16:
            _NO_ROWS.clear()
        rows = _NO_ROWS[n] = _readonly(np.zeros(n + 1, np.uint64), np.zeros(0, np.uint32), np.zeros(0))
    return rows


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


def _gather(parts, n):
    """(K, ptr, nbr, cval): the leading K parts whose blocks are all c·I, row by row
    (:func:`_build_rows`, c per row entry; K = 0: none)."""
    k = 0
    while k < len(parts) and _first_is_iso(parts[k][1]):
        k += 1
    if k:
        k, c = _iso_prefix(tuple(b for _, b in parts[:k]))
    if not k:
        return (0,) + _no_rows(n)
    ptr, nbr, pid = _rows_of([p for p, _ in parts[:k]], n)
    return (k,) + _readonly(ptr, nbr, _take(c, pid))     # read-only: one numba signature


def _gather_frozen(parts, n):
    """:func:`_gather` of the leading parts given as read-only arrays (:func:`_frozen`: the cells'
    edges and viscosity blocks, :meth:`cellshell.model.Cell.add`), which are taken as constant:
    built once, then reused while the same arrays come again. None if the first part is not."""
    m = 0
    while m < len(parts) and _frozen(parts[m][0]) and _frozen(parts[m][1]):
        m += 1
    if not m:
        return None
    key = (n,) + tuple((id(p), id(b)) for p, b in parts[:m])
    hit = _FORM_CACHE.get(key)
    if hit is not None and all(p is hp and b is hb for (p, b), (hp, hb) in zip(parts, hit[0])):
        return hit[1]
    form = _gather(parts[:m], n)
    if len(_FORM_CACHE) > 16:
        _FORM_CACHE.clear()
    _FORM_CACHE[key] = (list(parts[:m]), form)
    return form


class SolverForm:
    """Λ as :func:`pcg` runs on it (built once per matrix, :func:`solver_form`).

    The leading parts whose blocks are all c·I (the cells' cortex viscosity on their edges) are
    applied row by row, each row's pairs in pair order (``ptr``, ``nbr``, ``cval``: the same
    sums, without the scattered updates); the other parts as tuples of pair and block arrays,
    repeated node pairs summed in parts of ≥ MERGE_MIN blocks (contact friction). Either way
    each entry of Λ·v sums its terms in pair order, as :func:`matvec` does."""

    MERGE_MIN = 64

    def __init__(self, L: FrictionMatrix, merge: bool = True, gather: bool = True):
        n = L.diag.shape[0]
        parts, known = [], []     # known: the part's node pairs are distinct (FrictionMatrix.distinct)
        for (p, b), d in zip(L.parts, L.distinct):
            if len(p):
                parts.append((np.ascontiguousarray(p, dtype=np.int64), np.ascontiguousarray(b, dtype=np.float64)))
                known.append(d)
        k_iso = 0
        self.ptr, self.nbr, self.cval = _no_rows(n)
        if gather and parts:
            form = _gather_frozen(parts, n)
            if form is None:
                form = _gather(parts, n)
            k_iso, self.ptr, self.nbr, self.cval = form
        pairs, blocks = [], []
        for (p, b), d in zip(parts[k_iso:], known[k_iso:]):
            if merge and not d and len(p) >= self.MERGE_MIN and not _distinct(p, n):
                p, b = _merge_pairs(p, b, n)
            pairs.append(p)
            blocks.append(b)
        if not pairs:
            pairs, blocks = [_NO_PAIRS[0]], [_NO_PAIRS[1]]
        self.pairs, self.blocks = tuple(pairs), tuple(blocks)
        self.diag = np.ascontiguousarray(L.diag, dtype=np.float64)
        self.lr_u = np.ascontiguousarray(L.lr_u, dtype=np.float64)
        self.lr_c = np.ascontiguousarray(L.lr_c, dtype=np.float64)
        self.lr_lo, self.lr_hi = _rank_one_ranges(self.lr_u)

    def args(self) -> tuple:
        """The arrays of :func:`pcg_parts` and :func:`matvec_parts`, in their order."""
        return (self.diag, self.ptr, self.nbr, self.cval, self.pairs, self.blocks, self.lr_u, self.lr_c,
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


@njit(inline="always")
def _row_sum(ptr, nbr, cval, v, i, a0, a1, a2):
    """(a0, a1, a2) plus row i of the gathered c·I pairs' part of Λ·v: c(v_i − v_j) for each of its
    pairs in pair order (as :func:`matvec`, which for a pair (j, i) subtracts c(v_j − v_i): the
    same number, since IEEE subtraction and products are exact under negation)."""
    vi0, vi1, vi2 = v[i, 0], v[i, 1], v[i, 2]
    t = ptr[i]
    end = ptr[i + 1]
    while t < end:                     # unsigned t, j: no wraparound checks
        j = nbr[t]
        c = cval[t]
        a0 += c * (vi0 - v[j, 0])
        a1 += c * (vi1 - v[j, 1])
        a2 += c * (vi2 - v[j, 2])
        t += np.uint64(1)
    return a0, a1, a2


@njit
def _rows_product(ptr, nbr, cval, v, out):
    """out += the gathered c·I pairs' part of Λ·v, row by row (:func:`_row_sum`)."""
    for i in range(ptr.shape[0] - 1):
        out[i, 0], out[i, 1], out[i, 2] = _row_sum(ptr, nbr, cval, v, i, out[i, 0], out[i, 1], out[i, 2])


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
def matvec_parts(diag, ptr, nbr, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, v, out):
    """out = Λ·v on the solver's form (:class:`SolverForm`)."""
    for i in range(v.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = _diag_product(diag, i, v[i, 0], v[i, 1], v[i, 2])
    _rows_product(ptr, nbr, cval, v, out)
    _pairs_product(pairs_t, blocks_t, v, out)
    _rank_one_product(lr_u, lr_c, lr_lo, lr_hi, v, out)


@njit
def _has_pairs(pairs_t):
    for k in range(len(pairs_t)):
        if pairs_t[k].shape[0] > 0:
            return True
    return False


@njit
def _block_jacobi_parts(diag, ptr, nbr, cval, pairs_t, blocks_t):
    """:func:`_block_jacobi` on the solver's form (the same sums in the same order: D_i, then row
    i's c·I pairs, then the pair blocks part after part)."""
    n = diag.shape[0]
    if not _has_pairs(pairs_t):
        Minv = np.empty_like(diag)
        for i in range(n):
            _invert_row(diag, ptr, cval, i, Minv)
        return Minv
    M = diag.copy()
    for i in range(ptr.shape[0] - 1):
        t = ptr[i]
        while t < ptr[i + 1]:
            for a in range(3):
                M[i, a, a] += cval[t]
            t += np.uint64(1)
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


@njit(inline="always")
def _invert_row(diag, ptr, cval, i, Minv):
    """Minv[i] = (D_i + Σ_t c_t·I)⁻¹ over row i's gathered pairs (:func:`_invert_blocks`' cofactors)."""
    m00, m01, m02 = diag[i, 0, 0], diag[i, 0, 1], diag[i, 0, 2]
    m10, m11, m12 = diag[i, 1, 0], diag[i, 1, 1], diag[i, 1, 2]
    m20, m21, m22 = diag[i, 2, 0], diag[i, 2, 1], diag[i, 2, 2]
    t = ptr[i]
    end = ptr[i + 1]
    while t < end:
        c = cval[t]
        m00 += c
        m11 += c
        m22 += c
        t += np.uint64(1)
    _invert3(m00, m01, m02, m10, m11, m12, m20, m21, m22, Minv, i)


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
def pcg_parts(diag, ptr, nbr, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, b, v0, tol, max_iter):
    """:func:`pcg_kernel` on the solver's form (:class:`SolverForm`): the same operations in the
    same order, less products with exact zeros.

    A lone cell (no pair blocks besides the gathered c·I rows, at most one rank-one part) takes
    :func:`_pcg_rows`, three passes over the nodes per iteration; anything else the passes of
    :func:`matvec_parts`."""
    if not _has_pairs(pairs_t) and lr_c.shape[0] <= 1:
        return _pcg_rows(diag, ptr, nbr, cval, lr_u, lr_c, lr_lo, lr_hi, b, v0, tol, max_iter)
    n = b.shape[0]
    v = v0.copy()
    r = np.empty_like(b)
    matvec_parts(diag, ptr, nbr, cval, pairs_t, blocks_t, lr_u, lr_c, lr_lo, lr_hi, v, r)
    res = 0.0
    for i in range(n):
        for a in range(3):
            r[i, a] = b[i, a] - r[i, a]
            e = abs(r[i, a])
            if e > res:
                res = e
    if res < tol:
        return v, 0, res
    Minv = _block_jacobi_parts(diag, ptr, nbr, cval, pairs_t, blocks_t)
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
        _rows_product(ptr, nbr, cval, p, q)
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
def _is_diagonal(diag):
    """Whether every node block of diag has exact zeros off its diagonal (liquid drag only)."""
    for i in range(diag.shape[0]):
        if (diag[i, 0, 1] != 0.0 or diag[i, 0, 2] != 0.0 or diag[i, 1, 0] != 0.0 or diag[i, 1, 2] != 0.0
                or diag[i, 2, 0] != 0.0 or diag[i, 2, 1] != 0.0):
            return False
    return True


@njit(inline="always")
def _store_absmax(r, i, r0, r1, r2, res):
    """r[i] = (r0, r1, r2); returns max(res, |r0|, |r1|, |r2|) (the CG's max-norm residual)."""
    r[i, 0] = r0
    r[i, 1] = r1
    r[i, 2] = r2
    return max(res, abs(r0), abs(r1), abs(r2))


@njit(inline="always")
def _block_product(M, Mc, dd, i, v0, v1, v2):
    """M_i·v; with dd (M_i diagonal, exact zeros off it) the diagonal products alone, from the
    compact diagonals Mc (n, 3): the same numbers (a product with +0 adds nothing; only the sign
    of a zero result and the NaN of 0·∞ could differ)."""
    if dd:
        return Mc[i, 0] * v0, Mc[i, 1] * v1, Mc[i, 2] * v2
    return (M[i, 0, 0] * v0 + M[i, 0, 1] * v1 + M[i, 0, 2] * v2,
            M[i, 1, 0] * v0 + M[i, 1, 1] * v1 + M[i, 1, 2] * v2,
            M[i, 2, 0] * v0 + M[i, 2, 1] * v1 + M[i, 2, 2] * v2)


@njit(inline="always")
def _lambda_row(D, Dc, dd, ptr, nbr, cval, v, i):
    """(Λ_i − rank-one parts)·v: D_i v_i and row i's c·I pairs."""
    a0, a1, a2 = _block_product(D, Dc, dd, i, v[i, 0], v[i, 1], v[i, 2])
    return _row_sum(ptr, nbr, cval, v, i, a0, a1, a2)


@njit
def _pcg_rows(diag, ptr, nbr, cval, lr_u, lr_c, lr_lo, lr_hi, b, v0, tol, max_iter):
    """:func:`pcg_parts` for Λ = D + the gathered c·I rows + at most one rank-one part c·u·uᵀ (a
    lone cell): (v, iterations, max residual). Each row's arithmetic is that of the unfused
    loop, in passes over the nodes:

    0. the residual r = b − Λv₀ of the warm start (after u·v₀);
    1. q_i = D_i p_i + row i's c·I pairs + (c·u·p) u_i, and p·q;
    2. r −= αq, max |r|, z = M⁻¹r and r·z (the z of the last iteration is not used);
    3. v += αp (the previous p), p = z + βp and u·p; after the last iteration v += αp alone.

    With diagonal node blocks D_i (a free cell: liquid drag λ_l·A_i·I) M_i⁻¹ is diagonal too and
    both are kept and applied as their diagonals (:func:`_block_product`): smaller arrays, the
    same numbers.
    """
    n = b.shape[0]
    one = lr_c.shape[0] == 1
    lo = lr_lo[0] if one else 0
    hi = lr_hi[0] if one else 0
    c1 = lr_c[0] if one else 0.0
    u = lr_u[0] if one else np.zeros((0, 3))
    dd = _is_diagonal(diag)
    if dd:
        Dc = np.empty((n, 3))
        for i in range(n):
            Dc[i, 0] = diag[i, 0, 0]
            Dc[i, 1] = diag[i, 1, 1]
            Dc[i, 2] = diag[i, 2, 2]
    else:
        Dc = np.empty((0, 3))
    v = v0.copy()
    r = np.empty_like(b)
    # pass 0: r = b − Λv
    up = 0.0
    for i in range(lo, hi):
        up += u[i, 0] * v[i, 0] + u[i, 1] * v[i, 1] + u[i, 2] * v[i, 2]
    s = c1 * up
    res = 0.0
    for i in range(n):
        a0, a1, a2 = _lambda_row(diag, Dc, dd, ptr, nbr, cval, v, i)
        if lo <= i < hi:
            a0 += s * u[i, 0]
            a1 += s * u[i, 1]
            a2 += s * u[i, 2]
        res = _store_absmax(r, i, b[i, 0] - a0, b[i, 1] - a1, b[i, 2] - a2, res)
    if res < tol:
        return v, 0, res
    # block Jacobi: M_i⁻¹ by cofactors (:func:`_invert_row`; diagonal: its three diagonal entries)
    if dd:
        Minv = np.empty((0, 3, 3))
        Mc = np.empty((n, 3))
        for i in range(n):
            m00, m11, m22 = Dc[i, 0], Dc[i, 1], Dc[i, 2]
            t = ptr[i]
            while t < ptr[i + 1]:
                ct = cval[t]
                m00 += ct
                m11 += ct
                m22 += ct
                t += np.uint64(1)
            c00 = m11 * m22
            det = m00 * c00
            if det == 0.0 or not np.isfinite(det):
                Mc[i, 0] = 1.0
                Mc[i, 1] = 1.0
                Mc[i, 2] = 1.0
            else:
                inv = 1.0 / det
                Mc[i, 0] = c00 * inv
                Mc[i, 1] = (m00 * m22) * inv
                Mc[i, 2] = (m00 * m11) * inv
    else:
        Mc = np.empty((0, 3))
        Minv = np.empty_like(diag)
        for i in range(n):
            _invert_row(diag, ptr, cval, i, Minv)
    z = np.empty_like(v)
    p = np.empty_like(v)
    q = np.empty_like(v)
    rz = 0.0
    up = 0.0
    for i in range(n):
        r0, r1, r2 = r[i, 0], r[i, 1], r[i, 2]
        z0, z1, z2 = _block_product(Minv, Mc, dd, i, r0, r1, r2)
        p[i, 0] = z0
        p[i, 1] = z1
        p[i, 2] = z2
        rz += r0 * z0 + r1 * z1 + r2 * z2
        if lo <= i < hi:
            up += u[i, 0] * z0 + u[i, 1] * z1 + u[i, 2] * z2
    it = 0
    while it < max_iter:
        it += 1
        # pass 1: q = Λp, p·q
        s = c1 * up
        pq = 0.0
        for i in range(n):
            a0, a1, a2 = _lambda_row(diag, Dc, dd, ptr, nbr, cval, p, i)
            if lo <= i < hi:
                a0 += s * u[i, 0]
                a1 += s * u[i, 1]
                a2 += s * u[i, 2]
            q[i, 0] = a0
            q[i, 1] = a1
            q[i, 2] = a2
            pq += p[i, 0] * a0 + p[i, 1] * a1 + p[i, 2] * a2
        if pq <= 0.0 or not np.isfinite(pq):
            return v, it, np.inf
        alpha = rz / pq
        # pass 2: r, max |r|, z = M⁻¹r, r·z
        res = 0.0
        rz_new = 0.0
        for i in range(n):
            r0 = r[i, 0] - alpha * q[i, 0]
            r1 = r[i, 1] - alpha * q[i, 1]
            r2 = r[i, 2] - alpha * q[i, 2]
            res = _store_absmax(r, i, r0, r1, r2, res)
            z0, z1, z2 = _block_product(Minv, Mc, dd, i, r0, r1, r2)
            z[i, 0] = z0
            z[i, 1] = z1
            z[i, 2] = z2
            rz_new += r0 * z0 + r1 * z1 + r2 * z2
        if res < tol:
            for i in range(n):
                v[i, 0] += alpha * p[i, 0]
                v[i, 1] += alpha * p[i, 1]
                v[i, 2] += alpha * p[i, 2]
            break
        beta = rz_new / rz
        rz = rz_new
        # pass 3: v += αp, p = z + βp, u·p
        up = 0.0
        for i in range(n):
            p0, p1, p2 = p[i, 0], p[i, 1], p[i, 2]
            v[i, 0] += alpha * p0
            v[i, 1] += alpha * p1
            v[i, 2] += alpha * p2
            p0 = z[i, 0] + beta * p0
            p1 = z[i, 1] + beta * p1
            p2 = z[i, 2] + beta * p2
            p[i, 0] = p0
            p[i, 1] = p1
            p[i, 2] = p2
            if lo <= i < hi:
                up += u[i, 0] * p0 + u[i, 1] * p1 + u[i, 2] * p2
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
