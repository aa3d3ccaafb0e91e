"""The event-driven integration loop, entirely in numba.

A stepper is a pair of jitted functions (``prepare``, ``step``) reached through the registry
`plectrum.kernels.steppers` by its number (`plectrum.kernels.rk`: Dormand-Prince;
`plectrum.kernels.taylor`: Taylor); each owns its step-size control and leaves the step's dense
output in the workspace as a polynomial in theta = (t' - t)/h. The loop never asks which stepper it
runs. It

* lands exactly on the closed-form zone entry and exit times (never detects them) and applies
  the contact law of `plectrum.kernels.contact` there (`cross_boundaries`);
* inside a zone, checks the sign of delta at ``n_check`` interior points of every step (so two
  crossings inside one step are not missed, cf. scipy issue 9228), brackets the first switching
  crossing and finds it on the interpolant (`_scan_step`), then polishes it by Newton on
  real steps so the event time has the integrator's accuracy (`_polish_event`);
* tracks the peak contact force of each episode (`_peak_delta`);
* fills the requested output samples from the dense output (`_fill_samples`).

Nothing here calls back into Python.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit
from numba.extending import overload

from ..parameters import MODE_SLOTS, P_KAPPA, P_MODES, P_THETA
from . import circuit, steppers
from .circuit import (
    C_CAP,
    C_DIODE,
    C_KIND,
    C_LOAD,
    C_VOLTAGE,
    CS_BOUNDARY,
    CS_FIELDS,
    CS_PHASE,
    CS_SREF,
    G_DOWN,
    G_END,
    G_SWITCH,
    G_UP,
    STORAGE,
)
from .columns import (
    N_SAMPLE_COLS,
    S_FORCE,
    S_HARVESTED,
    S_IMPULSE,
    S_LOSS,
    S_STORAGE,
    S_V,
    S_X,
    S_Y,
    log_event,
)
from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    ZONE_ENTRY,
    ZONE_EXIT,
    contact_force,
    hidden_crossing,
    indentation,
    is_switch,
    plectrum_du,
    starts_at_entry,
)
from .metrics import at_least
from .model import I_DISS, I_IMPULSE, I_LOAD, IV, IX, IY, N_STATE, higher_modes, rhs
from .roots import (
    MAX_ITER,
    bracket_small,
    golden_start,
    golden_update,
    illinois_update,
    secant_point,
)
from .steppers import DP5, TAYLOR
from .workspace import CARRY, CARRY_NONE, CARRY_PENDING, CARRY_RESTART, KERNEL, new_workspace

__all__ = ["MAX_STEPS", "N_CHECK", "RUNNERS", "STATUS_EVENT_CAPACITY", "STATUS_MESSAGES",
           "STATUS_OK", "Options", "cross_boundaries", "next_boundary", "run", "run_with"]

STATUS_OK, STATUS_MAX_STEPS, STATUS_EVENT_CAPACITY, STATUS_STEP_TOO_SMALL = range(4)
STATUS_MESSAGES = ("ok", "maximum number of steps reached", "event log full",
                   "step size underflow")

LANDING_SLACK = 1.01  # a step ending within 1 % of a boundary is stretched onto it
MIN_STEP = 1e-14  # relative to max(1, |t|)
NEWTON_ITERS = 5
N_CHECK = 8  # sign checks of delta per step inside a zone
MAX_STEPS = 50_000_000

# Solver settings passed to run() as one tuple.
Options = namedtuple("Options", ["rtol", "atol", "n_check", "max_steps"])
Options.__doc__ = """The event loop's solver settings (`run`).

Attributes
----------
rtol : float
    Relative tolerance [ND].
atol : float
    Absolute tolerance, one value for x, v and y [W, W/T, V].
n_check : int
    Sign checks of delta per step inside a zone [ND] (``N_CHECK``).
max_steps : int
    Steps allowed, accepted and rejected [ND] (``MAX_STEPS``).
"""


@njit(cache=True)
def _poly_eval(poly, n_coef, j, theta):
    acc = poly[j, n_coef - 1]
    for k in range(n_coef - 2, -1, -1):
        acc = acc * theta + poly[j, k]
    return acc


@njit(cache=True)
def _poly_delta(theta, poly, n_coef, t, h, p):
    """delta = u - x at theta on the step's dense output."""
    return indentation(t + theta * h, _poly_eval(poly, n_coef, IX, theta), p)


@njit(cache=True)
def _poly_slope(theta, poly, n_coef, t, h, p):
    """d delta/dt = u' - v at theta on the step's dense output."""
    return plectrum_du(t + theta * h, p) - _poly_eval(poly, n_coef, IV, theta)


