"""Node pairs as keys of an open-addressing hash: where the pair blocks of a friction matrix
(S25, S28) that share a node pair are summed into one, by the contact scatter
(:mod:`cellshell.contact.pairs`) and by the PCG's merge (:mod:`cellshell.solver.pcg`)."""

from __future__ import annotations

from cellshell._numba import njit


@njit(inline="always")
def pair_slot(keys, slot, a, b, n, u_new):
    """The slot of node pair (a, b) (a ≤ b, n nodes) in the table keys/slot (a power-of-two
    length at most half full, −1 = empty): (its slot, False), or, for a pair not there yet,
    (u_new, True) after storing it as slot u_new."""
    key = a * n + b
    mask = keys.shape[0] - 1
    h = ((key * 2654435761) >> 7) & mask
    while keys[h] != key and keys[h] >= 0:
        h = (h + 1) & mask
    if keys[h] < 0:
        keys[h] = key
        slot[h] = u_new
        return u_new, True
    return slot[h], False


@njit
def clear_pairs(keys, pairs, U, n):
    """Empty the table keys again of the U node pairs pairs[:U] it holds (−1 everywhere)."""
    mask = keys.shape[0] - 1
    for q in range(U):
        key = pairs[q, 0] * n + pairs[q, 1]
        h = ((key * 2654435761) >> 7) & mask
        while keys[h] != key:
            h = (h + 1) & mask
        keys[h] = -1


__all__ = ["pair_slot", "clear_pairs"]
