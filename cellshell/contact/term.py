"""Simulation terms for Maugis–Dugdale contact (S1–S6, S23–S25): between the cells of a system
(:class:`CellCellContact`), between the cells and a rigid plane (:class:`PlaneContact`) and
between the cells and a rigid bead (:class:`BeadContact`).

Each step: curvature sphere per triangle, candidate face pairs from the Verlet-style detector
(margin h0 + overlap, or h + 2·b_max for the local law; skin ``contact.skin``), the MD pair
forces with contact friction into the friction matrix, and the per-node contact area A_c,i
(µm²) and area-weighted contact normal, kept on the term for the observers (contact area,
contact axis, "nodes with zero contact area" of the DPA pull).
"""

from __future__ import annotations

import math

import numpy as np

from cellshell._numba import njit

from cellshell.contact import ContactDetector, Plane, cell_contact, triangle_curvature
from cellshell.contact.local_law import MODE_LOCAL
from cellshell.contact.pairs import PairBuffers, cap_height_max


def mean_edge_length(mesh) -> float:
    """Mean edge length ℓ (µm) of a mesh's vertices."""
    e = mesh.edges
    return float(np.linalg.norm(mesh.vertices[e[:, 1]] - mesh.vertices[e[:, 0]], axis=1).mean())


@njit
def remove_rigid_residual(x, Fc) -> None:
    """Remove in place the net force and torque of internal forces Fc (N, 3) nN at x (N, 3) µm:
    Fc_i −= m_i(f + ω × (x_i − x̄)), m_i = |Fc_i|, x̄ the m-weighted centre, with f and ω such that
    Σ Fc = 0 and Σ (x_i − x̄) × Fc_i = 0 (ω by least squares: collinear points leave the torque
    about their line). The local law's pair forces balance over the tiling of a contact, not pair
    by pair (:func:`cellshell.contact.local_law.add_face_forces`); their residual would drive the
    rigid and rolling modes of a doublet, which a liquid cortex does not resist."""
    n = Fc.shape[0]
    m = np.zeros(n)
    M = 0.0
    nz = 0
    fs = np.zeros(3)
    c = np.zeros(3)
    for i in range(n):
        mi = math.sqrt(Fc[i, 0] ** 2 + Fc[i, 1] ** 2 + Fc[i, 2] ** 2)
        if mi > 0.0:
            m[i] = mi
            M += mi
            nz += 1
            for d in range(3):
                fs[d] += Fc[i, d]
                c[d] += mi * x[i, d]
    if nz < 3:
        return
    for d in range(3):
        c[d] /= M
    I = np.zeros((3, 3))
    tq = np.zeros((3, 1))
    for i in range(n):
        if m[i] == 0.0:
            continue
        r0, r1, r2 = x[i, 0] - c[0], x[i, 1] - c[1], x[i, 2] - c[2]
        rr = r0 * r0 + r1 * r1 + r2 * r2
        r = (r0, r1, r2)
        for a in range(3):
            for b in range(3):
                I[a, b] += m[i] * ((rr if a == b else 0.0) - r[a] * r[b])
        tq[0, 0] += r1 * Fc[i, 2] - r2 * Fc[i, 1]
        tq[1, 0] += r2 * Fc[i, 0] - r0 * Fc[i, 2]
        tq[2, 0] += r0 * Fc[i, 1] - r1 * Fc[i, 0]
    om = np.linalg.lstsq(I, tq)[0][:, 0]
    for i in range(n):
        if m[i] == 0.0:
            continue
        r0, r1, r2 = x[i, 0] - c[0], x[i, 1] - c[1], x[i, 2] - c[2]
        s = m[i]
        Fc[i, 0] -= s * (fs[0] / M + om[1] * r2 - om[2] * r1)
        Fc[i, 1] -= s * (fs[1] / M + om[2] * r0 - om[0] * r2)
        Fc[i, 2] -= s * (fs[2] / M + om[0] * r1 - om[1] * r0)


