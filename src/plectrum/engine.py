"""The event-driven integration loop, entirely in numba.

One loop serves every stepper: a stepper advances (t, s) by h and leaves the step's dense
output as a polynomial in theta = (t' - t)/h. The loop

* lands exactly on the closed-form zone entry and exit times (never detects them),
* applies the contact law of :mod:`plectrum.contact` at those boundaries,
* inside a zone, checks the sign of delta at ``n_check`` interior points of every step (so two
  crossings inside one step are not missed, cf. scipy issue 9228), brackets the first switching
  crossing, finds it on the interpolant (Illinois), then polishes it by Newton on real steps so
  the event time has the accuracy of the integrator, not of the interpolant,
* fills the requested output samples from the dense output.

Nothing here calls back into Python.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    ZONE_ENTRY,
    ZONE_EXIT,
    contact_force,
    indentation,
    is_switch,
    plectrum_du,
    starts_at_entry,
)
from .dtm import taylor_step
from .model import I_IMPULSE, I_LOAD, IV, IX, IY, N_STATE, rhs
from .parameters import P_KAPPA
from .rk import N_STAGES, dp_dense_poly, dp_initial_step, dp_step, step_factor

METHOD_RK = 0
METHOD_TAYLOR = 1

STATUS_OK = 0
STATUS_MAX_STEPS = 1
STATUS_EVENT_CAPACITY = 2
STATUS_STEP_TOO_SMALL = 3
STATUS_MESSAGES = (
    "ok",
    "maximum number of steps reached",
    "event log full",
    "step size underflow",
)

# Output sample columns and event log columns.
SAMPLE_COLUMNS = ("x", "v", "y", "force", "impulse", "harvested_energy")
N_SAMPLE_COLS = len(SAMPLE_COLUMNS)
EVENT_COLUMNS = ("kind", "t", "pass_index", "x", "v", "y", "impulse", "work", "dissipated",
                 "harvested_energy", "max_force")
N_EVENT_COLS = len(EVENT_COLUMNS)

MAX_POLY = 40  # largest number of dense-output coefficients of any stepper


@njit(cache=True)
def poly_eval(poly, n_coef, j, theta):
    acc = poly[j, n_coef - 1]
    for k in range(n_coef - 2, -1, -1):
        acc = acc * theta + poly[j, k]
    return acc


@njit(cache=True)
def poly_delta(poly, n_coef, t, h, theta, p):
    return indentation(t + theta * h, poly_eval(poly, n_coef, IX, theta), p)


@njit(cache=True)
def illinois(poly, n_coef, t, h, p, a, fa, b, fb):
    """Root of delta(theta) on [a, b] with fa, fb of opposite sign (or fb == 0)."""
    if fb == 0.0:
        return b
    side = 0
    for _ in range(100):
        c = (a * fb - b * fa) / (fb - fa)
        fc = poly_delta(poly, n_coef, t, h, c, p)
        if fc == 0.0 or abs(b - a) < 1e-16:
            return c
        if (fc > 0.0) == (fb > 0.0):
            b = c
            fb = fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a = c
            fa = fc
            if side == 1:
                fb *= 0.5
            side = 1
        if abs(b - a) <= 4e-16 * max(1.0, abs(b)):
            break
    return (a * fb - b * fa) / (fb - fa) if fb != fa else b


@njit(cache=True)
def golden_max(poly, n_coef, t, h, p, a, b):
    """Maximum of delta(theta) on [a, b] (unimodal there) by golden-section search."""
    g = 0.6180339887498949
    c = b - g * (b - a)
    d = a + g * (b - a)
    fc = poly_delta(poly, n_coef, t, h, c, p)
    fd = poly_delta(poly, n_coef, t, h, d, p)
    for _ in range(60):
        if fc > fd:
            b = d
            d = c
            fd = fc
            c = b - g * (b - a)
            fc = poly_delta(poly, n_coef, t, h, c, p)
        else:
            a = c
            c = d
            fc = fd
            d = a + g * (b - a)
            fd = poly_delta(poly, n_coef, t, h, d, p)
        if b - a < 1e-12:
            break
    return max(fc, fd)


@njit(cache=True)
def log_event(events, n_events, kind, t, pass_index, s, max_force):
    if n_events >= events.shape[0]:
        return n_events + 1
    events[n_events, 0] = kind
    events[n_events, 1] = t
    events[n_events, 2] = pass_index
    events[n_events, 3] = s[IX]
    events[n_events, 4] = s[IV]
    events[n_events, 5] = s[IY]
    for j in range(I_IMPULSE, N_STATE):
        events[n_events, 3 + j] = s[j]
    events[n_events, 10] = max_force
    return n_events + 1


@njit(cache=True)
def fill_samples(t_samples, isamp, t, h, t_new, poly, n_coef, in_contact, p, samples):
    n = t_samples.shape[0]
    while isamp < n and t_samples[isamp] <= t_new:
        ts = t_samples[isamp]
        theta = 0.0 if h == 0.0 else (ts - t) / h
        x = poly_eval(poly, n_coef, IX, theta)
        samples[isamp, 0] = x
        samples[isamp, 1] = poly_eval(poly, n_coef, IV, theta)
        samples[isamp, 2] = poly_eval(poly, n_coef, IY, theta)
        samples[isamp, 3] = contact_force(ts, x, in_contact, p)
        samples[isamp, 4] = poly_eval(poly, n_coef, I_IMPULSE, theta)
        samples[isamp, 5] = poly_eval(poly, n_coef, I_LOAD, theta)
        isamp += 1
    return isamp


@njit(cache=True)
def take_step(method, t, s, h, in_contact, p, K, s_new, tmp, poly, X, Y, rtol, atol):
    """Attempt one step; returns (scaled error, number of dense-output coefficients)."""
    if method == METHOD_TAYLOR:
        return taylor_step(t, s, h, in_contact, p, s_new, poly, X, Y, rtol, atol)
    err = dp_step(t, s, h, in_contact, p, K, s_new, tmp, rtol, atol)
    n_coef = dp_dense_poly(s, h, K, poly)
    return err, n_coef


@njit(cache=True)
def run(method, p, s0, t0, t_end, entries, exits, t_samples, rtol, atol, n_check, max_steps,
        samples, events, s_out):
    """Integrate from (t0, s0) to t_end through the zone passes [entries[i], exits[i]].

    Returns (status, n_events, n_steps, n_rejected). The final state is written to s_out.
    """
    s = s0.copy()
    s_new = np.empty(N_STATE)
    tmp = np.empty(N_STATE)
    f1 = np.empty(N_STATE)
    K = np.empty((N_STAGES, N_STATE))
    poly = np.zeros((N_STATE, MAX_POLY))
    X = np.zeros(MAX_POLY + 2)
    Y = np.zeros(MAX_POLY + 2)
    n_pass = entries.shape[0]
    h_max = t_end - t0

    t = t0
    in_contact = False
    in_zone = False
    cur = -1  # index of the pass we are in (or last left)
    nxt = 0  # index of the next pass to enter
    n_events = 0
    n_steps = 0
    n_rejected = 0
    max_force = 0.0
    status = STATUS_OK

    # samples at (or before) t0
    isamp = 0
    for j in range(N_STATE):
        poly[j, 0] = s[j]
    isamp = fill_samples(t_samples, isamp, t, 0.0, t, poly, 1, in_contact, p, samples)

    fsal = False
    rejected_last = False
    h = 0.0
    while True:
        # --- boundaries at the current time --------------------------------------------------
        if in_zone and t >= exits[cur]:
            if in_contact:
                n_events = log_event(events, n_events, CONTACT_GEOMETRIC, t, cur, s, max_force)
                in_contact = False
                fsal = False
            n_events = log_event(events, n_events, ZONE_EXIT, t, cur, s, 0.0)
            in_zone = False
        if (not in_zone) and nxt < n_pass and t >= entries[nxt] and entries[nxt] < t_end:
            cur = nxt
            nxt += 1
            in_zone = True
            n_events = log_event(events, n_events, ZONE_ENTRY, t, cur, s, 0.0)
            if starts_at_entry(t, s[IX], s[IV], p):
                in_contact = True
                max_force = 0.0
                fsal = False
                n_events = log_event(events, n_events, CONTACT_START, t, cur, s, 0.0)
        if n_events > events.shape[0]:
            status = STATUS_EVENT_CAPACITY
            break
        if t >= t_end:
            break

        # --- next boundary -------------------------------------------------------------------
        if in_zone:
            t_b = min(exits[cur], t_end)
        elif nxt < n_pass:
            t_b = min(entries[nxt], t_end)
        else:
            t_b = t_end

        if not fsal:
            rhs(t, s, in_contact, p, K[0])
            h = dp_initial_step(t, s, in_contact, p, K[0], tmp, f1, rtol, atol, h_max)
            fsal = True

        # --- one accepted step towards t_b ---------------------------------------------------
        while True:
            if n_steps + n_rejected >= max_steps:
                status = STATUS_MAX_STEPS
                break
            h_try = h
            landing = False
            if t + 1.01 * h_try >= t_b:
                h_try = t_b - t
                landing = True
            if h_try <= 1e-14 * max(1.0, abs(t)):
                if landing:
                    # a boundary within round-off of t: step onto it exactly
                    h_try = t_b - t
                else:
                    status = STATUS_STEP_TOO_SMALL
                    break
            err, n_coef = take_step(method, t, s, h_try, in_contact, p, K, s_new, tmp, poly,
                                    X, Y, rtol, atol)
            if err <= 1.0:
                n_steps += 1
                fac = step_factor(err)
                if rejected_last:
                    fac = min(fac, 1.0)  # no growth right after a rejection (Hairer II.4)
                h_next = h_try * fac
                h = max(h_next, h) if landing else h_next
                rejected_last = False
                break
            n_rejected += 1
            rejected_last = True
            # DP: the usual 0.1 floor; Taylor: err encodes h_nat exactly, go straight there
            h = h_try * max(0.1 if method == METHOD_RK else 0.0, 0.9 * math.pow(err, -0.2))
        if status != STATUS_OK:
            break
        t_new = t_b if landing else t + h_try
        h_used = h_try

        # --- contact switching inside the zone -----------------------------------------------
        switched = False
        if in_zone:
            d_prev = indentation(t, s[IX], p)
            th_prev = 0.0
            d_best = d_prev
            i_best = 0
            for i in range(1, n_check + 1):
                th = i / n_check
                if i == n_check:
                    d = indentation(t_new, s_new[IX], p)
                else:
                    d = poly_delta(poly, n_coef, t, h_used, th, p)
                if in_contact and d > d_best:
                    d_best = d
                    i_best = i
                if is_switch(d_prev, d, in_contact):
                    theta = illinois(poly, n_coef, t, h_used, p, th_prev, d_prev, th, d)
                    switched = True
                    break
                d_prev = d
                th_prev = th
            if in_contact:
                if not (switched and i_best >= i):
                    # refine the maximum of delta on the interpolant, in the cells around
                    # the best check point (an end point too: the peak may sit just inside)
                    d_best = max(d_best, golden_max(poly, n_coef, t, h_used, p,
                                                    max(i_best - 1, 0) / n_check,
                                                    min(i_best + 1, n_check) / n_check))
                if p[P_KAPPA] * d_best > max_force:
                    max_force = p[P_KAPPA] * d_best
            if switched:
                # Newton on real steps: delta(t_ev) -> 0 to the integrator's accuracy
                h_ev = theta * h_used
                for it in range(5):
                    err, n_coef = take_step(method, t, s, h_ev, in_contact, p, K, s_new, tmp,
                                            poly, X, Y, rtol, atol)
                    if it == 4:
                        break
                    d_ev = indentation(t + h_ev, s_new[IX], p)
                    rate = plectrum_du(t + h_ev, p) - s_new[IV]
                    if rate == 0.0:
                        break
                    dh = -d_ev / rate
                    if abs(dh) <= 1e-15 * max(1.0, abs(t + h_ev)) or h_ev + dh <= 0.0:
                        break
                    h_ev = min(h_ev + dh, h_used)
                t_new = t + h_ev
                h_used = h_ev

        isamp = fill_samples(t_samples, isamp, t, h_used, t_new, poly, n_coef, in_contact, p,
                             samples)
        t = t_new
        for j in range(N_STATE):
            s[j] = s_new[j]
        if switched:
            if in_contact:
                n_events = log_event(events, n_events, CONTACT_LOSS, t, cur, s, max_force)
                in_contact = False
            else:
                in_contact = True
                max_force = 0.0
                n_events = log_event(events, n_events, CONTACT_START, t, cur, s, 0.0)
            fsal = False
        else:
            # FSAL: K[6] = rhs(t_new, s_new) of the accepted step
            for j in range(N_STATE):
                K[0, j] = K[6, j]

    for j in range(N_STATE):
        s_out[j] = s[j]
    # samples beyond the last reached time (only on failure) stay NaN
    return status, min(n_events, events.shape[0]), n_steps, n_rejected
