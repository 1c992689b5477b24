"""Broad phase: candidate triangle pairs between different bodies (uniform grid / cell list).

Each triangle's axis-aligned bounding box is inflated by ``(margin + skin)/2`` on every side, so
two inflated boxes overlap iff the boxes of the triangles are closer than margin + skin (in every
axis). Boxes are binned into a uniform grid whose cell edge is the largest inflated box edge, so
a box covers at most 2 cells per axis; the (cell, face) entries are sorted by cell and every pair
of entries in a cell with different bodies and overlapping boxes is reported once — in the cell
that contains the lower corner of the two boxes' intersection. Cost O(F) for meshes of roughly
uniform triangle size.

Verlet-style reuse (:class:`ContactDetector`): the list built with margin + skin stays a superset
of the pairs within ``margin`` while no node has moved more than skin/2 since the build (each
box then moves by ≤ skin/2, the gap between two boxes changes by ≤ skin).

Choosing ``margin``: two interpenetrating surfaces (approach δ > 0) have their triangles up to
≈ δ apart (each lies inside the other body), and adhesion acts up to a gap of h0 (geometric
mode) or −δ_min (full mode, ``ContactLaw.min_delta``, can exceed h0). So margin ≥ h0 + the
largest expected overlap (e.g. h0 + 0.1 µm); the pair kernel itself has no range cut.
"""

from __future__ import annotations

import numpy as np

from cellshell._numba import njit


@njit
def _boxes(x, faces, pad):
    nf = faces.shape[0]
    lo = np.empty((nf, 3))
    hi = np.empty((nf, 3))
    for f in range(nf):
        for d in range(3):
            a = x[faces[f, 0], d]
            b = x[faces[f, 1], d]
            c = x[faces[f, 2], d]
            lo[f, d] = min(a, b, c) - pad
            hi[f, d] = max(a, b, c) + pad
    return lo, hi