@njit(cache=True)
def _root_on_poly(poly, n_coef, t, h, p, a, fa, b, fb, slope=False):
    """theta of the zero of delta (or of its slope) in [a, b] (fa, fb of opposite sign), by
    Illinois."""
    side = 0
    for _ in range(MAX_ITER):
        c = secant_point(a, fa, b, fb)
        fc = (_poly_slope(c, poly, n_coef, t, h, p) if slope
              else _poly_delta(c, poly, n_coef, t, h, p))
        if fc == 0.0:
            return c
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, side, c, fc)
        if bracket_small(a, b, 4e-16):
            break
    return secant_point(a, fa, b, fb)


@njit(cache=True)
def _max_on_poly(poly, n_coef, t, h, p, a, b):
    """max of delta over theta in [a, b] (unimodal there), by golden section."""
    c, d = golden_start(a, b)
    fc = _poly_delta(c, poly, n_coef, t, h, p)
    fd = _poly_delta(d, poly, n_coef, t, h, p)
    for _ in range(MAX_ITER):
        if b - a < 1e-12:
            break
        a, b, c, d, fc, fd, x, is_c = golden_update(a, b, c, d, fc, fd)
        if is_c:
            fc = _poly_delta(x, poly, n_coef, t, h, p)
        else:
            fd = _poly_delta(x, poly, n_coef, t, h, p)
    return max(fc, fd)


@njit(cache=True, inline="always")
def _fill_samples(t_samples, isamp, t, h, t_new, poly, n_coef, in_contact, p, samples, c, cs):
    n = t_samples.shape[0]
    while isamp < n and t_samples[isamp] <= t_new:
        ts = t_samples[isamp]
        theta = 0.0 if h == 0.0 else (ts - t) / h
        x = _poly_eval(poly, n_coef, IX, theta)
        y = _poly_eval(poly, n_coef, IY, theta)
        samples[isamp, S_X] = x
        samples[isamp, S_V] = _poly_eval(poly, n_coef, IV, theta)
        samples[isamp, S_Y] = y
        samples[isamp, S_FORCE] = contact_force(ts, x, in_contact, p)
        samples[isamp, S_IMPULSE] = _poly_eval(poly, n_coef, I_IMPULSE, theta)
        samples[isamp, S_HARVESTED] = at_least(poly[I_LOAD, 0],
                                               _poly_eval(poly, n_coef, I_LOAD, theta))
        if not circuit.is_resistor(c):
            harvested, loss = circuit.running(c, cs, ts, x, y, p[P_THETA])
            samples[isamp, S_HARVESTED] += harvested
            samples[isamp, S_LOSS] = loss
            if c[C_KIND] == STORAGE:
                samples[isamp, S_STORAGE] = circuit.storage_voltage(c, cs, ts, y)
        for j in range(N_STATE, poly.shape[0]):  # the higher modes' (q_i, q_i')
            samples[isamp, N_SAMPLE_COLS + j - N_STATE] = _poly_eval(poly, n_coef, j, theta)
        if isamp > 0:  # a non-decreasing total: the dense output's rounding cannot dip it
            samples[isamp, S_HARVESTED] = at_least(samples[isamp - 1, S_HARVESTED],
                                                   samples[isamp, S_HARVESTED])
        isamp += 1
    return isamp


@njit(cache=True)
def _curvature_peak(poly, n_coef, p, n_check, theta_end, best, g):
    """max(best, the largest |clamp curvature| on [0, theta_end] of the step): the curvature
    x + sum (c_i - phi_i) q_i (= sum c_i q_i, `plectrum.modes`) as one polynomial g, checked
    at n_check points and refined by golden section around the largest."""
    nm = higher_modes(p)
    for k in range(n_coef):
        acc = poly[IX, k]
        for i in range(nm):
            b = P_MODES + 1 + MODE_SLOTS * i
            acc += (p[b + 4] - p[b + 2]) * poly[N_STATE + 2 * i, k]
        g[k] = acc
    i_best, v_best = 0, -1.0
    for i in range(n_check + 1):
        v = abs(_horner(g, n_coef, min(i / n_check, theta_end)))
        if v > v_best:
            i_best, v_best = i, v
    lo = max(i_best - 1, 0) / n_check
    hi = min(min(i_best + 1, n_check) / n_check, theta_end)
    if hi > lo:
        a, b = lo, hi
        c, d = golden_start(a, b)
        fc, fd = abs(_horner(g, n_coef, c)), abs(_horner(g, n_coef, d))
        for _ in range(MAX_ITER):
            if b - a < 1e-12:
                break
            a, b, c, d, fc, fd, x, is_c = golden_update(a, b, c, d, fc, fd)
            if is_c:
                fc = abs(_horner(g, n_coef, x))
            else:
                fd = abs(_horner(g, n_coef, x))
        v_best = max(v_best, fc, fd)
    return max(best, v_best)


