"""Micropipette aspiration: Laplace limit, parameter trends, invariances, bad input."""

import numpy as np
import pytest
from joblib import Parallel, delayed

from cellshell.config import ConfigError, load_config
from cellshell.contact.pipette import wall_overlap
from cellshell.experiments import run_experiment
from cellshell.theory import P_c_liquid_drop

QUICK = "configs/ma_quick.yaml"


def _P_c(overrides, path=QUICK):
    res = run_experiment("ma", load_config(path, overrides))
    assert res.status.value == "ok", res.summary()
    return res.values["P_c"]


ADAPTIVE = ["solver.adaptive=true"]       # the adaptive step at its default tolerance
FINE = ["mesh.vertices=2562"] + ADAPTIVE
LIQUID = FINE + ["cell.E_c=0.1", "cell.gamma=0.9", "cell.eta_c=0.2", "ma.R_o=8", "ma.slow_fraction=0.7",
                 "ma.slow_factor=0.05"]
TRENDS = {"cell.E_c": (8.0, 15.0, 30.0), "cell.t_c": (0.15, 0.3, 0.6), "cell.gamma": (0.0, 0.4, 0.9)}
# a nearly liquid cortex (E_c·t_c = γ/180): its volume mode is faster than 2/Δt at Table S1's
# Δt = 0.75 ms, so forward Euler diverges there (tests/test_solver.py has the stability limit)
SOFT = ["cell.E_c=0.05", "cell.t_c=0.1", "cell.gamma=0.9"]


@pytest.fixture(scope="module")
def P_c():
    """P_c (kPa) of every MA run of this module, in one pool of two workers (the longest first):
    the liquid drop and a rotated pair at 2562 vertices, the trends and a half-rate ramp at 642
    (the middle value of each trend is the quick config itself, run once), all with the
    adaptive step; the quick config at its fixed Table S1 step; the soft cell with the implicit
    step at Table S1's Δt and with forward Euler at 0.3 ms."""
    runs = {"liquid": LIQUID, "fine": FINE, "fine_rotated": FINE + ["mesh.rotation_seed=1"],
            "fixed": [], "soft_explicit": SOFT + ["solver.scheme=explicit", "solver.dt=0.3 ms"],
            "soft_implicit": SOFT, "half_rate": ADAPTIVE + ["ma.rate=0.0125"], "base": ADAPTIVE}
    for key, values in TRENDS.items():
        runs[f"{key}={values[0]}"] = ADAPTIVE + [f"{key}={values[0]}"]
        runs[f"{key}={values[2]}"] = ADAPTIVE + [f"{key}={values[2]}"]
    return dict(zip(runs, Parallel(n_jobs=2)(delayed(_P_c)(o) for o in runs.values())))


