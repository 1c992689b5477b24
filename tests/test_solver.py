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


def test_pcg_with_rank_one_parts_matches_spsolve():
    """Λ + Σ c·u·uᵀ (the implicit volume term of two cells, c up to 10⁴ × the block scale)
    applied matrix-free: matvec equals the CSR product, the solve equals spsolve."""
    L0 = _friction()
    n = L0.n_nodes
    fb = FrictionBuilder(n)
    fb.diag[:] = L0.diag
    fb.add_pairs(L0.pairs, L0.blocks)
    rng = np.random.default_rng(4)
    u1, u2 = np.zeros((n, 3)), np.zeros((n, 3))
    u1[: n // 2] = rng.standard_normal((n // 2, 3))
    u2[n // 2:] = rng.standard_normal((n - n // 2, 3))
    fb.add_rank_one(u1, 10.0)
    fb.add_rank_one(u2, 0.3)
    L = fb.build()
    A = L.to_csr()
    v = rng.standard_normal((n, 3))
    out = np.empty_like(v)
    matvec(L.diag, L.pairs, L.blocks, L.lr_u, L.lr_c, v, out)
    np.testing.assert_allclose(out.ravel(), A @ v.ravel(), rtol=1e-11, atol=1e-12)
    F = rng.standard_normal((n, 3))
    v_ref = sla.spsolve(A.tocsc(), F.ravel()).reshape(-1, 3)
    v, it, res = pcg(L, F, None, F_res=1e-9)
    assert res < 1e-9
    np.testing.assert_allclose(v, v_ref, rtol=1e-6, atol=1e-8 * np.abs(v_ref).max())


def _volume_mode(E_c, t_c, gamma):
    """A 642-vertex cell at rest, its friction Λ and the rate s = K/V*·∇VᵀΛ⁻¹∇V (1/s) of its volume
    mode, the fastest mode of a soft cell (the uniform swelling against the bulk modulus)."""
    from cellshell.config import load_config
    from cellshell.model import make_cell

    cfg = load_config("configs/ma_quick.yaml", [f"cell.E_c={E_c}", f"cell.t_c={t_c}", f"cell.gamma={gamma}"])
    cell = make_cell(cfg)
    x = np.array(cell.rest_positions())
    fb = FrictionBuilder(cell.n)
    cell.add(x, np.zeros_like(x), fb, 0.0)
    L = fb.build()
    g = cell.geometry(x)[1].copy()
    y = sla.spsolve(L.to_csr().tocsc(), g.ravel())
    # the mode itself: Λ⁻¹∇V (the generalised eigenvector of c·∇V∇Vᵀ against Λ)
    return cell, x, cell.material.K / cell.V_star * float(g.ravel() @ y), y.reshape(-1, 3)


def _volume_error_after(cell, x_rest, mode, dt, scheme, steps=40):
    """V/V* − 1 after each step from the rest state swollen along the volume mode (≈ 1e-4)."""
    from cellshell.solver.integrate import Simulation, State

    x = x_rest + 2e-3 * mode / np.abs(mode).max()
    sim = Simulation([cell], dt=dt, scheme=scheme, F_res=1e-10)
    st = State(x, np.zeros_like(x))
    errs = [cell.volume(x) / cell.V_star - 1.0]
    for _ in range(steps):
        st = sim.step(st)
        errs.append(cell.volume(st.x) / cell.V_star - 1.0)
    return np.array(errs)


def test_explicit_volume_mode_is_stable_only_below_two_over_its_rate_and_implicit_at_any_dt():
    """Forward Euler on a mode of rate s is stable only for Δt·s < 2 (S29). For a nearly liquid
    cortex (E_c·t_c = γ/180) the volume mode's s is 3·10³/s, so Table S1's Δt = 0.75 ms is
    beyond the limit: the volume error flips sign and grows at 1.2× the limit and decays at
    0.8×; the linearly implicit step decays monotonically at 1.2× and at 20× the limit."""
    cell, x, s, mode = _volume_mode(0.05, 0.1, 0.9)
    assert 0.75e-3 * s > 2.0, s                      # the paper's Δt is beyond the explicit limit
    dt_crit = 2.0 / s
    e = _volume_error_after(cell, x, mode, 1.2 * dt_crit, "explicit", steps=12)
    assert np.all(e[1:] * e[:-1] < 0) and abs(e[-1]) > 10 * abs(e[0]), e   # ×(1 − 2.4) per step
    e = _volume_error_after(cell, x, mode, 0.8 * dt_crit, "explicit")
    assert abs(e[-1]) < 0.01 * abs(e[0]), e
    for factor in (1.2, 20.0):
        e = _volume_error_after(cell, x, mode, factor * dt_crit, "implicit", steps=6)
        assert np.all(e > 0) and np.all(np.diff(e) < 0), (factor, e)
        assert e[-1] < 0.1 * e[0], (factor, e)


def test_implicit_volume_step_is_backward_euler_on_the_volume_mode():
    """On the volume mode alone the linearly implicit step contracts the volume error by
    1/(1 + Δt·s) per step (backward Euler), forward Euler by (1 − Δt·s): within 5% of it
    (the other modes and the nonlinearity of V(x) account for the rest)."""
    cell, x, s, mode = _volume_mode(0.05, 0.1, 0.9)
    for scheme, dt, factor in (("implicit", 5.0 / s, 1.0 / 6.0), ("explicit", 0.5 / s, 0.5)):
        e = _volume_error_after(cell, x, mode, dt, scheme, steps=2)
        assert abs(e[1] / e[0] / factor - 1.0) < 0.05, (scheme, e[1] / e[0], factor)
        assert abs(e[2] / e[1] / factor - 1.0) < 0.05, (scheme, e[2] / e[1], factor)


def test_adaptive_step_grows_in_smooth_motion_and_stays_within_its_range():
    """The error estimate ½·Δt·|Δv| of a relaxing cell falls, so the step doubles up to dt_max;
    a jump in the velocities (a load switched on) halves it; it never leaves [dt_min, dt_max]."""
    from cellshell.solver.integrate import Simulation, State

    cell, x, s, mode = _volume_mode(15.0, 0.3, 0.4)
    sim = Simulation([cell], dt=1e-4, adaptive=True, dx_tol=1e-4, dt_min=1e-4, dt_max=0.02, F_res=1e-8)
    st = State(x + 1e-2 * mode / np.abs(mode).max(), np.zeros_like(x))
    dts = []
    for _ in range(30):
        st = sim.step(st)
        dts.append(st.dt)
    assert dts[0] == 1e-4 and max(dts) == 0.02 and min(dts) >= 1e-4
    assert sim.error < sim.dx_tol

    class Push:                               # a sudden force on one node
        def add(self, x, F, fb, t):
            F[0, 0] += 1.0

    sim.terms.append(Push())
    before = sim.dt
    st = sim.step(sim.step(st))
    assert sim.dt < before and sim.error > sim.dx_tol


def test_adaptive_step_backs_off_a_mode_beyond_its_explicit_limit():
    """Near an equilibrium the error estimate ½·Δt·|Δv| stays below dx_tol while a mode with
    Δt·k/ζ > 2 flips sign every step (quasi-static MA points ended as period-2 "divergences" at
    0.001 µm/s): the adaptive step halves and caps Δt on a reversal streak, so the mode decays
    and the cap settles below its limit 2ζ/k. Without the back-off the node was still at 1e-5 µm
    after 400 steps."""
    from cellshell.solver.integrate import Simulation, State

    k = 1.0     # nN/µm, friction ζ = 1 nN·s/µm: explicit limit Δt < 2 s

    class Spring:
        def add(self, x, F, fb, t):
            fb.diag[:] = np.eye(3)
            F -= k * x

    sim = Simulation([Spring()], dt=0.1, adaptive=True, dx_tol=1e-4, dt_min=1e-3, dt_max=3.0, F_res=1e-14)
    st = State(np.full((1, 3), 1e-3), np.zeros((1, 3)))
    for _ in range(400):
        st = sim.step(st)
    assert np.abs(st.x).max() < 1e-10
    assert sim.dt_cap < 2.0


def test_secant_warm_start_saves_cg_iterations_and_keeps_the_trajectory(monkeypatch):
    """The PCG starting from the last velocity plus half its secant (Simulation.warm_start) takes
    fewer iterations on a relaxing cell than from the last velocity, and the trajectory stays
    the same to the CG tolerance's resolution (F_res/(friction per node) ~ 1e-4 µm/s at 0.05 pN
    for 300 steps of 1 ms)."""
    import cellshell.solver.integrate as integrate
    from cellshell.config import load_config
    from cellshell.model import make_cell

    def relax(theta, n=642):
        monkeypatch.setattr(integrate, "WARM_SECANT", theta)
        cfg = load_config(None, [f"mesh.vertices={n}"])
        cell = make_cell(cfg)
        x = np.array(cell.rest_positions()) * (1 + 0.02 * np.random.default_rng(0).uniform(-1, 1, (n, 1)))
        sim = integrate.Simulation.from_config([cell], cfg.solver)
        st = integrate.State(x, np.zeros_like(x))
        its = 0
        for _ in range(300):
            st = sim.step(st)
            its += st.cg_iters
        return st.x, its, np.abs(st.x - x).max()

    x0, its0, moved = relax(0.0)
    x1, its1, _ = relax(0.5)
    assert its1 < 0.8 * its0
    assert np.abs(x1 - x0).max() < 1e-3 * moved
