"""The registry of event-loop steppers: dispatch on a stepper number fixed at compile time.

Every stepper is a pair of jitted functions with one signature each (see
docs/architecture.md): ``prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max) -> h`` and
``step(t, s, h, in_contact, p, ws, rtol, atol) -> (err, n_coef, h_done, h_next)``. The event
loop (`plectrum.kernels.engine`) gets them from `pair` with the stepper's number
and never asks which one it is.

The number must be a compile-time constant (a numba integer literal): the loop is compiled once
per stepper (`pair` gives it the stepper's two functions), and each compiled loop holds
only its own stepper. (A run-time number compiled every stepper into every loop, so a user of
``rk`` paid the Taylor stepper's compile too; passing the functions themselves into the loop
would be neater, but numba's cache then fails to save kernels in some processes.)
`plectrum.kernels.engine.run` turns the number a driver passes at run time into the
loop compiled for it.

Adding a stepper = its two functions, a number and a name here (`NAMES`), an entry in
`_PAIRS`, and an entry point in `plectrum.kernels.engine.RUNNERS`.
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
    event loop's overload sees); a run-time number is refused at compile time.

    Parameters
    ----------
    stepper : numba.types.IntegerLiteral
        The numba type of the stepper number, a literal ``DP5`` or ``TAYLOR`` [ND].

    Returns
    -------
    tuple of (function, function)
        The stepper's jitted ``prepare`` and ``step`` [ND].

    Raises
    ------
    TypeError
        The number is not a compile-time literal or names no stepper.
    """
    if not isinstance(stepper, types.IntegerLiteral) or stepper.literal_value not in _PAIRS:
        raise TypeError(f"the stepper must be a compile-time constant, one of {sorted(_PAIRS)}; "
                        f"got {stepper}")
    return _PAIRS[stepper.literal_value]


def step_call(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    """Try one step of at most h, as a call (jitted code only): for the rare steps outside
    the loop's hot path (event polishing), so the stepper's code is not compiled into every
    caller. The loop itself inlines the stepper (`plectrum.kernels.engine._loop_for`).

    Parameters
    ----------
    stepper : int
        The stepper number, a compile-time constant (``DP5``, ``TAYLOR``) [ND].
    t : float
        Time of the step's start [T].
    s : numpy.ndarray
        The state (x [W], v [W/T], y [V] and the quadratures I [W/T], W, D, Q [E]) at t.
    h : float
        The largest step to try [T].
    in_contact : bool
        The contact state over the step [ND].
    p : numpy.ndarray
        The kernel parameter array [ND] (``Parameters.kernel_array``).
    ws : Workspace
        The run's scratch arrays [ND]; the new state and the dense output land there.
    rtol : float
        Relative tolerance [ND].
    atol : float
        Absolute tolerance, one value for x, v and y [W, W/T, V].

    Returns
    -------
    tuple of float
        (err [ND], n_coef [ND], h_done [T], h_next [T]): the scaled error (accepted iff
        err <= 1), the dense output's coefficients, the step taken and the next proposal.

    Raises
    ------
    NotImplementedError
        When called from Python.
    """
    raise NotImplementedError("steppers.step_call is callable from jitted code only")


@overload(step_call, prefer_literal=True, jit_options={"cache": True})
def _step_call(stepper, t, s, h, in_contact, p, ws, rtol, atol):
    fn = pair(stepper)[1]

    def impl(stepper, t, s, h, in_contact, p, ws, rtol, atol):
        return fn(t, s, h, in_contact, p, ws, rtol, atol)

    return impl
