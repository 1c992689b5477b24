"""``cellshell run dpa``: dual pipette aspiration of an adhering doublet (Supporting Material, DPA).

Phase 1 is :mod:`cellshell.experiments.adhere` (free adhesion to a steady contact; its contact
radius is reported as R_c0). The pipettes are not represented; the pulling force is spread
over the nodes (Supporting Material):

* ``dpa.mode = pulloff`` (configuration A, Figs. 3–4): F(t) = ``dpa.rate``·t along the axis
  joining the two centroids (taken at the start of pulling), spread evenly over all nodes
  whose contact area is zero at that step, −F on cell A and +F on cell B. The contact is lost
  when A_c falls below ``dpa.detach_fraction`` of its value before pulling; F_s is the force at
  that moment (the ramp is slow against the rapid detachment, so F_s is the pull-off force
  within the ramp's resolution). Optionally, once A_c falls below ``dpa.slow_fraction``·A_c0 (the
  contact starts to give way) the ramp continues at ``dpa.slow_factor``·rate (default 1: the
  paper's single ramp). Reported: F_s nN, F̄_s = F_s/(πR̂w), κ = t_c·√(E_c/(R̂w)) (docs/design.md),
  R_c0, and the F–R_c history.
  ``solver.F_res`` is 0.05 pN in both phases, 100× below Tables S2–S3 (the warm-started PCG
  keeps a velocity while the force imbalance stays under F_res, :mod:`cellshell.solver.pcg`).
  Why, the rate dependence of F_s and the regimes measured so far: ``docs/validation.md`` (DPA).
  If F reaches ``dpa.F_max`` first the status is ``not_reached``.
* ``dpa.mode = contact-radius`` (configuration B, Fig. 6): for each F in ``dpa.forces`` an
  independent run pulls with a constant F on the top ``dpa.top_fraction`` of nodes at either
  end for ``dpa.hold_time`` or until the contact is lost; then A_c, R_c = √(A_c/π) and the apex
  radius R_a (steps I–VII, :mod:`cellshell.experiments.measure`) are recorded, one row per F.
* ``solver.method = quasistatic``: configuration A as the largest held force with an
  equilibrium (:func:`pulloff_quasistatic`), configuration B with each force held to its
  equilibrium.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell import theory
from cellshell.experiments import measure
from cellshell.experiments.adhere import adhere, doublet_terms
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import HELD, LOST, Hold, critical_load, for_equilibria, hold
from cellshell.solver.integrate import Simulation, State

UNITS = {"F_s": "nN", "F_s_norm": "1", "kappa": "1", "R_c0": "um", "A_c0": "um^2", "wall_s": "s",
         "steps": "1", "sim_time": "s", "R_hat": "um", "t": "s", "F": "nN", "R_c": "um", "R_a": "um",
         "A_c": "um^2", "separation": "um", "shift_A": "um", "shift_B": "um"}


@dataclass
class PullForce:
    """Opposite forces ∓F·ê on cells A and B (nN), spread evenly over a node set.

    ``select(x) -> (mask_A, mask_B)`` picks the pulled nodes each step (boolean masks over each
    cell's nodes); ``F`` (nN) is set by the protocol between steps.
    """

    a: object
    b: object
    axis: np.ndarray
    select: object
    F: float = 0.0

    def add(self, x, F, fb, t) -> None:
        f = self.F
        mA, mB = self.select(x)
        assert mA.dtype == bool and mB.dtype == bool, "PullForce.select must return boolean masks"
        for cell, mask, sign in ((self.a, mA, -1.0), (self.b, mB, 1.0)):
            n = int(mask.sum())
            if n:
                idx = np.flatnonzero(mask) + cell.offset
                F[idx] += sign * f / n * self.axis


def _pull_simulation(terms, cfg, wall_so_far: float) -> Simulation:
    """The pulling phase's Simulation: the wall-clock budget ``solver.wall_timeout`` is shared
    with the phases before it."""
    return Simulation.from_config(terms, cfg.solver, wall_start=time.perf_counter() - wall_so_far)


def _contact_area(contact, a, b) -> float:
    """A_c of the doublet: the mean of the two cells' contact areas (µm²)."""
    return 0.5 * (contact.contact_area(a) + contact.contact_area(b))


def _axis(a, b, x):
    d = b.centroid(x) - a.centroid(x)
    return d / np.linalg.norm(d)


def _adhered(cfg, end, steady):
    """After the adhesion phase of configuration A: (R̂ µm, w nN/µm, the values every result
    carries, A_c0 µm², and the result that ends the run if the cells did not adhere, else None)."""
    R_hat = float(theory.R_hat(cfg.cell.R, cfg.cell.R))
    w = cfg.contact.w
    base = {"R_hat": R_hat, "kappa": float(theory.kappa(cfg.cell.t_c, cfg.cell.E_c, R_hat, w))}
    A0 = 0.5 * sum(steady.area())
    failed = None
    if end.status != Status.ok or A0 <= 0:
        msg = end.message or "the cells never touched"
        failed = ExperimentResult(end.status if end.status != Status.ok else Status.not_reached,
                                  {**base, "F_s": float("nan"), "F_s_norm": float("nan"),
                                   "R_c0": float(np.sqrt(A0 / np.pi)), "steps": end.state.step,
                                   "wall_s": end.wall_s},
                                  units=UNITS, message=f"adhesion phase: {msg}")
    return R_hat, w, base, A0, failed


def pulloff(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    (a, b), contact, end, steady = adhere(cfg, out, vtk, name="adhere")
    R_hat, w, base, A0, failed = _adhered(cfg, end, steady)
    if failed:
        return failed
    st0 = end.state
    axis = _axis(a, b, st0.x)
    free = lambda x: (contact.node_area[a.nodes] == 0.0, contact.node_area[b.nodes] == 0.0)
    pull = PullForce(a, b, axis, free)
    sim = _pull_simulation([*doublet_terms(cfg, a, b, contact), pull], cfg, end.wall_s)
    c0 = (a.centroid(st0.x), b.centroid(st0.x))
    rows = []
    event = {}
    next_row = [st0.t]

    dpa = cfg.dpa

    area = lambda: _contact_area(contact, a, b)

    def record(st: State) -> None:
        """Observe: a history row (t, F, R_c, separation) every 0.1 s."""
        if st.t >= next_row[0]:
            rows.append((st.t - st0.t, pull.F, float(np.sqrt(area() / np.pi)),
                         float(np.linalg.norm(b.centroid(st.x) - a.centroid(st.x)))))
            next_row[0] += 0.1

    def contact_lost(st: State):
        """Stop: A_c below detach_fraction·A_c0 (F_s is the force that acted during the step),
        or F past F_max. Changes no load."""
        if area() < cfg.dpa.detach_fraction * A0:
            event["F_s"] = pull.F
            return Status.ok
        return Status.not_reached if pull.F > dpa.F_max else None

    def ramp(st: State) -> None:
        """Control: F grows by rate × the step taken, slowed once A_c < slow_fraction·A_c0."""
        pull.F += dpa.rate * (dpa.slow_factor if area() < dpa.slow_fraction * A0 else 1.0) * st.dt

    series = None
    if vtk and out is not None:
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", "pull")
    faces = np.concatenate([a.ref.faces, b.ref.faces + a.n])
    t_max = st0.t + min(cfg.dpa.F_max / (cfg.dpa.rate * cfg.dpa.slow_factor) * 1.05 + 1.0, cfg.solver.max_time)
    end2 = run_protocol(sim, st0, contact_lost, observe=record, control=ramp, max_time=t_max, vtk=series,
                        vtk_every=cfg.output.vtk_every, faces=faces,
                        point_data=lambda st: {"velocity": st.v, "contact_area": contact.node_area},
                        progress="dpa pull",
                        describe=lambda st: f"F = {pull.F:.3f} nN, R_c = {rows[-1][2] if rows else 0.0:.3f} µm")
    st = end2.state
    F_s = event.get("F_s", float("nan"))
    shift_A = float((a.centroid(st.x) - c0[0]) @ axis)
    shift_B = float((b.centroid(st.x) - c0[1]) @ axis)
    values = {**base, "F_s": F_s, "F_s_norm": float(theory.F_s_norm(F_s, R_hat, w)),
              "R_c0": float(np.sqrt(A0 / np.pi)), "A_c0": A0, "shift_A": shift_A, "shift_B": shift_B,
              "steps": st.step, "sim_time": st.t, "wall_s": end.wall_s + end2.wall_s}
    history = pd.DataFrame(rows, columns=["t", "F", "R_c", "separation"])
    return ExperimentResult(end2.status, values, tables={"history": history, "adhesion": pd.DataFrame(
        steady.rows, columns=["t", "A_c_A", "A_c_B"])}, units=UNITS, message=end2.message)


def pulloff_quasistatic(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    """Configuration A, quasi-static: F_s is the largest held pulling force at which the adhered
    doublet has an equilibrium (:mod:`cellshell.experiments.quasistatic`). Forces are raised by
    ``dpa.F_step``·πR̂w from the last held state until a hold loses the contact (A_c below
    ``dpa.detach_fraction``·A_c0 within ``solver.equilibrium_time``), and the bracket is bisected
    to ``solver.load_rtol``. The force acts on the nodes out of contact when the hold starts.
    Reported: F_s (the bracket's lower end) and F_s_hi, F̄_s, κ, R_c0, and one ``history`` row
    per hold (F, R_c, outcome)."""
    started = time.perf_counter()
    (a, b), contact, end, steady = adhere(cfg, out, vtk, name="adhere")
    R_hat, w, base, A0, failed = _adhered(cfg, end, steady)
    if failed:
        return failed
    s = cfg.solver
    st0 = end.state
    axis = _axis(a, b, st0.x)
    pull = PullForce(a, b, axis, None)
    sim = for_equilibria(_pull_simulation([*doublet_terms(cfg, a, b, contact), pull], cfg, end.wall_s), s)
    area = lambda: _contact_area(contact, a, b)
    rows = []

    def trial(F: float, st: State) -> Hold:
        # the pulled nodes are those out of contact when the hold starts, kept for the hold: a
        # set updated every step moves F/n between nodes whenever a front node flickers, a
        # force floor of F/n that no equilibrium test below it can pass
        masks = (contact.node_area[a.nodes] == 0.0, contact.node_area[b.nodes] == 0.0)
        pull.select = lambda x, masks=masks: masks
        pull.F = F
        outcome, e = hold(sim, st, lambda q: area() < cfg.dpa.detach_fraction * A0, s.F_tol,
                          s.equilibrium_time, progress=f"dpa hold F={F:.3f} nN", started=started)
        q = e.state
        rows.append((F, float(np.sqrt(area() / np.pi)), outcome, q.t - st.t, q.step - st.step))
        return Hold(F, outcome, q, e)

    scale = np.pi * R_hat * w
    lo, hi, holds, status, message = critical_load(trial, st0, cfg.dpa.F_step * scale, cfg.dpa.F_max, s.load_rtol)
    history = pd.DataFrame(rows, columns=["F", "R_c", "outcome", "hold_time", "steps"])
    F_s = lo.load if (lo and status == Status.ok) else float("nan")
    if status == Status.ok and lo is None:
        status, message = Status.not_reached, "the first held force already lost the contact; lower dpa.F_step"
    values = {**base, "F_s": F_s, "F_s_hi": hi.load if hi else float("nan"),
              "F_s_norm": float(theory.F_s_norm(F_s, R_hat, w)), "R_c0": float(np.sqrt(A0 / np.pi)), "A_c0": A0,
              "holds": len(holds), "steps": end.state.step + int(history["steps"].sum()),
              "wall_s": time.perf_counter() - started}
    return ExperimentResult(status, values, tables={"history": history, "adhesion": pd.DataFrame(
        steady.rows, columns=["t", "A_c_A", "A_c_B"])}, units={**UNITS, "F_s_hi": "nN", "holds": "1",
                                                               "hold_time": "s"}, message=message)


def contact_radius(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    """Configuration B: one row per held force F (``outcome`` held or lost). With
    ``solver.method: quasistatic`` each hold ends at its equilibrium (or when the contact is
    lost, or after ``solver.equilibrium_time``: ``undecided``) instead of after ``dpa.hold_time``."""
    quasistatic = cfg.solver.method == "quasistatic"
    rows = []
    wall = 0.0
    status = Status.ok
    (a, b), contact, end, steady = adhere(cfg, out, vtk, name="adhere")
    wall += end.wall_s
    if end.status != Status.ok:
        return ExperimentResult(end.status, {"wall_s": wall}, units=UNITS, message=f"adhesion phase: {end.message}")
    st0 = end.state
    axis = _axis(a, b, st0.x)
    A0 = 0.5 * sum(steady.area())           # the adhered state's contact: every force starts there
    R_c0 = float(np.sqrt(A0 / np.pi))
    faces = np.concatenate([a.ref.faces, b.ref.faces + a.n])
    for k, F in enumerate(cfg.dpa.forces):
        # the top fraction of nodes at either apex, chosen once from the adhered shape, as the
        # masks PullForce takes (top_nodes gives indices)
        mA, mB = np.zeros(a.n, bool), np.zeros(b.n, bool)
        mA[measure.top_nodes(st0.x[a.nodes], -axis, cfg.dpa.top_fraction)] = True
        mB[measure.top_nodes(st0.x[b.nodes], axis, cfg.dpa.top_fraction)] = True
        pull = PullForce(a, b, axis, lambda x, mA=mA, mB=mB: (mA, mB), F=float(F))
        sim = _pull_simulation([*doublet_terms(cfg, a, b, contact), pull], cfg, wall)
        lost = lambda st: _contact_area(contact, a, b) < cfg.dpa.detach_fraction * A0

        series = None
        if vtk and out is not None:
            from cellshell.io import VTKSeries
            series = VTKSeries(Path(out) / "vtk", f"force_{k}")
        kw = dict(progress=f"dpa F={F:g}", vtk=series, vtk_every=cfg.output.vtk_every, faces=faces,
                  point_data=lambda st: {"velocity": st.v, "contact_area": contact.node_area})
        if quasistatic:             # hold to equilibrium (or loss) instead of for dpa.hold_time
            outcome, e = hold(for_equilibria(sim, cfg.solver), st0, lost, cfg.solver.F_tol,
                              cfg.solver.equilibrium_time, **kw)
        else:
            e = run_protocol(sim, st0, lambda st: Status.ok if lost(st) else None,
                             max_time=st0.t + cfg.dpa.hold_time, **kw)
            outcome = LOST if e.status == Status.ok else HELD
        wall += e.wall_s
        st = e.state
        A_A, A_B = contact.contact_area(a), contact.contact_area(b)
        x_cc, n_cc = measure.contact_axis(st.x[a.nodes], st.x[b.nodes], contact.node_area[a.nodes],
                                          contact.node_area[b.nodes], contact.node_normal[a.nodes],
                                          contact.node_normal[b.nodes]) if A_A > 0 and A_B > 0 else (None, axis)
        if x_cc is None:
            x_cc = 0.5 * (a.centroid(st.x) + b.centroid(st.x))
        R_a = 0.5 * (measure.apex_radius(st.x[a.nodes], x_cc, n_cc, cfg.dpa.apex_bins)[0]
                     + measure.apex_radius(st.x[b.nodes], x_cc, n_cc, cfg.dpa.apex_bins)[0])
        A = 0.5 * (A_A + A_B)
        if e.status in (Status.diverged, Status.timeout):
            status = e.status
        rows.append((float(F), A, float(np.sqrt(A / np.pi)), float(R_a), outcome == LOST, outcome, e.status.value))
    table = pd.DataFrame(rows, columns=["F", "A_c", "R_c", "R_a", "separated", "outcome", "status"])
    return ExperimentResult(status, {"R_c0": R_c0, "n_forces": len(rows), "wall_s": wall},
                            tables={"contact_radius": table}, units=UNITS)


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    if cfg.dpa.mode == "contact-radius":
        return contact_radius(cfg, out, vtk)
    if cfg.solver.method == "quasistatic":
        return pulloff_quasistatic(cfg, out, vtk)
    return pulloff(cfg, out, vtk)


def warmup() -> None:
    """Compile the kernels a DPA run uses (a few steps of a 642-vertex doublet)."""
    from cellshell.config import load_config
    cfg = load_config(None, ["mesh.vertices=642", "adhere.min_time=0", "adhere.max_time=0.003",
                             "solver.max_time=0.003"])
    run(cfg)
