"""``cellshell plot dpa-contact RUN_DIR`` (Fig. 6) and ``cellshell plot dpa-S4 SWEEP_DIR``
(Fig. S4) on synthetic folders: ``cellshell run dpa`` and ``cellshell sweep dpa`` on the
repository's configs (configs/dpa_fig6.yaml, configs/sweep_dpa_figS4.yaml) with a toy
configuration-B experiment in place of the simulation. Each command writes its figure, refuses a
folder of another kind in one line (exit 2), and the numbers it draws (ψ = R_c/R, ψ' = R_c/R_a,
F/(πR̂w), R_c³, the JKR modulus of Eq. 5 at F = 0) agree with a computation done here."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from cellshell.experiments.base import ExperimentResult, Status

from .helpers import CONFIGS

pytestmark = pytest.mark.timeout(120)

FS_TOY = 1.2            # toy pull-off, in units of πR̂w
DIVERGE_AT = 4.8        # nN: the toy's hold diverges at this force (left out of the figure)


def toy_E_hat(gamma: float) -> float:
    """The toy's combined modulus (kPa): 0.2 + γ/(nN/µm)."""
    return 0.2 + gamma


def toy_contact(cfg, out=None, vtk=False):
    """Configuration B by formula: R_c = JKR radius (Eq. 5, written out here) at Ê = 0.2 + γ kPa
    for F ≤ 1.2πR̂w, else lost (R_c = 0.1 µm); R_a = R·(1 + 0.1·F/(πR̂w)); R_c0 1 % above the
    F = 0 radius (so that the plots' use of the F = 0 row shows)."""
    R, w, g = cfg.cell.R, cfg.contact.w, cfg.cell.gamma
    R_hat, E = R / 2, toy_E_hat(g)
    s = 3 * math.pi * R_hat * w

    def jkr(F):
        return (3 * R_hat / (4 * E) * (s + math.sqrt(s * s - 2 * s * F) - F)) ** (1 / 3)

    rows = []
    for F in cfg.dpa.forces:
        Fn = F / (math.pi * R_hat * w)
        lost = Fn > FS_TOY
        status = "diverged" if math.isclose(F, DIVERGE_AT) else "ok"
        Rc = 0.1 if lost else jkr(F)
        rows.append((float(F), math.pi * Rc * Rc, Rc, R * (1 + 0.1 * Fn), lost, "lost" if lost else "held", status))
    table = pd.DataFrame(rows, columns=["F", "A_c", "R_c", "R_a", "separated", "outcome", "status"])
    return ExperimentResult(Status.ok, {"R_c0": 1.01 * jkr(0.0), "n_forces": len(rows), "wall_s": 0.0},
                            tables={"contact_radius": table},
                            units={"R_c0": "um", "F": "nN", "A_c": "um^2", "R_c": "um", "R_a": "um", "wall_s": "s"})


def toy_pulloff(cfg, out=None, vtk=False):
    """Configuration A by formula: F_s = 1.5πR̂w."""
    R_hat, w = cfg.cell.R / 2, cfg.contact.w
    return ExperimentResult(Status.ok, {"F_s": 1.5 * math.pi * R_hat * w, "R_c0": 4.0}, units={"F_s": "nN", "R_c0": "um"})


# ------------------------------------------------------------------------- folders
@pytest.fixture(scope="module")
def app():
    from cellshell.cli import app as main_app

    return main_app


