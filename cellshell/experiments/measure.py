"""DPA measurements on node arrays: contact axis and centre, apex radius, contact radius.

Implements steps I–VII of the Supporting Material ("Dual Pipette Aspiration", configuration B)
as vectorised numpy functions. Positions in µm, areas in µm². Arrays: node positions ``x``
(N, 3) float64, per-node contact areas (N,) (zero for nodes out of contact), unit outward node
normals (N, 3).
"""

from __future__ import annotations

import numpy as np

__all__ = ["contact_axis", "apex_radius", "contact_radius", "fit_sphere", "apparent_contact", "centroid",
           "pull_direction", "top_nodes"]


def _points(x, name="x"):
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {x.shape}")
    return x


def contact_axis(x_A, x_B, area_A, area_B, normal_A, normal_B):
    """Contact centre and axis of a cell doublet (steps I–II): returns (x_cc (3,) µm, n_cc (3,)).

    I   n_cc ∝ Σ_{i∈A} A_c,i n_i − Σ_{i∈B} A_c,i n_i. Outward normals of the two cells are opposite
        across the contact, so the minus sign makes both sums point the same way: n_cc points
        from A into B. The paper divides by A_c,A + A_c,B, which leaves |n_cc| < 1 on a curved
        contact; we normalise to a unit vector instead.
    II  x_cc = (Σ_{i∈A} A_c,i x_i + Σ_{i∈B} A_c,i x_i)/(A_c,A + A_c,B): the area-weighted mean
        position of all contact nodes of both cells. The paper prints a minus sign before B's sum
        (copied from step I); with it x_cc would be a difference of position vectors, which
        depends on the choice of origin, so it cannot be meant — we read it as the sum.

    ``x_A`` (N_A, 3), ``x_B`` (N_B, 3) positions [µm]; ``area_A`` (N_A,), ``area_B`` (N_B,)
    contact areas [µm²]; ``normal_A`` (N_A, 3), ``normal_B`` (N_B, 3) outward unit normals.
    Raises ``ValueError`` if the total contact area is zero or the normals cancel.
    """
    x_A, x_B = _points(x_A, "x_A"), _points(x_B, "x_B")
    n_A, n_B = _points(normal_A, "normal_A"), _points(normal_B, "normal_B")
    a_A = np.asarray(area_A, dtype=float).reshape(-1)
    a_B = np.asarray(area_B, dtype=float).reshape(-1)
    if a_A.shape[0] != x_A.shape[0] or a_B.shape[0] != x_B.shape[0] \
            or n_A.shape != x_A.shape or n_B.shape != x_B.shape:
        raise ValueError("positions, areas and normals of each cell must have matching lengths")
    total = a_A.sum() + a_B.sum()
    if not total > 0.0:
        raise ValueError("no contact: total contact area is zero")
    n = a_A @ n_A - a_B @ n_B
    norm = np.linalg.norm(n)
    if not norm > 0.0:
        raise ValueError("contact normals cancel; contact axis undefined")
    x_cc = (a_A @ x_A + a_B @ x_B) / total
    return x_cc, n / norm


