"""``cellshell run tweezers``: an optical-tweezers bead pulled from a cell spread on a patch (Fig. 5,
Table S4).

Protocol, for each of ``tweezers.rotations`` mesh orientations (seeds ``mesh.rotation_seed`` + k,
or k):

1. **Spreading.** The resting cell starts ``tweezers.gap`` above the rigid plane z = 0, centred
   over a square patch of side ``tweezers.L`` with adhesion ``tweezers.w_c`` (``w_background``
   elsewhere; friction λ_n,s, λ_t,s), and spreads until its contact area is steady (the rule of
   ``adhere``: ``steady_rate`` over ``window``, after ``min_time``, at most ``max_time``).
2. **Relaxation** (``tweezers.relax``). The spreading is slow next to the cortex's turnover, so
   its elastic stresses are relaxed: spring rest lengths and stiffnesses (S7–S8) and hinge rest
   angles (S9) become those of the spread shape (:meth:`cellshell.model.Cell.relax_stresses`);
   γ, V* and P° stay. The cell then spreads again to a steady contact under tension alone.
3. **Bead adhesion.** A rigid bead of radius ``R_b`` is placed ``gap`` from the cell on the +x
   side at the height of the cell's largest x (where it protrudes most), as a free node of the
   system with the Stokes drag 6πη_l·R_b (:class:`cellshell.contact.term.BeadContact`; the law of
   the ``contact`` section with adhesion w_cb and friction λ_n,b, λ_t,b), and adheres until the
   cell–bead contact area A_b is steady; a_c = √(A_b/π).
   With ``calibrate``, w_cb is tuned until the mean a_c over the orientations is within
   ``a_c_rtol`` of ``tweezers.a_c`` (:func:`calibrate`; each trial restarts every orientation
   from its relaxed spread state).
4. **Pulls.** Each force of ``tweezers.forces`` in turn (continued from the last equilibrium)
   pulls the bead along +x until every node and the bead move slower than ``v_tol`` (after
   ``min_hold``, at most ``hold_time``), or with ``solver.method: quasistatic`` until every node
   force is below ``solver.F_tol`` (:func:`cellshell.experiments.quasistatic.hold`; a hold that
   reaches ``solver.equilibrium_time`` counts as held). During the pulls the substrate contact
   is anchored in its plane (:func:`substrate_anchor`, ``k_anchor``) and the trap holds the bead
   across the pull (:func:`trap`, ``k_trap``). x_c is the bead's displacement along +x from its
   adhered position. The stiffness k = ΔF/Δx_c is the least-squares slope of F against x_c over
   the adhered state (F = 0) and the held forces, and E_app = 3k/(8·a_c) (Eq. 3, a_c of the
   adhered state).

Outputs: ``E_app`` (kPa) mean and ``E_app_sd`` over the orientations, ``a_c`` and ``a_c_sd``
(µm), the w_cb used (``w_cb``, nN/µm), the stiffness ``k`` (nN/µm), the patch coverage A_c/L² of
the relaxed spread state; tables ``pulls`` (rotation, F, x_c, a_c, the x forces of bead and
substrate on the cell Fx_bead and Fx_substrate, steady, t), ``calibration`` (trial, w_cb, a_c
mean and SD) and ``spread`` (rotation, A_c, coverage, t). The paper: w_cb = 0.517 nN/µm for
a_c = 1.59 µm and E_app ≈ 688 Pa at 10242 vertices (experiment 600 ± 140 Pa).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell.contact import Bead, Plane
from cellshell.contact.term import BeadContact, PlaneContact, bead_law, plane_law
from cellshell.experiments.adhere import SteadyContact
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import LOST, for_equilibria, hold, phase_end, phase_stop
from cellshell.experiments.spread import spread_phase
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State

UNITS = {"E_app": "kPa", "E_app_sd": "kPa", "a_c": "um", "a_c_sd": "um", "w_cb": "nN/um", "k": "nN/um",
         "k_sd": "nN/um", "coverage": "1", "F": "nN", "x_c": "um", "Fx_bead": "nN", "Fx_substrate": "nN",
         "steady": "1", "rotation": "1", "trial": "1", "A_c": "um^2", "t": "s", "steps": "1", "wall_s": "s",
         "h": "um"}
CHECK_EVERY = 20    # steps between equilibrium checks of a held force
PULL = np.array([1.0, 0.0, 0.0])   # the pulling direction: outward on the bead's side


def bead_drag(eta_l: float, R_b: float) -> float:
    """Stokes drag 6πη_l·R_b (nN·s/µm) of a bead of radius R_b µm in a liquid of viscosity η_l kPa·s."""
    return 6.0 * math.pi * eta_l * R_b


def eq3_modulus(k: float, a_c: float) -> float:
    """E_app = 3k/(8·a_c) (kPa), Eq. 3 with k = F_app/x_c (nN/µm) and a_c µm."""
    return 3.0 * k / (8.0 * a_c)


def contact_radius(bead: BeadContact) -> float:
    """a_c = √(A_b/π) (µm) of the cell–bead contact area A_b (0 once the bead is off)."""
    return float(np.sqrt(max(bead.contact_area(), 0.0) / np.pi))


def pull_stiffness(F, x_c) -> float:
    """k (nN/µm): the least-squares slope of F against x_c (NaN with fewer than two distinct x_c)."""
    F, x = np.asarray(F, float), np.asarray(x_c, float)
    m = np.isfinite(F) & np.isfinite(x)
    if m.sum() < 2 or np.ptp(x[m]) <= 0:
        return float("nan")
    return float(np.polyfit(x[m], F[m], 1)[0])


@dataclass
class Spread:
    """A cell spread on its patch (and relaxed): its positions (n,3) µm and contact."""

    cell: object
    plane: Plane
    x: np.ndarray
    A_c: float
    t: float
    steps: int


@dataclass
class Adhered:
    """A bead adhered to a spread cell: the simulation, its state and the contact terms."""

    sim: Simulation
    state: State
    bead: BeadContact
    substrate: PlaneContact
    a_c: float


def spread_on_patch(cfg, seed, started, k: int = 0) -> tuple[Spread | None, Status, str]:
    """Phases 1–2: the spread (and relaxed) cell of orientation ``seed``, or None with the status."""
    tw = cfg.tweezers
    cell = make_cell(cfg)
    x = cell.rest_positions(seed)
    x = x - [x[:, 0].mean(), x[:, 1].mean(), x[:, 2].min() - tw.gap]
    kw, _ = plane_law(cfg.contact, cell, tw.w_background)
    kw.update(lambda_n=tw.lambda_n_s, lambda_t=tw.lambda_t_s)
    half = 0.5 * tw.L
    plane = Plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], patches=[{"rect": (-half, -half, half, half), "w": tw.w_c}],
                  **kw)
    pc, end, _ = spread_phase(cfg, cell, x, plane, tw, started, progress=f"tweezers {k}: spread")
    steps = end.state.step
    if end.status == Status.ok and tw.relax:
        cell.relax_stresses(end.state.x)
        pc, end, _ = spread_phase(cfg, cell, end.state.x, plane, tw, started, progress=f"tweezers {k}: relaxed")
        steps += end.state.step
    if end.status != Status.ok:
        return None, end.status, f"spreading: {end.message or 'contact not steady'}"
    if pc.contact_area() <= 0:
        return None, Status.not_reached, "spreading: the cell never touched the substrate"
    return Spread(cell, plane, end.state.x.copy(), pc.contact_area(), end.state.t, steps), Status.ok, ""


def bead_start(x: np.ndarray, R_b: float, gap: float) -> np.ndarray:
    """Bead centre (3,) µm: ``gap`` beyond the cell's node of largest x, along +x, at its height."""
    i = int(np.argmax(x[:, 0]))
    return x[i] + (gap + R_b) * PULL


