"""Least-squares fits of sweep results to the paper's scaling laws (analysis; reads tables only).

* :func:`linear_fit`: ordinary least squares with standard errors.
* :func:`interfacial_fit` (Fig. S9, Table S5): A_c/(4πR²) ≈ a0 + a1·γ_cc/γ + a2·w_cc/γ.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def linear_fit(X, y) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients β (p,) of y ≈ X·β (X (n, p), n > p) and their standard errors (p,):
    σ²(XᵀX)⁻¹ with σ² = RSS/(n − p)."""
    X, y = np.asarray(X, float), np.asarray(y, float)
    n, p = X.shape
    if n <= p:
        raise ValueError(f"{n} points cannot fit {p} coefficients with standard errors (need more than {p})")
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    r = y - X @ beta
    cov = (r @ r) / (n - p) * np.linalg.inv(X.T @ X)
    return beta, np.sqrt(np.diag(cov))


def interfacial_fit(table: pd.DataFrame, gamma: float, R: float, A_c: str = "A_c", w: str = "contact.w",
                    gamma_cc: str = "contact.gamma_cc") -> dict[str, float]:
    """Fig. S9 / Table S5: fit A_c/(4πR²) = a0 + a1·γ_cc/γ + a2·w_cc/γ over the rows of ``table``
    (A_c µm², w_cc and γ_cc nN/µm; γ nN/µm, R µm). Returns a0, a1, a2 and their standard errors
    a0_se, a1_se, a2_se, and the number of points n (the paper: a1 = 0.0275 ± 0.001,
    a2 = 0.345 ± 0.005)."""
    d = table[[A_c, w, gamma_cc]].dropna()
    X = np.column_stack([np.ones(len(d)), d[gamma_cc] / gamma, d[w] / gamma])
    beta, se = linear_fit(X, d[A_c] / (4.0 * np.pi * R * R))
    out = {f"a{k}": float(b) for k, b in enumerate(beta)}
    out.update({f"a{k}_se": float(s) for k, s in enumerate(se)})
    out["n"] = len(d)
    return out