def invoke(app, *args):
    res = CliRunner().invoke(app, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        raise res.exception
    return res


def _sweep(out, sweep, overrides=()):
    from cellshell.sweep.config import load_sweep
    from cellshell.sweep.runner import run_sweep

    s = run_sweep(load_sweep(CONFIGS / sweep), out, experiment="dpa", overrides=list(overrides), backend="serial",
                  guard=False, progress=False, do_warmup=False)
    assert not s.missing, s
    return out


@pytest.fixture(scope="module")
def folders(tmp_path_factory, app):
    """A Fig. 6 run folder (through ``cellshell run``), Fig. S4 sweeps (with and without the
    F = 0 force) and a pull-off sweep, all by the toy experiments."""
    from cellshell import experiments

    root = tmp_path_factory.mktemp("dpa_contact")
    saved = dict(experiments.REGISTRY)
    try:
        experiments.register("dpa", toy_contact)
        f = {"run": root / "fig6"}
        res = invoke(app, "run", "dpa", "-c", CONFIGS / "dpa_fig6.yaml", "--out", f["run"])
        assert res.exit_code == 0, res.output
        f["S4"] = _sweep(root / "figS4", "sweep_dpa_figS4.yaml")
        f["S4_noF0"] = _sweep(root / "figS4_noF0", "sweep_dpa_figS4.yaml", ["dpa.forces=[1.2, 3.6, 9.0]"])
        experiments.register("dpa", toy_pulloff)
        f["pulloff"] = _sweep(root / "fig4a", "sweep_dpa_w.yaml")
        yield f
    finally:
        experiments.REGISTRY.clear()
        experiments.REGISTRY.update(saved)


# ------------------------------------------------------------------------- each command draws
@pytest.mark.parametrize("command, folder, stem", [("dpa-contact", "run", "dpa_contact"),
                                                   ("dpa-S4", "S4", "dpa_S4"), ("dpa-S4", "S4_noF0", "dpa_S4")])
def test_command_writes_png_and_pdf(command, folder, stem, folders, app):
    d = folders[folder]
    res = invoke(app, "plot", command, d)
    assert res.exit_code == 0, res.output
    for ext in ("png", "pdf"):
        p = d / "plots" / f"{stem}.{ext}"
        assert p.stat().st_size > 1000 and str(p) in res.output


def test_out_option_sets_the_stem(folders, app, tmp_path):
    res = invoke(app, "plot", "dpa-contact", folders["run"], "-o", tmp_path / "figs" / "fig6")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "figs" / "fig6.png").stat().st_size > 1000 and (tmp_path / "figs" / "fig6.pdf").is_file()


def test_help_lists_the_figures(app):
    res = invoke(app, "plot", "--help")
    assert res.exit_code == 0
    for name, fig in (("dpa-contact", "Fig. 6"), ("dpa-S4", "Fig. S4")):
        line = next(ln for ln in res.output.splitlines() if ln.strip(" │").startswith(name + " "))
        assert fig in line, line


# ------------------------------------------------------------------------- wrong folders
@pytest.mark.parametrize("command, folder, text", [
    ("dpa-contact", "S4", "a sweep folder"),
    ("dpa-contact", "empty", "contact_radius.parquet not found"),
    ("dpa-contact", "pulloff_run", "a pull-off run"),
    ("dpa-contact", "no_config", "config.yaml not found"),
    ("dpa-contact", "nowhere", "no such folder"),
    ("dpa-S4", "run", "the folder of one run"),
    ("dpa-S4", "pulloff", "a sweep of dpa.mode = pulloff"),
    ("dpa-S4", "empty", "not a sweep folder"),
    ("dpa-S4", "no_tables", "no finished point has its table"),
])
def test_wrong_folder_is_one_line(command, folder, text, folders, app, tmp_path):
    import shutil

    (tmp_path / "empty").mkdir()
    (tmp_path / "pulloff_run").mkdir()
    pd.DataFrame({"t": [0.0], "F": [0.0]}).to_parquet(tmp_path / "pulloff_run" / "history.parquet")
    shutil.copytree(folders["run"], tmp_path / "no_config", ignore=shutil.ignore_patterns("plots"))
    (tmp_path / "no_config" / "config.yaml").unlink()
    shutil.copytree(folders["S4"], tmp_path / "no_tables", ignore=shutil.ignore_patterns("plots", "tables"))
    d = folders.get(folder, tmp_path / folder)
    res = invoke(app, "plot", command, d)
    assert res.exit_code == 2, res.output
    assert res.output.startswith("error: ") and res.output.strip().count("\n") == 0, res.output
    assert text in res.output, res.output
    stem = command.replace("-", "_")
    assert not (d / "plots").exists() or not list((d / "plots").glob(f"{stem}*"))


