"""``cellshell run compress``: a cell between two parallel rigid plates under held forces (Fig. S5).

Set-up: the cell's resting state (random orientation per rotation: seed ``mesh.rotation_seed`` + k,
or k) between a fixed lower plate and a moving upper plate, each ``compress.gap`` from the cell,
normals along ±z. Both plates carry the contact law of the ``contact`` section (``model``, E_cc,
ν_cc, h0, friction) with the cell–plate adhesion ``compress.w`` (a rigid plate: Ê = E_cc/(1 − ν_cc²),
S2). The upper plate is a node of the system (:class:`cellshell.contact.term.PlaneContact`): it
takes the held force F (nN, positive compresses) along its normal, minus the cell's reaction,
and its own drag ``compress.plate_drag``.

Protocol: each force of ``compress.forces`` in turn, continued from the last equilibrium, is held
until the plate and every node, less the cell's rigid-body motion, move slower than
``compress.v_tol`` (after ``compress.min_hold``),
or for ``compress.hold_time`` at most (that force's row is then not steady and the run
``not_reached``); with ``solver.method: quasistatic`` until every node force is below
``solver.F_tol`` (:func:`cellshell.experiments.quasistatic.hold`; a hold that reaches
``solver.equilibrium_time`` counts as held). A force that lifts the cell off a plate (no contact left and the plate beyond
the law's range) ends the rotation as ``not_reached``. At each equilibrium: the plate distance
Δz (µm), the strain ε = (2R − Δz)/(2R), and both plates' contact areas.

Outputs: the table ``equilibria`` (rotation, F, gap, strain, both plates' contact areas A_top,
A_bottom and z forces on the cell Fz_top, Fz_bottom, steady, t) and, over
the rotations, ``forces``, ``gap_mean``, ``gap_sd``, ``strain_mean``, ``exponent``: n of F = c·εⁿ + F_0
fitted over the compressive forces (F ≥ 0; F_0 takes the adhesion; Hertz n = 3/2, Fig. S5), and
``exponent_indent``: n of F = c·(ε − ε_0)ⁿ, the indentation counted from the adhered state
(:func:`fit_indentation_law`).
Thin-shell point-load theory for the small-load limit: :func:`cellshell.theory.reissner_stiffness`.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell.contact import Plane
from cellshell.contact.term import PlaneContact, plane_law
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import LOST, for_equilibria, hold
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State

UNITS = {"forces": "nN", "F": "nN", "gap": "um", "gap_mean": "um", "gap_sd": "um", "strain": "1",
         "strain_mean": "1", "exponent": "1", "exponent_indent": "1", "A_top": "um^2", "A_bottom": "um^2", "steady": "1",
         "rotation": "1", "t": "s", "Fz_top": "nN", "Fz_bottom": "nN", "steps": "1", "wall_s": "s", "h": "um"}


CHECK_EVERY = 20   # steps between equilibrium checks


def plates_for(cfg, cell, x):
    """Lower (fixed) and upper (moving, on node cell.n) PlaneContact terms for the cell at x."""
    kw, h = plane_law(cfg.contact, cell, cfg.compress.w)
    gap, c = cfg.compress.gap, cfg.contact
    lower = Plane([0.0, 0.0, x[:, 2].min() - gap], [0.0, 0.0, 1.0], **kw)
    upper = Plane([0.0, 0.0, x[:, 2].max() + gap], [0.0, 0.0, -1.0], **kw)
    bottom = PlaneContact([cell], lower, c.E_cc, c.nu_cc)
    top = PlaneContact([cell], upper, c.E_cc, c.nu_cc, node=cell.n, zeta=cfg.compress.plate_drag)
    return bottom, top, h


def compress_one(cfg, seed, started, series=None):
    """One orientation: rows (F, gap, strain, A_top, A_bottom, Fz_top, Fz_bottom, steady, t), status,
    message, steps, range h. Fz: the z force of each plate on the cell (nN)."""
    cell = make_cell(cfg)
    xc = cell.rest_positions(seed)
    bottom, top, h = plates_for(cfg, cell, xc)
    x = np.vstack([xc, top.plane.p0[None, :]])
    sim = Simulation.from_config([cell, bottom, top], cfg.solver, wall_start=started)
    cp, R = cfg.compress, cfg.cell.R
    state = State(x, np.zeros_like(x))
    rows, status, message = [], Status.ok, ""
    s = cfg.solver
    quasistatic = s.method == "quasistatic"
    if quasistatic:
        for_equilibria(sim, s)

    def separated(st: State) -> bool:
        z = st.x[:cell.n, 2]
        z_top, z_bot = st.x[cell.n, 2], bottom.plane.p0[2]
        return (top.contact_area() == 0.0 and z_top - z.max() > 2 * h) or \
            (bottom.contact_area() == 0.0 and z.min() - z_bot > 2 * h)

    for F in cp.forces:
        top.load = float(F)
        t_start = state.t
        report = dict(progress=f"compress F = {F:g} nN", started=started,
                      describe=lambda st: f"gap = {st.x[cell.n, 2] - bottom.plane.p0[2]:.4f} µm")
        if quasistatic:                     # held to an equilibrium (F_max < F_tol) or the separation
            outcome, end = hold(sim, state, separated, s.F_tol, s.equilibrium_time, **report)
            steady = outcome != LOST and end.status in (Status.ok, Status.not_reached)
            if outcome == LOST:
                end = replace(end, status=Status.not_reached, message="")
        else:
            def stop(st: State, t_start=t_start):
                if separated(st):
                    return Status.not_reached
                if st.t - t_start >= cp.min_hold and st.step % CHECK_EVERY == 0 \
                        and deformation_speed(st.x, st.v, cell.n) < cp.v_tol:
                    return Status.ok
                return None

            end = run_protocol(sim, state, stop, max_time=min(t_start + cp.hold_time, s.max_time), **report)
            steady = end.status == Status.ok
        state = end.state
        gap = float(state.x[cell.n, 2] - bottom.plane.p0[2])
        rows.append((float(F), gap, (2 * R - gap) / (2 * R), top.contact_area(), bottom.contact_area(),
                     float(top.force[2]), float(bottom.force[2]), steady, state.t))
        print(f"[compress] F = {F:g} nN: Δz = {gap:.4f} µm, ε = {rows[-1][2]:.4f}"
              f"{'' if steady else ' (not steady)'} at t = {state.t:.2f} s", file=sys.stderr, flush=True)
        if series is not None:
            series.write(state.t, state.x[:cell.n], cell.ref.faces, point_data={"velocity": state.v[:cell.n]})
        if not steady:
            status = end.status
            if end.status == Status.not_reached and not end.message:
                message = f"the force F = {F:g} nN separated the cell from a plate (contact lost)"
            else:
                message = end.message or f"F = {F:g} nN: not steady within compress.hold_time = {cp.hold_time:g} s"
            break
    return rows, status, message, state.step, h


def deformation_speed(x, v, n) -> float:
    """Largest speed (µm/s) of the cell's nodes x[:n] after their rigid-body motion (least-squares
    translation and rotation) is removed, or of the plate (node n) along z: a cell that slides or
    rolls along the plates keeps its shape and load; one still being squeezed does not."""
    r = x[:n] - x[:n].mean(axis=0)
    u = v[:n] - v[:n].mean(axis=0)
    inertia = (r * r).sum() * np.eye(3) - r.T @ r
    omega = np.linalg.solve(inertia, np.cross(r, u).sum(axis=0))
    u = u - np.cross(omega, r)
    return float(max(np.sqrt((u**2).sum(axis=1)).max(), abs(v[n, 2])))


def fit_power_law(F, strain) -> tuple[float, float, float]:
    """(n, c, F_0) of F = c·εⁿ + F_0 fitted to the compressive branch (F ≥ 0, ε > 0) by least
    squares (n by a scan and a bounded refinement, c and F_0 linear); F_0 takes the adhesion
    (0 for non-adhesive plates). NaNs with fewer than four such forces."""
    F, e = np.asarray(F, float), np.asarray(strain, float)
    m = (F >= 0) & (e > 0) & np.isfinite(e)
    if m.sum() < 4:
        return float("nan"), float("nan"), float("nan")
    F, e = F[m], e[m]

    def solve(n):
        A = np.column_stack([e**n, np.ones_like(e)])
        coef, *_ = np.linalg.lstsq(A, F, rcond=None)
        return coef, float(((A @ coef - F) ** 2).sum())

    from scipy.optimize import minimize_scalar
    ns = np.linspace(0.5, 6.0, 111)
    n0 = ns[int(np.argmin([solve(n)[1] for n in ns]))]
    n = float(minimize_scalar(lambda n: solve(n)[1], bounds=(max(0.3, n0 - 0.1), n0 + 0.1), method="bounded").x)
    (c, F0), _ = solve(n)
    return n, float(c), float(F0)


def fit_exponent(F, strain) -> float:
    """The exponent n of :func:`fit_power_law` (Fig. S5: the Hertzian 3/2 around F = 0)."""
    return fit_power_law(F, strain)[0]


def fit_indentation_law(F, strain) -> tuple[float, float, float]:
    """(n, c, ε_0) of F = c·(ε − ε_0)ⁿ fitted to the compressive branch (F ≥ 0) by least squares:
    the second reading of Fig. S5's "F ~ δ^{3/2} around F = 0", with the indentation δ = 2R·(ε − ε_0)
    counted from the adhered state at zero load rather than from first touch (ε_0 < the smallest
    strain under a positive force; c linear, (n, ε_0) by Nelder–Mead from a scan). NaNs with fewer
    than four such forces."""
    from scipy.optimize import minimize

    F, e = np.asarray(F, float), np.asarray(strain, float)
    m = (F >= 0) & np.isfinite(e)
    if m.sum() < 4 or not (F[m] > 0).any():
        return float("nan"), float("nan"), float("nan")
    F, e = F[m], e[m]
    top = e[F > 0].min()
    span = e.max() - e.min()

    def residual(p):
        n, e0 = p
        if e0 >= top or n <= 0.1:
            return np.inf
        d = np.clip(e - e0, 0.0, None) ** n
        c = float(d @ F / (d @ d))
        return float(((c * d - F) ** 2).sum())

    starts = [(n, top - f * span) for n in (1.0, 1.5, 2.0, 3.0) for f in (0.05, 0.2, 0.5, 1.0)]
    best = min(starts, key=residual)
    n, e0 = minimize(residual, best, method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-12}).x
    d = np.clip(e - e0, 0.0, None) ** n
    return float(n), float(d @ F / (d @ d)), float(e0)


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    started = time.perf_counter()
    cp = cfg.compress
    base = cfg.mesh.rotation_seed
    frames, status, message, steps, h = [], Status.ok, "", 0, float("nan")
    for k in range(cp.rotations):
        series = None
        if vtk and out is not None:
            from cellshell.io import VTKSeries
            series = VTKSeries(Path(out) / "vtk", f"cell_rot{k}")
        rows, st, msg, n, h = compress_one(cfg, k if base is None else base + k, started, series)
        if series is not None:
            series.close()
        steps += n
        df = pd.DataFrame(rows, columns=["F", "gap", "strain", "A_top", "A_bottom", "Fz_top", "Fz_bottom",
                                       "steady", "t"])
        df.insert(0, "rotation", k)
        frames.append(df)
        if out is not None:                 # keep each finished orientation of a long run
            from cellshell.io import column_units, write_parquet
            part = pd.concat(frames, ignore_index=True)
            write_parquet(part, Path(out) / "equilibria.parquet", column_units("equilibria", part.columns, UNITS),
                          {"experiment": "compress", "table": "equilibria"})
        if st != Status.ok and status == Status.ok:
            status, message = st, f"rotation {k}: {msg}"
    table = pd.concat(frames, ignore_index=True)
    done = table[table.steady]
    g = done.groupby("F")
    forces = [float(f) for f in cp.forces if f in g.groups]
    gap_mean = [float(g.get_group(f).gap.mean()) for f in forces]
    gap_sd = [float(g.get_group(f).gap.std(ddof=1)) if len(g.get_group(f)) > 1 else 0.0 for f in forces]
    strain_mean = [float(g.get_group(f).strain.mean()) for f in forces]
    values = {"forces": forces, "gap_mean": gap_mean, "gap_sd": gap_sd, "strain_mean": strain_mean,
              "exponent": fit_exponent(forces, strain_mean),
              "exponent_indent": fit_indentation_law(forces, strain_mean)[0], "h": h, "steps": steps,
              "wall_s": time.perf_counter() - started}
    return ExperimentResult(status, values, tables={"equilibria": table}, units=UNITS, message=message)
