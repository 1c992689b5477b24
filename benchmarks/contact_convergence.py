"""Contact radius against its analytic limit and under mesh refinement (the contact-front issue).

Cases (each an ``adhere`` run; R_c = √(A_c/π), A_c the contact region of the contact model;
R_c_app and θ_app the apparent contact of the free surfaces, :func:`cellshell.experiments.measure.apparent_contact`):

* ``liquid``: two tension-only cells (E_c = 0.01 kPa, so E_c·t_c = 0.75 % of γ = 0.4 nN/µm;
  K = 100 kPa; fluid meshes kept even by ``mesh.tangential_stiffness`` = γ) with w/γ = 0.25, 1.0, 1.5, against two truncated spheres with the Young–Dupré
  angle cos θ = 1 − w/(2γ) and conserved volume (:func:`cellshell.theory.R_c_truncated_spheres`),
  sharp (h = 0) and at the law's range h (the Dugdale zone's line tension);
  With ``-s contact.gamma_cc=...`` the reference is that of w + 2(γ − γ_cc) (the contact line's
  balance 2γ·cos θ = 2γ_cc − w).
* ``table1``: Table 1 doublets at w = 0.2 and 0.5 nN/µm; the reference is the finest mesh run.

Run:  python benchmarks/contact_convergence.py [--case liquid|table1] [--vertices 642 2562]
      [--model local|sphere] [--max-time 60] [-s key=value ...]
Prints one line per run (R_c, the theory or the finest mesh, wall time, steps); runs one after
the other (one core each: start two processes for two cores).
"""

from __future__ import annotations

import argparse
import math
import time

from cellshell.config import load_config
from cellshell.experiments.adhere import adhere
from cellshell.experiments.measure import apparent_contact
from cellshell.theory import R_c_truncated_spheres

LIQUID = ["cell.E_c=0.01", "cell.K=100", "cell.gamma=0.4", "solver.dt=0.5 ms", "mesh.tangential_stiffness=0.4"]


def run(nv, model, w, extra, max_time, window, rate):
    over = [f"mesh.vertices={nv}", f"contact.model={model}", f"contact.w={w}",
            f"adhere.max_time={max_time}", f"adhere.window={window}", f"adhere.steady_rate={rate}"]
    cfg = load_config("configs/adhere_quick.yaml", extra + over)
    t0 = time.perf_counter()
    (a, b), contact, end, steady = adhere(cfg)
    A = 0.5 * sum(steady.area())
    app = apparent_contact(end.state.x[:a.n], end.state.x[a.n:], 2.0 * contact.h)
    return cfg, math.sqrt(A / math.pi), app, end, time.perf_counter() - t0, contact.h


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="liquid", choices=["liquid", "table1"])
    ap.add_argument("--vertices", type=int, nargs="+", default=[642, 2562])
    ap.add_argument("--model", default="local")
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.25, 1.0, 1.5], help="w/γ (liquid)")
    ap.add_argument("--w", type=float, nargs="+", default=[0.2, 0.5], help="nN/µm (table1)")
    ap.add_argument("--max-time", type=float, default=60.0, help="s of adhesion at most")
    ap.add_argument("--window", type=float, default=10.0, help="s, steadiness window")
    ap.add_argument("--rate", type=float, default=5e-4, help="1/s, steady contact-area rate")
    ap.add_argument("-s", "--set", action="append", default=[], help="extra config override")
    args = ap.parse_args()
    rows = []
    if args.case == "liquid":
        for r in args.ratios:
            for nv in args.vertices:
                cfg, Rc, app, end, wall, h = run(nv, args.model, r * 0.4, LIQUID + args.set,
                                                 args.max_time, args.window, args.rate)
                R, w, g = cfg.cell.R, cfg.contact.w, cfg.cell.gamma
                if cfg.contact.gamma_cc is not None:    # contact line: 2γ cos θ = 2γ_cc − w
                    w = w + 2.0 * (g - cfg.contact.gamma_cc)
                ref, ref_h = (float(R_c_truncated_spheres(R, w, g, hh)) for hh in (0.0, h))
                theta = math.degrees(math.acos(1.0 - w / (2.0 * g)))
                print(f"liquid w/γ={r:<5g} {nv:6d} vertices  h={h:.3f} µm  R_c={Rc:.3f} µm ({Rc / ref:.3f})  "
                      f"R_c_app={app['R_c']:.3f} µm: {app['R_c'] / ref:.3f} of sharp {ref:.3f}, "
                      f"{app['R_c'] / ref_h:.3f} of range-h {ref_h:.3f}  θ_app={math.degrees(app['theta']):.1f}° "
                      f"(Young–Dupré {theta:.1f}°)  {end.status.value} at t={end.state.t:.1f} s  "
                      f"{end.state.step} steps  {wall:.0f} s wall", flush=True)
    else:
        for w in args.w:
            for nv in args.vertices:
                cfg, Rc, app, end, wall, h = run(nv, args.model, w, args.set, args.max_time, args.window,
                                                 args.rate)
                rows.append((w, nv, Rc))
                print(f"table1 w={w:<5g} {nv:6d} vertices  h={h:.3f} µm  R_c={Rc:.3f} µm  "
                      f"R_c_app={app['R_c']:.3f} µm  θ_app={math.degrees(app['theta']):.1f}°  "
                      f"{end.status.value} at t={end.state.t:.1f} s  {end.state.step} steps  {wall:.0f} s wall",
                      flush=True)
            fine = max((r for r in rows if r[0] == w), key=lambda r: r[1])
            for _, nv, Rc in (r for r in rows if r[0] == w):
                print(f"  w={w:g}: R_c({nv}) / R_c({fine[1]}) = {Rc / fine[2]:.3f}")


if __name__ == "__main__":
    main()
