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
held one; F_tol decides when a hold may end early and where the next one starts. Each hold starts
from the continuation predictor (:func:`predict`): the positions extrapolated linearly in the
load from the two nearest held loads below it.

The relaxation runs with the adaptive step whatever ``solver.adaptive`` says (its error
tolerance ``solver.dx_tol`` stays: at 3× that tolerance a shell between plates met F_tol early,
1–2.5 % short of its equilibrium strain), and with the CG tolerance at most F_tol/10 (for MA an
inexact solve far from the equilibrium: :func:`for_equilibria`). The warm-started PCG leaves a
force imbalance up to F_res at every node (:mod:`cellshell.solver.pcg`), so with Table S1's
F_res = 1 pN the largest node force of an MA cell stalls at 0.3–1.6 pN and never meets F_tol =
0.1 pN; at F_res = 0.01 pN it falls below F_tol within 5 s (docs/validation.md).

Adhesion and spreading phases end on a steady contact, which need not be an equilibrium yet;
quasi-static they go on to one (:class:`Settled`, :func:`phase_stop`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from cellshell.experiments.base import Status
from cellshell.experiments.protocol import ProtocolEnd, run_protocol
from cellshell.solver.integrate import Simulation, State

HELD, LOST, UNDECIDED = "held", "lost", "undecided"


CG_FORCING = 0.1   # CG tolerance relative to the largest node force during a relaxation


def for_equilibria(sim: Simulation, solver, inexact: bool = False) -> Simulation:
    """Set ``sim`` up for equilibrium searches with the ``solver`` config section: adaptive step,
    CG tolerance F_tol/10 or, ``inexact``, max(F_tol, F_max)/10. Inexact only for one body held
    by walls (MA): where bodies move freely against each other (a doublet, a plate, a bead) the
    loose early solves get their relative motion wrong, and a hold can lose a contact it would
    keep (measured: F_s 22 % low, docs/validation.md)."""
    sim.adaptive = True
    sim.F_res = min(sim.F_res, 0.1 * solver.F_tol)
    sim.F_res_rel = CG_FORCING if inexact else 0.0
    return sim


def predict(held: list, load: float, fallback: State) -> State:
    """The continuation predictor: the state of the nearest held load below ``load``, its
    positions moved by the secant of the two nearest held loads below it, x_b + (load − b)/(b − a)
    ·(x_b − x_a). With one held load its state; with none ``fallback``."""
    below = sorted((h for h in held if h.load < load and h.state is not None), key=lambda h: h.load)
    if not below:
        return fallback
    b = below[-1].state
    if len(below) < 2 or below[-2].state.x.shape != b.x.shape:
        return b
    a, la, lb = below[-2].state, below[-2].load, below[-1].load
    return replace(b, x=b.x + (load - lb) / (lb - la) * (b.x - a.x))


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


class Settled:
    """The stop of a quasi-static adhesion or spreading phase: ``steady`` (a
    :class:`cellshell.experiments.adhere.SteadyContact`) still samples every state, but the phase
    ends at an equilibrium (every node force below F_tol nN, once ``steady`` has reported a steady
    contact), or ``max_time`` s (``solver.equilibrium_time``) after that first report, a contact
    that stayed that long counting as settled (the Dugdale traction's flicker can stall F_max
    above F_tol, module docstring)."""

    def __init__(self, steady: Callable[[State], Status | None], F_tol: float, max_time: float):
        self.steady, self.F_tol, self.max_time = steady, F_tol, max_time
        self.since: float | None = None

    def __call__(self, st: State):
        if self.steady(st) == Status.ok and self.since is None:
            self.since = st.t
        if self.since is not None and (st.F_max < self.F_tol or st.t - self.since >= self.max_time):
            return Status.ok
        return None

    def finish(self, end: ProtocolEnd) -> ProtocolEnd:
        """A phase that met its simulated-time cap after its contact was steady has settled."""
        if end.status == Status.not_reached and self.since is not None:
            return replace(end, status=Status.ok, message="")
        return end


def phase_stop(sim: Simulation, steady, solver):
    """The stop of an adhesion or spreading phase for ``solver.method``: ``steady`` itself
    (dynamic) or :class:`Settled` on it, with ``sim`` set up by :func:`for_equilibria`."""
    if solver.method != "quasistatic":
        return steady
    for_equilibria(sim, solver)
    return Settled(steady, solver.F_tol, solver.equilibrium_time)


def phase_end(stop, end: ProtocolEnd) -> ProtocolEnd:
    """The phase's end as :meth:`Settled.finish` reads it (dynamic: unchanged)."""
    return stop.finish(end) if isinstance(stop, Settled) else end


def critical_load(trial: Callable[[float, State], Hold], start: State, step: float, limit: float,
                  rtol: float) -> tuple[Hold | None, Hold | None, list[Hold], Status, str]:
    """Bracket the largest held load: try step, 2·step, … (each from :func:`predict`), then bisect
    until (hi − lo) ≤ rtol·hi. ``trial(load, from_state)`` holds one load; any outcome but
    ``lost`` counts as held.

    Returns (lo, hi, every hold, status, message): lo the largest held load (None if the first
    was lost), hi the smallest lost; status ``ok``, ``not_reached`` (held up to
    ``limit``) or the failure (diverged, timeout) of a hold, which ends the search."""
    holds: list[Hold] = []
    held: list[Hold] = []
    lo: Hold | None = None
    hi: Hold | None = None
    load = step

    def failed(h: Hold) -> bool:
        return h.end.status in (Status.diverged, Status.timeout)

    while hi is None:
        h = trial(load, predict(held, load, start))
        holds.append(h)
        if failed(h):
            return lo, hi, holds, h.end.status, h.end.message
        if h.outcome != LOST:
            lo = h
            held.append(h)
            if load >= limit:
                return lo, hi, holds, Status.not_reached, f"held up to the limit {limit:g}"
            load = min(load + step, limit)
        else:
            hi = h
    while hi.load - (lo.load if lo else 0.0) > rtol * hi.load:
        mid = 0.5 * ((lo.load if lo else 0.0) + hi.load)
        h = trial(mid, predict(held, mid, start))
        holds.append(h)
        if failed(h):
            return lo, hi, holds, h.end.status, h.end.message
        if h.outcome != LOST:
            lo = h
            held.append(h)
        else:
            hi = h
    return lo, hi, holds, Status.ok, ""
