"""``cellshell run relax``: a randomly perturbed cell relaxes back to its resting sphere.

Protocol: the resting state (see :mod:`cellshell.model`) is perturbed radially node by node,
r_i → r_i·(1 + ε·u_i) with u_i uniform in [−1, 1] and ε = ``relax.perturbation``, then
integrated (S27–S29) until the largest node speed falls below ``relax.v_tol`` (status ok) or
``relax.max_time`` passes (not_reached). Reported: final relative volume error V/V* − 1,
largest deviation of a node's distance from the centroid relative to R, speed, steps, time.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.protocol import run_protocol
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    started = time.perf_counter()
    cell = make_cell(cfg)
    x_rest = cell.rest_positions(cfg.mesh.rotation_seed)
    rng = np.random.default_rng(cfg.relax.seed)
    u = rng.uniform(-1.0, 1.0, size=(cell.n, 1))
    x = x_rest * (1.0 + cfg.relax.perturbation * u)
    sim = Simulation.from_config([cell], cfg.solver, wall_start=started)
    series = None
    if vtk and out is not None:
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", "cell")

    def stop(st: State):
        return Status.ok if st.step > 1 and st.max_speed < cfg.relax.v_tol else None

    end = run_protocol(sim, State(x, np.zeros_like(x)), stop, max_time=min(cfg.relax.max_time, cfg.solver.max_time),
                       vtk=series, vtk_every=cfg.output.vtk_every, faces=cell.ref.faces,
                       point_data=lambda st: {"velocity": st.v}, progress="relax", started=started)
    xf = end.state.x
    r = np.linalg.norm(xf - xf.mean(axis=0), axis=1)
    values = {
        "volume_error": float(cell.volume(xf) / cell.V_star - 1.0),
        "sphericity_error": float(np.abs(r / cfg.cell.R - 1.0).max()),
        "max_speed": end.state.max_speed,
        "steps": end.state.step,
        "sim_time": end.state.t,
        "wall_s": end.wall_s,
    }
    units = {"volume_error": "1", "sphericity_error": "1", "max_speed": "um/s", "steps": "1",
             "sim_time": "s", "wall_s": "s"}
    return ExperimentResult(end.status, values, units=units, message=end.message)