@njit(cache=True, inline="always")
def _horner(g, n_coef, theta):
    acc = g[n_coef - 1]
    for k in range(n_coef - 2, -1, -1):
        acc = acc * theta + g[k]
    return acc


@njit(cache=True, inline="always")
def _guard_on_poly(c, cs, which, poly, n_coef, t, h, theta, theta_e):
    return circuit.guard(c, cs, which, t + theta * h, _poly_eval(poly, n_coef, IV, theta),
                         _poly_eval(poly, n_coef, IY, theta), theta_e)


@njit(cache=True)
def _guard_root(c, cs, which, poly, n_coef, t, h, a, fa, b, fb, theta_e):
    """theta of the guard's zero in [a, b] (fa > 0 >= fb), by Illinois."""
    side = 0
    for _ in range(MAX_ITER):
        m = secant_point(a, fa, b, fb)
        fm = _guard_on_poly(c, cs, which, poly, n_coef, t, h, m, theta_e)
        if fm == 0.0:
            return m
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, side, m, fm)
        if bracket_small(a, b, 4e-16):
            break
    return secant_point(a, fa, b, fb)


@njit(cache=True, inline="always")
def _crossed(g_prev, g, first, boundary):
    """A guard positive while its phase lasts falls to <= 0 (or, on the boundary at rest,
    leaves 0 downwards on the first interval): (crossed, at theta_prev exactly)."""
    if g_prev > 0.0 and g <= 0.0:
        return True, False
    if boundary and first and g_prev == 0.0 and g < 0.0:
        return True, True
    return False, False


@njit(cache=True, inline="always")
def _guards_stay_positive(poly, n_coef, c, cs, up, down, end, sw, gu, gd, ge, gs, d_thr,
                          theta_e):
    """No active guard can reach 0 in the step: each guard's value at theta = 0 exceeds the
    largest change the step's polynomials allow, |P(theta) - P(0)| <= sum_k>=1 |c_k| on
    [0, 1] (d_thr <= 0: the storage threshold's fall over the step). Most steps away from
    an event end here, without the n_check-point scan."""
    ry = rv = 0.0
    for k in range(1, n_coef):
        ry += abs(poly[IY, k])
        rv += abs(poly[IV, k])
    if up and gu + d_thr - ry <= 0.0:
        return False
    if down and gd + d_thr - ry <= 0.0:
        return False
    if sw and gs - rv <= 0.0:
        return False
    if end:
        change = rv
        if c[C_KIND] == STORAGE:
            change = c[C_CAP] * theta_e * rv + c[C_LOAD] * ry
        if ge - change <= 0.0:
            return False
    return True


@njit(cache=True, inline="always")
def _poly_at_points(poly, n_coef, j, n_check, out):
    """Component j of the dense output at theta = i / n_check, i = 0..n_check, into out: one
    Horner recurrence for all points at once (independent chains the CPU overlaps)."""
    top = poly[j, n_coef - 1]
    for i in range(n_check + 1):
        out[i] = top
    for k in range(n_coef - 2, -1, -1):
        ck = poly[j, k]
        for i in range(n_check + 1):
            out[i] = out[i] * (i / n_check) + ck