def adhere_bead(cfg, sp: Spread, w_cb: float, started, k: int = 0) -> tuple[Adhered | None, Status, str]:
    """Phase 3: the bead adheres (adhesion w_cb nN/µm) to the spread cell until A_b is steady
    (quasi-static: on to the equilibrium, :func:`cellshell.experiments.quasistatic.phase_stop`)."""
    tw, cell = cfg.tweezers, sp.cell
    x = np.vstack([sp.x, bead_start(sp.x, tw.R_b, tw.gap)[None, :]])
    kw, _ = bead_law(cfg.contact, cell, w_cb)
    kw.update(lambda_n=tw.lambda_n_b, lambda_t=tw.lambda_t_b)
    bead = BeadContact([cell], Bead(cell.n, tw.R_b, **kw), cfg.contact.E_cc, cfg.contact.nu_cc,
                       zeta=bead_drag(cfg.medium.eta_l, tw.R_b))
    substrate = PlaneContact([cell], sp.plane, cfg.contact.E_cc, cfg.contact.nu_cc)
    sim = Simulation.from_config([cell, substrate, bead], cfg.solver, wall_start=started)
    steady = SteadyContact(lambda: (bead.contact_area(),), tw.min_time, tw.steady_rate, tw.window)
    stop = phase_stop(sim, steady, cfg.solver)    # quasi-static: on to the equilibrium contact
    end = run_protocol(sim, State(x, np.zeros_like(x)), stop, max_time=min(tw.max_time, cfg.solver.max_time),
                       progress=f"tweezers {k}: bead, w_cb = {w_cb:.4g} nN/µm", describe=steady.describe,
                       started=started)
    end = phase_end(stop, end)
    if end.status != Status.ok:
        return None, end.status, f"bead adhesion (w_cb = {w_cb:.4g} nN/µm): {end.message or 'contact not steady'}"
    return Adhered(sim, end.state, bead, substrate, contact_radius(bead)), Status.ok, ""


