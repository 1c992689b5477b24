"""Compression between two parallel rigid plates (``cellshell run compress``, Fig. S5)."""

import json

import numpy as np
import pytest

from cellshell.config import ConfigError, config_from_dict, load_config
from cellshell.experiments import run_experiment
from cellshell.experiments.compress import deformation_speed, fit_exponent, fit_indentation_law
from cellshell.theory import hinge_bending_modulus, reissner_stiffness

# a bare elastic shell (γ = 0, K = 0, w = 0; R = 6 µm, t_c = 1 µm, so t_c/R = 1/6) with a stiff
# contact (its Hertz compliance < 2 % of the shell's) and a low cortex viscosity (the
# equilibrium does not depend on it, the time to reach it does)
SHELL = ["mesh.vertices=642", "cell.gamma=0", "cell.K=0", "cell.t_c=1.0", "cell.eta_c=0.1", "compress.w=0",
         "contact.E_cc=10000", "compress.plate_drag=0.1", "compress.v_tol=2e-4", "compress.rotations=1"]


@pytest.fixture(scope="module")
def shell():
    cfg = load_config(None, SHELL + ["compress.forces=[0.0625, 0.125]"])
    return cfg, run_experiment("compress", cfg)


def test_small_load_follows_thin_shell_point_load_theory(shell):
    """Reissner: each pole of a thin spherical shell indents w = F/k, k = 8√(κY)/R (Y = E_c·t_c,
    κ = (√3/2)·k_b of the hinges), so the plates close by 2w and F = k·R·ε. A closed sphere adds
    the compliance of its membrane state, O(t_c/R): at t_c/R = 1/6 the model gives 0.83 (642
    vertices) and 0.84 (2562) of k·R·ε, at 1/12 0.94 (2562; docs/validation.md). Bounds: 0.78 to
    1.0 of k·R·ε (with κ = k_b, the paper's S10 read as a continuum modulus, it would be 0.77),
    and linear: the two loads (w/t_c ≈ 0.013 and 0.026) agree within 5 %."""
    cfg, res = shell
    assert res.status.value == "ok", res.summary()
    df = res.tables["equilibria"]
    k = reissner_stiffness(cfg.cell.E_c, cfg.cell.t_c, cfg.cell.nu_c, cfg.cell.R)
    ratio = (df.F / (k * cfg.cell.R * df.strain)).to_numpy()
    assert np.all((ratio > 0.78) & (ratio < 1.0)), ratio
    assert abs(ratio[1] / ratio[0] - 1) < 0.05, ratio
    assert np.all(df.strain * cfg.cell.R < 0.05 * cfg.cell.t_c)     # small load: w ≪ t_c


def test_plates_balance_the_held_force(shell):
    """At equilibrium each plate pushes the cell with the held force: the top plate's force on
    the cell balances the load on the plate (its reaction is minus that force by construction),
    and the cell passes it on to the fixed bottom plate. The stiff bottom contact
    (E_cc = 10⁴ kPa) fluctuates by about 1e-3 nN from step to step, 1.6 % of the smaller load."""
    _, res = shell
    df = res.tables["equilibria"]
    assert np.allclose(df.Fz_top, -df.F, rtol=2e-3)
    assert np.allclose(df.Fz_bottom, df.F, rtol=0.03)


def test_quasistatic_holds_reach_the_same_equilibria(shell):
    """``solver.method: quasistatic`` holds each force until every node force is below F_tol
    instead of a speed: the same strains as the dynamic holds (v_tol = 2·10⁻⁴ µm/s) within 1 %,
    and a pull that separates the cell still ends ``not_reached`` with its message."""
    cfg, res = shell
    qs = run_experiment("compress", load_config(None, SHELL + ["compress.forces=[0.0625, 0.125]",
                                                               "solver.method=quasistatic"]))
    assert qs.status.value == "ok", qs.summary()
    a, b = res.tables["equilibria"], qs.tables["equilibria"]
    assert b.steady.all()
    assert np.allclose(b.strain, a.strain, rtol=0.01), (a.strain.tolist(), b.strain.tolist())
    off = run_experiment("compress", load_config(None, SHELL + ["compress.forces=[-0.5]", "solver.method=quasistatic",
                                                                "solver.equilibrium_time=5"]))
    assert off.status.value == "not_reached" and "separated the cell from a plate" in off.message