@njit(cache=True)
def _circuit_scan(poly, n_coef, t, h, c, cs, theta_max, n_check, theta_e, buf):
    """The first of the phase's guards (circuit.guards) to fall to <= 0 on the step's dense
    output before theta_max, checked at n_check points: (found, theta, which). y and x' are
    evaluated once per point for every guard (into the scratch rows ``buf``); a blocked
    storage capacitor's decaying threshold by one exponential per step."""
    mask = circuit.guards(c, cs)
    up, down = (mask >> G_UP) & 1, (mask >> G_DOWN) & 1
    end, sw = (mask >> G_END) & 1, (mask >> G_SWITCH) & 1
    decay, ys = 1.0, 0.0
    thr = c[C_VOLTAGE] + c[C_DIODE]
    if c[C_KIND] == STORAGE and cs[CS_PHASE] == 0.0:
        ys = circuit.storage_voltage(c, cs, t, 0.0)
        if c[C_LOAD] != 0.0:
            decay = math.exp(-c[C_LOAD] / c[C_CAP] * h / n_check)
        thr = ys + c[C_DIODE]
    y, v = poly[IY, 0], poly[IV, 0]
    gu, gd = thr - y, thr + y
    ge = circuit.guard(c, cs, G_END, t, v, y, theta_e) if end else 0.0
    gs = cs[CS_SREF] * v
    boundary = cs[CS_BOUNDARY] != 0.0
    if not boundary and _guards_stay_positive(poly, n_coef, c, cs, up, down, end, sw, gu, gd,
                                              ge, gs, thr * decay**n_check - thr, theta_e):
        return False, 1.0, -1
    ys_buf, vs_buf = buf[0], buf[1]
    _poly_at_points(poly, n_coef, IY, n_check, ys_buf)
    if end or sw:
        _poly_at_points(poly, n_coef, IV, n_check, vs_buf)
    th_prev = 0.0
    for i in range(1, n_check + 1):
        if th_prev >= theta_max:
            break
        th = i / n_check
        y = ys_buf[i]
        v = vs_buf[i] if end or sw else 0.0
        if decay != 1.0:
            ys *= decay
            thr = ys + c[C_DIODE]
        best, which = 2.0, -1
        for w in range(4):
            if w == G_UP and up:
                g_prev, g = gu, thr - y
                gu = g
            elif w == G_DOWN and down:
                g_prev, g = gd, thr + y
                gd = g
            elif w == G_END and end:
                g_prev, g = ge, circuit.guard(c, cs, G_END, t + th * h, v, y, theta_e)
                ge = g
            elif w == G_SWITCH and sw:
                g_prev, g = gs, cs[CS_SREF] * v
                gs = g
            else:
                continue
            hit, at_start = _crossed(g_prev, g, i == 1, boundary and w != G_END
                                     and w != G_SWITCH)
            if hit:
                root = th_prev if at_start else _guard_root(c, cs, w, poly, n_coef, t, h,
                                                            th_prev, g_prev, th, g, theta_e)
                if root < best:
                    best, which = root, w
        if which >= 0:
            if best <= theta_max:
                return True, best, which
            return False, 1.0, -1
        th_prev = th
    return False, 1.0, -1


@njit(cache=True)
def _locate_guard(stepper, t, s, h, theta, in_contact, p, ws, opts, c, cs, which, n_coef):
    """The state at a circuit event theta of the step from (t, s) of size h into ws.s_new:
    (event time, the step size ws.poly is scaled by, its coefficients). A Taylor step's
    dense output is its own series, so the event state is the polynomial at theta (a real
    step to it would recompute the same series); rk's dense output is of lower order than
    its step, so its event is polished by Newton on real steps. theta = 0 (on the boundary
    from the start): no step."""
    s_new, poly = ws.s_new, ws.poly
    if theta <= 0.0:
        for j in range(s.shape[0]):
            s_new[j] = s[j]
        return t, 0.0, n_coef
    if stepper == TAYLOR:
        for j in range(s.shape[0]):
            s_new[j] = _poly_eval(poly, n_coef, j, theta)
        return t + theta * h, h, n_coef
    h_ev, n_coef = _polish_guard(stepper, t, s, h, theta, in_contact, p, ws, opts, c, cs,
                                 which)
    return t + h_ev, h_ev, n_coef


@njit(cache=True)
def _polish_guard(stepper, t, s, h, theta, in_contact, p, ws, opts, c, cs, which):
    """Newton on real steps from (t, s): the guard -> 0 to the integrator's accuracy, the
    rate from the right-hand side. Leaves the step in the workspace; returns (h_ev, n_coef)."""
    h_ev = theta * h
    n_coef = 0
    th = p[P_THETA]
    for it in range(NEWTON_ITERS):
        _, n_coef, h_ev, _ = steppers.step_call(stepper, t, s, h_ev, in_contact, p, ws,
                                                opts.rtol, opts.atol)
        if it == NEWTON_ITERS - 1:
            break
        sn = ws.s_new
        g = circuit.guard(c, cs, which, t + h_ev, sn[IV], sn[IY], th)
        rhs(t + h_ev, sn, in_contact, p, ws.f1)
        rate = circuit.guard_rate(c, cs, which, t + h_ev, sn[IV], sn[IY], ws.f1[IV],
                                  ws.f1[IY], th)
        if rate == 0.0:
            break
        dh = -g / rate
        if abs(dh) <= 1e-15 * max(1.0, abs(t + h_ev)) or h_ev + dh <= 0.0:
            break
        h_ev = min(h_ev + dh, h)
    return h_ev, n_coef