def calibrate(measure, w0: float, target: float, rtol: float, max_iter: int, w_max: float):
    """Tune w so that ``measure(w)`` (a contact radius, µm; NaN if the trial failed) is within
    rtol of ``target``: secant steps in log a against log w (first slope ½, the liquid-cortex
    scaling a ∝ w^½; slopes clipped to [0.1, 2], steps to ×¼…×4, w ≤ w_max).

    Returns (w, a, trials [(w, a)], ok, message)."""
    trials: list[tuple[float, float]] = []
    w = float(min(w0, w_max))
    for _ in range(max_iter):
        a = float(measure(w))
        trials.append((w, a))
        if not math.isfinite(a):
            return w, a, trials, False, f"the trial at w_cb = {w:.4g} nN/µm failed"
        if abs(a / target - 1.0) <= rtol:
            return w, a, trials, True, ""
        if a <= 0.0:
            ratio = 4.0
        else:
            slope = 0.5
            pts = [(math.log(wi), math.log(ai)) for wi, ai in trials[-2:] if ai > 0]
            if len(pts) == 2 and pts[0][0] != pts[1][0]:
                slope = (pts[1][1] - pts[0][1]) / (pts[1][0] - pts[0][0])
                slope = min(2.0, max(0.1, slope)) if math.isfinite(slope) else 0.5
            ratio = min(4.0, max(0.25, (target / a) ** (1.0 / slope)))
        if w >= w_max and ratio > 1.0:
            return w, a, trials, False, (f"no w_cb up to tweezers.w_cb_max = {w_max:g} nN/µm reaches a_c = "
                                         f"{target:g} µm (a_c = {a:.4g} µm there)")
        w = min(w * ratio, w_max)
    return w, trials[-1][1], trials, False, (f"a_c = {target:g} µm not reached within tweezers.calibrate_iter = "
                                            f"{max_iter} trials (last: w_cb = {trials[-1][0]:.4g} nN/µm, a_c = "
                                            f"{trials[-1][1]:.4g} µm)")


def max_speed(v: np.ndarray) -> float:
    return float(np.sqrt((v * v).sum(axis=1)).max())


class Tether:
    """Springs that hold ``nodes`` at x0 within a subspace: node i takes −k_i·P·(x_i − x0_i) nN
    (k_i nN/µm, P a 3×3 projector), linearly implicit like the pipette wall (fb.h·k_i·P in the
    solve). ``force`` (3,) nN: their sum after each step."""

    def __init__(self, nodes, x0: np.ndarray, k, P: np.ndarray):
        self.nodes = np.asarray(nodes, np.int64)
        self.x0 = x0[self.nodes].copy()
        self.k = np.broadcast_to(np.asarray(k, float), self.nodes.shape).copy()
        self.P = np.asarray(P, float)
        self.force = np.zeros(3)

    def add(self, x, F, fb, t) -> None:
        f = -self.k[:, None] * ((x[self.nodes] - self.x0) @ self.P)
        F[self.nodes] += f
        self.force = f.sum(axis=0)
        if fb.h > 0.0:
            fb.diag[self.nodes] += fb.h * self.k[:, None, None] * self.P[None]


