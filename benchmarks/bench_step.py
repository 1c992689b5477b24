"""Time per step of one free cell (forces + friction assembly + PCG + the step's checks), against
an in-process baseline, and our PCG vs scipy's CG.

    NUMBA_NUM_THREADS=1 python benchmarks/bench_step.py [--steps 300] [--vertices 2562 10242] [--F-res 1e-3]

Per mesh size (Table 1 / S3 cell, dt 1 ms, the config's F_res unless ``--F-res``): 20 steps
from a 2% radial perturbation, then ``--steps`` timed steps. All figures are thread CPU time
(``time.thread_time``: steadier than the wall clock while other jobs share the cores; the wall
clock of the whole step is printed too), in ms per step:

* ``step``: :meth:`Simulation.step` as the experiments call it;
* its split, timed on the same states (kept in a second, untimed run) with the same calls, one
  pass over them for ours and one for the baseline:
  ``forces`` (the terms' ``add``: the fused cortex kernel
  :func:`cellshell.mechanics.cortex.cortex_forces`, the friction blocks), ``assembly``
  (:meth:`FrictionBuilder.build` and the PCG's :class:`SolverForm`), ``pcg``
  (:func:`cellshell.solver.pcg.pcg_parts`, from the step's secant warm start), and ``checks`` (the rest of the step, as
  :mod:`cellshell.solver.integrate` does it: the finiteness, F_max, v_max and velocity-reversal
  tests and the Euler update), with their sum;
* ``baseline``: the same parts with the reference kernels kept for this comparison: the
  cortex kernel with the per-term arithmetic
  (:func:`cortex_forces_reference` below, the hot path before the three-pass kernel) and the block-form PCG (:func:`cellshell.solver.pcg.pcg_kernel` on the
  concatenated blocks, the solver before the solver form, from the last velocity instead of the
  secant warm start), with the ratios baseline / ours and
  the largest relative differences of forces and velocities (rounding) and of the CG iterations.

Then, on one friction matrix and right-hand side, our PCG from a cold start against the
block-form PCG and scipy.sparse.linalg.cg with the same block-Jacobi preconditioner and
tolerance, on Λ as CSR with the implicit volume term's rank-one part applied matrix-free (as
CSR that part is dense: 6·10⁷ entries at 2562 vertices, which made scipy's CG 10³× slower).

Measured (2 cores shared with a sweep and tests, so absolute figures drift by ±30 % from hour to
hour; thread time, 2562 vertices, the previous code alternated with this one in one process on
the same 300 states): at the default F_res = 0.05 pN (7.0 CG iterations/step) the step went from
1.85 to 1.25 ms in the quietest hour (forces 0.74 → 0.43, solver form 0.20 → 0.035, PCG 0.72 →
0.54, checks 0.21 → 0.20 ms; the PCG's last fusions, 1.34× → 1.5× on the PCG, came after); at
F_res = 1 pN (1.15 iterations) from 1.52 to 0.89 ms; 1.7–1.8× at any load. Target (issue 2):
≤ 1 ms per step at 2562 vertices; the checks of cellshell/solver/integrate.py (numpy reductions
over (N, 3) rows, ~0.2 ms) are the largest part left outside the kernels.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from cellshell.config import load_config
from cellshell._numba import njit
from cellshell.mechanics.bending import bending_energy_forces
from cellshell.mechanics.springs import spring_energy_forces
from cellshell.mesh.geometry import add_mixed_area
from cellshell.mesh.vec import cross, dot, sub
from cellshell.model import make_cell
from cellshell.solver.friction import FrictionMatrix
from cellshell.solver.integrate import Simulation, State, secant_guess
from cellshell.solver.pcg import SolverForm, _block_jacobi, pcg, pcg_kernel, pcg_parts

tt = time.thread_time


@njit
def cortex_forces_reference(x, faces, edges, d0, k_s, hinges, cos0, sin0, k_b, gamma, P0, K, V_star,
                            lambda_l, node_lo, node_hi, F, diag, A, gV):
    """The kernel :func:`cellshell.mechanics.cortex.cortex_forces` replaced, with the per-term
    arithmetic (this benchmark's baseline). Same outputs; springs and hinges from their own
    kernels (:func:`spring_energy_forces`, :func:`bending_energy_forces`)."""
    for i in range(node_lo, node_hi):
        A[i] = 0.0
        gV[i, 0] = 0.0
        gV[i, 1] = 0.0
        gV[i, 2] = 0.0
    # faces: area, area gradient (tension), volume and its gradient, mixed areas
    area = 0.0
    vol6 = 0.0
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        e01 = sub(x, i1, i0)
        e02 = sub(x, i2, i0)
        e12 = sub(x, i2, i1)
        cr = cross(e01, e02)
        twoA = np.sqrt(dot(cr, cr))
        area += 0.5 * twoA
        nx, ny, nz = cr[0] / twoA, cr[1] / twoA, cr[2] / twoA
        # tension: F_i −= γ·½ n × (x_k − x_j) for the cycle (i, j, k)
        g = 0.5 * gamma
        for (i, ex, ey, ez) in ((i0, e12[0], e12[1], e12[2]),
                                (i1, -e02[0], -e02[1], -e02[2]),
                                (i2, e01[0], e01[1], e01[2])):
            F[i, 0] -= g * (ny * ez - nz * ey)
            F[i, 1] -= g * (nz * ex - nx * ez)
            F[i, 2] -= g * (nx * ey - ny * ex)
        # volume gradient: (x_j × x_k)/6
        a = (x[i0, 0], x[i0, 1], x[i0, 2])
        b = (x[i1, 0], x[i1, 1], x[i1, 2])
        c = (x[i2, 0], x[i2, 1], x[i2, 2])
        bc = cross(b, c)
        ca = cross(c, a)
        ab = cross(a, b)
        vol6 += dot(a, bc)
        for s in range(3):
            gV[i0, s] += bc[s] / 6.0
            gV[i1, s] += ca[s] / 6.0
            gV[i2, s] += ab[s] / 6.0
        add_mixed_area(A, i0, i1, i2, e01, e02, e12, twoA)
    V = vol6 / 6.0
    P = P0 - K * (V - V_star) / V_star
    for i in range(node_lo, node_hi):
        F[i, 0] += P * gV[i, 0]
        F[i, 1] += P * gV[i, 1]
        F[i, 2] += P * gV[i, 2]
        d = lambda_l * A[i]
        diag[i, 0, 0] += d
        diag[i, 1, 1] += d
        diag[i, 2, 2] += d
    E_p = -P0 * V + 0.5 * K * (V - V_star) ** 2 / V_star
    E_s = spring_energy_forces(x, edges, d0, k_s, F)
    E_b = bending_energy_forces(x, hinges, cos0, sin0, k_b, F)
    return E_s, E_b, gamma * area, E_p, V


def _baseline_forces(cell, sim, x):
    """F and the friction matrix of ``cell.add`` at x, with the reference cortex kernel."""
    m = cell.material
    n = len(x)
    F = np.zeros_like(x)
    fb = sim.friction_builder(n)
    A, gV = np.zeros(n), np.zeros((n, 3))
    cortex_forces_reference(x, cell.faces, cell.edges, cell.d0, cell.k_s, cell.hinges, cell.cos0,
                            cell.sin0, cell.k_b, m.gamma, cell.P0, m.K, cell.V_star, cell.lambda_l,
                            cell.offset, cell.offset + cell.n, F, fb.diag, A, gV)
    fb.add_pairs(cell.edges, cell.visc_blocks)
    if fb.h > 0.0:
        fb.add_rank_one(gV, fb.h * m.K / cell.V_star)
    return F, fb


def _warm(states):
    """The states with x and v copied just before use (untimed): in a step they come hot from
    the previous step's update, while the kept states have long left the caches."""
    for s in states:
        yield State(s.x.copy(), s.v.copy(), s.t, s.step, s.dt, s.cg_iters, s.residual, s.F_max)


def _rel(a, b) -> float:
    s = np.abs(b).max()
    return float(np.abs(a - b).max() / s) if s > 0 else float(np.abs(a - b).max())


def bench(n: int, steps: int, F_res: float | None) -> None:
    over = [f"mesh.vertices={n}"] + ([f"solver.F_res={F_res}"] if F_res is not None else [])
    cfg = load_config(None, over)        # Table 1 / S3 cell, dt 1 ms
    cell = make_cell(cfg)
    x = np.array(cell.rest_positions())
    x *= 1 + 0.02 * np.random.default_rng(0).uniform(-1, 1, (n, 1))
    sim = Simulation.from_config([cell], cfg.solver)
    tol = sim.F_res
    st = State(x, np.zeros_like(x))
    for _ in range(20):
        st = sim.step(st)

    # compile (or load from numba's cache) every kernel timed below
    Fb, fbb = _baseline_forces(cell, sim, st.x)
    Lb = fbb.build()
    pcg_kernel(Lb.diag, Lb.pairs, Lb.blocks, Lb.lr_u, Lb.lr_c, Fb, st.v, tol, sim.max_cg_iter)
    F, L = sim.forces_and_friction(st.x, st.t)
    pcg_kernel(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, F, st.v, tol, sim.max_cg_iter)

    # the step as the experiments take it
    st0, its = st, 0
    w0, t0 = time.perf_counter(), tt()
    for _ in range(steps):
        st = sim.step(st)
        its += st.cg_iters
    t_step = (tt() - t0) / steps * 1e3
    w_step = (time.perf_counter() - w0) / steps * 1e3
    states = [st0]                  # the same states again, kept (not while timing the step:
    for _ in range(steps - 1):      # keeping them makes every step's arrays fresh memory)
        states.append(sim.step(states[-1]))

    # its split, and the baseline, on the same states (one pass each: alternating them state by
    # state would let each evict the other's arrays from the caches)
    T = dict.fromkeys(("forces", "assembly", "pcg", "checks", "b_forces", "b_assembly", "b_pcg"), 0.0)
    its_split = 0
    # ours starts each PCG where Simulation.warm_start does (the secant of the last two
    # velocities), the baseline from the last velocity (the solver before)
    guess = [states[0].v] + [secant_guess(b.v, a.v, b.dt, a.dt) for a, b in zip(states, states[1:])]
    for s, g in zip(_warm(states), guess):
        t0 = tt()
        F = np.zeros_like(s.x)
        fb = sim.friction_builder(len(s.x))
        for term in sim.terms:
            term.add(s.x, F, fb, s.t)
        t1 = tt()
        L = fb.build()
        form = SolverForm(L)
        t2 = tt()
        v, it, res = pcg_parts(*form.args(), F, g, tol, sim.max_cg_iter)
        its_split += it
        t3 = tt()
        # the rest of the step (as Simulation.velocities and .step): checks and the Euler update
        np.isfinite(F).all()
        F_max = float(np.sqrt((F * F).sum(axis=1)).max())
        np.isfinite(res) and np.isfinite(v).all()
        vmax = float(np.sqrt((v ** 2).sum(axis=1)).max())
        sim._check_reversal(v, s, vmax)
        State(s.x + sim.dt * v, v, s.t + sim.dt, s.step + 1, sim.dt, it, res, F_max)
        t4 = tt()
        for k, dt in zip(("forces", "assembly", "pcg", "checks"), (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            T[k] += dt
    b_its = 0
    for s in _warm(states):
        t0 = tt()
        Fb, fbb = _baseline_forces(cell, sim, s.x)
        t1 = tt()
        Lb = fbb.build()
        pairs, blocks = Lb.pairs, Lb.blocks          # concatenated block form
        t2 = tt()
        vb, itb, _ = pcg_kernel(Lb.diag, pairs, blocks, Lb.lr_u, Lb.lr_c, Fb, s.v, tol, sim.max_cg_iter)
        t3 = tt()
        for k, dt in zip(("b_forces", "b_assembly", "b_pcg"), (t1 - t0, t2 - t1, t3 - t2)):
            T[k] += dt
        b_its += itb
    # agreement with the baseline (untimed): forces, velocities, CG iterations, on every state
    dF = dv = 0.0
    dit = 0
    for s in states:
        F, L = sim.forces_and_friction(s.x, s.t)
        v, it, _ = pcg(L, F, s.v, tol, sim.max_cg_iter)
        Fb, fbb = _baseline_forces(cell, sim, s.x)
        Lb = fbb.build()
        vb, itb, _ = pcg_kernel(Lb.diag, Lb.pairs, Lb.blocks, Lb.lr_u, Lb.lr_c, Fb, s.v, tol, sim.max_cg_iter)
        dF, dv = max(dF, _rel(F, Fb)), max(dv, _rel(v, vb))
        dit += it != itb
    sim.reversals = 0
    T = {k: v / steps * 1e3 for k, v in T.items()}
    ours = T["forces"] + T["assembly"] + T["pcg"] + T["checks"]
    base = T["b_forces"] + T["b_assembly"] + T["b_pcg"] + T["checks"]
    print(f"N_v = {n:6d}, F_res = {tol * 1e3:g} pN: {t_step:.3f} ms/step thread time ({w_step:.3f} ms wall), "
          f"{its / steps:.2f} CG iterations/step (warm start)")
    print(f"    ours:     forces {T['forces']:.3f}  assembly {T['assembly']:.3f}  pcg {T['pcg']:.3f}  "
          f"checks {T['checks']:.3f}  = {ours:.3f} ms ({its_split / steps:.2f} CG iterations/step)")
    print(f"    baseline: forces {T['b_forces']:.3f}  assembly {T['b_assembly']:.3f}  pcg {T['b_pcg']:.3f}  "
          f"checks {T['checks']:.3f}  = {base:.3f} ms ({b_its / steps:.2f} CG iterations/step)")
    print(f"    baseline / ours: forces {T['b_forces'] / T['forces']:.2f}x, pcg {T['b_pcg'] / T['pcg']:.2f}x, "
          f"step {base / ours:.2f}x;  max relative difference: forces {dF:.1e}, velocities {dv:.1e}, "
          f"steps with other CG iteration counts {dit}")

    # PCG vs scipy on the same system, cold start, same tolerance and preconditioner
    F, L = sim.forces_and_friction(st.x, st.t)
    A_blk = FrictionMatrix(L.diag, parts=L.parts).to_csr()      # without the rank-one parts
    lr = [(c, u.ravel()) for u, c in zip(L.lr_u, L.lr_c)]
    A = sla.LinearOperator(A_blk.shape, matvec=lambda y: A_blk @ y + sum(c * u * (u @ y) for c, u in lr),
                           dtype=np.float64)
    Minv = _block_jacobi(L.diag, L.pairs, L.blocks)
    M = sp.block_diag(list(Minv), format="csr")
    b = F.ravel()
    # scipy's cg stops on ||r||₂ ≤ rtol·||b||₂; pick rtol so that it reaches our max-norm residual
    v_ours, it_ours, res = pcg(L, F, None, tol)
    r = b - A.matvec(v_ours.ravel())
    rtol = np.linalg.norm(r) / np.linalg.norm(b)
    reps = 20
    t0 = tt()
    for _ in range(reps):
        pcg(L, F, None, tol)
    t_ours = (tt() - t0) / reps
    t0 = tt()
    for _ in range(reps):
        v_blk, it_blk, _ = pcg_kernel(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, F, np.zeros_like(F), tol, 2000)
    t_blk = (tt() - t0) / reps
    count = {"n": 0}
    t0 = tt()
    for _ in range(reps):
        v_sp, info = sla.cg(A, b, rtol=rtol, atol=0.0, M=M, maxiter=5000,
                            callback=lambda _: count.__setitem__("n", count["n"] + 1))
    t_sp = (tt() - t0) / reps
    res_sp = np.abs(b - A.matvec(v_sp)).max()
    print(f"    PCG cold start: ours {t_ours * 1e3:.3f} ms ({it_ours} it, max residual {res * 1e3:.3g} pN), "
          f"scipy cg {t_sp * 1e3:.3f} ms ({count['n'] // reps} it, max residual {res_sp * 1e3:.3g} pN): "
          f"ours {t_sp / t_ours:.1f}x faster")
    print(f"    block-form PCG {t_blk * 1e3:.3f} ms ({it_blk} it): ours {t_blk / t_ours:.2f}x faster, "
          f"velocities equal to {np.abs(v_blk - v_ours).max() / np.abs(v_blk).max():.1e} (relative)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--vertices", type=int, nargs="*", default=[2562, 10242])
    ap.add_argument("--F-res", type=float, nargs="*", default=[None],
                    help="CG tolerances nN (default: the config's solver.F_res)")
    args = ap.parse_args()
    import numba
    print(f"numba threads: {numba.get_num_threads()}")
    for n in args.vertices:
        for F_res in args.F_res:
            bench(n, args.steps, F_res)


if __name__ == "__main__":
    main()
