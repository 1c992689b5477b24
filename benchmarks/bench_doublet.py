"""Benchmark: time per step of an adhering doublet (issue #3), split into detection, contact
forces, other forces, assembly, PCG and the step's checks.

Two Table 1 cells (``configs/adhere.yaml``, 2×2562 vertices by default) adhere for
``--settle`` s of simulated time; then ``--steps`` steps are timed. Each part is timed with
the same calls :class:`cellshell.contact.term.CellCellContact` and
:class:`cellshell.solver.integrate.Simulation` make, so the parts add up to the step:
"checks" are the step's F_max, v_max and velocity-reversal test (``Simulation.velocities`` /
``step``, the fused passes of :mod:`cellshell.solver.integrate`). The PCG starts where the step
starts it (``Simulation.warm_start``, :func:`cellshell.solver.integrate.secant_guess`).

Baseline in the same run: every step the same system is also solved by the block-form PCG
(:func:`cellshell.solver.pcg.pcg_kernel` on the concatenated blocks, the solver before the
solver form of :mod:`cellshell.solver.pcg`), printed with the ratio and the largest velocity
difference (rounding). With more than one numba thread, the contact forces of the last state
are also timed on one thread against all, alternated (the baseline of the threaded pair pass),
with a check that the forces are identical. ``--cpu`` times thread CPU instead of wall clock
(steadier when other jobs share the cores; one numba thread only, since it counts the main
thread).

Run:  NUMBA_NUM_THREADS=1 python benchmarks/bench_doublet.py [--vertices 2562] [--settle 1.0] [--steps 300] [--model local]
(prints ms per step; numba compiles on the first call and is cached afterwards; the contact's
pair pass runs on NUMBA_NUM_THREADS threads, default one per core)
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from cellshell.config import load_config
from cellshell.experiments.adhere import setup_doublet
from cellshell.solver.integrate import Simulation, State, _max_norm2, secant_guess
from cellshell.solver.pcg import pcg, pcg_kernel


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, default=2562)
    ap.add_argument("--settle", type=float, default=1.0, help="s of adhesion before timing")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--F-res", type=float, default=None, help="CG tolerance, nN (default: config)")
    ap.add_argument("--cold", action="store_true", help="start CG from v = 0, not the last v")
    ap.add_argument("--model", default="local", help="contact.model: local | sphere")
    ap.add_argument("--cpu", action="store_true", help="thread CPU time instead of wall clock")
    args = ap.parse_args()
    if args.cpu and numba.get_num_threads() > 1:
        ap.error("--cpu counts the main thread only: run it with NUMBA_NUM_THREADS=1")

    over = [f"mesh.vertices={args.vertices}", f"contact.model={args.model}"]
    if args.F_res is not None:
        over.append(f"solver.F_res={args.F_res}")
    cfg = load_config("configs/adhere.yaml", over)
    a, b, contact, x = setup_doublet(cfg)
    sim = Simulation.from_config([a, b, contact], cfg.solver)
    st = State(x, np.zeros_like(x))
    while st.t < args.settle:
        st = sim.step(st)
    T = dict.fromkeys(["detection + curvature", "contact forces", "other forces", "assembly",
                       "PCG", "checks", "update"], 0.0)
    clk = time.thread_time if args.cpu else time.perf_counter
    n_pairs = n_active = cg = 0
    t_ref = dv_ref = 0.0
    cg_ref = 0
    v_prev, dt_prev = st.v, 0.0          # the step's warm start (Simulation.warm_start)
    t_all = clk()
    for _ in range(args.steps):
        x = st.x
        F = np.zeros_like(x)
        fb = sim.friction_builder(len(x))
        t0 = clk()
        a.add(x, F, fb, st.t)
        b.add(x, F, fb, st.t)
        t1 = clk()
        pairs, kappa = contact.candidates(x)
        t2 = clk()
        contact.forces(x, F, fb, pairs, kappa)
        s = contact.stats
        t3 = clk()
        L = fb.build()
        t4 = clk()
        v0 = 0.0 * st.v if args.cold else secant_guess(st.v, v_prev, st.dt, dt_prev)
        v, it, _ = pcg(L, F, v0, sim.F_res, sim.max_cg_iter)
        v_prev, dt_prev = st.v, st.dt
        t5 = clk()
        # the step's checks (Simulation.velocities and .step)
        F2, _ = _max_norm2(F)
        F_max = float(np.sqrt(F2))
        vmax = float(np.sqrt(_max_norm2(v)[0]))
        sim._check_reversal(v, st, vmax)
        t6 = clk()
        st = State(x + sim.dt * v, v, st.t + sim.dt, st.step + 1, sim.dt, it, 0.0, F_max)
        t7 = clk()
        for k, dt in zip(T, (t2 - t1, t3 - t2, t1 - t0, t4 - t3, t5 - t4, t6 - t5, t7 - t6)):
            T[k] += dt
        # baseline: the block-form PCG on the same system (not part of the step)
        r0 = clk()
        v_ref, it_ref, _ = pcg_kernel(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, np.ascontiguousarray(F),
                                      np.ascontiguousarray(v0), float(sim.F_res), int(sim.max_cg_iter))
        t_ref += clk() - r0
        cg_ref += it_ref
        dv_ref = max(dv_ref, float(np.abs(v_ref - v).max() / max(np.abs(v_ref).max(), 1e-300)))
        t_all += clk() - r0          # keep the baseline out of the step's total
        n_pairs += len(pairs)
        n_active += s.n_active
        cg += it
    total = clk() - t_all
    n = args.steps
    A = 0.5 * (contact.contact_area(a) + contact.contact_area(b))
    print(f"contact.model {args.model} (range h = {contact.h:.3f} µm), F_res {1e3 * sim.F_res:g} pN, "
          f"{'cold' if args.cold else 'warm'} start, {numba.get_num_threads()} thread(s) "
          f"({numba.threading_layer()} layer), "
          f"{'thread CPU' if args.cpu else 'wall clock'}")
    print(f"doublet 2×{args.vertices} vertices after {args.settle:g} s: R_c = {np.sqrt(A / np.pi):.2f} µm, "
          f"{n_pairs / n:.0f} candidate / {n_active / n:.0f} active pairs, {cg / n:.1f} CG iterations, "
          f"{contact.detector.n_builds} list builds")
    for k, v in T.items():
        print(f"  {k:23s} {1e3 * v / n:7.3f} ms")
    print(f"  {'total':23s} {1e3 * total / n:7.3f} ms per step (target ≤ 4 ms)")
    print(f"  baseline PCG (block form, same systems): {1e3 * t_ref / n:.3f} ms, {cg_ref / n:.1f} iterations; "
          f"ours {t_ref / max(T['PCG'], 1e-300):.2f}x faster, velocities equal to {dv_ref:.1e} (relative)")
    threads = numba.get_num_threads()
    if threads > 1:
        # baseline of the threaded pair pass: the contact forces of the last state on one thread
        # against all, alternated batch by batch (minimum over the batches), and their forces
        x = st.x
        pairs, kappa = contact.candidates(x)
        best, forces = {}, {}
        for _ in range(10):
            for k in (1, threads):
                numba.set_num_threads(k)
                r0 = clk()
                for _ in range(10):
                    F = np.zeros_like(x)
                    contact.forces(x, F, sim.friction_builder(len(x)), pairs, kappa)
                best[k] = min(best.get(k, np.inf), (clk() - r0) / 10)
                forces[k] = F
        numba.set_num_threads(threads)
        print(f"  contact forces of the last state: {1e3 * best[threads]:.3f} ms on {threads} threads, "
              f"{1e3 * best[1]:.3f} ms on one ({best[1] / best[threads]:.2f}x), forces "
              f"{'identical' if np.array_equal(forces[1], forces[threads]) else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