@njit(cache=True)
def _scan_events(poly, n_coef, t, h, x_end, t_new, in_zone, in_contact, p, opts, c, cs,
                 with_circuit, max_force, buf):
    """The first event of a step: a contact switch (in the zone) or a circuit guard, and the
    episode's peak force up to it. Returns (switched, theta, which guard or -1, max_force)."""
    switched = False
    theta = 1.0
    i_best = 0
    if in_zone:
        switched, theta, i_best = _scan_step(poly, n_coef, t, h, indentation(t_new, x_end, p),
                                             in_contact, p, opts.n_check)
    which = -1
    if with_circuit:
        found, theta_c, which_c = _circuit_scan(poly, n_coef, t, h, c, cs, theta,
                                                opts.n_check, p[P_THETA], buf)
        if found and (not switched or theta_c < theta):
            switched, theta, which = False, theta_c, which_c
    if in_zone and in_contact:
        peak = _peak_delta(poly, n_coef, t, h, p, opts.n_check, i_best, theta)
        max_force = max(max_force, p[P_KAPPA] * peak)
    return switched, theta, which, max_force


@njit(cache=True)
def _log_switch(switched, which, t, s, in_contact, p, ws, c, cs, events, n_events, zone,
                max_force, with_circuit):
    """Apply and log the step's event at (t, s): a contact switch (zone updated) or the
    circuit event ``which``. Returns the new event count."""
    if not switched:
        return circuit.apply_event(which, t, s, in_contact, p, ws.f1, c, cs, events, n_events,
                                   zone[2])
    kind = CONTACT_LOSS if in_contact else CONTACT_START
    n0 = n_events
    n_events = log_event(events, n_events, kind, t, zone[2], s,
                         max_force if in_contact else 0.0)
    if with_circuit:
        circuit.patch_events(events, n0, n_events, c, cs, t, s, p[P_THETA])
    zone[1] = 0 if in_contact else 1
    return n_events


@njit(cache=True, inline="always")
def cross_boundaries(t, s, p, t_end, entries, exits, zone, events, n_events, max_force):
    """Apply the zone boundaries that sit at t. ``zone`` = [in_zone, in_contact, cur, nxt]
    (updated in place). Returns (n_events, contact state changed)."""
    changed = False
    if zone[0] and t >= exits[zone[2]]:
        if zone[1]:
            n_events = log_event(events, n_events, CONTACT_GEOMETRIC, t, zone[2], s, max_force)
            zone[1] = 0
            changed = True
        n_events = log_event(events, n_events, ZONE_EXIT, t, zone[2], s, 0.0)
        zone[0] = 0
    nxt = zone[3]
    if not zone[0] and nxt < entries.shape[0] and t >= entries[nxt] and entries[nxt] < t_end:
        zone[2] = nxt
        zone[3] = nxt + 1
        zone[0] = 1
        n_events = log_event(events, n_events, ZONE_ENTRY, t, nxt, s, 0.0)
        if starts_at_entry(t, s[IX], s[IV], p):
            zone[1] = 1
            changed = True
            n_events = log_event(events, n_events, CONTACT_START, t, nxt, s, 0.0)
    return n_events, changed


@njit(cache=True, inline="always")
def next_boundary(zone, entries, exits, t_end):
    """The next zone boundary (or t_end) the integration lands on."""
    if zone[0]:
        return min(exits[zone[2]], t_end)
    if zone[3] < entries.shape[0]:
        return min(entries[zone[3]], t_end)
    return t_end


@njit(cache=True, inline="always")
def _attempt(step, t, s, h, t_b, in_contact, p, ws, opts, n_tried):
    """Steps from (t, s) towards t_b with the stepper's ``step`` function until one is
    accepted. Returns (status, h_done, h_next, landing, n_coef, n_accepted, n_rejected)."""
    n_rej = 0
    while True:
        if n_tried + n_rej >= opts.max_steps:
            return STATUS_MAX_STEPS, 0.0, h, False, 0, 0, n_rej
        h_try = h
        landing = t + LANDING_SLACK * h_try >= t_b
        if landing:
            h_try = t_b - t
        elif h_try <= MIN_STEP * max(1.0, abs(t)):
            return STATUS_STEP_TOO_SMALL, 0.0, h, False, 0, 0, n_rej
        err, n_coef, h_done, h_next = step(t, s, h_try, in_contact, p, ws, opts.rtol,
                                           opts.atol)
        if err <= 1.0:
            landing = landing and h_done == h_try
            return STATUS_OK, h_done, max(h_next, h) if landing else h_next, landing, n_coef, \
                1, n_rej
        n_rej += 1
        h = h_next


