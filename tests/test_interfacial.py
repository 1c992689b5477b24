"""Interfacial tension γ_cc in the contact region (Fig. S9) and the Table S5 fit."""

import numpy as np
import pandas as pd
import pytest

from cellshell.fits import interfacial_fit, linear_fit
from cellshell.mechanics.interfacial import InterfacialTension
from cellshell.mechanics.pressure import face_tension_forces, tension_energy_forces
from cellshell.mesh import icosphere


@pytest.fixture(scope="module")
def rough():
    m = icosphere(162, 3.0)
    x = m.vertices * (1 + 0.05 * np.random.default_rng(3).uniform(-1, 1, (m.n_vertices, 1)))
    return m, x


def test_face_tension_is_minus_the_gradient_of_its_energy(rough):
    m, x = rough
    g = np.random.default_rng(4).uniform(0.1, 1.0, m.n_faces)
    F = np.zeros_like(x)
    face_tension_forces(x, m.faces, g, F)
    eps = 1e-6
    for i, d in [(0, 0), (7, 1), (50, 2)]:
        xp, xm = x.copy(), x.copy()
        xp[i, d] += eps
        xm[i, d] -= eps
        dE = (face_tension_forces(xp, m.faces, g, np.zeros_like(x))
              - face_tension_forces(xm, m.faces, g, np.zeros_like(x))) / (2 * eps)
        assert F[i, d] == pytest.approx(-dE, rel=1e-6, abs=1e-9)


def test_uniform_face_tension_is_the_cortex_tension(rough):
    m, x = rough
    F1, F2 = np.zeros_like(x), np.zeros_like(x)
    face_tension_forces(x, m.faces, np.full(m.n_faces, 0.4), F1)
    tension_energy_forces(x, m.faces, 0.4, F2)
    assert np.allclose(F1, F2, atol=1e-12)


def test_interfacial_term_acts_on_the_contact_region_by_node_fraction(rough):
    m, x = rough
    area = np.zeros(m.n_vertices)
    contact = type("C", (), {"node_area": area})()
    term = InterfacialTension(m.faces, contact, gamma=1.0, gamma_cc=0.6)
    F = np.zeros_like(x)
    term.add(x, F, None, 0.0)
    assert not F.any()                                  # no contact: no change of tension
    area[:] = 1.0                                       # all in contact: −0.4 on every face
    term.add(x, F, None, 0.0)
    ref = np.zeros_like(x)
    tension_energy_forces(x, m.faces, -0.4, ref)
    assert np.allclose(F, ref, atol=1e-12)
    area[:] = 0.0
    area[m.faces[0, 0]] = 1.0                           # one node: a third of −0.4 on its faces
    F[:] = 0.0
    term.add(x, F, None, 0.0)
    sel = np.flatnonzero((m.faces == m.faces[0, 0]).any(axis=1))
    ref[:] = 0.0
    face_tension_forces(x, m.faces[sel], np.full(len(sel), -0.4 / 3), ref)
    assert np.allclose(F, ref, atol=1e-12)


def test_linear_fit_standard_errors_match_the_scatter_of_refits():
    rng = np.random.default_rng(5)
    X = np.column_stack([np.ones(40), rng.uniform(0, 1, 40), rng.uniform(0, 1, 40)])
    beta = np.array([0.1, 0.03, 0.35])
    fits = [linear_fit(X, X @ beta + rng.normal(0, 0.01, 40)) for _ in range(400)]
    b = np.array([f[0] for f in fits])
    se = np.array([f[1] for f in fits]).mean(axis=0)
    assert np.allclose(b.mean(axis=0), beta, atol=3 * se / np.sqrt(400) + 1e-12)
    assert np.allclose(b.std(axis=0), se, rtol=0.15)


def test_interfacial_fit_recovers_table_S5_coefficients_on_synthetic_data():
    gamma, R = 1.0, 6.0
    g_cc, w = np.meshgrid(np.linspace(0.5, 1.0, 6), np.linspace(0.1, 0.9, 5))
    frac = 0.02 + 0.0275 * g_cc / gamma + 0.345 * w / gamma
    rng = np.random.default_rng(6)
    df = pd.DataFrame({"contact.gamma_cc": g_cc.ravel(), "contact.w": w.ravel(),
                       "A_c": (frac.ravel() + rng.normal(0, 1e-3, frac.size)) * 4 * np.pi * R**2})
    fit = interfacial_fit(df, gamma, R)
    assert fit["n"] == 30
    for k, ref in (("a0", 0.02), ("a1", 0.0275), ("a2", 0.345)):
        assert abs(fit[k] - ref) < 4 * fit[f"{k}_se"], (k, fit)
        assert 0 < fit[f"{k}_se"] < 0.01
    with pytest.raises(ValueError, match="cannot fit 3 coefficients"):
        interfacial_fit(df.iloc[:3], gamma, R)
