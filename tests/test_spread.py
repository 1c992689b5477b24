"""Spreading on an adhesive plane (``cellshell run spread``, Figs. S6–S8)."""

import json

import numpy as np
import pytest
from joblib import Parallel, delayed

from cellshell.config import ConfigError, config_from_dict, load_config
from cellshell.experiments import run_experiment
from cellshell.experiments.measure import apparent_contact_plane
from cellshell.mechanics.bending import bending_rigidity


def _vesicle(q):
    """Fig. S6's ideal vesicle (E_c = 100 kPa, t_c = 0.25 µm, γ = 0) at R²w/(2k_b) = q, 642 vertices."""
    cfg = load_config("configs/spread_vesicle.yaml", ["mesh.vertices=642", "spread.max_time=60"])
    k_b = bending_rigidity(cfg.cell.E_c, cfg.cell.t_c, cfg.cell.nu_c)
    cfg = load_config("configs/spread_vesicle.yaml", ["mesh.vertices=642", "spread.max_time=60",
                                                      f"spread.w={q * 2 * k_b / cfg.cell.R**2}"])
    return run_experiment("spread", cfg)


@pytest.fixture(scope="module")
def vesicles():
    qs = (0.5, 2.0)
    return dict(zip(qs, Parallel(n_jobs=2)(delayed(_vesicle)(q) for q in qs)))


def test_vesicle_flattens_only_above_the_adhesion_threshold(vesicles):
    """Seifert–Lipowsky: an ideal vesicle flattens on a contact potential only for R²w/(2κ) > 1.
    Below (q = 0.5) the contact keeps the free sphere's curvature, r_max/R < 1.5 (the finite
    range h = 0.15·R at 642 vertices lets it bend a little); above (q = 2) a flat contact has
    r_max/R > 3. The inner points (0.8, 1.25) are smeared by that range at 642 vertices
    (r_max/R = 1.54 and 2.13): docs/validation.md."""
    below, above = vesicles[0.5], vesicles[2.0]
    for res in (below, above):
        assert res.status.value == "ok", res.summary()
        assert res.values["A_c"] > 0                  # the finite range always binds a little
    assert below.values["flatness"] < 1.5
    assert above.values["flatness"] > 3.0
    assert above.values["R_c"] > below.values["R_c"]


def _sessile(ratio, g=0.4):
    """A tension-only cell (E_c·t_c = 0.75 % of γ) at equilibrium on a plane of adhesion w = ratio·γ
    (642 vertices, quasi-static, 150 s at most): (R_c_app, the sharp truncated sphere's R_c)."""
    from cellshell.theory import R_c_truncated_spheres

    cfg = load_config("configs/spread_quick.yaml", [
        "cell.E_c=0.01", "cell.K=100", f"cell.gamma={g}", f"spread.w={ratio * g}", "solver.adaptive=true",
        f"mesh.tangential_stiffness={g}", "spread.max_time=150", "solver.equilibrium_time=150",
        "solver.method=quasistatic"])
    res = run_experiment("spread", cfg)
    assert res.status.value == "ok", res.summary()
    # one tensed cortex on a rigid plane: γ·cos θ = γ − w, the doublet's truncated sphere at 2w
    return res.values["R_c_app"], float(R_c_truncated_spheres(cfg.cell.R, 2.0 * cfg.spread.w, g))


@pytest.mark.slow
def test_liquid_cell_on_a_plane_reaches_the_young_dupre_truncated_sphere():
    """Young–Dupré on a rigid plane, cos θ = 1 − w/γ at conserved volume, at 60° and 76° within
    3 % at 642 vertices. Shallow contacts are widened by the range h = 0.9 µm and are not held
    to it (docs/validation.md, "The caps at the contact line")."""
    ratios = (0.75, 0.5)
    for r, (Rc, ref) in zip(ratios, Parallel(n_jobs=2)(delayed(_sessile)(r) for r in ratios)):
        assert Rc == pytest.approx(ref, rel=0.03), (r, Rc, ref)


def test_quick_config_spreads_and_keeps_its_volume(tmp_path):
    """``cellshell run spread`` on the quick config (Table 1 cell, w = 0.2 nN/µm; a loose steadiness, 2 % per s over 1 s, to
    stay short): status ok, a contact of a few µm, the volume held by K (Fig. S7: the hydrostatic
    energy ½K·ΔV²/V* is small against w·A_c)."""
    from typer.testing import CliRunner

    from cellshell.cli import app

    res = CliRunner().invoke(app, ["run", "spread", "-c", "configs/spread_quick.yaml", "--json", "-o", str(tmp_path),
                                   "-s", "spread.window=1", "-s", "spread.steady_rate=0.02"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["status"] == "ok"
    assert 1.0 < out["R_c"] < 6.0 and out["R_c_app"] > 1.0
    assert abs(out["volume_change"]) < 0.01
    assert 0 < out["energy_ratio"] < 0.05
    assert (tmp_path / "history.parquet").exists()


def test_apparent_contact_plane_of_a_truncated_sphere():
    rng = np.random.default_rng(1)
    rho, d = 5.0, 3.0                               # centre 3 µm above the plane: θ = arccos(−0.6)
    u = rng.normal(size=(400, 3))
    x = [0.0, 0.0, d] + rho * u / np.linalg.norm(u, axis=1)[:, None]
    x = x[x[:, 2] > 0]
    app = apparent_contact_plane(x, [0, 0, 0], [0, 0, 1], 0.5)
    assert app["R_c"] == pytest.approx(4.0, rel=1e-9)
    assert np.cos(app["theta"]) == pytest.approx(-0.6, rel=1e-9)


def test_spread_config_errors_are_one_line():
    with pytest.raises(ConfigError) as err:
        config_from_dict({"spread": {"gap": "60 nm"}})
    msg = str(err.value)
    assert "\n" not in msg and "spread.gap = 0.06 µm must be smaller than contact.h0 = 0.05 µm" in msg


def _toy_spread(cfg, out=None, vtk=False):
    """Stands in for ``spread`` in the plot test: flatness 1 below R²w/(2k_b) = 1, growing above."""
    from cellshell.experiments.base import ExperimentResult, Status

    q = cfg.cell.R**2 * cfg.spread.w / (2 * bending_rigidity(cfg.cell.E_c, cfg.cell.t_c, cfg.cell.nu_c))
    return ExperimentResult(Status.ok, {"flatness": 1.0 + 10.0 * max(q - 1.0, 0.0)}, units={"flatness": "1"})


def test_fig_S6_sweep_config_and_plot(tmp_path):
    """The Fig. S6 sweep config spans R²w/(2k_b) = 0.25 … 4 and ``cellshell plot spread`` draws it."""
    import typer
    from typer.testing import CliRunner

    from cellshell import experiments
    from cellshell.sweep.cli import register

    saved = dict(experiments.REGISTRY)
    experiments.register("spread", _toy_spread)          # the real one: minutes per point
    try:
        app = typer.Typer()
        register(app)
        out = tmp_path / "s6"
        run = CliRunner().invoke(app, ["sweep", "spread", "configs/sweep_spread_vesicle.yaml", "--out", str(out),
                                       "--backend", "serial", "--no-progress"])
        assert run.exit_code == 0, run.output
        res = CliRunner().invoke(app, ["plot", "spread", str(out)])
        assert res.exit_code == 0, res.output
        assert (out / "plots" / "spread_flatness.png").stat().st_size > 1000
    finally:
        experiments.REGISTRY.clear()
        experiments.REGISTRY.update(saved)
