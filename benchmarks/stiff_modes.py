"""The fastest relaxation modes of a lone cell: why forward Euler needs a small Δt.

    python benchmarks/stiff_modes.py [--set k=v ...]      (642 vertices: about a minute)

Generalised eigenvalues s of H·u = s·Λ·u at the resting state (H the finite-difference Hessian
of the cell's energy, cellshell.model.total_energy; Λ the friction matrix of the cell term),
i.e. the rates (1/s) of the overdamped modes. Forward Euler is stable for Δt < 2/s_max (S29).
Printed: s_max of the whole energy, without the volume term's rank-one part K/V*·∇V∇Vᵀ (what
the linearly implicit step leaves explicit), and without the springs as well.
"""

from __future__ import annotations

import argparse

import numpy as np
import scipy.linalg as la

from cellshell.config import load_config
from cellshell.mechanics.springs import spring_energy_forces
from cellshell.mesh.geometry import volume_gradient
from cellshell.model import make_cell, total_energy
from cellshell.solver.friction import FrictionBuilder


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default="configs/ma_quick.yaml")
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    cfg = load_config(args.config, args.set)
    cell = make_cell(cfg)
    x = np.array(cell.rest_positions())
    n = len(x)
    z0 = x.ravel()

    def hessian(grad):
        h, H = 1e-6, np.zeros((3 * n, 3 * n))
        for k in range(3 * n):
            e = np.zeros(3 * n)
            e[k] = h
            H[:, k] = (grad(z0 + e) - grad(z0 - e)) / (2 * h)
        return 0.5 * (H + H.T)

    def spring_gradient(z):
        F = np.zeros((n, 3))
        spring_energy_forces(z.reshape(n, 3), cell.edges, cell.d0, cell.k_s, F)
        return -F.ravel()

    H = hessian(lambda z: total_energy(cell, z.reshape(n, 3))[1].ravel())
    H_springs = hessian(spring_gradient)
    fb = FrictionBuilder(n)
    cell.add(x, np.zeros_like(x), fb, 0.0)
    L = fb.build().to_csr().toarray()
    g = volume_gradient(x, cell.faces).ravel()
    H_K = cell.material.K / cell.V_star * np.outer(g, g)
    print(f"{args.config} {' '.join(args.set)}: N_v = {n}, E_c·t_c = {cell.material.E_c * cell.material.t_c:g} nN/µm, "
          f"gamma = {cell.material.gamma:g} nN/µm")
    for name, M in (("all terms", H), ("without K/V*·∇V∇Vᵀ", H - H_K), ("without it and the springs", H - H_K - H_springs)):
        s = la.eigh(M, L, eigvals_only=True)[-1]
        print(f"  {name:28s} s_max = {s:9.1f} 1/s   explicit limit 2/s_max = {2e3 / s:8.2f} ms")


if __name__ == "__main__":
    main()