# ------------------------------------------------------------------------- the numbers
def test_fig6_numbers_from_the_run_folder(folders):
    """ψ = R_c/R, ψ' = R_c/R_a, F/(πR̂w) with R = 6 µm (R̂ = 3) and w = 0.6 nN/µm from the run's
    config.yaml, here from the Parquet table; the toy's JKR radius at F = 0 by hand."""
    from cellshell.plots import dpa_contact_data

    run = folders["run"]
    d = dpa_contact_data(run)
    t = pd.read_parquet(run / "contact_radius.parquet").sort_values("F").reset_index(drop=True)
    assert d.attrs["R"] == 6.0 and d.attrs["R_hat"] == 3.0 and d.attrs["w"] == 0.6 and d.attrs["gamma"] == 0.4
    assert d.F.tolist() == [0, 1.2, 2.4, 3.6, 4.8, 6.0, 7.2, 9.0] == t.F.tolist()       # configs/dpa_fig6.yaml
    np.testing.assert_allclose(d.F_norm, t.F / (math.pi * 3.0 * 0.6), rtol=1e-12)
    np.testing.assert_allclose(d.psi, t.R_c / 6.0, rtol=1e-12)
    np.testing.assert_allclose(d.psi_prime, t.R_c / t.R_a, rtol=1e-12)
    # F = 0: R_c³ = 4.5πwR̂²/Ê with Ê = 0.6 kPa → 127.23 µm³, ψ = 5.0296/6
    assert d.psi.iloc[0] == pytest.approx((4.5 * math.pi * 0.6 * 9 / 0.6) ** (1 / 3) / 6, rel=1e-12)
    assert d.psi.iloc[0] == pytest.approx(0.83827, abs=1e-5)
    assert d.separated.tolist() == [False] * 6 + [True] * 2          # 7.2 and 9.0 nN > 1.2πR̂w = 6.79 nN
    assert d.valid.tolist() == [True] * 4 + [False] + [True] * 3 and d.attrs["left_out"] == 1
    assert d.attrs["R_c0"] == pytest.approx(1.01 * (4.5 * math.pi * 0.6 * 9 / 0.6) ** (1 / 3))


def test_fig6_guides():
    """The caption's guide lines at R̂ = 3 µm, w = 0.6 nN/µm: at F = 0 ordered top to bottom as
    listed, with the zero-force contacts of Eqs. 4–6 (DMT 1.5πwR̂²/Ê, JKR 4.5πwR̂²/Ê, BWdG sin θ_Y);
    the JKR branches meet at F = 1.5πR̂w, the BWdG ones at the liquid pull-off πR̂w; DMT reaches
    2πR̂w at R_c = 0."""
    from cellshell.plots import FIG6_BWDG_GAMMA, FIG6_DMT_E_PA, FIG6_JKR_E_PA, fig6_guides

    R_hat, w = 3.0, 0.6
    g = fig6_guides(R_hat, w)

    def at_zero(panel, stable=True):
        out = []
        for p, par, x, y, st in g:
            if p == panel and st == stable:
                o = np.argsort(x)
                out.append((par, float(np.interp(0.0, x[o], y[o]))))
        return out

    dmt, jkr, bwdg = at_zero("dmt"), at_zero("jkr"), at_zero("bwdg")
    assert [p for p, _ in dmt] == list(FIG6_DMT_E_PA) and [p for p, _ in jkr] == list(FIG6_JKR_E_PA)
    assert [p for p, _ in bwdg] == list(FIG6_BWDG_GAMMA)
    for _, rows in (("dmt", dmt), ("jkr", jkr), ("bwdg", bwdg)):
        assert np.all(np.diff([y for _, y in rows]) < 0)            # top to bottom at F = 0
    for E, y in dmt:
        assert y == pytest.approx((1.5 * math.pi * w * R_hat**2 / (E / 1e3)) ** (1 / 3) / (2 * R_hat), rel=1e-3)
    for E, y in jkr:
        assert y == pytest.approx((4.5 * math.pi * w * R_hat**2 / (E / 1e3)) ** (1 / 3) / (2 * R_hat), rel=1e-3)
    for gam, y in bwdg:
        assert y == pytest.approx(math.sin(math.acos(1 - w / (2 * gam))), rel=1e-3)
    for p, par, x, y, st in g:
        if p == "jkr":
            assert np.nanmax(x) == pytest.approx(1.5, rel=1e-9)
        if p == "bwdg":
            assert np.nanmax(x) == pytest.approx(1.0, rel=1e-6)
            assert st == (np.nanmin(y) >= math.sqrt(w / (4 * par - w)) - 1e-12)
        if p == "dmt":
            assert np.nanmax(x) == pytest.approx(2.0, rel=1e-12) and y[np.argmax(x)] == 0.0
        # stable branches run down to the plot's F_lo = −0.5πR̂w, unstable ones end at F = 0
        assert np.nanmin(x) == pytest.approx(-0.5 if st else 0.0, abs=1e-9)


