"""``cellshell run adhere``: two cells placed within h0 adhere until the contact is steady.

Set-up: both cells in their resting state (independent random rotations when
``mesh.rotation_seed`` is set: seed and seed + 1), centres on the x axis at ±(R + gap/2), so
their surfaces are ``adhere.gap`` < h0 apart (Supporting Material DPA step 1, footnote 3).
Steady contact: every 0.1 s the contact area A_c (mean of the two cells' sums of nodal contact
areas) is sampled; the contact is steady once t ≥ ``adhere.min_time`` and the relative change
over the last ``adhere.window`` seconds, |ΔA_c|/(A_c·Δt), is below ``adhere.steady_rate`` (1/s).
With ``solver.method: quasistatic`` the phase goes on from there to the equilibrium contact
(:class:`cellshell.experiments.quasistatic.Settled`).
A doublet that has not settled by ``adhere.max_time`` ends ``not_reached``; one that never
touches has A_c = 0 and ends ``not_reached`` too. Reported: A_c (µm²), R_c = √(A_c/π) (µm),
both cells' areas, the largest node force F_max (nN) at the end, steps, wall time, the range h
(µm) of the contact law, and the apparent contact of the free surfaces: R_c_app (µm) and the contact angle theta_app (degrees), where
spheres fitted to each cell's nodes further than 2h from the contact plane cut it
(:func:`cellshell.experiments.measure.apparent_contact`; the truncated-sphere limit describes
these). The contact region of R_c is that of the contact model (``contact.model``): for the
local law the region where the gap is below h/2 (:mod:`cellshell.contact.local_law`). How R_c compares with the liquid (Young–Dupré) limit and
converges with the mesh, and why the sphere model's front stops on mesh rings, is in
``docs/validation.md`` (Contact).
"""

from __future__ import annotations

from collections import deque
import time
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell.contact.term import CellCellContact
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.measure import apparent_contact
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import phase_end, phase_stop
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State

UNITS = {"A_c": "um^2", "A_c_A": "um^2", "A_c_B": "um^2", "R_c": "um", "R_c_app": "um", "theta_app": "deg", "h": "um",
         "F_max": "nN", "steps": "1", "wall_s": "s", "sim_time": "s", "t": "s"}
SAMPLE_EVERY = 0.1   # s


def setup_doublet(cfg):
    """Two cells, their contact term and initial positions (centres at ±(R + gap/2) on x)."""
    a = make_cell(cfg, offset=0)
    b = make_cell(cfg, offset=a.n)
    R, gap = cfg.cell.R, cfg.adhere.gap
    seed = cfg.mesh.rotation_seed
    xa = a.rest_positions(seed, center=(-(R + gap / 2), 0.0, 0.0))
    xb = b.rest_positions(None if seed is None else seed + 1, center=(R + gap / 2, 0.0, 0.0))
    contact = CellCellContact.from_config([a, b], cfg.contact)
    return a, b, contact, np.vstack([xa, xb])


def doublet_terms(cfg, a, b, contact) -> list:
    """The doublet's force terms: both cells, their contact and, with ``contact.gamma_cc`` set,
    the interfacial tension of the contact region (:mod:`cellshell.mechanics.interfacial`)."""
    terms = [a, b, contact]
    g_cc = cfg.contact.gamma_cc
    if g_cc is not None and g_cc != cfg.cell.gamma:
        from cellshell.mechanics.interfacial import InterfacialTension
        terms.append(InterfacialTension(np.concatenate([a.faces, b.faces]), contact, cfg.cell.gamma, g_cc))
    return terms


class SteadyContact:
    """Stop condition: contact area steady (see module docstring). ``areas()`` returns the
    contact areas (µm²) whose mean is watched: both cells of a doublet, or one cell on a plane."""

    def __init__(self, areas, min_time, rate, window):
        self.areas = areas
        self.min_time, self.rate, self.window = min_time, rate, window
        self.samples: deque = deque()
        self.rows: list = []
        self.next_t = 0.0

    def describe(self, st: State) -> str:
        """Progress text: the last sampled contact radius."""
        A = self.samples[-1][1] if self.samples else 0.0
        return f"R_c = {np.sqrt(A / np.pi):.3f} µm"

    def area(self) -> tuple[float, ...]:
        return tuple(self.areas())

    def __call__(self, st: State):
        if st.t + 1e-12 < self.next_t:
            return None
        self.next_t = st.t + SAMPLE_EVERY
        areas = self.area()
        A = sum(areas) / len(areas)
        self.rows.append((st.t, *areas))
        self.samples.append((st.t, A))
        while self.samples and self.samples[0][0] < st.t - self.window - 1e-9:
            self.samples.popleft()
        t0, A0 = self.samples[0]
        if st.t >= self.min_time and A > 0 and st.t - t0 > 0.9 * self.window:
            if abs(A - A0) / (A * (st.t - t0)) < self.rate:
                return Status.ok
        return None


def adhere(cfg, out: Path | None = None, vtk: bool = False, name: str = "doublet"):
    """Run the adhesion phase; returns (cells, contact, ProtocolEnd, SteadyContact)."""
    started = time.perf_counter()
    a, b, contact, x = setup_doublet(cfg)
    sim = Simulation.from_config(doublet_terms(cfg, a, b, contact), cfg.solver, wall_start=started)
    steady = SteadyContact(lambda: (contact.contact_area(a), contact.contact_area(b)), cfg.adhere.min_time,
                           cfg.adhere.steady_rate, cfg.adhere.window)
    series = None
    if vtk and out is not None:
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", name)
    faces = np.concatenate([a.ref.faces, b.ref.faces + a.n])
    body = np.repeat([0, 1], [a.n, b.n])
    stop = phase_stop(sim, steady, cfg.solver)    # quasi-static: on to the equilibrium contact
    end = run_protocol(sim, State(x, np.zeros_like(x)), stop,
                       max_time=min(cfg.adhere.max_time, cfg.solver.max_time), vtk=series,
                       vtk_every=cfg.output.vtk_every, faces=faces,
                       point_data=lambda st: {"velocity": st.v, "contact_area": contact.node_area, "cell_id": body},
                       progress="adhere", describe=steady.describe, started=started)
    end = phase_end(stop, end)
    return (a, b), contact, end, steady


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    (a, b), contact, end, steady = adhere(cfg, out, vtk)
    A_a, A_b = steady.area()
    A = 0.5 * (A_a + A_b)
    status, message = end.status, end.message
    if status == Status.ok and A <= 0:
        status, message = Status.not_reached, "the cells never touched"
    values = {"A_c": A, "A_c_A": A_a, "A_c_B": A_b, "R_c": float(np.sqrt(A / np.pi)),
              "R_c_app": float("nan"), "theta_app": float("nan"), "h": contact.h, "F_max": end.state.F_max,
              "steps": end.state.step, "sim_time": end.state.t, "wall_s": end.wall_s}
    if A > 0 and np.all(np.isfinite(end.state.x)):
        try:
            app = apparent_contact(end.state.x[:a.n], end.state.x[a.n:], 2.0 * contact.h)
            values["R_c_app"], values["theta_app"] = app["R_c"], float(np.degrees(app["theta"]))
        except ValueError:                  # too few free nodes to fit: left NaN
            pass
    history = pd.DataFrame(steady.rows, columns=["t", "A_c_A", "A_c_B"])
    return ExperimentResult(status, values, tables={"history": history}, units=UNITS, message=message)
