"""The friction (resistance) matrix Λ of the overdamped equation Λ·v = F (S26–S28).

Λ is kept in block form, which is how every dissipative term produces it:

* ``diag``  (N, 3, 3): per-node blocks D_i, e.g. liquid drag λ_l·A_i·I (S20–S21), wall and
  pipette drag (S32), contact drag against a rigid body that does not move.
* pair blocks B_p (P, 3, 3) between nodes (i_p, j_p): a dissipative force B_p·(v_j − v_i) on i
  and B_p·(v_i − v_j) on j, i.e. Λ_ii += B, Λ_jj += B, Λ_ij −= B, Λ_ji −= B (S28). Cortex
  viscosity (S22) and contact friction (S23–S25) are of this form.

With every D_i and B_p symmetric positive semi-definite (and Σ D_i positive definite for a
free body) Λ is symmetric positive definite. :class:`FrictionBuilder` collects the pieces of
one time step; :meth:`FrictionBuilder.build` hands them as a :class:`FrictionMatrix` (the pair
blocks in the parts the terms added, concatenated only on use) to the numba PCG
(:mod:`cellshell.solver.pcg`), which applies Λ without forming the 3N×3N CSR;
:meth:`FrictionMatrix.to_csr` forms it for checks against scipy.

Linearly implicit step (``solver.scheme: implicit``, :mod:`cellshell.solver.integrate`). The
system solved is then (Λ + Δt·H)·v = F(x), H a positive semi-definite part of the Hessian of the
stiff energies. The builder carries h = Δt (0 for the explicit scheme); a term adds h·H in the
same block forms (node blocks, pair blocks) or, for the volume term, as a rank-one part
c·u·uᵀ (c = h·K/V*, u = ∂V/∂x of one cell, S18), which the PCG applies matrix-free. The
contact terms have their own switch (``contact.implicit``) and use the step ``dt``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def _as_array(a, dtype, tail: tuple) -> np.ndarray:
    """a as a C-contiguous array of dtype and shape (-1, *tail); a itself if it is one already."""
    if (isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == 1 + len(tail)
            and a.shape[1:] == tail and a.flags.c_contiguous):
        return a
    return np.ascontiguousarray(a, dtype=dtype).reshape((-1,) + tail)


class FrictionMatrix:
    """Assembled block form of Λ (+ h·H). Shapes: diag (N,3,3), pairs (P,2) int64, blocks (P,3,3),
    rank-one parts lr_u (M,N,3) with coefficients lr_c (M,): Λ += Σ_m lr_c[m]·u_m·u_mᵀ.

    :meth:`FrictionBuilder.build` passes the pair blocks as the parts the terms added
    (``parts``: a list of (pairs, blocks); ``distinct``: per part whether its node pairs are
    distinct); ``pairs`` and ``blocks`` are their concatenation, formed on first use only (the
    PCG reads the parts, :mod:`cellshell.solver.pcg`)."""

    def __init__(self, diag, pairs=None, blocks=None, lr_u=None, lr_c=None, parts=None, distinct=None):
        self.diag = diag
        if parts is None:
            if pairs is None:
                pairs, blocks = np.zeros((0, 2), np.int64), np.zeros((0, 3, 3))
            parts = [(pairs, blocks)] if len(pairs) else []
        self.parts = list(parts)
        # per part: no node pair repeats in it (the PCG then need not merge it)
        self.distinct = list(distinct) if distinct is not None else [False] * len(self.parts)
        self._pairs, self._blocks = pairs, blocks
        if lr_u is None:
            lr_u, lr_c = np.zeros((0, diag.shape[0], 3)), np.zeros(0)
        self.lr_u, self.lr_c = lr_u, lr_c
        self._solver_form = None   # the PCG's form of the blocks (cellshell.solver.pcg)

    def _concatenate(self) -> None:
        if not self.parts:
            self._pairs, self._blocks = np.zeros((0, 2), np.int64), np.zeros((0, 3, 3))
        elif len(self.parts) == 1:
            self._pairs, self._blocks = self.parts[0]
        else:
            self._pairs = np.concatenate([p for p, _ in self.parts])
            self._blocks = np.concatenate([b for _, b in self.parts])

    @property
    def pairs(self) -> np.ndarray:
        if self._pairs is None:
            self._concatenate()
        return self._pairs

    @property
    def blocks(self) -> np.ndarray:
        if self._blocks is None:
            self._concatenate()
        return self._blocks

    @property
    def n_nodes(self) -> int:
        return self.diag.shape[0]

    def to_csr(self) -> sp.csr_matrix:
        """The 3N×3N matrix as scipy CSR (for tests, benchmarks and spsolve checks)."""
        n = self.n_nodes
        rows, cols, vals = [], [], []
        r3 = np.arange(3)
        ii, jj = np.meshgrid(r3, r3, indexing="ij")
        node = np.arange(n)
        rows.append((3 * node[:, None, None] + ii).ravel())
        cols.append((3 * node[:, None, None] + jj).ravel())
        vals.append(self.diag.ravel())
        if len(self.pairs):
            pi, pj = self.pairs[:, 0], self.pairs[:, 1]
            for a, b, s in ((pi, pi, 1.0), (pj, pj, 1.0), (pi, pj, -1.0), (pj, pi, -1.0)):
                rows.append((3 * a[:, None, None] + ii).ravel())
                cols.append((3 * b[:, None, None] + jj).ravel())
                vals.append(s * self.blocks.ravel())
        m = sp.coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * n, 3 * n)
        ).tocsr()
        for u, c in zip(self.lr_u, self.lr_c):
            u = sp.csr_matrix(u.reshape(-1, 1))
            m = m + c * (u @ u.T)
        return m.tocsr()


class FrictionBuilder:
    """Collects Λ's blocks during one step.

    ``diag`` is writable directly (``fb.diag[i] += block``) or via :meth:`add_diag`;
    pair blocks are appended with :meth:`add_pairs`. All blocks in kPa·s·µm² / µm = nN·s/µm.
    """

    def __init__(self, n_nodes: int, dt: float = 0.0, implicit: bool = False):
        self.diag = np.zeros((n_nodes, 3, 3))
        self.dt = float(dt)                        # s: the step being taken (0: none)
        self.h = self.dt if implicit else 0.0      # s: the cell terms' implicit step (solver.scheme)
        self._pairs: list[np.ndarray] = []
        self._blocks: list[np.ndarray] = []
        self._distinct: list[bool] = []
        self._lr_u: list[np.ndarray] = []
        self._lr_c: list[float] = []

    def add_diag(self, nodes: np.ndarray, blocks: np.ndarray) -> None:
        """D_i += blocks for i in nodes. nodes (M,) int, blocks (M,3,3) symmetric PSD."""
        np.add.at(self.diag, np.asarray(nodes, dtype=np.int64), blocks)

    def add_pairs(self, pairs: np.ndarray, blocks: np.ndarray, distinct: bool = False) -> None:
        """Append pair blocks. pairs (P,2) int64 node indices, blocks (P,3,3) symmetric PSD;
        ``distinct``: the caller guarantees that no node pair repeats in them (neither (i, j) nor
        (j, i)), so the PCG need not merge them.

        Arrays already in that form are kept as they are (no copy, no new view): read-only ones
        (a cell's edges and viscosity blocks) are taken as constant by the PCG, which then builds
        its row structure for them once (:func:`cellshell.solver.pcg.SolverForm`)."""
        pairs = _as_array(pairs, np.int64, (2,))
        blocks = _as_array(blocks, np.float64, (3, 3))
        if len(pairs) != len(blocks):
            raise ValueError("pairs and blocks differ in length")
        if len(pairs):
            self._pairs.append(pairs)
            self._blocks.append(blocks)
            self._distinct.append(bool(distinct))

    def add_rank_one(self, u: np.ndarray, c: float) -> None:
        """Λ += c·u·uᵀ for u (N,3) and c ≥ 0 in nN·s/µm per (unit of u)²; :meth:`build` copies u."""
        if c < 0.0:
            raise ValueError("a rank-one part must be positive semi-definite (c >= 0)")
        if c > 0.0:
            self._lr_u.append(np.asarray(u, dtype=np.float64))
            self._lr_c.append(float(c))

    def build(self) -> FrictionMatrix:
        """The matrix of this step; the pair blocks stay in the parts they were added in (no
        copy: the PCG reads them part by part, :attr:`FrictionMatrix.pairs` concatenates on use)."""
        parts = list(zip(self._pairs, self._blocks))
        if self._lr_u:
            return FrictionMatrix(self.diag, None, None, np.array(self._lr_u, dtype=np.float64),  # a copy
                                  np.array(self._lr_c), parts=parts, distinct=self._distinct)
        return FrictionMatrix(self.diag, parts=parts, distinct=self._distinct)
