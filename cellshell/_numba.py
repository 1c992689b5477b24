"""One place for numba flags.

Every kernel in cellshell is decorated with :data:`njit` (``cache=True`` so numba compiles once
per machine into its on-disk cache). ``fastmath`` stays off: the finite-difference gradient tests
need IEEE semantics.
"""

import os

import numba

# Threaded kernels (prange) run on a threading layer that survives os.fork, which the sweep's
# guarded points do: GNU OpenMP aborts a forked child once its threads have run. "forksafe" is
# TBB (a dependency where it has wheels) or else numba's workqueue. Threads: NUMBA_NUM_THREADS
# (default one per core; each sweep worker gets one, cellshell/sweep/runner.py).
if "NUMBA_THREADING_LAYER" not in os.environ:
    numba.config.THREADING_LAYER = "forksafe"

NUMBA_FLAGS = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")


def njit(*args, **kwargs):
    """``numba.njit`` with the package's flags (extra keyword arguments override them)."""
    flags = {**NUMBA_FLAGS, **kwargs}
    if args and callable(args[0]):
        return numba.njit(**flags)(args[0])
    return numba.njit(*args, **flags)
