"""``cellshell run ma``: micropipette aspiration and the critical pressure P_c (Table S1).

Set-up: the cell's resting state (cellshell.model) is placed on the pipette axis (+z) with its
surface ``ma.gap`` from the tip torus: centre at z_c = z_m − √((R + R_r + gap)² − (R_p + R_r)²).
Protocol (Supporting Material, MA): ΔP ramps from 0 at dΔP/dt = ``ma.rate``; the aspirated
length L_p is the tongue tip's distance past the mouth plane z_m (the torus' centre plane,
where S30 starts to act); when L_p reaches R_p (the tongue is a hemisphere) the pressure is
recorded as P_c, linearly interpolated between the two steps that bracket L_p = R_p. With
``ma.L_p_from: front`` L_p is measured from the pipette's front z_m − R_r instead (the tip face
the cell meets; the paper does not say which, and the choice moves P_c by about 14 % for the
Table 1 cell). If ΔP
passes ``ma.P_max`` first, the status is ``not_reached``. The L_p(ΔP) curve is recorded every
``ma.record_every``.

Quasi-static ramp. The cortex shape relaxes with τ ~ t_c·η_c/(√3·γ) … t_c·η_c·ℓ²/k_b, of order a
second for Table S1 (η_c = 0.5 kPa·s), so at the paper's 25 Pa/s the tongue lags the pressure
by rate·τ ≈ 20–35 Pa (measured: halving the rate lowers P_c by ~5%). Once L_p passes
``ma.slow_fraction``·R_p the ramp therefore continues at ``ma.slow_factor``·rate, which makes
P_c quasi-static (halving ``ma.rate`` then changes it by < 2%) at a modest cost in steps.
``ma.slow_factor = 1`` recovers the paper's single ramp.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pandas as pd

from cellshell.contact.pipette import Pipette
from cellshell.experiments.base import ExperimentResult, Status
from cellshell.experiments.protocol import run_protocol
from cellshell.experiments.quasistatic import LOST, Hold, critical_load, for_equilibria, hold
from cellshell.model import make_cell
from cellshell.solver.integrate import Simulation, State

UNITS = {"P_c": "kPa", "L_p": "um", "steps": "1", "wall_s": "s", "sim_time": "s", "volume_error": "1",
         "t": "s", "dP": "kPa", "R_p": "um"}


def setup(cfg):
    """Cell, pipette and the initial positions for an MA run."""
    cell = make_cell(cfg)
    ma, R = cfg.ma, cfg.cell.R
    z_m = 0.0
    z_c = z_m - math.sqrt((R + ma.R_r + ma.gap) ** 2 - (ma.R_p + ma.R_r) ** 2)
    x = np.array(cell.rest_positions(cfg.mesh.rotation_seed, center=(0.0, 0.0, z_c)))
    pip = Pipette(R_p=ma.R_p, R_r=ma.R_r, z_m=z_m, k_p=ma.k_p, lambda_n_p=ma.lambda_n_p,
                  lambda_t_p=ma.lambda_t_p, cell=cell,
                  R_o=ma.R_o or 0.0)
    return cell, pip, x


def run(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    if cfg.solver.method == "quasistatic":
        return run_quasistatic(cfg, out, vtk)
    return run_dynamic(cfg, out, vtk)


def run_dynamic(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    """The paper's protocol: ΔP ramped in time, P_c where L_p crosses R_p."""
    started = time.perf_counter()
    cell, pip, x = setup(cfg)
    sim = Simulation.from_config([cell, pip], cfg.solver, wall_start=started)
    ma = cfg.ma
    R_p = ma.R_p
    rows: list[tuple[float, float, float, float]] = []   # (t, ΔP, L_p, V/V* − 1) every record_every
    last = {"t": -np.inf, "L_p": pip.aspirated_length(x, ma.L_p_from), "dP": 0.0}   # last row time; last step's L_p, ΔP
    event: dict[str, float] = {}

    def observe(st: State) -> None:
        if st.t - last["t"] >= ma.record_every - 1e-12:
            rows.append((st.t, pip.dP, pip.aspirated_length(st.x, ma.L_p_from), cell.volume(st.x) / cell.V_star - 1.0))
            last["t"] = st.t

    def tongue_reached_R_p(st: State):
        """Stop: L_p ≥ R_p (P_c interpolated between the two steps that bracket it), or ΔP past
        P_max. Reads the pressure that acted during the step; changes no load."""
        L = pip.aspirated_length(st.x, ma.L_p_from)
        dP = pip.dP
        if L >= R_p:
            L0, P0 = last["L_p"], last["dP"]
            event["P_c"] = P0 + (dP - P0) * (R_p - L0) / (L - L0) if L > L0 else dP
            event["L_p"] = L
            return Status.ok
        last["L_p"], last["dP"] = L, dP
        return Status.not_reached if dP > ma.P_max else None

    def ramp(st: State) -> None:
        """Control: ΔP grows by rate × the step taken (ΔP = rate·t), slowed by slow_factor once
        L_p ≥ slow_fraction·R_p."""
        rate = ma.rate * (ma.slow_factor if last["L_p"] >= ma.slow_fraction * R_p else 1.0)
        pip.dP += rate * st.dt

    series = None
    if vtk and out is not None:
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", "cell")
    max_time = min(cfg.solver.max_time, ma.P_max / (ma.rate * ma.slow_factor) * 1.05 + 1.0)
    end = run_protocol(sim, State(x, np.zeros_like(x)), tongue_reached_R_p, control=ramp, max_time=max_time,
                       observe=observe,
                       vtk=series, vtk_every=cfg.output.vtk_every, faces=cell.ref.faces,
                       point_data=lambda st: {"velocity": st.v}, progress="ma", started=started)
    st = end.state
    rows.append((st.t, pip.dP, pip.aspirated_length(st.x, ma.L_p_from), cell.volume(st.x) / cell.V_star - 1.0))
    curve = pd.DataFrame(rows, columns=["t", "dP", "L_p", "volume_error"])
    message = end.message
    if end.status == Status.not_reached and not message:
        message = f"L_p = {pip.aspirated_length(st.x, ma.L_p_from):.3g} µm < R_p = {R_p:g} µm at ΔP_max = {cfg.ma.P_max:g} kPa"
    values = {
        "P_c": event.get("P_c", float("nan")),
        "L_p": pip.aspirated_length(st.x, ma.L_p_from),
        "R_p": R_p,
        "steps": st.step,
        "sim_time": st.t,
        "volume_error": float(cell.volume(st.x) / cell.V_star - 1.0),
        "wall_s": end.wall_s,
    }
    return ExperimentResult(end.status, values, tables={"curve": curve}, units=UNITS, message=message)