@pytest.mark.parametrize("folder, uses_F0", [("S4", True), ("S4_noF0", False)])
def test_figS4_numbers(folder, uses_F0, folders):
    """R_c³ from each point's table, γ from its config; the JKR modulus of Eq. 5 at F = 0,
    Ê = 9πwR̂²/(2R_c³), is the toy's 0.2 + γ kPa when the F = 0 row is there (the point's R_c0,
    1 % larger, only without it)."""
    from cellshell.plots import dpa_S4_data
    from cellshell.sweep.store import read_results

    curves, moduli = dpa_S4_data(folders[folder])
    assert moduli.gamma.tolist() == [0.0, 0.2, 0.4, 0.8]             # configs/sweep_dpa_figS4.yaml
    df, _ = read_results(folders[folder])
    for _, m in moduli.iterrows():
        t = pd.read_parquet(folders[folder] / "tables" / m.key / "contact_radius.parquet")
        c = curves[curves.key == m.key]
        np.testing.assert_allclose(c.R_c3, t.sort_values("F").R_c ** 3, rtol=1e-12)
        cfg = json.loads(df.loc[df.key == m.key, "config_json"].item())
        assert cfg["cell"]["gamma"] == m.gamma and m.R_hat == 3.0 and m.w == 0.6
        E = toy_E_hat(m.gamma)
        R_c3 = 4.5 * math.pi * 0.6 * 9.0 / E                         # Eq. 5 at F = 0
        expected = 1e3 * E if uses_F0 else 1e3 * E / 1.01**3
        assert m.E_hat_jkr == pytest.approx(expected, rel=1e-9)
        assert m.R_c_F0 ** 3 == pytest.approx(R_c3 * (1 if uses_F0 else 1.01**3), rel=1e-9)
    assert curves.attrs["left_out"] == 0


def test_modulus_ticks_map_back():
    """The right axis of Fig. S4 puts Ê at R_c³ = 9πwR̂²/(2Ê), round values, spaced."""
    from cellshell.plots import _modulus_ticks

    k = 1e3 * 4.5 * math.pi * 0.6 * 9.0                              # Pa·µm³ (R̂ = 3 µm, w = 0.6 nN/µm)
    ticks = _modulus_ticks(k, 0.0, 400.0)
    y = [k / E for E in ticks]
    assert ticks[:3] == [200.0, 300.0, 400.0]                          # 382, 254, 191 µm³
    assert all(0 < v <= 400.0 for v in y) and np.all(-np.diff(y) >= 400.0 / 12)
    assert 100.0 not in ticks                                         # 763 µm³: above the axis