@njit(cache=True)
def _scan_step(poly, n_coef, t, h, d_end, in_contact, p, n_check):
    """Sign of delta at n_check points of the step: (switched, theta of the first switching
    crossing, index of the largest delta among the points).

    Two crossings between neighbouring points leave their signs equal; the slope of delta
    (u' - v, also on the dense output) changing sign there flags them: a dip below zero
    between non-negative points or, out of contact, a hump above zero between negative ones.
    A long Taylor step over a slow pluck's chatter would otherwise miss re-contacts."""
    d_prev = indentation(t, poly[IX, 0], p)
    s_prev = _poly_slope(0.0, poly, n_coef, t, h, p)
    th_prev = 0.0
    d_best, i_best = d_prev, 0
    for i in range(1, n_check + 1):
        th = i / n_check
        d = d_end if i == n_check else _poly_delta(th, poly, n_coef, t, h, p)
        sl = _poly_slope(th, poly, n_coef, t, h, p)
        if in_contact and d > d_best:
            d_best, i_best = d, i
        if is_switch(d_prev, d, in_contact):
            if d == 0.0:
                return True, th, i_best
            return True, _root_on_poly(poly, n_coef, t, h, p, th_prev, d_prev, th, d), i_best
        dip, hump = hidden_crossing(d_prev, d, s_prev, sl, in_contact)
        if dip or hump:
            tm = _root_on_poly(poly, n_coef, t, h, p, th_prev, s_prev, th, sl, True)
            dm = _poly_delta(tm, poly, n_coef, t, h, p)
            if dip and dm < 0.0:
                if in_contact:
                    return True, _root_on_poly(poly, n_coef, t, h, p, th_prev,
                                               max(d_prev, 1e-300), tm, dm), i_best
                return True, _root_on_poly(poly, n_coef, t, h, p, tm, dm, th, d), i_best
            if hump and dm >= 0.0:
                return True, _root_on_poly(poly, n_coef, t, h, p, th_prev, d_prev, tm, dm), \
                    i_best
        d_prev, s_prev, th_prev = d, sl, th
    return False, 1.0, i_best


@njit(cache=True)
def _peak_delta(poly, n_coef, t, h, p, n_check, i_best, theta_end):
    """Largest delta on [0, theta_end] of the step: golden section in the cells around the
    best check point (an end point too: the peak may sit just inside)."""
    lo = max(i_best - 1, 0) / n_check
    hi = min(min(i_best + 1, n_check) / n_check, theta_end)
    best = _poly_delta(min(i_best / n_check, theta_end), poly, n_coef, t, h, p)
    if hi > lo:
        best = max(best, _max_on_poly(poly, n_coef, t, h, p, lo, hi))
    return best


@njit(cache=True)
def _polish_event(stepper, t, s, h, theta, in_contact, p, ws, opts):
    """Newton on real steps from (t, s): delta(t + h_ev) -> 0 to the integrator's accuracy.
    Leaves the step to the event in the workspace; returns (h_ev, n_coef)."""
    h_ev = theta * h
    n_coef = 0
    for it in range(NEWTON_ITERS):
        _, n_coef, h_ev, _ = steppers.step_call(stepper, t, s, h_ev, in_contact, p, ws,
                                                opts.rtol, opts.atol)
        if it == NEWTON_ITERS - 1:
            break
        d_ev = indentation(t + h_ev, ws.s_new[IX], p)
        rate = plectrum_du(t + h_ev, p) - ws.s_new[IV]
        if rate == 0.0:
            break
        dh = -d_ev / rate
        if abs(dh) <= 1e-15 * max(1.0, abs(t + h_ev)) or h_ev + dh <= 0.0:
            break
        h_ev = min(h_ev + dh, h)
    return h_ev, n_coef


