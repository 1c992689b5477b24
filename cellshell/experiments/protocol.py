"""The loop every experiment runs: step a state, observe it, stop on a named condition.

``run_protocol`` steps, then per step: ``observe(state)`` (records), ``stop(state)`` (the end
condition; it reads the load that acted during the step and changes nothing) and, if the run
goes on, ``control(state)`` (sets the load for the next step, e.g. a ramp by rate × the step
taken, ``state.dt``). It maps the ways a run can end to :class:`Status`: a stop condition returns
``Status.ok`` (event reached) or ``Status.not_reached`` (protocol limit hit); :class:`Diverged`
becomes ``diverged``, :class:`WallTimeout` ``timeout``, and passing ``max_time`` (simulated
seconds) ``not_reached``. VTK frames are written every ``vtk_every`` simulated seconds
(0: first and last frame only) when a :class:`cellshell.io.VTKSeries` is given.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from cellshell.experiments.base import Status
from cellshell.solver.integrate import Diverged, Simulation, State, WallTimeout

StopCondition = Callable[[State], "Status | None"]


@dataclass
class ProtocolEnd:
    state: State
    status: Status
    message: str
    wall_s: float


def run_protocol(sim: Simulation, state: State, stop: StopCondition, *, max_time: float,
                 observe: Callable[[State], None] | None = None,
                 control: Callable[[State], None] | None = None, vtk=None, vtk_every: float = 0.0,
                 faces: np.ndarray | None = None, point_data: Callable[[State], dict] | None = None,
                 progress: str | None = None, describe: Callable[[State], str] | None = None,
                 started: float | None = None) -> ProtocolEnd:
    """Step ``state`` with ``sim`` until ``stop(state)`` returns a Status or t > max_time (s).

    ``progress`` names the phase in the report printed to stderr every 5 s of wall time;
    ``describe(state)`` adds the experiment's own observables to it (e.g. R_c). ``started``
    (``time.perf_counter()`` at the start of the experiment) makes ``wall_s`` count the set-up
    too (the resting state, the contact detection)."""
    t0 = time.perf_counter() if started is None else started
    next_frame = 0.0
    last_report = t0

    def frame(st: State) -> None:
        if vtk is not None:
            vtk.write(st.t, st.x, faces, point_data=point_data(st) if point_data else None)

    status, message = None, ""
    try:
        if observe:
            observe(state)
        frame(state)
        next_frame = state.t + vtk_every if vtk_every > 0 else np.inf
        while True:
            state = sim.step(state)
            if observe:
                observe(state)
            if vtk is not None and state.t >= next_frame:
                frame(state)
                next_frame += vtk_every
            status = stop(state)
            if status is not None:
                break
            if state.t >= max_time:
                status, message = Status.not_reached, f"simulated-time cap of {max_time:g} s reached"
                break
            if control:
                control(state)
            if progress and time.perf_counter() - last_report > 5.0:
                last_report = time.perf_counter()
                extra = f", {describe(state)}" if describe else ""
                print(f"[{progress}] t = {state.t:.3f} s, step {state.step}, max speed {state.max_speed:.3g} µm/s"
                      f"{extra}", file=sys.stderr, flush=True)
    except Diverged as exc:
        status, message = Status.diverged, str(exc)
    except WallTimeout as exc:
        status, message = Status.timeout, str(exc)
    if vtk is not None:
        frame(state)
        vtk.close()
    return ProtocolEnd(state, status, message, time.perf_counter() - t0)
