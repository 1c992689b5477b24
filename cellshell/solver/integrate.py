"""Overdamped time integration: forces F(x), friction Λ(x), PCG for v, Euler steps (S27–S29).

An experiment builds a :class:`Simulation` from force terms and steps a :class:`State`
(``state = sim.step(state)``). A term is any object with ``add(x, F, fb, t)`` that adds its
forces (nN) into F (N,3) and its friction blocks into the :class:`FrictionBuilder` fb.
Divergence (non-finite values, a node faster than ``v_max``, a friction matrix found not
positive definite, a period-2 oscillation) raises :class:`Diverged`, which experiments turn
into ``status = diverged``.

Period-2 oscillation. Forward Euler on F(x) is stable only while Δt·k/ζ < 2 for every mode (k
its stiffness, ζ its friction). Beyond that a mode flips sign every step and grows until a
nonlinearity bounds it: a limit cycle that ``v_max`` does not catch. Measured: a Table 1
doublet at w = 0.1 nN/µm (2562 vertices, Table S3's Δt = 1 ms) starts at t = 4.78 s a
relative rigid-body bounce of the two cells (mean velocity of each cell along the axis
alternating in sign, growing ×1.08 per step to 11–14 µm/s, active pairs 300 ↔ 248), while
the contact itself barely moves; at Δt = 0.5 ms it stays below 0.02 µm/s to 7 s. An
overdamped system never does this, so :class:`Simulation` raises :class:`Diverged` once the
velocity field has reversed (v·v_prev < −½|v||v_prev|) for ``CHATTER_STEPS`` consecutive
steps.

Linearly implicit step (``scheme = "implicit"``). One Newton step of backward Euler from x:
(Λ + Δt·H)·v = F(x), x ← x + Δt·v, with H the positive semi-definite part of the Hessian that
the terms supply (:class:`FrictionBuilder`, h = Δt): the volume term's rank-one K/V*·∇V∇Vᵀ (S18)
and the pipette wall's k_p·A_i·n̂n̂ᵀ (S31). The stiffest mode of a lone cell is its volume mode,
rate K/V*·∇Vᵀ Λ⁻¹ ∇V: 1.3·10³ s⁻¹ for Table S1 (explicit limit Δt < 1.5 ms) and 3·10³ s⁻¹ for a
nearly liquid cortex (E_c = 0.05 kPa, t_c = 0.1 µm, γ = 0.9 nN/µm: limit 0.65 ms, below Table
S1's 0.75 ms); without it the fastest mode of the Table S1 range is slower than 120 s⁻¹
(docs/validation.md, "Stiff modes"). A mode treated implicitly decays for every Δt, so the
step is then limited by accuracy up to Δt ≈ 2/120 s.

Adaptive step (``adaptive``). The local error of the step that led to x_n is estimated by its
difference from the trapezoidal step, e_n = ½·Δt_{n−1}·max_i |v_n,i − v_{n−1,i}| (µm), and the
next step is Δt_{n+1} = Δt_n·clip(0.9·√(dx_tol/e_n), ½, 2), kept within [dt_min, dt_max]
(error-per-step control without rejection: the implicit step stays stable when an estimate
comes late, and a protocol's load follows the step actually taken, ``State.dt``). The error
estimate does not see instability near an equilibrium: there a mode beyond its explicit limit
(Δt·k/ζ > 2; Δt_max = 50 ms is above 2/120 s) flips sign at an amplitude far below dx_tol, and
quasi-static MA points ended as period-2 "divergences" at 0.001 µm/s. So an adaptive step that
reverses the velocity field for ``BACKOFF_STEPS`` steps in a row halves Δt and caps it there;
the cap grows by ``CAP_GROWTH`` per step. Only a reversal streak at dt_min is a divergence.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from cellshell._numba import njit
from cellshell.solver.friction import FrictionBuilder, FrictionMatrix
from cellshell.solver.pcg import pcg


CHATTER_STEPS = 50   # consecutive velocity reversals that count as a period-2 oscillation
WARM_SECANT = 0.5    # the PCG starts from the last velocity plus this fraction of its secant
BACKOFF_STEPS = 5    # adaptive: consecutive reversals that halve and cap the step
CAP_GROWTH = 1.01    # adaptive: growth per step of the step's stability cap


def secant_guess(v, v_prev, dt, dt_prev):
    """v + WARM_SECANT·(dt/dt_prev)·(v − v_prev) (µm/s): the PCG's first guess for the step after
    velocities v_prev and v taken dt_prev and dt (s) apart; v itself when dt_prev ≤ 0."""
    if dt_prev <= 0.0:
        return v
    return v + (WARM_SECANT * dt / dt_prev) * (v - v_prev)


@njit
def _dot_norms(a, b):
    """(a·b, a·a, b·b) of two (N, 3) arrays, in one pass. Not np.vdot / np.linalg.norm: those go
    through a multithreaded BLAS, whose spinning threads cost 8–23 ms per step on a loaded
    2-core machine (more than the step itself)."""
    ab = aa = bb = 0.0
    for i in range(a.shape[0]):
        for d in range(3):
            ab += a[i, d] * b[i, d]
            aa += a[i, d] * a[i, d]
            bb += b[i, d] * b[i, d]
    return ab, aa, bb


@njit
def _max_norm2(a):
    """(max_i |a_i|², all finite) of an (N, 3) array in one pass: the step's checks, without
    numpy's temporaries."""
    m = 0.0
    finite = True
    for i in range(a.shape[0]):
        s = a[i, 0] * a[i, 0] + a[i, 1] * a[i, 1] + a[i, 2] * a[i, 2]
        if not np.isfinite(s):
            finite = False
        elif s > m:
            m = s
    return m, finite