@njit(cache=True)
def run_with(stepper, opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples, events,
             s_out, c_out):
    """Integrate from (t0, s0) to t_end through the zone passes [entries[i], exits[i]] with
    the stepper number ``stepper`` (`plectrum.kernels.steppers`), a compile-time constant:
    jitted callers pass a name imported from it (``from .steppers import TAYLOR``; an attribute
    read, ``steppers.TAYLOR``, is not a compile-time constant to numba), and the interface
    circuit ``c`` (`plectrum.circuits.circuit_array`). Returns (status, n_events,
    n_steps, n_rejected); the final state is written to s_out (its load energy: the harvested
    energy, circuit energies included; with the beam's modes in p and one more entry, that
    entry gets the largest |clamp curvature| of the run, `_curvature_peak`) and the final
    circuit state to c_out
    (`plectrum.kernels.circuit.CS_FIELDS`; harvested and loss: the circuit's totals
    outside the load quadrature, ys0: the final storage voltage); samples beyond the last
    reached time stay as they were."""
    zone = np.array([0, 0, -1, 0])  # in_zone, in_contact, current pass, next pass
    cs = np.zeros(len(CS_FIELDS))
    return _loop(stepper, opts, p.copy(), c, s0.copy(), t0, t_end, entries, exits, t_samples,
                 samples, events, s_out, c_out, cs, new_workspace(s0.shape[0]), zone)


@njit(cache=True)
def _run_dp5(opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples, events, s_out,
             c_out):
    return run_with(DP5, opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples,
                    events, s_out, c_out)


@njit(cache=True)
def _run_taylor(opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples, events, s_out,
                c_out):
    return run_with(TAYLOR, opts, p, c, s0, t0, t_end, entries, exits, t_samples,
                    samples, events, s_out, c_out)


# stepper number -> its compiled entry point (one loop per stepper, compiled on first use)
RUNNERS = {DP5: _run_dp5, TAYLOR: _run_taylor}


def run(stepper, opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples, events, s_out,
        c_out):
    """`run_with` from Python, with the stepper number given at run time (a key of
    `RUNNERS`): only the loop of that stepper is compiled.

    Integrates from (t0, s0) to t_end through the zone passes, the piezo loaded by the
    circuit ``c``; the caller allocates every output array (``simulate.integrate``).

    Parameters
    ----------
    stepper : int
        The stepper number, a key of ``RUNNERS`` (``steppers.DP5``, ``steppers.TAYLOR``) [ND].
    opts : Options
        (rtol [ND], atol [W, W/T, V], n_check [ND], max_steps [ND]).
    p : numpy.ndarray
        The kernel parameter array (``Parameters.kernel_array``) [ND]; copied.
    c : numpy.ndarray
        The circuit array (``plectrum.circuits.circuit_array``) [ND].
    s0 : numpy.ndarray
        The state at t0 (x [W], v [W/T], y [V], impulse [W/T], work, dissipation and
        harvested energy [E]); copied.
    t0 : float
        Start of the run [T].
    t_end : float
        End of the run [T].
    entries, exits : numpy.ndarray
        Zone entry and exit times of each pass [T].
    t_samples : numpy.ndarray
        Sorted sample times [T].
    samples : numpy.ndarray
        Output, one row per sample time, columns ``columns.SAMPLE_COLUMNS`` [ND]; rows past
        the last time reached stay as they were.
    events : numpy.ndarray
        Output, the event log, columns ``columns.EVENT_COLUMNS`` [ND]; its rows are its
        capacity.
    s_out : numpy.ndarray
        Output, the final state [ND] (as s0; its load energy is the harvested energy,
        circuit energies included).
    c_out : numpy.ndarray
        Output, the final circuit state, fields ``circuit.CS_FIELDS`` [ND].

    Returns
    -------
    tuple of int
        (status, n_events, n_steps, n_rejected) [ND]: status indexes ``STATUS_MESSAGES``
        (``STATUS_EVENT_CAPACITY``: the log was too small, retry with more rows), n_events
        the rows written (at most the capacity), and the accepted and rejected steps.
    """
    return RUNNERS[stepper](opts, p, c, s0, t0, t_end, entries, exits, t_samples, samples,
                            events, s_out, c_out)


@njit(cache=True)
def _finish(c, cs, t, s, p, s_out, c_out, tracking, peak):
    """The run's final state and circuit state (`circuit.finish`) and, tracked and asked for
    by one more entry of s_out, the clamp curvature's peak there."""
    circuit.finish(c, cs, t, s, p, s_out, c_out)
    if tracking and s_out.shape[0] > s.shape[0]:
        s_out[s.shape[0]] = peak


def _loop(stepper, opts, p, c, s, t0, t_end, entries, exits, t_samples, samples, events, s_out,
          c_out, cs, ws, zone):
    """run_with()'s loop, on arrays it allocated (no reference counts: workspace.KERNEL);
    jitted code only. Compiled once per stepper: see `_loop_for`."""
    raise NotImplementedError("engine._loop is callable from jitted code only")


