"""The contact law of one region of a pair, for the pair, plane and bead kernels: the sphere
model's Maugis–Dugdale discs about x_C (:mod:`.maugis_dugdale`, integrated by :mod:`.pairs`)
or the local traction–separation law (:mod:`.local_law`), chosen by the law code ``mode``."""

from __future__ import annotations

import math

from cellshell._numba import njit
from cellshell.contact.local_law import MODE_LOCAL, RAMP, WORK, integrate_local, local_outer_radius
from cellshell.contact.maugis_dugdale import STATE_CONTACT, STATE_NONE, STATE_SEPARATED, md_state
from cellshell.contact.polygon import outside_disc
from cellshell.contact.region import integrate_pair


@njit
def law_range(mode, h0):
    """Largest gap (µm) with a nonzero traction for modes with a fixed range (geometric MD,
    local); inf for the full MD law, whose range depends on the pair (no early rejection)."""
    if mode == MODE_LOCAL:
        return h0 - 0.5 * RAMP * h0
    if mode == 1:
        return h0
    return math.inf


@njit
def integrate_law(mode, quad, Q, nQ, delta, R, Rs, E, w, h0, T1, T2, res, sign, wk):
    """Add sign × the law's integrals over the polygon Q[:nQ] (coordinates about the line of
    centres) into res (:mod:`.slots`). δ µm approach, R = R̂ µm (Rs: R̂ of the local law's
    repulsion, :mod:`.local_law`), E = Ê kPa, w nN/µm, h0 µm (the local law's range h); wk a
    work array of length ≥ local_law.WORK. Returns (state, a, c): state 0 none / 1 separated / 2 contact,
    a the Hertz (local: rigid-overlap) radius and c the outer radius of the law, µm."""
    if mode == MODE_LOCAL:
        g_r = RAMP * h0
        if delta <= -(h0 - 0.5 * g_r) or (w <= 0.0 and delta <= 0.0):
            return STATE_NONE, 0.0, 0.0
        c = local_outer_radius(delta, R, h0, g_r) if w > 0.0 else math.sqrt(2.0 * R * delta)
        if outside_disc(Q, nQ, c):
            return STATE_NONE, 0.0, 0.0
        integrate_local(Q, nQ, delta, R, Rs, E, w / h0, h0, g_r, T1, T2, res, sign, wk)
        a = math.sqrt(2.0 * R * delta) if delta > 0.0 else 0.0
        return (STATE_CONTACT if delta > 0.0 else STATE_SEPARATED), a, c
    st, a, c, _ = md_state(delta, R, E, w, h0, mode)
    if st == STATE_NONE or outside_disc(Q, nQ, c):
        return STATE_NONE, 0.0, 0.0
    integrate_pair(quad, Q, nQ, a, c, R, E, w / h0, T1, T2, res, sign)
    return st, a, c


__all__ = ["integrate_law", "law_range", "WORK"]
