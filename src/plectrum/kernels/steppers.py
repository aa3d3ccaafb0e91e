"""The registry of event-loop steppers: dispatch on a stepper number fixed at compile time.

Every stepper is a pair of jitted functions with one signature each (see
docs/architecture.md): ``prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max) -> h`` and
``step(t, s, h, in_contact, p, ws, rtol, atol) -> (err, n_coef, h_done, h_next)``. The event
loop (:mod:`plectrum.kernels.engine`) gets them from :func:`pair` with the stepper's number
and never asks which one it is.

The number must be a compile-time constant (a numba integer literal): the loop is compiled once
per stepper (:func:`pair` gives it the stepper's two functions), and each compiled loop holds
only its own stepper. (A run-time number compiled every stepper into every loop, so a user of
``rk`` paid the Taylor stepper's compile too; passing the functions themselves into the loop
would be neater, but numba's cache then fails to save kernels in some processes.)
:func:`plectrum.kernels.engine.run` turns the number a driver passes at run time into the
loop compiled for it.

Adding a stepper = its two functions, a number and a name here (:data:`NAMES`), an entry in
:data:`_PAIRS`, and an entry point in :data:`plectrum.kernels.engine.RUNNERS`.
"""

from __future__ import annotations

from numba import types
from numba.extending import overload

from . import rk, taylor

__all__ = ["DP5", "NAMES", "TAYLOR", "pair", "step_call"]

DP5, TAYLOR = 0, 1
NAMES = {"rk": DP5, "taylor": TAYLOR}
_PAIRS = {DP5: (rk.dp_prepare, rk.dp_stepper_step),
          TAYLOR: (taylor.taylor_prepare, taylor.taylor_stepper_step)}


def pair(stepper):
    """The (prepare, step) functions of a stepper number typed as a numba literal (what the
    event loop's overload sees); a run-time number is refused at compile time."""
    if not isinstance(stepper, types.IntegerLiteral) or stepper.literal_value not in _PAIRS:
        raise TypeError(f"the stepper must be a compile-time constant, one of {sorted(_PAIRS)}; "
                        f"got {stepper}")
    return _PAIRS[stepper.literal_value]


def step_call(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    """Try one step of at most h, as a call (jitted code only): for the rare steps outside
    the loop's hot path (event polishing), so the stepper's code is not compiled into every
    caller. The loop itself inlines the stepper (:func:`plectrum.kernels.engine._loop_for`)."""
    raise NotImplementedError("steppers.step_call is callable from jitted code only")


@overload(step_call, prefer_literal=True, jit_options={"cache": True})
def _step_call(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    fn = pair(stepper)[1]

    def impl(stepper, t, s, h, in_contact, p, ws, rtol, atol):
        return fn(t, s, h, in_contact, p, ws, rtol, atol)

    return impl