def remove_tangential_residual(Fc, n, nodes=None) -> None:
    """Remove in place the net force of wall forces Fc (N, 3) nN along the wall (normal n):
    Fc_i −= m_i f_t/Σm, m_i = |Fc_i|. A flat wall at rest pushes along its normal only; the
    local law's face tractions sum to it only over the tiling (:func:`remove_rigid_residual`).
    ``nodes``: the only rows that can be nonzero (default: all)."""
    idx = np.arange(len(Fc)) if nodes is None else np.asarray(nodes)
    f = Fc[idx]
    m = np.sqrt((f * f).sum(axis=1))
    M = m.sum()
    if M <= 0.0:
        return
    s = f.sum(axis=0)
    Fc[idx] -= (m / M)[:, None] * (s - np.dot(s, n) * n)[None, :]


class CellCellContact:
    """MD contact among ``cells`` (a list of :class:`cellshell.model.Cell` in one node array).

    E_cc kPa and nu_cc: contact stiffness of each cell (Ê from S2); w nN/µm; h0 µm; lambda_n,
    lambda_t kPa·s/µm (S25); skin µm; quadrature "exact" | "gauss7" (:mod:`.pairs`); md_mode
    "local" (:mod:`.local_law`, range h = max(h0, h0_edge·ℓ), ℓ the mean edge length, and with
    ``implicit`` the contact stiffness linearly implicit with the step of the friction builder)
    or "geometric" | "full" (sphere model, range h0). Candidate pairs are searched within h0 + ``overlap`` (µm) for the sphere model
    (two overlapping spheres have interacting triangles up to δ apart) and within h + 2·b_max
    for the local law (b_max the largest cap height of the rounded triangles, re-evaluated at
    every step). ``frame`` (local law): "axis" measures every pair's gap of two cells along the
    line of their node centroids, "spheres" along the line of the triangles' sphere centres
    (:mod:`.pairs`, step 1).

    ``R_max`` (µm) caps each triangle's curvature-sphere radius (the kernels' κ floor is
    1/R_max). Between flattened triangles the sphere–sphere Hertz pressure vanishes like
    Ê·√(δ/R̂) while the Dugdale traction stays σ0, so with an uncapped radius a flattened contact
    interpenetrates (0.19 µm in the centre of a Table 1 doublet at 2562 vertices, against 0.055 µm
    with R_max = R) instead of staying the thin layer the paper requires ("normal elastic
    compression ≪ t_c"). The default R_max = R treats a flattened cortex triangle like a patch
    of the undeformed cell.
    """

    GUARD = 0.02    # µm added to the local law's search margin h + 2·b_max (rounding of the boxes)

    def __init__(self, cells, E_cc: float, nu_cc: float, w: float, h0: float, lambda_n: float,
                 lambda_t: float, skin: float = 0.1, md_mode: str = "geometric", overlap: float = 0.5,
                 R_max: float = 1e3, quadrature: str = "exact", h0_edge: float = 0.0,
                 implicit: bool = False, frame: str = "axis", limit: float = 2.0):
        self.cells = cells
        self.faces = np.ascontiguousarray(np.concatenate([c.faces for c in cells]))
        self.face_body = np.concatenate([np.full(len(c.faces), b, np.int64) for b, c in enumerate(cells)])
        self.E_body = np.full(len(cells), float(E_cc))
        self.nu_body = np.full(len(cells), float(nu_cc))
        self.w, self.h0 = float(w), float(h0)
        self.lambda_n, self.lambda_t = float(lambda_n), float(lambda_t)
        self.md_mode, self.quadrature = md_mode, quadrature
        # local law: flat triangles keep their gap (κ floor 1e-3/µm) and get the repulsion of
        # R_max; the sphere model floors the sphere itself at 1/R_max
        self.kappa_min = 1e-3 if md_mode == "local" else 1.0 / float(R_max)
        self.kappa_rep = 1.0 / float(R_max)
        self.edge = max(mean_edge_length(c.ref) for c in cells)
        # the range of the law: h0, or for the local law at least h0_edge mean edge lengths
        self.h = max(self.h0, float(h0_edge) * self.edge) if md_mode == "local" else self.h0
        self.implicit = bool(implicit) and md_mode == "local"
        if frame not in ("axis", "spheres"):
            raise ValueError(f"frame must be 'axis' or 'spheres', not {frame!r}")
        self.axis_frame = frame == "axis" and md_mode == "local"
        self.limit = float(limit or 0.0) if md_mode == "local" else 0.0    # cap limit c (0 = none)
        # margin: the sphere model's discs reach triangles up to its spheres' overlap apart
        # (h0 + overlap); the local law's gap is that of the rounded triangles, whose caps reach
        # b beyond the flat ones, so it asks for h + 2·b_max (+ GUARD) at every step
        local = md_mode == "local"
        self.detector = ContactDetector(margin=self.h + (self.GUARD if local else overlap), skin=skin)
        n = sum(c.n for c in cells)
        self.node_area = np.zeros(n)
        self.node_normal = np.zeros((n, 3))
        self.stats = None
        self._buffers = PairBuffers()       # the pair kernel's sphere table and records, reused

    @classmethod
    def from_config(cls, cells, contact) -> "CellCellContact":
        """From the ``contact`` section."""
        R_max = contact.R_max if contact.R_max is not None else cells[0].material.R
        local = contact.model == "local"
        return cls(cells, contact.E_cc, contact.nu_cc, contact.w, contact.h0, contact.lambda_n,
                   contact.lambda_t, contact.skin, md_mode="local" if local else "geometric",
                   R_max=R_max, quadrature=contact.quadrature, h0_edge=contact.h0_edge,
                   implicit=contact.implicit, frame=contact.frame,
                   limit=contact.cap_limit)

    def candidates(self, x):
        """(pairs (P, 2), κ (F,) 1/µm): the candidate face pairs and the curvatures they need
        (NaN for the faces of no pair).

        Local law: the search margin h + 2·b_max + GUARD takes b_max over the faces that can be
        near contact. While the detector's list stays valid (no node moved more than skin/2),
        those are the faces of its pairs: every other face is farther than the list's margin
        from each face of another body, so only the list's faces get κ and caps (~10 % of a
        doublet's faces). A list about to be rebuilt (first call, a node moved too far) takes
        b_max over all faces, and so does the list rebuilt for a larger margin."""
        if self.md_mode == "local":
            det = self.detector
            if det.built_margin > 0.0 and not det.needs_rebuild(x, self.faces):
                kappa = triangle_curvature(x, self.faces, only=det.faces_in_list, limit=self.limit)
                need = self.h + 2.0 * cap_height_max(x, self.faces, kappa, self.kappa_min) + self.GUARD
                if need <= det.built_margin:
                    return det.pairs(x, self.faces, self.face_body, need), kappa
            kappa = triangle_curvature(x, self.faces, limit=self.limit)
            need = self.h + 2.0 * cap_height_max(x, self.faces, kappa, self.kappa_min) + self.GUARD
            return det.pairs(x, self.faces, self.face_body, need), kappa
        pairs = self.detector.pairs(x, self.faces, self.face_body)
        return pairs, triangle_curvature(x, self.faces, only=pairs)

    def add(self, x, F, fb, t) -> None:
        self.forces(x, F, fb, *self.candidates(x))

    def forces(self, x, F, fb, pairs, kappa) -> None:
        """Contact forces (nN) of the candidate pairs into F, friction blocks into fb, node areas
        and normals onto the term."""
        self.node_area = np.zeros(len(x))
        self.node_normal = np.zeros((len(x), 3))
        Fc = np.zeros_like(F)
        self.stats = cell_contact(x, self.faces, self.face_body, kappa, pairs, self.E_body, self.nu_body,
                                  self.w, self.h, self.lambda_n, self.lambda_t, F=Fc, fric=fb,
                                  node_area=self.node_area, node_normal=self.node_normal,
                                  md_mode=self.md_mode, kappa_min=self.kappa_min,
                                  quadrature=self.quadrature,
                                  dt_stiff=fb.dt if (self.implicit and fb is not None) else 0.0,
                                  kappa_rep=self.kappa_rep, buffers=self._buffers,
                                  centroids=self.centroids(x) if self.axis_frame else None)
        if self.md_mode == "local":
            remove_rigid_residual(x, Fc)
        F += Fc

    def centroids(self, x) -> np.ndarray:
        """(n_cells, 3) µm: each cell's node centroid, whose lines give the axis frame."""
        return np.array([c.centroid(x) for c in self.cells])

    def contact_area(self, cell) -> float:
        """A_c of one cell: the sum of its nodes' contact areas (µm²)."""
        return float(self.node_area[cell.nodes].sum())


