"""The micropipette (Supporting Material, "Micropipette Aspiration"; S30–S32).

Geometry: the pipette axis is +z; the mouth is the plane z = z_m through the centre circle of
the tip torus. The wall is a hollow cylinder of inner radius R_p and wall thickness 2R_r for
z ≥ z_m, closed at the mouth by a torus of tube radius R_r whose centre circle has radius
R_p + R_r ("a torus glued at the end, inner radius equal to the cylinder radius"). In the
(ρ, z) half-plane the wall's cross-section is a half-infinite slab ρ ∈ [R_p, R_p + 2R_r],
z ≥ z_m, capped by the disc of radius R_r around (R_p + R_r, z_m). Optionally (R_o > R_p + R_r)
the tip also has a flat annular face, the plane z = z_m − R_r tangent to the torus front, out to
radius R_o (a thick-walled pipette: the cell cannot wrap round the tip, which is the geometry
of the liquid-drop reference, where the cell outside is a free sphere truncated at the mouth).
Where parts overlap, the deepest penetration wins.

Wall contact (S31): a node inside the wall by δ_i > 0 gets F = k_p·A_i·δ_i·n̂_c(x_i), n̂_c the
outward normal of the wall surface at the node's closest point (k_p kPa/µm, docs/design.md), and
the drag Λ_i^p = A_i[λ_n^p n̂n̂ᵀ + λ_t^p(I − n̂n̂ᵀ)] (S32) on its diagonal block. A_i is the
mixed Voronoi area. S31 samples the wall at the nodes only; the tip torus (R_r = 0.5 µm) is
about one edge long at 2562 vertices, and a soft cortex then lets edges cut through it (nodes
slide off the rim and the tongue leaks in early: the liquid-drop P_c came out 7% low). We
therefore also sample the wall at the edge midpoints, splitting each node's area between its
own probe and its edges' probes (see :func:`pipette_forces`): same law, same total area.
Aspiration (S30): every node past the mouth plane (z_i > z_m) and inside the bore
(ρ_i < R_p + R_r, which excludes cortex wrapped round the outside of the tip) gets F = ΔP·A_i·n̂_i, with
A_i·n̂_i read as ∂V/∂x_i as for the internal pressure (cellshell.mechanics.pressure).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cellshell._numba import njit


@njit
def wall_overlap(x, R_p, R_r, z_m, R_o=0.0):
    """Penetration δ (N,) µm into the pipette wall and the wall's outward normal n̂_c (N,3)."""
    n = x.shape[0]
    delta = np.zeros(n)
    nrm = np.zeros((n, 3))
    rc = R_p + R_r
    for i in range(n):
        px, py, z = x[i, 0], x[i, 1], x[i, 2]
        rho = np.sqrt(px * px + py * py)
        if rho > 0.0:
            ex, ey = px / rho, py / rho
        else:
            ex, ey = 1.0, 0.0
        if z >= z_m:
            dr = rho - rc
            d = R_r - abs(dr)
            if d > 0.0:
                s = 1.0 if dr > 0.0 else -1.0       # push to the nearer face (inner: towards the axis)
                delta[i] = d
                nrm[i, 0], nrm[i, 1], nrm[i, 2] = s * ex, s * ey, 0.0
        else:
            dr = rho - rc
            dz = z - z_m
            L = np.sqrt(dr * dr + dz * dz)
            d = R_r - L
            if d > 0.0 and L > 0.0:
                delta[i] = d
                nrm[i, 0], nrm[i, 1], nrm[i, 2] = dr / L * ex, dr / L * ey, dz / L
        if R_o > rc:
            zf = z_m - R_r
            if zf < z and rc < rho < R_o:
                d_front = z - zf
                d_out = R_o - rho
                if d_front <= d_out and d_front > delta[i]:
                    delta[i] = d_front
                    nrm[i, 0], nrm[i, 1], nrm[i, 2] = 0.0, 0.0, -1.0
                elif d_out < d_front and d_out > delta[i]:
                    delta[i] = d_out
                    nrm[i, 0], nrm[i, 1], nrm[i, 2] = ex, ey, 0.0
    return delta, nrm


@njit
def _probe(F, diag, i, w, f, nrm, k, lam_n, lam_t, Ap):
    """Adds w × (the force f·n̂ and the drag Ap[λ_n n̂n̂ᵀ + λ_t(I − n̂n̂ᵀ)]) to node i."""
    for a in range(3):
        F[i, a] += w * f * nrm[k, a]
        for b in range(3):
            nn = nrm[k, a] * nrm[k, b]
            diag[i, a, b] += w * Ap * (lam_n * nn + lam_t * ((1.0 if a == b else 0.0) - nn))


