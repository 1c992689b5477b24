"""The 7-point symmetric Gauss rule on a triangle (degree 5), defined once.

``GAUSS7_BARY`` (7, 3): barycentric coordinates of the points; ``GAUSS7_W`` (7,): weights,
summing to 1 (multiply by the triangle's area). Centroid with 9/40; the permutations of
(a1, a1, 1−2a1), a1 = (6−√15)/21, with (155−√15)/1200; of (a2, a2, 1−2a2), a2 = (6+√15)/21,
with (155+√15)/1200. Exact for polynomials up to degree 5 (used for S5–S6). Also the
8-point Gauss–Legendre rule on [0, 1] of the exact edge integrals.
"""

import numpy as np

_S15 = np.sqrt(15.0)
_A1 = (6.0 - _S15) / 21.0
_A2 = (6.0 + _S15) / 21.0
_W1 = (155.0 - _S15) / 1200.0
_W2 = (155.0 + _S15) / 1200.0

GAUSS7_BARY = np.array(
    [
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [_A1, _A1, 1.0 - 2.0 * _A1],
        [_A1, 1.0 - 2.0 * _A1, _A1],
        [1.0 - 2.0 * _A1, _A1, _A1],
        [_A2, _A2, 1.0 - 2.0 * _A2],
        [_A2, 1.0 - 2.0 * _A2, _A2],
        [1.0 - 2.0 * _A2, _A2, _A2],
    ]
)
GAUSS7_W = np.array([9.0 / 40.0, _W1, _W1, _W1, _W2, _W2, _W2])

# 8-point Gauss–Legendre on [0, 1] (edge integrals of the exact region integrators)
_x, _w = np.polynomial.legendre.leggauss(8)
GL8_X = 0.5 * (_x + 1.0)
GL8_W = 0.5 * _w

__all__ = ["GAUSS7_BARY", "GAUSS7_W", "GL8_X", "GL8_W"]