class Diverged(RuntimeError):
    """The simulation produced non-finite values or runaway speeds."""


class WallTimeout(RuntimeError):
    """The wall-clock limit (solver.wall_timeout) was reached."""


class Term(Protocol):
    def add(self, x: np.ndarray, F: np.ndarray, fb: FrictionBuilder, t: float) -> None: ...


@dataclass(frozen=True)
class State:
    """Positions x (N,3) µm, last velocities v (N,3) µm/s, time t s, step count, the size dt
    (s) of the step that led here (0 for an initial state) and F_max nN, the largest node force
    |F_i| at the positions that step started from (the equilibrium test of the quasi-static
    protocols)."""

    x: np.ndarray
    v: np.ndarray
    t: float = 0.0
    step: int = 0
    dt: float = 0.0
    cg_iters: int = 0
    residual: float = 0.0
    F_max: float = float("inf")

    @property
    def max_speed(self) -> float:
        return float(np.sqrt((self.v**2).sum(axis=1)).max()) if len(self.v) else 0.0


@dataclass
class Simulation:
    """Force terms + solver settings. dt s (the next step's size), scheme "explicit" |
    "implicit", F_res nN (the CG tolerance; with F_res_rel > 0 it is max(F_res, F_res_rel·F_max) in
    each step, F_max the largest node force: loose while far from an equilibrium), v_max µm/s, wall_timeout s (or None), counted from ``wall_start`` (a
    ``time.perf_counter()`` value; default: construction), so that the phases of one run can
    share one budget; adaptive with dx_tol µm and dt_min, dt_max s. ``error`` µm: the last
    local-error estimate (adaptive only)."""

    terms: list
    dt: float
    scheme: str = "implicit"
    adaptive: bool = False
    dx_tol: float = 1e-4
    dt_min: float = 1e-5
    dt_max: float = 0.05
    F_res: float = 5e-3
    F_res_rel: float = 0.0
    max_cg_iter: int = 2000
    v_max: float = 1e3
    wall_timeout: float | None = None
    wall_start: float = field(default_factory=time.perf_counter, repr=False)
    timings: dict = field(default_factory=lambda: {"forces": 0.0, "pcg": 0.0}, repr=False)
    reversals: int = field(default=0, repr=False)
    error: float = field(default=0.0, repr=False)
    dt_cap: float = field(default=float("inf"), repr=False)
    _last: tuple | None = field(default=None, repr=False)   # (v returned, the v before it, its step)

    def friction_builder(self, n_nodes: int) -> FrictionBuilder:
        """An empty builder for this step: Δt, and whether the cell terms are implicit."""
        return FrictionBuilder(n_nodes, dt=self.dt, implicit=self.scheme == "implicit")

    def forces_and_friction(self, x: np.ndarray, t: float) -> tuple[np.ndarray, FrictionMatrix]:
        F = np.zeros_like(x)
        fb = self.friction_builder(len(x))
        for term in self.terms:
            term.add(x, F, fb, t)
        return F, fb.build()

    def velocities(self, state: State) -> tuple[np.ndarray, int, float, float, float]:
        """v (N,3) µm/s, CG iterations, CG residual nN, the largest node force nN at ``state`` and
        the largest node speed µm/s."""
        t0 = time.perf_counter()
        F, L = self.forces_and_friction(state.x, state.t)
        t1 = time.perf_counter()
        F2, finite = _max_norm2(F)
        if not finite:
            raise Diverged(f"non-finite force at t = {state.t:.4g} s")
        F_max = float(np.sqrt(F2))
        v, it, res = pcg(L, F, self.warm_start(state), max(self.F_res, self.F_res_rel * F_max), self.max_cg_iter)
        self._last = (v, state.v, state.dt)
        self.timings["forces"] += t1 - t0
        self.timings["pcg"] += time.perf_counter() - t1
        v2, finite = _max_norm2(v)
        if not np.isfinite(res) or not finite:
            raise Diverged(f"conjugate gradient failed (friction matrix not positive definite?) at t = {state.t:.4g} s")
        return v, it, res, F_max, float(np.sqrt(v2))

    def warm_start(self, state: State) -> np.ndarray:
        """The PCG's first guess at ``state`` (µm/s): its last velocity v_n, plus WARM_SECANT of the
        secant v_n − v_{n−1} scaled to the step, when this simulation solved both (the velocity
        of an overdamped system changes smoothly: 25–35 % fewer CG iterations, docs/validation.md).
        The tolerance, not the guess, sets the solution; a guess the CG accepts as it is (the
        warm start's dead band, :mod:`cellshell.solver.pcg`) adds WARM_SECANT × the last change,
        a geometric series that stays bounded because WARM_SECANT < 1."""
        last = self._last
        if last is None or last[0] is not state.v or last[1].shape != state.v.shape:
            return state.v
        return secant_guess(state.v, last[1], state.dt, last[2])

    def step(self, state: State) -> State:
        """One step x(t + Δt) = x(t) + Δt·v: forward Euler (S29) with Λ·v = F(x), or linearly
        implicit with (Λ + Δt·H)·v = F(x) (``scheme = "implicit"``; H below)."""
        if self.wall_timeout is not None and time.perf_counter() - self.wall_start > self.wall_timeout:
            raise WallTimeout(f"wall-clock limit of {self.wall_timeout:g} s reached at t = {state.t:.4g} s")
        v, it, res, F_max, vmax = self.velocities(state)
        if vmax > self.v_max:
            raise Diverged(f"node speed {vmax:.3g} µm/s exceeds v_max = {self.v_max:g} µm/s at t = {state.t:.4g} s")
        self._check_reversal(v, state, vmax)
        dt = self.dt
        if self.adaptive:
            self._adapt(v, state)
        return replace(state, x=state.x + dt * v, v=v, t=state.t + dt, step=state.step + 1, dt=dt,
                       cg_iters=it, residual=res, F_max=F_max)

    def _adapt(self, v: np.ndarray, state: State) -> None:
        """Choose the next step from the local error of the step that led to ``state``."""
        if state.dt <= 0.0 or state.v.shape != v.shape:
            return
        self.error = err = 0.5 * state.dt * float(np.sqrt(_max_norm2(v - state.v)[0]))
        factor = 2.0 if err <= 0.0 else min(2.0, max(0.5, 0.9 * np.sqrt(self.dx_tol / err)))
        self.dt_cap *= CAP_GROWTH
        self.dt = min(self.dt_max, self.dt_cap, max(self.dt_min, self.dt * factor))

    def _check_reversal(self, v: np.ndarray, state: State, vmax: float) -> None:
        """Count consecutive steps whose velocity field reverses: adaptive, halve and cap Δt after
        BACKOFF_STEPS (above dt_min); raise after CHATTER_STEPS."""
        if state.v.shape == v.shape:
            dot, vv, pp = _dot_norms(v, state.v)
            self.reversals = self.reversals + 1 if dot < -0.5 * np.sqrt(vv * pp) else 0
        if self.adaptive and self.reversals >= BACKOFF_STEPS and self.dt > self.dt_min:
            self.dt = self.dt_cap = max(self.dt_min, 0.5 * self.dt)     # a mode beyond its explicit limit
            self.reversals = 0
        if self.reversals >= CHATTER_STEPS:
            raise Diverged(f"period-2 oscillation: the velocities reversed at every step for {CHATTER_STEPS} "
                           f"steps (max speed {vmax:.3g} µm/s) at t = {state.t:.4g} s; solver.dt = "
                           f"{self.dt * 1e3:g} ms is too large for the stiffest mode, reduce it"
                           + (" or use solver.scheme=implicit" if self.scheme == "explicit" else ""))

    @classmethod
    def from_config(cls, terms: list, solver, **kw) -> "Simulation":
        """From a ``cellshell.config`` solver section (dt, scheme, adaptive and its dx_tol, dt_min,
        dt_max, F_res, max_cg_iter, v_max, wall_timeout)."""
        return cls(terms=terms, dt=solver.dt, scheme=solver.scheme, adaptive=solver.adaptive,
                   dx_tol=solver.dx_tol, dt_min=solver.dt_min, dt_max=solver.dt_max, F_res=solver.F_res,
                   max_cg_iter=solver.max_cg_iter, v_max=solver.v_max, wall_timeout=solver.wall_timeout, **kw)
