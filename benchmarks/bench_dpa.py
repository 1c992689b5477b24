"""Wall time of one Fig. 4a DPA point (adhesion + pull-off, Table 1 / S3 doublet), by solver.

    NUMBA_NUM_THREADS=1 python benchmarks/bench_dpa.py [--vertices 2562] [--set k=v ...] [--no-baseline]

Runs ``configs/sweep_dpa_w.yaml``'s settings (0.25 nN/s, adhesion steady at 1 %/s) at
contact.w = 0.5 nN/µm twice in this process: forward Euler for the cell terms at the config's
fixed Δt (the baseline; the contact stiffness is implicit in both) and the linearly implicit
step with the adaptive Δt. Prints F̄_s, R_c0, steps, wall time and the speed-up. The baseline
takes 6–31 min at 2562 vertices; ``--no-baseline`` skips it. Target (issue 13): ≤ 2 min at
2562 vertices.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from cellshell.config import load_config  # noqa: E402
from cellshell.experiments import run_experiment  # noqa: E402
from cellshell.experiments.dpa import warmup  # noqa: E402

FIG4A = ["dpa.rate=0.25", "adhere.max_time=60", "adhere.steady_rate=0.01", "contact.w=0.5"]
VARIANTS = {
    "explicit, fixed dt (baseline)": ["solver.scheme=explicit", "solver.adaptive=false"],
    "implicit, adaptive dt": ["solver.scheme=implicit", "solver.adaptive=true"],
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, default=2562)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--no-baseline", action="store_true")
    args = ap.parse_args()
    warmup()
    base = None
    for name, extra in VARIANTS.items():
        baseline = "baseline" in name
        if baseline and args.no_baseline:
            continue
        cfg = load_config("configs/dpa.yaml", FIG4A + [f"mesh.vertices={args.vertices}"] + args.set + extra)
        t0 = time.perf_counter()
        res = run_experiment("dpa", cfg)
        wall = time.perf_counter() - t0
        v = res.values
        F = v.get("F_s_norm", float("nan"))
        line = (f"{name:30s}: {res.status.value}, F̄_s = {F:.4f}, R_c0 = {v.get('R_c0', float('nan')):.3f} µm, "
                f"{v.get('steps', 0)} steps, wall {wall:.1f} s")
        if baseline:
            base = (wall, F)
        elif base is not None:
            line += f"; {(F / base[1] - 1) * 100:+.2f} % and ×{base[0] / wall:.1f} against the baseline"
        print(line, flush=True)
    print(f"N_v = {args.vertices}, dt = {cfg.solver.dt * 1e3:g} ms, {' '.join(args.set)}")


if __name__ == "__main__":
    main()