def substrate_anchor(node_area: np.ndarray, x0: np.ndarray, k_a: float, normal) -> Tether:
    """The adhesions of the spread cell: each node in substrate contact (A_i > 0) held in the
    substrate plane with k_a·A_i (k_a kPa/µm). The substrate's MD tractions are normal to it and
    its friction is viscous (S25), so without them a lateral bead force has no static
    equilibrium: the spread cell slides. The patch's adhesions resist shear; k_a·A_c ≫ k."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    nodes = np.flatnonzero(node_area > 0)
    return Tether(nodes, x0, k_a * node_area[nodes], np.eye(3) - np.outer(n, n))


def trap(node: int, x0: np.ndarray, k_trap: float) -> Tether:
    """The optical trap across the pull: the bead held at its adhered position along y and z
    with k_trap nN/µm. A bead adhered to a convex surface can slide along it at no cost in
    energy, so without the trap a sideways force of a pN makes it drift."""
    return Tether([node], x0, k_trap, np.eye(3) - np.outer(PULL, PULL))


def pull(cfg, ad: Adhered, started, k: int = 0, series=None):
    """Phase 4: the held forces. Returns rows (F, x_c, a_c, Fx_bead, Fx_substrate, steady, t), status,
    message and the steps taken."""
    tw, cell = cfg.tweezers, ad.bead.cells[0]
    b = ad.bead.bead.node
    state = ad.state
    x0 = state.x[b].copy()
    anchor = None
    if tw.k_anchor > 0:
        anchor = substrate_anchor(ad.substrate.node_area, state.x, tw.k_anchor, ad.substrate.plane.nw)
        ad.sim.terms.append(anchor)
    if tw.k_trap > 0:
        ad.sim.terms.append(trap(b, state.x, tw.k_trap))

    def substrate_x() -> float:
        return float(ad.substrate.force[0] + (anchor.force[0] if anchor is not None else 0.0))

    rows = [(0.0, 0.0, ad.a_c, float(ad.bead.force[0]), substrate_x(), True, state.t)]
    status, message, steps = Status.ok, "", 0
    s = cfg.solver
    quasistatic = s.method == "quasistatic"
    if quasistatic:
        for_equilibria(ad.sim, s)
    for F in tw.forces:
        ad.bead.load = float(F) * PULL
        t_start, step0 = state.t, state.step
        report = dict(progress=f"tweezers {k}: F = {F:g} nN", started=started,
                      describe=lambda st: f"x_c = {(st.x[b] - x0) @ PULL * 1e3:.2f} nm")

        def off(st: State) -> bool:
            return ad.bead.contact_area() <= 0.0

        if quasistatic:                     # held to an equilibrium (F_max < F_tol) or the bead's loss
            outcome, end = hold(ad.sim, state, off, s.F_tol, s.equilibrium_time, **report)
            steady = outcome != LOST and end.status in (Status.ok, Status.not_reached)
            if outcome == LOST:
                end = replace(end, status=Status.not_reached)
        else:
            def stop(st: State, t_start=t_start):
                if off(st):
                    return Status.not_reached
                if st.t - t_start >= tw.min_hold and st.step % CHECK_EVERY == 0 and max_speed(st.v) < tw.v_tol:
                    return Status.ok
                return None

            end = run_protocol(ad.sim, state, stop, max_time=min(t_start + tw.hold_time, s.max_time), **report)
            steady = end.status == Status.ok
        state = end.state
        steps += state.step - step0
        a_c = contact_radius(ad.bead)
        rows.append((float(F), float((state.x[b] - x0) @ PULL), a_c, float(ad.bead.force[0]), substrate_x(),
                     steady, state.t))
        print(f"[tweezers {k}] F = {F:g} nN: x_c = {rows[-1][1] * 1e3:.2f} nm, a_c = {a_c:.3f} µm"
              f"{'' if steady else ' (not steady)'}", file=sys.stderr, flush=True)
        if series is not None:
            series.write(state.t, state.x[:cell.n], cell.ref.faces,
                         point_data={"velocity": state.v[:cell.n], "bead_contact_area": ad.bead.node_area[:cell.n]})
        if not steady:
            status = end.status
            if end.status == Status.not_reached and ad.bead.contact_area() <= 0.0:
                message = f"F = {F:g} nN pulled the bead off the cell"
            else:
                message = end.message or f"F = {F:g} nN: not steady within tweezers.hold_time = {tw.hold_time:g} s"
            break
    return rows, status, message, steps


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    started = time.perf_counter()
    tw = cfg.tweezers
    base = cfg.mesh.rotation_seed
    seeds = [k if base is None else base + k for k in range(tw.rotations)]
    status, message, steps = Status.ok, "", 0
    values = {"E_app": float("nan"), "E_app_sd": float("nan"), "a_c": float("nan"), "a_c_sd": float("nan"),
              "w_cb": float("nan"), "k": float("nan"), "k_sd": float("nan"), "coverage": float("nan")}
    tables: dict[str, pd.DataFrame] = {}

    def result():
        values.update(steps=steps, wall_s=time.perf_counter() - started)
        return ExperimentResult(status, values, tables=tables, units=UNITS, message=message)

    spreads = []
    for k, seed in enumerate(seeds):
        sp, st, msg = spread_on_patch(cfg, seed, started, k)
        if sp is None:
            status, message = st, f"rotation {k}: {msg}"
            return result()
        spreads.append(sp)
        steps += sp.steps
    tables["spread"] = pd.DataFrame([(k, sp.A_c, sp.A_c / tw.L**2, sp.t) for k, sp in enumerate(spreads)],
                                    columns=["rotation", "A_c", "coverage", "t"])
    values["coverage"] = float(tables["spread"].coverage.mean())

    adhered: list[Adhered] = []

    def measure(w: float) -> float:
        nonlocal steps
        adhered.clear()
        for k, sp in enumerate(spreads):
            ad, st, msg = adhere_bead(cfg, sp, w, started, k)
            if ad is None:
                measure.failure = (st, f"rotation {k}: {msg}")
                return float("nan")
            steps += ad.state.step
            adhered.append(ad)
        a = [ad.a_c for ad in adhered]
        print(f"[tweezers] w_cb = {w:.4g} nN/µm: a_c = {np.mean(a):.4f} µm (target {tw.a_c:g})",
              file=sys.stderr, flush=True)
        return float(np.mean(a))

    measure.failure = None
    if tw.calibrate:
        w, _, trials, ok, msg = calibrate(measure, tw.w_cb, tw.a_c, tw.a_c_rtol, tw.calibrate_iter, tw.w_cb_max)
        tables["calibration"] = pd.DataFrame([(i, wi, ai) for i, (wi, ai) in enumerate(trials)],
                                             columns=["trial", "w_cb", "a_c"])
    else:
        w, ok, msg = tw.w_cb, math.isfinite(measure(tw.w_cb)), ""
    values["w_cb"] = w
    if measure.failure is not None:
        status, message = measure.failure
        return result()
    if not ok:
        status, message = Status.not_reached, f"calibration: {msg}"
        return result()
    a_c = [ad.a_c for ad in adhered]
    values["a_c"] = float(np.mean(a_c))
    values["a_c_sd"] = float(np.std(a_c, ddof=1)) if len(a_c) > 1 else 0.0

    frames, k_rot, E_rot = [], [], []
    for k, ad in enumerate(adhered):
        series = None
        if vtk and out is not None:
            from cellshell.io import VTKSeries
            series = VTKSeries(Path(out) / "vtk", f"cell_rot{k}")
        rows, st, msg, n = pull(cfg, ad, started, k, series)
        if series is not None:
            series.close()
        steps += n
        df = pd.DataFrame(rows, columns=["F", "x_c", "a_c", "Fx_bead", "Fx_substrate", "steady", "t"])
        df.insert(0, "rotation", k)
        frames.append(df)
        if st != Status.ok and status == Status.ok:
            status, message = st, f"rotation {k}: {msg}"
        done = df[df.steady]
        kk = pull_stiffness(done.F, done.x_c)
        k_rot.append(kk)
        E_rot.append(eq3_modulus(kk, ad.a_c))
    tables["pulls"] = pd.concat(frames, ignore_index=True)
    E, kr = np.array(E_rot), np.array(k_rot)
    values["E_app"], values["k"] = float(np.nanmean(E)), float(np.nanmean(kr))
    sd = (lambda a: float(np.nanstd(a, ddof=1)) if np.isfinite(a).sum() > 1 else 0.0)
    values["E_app_sd"], values["k_sd"] = sd(E), sd(kr)
    return result()
