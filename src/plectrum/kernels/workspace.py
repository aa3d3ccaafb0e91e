"""Scratch arrays of one integration, allocated once per run and shared by its pieces.

A stepper (`plectrum.kernels.rk`, `plectrum.kernels.taylor`) writes its new state to
``s_new`` and the step's dense output to ``poly`` (a polynomial in theta = (t' - t)/h per state
component); the event loop (`plectrum.kernels.engine`) reads them. ``X``, ``Y`` and ``series``
are the Taylor stepper's series (x, y; the plectrum, x^2 and the contact force). ``flags`` carries
the little state a stepper keeps between steps (whether its first stage can be reused, whether the
last try failed).
"""

from __future__ import annotations

import os
from collections import namedtuple
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numba import njit

from .model import N_STATE

__all__ = ["CARRY", "CARRY_NONE", "CARRY_PENDING", "CARRY_RESTART", "CARRY_VALID", "CELLS",
           "KERNEL", "MAX_POLY", "N_STAGES", "REJECTED", "Workspace", "new_workspace",
           "over_cells"]

# Options of the kernels that allocate nothing: numba's runtime (NRT) off, so no reference
# counts. Each count is an atomic operation, and in the event loop they were more than half of
# a Taylor step (docs/architecture.md, "Speed rules"). Such a kernel gets its arrays from an
# allocating wrapper (``engine.run_with`` -> ``engine._loop``); numba refuses, at compile time, any
# operation in it that would need the runtime ("NRT required but not enabled").
KERNEL = {"cache": True, "_nrt": False}

# Options of a kernel over many independent cells (a sweep, a batch of periodic runs): it
# releases the GIL, and over_cells() runs it on numba's thread count. (A prange kernel did the
# same, but numba's parallel passes cost ~10 s of compile per kernel.)
CELLS = {"cache": True, "nogil": True}


def over_cells(kernel, n_cells, *args):
    """Run ``kernel(start, step, *args)``, which computes cells start, start + step, ... of
    ``n_cells``, on ``numba.get_num_threads()`` threads (NUMBA_NUM_THREADS), thread i taking
    cells i, i + T, ... (neighbouring cells of a grid cost alike, so the threads stay
    balanced). Each cell is computed alone, so results do not depend on the thread count.

    Parameters
    ----------
    kernel : callable
        A jitted kernel ``kernel(start, step, *args)`` that writes its cells into arrays of
        ``args`` [ND] (compiled with ``CELLS``, which releases the GIL, to run in parallel).
    n_cells : int
        Number of cells [ND].
    *args
        The kernel's further arguments, shared by every thread [ND].

    Returns
    -------
    None
        Nothing [ND]: the kernel writes its results into ``args``; a kernel's error is
        re-raised.
    """
    threads = max(1, min(numba.get_num_threads(), n_cells))
    if threads == 1:
        kernel(0, 1, *args)
        return
    pool = _pool(threads)
    for future in [pool.submit(kernel, i, threads, *args) for i in range(threads)]:
        future.result()  # re-raises a kernel's error


_POOLS = {}


def _pool(threads):
    """One pool per thread count, kept for the process (starting threads per call would cost
    more than a small batch). Keyed by the process id too: a child forked after a pool was
    made (multiprocessing's default on Linux) inherits the pool object but none of its
    threads, so it makes its own."""
    key = (os.getpid(), threads)
    if key not in _POOLS:
        _POOLS[key] = ThreadPoolExecutor(threads, thread_name_prefix="plectrum-cells")
    return _POOLS[key]

MAX_POLY = 40  # largest number of dense-output coefficients of any stepper
N_STAGES = 7  # Dormand-Prince stages (the largest stage count of any stepper)

# flags[CARRY]: can the stepper reuse its first stage?
CARRY, REJECTED = 0, 1
CARRY_NONE = 0  # no: the right-hand side changed (start, contact switch) -> restart
CARRY_VALID = 1  # yes: stage 0 holds rhs(t, s)
CARRY_PENDING = 2  # the last accepted step's final stage is rhs at the new point (FSAL)
CARRY_RESTART = 3  # no, but the step size carries on (a circuit event: a new phase's rhs)

Workspace = namedtuple("Workspace", ["s_new", "tmp", "f1", "K", "poly", "X", "Y", "series",
                                     "flags"])
Workspace.__doc__ = """Scratch arrays of one integration (`new_workspace`).

Attributes
----------
s_new, tmp, f1 : numpy.ndarray
    The step's new state and two state-sized temporaries [ND].
K : numpy.ndarray
    Stage derivatives, N_STAGES x the state's size [ND].
poly : numpy.ndarray
    The step's dense output, the state's size x MAX_POLY coefficients in theta [ND].
X, Y, series : numpy.ndarray
    The Taylor stepper's series of x and y, and of the plectrum, x^2, the force and (with
    higher modes) mode 1's q_1; after a step, row 3 holds the clamp curvature's polynomial
    (`engine._curvature_peak`) [ND].
flags : numpy.ndarray
    ``flags[CARRY]`` and ``flags[REJECTED]``, the stepper's state between steps [ND].
"""


@njit(cache=True)
def new_workspace(n_state=N_STATE):
    """The scratch arrays of a run whose state has ``n_state`` entries (N_STATE: one mode;
    plectrum.modes.Modes.n_state with higher modes)."""
    return Workspace(np.empty(n_state), np.empty(n_state), np.empty(n_state),
                     np.empty((N_STAGES, n_state)), np.zeros((n_state, MAX_POLY)),
                     np.zeros(MAX_POLY + 2), np.zeros(MAX_POLY + 2),
                     np.zeros((4, MAX_POLY + 2)), np.zeros(2, np.int64))
