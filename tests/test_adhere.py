"""A free doublet adheres through the Maugis–Dugdale triangle contact (issue 3)."""

import numpy as np
import pytest
from joblib import Parallel, delayed

from cellshell.config import load_config
from cellshell.experiments import run_experiment
from cellshell.theory import R_c_truncated_spheres

# liquid limit: the apparent contact radius at equilibrium against the truncated spheres, with
# the law's range h and sharp (docs/validation.md, "The caps at the contact line")


def _adhere(w):
    # Table S2 doublets with its thickest cortex (t_c = 2 µm, κ = 9.8 at w = 0.25 nN/µm): they
    # settle within seconds (the soft Table 1 doublets spread for 10–25 s: docs/validation.md);
    # a 2 s steadiness window, as the local law's front advances without plateaus
    cfg = load_config("configs/dpa_fig3_quick.yaml", ["cell.t_c=2.0", f"contact.w={w}", "solver.adaptive=true",
                                                      "adhere.max_time=10", "adhere.window=2",
                                                      "adhere.steady_rate=0.01"])
    return run_experiment("adhere", cfg)


def test_doublet_adheres_symmetrically_and_contact_grows_with_w():
    """Table S2 doublets (t_c = 2 µm) at w = 0.25 and 0.5 nN/µm (642 vertices): a symmetric
    contact that grows with w, and grows monotonically to its steady value (no plateau on a
    mesh ring)."""
    weak, strong = Parallel(n_jobs=2)(delayed(_adhere)(w) for w in (0.25, 0.5))
    for res in (weak, strong):
        v = res.values
        assert res.status.value == "ok", res.summary()
        assert v["A_c"] > 0
        assert abs(v["A_c_A"] / v["A_c_B"] - 1) < 0.01          # symmetric contact
        assert np.isclose(v["R_c"], np.sqrt(v["A_c"] / np.pi))
        h = res.tables["history"]
        R = np.sqrt(0.5 * (h["A_c_A"] + h["A_c_B"]) / np.pi).to_numpy()
        R = R[R > 0]
        assert np.all(np.diff(R) > -0.01 * R[1:]), "the contact radius shrank on the way"
        assert R[-1] == pytest.approx(R.max(), rel=0.01)
    assert strong.values["R_c"] > weak.values["R_c"]


@pytest.mark.slow
def test_quasistatic_adhesion_ends_at_the_equilibrium_that_long_dynamics_reach():
    """Table 1 doublet, w = 0.5 nN/µm (642 vertices; in the spheres' pair frames its contact
    receded by 17 % after the steady-contact rule had ended: docs/validation.md): the quasi-static
    phase goes on to an equilibrium (every node force below F_tol) and finds the contact that
    dynamics reach after 80 s, within 1 %."""
    base = ["solver.adaptive=true", "adhere.max_time=200"]
    qs, long = Parallel(n_jobs=2)(delayed(run_experiment)("adhere", load_config("configs/adhere_quick.yaml", base + o))
                                  for o in (["solver.method=quasistatic", "solver.equilibrium_time=150"],
                                            ["adhere.steady_rate=1e-12", "adhere.max_time=80"]))
    assert qs.status.value == "ok", qs.summary()
    assert qs.values["F_max"] < 1e-4
    assert abs(qs.values["A_c"] / long.values["A_c"] - 1) < 0.01, (qs.values["A_c"], long.values["A_c"])


def test_doublet_without_adhesion_does_not_stick():
    cfg = load_config("configs/adhere_quick.yaml", ["contact.w=0", "adhere.max_time=1"])
    res = run_experiment("adhere", cfg)
    assert res.values["A_c"] == 0 and res.status.value == "not_reached"


def test_a_window_longer_than_a_plateau_does_not_end_on_it():
    """The sphere model's front stops for up to 12 s between mesh rings (2562 vertices, Table S2):
    a contact area that holds for 12 s and then jumps by a ring is not steady over a 20 s window
    (what that model needs), while a 2 s window ends the phase on the plateau. The local law's
    front grows without plateaus (docs/validation.md), hence the default of 5 s."""
    from types import SimpleNamespace

    from cellshell.config import AdhereConfig
    from cellshell.experiments.adhere import SteadyContact
    from cellshell.experiments.base import Status

    clock = {"t": 0.0}
    area = lambda t: 24.0 if t < 13.0 else 38.0        # µm²: plateau from 1 to 13 s, then a ring
    areas = lambda: (area(clock["t"]) if clock["t"] >= 1.0 else 10.0,) * 2

    def first_steady(window):
        d = AdhereConfig()
        stop = SteadyContact(areas, d.min_time, d.steady_rate, window)
        for k in range(400):                            # 40 s in 0.1 s samples
            clock["t"] = 0.1 * k
            if stop(SimpleNamespace(t=clock["t"])) == Status.ok:
                return clock["t"]
        return None

    assert 2.0 < first_steady(2.0) < 13.0               # ends on the plateau
    assert first_steady(20.0) > 13.0                    # waits for the next ring to settle


