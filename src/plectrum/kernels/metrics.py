"""The quantities a harvester is judged by, defined once (docs/architecture.md, "Power and energy").

Load power P = (rho/theta_e) y^2 (dimensionless), harvested energy Q = int P dt, the RMS
voltage over a window from Q (int y^2 dt = (theta_e/rho) dQ), and the plectrum's impulse on a
closed-form contact phase. The scalar helpers are jitted so kernels and drivers share them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..parameters import P_KAPPA, P_NPLECTRA, P_OMEGA, P_PHI0, P_R, ParameterError
from .contact import plectrum_phase

__all__ = ["at_least", "closed_form_impulse", "load_power", "max_abs_sampled", "nonneg",
           "rms_from_load_energy", "rms_voltage"]


@njit(cache=True)
def nonneg(increment):
    """An increment of an energy that cannot decrease (a time integral of a square: harvested
    energy, energy into a resistor or a battery, damping's dissipation), as every method
    accumulates it: the method's estimate, or 0 where rounding made that estimate negative.
    The true increment is >= 0, so 0 is nearer to it than any negative estimate; a
    non-negative estimate (every step but those at round-off level) is kept bit for bit, and
    NaN stays NaN.

    Parameters
    ----------
    increment : float
        The method's estimate of the increment [E].

    Returns
    -------
    float
        ``increment``, or 0.0 if it is negative [E].
    """
    return 0.0 if increment < 0.0 else increment


@njit(cache=True)
def at_least(before, value):
    """`nonneg` for a running total: ``value``, or ``before`` where rounding put ``value``
    below it (an energy that cannot decrease, sampled or advanced by a step).

    Parameters
    ----------
    before : float
        The total at the start of the step [E].
    value : float
        The method's estimate of the total later in the step [E].

    Returns
    -------
    float
        ``value``, or ``before`` if ``value`` is smaller [E] (NaN stays NaN).
    """
    return before if value < before else value


def load_power(y, rho: float, theta_e: float):
    """Load power P = (rho/theta_e) y^2 (dimensionless).

    Parameters
    ----------
    y : float or array_like
        Piezo voltage [V].
    rho : float
        Circuit time-constant ratio 1 / (R_load C_p omega_n) [ND].
    theta_e : float
        Electromechanical coupling [ND].

    Returns
    -------
    numpy.ndarray
        The power into the resistive load, elementwise [E/T].
    """
    return rho / theta_e * np.asarray(y, dtype=float) ** 2


@njit(cache=True)
def rms_from_load_energy(dq, rho, theta_e, duration):
    """RMS voltage over a window of length ``duration`` that delivered load energy ``dq``."""
    return math.sqrt(max(dq, 0.0) * theta_e / rho / duration)


@njit(cache=True)
def closed_form_impulse(p, t0, t1, x_integral):
    """int_{t0}^{t1} kappa (u - x) dt with u = R sin(omega t + phi0) integrated exactly and
    ``x_integral`` = int_{t0}^{t1} x dt (t1 and x_integral: scalars, or arrays alike)."""
    om, ph = p[P_OMEGA], p[P_PHI0]
    if p[P_NPLECTRA] > 1.0:  # [t0, t1] lies in one pass: the phase of that pass's plectrum
        ph = plectrum_phase(t0, p) - om * t0
    u_integral = p[P_R] * (np.cos(om * t0 + ph) - np.cos(om * t1 + ph)) / om
    return p[P_KAPPA] * (u_integral - x_integral)


def rms_voltage(t, harvested, params, window) -> float:
    """RMS of y over ``window`` = (a, b) from the cumulative load energy Q sampled at t.

    Q is an exact quadrature of the integrator; it is interpolated linearly between samples
    at the window's ends.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, increasing [T].
    harvested : numpy.ndarray
        Cumulative load energy Q at t [E].
    params : Parameters
        The model [ND]; its rho and theta_e convert Q to int y^2 dt.
    window : tuple of float
        (a, b), the window of the RMS [T]; b > a, inside [t[0], t[-1]] (1e-12 slack).

    Returns
    -------
    float
        The RMS voltage over the window [V].

    Raises
    ------
    ParameterError
        ``rms_window``: b <= a, or the window leaves the sampled times.
    """
    a, b = (float(w) for w in window)
    if not b > a:
        raise ParameterError("rms_window", window, "must be (a, b) with b > a")
    if a < t[0] - 1e-12 or b > t[-1] + 1e-12:
        raise ParameterError("rms_window", window, f"must lie inside [{t[0]}, {t[-1]}]")
    dq = np.interp(b, t, harvested) - np.interp(a, t, harvested)
    return rms_from_load_energy(float(dq), params.rho, params.theta_e, b - a)


@njit(cache=True)
def max_abs_sampled(t, x, event_x):
    """max |x| from samples x at times t and the exact event states event_x: every local
    maximum of |x| among samples with uniform spacing on both sides (relative 1e-9) refined by
    the parabola through it and its two neighbours (the global maximum may sit between the
    samples of a peak whose top sample is not the largest)."""
    best = 0.0
    for e in event_x:
        best = max(best, abs(e))
    n = x.shape[0]
    for i in range(n):
        best = max(best, abs(x[i]))
    for i in range(1, n - 1):
        a0, a1, a2 = abs(x[i - 1]), abs(x[i]), abs(x[i + 1])
        if not (a1 >= a0 and a1 >= a2):
            continue
        d_next, d_prev = t[i + 1] - t[i], t[i] - t[i - 1]
        if not abs(d_next - d_prev) <= 1e-9 * abs(d_prev):
            continue
        s = 1.0 if x[i] > 0.0 else (-1.0 if x[i] < 0.0 else 0.0)
        ym, y0, yp = s * x[i - 1], s * x[i], s * x[i + 1]
        curv = ym - 2.0 * y0 + yp
        if curv < 0.0:
            best = max(best, y0 - (yp - ym) ** 2 / (8.0 * curv))
    return best