def apex_radius(x, x_cc, n_cc, bins=25):
    """Apex radius of one cell (steps III–VII): returns (R_a µm, r_k (bins,) µm, centers (bins,) µm).

    III r_i = distance of node i to the axis through ``x_cc`` along ``n_cc``.
    IV  s_i = distance along the axis, signed so that the cell's centroid lies at s > 0 (the
        "positive distance" of the paper; nodes a few nm across the contact plane keep a small
        negative s and fall in the first bin rather than being folded back).
    V   25 equal bins over the cell's axial extent [min s, max s].
    VI  r_k = mean r_i over the nodes in bin k (NaN for an empty bin).
    VII R_a = max_k r_k.

    ``x`` (N, 3) node positions of one cell [µm], ``x_cc`` (3,), ``n_cc`` (3,) from
    :func:`contact_axis` (need not be normalised). ``centers`` are the bin centres in s.
    For nodes spread uniformly in s over a sphere of radius R (uniform area sampling), the bin
    holding the equator averages r(s) ≈ R − s²/(2R) over its width h, so
    R − h²/(6R) ≤ R_a ≤ R with h = extent/bins.
    """
    x = _points(x)
    if bins < 1:
        raise ValueError("bins must be >= 1")
    n = np.asarray(n_cc, dtype=float).reshape(3)
    n = n / np.linalg.norm(n)
    d = x - np.asarray(x_cc, dtype=float).reshape(1, 3)
    s = d @ n
    if s.mean() < 0.0:
        s = -s
    r = np.linalg.norm(d - np.outer(d @ n, n), axis=1)
    lo, hi = float(s.min()), float(s.max())
    if hi <= lo:
        hi = lo + 1.0
    edges = np.linspace(lo, hi, bins + 1)
    k = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, bins - 1)
    count = np.bincount(k, minlength=bins)
    total = np.bincount(k, weights=r, minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        r_k = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    centers = 0.5 * (edges[:-1] + edges[1:])
    return float(np.nanmax(r_k)), r_k, centers


def contact_radius(area_total):
    """Contact radius R_c = sqrt(A_c/π) [µm] from the total contact area A_c [µm²] (DPA, B)."""
    return np.sqrt(np.asarray(area_total, dtype=float) / np.pi)


def fit_sphere(x):
    """Least-squares sphere through points ``x`` (N ≥ 4, 3) [µm]: returns (centre (3,), radius).

    The algebraic fit |x|² = 2c·x + k (linear in c and k = ρ² − |c|²); exact on a sphere, and
    unbiased enough for caps that span more than a hemisphere's worth of angle.
    """
    x = _points(x)
    if x.shape[0] < 4:
        raise ValueError("a sphere fit needs at least 4 points")
    A = np.hstack([2.0 * x, np.ones((x.shape[0], 1))])
    p = np.linalg.lstsq(A, (x * x).sum(axis=1), rcond=None)[0]
    c = p[:3]
    return c, float(np.sqrt(p[3] + c @ c))


def apparent_contact(x_A, x_B, band, iterations=3):
    """Apparent contact of a symmetric doublet from its free surfaces: a dict with the contact
    radius ``R_c`` [µm], the angle ``theta`` [rad] between free surface and contact plane, the
    fitted radii ``rho_A``, ``rho_B`` [µm] and centre half-distance ``d`` [µm].

    What a microscopist measures on a doublet, and what the truncated-sphere (Young–Dupré)
    limit describes: each cell's free surface is fitted by a sphere (:func:`fit_sphere`) over
    the nodes further than ``band`` [µm] from the contact plane, the plane is the bisector of
    the two fitted centres (first estimate: of the centroids), and the spheres cut it in a
    circle of radius R_c = √(ρ² − d²), cos θ = d/ρ (ρ the mean fitted radius). The band keeps
    the nodes of the adhesive zone and of the flattened contact out of the fit.
    """
    x_A, x_B = _points(x_A, "x_A"), _points(x_B, "x_B")
    c_A, c_B = centroid(x_A), centroid(x_B)
    for _ in range(max(1, int(iterations))):
        d_vec = c_B - c_A
        d2 = np.linalg.norm(d_vec)
        if not d2 > 0.0:
            raise ValueError("cells share a centre; contact plane undefined")
        n, mid = d_vec / d2, 0.5 * (c_A + c_B)
        free_A, free_B = (mid - x_A) @ n > band, (x_B - mid) @ n > band
        if free_A.sum() < 4 or free_B.sum() < 4:
            raise ValueError(f"fewer than 4 free nodes beyond band = {band:g} µm")
        (c_A, rho_A), (c_B, rho_B) = fit_sphere(x_A[free_A]), fit_sphere(x_B[free_B])
    d = 0.5 * float(np.linalg.norm(c_B - c_A))
    rho = 0.5 * (rho_A + rho_B)
    ct = min(d / rho, 1.0)
    return {"R_c": float(np.sqrt(max(rho * rho - d * d, 0.0))), "theta": float(np.arccos(ct)),
            "rho_A": rho_A, "rho_B": rho_B, "d": d}


def apparent_contact_plane(x, p0, n, band):
    """Apparent contact of a cell on a plane (point p0, unit normal n towards the cell): a dict
    with ``R_c`` [µm], the contact angle ``theta`` [rad] inside the cell (cos θ = −d/ρ; Young–Dupré
    on a substrate: w = γ(1 + cos θ)), the fitted radius ``rho`` and the centre's height ``d``
    [µm]. The free surface, the nodes further than ``band`` [µm] from the plane, is fitted by a
    sphere (:func:`fit_sphere`) that cuts the plane in a circle of radius √(ρ² − d²)."""
    x = _points(x)
    n = np.asarray(n, float) / np.linalg.norm(n)
    free = (x - np.asarray(p0, float)) @ n > band
    if free.sum() < 4:
        raise ValueError(f"fewer than 4 free nodes beyond band = {band:g} µm")
    c, rho = fit_sphere(x[free])
    d = float((c - np.asarray(p0, float)) @ n)
    ct = float(np.clip(-d / rho, -1.0, 1.0))
    return {"R_c": float(np.sqrt(max(rho * rho - d * d, 0.0))), "theta": float(np.arccos(ct)), "rho": rho, "d": d}


def centroid(x, weights=None):
    """(Weighted) mean position (3,) [µm] of node positions ``x`` (N, 3); ``weights`` (N,) optional."""
    x = _points(x)
    if weights is None:
        return x.mean(axis=0)
    w = np.asarray(weights, dtype=float).reshape(-1)
    return (w @ x) / w.sum()


def pull_direction(x_A, x_B):
    """Unit vector (3,) from cell A's centroid to cell B's: B is pulled along it, A against it."""
    d = centroid(x_B) - centroid(x_A)
    norm = np.linalg.norm(d)
    if not norm > 0.0:
        raise ValueError("cells share a centroid; pull direction undefined")
    return d / norm


def top_nodes(x, direction, fraction=0.05):
    """Indices of the ``fraction`` of nodes furthest along ``direction`` (3,) (DPA configuration B:
    the pulling force is spread evenly over the top 5% of each cell's nodes). At least one node.
    """
    x = _points(x)
    u = np.asarray(direction, dtype=float).reshape(3)
    h = x @ (u / np.linalg.norm(u))
    k = max(1, int(round(fraction * x.shape[0])))
    return np.sort(np.argpartition(-h, k - 1)[:k])