def _liquid(ratio, nv, g=0.4):
    """R_c_app at the equilibrium of a liquid doublet (quasi-static, 150 s at most), and the
    truncated spheres' R_c with the law's range h and sharp (h = 0)."""
    cfg = load_config("configs/adhere_quick.yaml", [
        "cell.E_c=0.01", "cell.K=100", f"cell.gamma={g}", f"contact.w={ratio * g}", "solver.adaptive=true",
        f"mesh.tangential_stiffness={g}", f"mesh.vertices={nv}", "adhere.max_time=150",
        "solver.equilibrium_time=150", "adhere.window=5", "adhere.steady_rate=1e-3", "solver.method=quasistatic"])
    res = run_experiment("adhere", cfg)
    assert res.status.value == "ok", res.summary()            # settled
    v = res.values
    R, w = cfg.cell.R, cfg.contact.w
    return v["R_c_app"], float(R_c_truncated_spheres(R, w, g, v["h"])), float(R_c_truncated_spheres(R, w, g))


RATIOS = (1.5, 1.0, 0.25)       # the longest first


@pytest.fixture(scope="module")
def liquid642():
    return dict(zip(RATIOS, Parallel(n_jobs=2)(delayed(_liquid)(r, 642) for r in RATIOS)))


@pytest.fixture(scope="module")
def liquid2562():
    return dict(zip(RATIOS, Parallel(n_jobs=2)(delayed(_liquid)(r, 2562) for r in RATIOS)))


@pytest.mark.slow
@pytest.mark.parametrize("ratio", RATIOS)
def test_liquid_doublet_reaches_truncated_spheres(liquid642, ratio):
    """Two tension-only cells (E_c·t_c = 0.75 % of γ, bending negligible; their fluid meshes
    kept even by tangential springs, ``mesh.tangential_stiffness`` = γ) adhere, at equilibrium,
    to two truncated spheres with the Young–Dupré angle cos θ = 1 − w/(2γ) and conserved volume:
    the apparent contact radius of the free surfaces within 4 % at 642 vertices (measured
    0.967–0.975) of the truncated spheres with the law's range h (its Dugdale zone's line
    tension, ``R_c_truncated_spheres(h)``: + 8 % on the sharp limit at 29°, h = 0.9 µm), and
    within 5 % of the sharp limit. At 60° and 76° this rests on the traction along each
    triangle's normal, on one pair frame per doublet (``contact.frame: axis``) and on the
    limited caps (``contact.cap_limit``; without them the contacts stop 4–6 % short)."""
    Rc, ref_h, ref_sharp = liquid642[ratio]
    assert ref_h > ref_sharp
    assert Rc == pytest.approx(ref_h, rel=0.04), (Rc, ref_h, ref_sharp)
    assert Rc == pytest.approx(ref_sharp, rel=0.05), (Rc, ref_h, ref_sharp)


@pytest.mark.slow
@pytest.mark.parametrize("ratio", RATIOS)
def test_liquid_doublet_converges_to_truncated_spheres_at_2562_vertices(liquid642, liquid2562, ratio):
    """The issue's bound at 2562 vertices (h = 0.45 µm): within 3 % of the truncated spheres
    with the law's range h, closer to them than at 642 vertices (or within 1 %), and within 4 % of
    the sharp limit, which R_c(h) approaches as h = ℓ shrinks (at 29° R_c(h) lies 4.3 % above it)."""
    Rc, ref_h, ref_sharp = liquid2562[ratio]
    assert Rc == pytest.approx(ref_h, rel=0.03), (Rc, ref_h, ref_sharp)
    assert Rc == pytest.approx(ref_sharp, rel=0.04), (Rc, ref_h, ref_sharp)
    Rc6, ref_h6, _ = liquid642[ratio]
    assert abs(Rc / ref_h - 1) < max(abs(Rc6 / ref_h6 - 1), 0.01)