@njit
def pipette_forces(x, A, gV, lo, hi, edges, degree, R_p, R_r, z_m, R_o, k_p, lam_n, lam_t, dP, F, diag):
    """Wall penalty (S31) and drag (S32) and aspiration pressure (S30) for nodes [lo, hi).

    The wall is sampled at the nodes and at the edge midpoints: a node probe carries A_i/2, an
    edge probe A_i/(2·deg_i) + A_j/(2·deg_j) and passes half of its force (and, lumped, of its
    drag) to each end, so the probes share exactly the cell's area and an edge cannot cut
    through the tip torus unseen when R_r is comparable to the edge length."""
    delta, nrm = wall_overlap(x[lo:hi], R_p, R_r, z_m, R_o)
    for k in range(hi - lo):
        i = lo + k
        if delta[k] > 0.0:
            Ap = 0.5 * A[i]
            _probe(F, diag, i, 1.0, k_p * Ap * delta[k], nrm, k, lam_n, lam_t, Ap)
    mid = np.empty((edges.shape[0], 3))
    for e in range(edges.shape[0]):
        for a in range(3):
            mid[e, a] = 0.5 * (x[edges[e, 0], a] + x[edges[e, 1], a])
    dm, nm = wall_overlap(mid, R_p, R_r, z_m, R_o)
    for e in range(edges.shape[0]):
        if dm[e] > 0.0:
            i, j = edges[e, 0], edges[e, 1]
            Ap = 0.5 * A[i] / degree[i - lo] + 0.5 * A[j] / degree[j - lo]
            f = k_p * Ap * dm[e]
            _probe(F, diag, i, 0.5, f, nm, e, lam_n, lam_t, Ap)
            _probe(F, diag, j, 0.5, f, nm, e, lam_n, lam_t, Ap)
    bore = R_p + R_r
    for k in range(hi - lo):
        i = lo + k
        if x[i, 2] > z_m and x[i, 0] * x[i, 0] + x[i, 1] * x[i, 1] < bore * bore:
            F[i, 0] += dP * gV[i, 0]
            F[i, 1] += dP * gV[i, 1]
            F[i, 2] += dP * gV[i, 2]


@dataclass
class Pipette:
    """Simulation term for the pipette wall and the aspiration pressure ``dP`` (kPa).

    R_p, R_r µm; z_m µm (mouth plane); R_o µm (flat tip face radius, 0 = none); k_p kPa/µm;
    lambda_n_p, lambda_t_p kPa·s/µm; dP kPa, set by the protocol between steps.
    ``cell``: the aspirated :class:`cellshell.model.Cell` (its areas and ∂V/∂x of this step are
    reused); it must come before the pipette in the simulation's terms.
    """

    R_p: float
    R_r: float
    z_m: float
    k_p: float
    lambda_n_p: float
    lambda_t_p: float
    cell: object
    R_o: float = 0.0
    dP: float = 0.0

    def __post_init__(self):
        c = self.cell
        self._degree = np.bincount(c.edges.ravel() - c.offset, minlength=c.n).astype(np.float64)

    def add(self, x, F, fb, t) -> None:
        """Wall force, drag and pressure; for a linearly implicit step (fb.h = Δt > 0) the wall's
        normal stiffness h·k_p·A_i·n̂n̂ᵀ joins the normal drag (S31–S32; lumped at edge probes)."""
        A, gV = self.cell.geometry(x)
        c = self.cell
        pipette_forces(x, A, gV, c.offset, c.offset + c.n, c.edges, self._degree, self.R_p, self.R_r,
                       self.z_m, self.R_o, self.k_p, self.lambda_n_p + fb.h * self.k_p, self.lambda_t_p,
                       self.dP, F, fb.diag)

    def aspirated_length(self, x: np.ndarray, origin: str = "mouth") -> float:
        """L_p: how far the tongue's tip is past the mouth plane z_m, the torus' centre plane
        (``origin="mouth"``), or past the pipette's front z_m − R_r, the tip face the cell meets
        (``"front"``), in µm; 0 if not at all."""
        z0 = self.z_m - (self.R_r if origin == "front" else 0.0)
        return max(0.0, float(x[self.cell.nodes][:, 2].max() - z0))
