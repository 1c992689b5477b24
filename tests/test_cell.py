"""One free cell: resting state, relaxation, inflation against shell theory."""

import numpy as np
import pytest
import scipy.optimize as so

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.mechanics.pressure import pressure_energy_forces
from cellshell.mesh import geometry, icosphere
from cellshell.model import Cell, CellMaterial, make_cell, rest_residual
from cellshell.solver.integrate import Simulation, State
from cellshell.theory import inflation_strain


def test_free_cell_is_at_rest():
    """γ = 0.4 nN/µm: from the resting state the largest speed stays < 1e-6 µm/s for 1000 steps
    and every vertex within 0.5% of R from the centroid (docs/design.md, resting state)."""
    cfg = load_config(None, ["mesh.vertices=642", "cell.gamma=0.4", "solver.F_res=1e-9"])
    cell = make_cell(cfg)
    x = cell.rest_positions(rotation_seed=5, center=(1.0, -2.0, 0.5))
    assert rest_residual(Cell(cell.ref, cell.material), x - x.mean(0)) < 1e-10
    sim = Simulation.from_config([cell], cfg.solver)
    st = State(x, np.zeros_like(x))
    vmax = 0.0
    for _ in range(1000):
        st = sim.step(st)
        vmax = max(vmax, st.max_speed)
    assert vmax < 1e-6
    r = np.linalg.norm(st.x - st.x.mean(0), axis=1)
    assert np.abs(r / cfg.cell.R - 1).max() < 0.005


def test_ideal_icosphere_is_not_at_rest_but_the_resting_state_is():
    """The documented reason for the resting state: P° = 2γ/R alone leaves residual forces."""
    cell = Cell(icosphere(642, 6.0), CellMaterial(gamma=0.4))
    assert rest_residual(cell, cell.ref.vertices) > 1e-3
    assert rest_residual(cell, cell.rest_positions()) < 1e-10


def test_perturbed_cell_relaxes_back_to_a_sphere_conserving_volume():
    cfg = load_config(None, ["mesh.vertices=642", "relax.perturbation=0.05", "relax.v_tol=0.02",
                             "relax.max_time=15", "cell.K=30"])
    cell = make_cell(cfg)
    x0 = cell.rest_positions()
    x = x0 * (1 + 0.05 * np.random.default_rng(0).uniform(-1, 1, (cell.n, 1)))
    sim = Simulation.from_config([cell], cfg.solver)
    st = State(x, np.zeros_like(x))
    worst_dV = 0.0
    while st.t < 8.0:
        st = sim.step(st)
        worst_dV = max(worst_dV, abs(cell.volume(st.x) / cell.V_star - 1))
    assert worst_dV < 0.005
    r = np.linalg.norm(st.x - st.x.mean(0), axis=1)
    assert np.abs(r / cfg.cell.R - 1).max() < 0.005  # started at 5%


def test_relax_experiment_reports():
    cfg = load_config(None, ["mesh.vertices=642", "relax.v_tol=0.02", "relax.max_time=10"])
    res = run_experiment("relax", cfg)
    s = res.summary()
    assert s["status"] == "ok", s
    assert abs(s["volume_error"]) < 0.005 and s["sphericity_error"] < 0.01
    assert s["steps"] > 10 and s["wall_s"] > 0


@pytest.mark.parametrize("n", [642, 2562])
def test_uniform_inflation_matches_thin_shell_theory(n):
    """γ = 0, K = 0, pressure p: ΔR/R = pR/(3·E_c·t_c) (Van Gelder: Y = E_c·t_c, ν = 1/3) within 3%."""
    R, E_c, t_c, p = 6.0, 15.0, 0.3, 0.005
    cell = Cell(icosphere(n, R), CellMaterial(R=R, E_c=E_c, t_c=t_c, gamma=0.0, K=0.0))
    x0 = cell.ref.vertices

    def fun(z):
        x = z.reshape(-1, 3)
        F = np.zeros_like(x)
        e = sum(cell.energy_forces(x, F).values())
        e += pressure_energy_forces(x, cell.faces, p, 0.0, cell.V_star, F)
        return e, -F.ravel()

    res = so.minimize(fun, x0.ravel(), jac=True, method="L-BFGS-B", options=dict(gtol=1e-12, ftol=0, maxiter=5000))
    x = res.x.reshape(-1, 3)
    V0 = geometry.volume(x0, cell.faces)
    dR_R = (geometry.volume(x, cell.faces) / V0) ** (1 / 3) - 1
    expected = inflation_strain(p, R, E_c, t_c)
    assert abs(expected - p * R / (3 * E_c * t_c)) < 1e-15
    assert abs(dR_R / expected - 1) < 0.03, (dR_R, expected)


def test_cli_run_relax_json(tmp_path):
    """``cellshell run relax --json`` prints one JSON object (status, volume error, max speed,
    steps, wall time) and writes a ParaView series with --vtk."""
    import json
    import subprocess
    import sys

    out = tmp_path / "relax"
    p = subprocess.run([sys.executable, "cli.py", "run", "relax", "-c", "configs/relax_quick.yaml",
                        "-s", "relax.max_time=10", "--json", "--vtk", "-o", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    assert s["status"] == "ok"
    assert {"volume_error", "max_speed", "steps", "wall_s"} <= set(s)
    assert abs(s["volume_error"]) < 0.005 and s["max_speed"] < 0.02
    assert (out / "vtk" / "cell.pvd").exists() and len(list((out / "vtk").glob("cell_*.vtu"))) >= 2


def test_wall_time_and_budget_count_the_set_up(monkeypatch):
    """The resting state is part of a run: a set-up that takes 1 s shows in wall_s and spends
    solver.wall_timeout (a 0.5 s budget ends the run as a timeout at its first step)."""
    import time

    import cellshell.model as model
    from cellshell.config import load_config
    from cellshell.experiments import run_experiment

    real = model._rest_state

    def slow(*args):
        time.sleep(1.0)
        return real(*args)

    monkeypatch.setattr(model, "_rest_state", slow)
    res = run_experiment("relax", load_config("configs/relax_quick.yaml", ["relax.max_time=0.002"]))
    assert res.values["wall_s"] >= 1.0
    res = run_experiment("relax", load_config("configs/relax_quick.yaml", ["solver.wall_timeout=0.5"]))
    assert res.status.value == "timeout" and res.values["steps"] <= 1, res.summary()
