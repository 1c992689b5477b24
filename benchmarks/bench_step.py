"""Time per step of one free cell (forces + friction assembly + PCG) and our PCG vs scipy's CG.

    python benchmarks/bench_step.py [--steps 300]

Prints ms per step at 2562 and 10242 vertices, the split into forces+assembly and PCG, and, on
the same friction matrix and right-hand side, our numba PCG (cold start) against the block-form
PCG it replaced (:func:`cellshell.solver.pcg.pcg_kernel` on the concatenated blocks: the
baseline, same iterates to rounding) and scipy.sparse.linalg.cg with the same block-Jacobi
preconditioner and tolerance. Targets (issue 2): ≤ 1 ms per step at 2562 vertices; our PCG
≥ 2× faster than scipy's.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from cellshell.config import load_config
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State
from cellshell.solver.pcg import _block_jacobi, pcg, pcg_kernel


def bench(n: int, steps: int) -> None:
    cfg = load_config(None, [f"mesh.vertices={n}"])  # Table 1 / S3 cell, dt 1 ms, F_res 5 pN
    cell = make_cell(cfg)
    x = np.array(cell.rest_positions())
    x *= 1 + 0.02 * np.random.default_rng(0).uniform(-1, 1, (n, 1))
    sim = Simulation.from_config([cell], cfg.solver)
    st = State(x, np.zeros_like(x))
    for _ in range(20):
        st = sim.step(st)
    sim.timings = {"forces": 0.0, "pcg": 0.0}
    its = 0
    t0 = time.perf_counter()
    for _ in range(steps):
        st = sim.step(st)
        its += st.cg_iters
    per = (time.perf_counter() - t0) / steps * 1e3
    f = sim.timings["forces"] / steps * 1e3
    p = sim.timings["pcg"] / steps * 1e3
    print(f"N_v = {n:6d}: {per:.3f} ms/step  (forces+assembly {f:.3f} ms, PCG {p:.3f} ms, "
          f"{its / steps:.1f} CG iterations/step, warm start)")

    # PCG vs scipy on the same system, cold start, same tolerance and preconditioner
    F, L = sim.forces_and_friction(st.x, st.t)
    A = L.to_csr()
    Minv = _block_jacobi(L.diag, L.pairs, L.blocks)
    M = sp.block_diag(list(Minv), format="csr")
    b = F.ravel()
    # scipy's cg stops on ||r||₂ ≤ rtol·||b||₂; pick rtol so that it reaches our max-norm residual
    v_ours, it_ours, res = pcg(L, F, None, cfg.solver.F_res)
    r = b - A @ v_ours.ravel()
    rtol = np.linalg.norm(r) / np.linalg.norm(b)
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        pcg(L, F, None, cfg.solver.F_res)
    t_ours = (time.perf_counter() - t0) / reps
    t0 = time.perf_counter()
    for _ in range(reps):
        v_blk, it_blk, _ = pcg_kernel(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, F, np.zeros_like(F),
                                      cfg.solver.F_res, 2000)
    t_blk = (time.perf_counter() - t0) / reps
    count = {"n": 0}
    t0 = time.perf_counter()
    for _ in range(reps):
        v_sp, info = sla.cg(A, b, rtol=rtol, atol=0.0, M=M, maxiter=5000,
                            callback=lambda _: count.__setitem__("n", count["n"] + 1))
    t_sp = (time.perf_counter() - t0) / reps
    res_sp = np.abs(b - A @ v_sp).max()
    print(f"             PCG cold start: ours {t_ours * 1e3:.3f} ms ({it_ours} it, max residual {res * 1e3:.2f} pN), "
          f"scipy cg {t_sp * 1e3:.3f} ms ({count['n'] // reps} it, max residual {res_sp * 1e3:.2f} pN): "
          f"ours {t_sp / t_ours:.1f}x faster")
    print(f"             baseline (block-form PCG) {t_blk * 1e3:.3f} ms ({it_blk} it): ours {t_blk / t_ours:.2f}x faster, "
          f"velocities equal to {np.abs(v_blk - v_ours).max() / np.abs(v_blk).max():.1e} (relative)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--vertices", type=int, nargs="*", default=[2562, 10242])
    args = ap.parse_args()
    import numba
    print(f"numba threads: {numba.get_num_threads()}")
    for n in args.vertices:
        bench(n, args.steps)


if __name__ == "__main__":
    main()
