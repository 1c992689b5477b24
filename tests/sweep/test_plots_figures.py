"""``cellshell plot spread-K | spread-mesh | interfacial | tweezers | dpa-kappa | dpa-w`` on
synthetic sweep folders: the repository's sweep configs run with toy experiments in place of the
real ones (no simulation), each command writes its figure, refuses a folder of another kind in
one line, and the numbers it draws (R_c relative to the finest mesh, F_s/(πR̂w), κ, the Table S5
fit) agree with a computation done here from the folder's columns."""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from cellshell.experiments.base import ExperimentResult, Status
from cellshell.sweep.cli import register

from .helpers import CONFIGS

pytestmark = pytest.mark.timeout(120)

#: the toy adhere's plane (Table S5 values) and the γ, R its sweep runs at (not the config's 1.0, 6)
A_TRUE = (0.0004, 0.0275, 0.345)
GAMMA, R_ADHERE = 0.8, 5.0


# ------------------------------------------------------------------------- toy experiments
def toy_spread(cfg, out=None, vtk=False, *, fail_at=None):
    """energy_ratio 0.3/K, volume_change −0.02/K (K kPa), R_c = 4(1 + 3/√N_v) µm."""
    N, K = cfg.mesh.vertices, cfg.cell.K
    if fail_at is not None and N == fail_at:
        return ExperimentResult(Status.diverged, {"R_c": float("nan")}, units={"R_c": "um"}, message="toy")
    return ExperimentResult(Status.ok, {"energy_ratio": 0.3 / K, "volume_change": -0.02 / K,
                                        "R_c": 4.0 * (1.0 + 3.0 / math.sqrt(N)), "A_c": 50.0},
                            units={"energy_ratio": "1", "volume_change": "1", "R_c": "um", "A_c": "um^2"})


def toy_adhere(cfg, out=None, vtk=False):
    """A_c = 4πR²(a0 + a1·γ_cc/γ + a2·w/γ + a small deterministic scatter) µm²."""
    g, R, w, gcc = cfg.cell.gamma, cfg.cell.R, cfg.contact.w, cfg.contact.gamma_cc
    y = A_TRUE[0] + A_TRUE[1] * gcc / g + A_TRUE[2] * w / g + 0.002 * math.sin(37.0 * w + 91.0 * gcc)
    return ExperimentResult(Status.ok, {"A_c": 4.0 * math.pi * R * R * y}, units={"A_c": "um^2"})


def fbar_toy(kappa: float) -> float:
    return 1.5 + 0.5 * math.exp(-kappa / 3.0)


def toy_dpa(cfg, out=None, vtk=False):
    """F_s = F̄(κ)·π·(R/2)·w nN with F̄ = 1.5 + 0.5·exp(−κ/3); F_s_norm deliberately wrong (the
    plots normalise F_s themselves)."""
    R_hat, w = cfg.cell.R / 2.0, cfg.contact.w
    kappa = cfg.cell.t_c * math.sqrt(cfg.cell.E_c / (R_hat * w))
    return ExperimentResult(Status.ok, {"F_s": fbar_toy(kappa) * math.pi * R_hat * w, "F_s_norm": -1.0},
                            units={"F_s": "nN", "F_s_norm": "1"})


def toy_tweezers(cfg, out=None, vtk=False):
    """The columns of the tweezers experiment: E_app, E_app_sd kPa, a_c, a_c_sd µm, w_cb nN/µm."""
    R = cfg.cell.R
    return ExperimentResult(Status.ok, {"E_app": 0.6 + 0.02 * (R - 7.0), "E_app_sd": 0.05,
                                        "a_c": 1.59 + 0.1 * (R - 7.0), "a_c_sd": 0.03, "w_cb": 0.517},
                            units={"E_app": "kPa", "E_app_sd": "kPa", "a_c": "um", "a_c_sd": "um",
                                   "w_cb": "nN/um"})


