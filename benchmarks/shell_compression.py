"""A bare elastic shell between two plates against Reissner's point-load theory (compress).

γ = 0, K = 0, w = 0, a stiff contact (E_cc = 10⁴ kPa) and a low cortex viscosity (η_c = 0.1 kPa·s,
equilibria do not depend on it); each force held until the deformation is slower than 2e-4 µm/s.
Prints F/(k·R·ε), k = 8√(κY)/R (:func:`cellshell.theory.reissner_stiffness`), and w/t_c per force.

Run:  python benchmarks/shell_compression.py [--vertices 642 2562] [--t-c 1.0 0.5]
"""

from __future__ import annotations

import argparse
import time

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.theory import reissner_stiffness

SHELL = ["cell.gamma=0", "cell.K=0", "cell.eta_c=0.1", "compress.w=0", "contact.E_cc=10000",
         "compress.plate_drag=0.1", "compress.v_tol=2e-4", "compress.rotations=1"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, nargs="+", default=[642, 2562])
    ap.add_argument("--t-c", type=float, nargs="+", default=[1.0, 0.5], help="µm")
    ap.add_argument("--loads", type=float, nargs="+", default=[0.0625, 0.125, 0.25],
                    help="forces in nN for t_c = 1 µm (scaled by t_c², so w/t_c is the same)")
    ap.add_argument("-s", "--set", action="append", default=[], help="extra config override")
    args = ap.parse_args()
    for t in args.t_c:
        for nv in args.vertices:
            forces = [f * t * t for f in args.loads]
            cfg = load_config(None, SHELL + [f"mesh.vertices={nv}", f"cell.t_c={t}",
                                             f"compress.forces={forces}"] + args.set)
            t0 = time.perf_counter()
            res = run_experiment("compress", cfg)
            df = res.tables["equilibria"]
            k = reissner_stiffness(cfg.cell.E_c, t, cfg.cell.nu_c, cfg.cell.R)
            ratio = df.F / (k * cfg.cell.R * df.strain)
            wt = df.strain * cfg.cell.R / t
            rows = "  ".join(f"F={f:.4g} nN: {r:.3f} (w/t_c={x:.3f})" for f, r, x in zip(df.F, ratio, wt))
            print(f"t_c={t:g} µm (t_c/R={t / cfg.cell.R:.3f}) {nv:6d} vertices  F/(kRε): {rows}  "
                  f"{res.status.value}  {time.perf_counter() - t0:.0f} s wall", flush=True)


if __name__ == "__main__":
    main()