def plane_law(contact, cell, w: float) -> tuple[dict, float]:
    """Keyword arguments of :class:`cellshell.contact.Plane` for the law of a ``contact`` config
    section against a rigid plane with adhesion w (nN/µm), and the range h (µm) it uses: as for
    cell–cell contact, the local law's h = max(h0, h0_edge·ℓ) (ℓ the cell's mean edge length),
    its stiffness linearly implicit (``contact.implicit``)."""
    local = contact.model == "local"
    h = max(contact.h0, contact.h0_edge * mean_edge_length(cell.ref)) if local else contact.h0
    R_max = contact.R_max if contact.R_max is not None else cell.material.R
    return dict(w_background=w, h0=h, lambda_n=contact.lambda_n, lambda_t=contact.lambda_t,
                md_mode="local" if local else "geometric", quadrature=contact.quadrature,
                kappa_min=1e-3 if local else 1.0 / R_max, kappa_rep=1.0 / R_max,
                implicit=local and contact.implicit, limit=contact.cap_limit), h


def faces_within_reach(x, faces, d, reach: float, kappa_min: float, pre_margin: float, limit: float = 0.0):
    """(face indices, κ (F,) 1/µm of those faces) of the faces whose distance d (F,) µm to a rigid
    wall is below its ``reach`` (µm) plus twice the largest cap height b of the nearby rounded
    triangles (+ GUARD): the candidates of a wall contact. Faces within reach + ``pre_margin``
    are looked at first; if their caps reach beyond it (2b + GUARD > pre_margin) all faces are.
    ``limit``: the cap limit c of :func:`triangle_curvature` (0 = none)."""
    near = np.flatnonzero(d < reach + pre_margin)
    kappa = triangle_curvature(x, faces, only=near, limit=limit)
    b = cap_height_max(x, faces, kappa, kappa_min)
    if 2.0 * b + CellCellContact.GUARD > pre_margin:
        kappa = triangle_curvature(x, faces, limit=limit)
        b = cap_height_max(x, faces, kappa, kappa_min)
        near = np.arange(len(faces))
    return near[d[near] < reach + 2.0 * b + CellCellContact.GUARD], kappa


