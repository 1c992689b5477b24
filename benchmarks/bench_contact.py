"""Benchmark: contact detection and MD contact forces for two 2562-vertex icospheres (R = 6 µm)
pressed into each other by ~0.5 µm (overlapping caps flattened onto the mid-plane).

Run:  python benchmarks/bench_contact.py      (prints ms per call; first call compiles)
"""

from __future__ import annotations

import time

import numpy as np

from cellshell.contact import (
    ContactDetector, Plane, cell_contact, find_pairs, triangle_curvature,
)
from cellshell.mesh import icosphere, random_rotation
from cellshell.solver.friction import FrictionBuilder


def setup(nv=2562, R=6.0, press=0.5):
    m = icosphere(nv, R)
    xa = m.vertices.copy()
    xb = m.vertices @ random_rotation(1).T + np.array([2 * R - press, 0.0, 0.0])
    mid = R - press / 2
    xa[:, 0] = np.minimum(xa[:, 0], mid + 0.01)          # flattened caps, 20 nm apart-overlap
    xb[:, 0] = np.maximum(xb[:, 0], mid - 0.01)
    x = np.vstack([xa, xb])
    faces = np.vstack([m.faces, m.faces + len(xa)])
    fb = np.repeat([0, 1], len(m.faces)).astype(np.int64)
    return x, faces, fb


def timeit(fn, n=20):
    fn()                                                  # compile / warm up
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return 1e3 * (time.perf_counter() - t) / n


def main():
    x, faces, fb = setup()
    h0, margin, skin = 0.05, 0.15, 0.1
    kap = triangle_curvature(x, faces)
    pairs = find_pairs(x, faces, fb, margin + skin)
    N = len(x)
    E, nu, w = [1.0, 1.0], [1 / 3, 1 / 3], 0.5
    det = ContactDetector(margin, skin)

    def contact(mode):
        F = np.zeros((N, 3))
        fr = FrictionBuilder(N)
        return cell_contact(x, faces, fb, kap, pairs, E, nu, w, h0, lambda_n=1.0, lambda_t=0.1,
                            F=F, fric=fr, node_area=np.zeros(N), node_normal=np.zeros((N, 3)),
                            md_mode=mode)

    st = contact("geometric")
    print(f"nodes {N}, faces {len(faces)}, candidate pairs {len(pairs)}, active {st.n_active}, "
          f"contact area {st.total_area:.2f} µm²")
    print(f"triangle_curvature           {timeit(lambda: triangle_curvature(x, faces)):8.2f} ms")
    print(f"find_pairs (grid rebuild)    {timeit(lambda: find_pairs(x, faces, fb, margin + skin)):8.2f} ms")
    print(f"ContactDetector.pairs (reuse){timeit(lambda: det.pairs(x, faces, fb), 200):8.3f} ms")
    print(f"cell_contact geometric MD    {timeit(lambda: contact('geometric')):8.2f} ms")
    print(f"cell_contact full MD         {timeit(lambda: contact('full')):8.2f} ms")
    print(f"cell_contact local law       {timeit(lambda: contact('local')):8.2f} ms  (range h0)")
    pl = Plane([0, 0, -5.9], [0, 0, 1], w_background=0.3)
    print(f"Plane.add_contact (all faces){timeit(lambda: pl.add_contact(x, faces, kap, 1.0, 1/3)):8.2f} ms")


if __name__ == "__main__":
    main()
