"""Scalar root finding and maximisation, written once for every caller.

The methods are given as their update steps, and each caller writes the few-line loop that
evaluates its own function (the event loop: delta on a step polynomial; the closed forms:
delta on a sum of exponentials). numba could take the function as an argument, but it will not
cache a kernel that does so with array data, and the kernels must load from the cache.

* Illinois (Dowell & Jarratt 1971), regula falsi that halves the weight of an end point that
  stays twice: superlinear, never leaves the bracket. `secant_point` is the next point,
  `illinois_update` the new bracket, `bracket_small` the stopping test.
* Golden section for the maximum of a unimodal function: `golden_start` gives the two
  interior points, `golden_update` shrinks the bracket and names the one new point.
"""

from __future__ import annotations

from numba import njit

__all__ = ["GOLDEN", "MAX_ITER", "bracket_small", "golden_start", "golden_update",
           "illinois_update", "secant_point"]

GOLDEN = 0.6180339887498949  # (sqrt(5) - 1) / 2
MAX_ITER = 200


@njit(cache=True)
def secant_point(a, fa, b, fb):
    """Where the chord through (a, fa), (b, fb) crosses zero (b if fb == fa)."""
    return (a * fb - b * fa) / (fb - fa) if fb != fa else b


@njit(cache=True)
def illinois_update(a, fa, b, fb, side, c, fc):
    """New bracket (a, fa, b, fb, side) after evaluating fc = f(c) inside [a, b]."""
    if (fc > 0.0) == (fb > 0.0):
        if side == -1:  # the same end moved twice: halve the other's weight
            fa *= 0.5
        return a, fa, c, fc, -1
    if side == 1:
        fb *= 0.5
    return c, fc, b, fb, 1


@njit(cache=True)
def bracket_small(a, b, rel_tol):
    return abs(b - a) <= rel_tol * max(1.0, abs(b))


@njit(cache=True)
def golden_start(a, b):
    """The two interior points c < d of [a, b]."""
    return b - GOLDEN * (b - a), a + GOLDEN * (b - a)


@njit(cache=True)
def golden_update(a, b, c, d, fc, fd):
    """Shrink [a, b] towards the larger of f(c), f(d). Returns (a, b, c, d, fc, fd, x, is_c):
    the new point x (c if is_c else d) still needs its value."""
    if fc > fd:
        b, d, fd = d, c, fc
        c = b - GOLDEN * (b - a)
        return a, b, c, d, fc, fd, c, True
    a, c, fc = c, d, fd
    d = a + GOLDEN * (b - a)
    return a, b, c, d, fc, fd, d, False