# ------------------------------------------------------------------------- folders
def _sweep(out, experiment, sweep, overrides=()):
    from cellshell.sweep.config import load_sweep, sweep_from_dict
    from cellshell.sweep.runner import run_sweep

    sw = sweep_from_dict(sweep) if isinstance(sweep, dict) else load_sweep(CONFIGS / sweep)
    s = run_sweep(sw, out, experiment=experiment, overrides=list(overrides), backend="serial", guard=False,
                  progress=False, do_warmup=False)
    assert not s.missing, s
    return out


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """One synthetic sweep folder per figure (the toy experiments registered meanwhile)."""
    from cellshell import experiments

    root = tmp_path_factory.mktemp("figures")
    saved = dict(experiments.REGISTRY)
    try:
        f = {}
        experiments.register("spread", toy_spread)
        f["K"] = _sweep(root / "figS7", "spread", "sweep_spread_K.yaml")
        f["mesh"] = _sweep(root / "figS8", "spread", "sweep_spread_mesh.yaml")
        experiments.register("spread", partial(toy_spread, fail_at=40962))
        f["mesh_failed"] = _sweep(root / "figS8_failed", "spread", "sweep_spread_mesh.yaml")
        experiments.register("adhere", toy_adhere)
        f["adhere"] = _sweep(root / "figS9", "adhere", "sweep_adhere_gamma_cc.yaml",
                             [f"cell.gamma={GAMMA}", f"cell.R={R_ADHERE}"])
        experiments.register("dpa", toy_dpa)
        f["fig3"] = _sweep(root / "fig3", "dpa", "sweep_dpa_fig3.yaml")
        f["w"] = _sweep(root / "fig4a", "dpa", "sweep_dpa_w.yaml")
        experiments.register("tweezers", toy_tweezers)
        f["tweezers"] = _sweep(root / "fig5b", "tweezers", {
            "experiment": "tweezers", "base": str(CONFIGS / "adhere.yaml"),
            "axes": {"cell.R": {"values": [5.0, 6.0, 7.0, 8.0]}}})
        yield f
    finally:
        experiments.REGISTRY.clear()
        experiments.REGISTRY.update(saved)


@pytest.fixture(scope="module")
def app():
    a = typer.Typer()
    register(a)
    return a


def invoke(app, *args):
    res = CliRunner().invoke(app, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        raise res.exception          # a traceback: the command let an exception through
    return res


def _results(folder):
    from cellshell.sweep.store import read_results

    df, _ = read_results(folder)
    return df[df.status == "ok"]


# ------------------------------------------------------------------------- each command draws
@pytest.mark.parametrize("command, folder, stem", [
    ("spread-K", "K", "spread_K"), ("spread-mesh", "mesh", "spread_mesh"),
    ("spread-mesh", "mesh_failed", "spread_mesh"), ("interfacial", "adhere", "interfacial"),
    ("tweezers", "tweezers", "tweezers"), ("dpa-kappa", "fig3", "dpa_kappa"),
    ("dpa-kappa", "w", "dpa_kappa"), ("dpa-w", "w", "dpa_w")])
def test_command_writes_png_and_pdf(command, folder, stem, folders, app):
    d = folders[folder]
    res = invoke(app, "plot", command, d)
    assert res.exit_code == 0, res.output
    for ext in ("png", "pdf"):
        p = d / "plots" / f"{stem}.{ext}"
        assert p.stat().st_size > 1000 and str(p) in res.output


def test_out_option_sets_the_stem(folders, app, tmp_path):
    res = invoke(app, "plot", "dpa-w", folders["w"], "-o", tmp_path / "figs" / "fig4a")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "figs" / "fig4a.png").stat().st_size > 1000
    assert (tmp_path / "figs" / "fig4a.pdf").is_file()


def test_help_lists_the_figures(app):
    res = invoke(app, "plot", "--help")
    assert res.exit_code == 0
    for name, fig in (("spread-K", "Fig. S7"), ("spread-mesh", "Fig. S8"), ("interfacial", "Fig. S9"),
                      ("tweezers", "Fig. 5b"), ("dpa-kappa", "Fig. 3"), ("dpa-w", "Fig. 4a")):
        line = next(ln for ln in res.output.splitlines() if ln.strip(" │").startswith(name + " "))
        assert fig in line, line


