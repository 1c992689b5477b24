"""Benchmark: time per step of an adhering doublet (issue #3), split into detection, contact
forces, other forces, assembly and PCG.

Two Table 1 cells (``configs/adhere.yaml``, 2×2562 vertices by default) adhere for
``--settle`` s of simulated time; then ``--steps`` steps are timed. Each part is timed with
the same calls :class:`cellshell.contact.term.CellCellContact` and
:class:`cellshell.solver.integrate.Simulation` make, so the parts add up to the step.

Run:  python benchmarks/bench_doublet.py [--vertices 2562] [--settle 1.0] [--steps 300] [--model local]
(prints ms per step; numba compiles on the first call and is cached afterwards)
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from cellshell.config import load_config
from cellshell.experiments.adhere import setup_doublet
from cellshell.solver.integrate import Simulation, State
from cellshell.solver.pcg import pcg


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, default=2562)
    ap.add_argument("--settle", type=float, default=1.0, help="s of adhesion before timing")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--F-res", type=float, default=None, help="CG tolerance, nN (default: config)")
    ap.add_argument("--cold", action="store_true", help="start CG from v = 0, not the last v")
    ap.add_argument("--model", default="local", help="contact.model: local | sphere")
    args = ap.parse_args()
    over = [f"mesh.vertices={args.vertices}", f"contact.model={args.model}"]
    if args.F_res is not None:
        over.append(f"solver.F_res={args.F_res}")
    cfg = load_config("configs/adhere.yaml", over)
    a, b, contact, x = setup_doublet(cfg)
    sim = Simulation.from_config([a, b, contact], cfg.solver)
    st = State(x, np.zeros_like(x))
    while st.t < args.settle:
        st = sim.step(st)
    T = dict.fromkeys(["detection + curvature", "", "contact forces", "other forces", "assembly",
                       "PCG", "update"], 0.0)
    clk = time.perf_counter
    n_pairs = n_active = cg = 0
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
        t2 = t3 = clk()
        contact.forces(x, F, fb, pairs, kappa)
        s = contact.stats
        t4 = clk()
        L = fb.build()
        t5 = clk()
        v, it, _ = pcg(L, F, 0.0 * st.v if args.cold else st.v, sim.F_res, sim.max_cg_iter)
        t6 = clk()
        st = State(x + sim.dt * v, v, st.t + sim.dt, st.step + 1)
        t7 = clk()
        for k, dt in zip(T, (t2 - t1, t3 - t2, t4 - t3, t1 - t0, t5 - t4, t6 - t5, t7 - t6)):
            T[k] += dt
        n_pairs += len(pairs)
        n_active += s.n_active
        cg += it
    total = clk() - t_all
    n = args.steps
    A = 0.5 * (contact.contact_area(a) + contact.contact_area(b))
    print(f"contact.model {args.model} (range h = {contact.h:.3f} µm), F_res {1e3 * sim.F_res:g} pN, "
          f"{'cold' if args.cold else 'warm'} start")
    print(f"doublet 2×{args.vertices} vertices after {args.settle:g} s: R_c = {np.sqrt(A / np.pi):.2f} µm, "
          f"{n_pairs / n:.0f} candidate / {n_active / n:.0f} active pairs, {cg / n:.1f} CG iterations")
    for k, v in T.items():
        if k:
            print(f"  {k:23s} {1e3 * v / n:7.3f} ms")
    print(f"  {'total':23s} {1e3 * total / n:7.3f} ms per step (target ≤ 4 ms)")


if __name__ == "__main__":
    main()
