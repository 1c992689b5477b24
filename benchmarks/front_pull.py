"""Diagnostic: the in-plane pull of the contact front against an ideal Dugdale zone on the same mesh.

At the contact line of a tension-only doublet the adhesion of the zone 0 < g < h pulls each cell's
surface outward by σ0·(h/2) = w/2 per unit length of line (the traction σ0 = w/h along the surface
normal, integrated over the zone's height rise h/2); Young–Dupré's cos θ = 1 − w/(2γ) is that
balance. This script runs the liquid doublet of ``contact_convergence.py`` quasi-statically to
``--time`` s and prints, on the final state, the radial (outward, in the contact plane) sum of
cell A's contact forces near the contact (z < 2h) and that of an ideal zone: σ0 on the part of
each triangle of A whose gap to B along the doublet axis (ray cast, 12×12 barycentric samples)
lies in (0, h), along the triangle's normal. Their ratio is the fraction of Young–Dupré's pull
the contact law delivers on this geometry.

Run:  python benchmarks/front_pull.py [--vertices 642] [--ratio 1.0] [--time 60] [-s key=value ...]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from cellshell.config import load_config
from cellshell.experiments.adhere import adhere
from cellshell.experiments.measure import apparent_contact
from cellshell.theory import R_c_truncated_spheres
from contact_convergence import LIQUID    # the liquid doublet of the convergence benchmark

SETTINGS = ["solver.method=quasistatic", "adhere.window=5", "adhere.steady_rate=1e-3"]


def ray_gaps(pts, axis, xb, faces_b):
    """Signed distance (µm) along ``axis`` from each point to the nearest crossing of B's triangles
    (Möller–Trumbore; inf where the ray misses)."""
    B0, B1, B2 = (xb[faces_b[:, k]] for k in range(3))
    E1, E2 = B1 - B0, B2 - B0
    pv = np.cross(axis, E2)
    det = (E1 * pv).sum(1)
    live = np.abs(det) > 1e-12
    g = np.full(len(pts), np.inf)
    for k, p in enumerate(pts):
        T = p - B0
        u = (T * pv).sum(1) / np.where(live, det, 1.0)
        q = np.cross(T, E1)
        v = (q @ axis) / np.where(live, det, 1.0)
        t = (E2 * q).sum(1) / np.where(live, det, 1.0)
        hit = live & (u >= 0) & (v >= 0) & (u + v <= 1)
        if hit.any():
            g[k] = t[hit][np.argmin(np.abs(t[hit]))]
    return g


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--vertices", type=int, default=642)
    ap.add_argument("--ratio", type=float, default=1.0, help="w/γ")
    ap.add_argument("--time", type=float, default=60.0, help="s of quasi-static adhesion")
    ap.add_argument("-s", "--set", action="append", default=[], help="extra config override")
    args = ap.parse_args()
    cfg = load_config("configs/adhere_quick.yaml", LIQUID + SETTINGS + [
        f"mesh.vertices={args.vertices}", f"contact.w={0.4 * args.ratio}", f"adhere.max_time={args.time}",
        f"solver.equilibrium_time={args.time}"] + args.set)
    (a, b), contact, end, _ = adhere(cfg)
    x = end.state.x
    h, w = contact.h, cfg.contact.w
    xa, xb, f = x[:a.n], x[a.n:], a.ref.faces
    axis = xb.mean(0) - xa.mean(0)
    axis /= np.linalg.norm(axis)
    mid = 0.5 * (xa.mean(0) + xb.mean(0))

    def radial(p):
        r = (p - mid) - np.outer((p - mid) @ axis, axis)
        return r / np.linalg.norm(r, axis=-1, keepdims=True)

    F = np.zeros_like(x)
    contact.add(x, F, None, end.state.t)
    near = (mid - xa) @ axis < 2.0 * h
    pull = float((F[:a.n][near] * radial(xa[near])).sum())

    m = 12
    bary = np.array([(i, j, m - i - j) for i in range(m + 1) for j in range(m + 1 - i)], float) + 1.0 / 3.0
    bary /= bary.sum(1, keepdims=True)
    fa = f[((mid - xa[f]) @ axis < 3.0 * h).any(1)]
    fb = f[((xb[f] - mid) @ axis < 3.0 * h).any(1)]
    ideal = 0.0
    for tri in fa:
        P = xa[tri]
        nrm = np.cross(P[1] - P[0], P[2] - P[0])
        g = ray_gaps(bary @ P, axis, xb, fb)
        frac = float(((g > 0.0) & (g < h)).mean())
        if frac > 0.0:
            ideal += (w / h) * frac * 0.5 * float(nrm @ radial(P.mean(0)[None])[0])
    app = apparent_contact(xa, xb, 2.0 * h)
    ref = float(R_c_truncated_spheres(cfg.cell.R, w, cfg.cell.gamma, h))
    line = 2.0 * math.pi * app["R_c"]
    print(f"{args.vertices} vertices, w/γ = {args.ratio:g}, h = {h:.3f} µm, t = {end.state.t:.1f} s: "
          f"R_c_app = {app['R_c']:.3f} µm ({app['R_c'] / ref:.3f} of R_c(h)), θ_app = {math.degrees(app['theta']):.1f}°")
    print(f"  radial pull of the contact law {pull:.3f} nN, of the ideal zone {ideal:.3f} nN "
          f"(ratio {pull / ideal:.3f}); w/2 × 2πR_c_app = {0.5 * w * line:.3f} nN")


if __name__ == "__main__":
    main()