# ------------------------------------------------------------------------- wrong folders
@pytest.mark.parametrize("command, folder, text", [
    ("spread-K", "mesh", "no column cell.K"),
    ("spread-mesh", "K", "one mesh size"),
    ("interfacial", "K", "a sweep of 'spread'"),
    ("tweezers", "w", "a sweep of 'dpa'"),
    ("dpa-kappa", "adhere", "a sweep of 'adhere'"),
    ("dpa-w", "fig3", "one w only"),
    ("dpa-w", "tweezers", "a sweep of 'tweezers'"),
    ("spread-K", "empty", "not a sweep folder"),
    ("interfacial", "nowhere", "not a sweep folder"),
])
def test_wrong_folder_is_one_line(command, folder, text, folders, app, tmp_path):
    (tmp_path / "empty").mkdir()
    d = folders.get(folder, tmp_path / folder)
    res = invoke(app, "plot", command, d)
    assert res.exit_code == 2, res.output
    assert res.output.startswith("error: ") and res.output.strip().count("\n") == 0, res.output
    assert text in res.output, res.output
    assert not (d / "plots").exists() or not list((d / "plots").glob(f"{command.replace('-', '_')}*"))


def test_interfacial_needs_more_points_than_coefficients(folders, tmp_path):
    """Three finished points cannot fit three coefficients with standard errors."""
    import shutil

    from cellshell.plots import interfacial_data
    from cellshell.sweep.config import SweepError

    d = tmp_path / "few"
    shutil.copytree(folders["adhere"], d)
    for p in sorted((d / "parts").glob("*.parquet"))[3:]:
        p.unlink()
    with pytest.raises(SweepError, match="3 finished points"):
        interfacial_data(d)


# ------------------------------------------------------------------------- the numbers
def test_spread_K_data_is_the_columns(folders):
    from cellshell.plots import spread_K_data

    d = spread_K_data(folders["K"])
    assert d.K.tolist() == [1.0, 3.0, 10.0, 30.0, 100.0]            # configs/sweep_spread_K.yaml
    np.testing.assert_allclose(d.energy_ratio, 0.3 / d.K, rtol=1e-12)
    np.testing.assert_allclose(d.volume_change, -0.02 / d.K, rtol=1e-12)
    assert (d.n == 1).all() and (d.energy_ratio_sd == 0).all()


@pytest.mark.parametrize("folder, ref", [("mesh", 40962), ("mesh_failed", 10242)])
def test_spread_mesh_relative_R_c(folder, ref, folders):
    """R_c/R_c(finest finished mesh): here from the result columns; a diverged finest mesh
    leaves the next finer one as the reference."""
    from cellshell.plots import spread_mesh_data

    d = spread_mesh_data(folders[folder])
    df = _results(folders[folder])
    by_n = dict(zip(df["mesh.vertices"].astype(int), df["R_c"]))
    assert d.attrs["N_ref"] == ref == max(by_n)
    assert d.N_v.tolist() == sorted(by_n)
    np.testing.assert_allclose(d.R_c_rel, [by_n[n] / by_n[ref] for n in d.N_v], rtol=1e-12)
    np.testing.assert_allclose(d.R_c_rel, [(1 + 3 / math.sqrt(n)) / (1 + 3 / math.sqrt(ref)) for n in d.N_v],
                               rtol=1e-9)
    assert d.R_c_rel.iloc[-1] == 1.0
    assert d.attrs["left_out"] == (folder == "mesh_failed") and d.attrs["total"] == 4   # noted under the plot


