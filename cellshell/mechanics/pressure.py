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