def test_reissner_stiffness_formula():
    """k = 4E t²/(R√(3(1 − ν²))) for κ = E t³/(12(1 − ν²)); the hinges' κ is √3/2 of k_b."""
    E, t, nu, R = 15.0, 1.0, 1 / 3, 6.0
    k_b = E * t**3 / (12 * (1 - nu**2))
    assert hinge_bending_modulus(k_b) == pytest.approx(np.sqrt(3) / 2 * k_b)
    assert reissner_stiffness(E, t, nu, R) * (np.sqrt(3) / 2) ** -0.5 == pytest.approx(
        4 * E * t**2 / (R * np.sqrt(3 * (1 - nu**2))))


def test_hinge_bending_modulus_of_a_bent_lattice():
    """Σ k_b(1 − cos θ) over an equilateral lattice rolled on a cylinder of radius ρ, θ the angle
    between the normals of two faces sharing an edge, is (κ/2)/ρ² per area, κ = (√3/2)k_b
    (Seung & Nelson 1988)."""
    l, rho, n = 0.1, 5.0, 80
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="xy")
    u = (i * l + 0.5 * l * (j % 2)).ravel()
    v = (j * l * np.sqrt(3) / 2).ravel()
    x = np.column_stack([rho * np.sin(u / rho), v, rho * np.cos(u / rho)])
    idx = lambda a, b: b * n + a
    faces = []
    for b in range(n - 1):
        for a in range(n - 1):
            if b % 2 == 0:
                faces += [(idx(a, b), idx(a + 1, b), idx(a, b + 1)), (idx(a + 1, b), idx(a + 1, b + 1), idx(a, b + 1))]
            else:
                faces += [(idx(a, b), idx(a + 1, b + 1), idx(a, b + 1)), (idx(a, b), idx(a + 1, b), idx(a + 1, b + 1))]
    faces = np.array(faces)
    N = np.cross(x[faces[:, 1]] - x[faces[:, 0]], x[faces[:, 2]] - x[faces[:, 0]])
    N /= np.linalg.norm(N, axis=1)[:, None]
    by_edge = {}
    for f, t in enumerate(faces):
        for s in range(3):
            by_edge.setdefault(tuple(sorted((t[s], t[(s + 1) % 3]))), []).append(f)
    pairs = np.array([fs for fs in by_edge.values() if len(fs) == 2])
    energy = (1 - np.einsum("ij,ij->i", N[pairs[:, 0]], N[pairs[:, 1]])).sum()
    per_area = energy / (len(faces) * np.sqrt(3) / 4 * l * l)
    assert per_area == pytest.approx(hinge_bending_modulus(1.0) / 2 / rho**2, rel=0.01)


def test_a_pulling_force_separates_a_non_adhesive_cell():
    cfg = load_config(None, SHELL + ["compress.forces=[-0.5]", "compress.hold_time=5"])
    res = run_experiment("compress", cfg)
    assert res.status.value == "not_reached"
    assert "separated the cell from a plate" in res.message