def run_quasistatic(cfg, out: Path | None = None, vtk: bool = False) -> ExperimentResult:
    """P_c as the bracketed critical pressure (:mod:`cellshell.experiments.quasistatic`).

    ΔP is raised by ``ma.dP_step`` from the last equilibrium until the tongue reaches L_p = R_p
    in a hold, then bisected; P_c is the bracket's midpoint. The lowest pressure that reached
    R_p is held once more without that stop: if the tongue stays below 2R_p for
    ``solver.equilibrium_time`` the crossing is elastic, ``fold = 0``; if it flows on, the branch
    of equilibria ends in a fold (the liquid-like instability), ``fold = 1``. The L_p(ΔP) holds
    are the ``curve`` table."""
    started = time.perf_counter()
    cell, pip, x = setup(cfg)
    s, ma = cfg.solver, cfg.ma
    sim = for_equilibria(Simulation.from_config([cell, pip], s, wall_start=started), s, inexact=True)
    R_p = ma.R_p
    L_p = lambda st: pip.aspirated_length(st.x, ma.L_p_from)

    rows = []                                 # one per hold: ΔP, L_p, V/V* − 1, outcome, time, steps
    series = None
    if vtk and out is not None:               # one frame per hold, its time the hold's index
        from cellshell.io import VTKSeries
        series = VTKSeries(Path(out) / "vtk", "cell")

    def trial(dP: float, st: State, lost_at: float = R_p) -> Hold:
        pip.dP = dP
        outcome, end = hold(sim, st, lambda q: L_p(q) >= lost_at, s.F_tol, s.equilibrium_time,
                            progress=f"ma ΔP={dP * 1e3:.1f} Pa", started=started)
        q = end.state
        rows.append((dP, L_p(q), cell.volume(q.x) / cell.V_star - 1.0, outcome, q.t - st.t, q.step - st.step))
        if series is not None:
            series.write(float(len(rows)), q.x, cell.ref.faces, point_data={"velocity": q.v})
        return Hold(dP, outcome, q, end)

    start = State(x, np.zeros_like(x))
    lo, hi, holds, status, message = critical_load(trial, start, ma.dP_step, ma.P_max, s.load_rtol)
    fold = float("nan")
    bracketed = status == Status.ok
    if bracketed:
        again = trial(hi.load, lo.state if lo else start, lost_at=2.0 * R_p)
        holds.append(again)
        fold = 1.0 if again.outcome == LOST else 0.0
        if again.end.status in (Status.diverged, Status.timeout):     # the fold test itself failed
            fold, status, message = float("nan"), again.end.status, again.end.message
    if series is not None:
        series.close()
    curve = pd.DataFrame(rows, columns=["dP", "L_p", "volume_error", "outcome", "hold_time", "steps"])
    last = holds[-1].state if holds else start
    P_c = 0.5 * ((lo.load if lo else 0.0) + hi.load) if bracketed else float("nan")
    values = {"P_c": P_c, "P_c_lo": lo.load if lo else 0.0, "P_c_hi": hi.load if hi else float("nan"),
              "fold": fold, "holds": len(holds), "L_p": L_p(lo.state) if lo else 0.0, "R_p": R_p,
              "steps": int(curve["steps"].sum()), "sim_time": float(curve["hold_time"].sum()),
              "volume_error": float(cell.volume(last.x) / cell.V_star - 1.0),
              "wall_s": time.perf_counter() - started}
    units = {**UNITS, "P_c_lo": "kPa", "P_c_hi": "kPa", "fold": "1", "holds": "1", "hold_time": "s"}
    if status == Status.not_reached:
        message = f"an equilibrium with L_p < R_p at every ΔP up to ΔP_max = {ma.P_max:g} kPa"
    return ExperimentResult(status, values, tables={"curve": curve}, units=units, message=message)


def warmup() -> None:
    """Compile (or load from numba's on-disk cache) every kernel an MA run uses."""
    from cellshell.config import load_config
    cfg = load_config(None, ["mesh.vertices=642", "solver.max_time=0.003", "ma.P_max=0.001"])
    run(cfg)