def test_wall_overlap_geometry():
    """Penetration and outward normal of the torus-capped cylinder (R_p = 3.5, R_r = 0.5, z_m = 0)."""
    x = np.array([
        [3.4, 0.0, 2.0],    # inside the bore: free
        [3.6, 0.0, 2.0],    # 0.1 into the inner wall: pushed towards the axis
        [0.0, 4.4, 2.0],    # 0.1 into the outer face of the wall
        [4.0, 0.0, -0.4],   # in the torus, 0.1 below its centre circle
        [3.0, 0.0, -1.0],   # in front of the mouth: free
    ])
    d, n = wall_overlap(x, 3.5, 0.5, 0.0)
    np.testing.assert_allclose(d, [0.0, 0.1, 0.1, 0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(n[1], [-1, 0, 0])
    np.testing.assert_allclose(n[2], [0, 1, 0])
    np.testing.assert_allclose(n[3], [0, 0, -1])
    # a flat tip face out to R_o = 8: a node 0.05 behind the face plane z = −0.5
    d, n = wall_overlap(np.array([[6.0, 0.0, -0.45]]), 3.5, 0.5, 0.0, 8.0)
    np.testing.assert_allclose(d, [0.05])
    np.testing.assert_allclose(n[0], [0, 0, -1])


def test_wall_force_and_drag_share_exactly_the_cell_area():
    """S31–S32 with node and edge-midpoint probes: a tiny cell pressed 0.1 µm into the inner wall
    gets F = k_p·ΣA_i·δ towards the axis (probe areas add up to the cell's area), no aspiration
    force outside the bore, and a symmetric PSD drag A[λ_n nnᵀ + λ_t(I − nnᵀ)] in total."""
    from cellshell.contact.pipette import Pipette
    from cellshell.mesh import icosphere
    from cellshell.model import Cell, CellMaterial
    from cellshell.solver.friction import FrictionBuilder

    cell = Cell(icosphere(642, 0.002), CellMaterial(R=0.002))
    x = cell.ref.vertices + np.array([3.6, 0.0, 2.0])         # δ = 0.1 ± 0.002 in the wall
    pip = Pipette(R_p=3.5, R_r=0.5, z_m=0.0, k_p=40.0, lambda_n_p=5.0, lambda_t_p=0.1, cell=cell, dP=0.3)
    F = np.zeros_like(x)
    fb = FrictionBuilder(len(x))
    pip.add(x, F, fb, 0.0)
    A = cell.geometry(x)[0].sum()
    np.testing.assert_allclose(F.sum(axis=0), [-40.0 * A * 0.1, 0.0, 0.0], rtol=1e-3, atol=1e-12)
    D = fb.diag.sum(axis=0)
    np.testing.assert_allclose(D, A * np.diag([5.0, 0.1, 0.1]), rtol=1e-2, atol=1e-9 * A)
    assert np.all(np.linalg.eigvalsh(fb.diag) >= -1e-15)


@pytest.mark.parametrize("where,center,rtol", [
    ("flat face", (6.0, 0.0, -0.4), 1e-6),       # δ = 0.1 behind the face z = −0.5 (R_o = 8)
    ("tip torus", (4.0, 0.0, -0.49), 0.03),      # δ = 0.01 into the torus, 0.49 below its centre circle
])
def test_implicit_wall_stiffness_is_the_stiffness_of_a_rigid_push(where, center, rtol):
    """The linearly implicit step puts h·k_p·A_p·n̂n̂ᵀ of every wall probe into the friction
    matrix (S31). For a rigid translation ε·ẑ of a tiny cell in the wall that is its stiffness:
    −dF_z/dε = Σ k_p·A_p·n_z² = Σ_i (Λ_h − Λ_0)_zz/h, exactly on the flat tip face and up to the
    turning of the torus normal, δ/(R_r − δ) = 2 %, on the torus."""
    from cellshell.contact.pipette import Pipette
    from cellshell.mesh import icosphere
    from cellshell.model import Cell, CellMaterial
    from cellshell.solver.friction import FrictionBuilder

    cell = Cell(icosphere(642, 0.002), CellMaterial(R=0.002))
    pip = Pipette(R_p=3.5, R_r=0.5, z_m=0.0, k_p=40.0, lambda_n_p=5.0, lambda_t_p=0.1, cell=cell, R_o=8.0)
    x = cell.ref.vertices + np.array(center)
    h, eps = 1e-3, 1e-7

    def wall(x, implicit):
        F = np.zeros_like(x)
        fb = FrictionBuilder(len(x), dt=h, implicit=implicit)
        cell.geometry(x)
        pip.add(x, F, fb, 0.0)
        return F, fb.diag

    k_implicit = (wall(x, True)[1] - wall(x, False)[1])[:, 2, 2].sum() / h
    dz = np.array([0.0, 0.0, eps])
    k_fd = -(wall(x + dz, False)[0][:, 2].sum() - wall(x - dz, False)[0][:, 2].sum()) / (2 * eps)
    assert k_fd > 0, where
    assert k_implicit == pytest.approx(k_fd, rel=rtol), (where, k_implicit, k_fd)


def test_liquid_drop_limit_follows_laplace(P_c):
    """E_c, k_b → 0, γ = 0.9: P_c = 2γ(1/R_p − 1/R_c) within 5% (R_c from the conserved volume).

    2562 vertices: the tip torus (R_r = 0.5 µm) must be resolved, which 642 vertices (edges of
    ~1 µm) do not. The tip has a flat face (ma.R_o) so that, as in the Laplace reference, the
    cell outside the pipette is a free sphere truncated at the mouth and cannot flow round the
    thin tip. The drop's critical point is an instability with critical slowing down, so a
    ramp overshoots it by rate × (a diverging relaxation time): the final ramp is slowed 20×
    and the cortex viscosity lowered (viscosities do not change equilibria). Held pressures
    bracket the instability independently: 0.19 kPa stays put at L_p ≈ 0.73 R_p, 0.215 kPa
    flows in (reference 0.2065 kPa).
    """
    P = P_c["liquid"]
    P_ref = P_c_liquid_drop(0.9, 6.0, 3.5)
    assert abs(P / P_ref - 1) < 0.05, (P, P_ref)


@pytest.mark.parametrize("key", list(TRENDS))
def test_P_c_grows_with_stiffness_thickness_and_tension(P_c, key):
    lo, mid, hi = TRENDS[key]
    section, name = key.split(".")
    assert getattr(getattr(load_config(QUICK), section), name) == mid     # "base" is the middle value
    P = [P_c[f"{key}={lo}"], P_c["base"], P_c[f"{key}={hi}"]]
    assert P[0] < P[1] < P[2], dict(zip(TRENDS[key], P))


def test_rotation_barely_changes_P_c(P_c):
    """Independent rotations at 2562 vertices: < 3% (642 vertices, which do not resolve the tip
    torus, differ by 7%: docs/validation.md)."""
    assert abs(P_c["fine_rotated"] / P_c["fine"] - 1) < 0.03, (P_c["fine"], P_c["fine_rotated"])


def test_half_the_ramp_rate_barely_changes_P_c(P_c):
    """Quasi-static ramp: half the rate changes P_c by < 2% (642 vertices)."""
    assert abs(P_c["half_rate"] / P_c["base"] - 1) < 0.02, (P_c["base"], P_c["half_rate"])


def test_the_adaptive_step_agrees_with_the_papers_fixed_step(P_c):
    """The adaptive step (solver.dx_tol = 0.1 nm, steps up to 50 ms) against Table S1's fixed
    Δt = 0.75 ms for the quick config: within 1%."""
    assert abs(P_c["base"] / P_c["fixed"] - 1) < 0.01, (P_c["fixed"], P_c["base"])


def test_a_nearly_liquid_cortex_follows_laplace_at_the_papers_dt_with_the_implicit_step(P_c):
    """E_c·t_c = γ/180 at Table S1's Δt = 0.75 ms: forward Euler diverges (a period-2 oscillation
    of the volume mode), the linearly implicit step gives the liquid-drop P_c within 3%, and
    agrees within 1% with forward Euler at 0.3 ms, below its stability limit. At 642 vertices
    (tip torus not resolved) this cell's P_c depends on the ramp (0.143 kPa ten times slower,
    docs/validation.md): the test is of the step at the paper's protocol; the rate-free liquid
    limit is tests/test_quasistatic.py's, at 2562 vertices."""
    res = run_experiment("ma", load_config(QUICK, SOFT + ["solver.scheme=explicit"]))
    assert res.status.value == "diverged" and "period-2" in res.message, res.summary()
    P_ref = P_c_liquid_drop(0.9, 6.0, 3.5)
    assert abs(P_c["soft_implicit"] / P_ref - 1) < 0.03, (P_c["soft_implicit"], P_ref)
    assert abs(P_c["soft_implicit"] / P_c["soft_explicit"] - 1) < 0.01, (P_c["soft_implicit"], P_c["soft_explicit"])


@pytest.mark.parametrize("override,field", [
    ("ma.R_p=6.5", "ma.R_p"),
    ("ma.rate=-0.01", "ma.rate"),
    ("ma.k_p=-1", "ma.k_p"),
    ("ma.R_o=3.9", "ma.R_o"),
])
def test_bad_input_is_rejected_clearly(override, field):
    with pytest.raises(ConfigError) as e:
        load_config(QUICK, [override])
    msg = str(e.value)
    assert field in msg and "\n" not in msg


def test_not_reached_is_a_status_not_an_exception():
    res = run_experiment("ma", load_config(QUICK, ["ma.P_max=0.02", "ma.rate=0.1"]))
    assert res.status.value == "not_reached"
    assert np.isnan(res.values["P_c"]) and res.values["L_p"] < 3.5
    assert len(res.tables["curve"]) > 2


def test_L_p_from_the_front_adds_the_tip_rounding():
    """``ma.L_p_from: front`` measures the tongue from the tip face z_m − R_r: the same shape
    reads R_r longer (so L_p = R_p comes at a lower pressure; docs/validation.md)."""
    from cellshell.experiments.ma import setup

    cfg = load_config("configs/ma_quick.yaml")
    cell, pip, x = setup(cfg)
    x = x.copy()
    x[np.argmax(x[:, 2]), 2] = pip.z_m + 1.3             # a tongue tip 1.3 µm past the mouth
    assert pip.aspirated_length(x) == pytest.approx(1.3)
    assert pip.aspirated_length(x, "front") == pytest.approx(1.3 + cfg.ma.R_r)
    x[:, 2] -= 2.0                                      # a cell short of the front reads 0
    assert pip.aspirated_length(x, "front") == 0.0