def test_quick_config_runs_from_the_cli(tmp_path):
    """``cellshell run compress`` on the quick config (non-adhesive, one force and a looser v_tol, to stay short:
    the adhesive Fig. S5 run of the quick config takes minutes): status ok, the JSON keys."""
    from typer.testing import CliRunner

    from cellshell.cli import app

    res = CliRunner().invoke(app, ["run", "compress", "-c", "configs/compress_quick.yaml", "--json", "-o",
                                   str(tmp_path), "-s", "compress.w=0", "-s", "compress.v_tol=0.02", "--forces", "1"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["status"] == "ok"
    assert out["forces"] == [1.0]
    assert out["gap_mean"][0] < 2 * 6.0 and out["strain_mean"][0] > 0
    assert (tmp_path / "equilibria.parquet").exists()


def test_fit_exponent_recovers_known_powers():
    e = np.linspace(0.05, 0.3, 6)
    assert fit_exponent(2.0 * e**1.5, e) == pytest.approx(1.5, abs=1e-3)
    assert fit_exponent(3.0 * e**3 - 0.01, e) == pytest.approx(3.0, abs=1e-3)   # adhesion offset F_0
    assert np.isnan(fit_exponent([1.0, 2.0], [0.1, 0.2]))


@pytest.mark.parametrize("n, e0", [(1.5, 0.2), (3.0, 0.05), (1.0, 0.3)])
def test_fit_indentation_law_recovers_exponent_and_origin(n, e0):
    e = e0 + np.array([0.0, 0.01, 0.02, 0.04, 0.08, 0.15])
    F = 2.0 * (e - e0) ** n
    got_n, c, got_e0 = fit_indentation_law(np.r_[-0.5, F], np.r_[e0 - 0.02, e])   # a tensile point is left out
    assert got_n == pytest.approx(n, rel=1e-3)
    assert c == pytest.approx(2.0, rel=1e-2)
    assert got_e0 == pytest.approx(e0, abs=1e-4)
    assert np.isnan(fit_indentation_law([0.0, 1.0, 2.0], [0.1, 0.2, 0.3])[0])


def test_rigid_motion_is_not_deformation():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(50, 3))
    v = np.cross([0.0, 0.3, 0.1], x - x.mean(0)) + [0.2, -0.1, 0.0]
    x = np.vstack([x, [0, 0, 5.0]])
    v = np.vstack([v, [0.4, 0.0, 0.0]])              # the plate slides: no normal motion
    assert deformation_speed(x, v, 50) < 1e-12
    v[50, 2] = 0.01
    assert deformation_speed(x, v, 50) == pytest.approx(0.01)


@pytest.mark.parametrize("data, words", [
    ({"compress": {"gap": "60 nm"}}, ["compress.gap = 0.06 µm must be smaller than contact.h0 = 0.05 µm"]),
    ({"compress": {"forces": []}}, ["compress.forces is empty"]),
    ({"compress": {"forces": [1, "2 um"]}}, ["compress.forces.1: '2 um' is a length; expected a force in nN"]),
    ({"compress": {"plate_drag": 0}}, ["compress.plate_drag: got 0; expected a drag coefficient in nN·s/µm > 0"]),
])
def test_compress_config_errors_are_one_line(data, words):
    with pytest.raises(ConfigError) as err:
        config_from_dict(data)
    msg = str(err.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_fig_S5_plot_of_a_compress_folder(tmp_path):
    """``cellshell plot compress DIR`` draws F against ε from the run's equilibria table."""
    import pandas as pd
    from typer.testing import CliRunner

    from cellshell.cli import app

    e = np.linspace(0.1, 0.4, 6)
    rows = [(r, F, 12 * (1 - x), x, 1.0, 1.0, -F, F, True, 0.0)
            for r in range(2) for F, x in zip(3 * e**1.5 - 0.2, e + 0.002 * r)]
    pd.DataFrame(rows, columns=["rotation", "F", "gap", "strain", "A_top", "A_bottom", "Fz_top", "Fz_bottom",
                                "steady", "t"]).to_parquet(tmp_path / "equilibria.parquet")
    res = CliRunner().invoke(app, ["plot", "compress", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "plots" / "compress.png").stat().st_size > 1000
    res = CliRunner().invoke(app, ["plot", "compress", str(tmp_path / "none")])
    assert res.exit_code == 2 and "equilibria.parquet not found" in res.output