@njit
def _grid_pairs(lo, hi, face_body):
    nf = lo.shape[0]
    if nf == 0:
        return np.zeros((0, 2), np.int64)
    h = 0.0
    org = np.empty(3)
    top = np.empty(3)
    for d in range(3):
        org[d] = lo[0, d]
        top[d] = hi[0, d]
    for f in range(nf):
        for d in range(3):
            h = max(h, hi[f, d] - lo[f, d])
            org[d] = min(org[d], lo[f, d])
            top[d] = max(top[d], hi[f, d])
    h = h * (1.0 + 1e-9) + 1e-300
    dims = np.empty(3, np.int64)
    for d in range(3):
        dims[d] = int((top[d] - org[d]) / h) + 1
    # entries: up to 8 cells per face
    keys = np.empty(8 * nf, np.int64)
    vals = np.empty(8 * nf, np.int64)
    ne = 0
    for f in range(nf):
        i0 = int((lo[f, 0] - org[0]) / h)
        j0 = int((lo[f, 1] - org[1]) / h)
        k0 = int((lo[f, 2] - org[2]) / h)
        i1 = min(int((hi[f, 0] - org[0]) / h), dims[0] - 1)
        j1 = min(int((hi[f, 1] - org[1]) / h), dims[1] - 1)
        k1 = min(int((hi[f, 2] - org[2]) / h), dims[2] - 1)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for k in range(k0, k1 + 1):
                    keys[ne] = (i * dims[1] + j) * dims[2] + k
                    vals[ne] = f
                    ne += 1
    keys = keys[:ne]
    vals = vals[:ne]
    order = np.argsort(keys, kind="mergesort")
    keys = keys[order]
    vals = vals[order]
    # two passes over cells: count, then fill
    out = np.empty((0, 2), np.int64)
    for phase in range(2):
        cnt = 0
        s = 0
        while s < ne:
            e = s
            while e < ne and keys[e] == keys[s]:
                e += 1
            key = keys[s]
            ci = key // (dims[1] * dims[2])
            cj = (key // dims[2]) % dims[1]
            ck = key % dims[2]
            for u in range(s, e):
                fu = vals[u]
                for v in range(u + 1, e):
                    fv = vals[v]
                    if face_body[fu] == face_body[fv]:
                        continue
                    ok = True
                    for d in range(3):
                        if lo[fu, d] > hi[fv, d] or lo[fv, d] > hi[fu, d]:
                            ok = False
                            break
                    if not ok:
                        continue
                    # report in the cell holding the lower corner of the intersection box
                    if int((max(lo[fu, 0], lo[fv, 0]) - org[0]) / h) != ci:
                        continue
                    if int((max(lo[fu, 1], lo[fv, 1]) - org[1]) / h) != cj:
                        continue
                    if int((max(lo[fu, 2], lo[fv, 2]) - org[2]) / h) != ck:
                        continue
                    if phase == 1:
                        out[cnt, 0] = min(fu, fv)
                        out[cnt, 1] = max(fu, fv)
                    cnt += 1
            s = e
        if phase == 0:
            out = np.empty((cnt, 2), np.int64)
    return out


@njit
def _near_other_bodies(lo, hi, face_body, n_bodies):
    """Indices of the faces whose box overlaps the bounding box of another body's boxes (the
    only faces that can pair with one: every face's box lies inside its body's)."""
    nf = lo.shape[0]
    blo = np.full((n_bodies, 3), np.inf)
    bhi = np.full((n_bodies, 3), -np.inf)
    for f in range(nf):
        b = face_body[f]
        for d in range(3):
            blo[b, d] = min(blo[b, d], lo[f, d])
            bhi[b, d] = max(bhi[b, d], hi[f, d])
    keep = np.empty(nf, np.int64)
    k = 0
    for f in range(nf):
        bf = face_body[f]
        for b in range(n_bodies):
            if b == bf:
                continue
            ok = True
            for d in range(3):
                if lo[f, d] > bhi[b, d] or blo[b, d] > hi[f, d]:
                    ok = False
                    break
            if ok:
                keep[k] = f
                k += 1
                break
    return keep[:k]


def find_pairs(x, faces, face_body, margin) -> np.ndarray:
    """Face pairs (P, 2) int64 (f < g, different bodies) whose bounding boxes are closer than
    ``margin`` (µm) in every axis. x (N, 3) µm, faces (F, 3), face_body (F,). Sorted rows.
    Only the faces whose box reaches another body's bounding box enter the grid (in a doublet
    those near the contact): the same pairs."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    face_body = np.ascontiguousarray(face_body, dtype=np.int64)
    lo, hi = _boxes(x, faces, 0.5 * float(margin))
    if len(faces):
        keep = _near_other_bodies(lo, hi, face_body, int(face_body.max()) + 1)
        p = _grid_pairs(np.ascontiguousarray(lo[keep]), np.ascontiguousarray(hi[keep]),
                        np.ascontiguousarray(face_body[keep]))
        p = keep[p] if len(p) else p
    else:
        p = np.zeros((0, 2), np.int64)
    if len(p):
        p = p[np.lexsort((p[:, 1], p[:, 0]))]
    return p


@njit
def _moved_beyond(x, x_ref, lim2):
    """True if some node of x is farther than √lim2 from its place in x_ref."""
    for i in range(x.shape[0]):
        d0 = x[i, 0] - x_ref[i, 0]
        d1 = x[i, 1] - x_ref[i, 1]
        d2 = x[i, 2] - x_ref[i, 2]
        if d0 * d0 + d1 * d1 + d2 * d2 > lim2:
            return True
    return False


class ContactDetector:
    """Verlet-style candidate list: rebuilds (with margin + skin) only when a node has moved more
    than skin/2 since the last build, the node array's shape or the faces changed, or a call
    needs a larger margin than the list was built with. margin, skin µm (margin is the floor of
    the margin a call may ask for). ``n_builds`` counts rebuilds."""

    GROW = 1.25      # a list rebuilt for a larger margin gets this much more, so it is not rebuilt each step

    def __init__(self, margin: float, skin: float = 0.1):
        if margin < 0 or skin < 0:
            raise ValueError("margin and skin must be >= 0")
        self.margin, self.skin = float(margin), float(skin)
        self._x_ref = None
        self._faces_ref = None
        self._pairs = np.zeros((0, 2), np.int64)
        self._built = 0.0
        self._faces_in = np.zeros(0, np.int64)
        self.n_builds = 0

    @property
    def built_margin(self) -> float:
        """The margin (µm) the present list is valid for (0 before the first build)."""
        return self._built

    @property
    def faces_in_list(self) -> np.ndarray:
        """The faces of the present list's pairs (sorted, unique)."""
        return self._faces_in

    def needs_rebuild(self, x, faces) -> bool:
        if self._x_ref is None or self._x_ref.shape != np.shape(x):
            return True
        if self._faces_ref.shape != np.shape(faces) or not np.array_equal(self._faces_ref, faces):
            return True
        return _moved_beyond(np.ascontiguousarray(x, dtype=np.float64), self._x_ref, (0.5 * self.skin) ** 2)

    def pairs(self, x, faces, face_body, need: float = 0.0) -> np.ndarray:
        """Candidate face pairs (P, 2) int64 within max(margin, need) µm (superset)."""
        x = np.asarray(x, dtype=np.float64)
        m = max(self.margin, float(need))
        grow = m > self._built
        if grow or self.needs_rebuild(x, faces):
            if grow and self._x_ref is not None:
                m *= self.GROW
            self._built = m
            self._pairs = find_pairs(x, faces, face_body, m + self.skin)
            self._faces_in = np.unique(self._pairs)
            self._x_ref = x.copy()
            self._faces_ref = np.array(faces, dtype=np.int64, copy=True)
            self.n_builds += 1
        return self._pairs


__all__ = ["find_pairs", "ContactDetector"]