@overload(_loop, prefer_literal=True, jit_options=KERNEL)
def _loop_for(stepper, opts, p, c, s, t0, t_end, entries, exits, t_samples, samples, events,
              s_out, c_out, cs, ws, zone):
    """The loop for the stepper number ``stepper`` (a numba literal), whose ``prepare`` and
    ``step`` numba inlines as free variables (no call per step; an ``inline="always"``
    overload on the step compiled ~6 s slower). A circuit's guards join every step's scan."""
    prepare, step = steppers.pair(stepper)

    def impl(stepper, opts, p, c, s, t0, t_end, entries, exits, t_samples, samples, events,
             s_out, c_out, cs, ws, zone):
        poly, s_new, flags = ws.poly, ws.s_new, ws.flags
        t = t0
        n_events = n_steps = n_rejected = 0
        max_force = h = 0.0
        status = STATUS_OK
        with_circuit = not circuit.is_resistor(c)
        theta_e = p[P_THETA]
        tracking = p.shape[0] > P_MODES  # a run given modes: the clamp curvature's peak
        peak = 0.0
        if with_circuit:
            circuit.start_state(p, c, cs, t, s[IX], s[IV], s[IY])
        for j in range(s.shape[0]):  # (a slice assignment would need the runtime)
            poly[j, 0] = s[j]
        isamp = _fill_samples(t_samples, 0, t, 0.0, t, poly, 1, False, p, samples, c, cs)
        flags[CARRY] = CARRY_NONE
        while True:
            n0 = n_events
            n_events, changed = cross_boundaries(t, s, p, t_end, entries, exits, zone, events,
                                                  n_events, max_force)
            if with_circuit and n_events > n0:
                circuit.patch_events(events, n0, n_events, c, cs, t, s, theta_e)
            if changed:
                flags[CARRY] = CARRY_NONE
                max_force = 0.0
            if n_events > events.shape[0]:
                status = STATUS_EVENT_CAPACITY
                break
            if t >= t_end:
                break
            in_contact = zone[1] == 1
            t_b = next_boundary(zone, entries, exits, t_end)
            h = prepare(t, s, h, in_contact, p, ws, opts.rtol, opts.atol, t_end - t0)
            status, h_used, h, landing, n_coef, n_acc, n_rej = _attempt(
                step, t, s, h, t_b, in_contact, p, ws, opts, n_steps + n_rejected)
            n_steps += n_acc
            n_rejected += n_rej
            if status != STATUS_OK:
                break
            t_new = t_b if landing else t + h_used
            switched, theta, which, max_force = _scan_events(
                poly, n_coef, t, h_used, s_new[IX], t_new, zone[0] == 1, in_contact, p, opts,
                c, cs, with_circuit, max_force, ws.series)
            if switched:
                h_used, n_coef = _polish_event(stepper, t, s, h_used, theta, in_contact, p,
                                               ws, opts)
                t_new = t + h_used
            elif which >= 0:
                t_new, h_used, n_coef = _locate_guard(stepper, t, s, h_used, theta, in_contact,
                                                      p, ws, opts, c, cs, which, n_coef)
            isamp = _fill_samples(t_samples, isamp, t, h_used, t_new, poly, n_coef, in_contact,
                                  p, samples, c, cs)
            if tracking:
                peak = _curvature_peak(poly, n_coef, p, opts.n_check,
                                       1.0 if h_used == 0.0 else (t_new - t) / h_used, peak,
                                       ws.series[3])
            t = t_new
            for j in (I_LOAD, I_DISS):  # integrals of squares: a step adds >= 0 (metrics)
                s_new[j] = at_least(s[j], s_new[j])
            for j in range(s.shape[0]):
                s[j] = s_new[j]
            flags[CARRY] = CARRY_PENDING
            if switched or which >= 0:
                # a contact switch restarts the stepper; a circuit event keeps its step size
                flags[CARRY] = CARRY_NONE if switched else CARRY_RESTART
                n_events = _log_switch(switched, which, t, s, in_contact, p, ws, c, cs,
                                       events, n_events, zone, max_force, with_circuit)
                if switched:
                    max_force = 0.0
            if with_circuit and which < 0 and cs[CS_SREF] == 0.0 and s[IV] != 0.0:
                cs[CS_SREF] = math.copysign(1.0, s[IV])  # x' has left rest: the switch arms
        _finish(c, cs, t, s, p, s_out, c_out, tracking, peak)
        return status, min(n_events, events.shape[0]), n_steps, n_rejected

    return impl
