"""Active tension, volume and osmotic pressure (S17–S19, Eq. 2).

Nodal pressure force (S19): F_i = n̂_i·A_i·(P^γ_i + P° + P^v) with
P^γ_i = −2γ·κ_i (S17), P^v = −K·(V − V*)/V* (S18), P° = 2γ/R (constant, keeps the free cell at rest).

Discrete reading (docs/design.md): the tension term uses the cotangent mean-curvature normal,
2κ_i·A_i·n̂_i = ∂A/∂x_i, so F^γ = −γ·∂A/∂x — the exact force of the energy γ·A (A the cortex
area). The pressure terms use n̂_i·A_i = ∂V/∂x_i, so F^P = (P° + P^v)·∂V/∂x — the exact force of
the energy −P°·V + ½K(V − V*)²/V*. For P° we take the discrete form of 2γ/R that balances the
tension's virial on the rest mesh, P° = 2γ·A₀/(3V₀) (A₀, V₀ of the rest mesh; equal to 2γ/R for
a true sphere): Σ_i x_i·∂A/∂x_i = 2A and Σ_i x_i·∂V/∂x_i = 3V, so the net radial force vanishes.
"""

from __future__ import annotations

import numpy as np

from cellshell._numba import njit
from cellshell.mesh.geometry import area_gradient, face_normals_areas, volume, volume_gradient


def osmotic_pressure(gamma: float, A0: float, V0: float) -> float:
    """P° = 2γ·A₀/(3V₀) kPa (the discrete 2γ/R, S19)."""
    return 2.0 * gamma * A0 / (3.0 * V0)


@njit
def tension_energy_forces(x, faces, gamma, F):
    """F += −γ ∂A/∂x (S17, S19); returns γ·A (nN·µm)."""
    g = area_gradient(x, faces)
    for i in range(x.shape[0]):
        F[i, 0] -= gamma * g[i, 0]
        F[i, 1] -= gamma * g[i, 1]
        F[i, 2] -= gamma * g[i, 2]
    return gamma * face_normals_areas(x, faces)[1].sum()


@njit
def pressure_energy_forces(x, faces, P0, K, V_star, F):
    """F += (P° + P^v)·∂V/∂x with P^v = −K(V − V*)/V* (S18–S19); returns −P°V + ½K(V − V*)²/V*."""
    V = volume(x, faces)
    P = P0 - K * (V - V_star) / V_star
    g = volume_gradient(x, faces)
    for i in range(x.shape[0]):
        F[i, 0] += P * g[i, 0]
        F[i, 1] += P * g[i, 1]
        F[i, 2] += P * g[i, 2]
    return -P0 * V + 0.5 * K * (V - V_star) ** 2 / V_star


@njit
def face_tension_forces(x, faces, gamma_f, F):
    """F += −Σ_f γ_f ∂A_f/∂x for a tension γ_f (nN/µm) per listed face (S17 face by face);
    returns Σ γ_f A_f (nN·µm)."""
    E = 0.0
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ax, ay, az = x[i1, 0] - x[i0, 0], x[i1, 1] - x[i0, 1], x[i1, 2] - x[i0, 2]
        bx, by, bz = x[i2, 0] - x[i0, 0], x[i2, 1] - x[i0, 1], x[i2, 2] - x[i0, 2]
        cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        twoA = np.sqrt(cx * cx + cy * cy + cz * cz)
        nx, ny, nz = cx / twoA, cy / twoA, cz / twoA
        E += 0.5 * gamma_f[f] * twoA
        g = 0.5 * gamma_f[f]
        # F_i −= γ·½ n × (x_k − x_j) for the cycle (i, j, k)
        for s in range(3):
            i, j, k = faces[f, s], faces[f, (s + 1) % 3], faces[f, (s + 2) % 3]
            ex, ey, ez = x[k, 0] - x[j, 0], x[k, 1] - x[j, 1], x[k, 2] - x[j, 2]
            F[i, 0] -= g * (ny * ez - nz * ey)
            F[i, 1] -= g * (nz * ex - nx * ez)
            F[i, 2] -= g * (nx * ey - ny * ex)
    return E
