"""Friction matrix (S28) and the numba PCG against scipy."""

import numpy as np
import scipy.sparse.linalg as sla

from cellshell.mesh import icosphere
from cellshell.model import Cell, CellMaterial
from cellshell.solver.friction import FrictionBuilder
from cellshell.solver.pcg import matvec, pcg


def _friction(n=642, seed=0):
    cell = Cell(icosphere(n, 6.0), CellMaterial())
    x = cell.ref.vertices + 0.05 * np.random.default_rng(seed).standard_normal((n, 3))
    fb = FrictionBuilder(n)
    cell.add(x, np.zeros_like(x), fb, 0.0)
    # an anisotropic PSD pair block, like contact friction (S25), between two far nodes
    nrm = np.array([0.0, 0.6, 0.8])
    fb.add_pairs(np.array([[0, n - 1]]), (0.3 * np.outer(nrm, nrm) + 0.01 * np.eye(3))[None])
    return fb.build()


def test_friction_matrix_is_symmetric_positive_definite():
    L = _friction()
    A = L.to_csr()
    assert abs(A - A.T).max() < 1e-15
    w = np.linalg.eigvalsh(A.toarray())
    assert w.min() > 0
    # the block-form product equals the CSR product
    v = np.random.default_rng(1).standard_normal((L.n_nodes, 3))
    out = np.empty_like(v)
    matvec(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, v, out)
    np.testing.assert_allclose(out.ravel(), A @ v.ravel(), rtol=1e-12, atol=1e-14)


def test_pcg_matches_spsolve_to_the_tolerance():
    L = _friction()
    A = L.to_csr()
    F = np.random.default_rng(2).standard_normal((L.n_nodes, 3))
    v_ref = sla.spsolve(A.tocsc(), F.ravel()).reshape(-1, 3)
    F_res = 1e-9
    v, it, res = pcg(L, F, None, F_res=F_res)
    assert res < F_res and it > 0
    # the force residual bound carries over to the velocity through ||Λ⁻¹||
    lam_min = np.linalg.eigvalsh(A.toarray()).min()
    assert np.abs(v - v_ref).max() < np.sqrt(3 * L.n_nodes) * F_res / lam_min
    np.testing.assert_allclose(v, v_ref, rtol=1e-6, atol=1e-8 * np.abs(v_ref).max())


def test_pcg_warm_start_returns_immediately_when_converged():
    L = _friction()
    F = np.random.default_rng(3).standard_normal((L.n_nodes, 3))
    v, _, _ = pcg(L, F, None, F_res=1e-10)
    v2, it, res = pcg(L, F, v, F_res=1e-8)
    assert it == 0 and res < 1e-8
    np.testing.assert_array_equal(v, v2)


def test_wall_clock_budget_counts_from_wall_start():
    """A phase built with wall_start in the past inherits the budget spent before it (the DPA
    pull phase after the adhesion phase); a fresh Simulation starts its own."""
    import time

    import pytest

    from cellshell.solver.integrate import Simulation, State, WallTimeout

    class Drag:
        def add(self, x, F, fb, t):
            fb.diag[:] = np.eye(3)

    st = State(np.zeros((4, 3)), np.zeros((4, 3)))
    fresh = Simulation([Drag()], dt=1e-3, wall_timeout=5.0)
    assert fresh.step(st).step == 1
    late = Simulation([Drag()], dt=1e-3, wall_timeout=5.0, wall_start=time.perf_counter() - 6.0)
    with pytest.raises(WallTimeout):
        late.step(st)


def test_doublet_tolerance_resolves_a_spurious_rigid_drift():
    """The warm start's dead band (cellshell/solver/pcg.py): a resting Table S2 cell (no net
    force) that starts the solve with a rigid drift of 1 µm/s keeps it at Table S2's 5 pN,
    since the drift is resisted only by the liquid drag (0.29 pN per node at 642 vertices);
    at the doublet configs' tolerance the solve removes it."""
    from cellshell.config import load_config
    from cellshell.model import make_cell

    cfg = load_config("configs/dpa_fig3_quick.yaml")
    cell = make_cell(cfg)
    x = cell.ref.vertices.copy()
    fb = FrictionBuilder(cell.n)
    cell.add(x, np.zeros_like(x), fb, 0.0)
    L = fb.build()
    F = np.zeros_like(x)
    drift = np.tile([1.0, 0.0, 0.0], (cell.n, 1))     # µm/s
    v, it, _ = pcg(L, F, drift, F_res=5e-3)
    assert it == 0 and np.array_equal(v, drift)
    v, it, _ = pcg(L, F, drift, F_res=cfg.solver.F_res)
    assert it > 0 and np.abs(v).max() < 0.05


def test_a_period_2_oscillation_is_recorded_as_diverged():
    """Forward Euler with Δt·k/ζ = 3 on a saturating spring (force −k·clip(x, ±a)) settles
    into a bounded ±1.5a limit cycle, as the w = 0.1 doublet did at Δt = 1 ms: v_max never
    catches it, the reversal check does. At Δt·k/ζ = 0.5 the same node relaxes."""
    import pytest

    from cellshell.solver.integrate import CHATTER_STEPS, Diverged, Simulation, State

    k, a = 1.0, 0.1     # nN/µm, µm; friction ζ = 1 nN·s/µm

    class SaturatingSpring:
        def add(self, x, F, fb, t):
            fb.diag[:] = np.eye(3)
            F -= k * np.clip(x, -a, a)

    def run(dt, steps):
        sim = Simulation([SaturatingSpring()], dt=dt, F_res=1e-12)
        st = State(np.full((1, 3), 0.05), np.zeros((1, 3)))
        for _ in range(steps):
            st = sim.step(st)
        return st

    st = run(0.5, 200)
    assert np.abs(st.x).max() < 1e-6
    with pytest.raises(Diverged, match="period-2"):
        run(3.0, CHATTER_STEPS + 5)