def test_interfacial_fit_uses_each_points_gamma_and_R(folders):
    """The fit of A_c/(4πR²) on γ_cc/γ and w_cc/γ with γ = 0.8 nN/µm, R = 5 µm (overrides of the
    sweep, read back from each point's config): ordinary least squares done here, and the toy's
    plane recovered within its scatter."""
    from cellshell.plots import interfacial_data

    rows, fit = interfacial_data(folders["adhere"])
    df = _results(folders["adhere"])
    assert len(df) == fit["n"] == 30 and np.allclose(rows.gamma, GAMMA) and np.allclose(rows.R, R_ADHERE)
    X = np.column_stack([np.ones(len(df)), df["contact.gamma_cc"] / GAMMA, df["contact.w"] / GAMMA])
    y = df["A_c"].to_numpy() / (4 * np.pi * R_ADHERE**2)
    XtX = X.T @ X
    beta = np.linalg.solve(XtX, X.T @ y)
    resid = y - X @ beta
    se = np.sqrt(np.diag(resid @ resid / (len(y) - 3) * np.linalg.inv(XtX)))
    for k in range(3):
        assert fit[f"a{k}"] == pytest.approx(beta[k], rel=1e-9, abs=1e-12)
        assert fit[f"a{k}_se"] == pytest.approx(se[k], rel=1e-9)
        assert abs(fit[f"a{k}"] - A_TRUE[k]) < 4 * fit[f"a{k}_se"] + 1e-4
    np.testing.assert_allclose(np.sort(rows.x), np.sort(df["contact.w"] / GAMMA))


def test_dpa_normalisation_and_kappa(folders):
    """F̄_s = F_s/(πR̂w) with R̂ = R/2 and κ = t_c√(E_c/(R̂w)) from the result columns (Fig. 3:
    R̂ = 5 µm, w = 0.25 nN/µm, so κ = 4.90·t_c/µm as its sweep config says), not the F_s_norm the
    experiment stored; λ at h0 by hand."""
    from cellshell.plots import dpa_data

    for key in ("fig3", "w"):
        d = dpa_data(folders[key])
        df = _results(folders[key])
        R_hat, w = df["cell.R"].to_numpy() / 2, df["contact.w"].to_numpy()
        np.testing.assert_allclose(d.F_s_norm, df["F_s"] / (np.pi * R_hat * w), rtol=1e-12)
        kappa = df["cell.t_c"].to_numpy() * np.sqrt(df["cell.E_c"].to_numpy() / (R_hat * w))
        np.testing.assert_allclose(d.kappa, kappa, rtol=1e-12)
        np.testing.assert_allclose(d.F_s_norm, [fbar_toy(k) for k in kappa], rtol=1e-9)
        assert (df["F_s_norm"] == -1.0).all()
    d = dpa_data(folders["fig3"])
    np.testing.assert_allclose(d.kappa / d.t_c, 4.899, rtol=1e-3)
    # Table S2: E_cc = 30 kPa, ν_cc = 1/3, h0 = 50 nm; K = 4Ê/3, Ê = E_cc/(2(1 − ν²))
    K = 4 / 3 * 30.0 / (2 * (1 - 1 / 9))
    lam = 2 * (0.25 / 0.05) * (5.0 / (np.pi * 0.25 * K * K)) ** (1 / 3)
    np.testing.assert_allclose(d.lam_h0, lam, rtol=1e-12)
    assert (d.h >= d.h0).all() and (d.lam <= d.lam_h0).all()      # the local law's range h ≥ h0
    assert ((d.MD >= 1.5) & (d.MD <= 2.0)).all()


def test_tweezers_data_in_pascal(folders):
    from cellshell.plots import tweezers_data

    d = tweezers_data(folders["tweezers"])
    assert d.R.tolist() == [5.0, 6.0, 7.0, 8.0]
    np.testing.assert_allclose(d.E_app, 1e3 * (0.6 + 0.02 * (d.R - 7.0)), rtol=1e-12)
    np.testing.assert_allclose(d.E_app_sd, 50.0, rtol=1e-12)
    np.testing.assert_allclose(d.a_c, 1.59 + 0.1 * (d.R - 7.0), rtol=1e-12)
    np.testing.assert_allclose(d.a_c_sd, 0.03, rtol=1e-12)
    assert np.allclose(d.w_cb, 0.517)
