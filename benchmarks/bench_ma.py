"""Wall time of one MA point (Table S1 values, 2562 vertices) on one core, by solver.

    NUMBA_NUM_THREADS=1 python benchmarks/bench_ma.py [--config configs/ma.yaml] [--set k=v ...]

Runs the same point three ways in this process: forward Euler at the config's Δt (the
baseline, the paper's protocol), the linearly implicit step at that Δt, and the implicit step
with the adaptive Δt (solver.adaptive, default dx_tol), and quasi-static (solver.method: held
pressures relaxed to equilibria, P_c bracketed to 1 %). Prints P_c, steps, wall time, ms per
step, and each run's speed-up and P_c difference against the baseline. Targets (issue 13):
≤ 10 s for a dynamic point, ≤ 3 s quasi-static.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from cellshell.config import load_config  # noqa: E402
from cellshell.experiments import run_experiment  # noqa: E402
from cellshell.experiments.ma import warmup  # noqa: E402

VARIANTS = {
    "explicit, fixed dt (baseline)": ["solver.scheme=explicit", "solver.adaptive=false"],
    "implicit, fixed dt": ["solver.scheme=implicit", "solver.adaptive=false"],
    "implicit, adaptive dt": ["solver.scheme=implicit", "solver.adaptive=true"],
    "quasi-static": ["solver.scheme=implicit", "solver.method=quasistatic"],
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default="configs/ma.yaml")
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    warmup()
    base = None
    for name, extra in VARIANTS.items():
        cfg = load_config(args.config, args.set + extra)
        t0 = time.perf_counter()
        res = run_experiment("ma", cfg)
        wall = time.perf_counter() - t0
        v = res.values
        if base is None:
            base = (wall, v["P_c"])
        print(f"{name:30s}: {res.status.value}, P_c = {v['P_c'] * 1e3:7.2f} Pa "
              f"({(v['P_c'] / base[1] - 1) * 100:+.2f} %), {v['steps']:6d} steps, wall {wall:6.1f} s "
              f"({wall / max(v['steps'], 1) * 1e3:.3f} ms/step), ×{base[0] / wall:.1f} against the baseline")
    print(f"config {args.config} {' '.join(args.set)}, N_v = {cfg.mesh.vertices}, dt = {cfg.solver.dt * 1e3:g} ms")


if __name__ == "__main__":
    main()
