"""scipy contenders: ``solve_ivp`` as its documentation shows, ``t_eval`` for the samples and
a terminal event for the contact loss (DOP853 or RK45, tolerances rtol/atol)."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from plectrum.kernels.contact import geometric_separation_time, zone_passes


def _rhs(p):
    def rhs(t, s, contact):
        x, v, y = s
        f = p.kappa * (p.R * math.sin(p.omega * t + p.phi0) - x) if contact else 0.0
        return [v, -p.eta * v - x - p.gamma * x**3 + y + f, -p.rho * y - p.theta_e * v]
    return rhs


def _delta(p, direction):
    def delta(t, s, contact):
        return p.R * math.sin(p.omega * t + p.phi0) - s[0]
    delta.terminal, delta.direction = True, direction
    return delta


def _phase(rhs, p, t, s, stop, t_eval, i, contact, watch, rtol, atol, method, xs):
    """One solve_ivp call from (t, s) to ``stop`` or a terminal event, sampled on the samples
    t_eval[i:] up to stop; ``stop`` is appended to t_eval (and dropped) to get the end state.
    Returns (t, s, next sample index, event hit)."""
    j = int(np.searchsorted(t_eval, stop, side="left"))
    ev = _delta(p, -1 if contact else 1) if watch else None
    grid = np.append(t_eval[i:j], stop)
    sol = solve_ivp(rhs, (t, stop), s, method=method, t_eval=grid, events=ev,
                    args=(contact,), rtol=rtol, atol=atol)
    if sol.status == 1:  # stopped by the event: samples before it are valid
        if len(sol.t):
            xs.append(sol.y[0])
        return sol.t_events[0][0], sol.y_events[0][0], i + len(sol.t), True
    if j < len(t_eval) and t_eval[j] == stop:  # stop is itself a sample
        xs.append(sol.y[0])
        return stop, sol.y[:, -1], j + 1, False
    xs.append(sol.y[0, :-1])
    return stop, sol.y[:, -1], j, False


def single(p, t_eval, rtol, atol, method):
    """x on t_eval (t_eval[0] = 0 = first contact, phi0 = 0): contact until the loss event
    or the geometric exit, then free vibration."""
    rhs, xs = _rhs(p), []
    t, s, i, _ = _phase(rhs, p, 0.0, np.zeros(3), geometric_separation_time(p), t_eval, 0,
                        True, True, rtol, atol, method, xs)
    _phase(rhs, p, t, s, t_eval[-1], t_eval, i, False, False, rtol, atol, method, xs)
    return np.concatenate(xs)


def periodic(p, zone, revolutions, t_end, t_eval, rtol, atol, method="DOP853"):
    """Event-driven loop over the zone passes (the contact law of DESIGN.md): outside the zone
    free vibration; inside it a terminal event on delta rising (start) or falling (loss)."""
    rhs = _rhs(p)
    entries, exits = zone_passes(p, zone, 0.0, revolutions)
    xs, t, s, i = [], 0.0, np.zeros(3), 0

    def go(stop, contact, watch):
        nonlocal t, s, i
        t, s, i, hit = _phase(rhs, p, t, s, stop, t_eval, i, contact, watch, rtol, atol,
                              method, xs)
        return hit

    for a, b in zip(entries, exits, strict=True):
        if a >= t_end:
            break
        if a > t:
            go(a, False, False)
        b = min(b, t_end)
        contact = False
        while t < b and go(b, contact, True):
            contact = not contact
    if t < t_end:
        go(t_end, False, False)
    return np.concatenate(xs)
