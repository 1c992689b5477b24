"""Quasi-static protocols (``solver.method: quasistatic``): held loads, equilibria, a bracketed
critical load.

The paper's protocols are quasi-static by intent: MA ramps "sufficiently slow with respect to
the viscous relaxation time", DPA pulls at a slow ramp. Here the load is held instead, and each
hold runs the overdamped dynamics (the implicit step with the adaptive Δt, from the previous
load's equilibrium: continuation) until the state is an **equilibrium**: every node force below
``solver.F_tol`` (nN). Only where the relaxation ends matters, not its viscous path, so the
result does not depend on a rate. A hold ends

* ``held``: an equilibrium was reached;
* ``lost``: the protocol's own failure condition (the MA tongue reaches L_p = R_p, the DPA
  contact falls below ``dpa.detach_fraction`` of the adhered one);
* ``undecided``: ``solver.equilibrium_time`` of simulated time passed first, without the
  failure. The load counts as held: the state survived it for a time long against the viscous
  relaxation (1–10 s; default cap 60 s). This is needed because the largest node force of a
  stationary state can stall above F_tol: the Dugdale traction is discontinuous at the range h
  (S5), so a front pair that sits at the edge of the range toggles its traction from step to
  step (measured: a Table S2 doublet held at 5.9 nN, its R_c constant to 1e-5 µm, stalls at
  F_max ≈ 6e-5–1e-4 nN; docs/validation.md). Near a fold the time to fail grows like
  τ/√(distance to the fold), so the cap sets how close to the fold a load can be told apart.

:func:`critical_load` raises the load by a fixed increment until a hold is ``lost``, then
bisects the bracket to a relative width ``solver.load_rtol``. The critical load is the largest
held one; F_tol decides when a hold may end early and where the next one starts.

The relaxation runs with the adaptive step whatever ``solver.adaptive`` says, and with the CG
tolerance at most F_tol/10: the warm-started PCG leaves a force imbalance up to F_res at every
node (:mod:`cellshell.solver.pcg`), so with Table S1's F_res = 1 pN the largest node force of an
MA cell stalls at 0.3–1.6 pN and never meets F_tol = 0.1 pN; at F_res = 0.01 pN it falls below
F_tol within 5 s (docs/validation.md).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from cellshell.experiments.base import Status
from cellshell.experiments.protocol import ProtocolEnd, run_protocol
from cellshell.solver.integrate import Simulation, State

HELD, LOST, UNDECIDED = "held", "lost", "undecided"


def for_equilibria(sim: Simulation, F_tol: float) -> Simulation:
    """Set ``sim`` up for equilibrium searches: adaptive step, CG tolerance ≤ F_tol/10."""
    sim.adaptive = True
    sim.F_res = min(sim.F_res, 0.1 * F_tol)
    return sim


@dataclass
class Hold:
    """One held load: its value, how the hold ended, the final state and the protocol end."""

    load: float
    outcome: str
    state: State
    end: ProtocolEnd


def hold(sim: Simulation, state: State, lost: Callable[[State], bool], F_tol: float, max_time: float,
         **protocol_kw) -> tuple[str, ProtocolEnd]:
    """Relax ``state`` under the load the terms carry until equilibrium (F_max < F_tol nN), until
    ``lost(state)``, or for ``max_time`` s. Returns (outcome, ProtocolEnd); a diverged or timed
    out run has the outcome ``undecided`` and its status in the ProtocolEnd."""
    flag: dict[str, str] = {}

    def stop(st: State):
        if lost(st):
            flag["outcome"] = LOST
            return Status.ok
        if st.F_max < F_tol:
            flag["outcome"] = HELD
            return Status.ok
        return None

    end = run_protocol(sim, state, stop, max_time=state.t + max_time, **protocol_kw)
    return flag.get("outcome", UNDECIDED), end


def critical_load(trial: Callable[[float, State], Hold], start: State, step: float, limit: float,
                  rtol: float) -> tuple[Hold | None, Hold | None, list[Hold], Status, str]:
    """Bracket the largest held load: try step, 2·step, … from the last held state, then bisect
    until (hi − lo) ≤ rtol·hi. ``trial(load, from_state)`` holds one load; any outcome but
    ``lost`` counts as held.

    Returns (lo, hi, every hold, status, message): lo the largest held load (None if the first
    was lost), hi the smallest lost; status ``ok``, ``not_reached`` (held up to
    ``limit``) or the failure (diverged, timeout) of a hold, which ends the search."""
    holds: list[Hold] = []
    lo: Hold | None = None
    hi: Hold | None = None
    state, load = start, step

    def failed(h: Hold) -> bool:
        return h.end.status in (Status.diverged, Status.timeout)

    while hi is None:
        h = trial(load, state)
        holds.append(h)
        if failed(h):
            return lo, hi, holds, h.end.status, h.end.message
        if h.outcome != LOST:
            lo, state = h, h.state
            if load >= limit:
                return lo, hi, holds, Status.not_reached, f"held up to the limit {limit:g}"
            load = min(load + step, limit)
        else:
            hi = h
    while hi.load - (lo.load if lo else 0.0) > rtol * hi.load:
        mid = 0.5 * ((lo.load if lo else 0.0) + hi.load)
        h = trial(mid, lo.state if lo else start)
        holds.append(h)
        if failed(h):
            return lo, hi, holds, h.end.status, h.end.message
        if h.outcome != LOST:
            lo = h
        else:
            hi = h
    return lo, hi, holds, Status.ok, ""