class _ToPlateNode:
    """Friction-builder view that turns a plane's diagonal blocks on cell nodes i into pair
    blocks (i, node): friction on the velocity relative to a moving plate (S25)."""

    def __init__(self, fb, node: int):
        self.fb, self.node = fb, int(node)
        self.dt = fb.dt

    def add_diag(self, nodes, blocks) -> None:
        nodes = np.asarray(nodes, np.int64)
        self.fb.add_pairs(np.column_stack([nodes, np.full(len(nodes), self.node)]), blocks)


class PlaneContact:
    """MD contact of ``cells`` with a rigid :class:`cellshell.contact.Plane` (its law, range and
    friction are the plane's). A fixed plane stays where it is. A moving plane (``node`` set)
    rides on that node of the global x: its point is x[node] (only its height along the normal
    counts), it takes minus the force it exerts on the cells (Newton's third law) plus ``load``
    nN along its normal, its own drag ``zeta`` nN·s/µm, and the contact friction and stiffness
    blocks couple each cell node to it, so that its motion is as implicit as the cells'.

    After each step: ``force`` (3,) nN, the plane's force on the cells; ``node_area`` (N,) µm².
    """

    PRE_MARGIN = 1.0    # µm beyond the range within which faces are looked at (caps bounded below)

    def __init__(self, cells, plane: Plane, E: float, nu: float, node: int | None = None,
                 load: float = 0.0, zeta: float = 1.0):
        self.cells, self.plane = cells, plane
        self.faces = np.ascontiguousarray(np.concatenate([c.faces for c in cells]))
        self.E, self.nu = float(E), float(nu)
        self.node, self.load, self.zeta = node, float(load), float(zeta)
        self.force = np.zeros(3)
        self.node_area = np.zeros(0)

    def add(self, x, F, fb, t) -> None:
        pl = self.plane
        if self.node is not None:
            pl.p0 = np.array(x[self.node], float)
        # faces whose nearest vertex lies within reach of the plane
        d = ((x - pl.p0) @ pl.nw)[self.faces].min(axis=1)
        near, kappa = faces_within_reach(x, self.faces, d, pl.h0, pl.kappa_min, self.PRE_MARGIN, pl.limit)
        Fc = np.zeros_like(F)
        self.node_area = np.zeros(len(x))
        normal = np.zeros((len(x), 3))
        fric = fb if self.node is None else _ToPlateNode(fb, self.node)
        if len(near):
            pl.add_contact(x, self.faces, kappa, self.E, self.nu, F=Fc, fric=fric,
                           node_area=self.node_area, node_normal=normal, faces_subset=near)
        if pl.mode == MODE_LOCAL and len(near):
            remove_tangential_residual(Fc, pl.nw, np.unique(self.faces[near]))
        self.force = Fc.sum(axis=0)
        F += Fc
        if self.node is not None:
            F[self.node] += self.load * pl.nw - self.force
            fb.diag[self.node] += self.zeta * np.eye(3)

    def contact_area(self) -> float:
        """A_c of the cells on this plane (µm²)."""
        return float(self.node_area.sum())


