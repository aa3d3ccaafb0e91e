"""The plectrum, its contact zone and the contact law (docs/architecture.md, "Contact law").

This module is the only place that knows when contact may start and end:

* delta = u - x with u = R sin(omega t + phi0) (the indentation); with N plectra evenly spaced
  (``n_plectra``) u is that of the plectrum nearest the zone, R sin(psi) with the phase psi of
  `plectrum_phase` reduced to (-pi/N, pi/N];
* contact starts only at an upward zero crossing of delta inside the zone (the plectrum catches
  the beam from below), or at the zone entry if delta = 0 there and is rising;
* while in contact f = kappa delta;
* contact ends at a downward zero crossing of delta (``loss``) or when the plectrum leaves the
  zone (``geometric``); re-contact in the same pass is allowed;
* zones: ``rising`` = 0 <= u <= w_d on the rising side (eq. 24), ``symmetric`` = |u| <= w_d
  (eq. 25). The entry and exit times are closed-form, so integrators land on them exactly.

The numba predicates below are called by every method: the RK/Taylor event loop
(`plectrum.kernels.engine`), the exact gamma = 0 path (`plectrum.kernels.exact`)
and the MDTM driver (`plectrum.kernels.mdtm`); none of them re-states the law.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..options import ZONES
from ..parameters import P_KAPPA, P_NPLECTRA, P_OMEGA, P_PHI0, P_R, ParameterError, Parameters

__all__ = [
    "CONDUCTION_END", "CONDUCTION_START", "CONTACT_GEOMETRIC", "CONTACT_LOSS", "CONTACT_START",
    "SWITCH", "ENTRY_TOL", "EVENT_NAMES", "ZONES",
    "ZONE_ENTRY", "ZONE_EXIT", "check_zone", "contact_force", "geometric_separation_time",
    "hidden_crossing", "indentation", "is_switch", "pass_times", "plectrum_displacement",
    "plectrum_du", "plectrum_phase", "plectrum_u", "run_horizon", "starts_at_entry", "zone_angle",
    "zone_half_angle", "zone_passes",
]


# Event kinds written by the event loop (one integer column of its event log); the last three
# are the interface circuit's (plectrum.kernels.circuit).
(ZONE_ENTRY, ZONE_EXIT, CONTACT_START, CONTACT_LOSS, CONTACT_GEOMETRIC, CONDUCTION_START,
 CONDUCTION_END, SWITCH) = range(8)
EVENT_NAMES = ("zone_entry", "zone_exit", "contact_start", "loss", "geometric",
               "conduction_start", "conduction_end", "switch")


def plectrum_displacement(t, params: Parameters):
    """u(t) = R sin(omega t + phi0), eq. (9) (N plectra: the nearest plectrum's, see
    `plectrum_phase`).

    Parameters
    ----------
    t : float or array_like
        Time [T].
    params : Parameters
        The model [ND] (R, omega, phi0, n_plectra).

    Returns
    -------
    numpy.ndarray or float
        The plectrum's displacement u at t [W].
    """
    psi = params.omega * np.asarray(t, dtype=float) + params.phi0
    n = params.n_plectra
    if n > 1:
        s = 2.0 * math.pi / n
        psi = psi - s * np.round(psi / s)
    return params.R * np.sin(psi)


@njit(cache=True)
def zone_angle(w_d, R):
    """a = asin(w_d / R): the plectrum phase at which u = w_d on the rising side (the one
    place that states it; a rising pass spans a, a symmetric one 2a)."""
    return math.asin(w_d / R)


def zone_half_angle(params: Parameters) -> float:
    """`zone_angle` of the params' overlap and radius.

    Parameters
    ----------
    params : Parameters
        The model [ND] (w_d, R).

    Returns
    -------
    float
        a = asin(w_d / R), the phase span of a rising pass [rad].
    """
    return zone_angle(params.w_d, params.R)


@njit(cache=True)
def run_horizon(last_exit, omega, n_plectra):
    """End of a periodic run: half a pass period 2 pi / (N omega) after the last pass's exit
    (so the beam's ring after the last pluck is in the run, and with N = 1 half a revolution),
    for periodic_pluck and the batch alike."""
    return last_exit + 0.5 * (2.0 * math.pi / omega) / n_plectra


def geometric_separation_time(params: Parameters) -> float:
    """Time from u = 0 (rising) to u = w_d: asin(w_d/R)/omega (eq. 10 is its small-w_d limit).

    Parameters
    ----------
    params : Parameters
        The model [ND] (w_d, R, omega).

    Returns
    -------
    float
        The duration of a rising zone pass [T].
    """
    return zone_half_angle(params) / params.omega


def check_zone(zone: str) -> str:
    """The zone name, checked.

    Parameters
    ----------
    zone : str
        A contact zone [ND].

    Returns
    -------
    str
        ``zone`` unchanged [ND].

    Raises
    ------
    ParameterError
        ``zone`` is not one of ``ZONES`` ("rising", "symmetric").
    """
    if zone not in ZONES:
        raise ParameterError("zone", zone, f"must be one of {', '.join(ZONES)}")
    return zone


def zone_passes(params: Parameters, zone: str, t_start: float, n_passes: int):
    """Entry and exit times of the first ``n_passes`` passes through the zone after ``t_start``.

    A pass is the phase interval [2 pi k, 2 pi k + a] (rising) or [2 pi k - a, 2 pi k + a]
    (symmetric) of psi = omega t + phi0, with a = asin(w_d/R). A pass under way at ``t_start``
    counts, with its entry clipped to ``t_start``. With N plectra the passes of all of them,
    N per revolution (`pass_times`).

    Parameters
    ----------
    params : Parameters
        The model [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    t_start : float
        Start of the search [T].
    n_passes : int
        Number of passes [ND] (>= 0).

    Returns
    -------
    tuple of numpy.ndarray
        (entries, exits): the entry and exit time of each pass [T].

    Raises
    ------
    ParameterError
        An unknown zone, ``n_passes`` < 0 (named ``revolutions``) or a non-finite
        ``t_start``.
    """
    check_zone(zone)
    if n_passes < 0:
        raise ParameterError("revolutions", n_passes, "must be >= 0")
    if not math.isfinite(t_start):
        raise ParameterError("t_start", t_start, "must be finite")
    entries, exits = np.empty(int(n_passes)), np.empty(int(n_passes))
    pass_times(params.omega, params.phi0, zone_half_angle(params), zone == "symmetric",
               float(t_start), entries, exits, params.n_plectra)
    return entries, exits


@njit(cache=True)
def pass_times(omega, phi0, a, symmetric, t_start, entries, exits, n_plectra):
    """The kernel of `zone_passes` (fills entries and exits). phi0 is reduced mod 2 pi
    first, so any finite phase gives the same passes as its representative in [0, 2 pi).
    With N plectra the passes are those of one plectrum at N omega and phase N phi0 (the same
    times; N = 1 is the plain formula), each spanning a / omega (rising)."""
    if n_plectra > 1:
        n = float(n_plectra)
        omega, phi0, a = n * omega, n * phi0, n * a
    two_pi = 2.0 * math.pi
    ph = phi0 % two_pi
    lo = -a if symmetric else 0.0
    # first k whose pass ends after t_start: floor() is right to within one pass (bounded
    # loop: a phase beyond float resolution cannot hang it)
    k = math.floor((omega * t_start + ph - a) / two_pi)
    for _ in range(4):
        if (two_pi * k + a - ph) / omega > t_start:
            break
        k += 1
    for i in range(entries.shape[0]):
        entries[i] = max((two_pi * (k + i) + lo - ph) / omega, t_start)
        exits[i] = (two_pi * (k + i) + a - ph) / omega


# --- numba predicates used inside the event loop ------------------------------------------


@njit(cache=True, inline="always")
def plectrum_phase(t, p):
    """The phase psi of u = R sin(psi) at time t: omega t + phi0 for one plectrum; with N
    plectra the nearest plectrum's, psi - (2 pi/N) round(psi N/(2 pi)), in (-pi/N, pi/N].
    Within a pass it is omega t + const, so every closed form and series that expands u
    about a time inside the pass (the exact phases, the Taylor coefficients, the impulse) only
    needs the phase at that time. N = 1 is bit-identical to the plain formula."""
    psi = p[P_OMEGA] * t + p[P_PHI0]
    n = p[P_NPLECTRA]
    if n > 1.0:
        s = 2.0 * math.pi / n
        psi -= s * round(psi / s)
    return psi


@njit(cache=True)
def plectrum_u(t, p):
    return p[P_R] * math.sin(plectrum_phase(t, p))


@njit(cache=True)
def plectrum_du(t, p):
    return p[P_R] * p[P_OMEGA] * math.cos(plectrum_phase(t, p))


@njit(cache=True)
def indentation(t, x, p):
    """delta = u - x."""
    return plectrum_u(t, p) - x


@njit(cache=True)
def contact_force(t, x, in_contact, p):
    """f = kappa delta in contact, 0 otherwise (eq. 9 restricted to the contact law above)."""
    if in_contact:
        return p[P_KAPPA] * (plectrum_u(t, p) - x)
    return 0.0


# Relative tolerance for "delta = 0 at the zone entry" (the pluck from rest, where u = x = 0
# exactly up to round-off). One value for every method.
ENTRY_TOL = 1e-12


@njit(cache=True)
def starts_at_entry(t, x, v, p):
    """Contact at the zone entry itself: delta = 0 there (to round-off) and rising.

    This is the pluck from rest at u = x = 0; a pass entering with delta > 0 does not pluck.
    """
    d = indentation(t, x, p)
    scale = ENTRY_TOL * (1.0 + abs(x) + abs(plectrum_u(t, p)))
    return abs(d) <= scale and plectrum_du(t, p) - v > 0.0


@njit(cache=True, inline="always")
def hidden_crossing(d_a, d_b, s_a, s_b, in_contact):
    """(dip, hump) for a scan cell whose ends have delta d_a, d_b and slope s_a, s_b: two
    crossings inside the cell leave the end signs equal, and the slope changing sign flags
    them. ``dip``: a minimum between two non-negative ends (delta may dip below zero there);
    ``hump``, out of contact only: a maximum between two negative ends (it may rise above
    zero). The caller locates the extremum and brackets the crossing by it. Used by the
    event loop's step scan and by the closed forms' contact search alike."""
    dip = d_a >= 0.0 and d_b >= 0.0 and s_a < 0.0 < s_b
    hump = (not in_contact) and d_a < 0.0 and d_b < 0.0 and s_a > 0.0 > s_b
    return dip, hump


@njit(cache=True)
def is_switch(d_prev, d_next, in_contact):
    """Does delta going from d_prev to d_next switch the contact state?

    Out of contact: an upward crossing (d_prev < 0 <= d_next) starts contact.
    In contact: a downward crossing (d_prev > 0 >= d_next) ends it (loss of contact).
    """
    if in_contact:
        return d_prev > 0.0 and d_next <= 0.0
    return d_prev < 0.0 and d_next >= 0.0
