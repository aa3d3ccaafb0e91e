"""The registry of event-loop steppers: dispatch on a stepper number fixed at compile time.

Every stepper is a pair of jitted functions with one signature each (see
docs/architecture.md): ``prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max) -> h`` and
``step(t, s, h, in_contact, p, ws, rtol, atol) -> (err, n_coef, h_done, h_next)``. The event
loop (:mod:`plectrum.engine`) calls :func:`prepare` and :func:`step` below with the stepper's
number and never asks which one it is.

The number must be a compile-time constant (a numba integer literal): the loop is compiled
once per stepper, and each compiled loop holds only its own stepper. (A run-time number
compiled every stepper into every loop, so a user of ``rk`` paid the Taylor stepper's compile
too; passing the functions themselves into the loop would be neater, but numba's cache then
fails to save kernels in some processes.) :func:`plectrum.engine.run` turns the number a
driver passes at run time into the loop compiled for it.

Adding a stepper = its two functions, a number and a name here (:data:`NAMES`), a branch in
:data:`_PAIRS`, and an entry point in :data:`plectrum.engine.RUNNERS`.
"""

from __future__ import annotations

from numba import types
from numba.extending import overload

from . import dtm, rk

__all__ = ["DP5", "NAMES", "TAYLOR", "prepare", "step", "step_call"]

DP5, TAYLOR = 0, 1
NAMES = {"rk": DP5, "taylor": TAYLOR}
_PAIRS = {DP5: (rk.dp_prepare, rk.dp_stepper_step),
          TAYLOR: (dtm.taylor_prepare, dtm.taylor_stepper_step)}


def _pair(stepper):
    """The (prepare, step) functions of a stepper number typed as a numba literal."""
    if not isinstance(stepper, types.IntegerLiteral) or stepper.literal_value not in _PAIRS:
        raise TypeError(f"the stepper must be a compile-time constant, one of {sorted(_PAIRS)}; "
                        f"got {stepper}")
    return _PAIRS[stepper.literal_value]


def prepare(stepper, t, s, h, in_contact, p, ws, rtol, atol, h_max):
    """Ready the first stage of a step (jitted code only; see the module docstring)."""
    raise NotImplementedError("steppers.prepare is callable from jitted code only")


def step(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    """Try one step of at most h (jitted code only; see the module docstring). Inlined into
    the caller: the event loop's hot path."""
    raise NotImplementedError("steppers.step is callable from jitted code only")


def step_call(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    """:func:`step` as a call, not inlined: for the rare steps (event polishing), so the
    stepper's code is not compiled into every caller."""
    raise NotImplementedError("steppers.step_call is callable from jitted code only")


@overload(prepare, prefer_literal=True, jit_options={"cache": True})
def _prepare(stepper, t, s, h, in_contact, p, ws, rtol, atol, h_max):
    fn = _pair(stepper)[0]

    def impl(stepper, t, s, h, in_contact, p, ws, rtol, atol, h_max):
        return fn(t, s, h, in_contact, p, ws, rtol, atol, h_max)

    return impl


@overload(step, prefer_literal=True, inline="always", jit_options={"cache": True})
@overload(step_call, prefer_literal=True, jit_options={"cache": True})
def _step(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    fn = _pair(stepper)[1]

    def impl(stepper, t, s, h, in_contact, p, ws, rtol, atol):
        return fn(t, s, h, in_contact, p, ws, rtol, atol)

    return impl