def bead_law(contact, cell, w: float) -> tuple[dict, float]:
    """Keyword arguments of :class:`cellshell.contact.Bead` (rigid) for the law of a ``contact``
    section with cell–bead adhesion w (nN/µm), and its range h (µm): those of
    :func:`plane_law`."""
    kw, h = plane_law(contact, cell, w)
    kw["w"] = kw.pop("w_background")
    return kw, h


class BeadContact:
    """MD contact of ``cells`` with a rigid :class:`cellshell.contact.Bead` whose centre rides on
    node ``bead.node`` of the global x (the optical-tweezers bead). The bead node takes minus the
    force the bead exerts on the cells (Newton's third law, in the kernel), the held ``load``
    (3,) nN and its own drag ``zeta`` nN·s/µm (Stokes: 6πη_l·R_b); the contact friction and
    stiffness blocks couple each cell node to it (pair blocks, S25), so that its motion is as
    implicit as the cells'.

    After each step: ``force`` (3,) nN, the bead's force on the cells; ``node_area`` (N,) µm²."""

    PRE_MARGIN = PlaneContact.PRE_MARGIN

    def __init__(self, cells, bead, E: float, nu: float, load=(0.0, 0.0, 0.0), zeta: float = 1.0):
        self.cells, self.bead = cells, bead
        self.faces = np.ascontiguousarray(np.concatenate([c.faces for c in cells]))
        self.E, self.nu = float(E), float(nu)
        self.load = np.asarray(load, float).copy()
        self.zeta = float(zeta)
        self.force = np.zeros(3)
        self.node_area = np.zeros(0)
        # the longest rest edge: a face's points lie within it of its nearest vertex
        self.edge_max = max(float(np.linalg.norm(c.ref.vertices[c.ref.edges[:, 1]]
                                                 - c.ref.vertices[c.ref.edges[:, 0]], axis=1).max())
                            for c in cells)

    def add(self, x, F, fb, t) -> None:
        bd = self.bead
        xb = x[bd.node]
        # faces whose nearest vertex lies within reach of the bead surface (and a stretched edge
        # length: a face's points closest to the bead need not be its vertices)
        d = np.sqrt(((x[self.faces] - xb) ** 2).sum(axis=2)).min(axis=1) - bd.R
        near, kappa = faces_within_reach(x, self.faces, d, bd.h0 + 2.0 * self.edge_max, bd.kappa_min,
                                         self.PRE_MARGIN, bd.limit)
        Fc = np.zeros_like(F)
        self.node_area = np.zeros(len(x))
        normal = np.zeros((len(x), 3))
        if len(near):
            bd.add_contact(x, self.faces, kappa, self.E, self.nu, F=Fc, fric=fb,
                           node_area=self.node_area, node_normal=normal, faces_subset=near)
            if bd.mode == MODE_LOCAL:
                nbar = normal.sum(axis=0)
                if np.linalg.norm(nbar) > 0.0:
                    nodes = np.unique(self.faces[near])
                    remove_tangential_residual(Fc, -nbar / np.linalg.norm(nbar), nodes)
                    Fc[bd.node] = -Fc[nodes].sum(axis=0)
        self.force = Fc.sum(axis=0) - Fc[bd.node]
        F += Fc
        F[bd.node] += self.load
        fb.diag[bd.node] += self.zeta * np.eye(3)

    def contact_area(self) -> float:
        """A_c of the cells on the bead (µm²)."""
        return float(self.node_area.sum())
