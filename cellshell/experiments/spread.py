"""``cellshell run spread``: a cell spreads on an adhesive rigid plane until its contact is steady
(Figs. S6–S8).

Set-up: the cell's resting state (orientation ``mesh.rotation_seed``) ``spread.gap`` above the
plane z = 0 (normal +z). The plane carries the contact law of the ``contact`` section (``model``,
E_cc, ν_cc, h0, friction; a rigid plane: Ê = E_cc/(1 − ν_cc²), S2) with the cell–plane adhesion
``spread.w`` (:class:`cellshell.contact.term.PlaneContact`). Steady contact as for ``adhere``: the
contact area A_c is sampled every 0.1 s and counts as steady once its relative change over
``spread.window`` s is below ``spread.steady_rate`` per s (after ``spread.min_time``).

Reported: A_c (µm²) and R_c = √(A_c/π) (µm) of the law's contact region; the apparent contact of
the free surface (:func:`cellshell.experiments.measure.apparent_contact_plane`: R_c_app µm,
theta_app degrees); the flatness r_max/R of Fig. S6 (r_max: the largest radius of curvature of a
triangle touching the plane, 1/κ of its encompassing sphere; ``inf`` for a flat one, capped at
``FLAT_CAP``·R); the volume change ΔV/V* and the ratio of the hydrostatic energy ½K·ΔV²/V* to the
adhesion energy w·A_c of Fig. S7; steps and wall time. Ideal vesicles (γ = 0, no area or volume
change) flatten only for R²w/(2κ) > 1 (Seifert & Lipowsky 1990), κ = (√3/2)·k_b for the model's
hinges (:func:`cellshell.theory.hinge_bending_modulus`).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell.contact import Plane, triangle_curvature
from cellshell.contact.term import PlaneContact, plane_law
from cellshell.experiments.adhere import SteadyContact
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.measure import apparent_contact_plane
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import phase_end, phase_stop
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State

UNITS = {"A_c": "um^2", "R_c": "um", "R_c_app": "um", "theta_app": "deg", "flatness": "1", "volume_change": "1",
         "energy_ratio": "1", "h": "um", "steps": "1", "sim_time": "s", "wall_s": "s", "t": "s"}
FLAT_CAP = 100.0     # r_max/R reported for a triangle flatter than this (κ ≤ 1/(FLAT_CAP·R))


def flatness(x, faces, node_area, R) -> float:
    """r_max/R: the largest radius of curvature (1/κ, κ of the encompassing sphere) among the
    triangles with a node in contact (node_area > 0), capped at FLAT_CAP; 1.0 without contact."""
    touching = np.flatnonzero((node_area[faces] > 0).any(axis=1))
    if len(touching) == 0:
        return 1.0
    kappa = triangle_curvature(x, faces, only=touching)[touching]
    k_min = float(np.nanmin(kappa))
    return FLAT_CAP if k_min <= 1.0 / (FLAT_CAP * R) else min(1.0 / (k_min * R), FLAT_CAP)


def spread_phase(cfg, cell, x, plane: Plane, steady_cfg, started, series=None,
                 progress: str = "spread"):
    """Spread ``cell`` from x on the rigid ``plane`` until its contact area is steady
    (``steady_cfg``: min_time, steady_rate, window, max_time of a ``spread`` or ``tweezers``
    section) or, with ``solver.method: quasistatic``, on to the equilibrium contact
    (:class:`cellshell.experiments.quasistatic.Settled`). Returns (PlaneContact term, ProtocolEnd,
    SteadyContact)."""
    pc = PlaneContact([cell], plane, cfg.contact.E_cc, cfg.contact.nu_cc)
    sim = Simulation.from_config([cell, pc], cfg.solver, wall_start=started)
    steady = SteadyContact(lambda: (pc.contact_area(),), steady_cfg.min_time, steady_cfg.steady_rate,
                           steady_cfg.window)
    stop = phase_stop(sim, steady, cfg.solver)    # quasi-static: on to the equilibrium contact
    end = run_protocol(sim, State(x, np.zeros_like(x)), stop,
                       max_time=min(steady_cfg.max_time, cfg.solver.max_time), vtk=series,
                       vtk_every=cfg.output.vtk_every, faces=cell.ref.faces,
                       point_data=lambda st: {"velocity": st.v, "contact_area": pc.node_area},
                       progress=progress, describe=steady.describe, started=started)
    end = phase_end(stop, end)
    return pc, end, steady


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    started = time.perf_counter()
    sp, R = cfg.spread, cfg.cell.R
    cell = make_cell(cfg)
    x = cell.rest_positions(cfg.mesh.rotation_seed)
    x = x - [0.0, 0.0, x[:, 2].min() - sp.gap]
    kw, h = plane_law(cfg.contact, cell, sp.w)
    series = None
    if vtk and out is not None:
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", "cell")
    plane, end, steady = spread_phase(cfg, cell, x, Plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], **kw), sp, started,
                                      series)
    xf = end.state.x
    A = plane.contact_area()
    status, message = end.status, end.message
    if status == Status.ok and A <= 0:
        status, message = Status.not_reached, "the cell never touched the plane"
    dV = cell.volume(xf) / cell.V_star - 1.0
    K = cfg.cell.K
    values = {"A_c": A, "R_c": float(np.sqrt(A / np.pi)), "R_c_app": float("nan"), "theta_app": float("nan"),
              "flatness": flatness(xf, cell.faces, plane.node_area, R), "volume_change": float(dV),
              "energy_ratio": float(0.5 * K * dV**2 * cell.V_star / (sp.w * A)) if sp.w * A > 0 else float("nan"),
              "h": h, "steps": end.state.step, "sim_time": end.state.t, "wall_s": end.wall_s}
    if A > 0 and np.all(np.isfinite(xf)):
        try:
            app = apparent_contact_plane(xf, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0 * h)
            values["R_c_app"], values["theta_app"] = app["R_c"], float(np.degrees(app["theta"]))
        except ValueError:
            pass
    history = pd.DataFrame(steady.rows, columns=["t", "A_c"])
    return ExperimentResult(status, values, tables={"history": history}, units=UNITS, message=message)
