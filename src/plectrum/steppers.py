"""The registry of event-loop steppers: one small dispatch on a stepper number.

Every stepper is a pair of jitted functions with one signature each (see
docs/architecture.md): ``prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max) -> h`` and
``step(t, s, h, in_contact, p, ws, rtol, atol) -> (err, n_coef, h_done, h_next)``. The event
loop (:mod:`plectrum.engine`) calls :func:`prepare` and :func:`step` below with the stepper's
number and never asks which one it is. (Passing the functions themselves into the loop would
be neater, but numba's cache then fails to save kernels in some processes.) Adding a stepper =
its two functions, a number here, and an entry in :data:`plectrum.simulate.STEPPERS`.
"""

from __future__ import annotations

from numba import njit

from . import dtm, rk

__all__ = ["DP5", "NAMES", "TAYLOR", "prepare", "step"]

DP5, TAYLOR = 0, 1
NAMES = {"rk": DP5, "taylor": TAYLOR}


@njit(cache=True, inline="always")
def prepare(stepper, t, s, h, in_contact, p, ws, rtol, atol, h_max):
    if stepper == TAYLOR:
        return dtm.taylor_prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max)
    return rk.dp_prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max)


@njit(cache=True, inline="always")
def step(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    if stepper == TAYLOR:
        return dtm.taylor_stepper_step(t, s, h, in_contact, p, ws, rtol, atol)
    return rk.dp_stepper_step(t, s, h, in_contact, p, ws, rtol, atol)
