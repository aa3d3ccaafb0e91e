"""heyoka.py contenders, written the way its documentation recommends.

* One ``taylor_adaptive`` per phase and configuration, built once (its LLVM JIT build is
  timed apart, ``build_s``) and reused: each pluck resets time, state and cooldowns.
* Both phases propagated over the sample grid with ``propagate_grid`` (whose first grid
  point must be the integrator's current time); summary-only runs use ``propagate_until``.
  No continuous-output object is built.
* Contact loss: a terminal ``t_event`` on delta = u - x, direction negative; the geometric
  exit u = w_d is a known time, asin(w_d/R)/omega, so it is a grid end, not an event.
* Two variants: ``pars`` (R, omega, eta, kappa, rho, theta_e, gamma as runtime parameters,
  one build serves every parameter set) and ``const`` (the numbers folded into the
  expressions: one build per parameter set, the fastest code heyoka can make).
* One thread: no ``parallel_mode``, no ensemble.
"""

from __future__ import annotations

import math
import time

import numpy as np

PAR_NAMES = ("R", "omega", "eta", "kappa", "rho", "theta_e", "gamma")


def _pars(p):
    return [p.R, p.omega, p.eta, p.kappa, p.rho, p.theta_e, p.gamma]


def _model(hy, p, variant, phi0=0.0, quadratures=False):
    """(contact system, free system, delta expression, state variables)."""
    if variant == "pars":
        R, om, eta, kap, rho, th, gam = (hy.par[i] for i in range(len(PAR_NAMES)))
    elif variant == "const":
        R, om, eta, kap, rho, th, gam = _pars(p)
    else:
        raise ValueError(variant)
    x, v, y = hy.make_vars("x", "v", "y")
    u = R * hy.sin(om * hy.time + phi0) if phi0 else R * hy.sin(om * hy.time)
    delta = u - x
    # the cubic term only when gamma may be non-zero (a user folding gamma = 0 drops it)
    cubic = gam * x * x * x if (variant == "pars" or p.gamma != 0.0) else 0.0
    acc = -eta * v - x - cubic + y
    y_rhs = -rho * y - th * v
    contact = [(x, v), (v, acc + kap * delta), (y, y_rhs)]
    free = [(x, v), (v, acc), (y, y_rhs)]
    if quadratures:  # impulse int f dt and load energy int (rho/theta_e) y^2 dt
        imp, load = hy.make_vars("impulse", "load")
        contact += [(imp, kap * delta), (load, rho / th * y * y)]
        free += [(imp, 0.0 * x), (load, rho / th * y * y)]
    return contact, free, delta


def _grid_phase(ta, t_eval, i, stop, x):
    """Propagate ``ta`` from its time to ``stop`` (or a terminal event) over the samples
    t_eval[i:] inside, writing x; returns the index of the first sample not written. The
    grid is strictly increasing from the current time, as propagate_grid requires."""
    t = ta.time
    while i < len(t_eval) and t_eval[i] <= t:  # samples at the start time: the state itself
        x[i] = ta.state[0]
        i += 1
    j = int(np.searchsorted(t_eval, stop, side="left"))
    rows = ta.propagate_grid(np.concatenate([[t], t_eval[i:j], [stop]]))[5]
    k = min(len(rows) - 1, j - i)
    x[i:i + k] = rows[1:k + 1, 0]
    i += k
    if ta.time >= stop:  # reached the end: samples at stop are the final state
        while i < len(t_eval) and t_eval[i] <= stop:
            x[i] = ta.state[0]
            i += 1
    return i


class HeyokaPluck:
    """A single pluck from rest (tau = 0 at first contact, phi0 = 0) by two integrators."""

    def __init__(self, p, tol, variant="pars", quadratures=False):
        import heyoka as hy

        self.hy, self.variant, self.tol = hy, variant, tol
        contact, free, delta = _model(hy, p, variant, quadratures=quadratures)
        n = len(contact)
        kw = {"tol": tol}
        if variant == "pars":
            kw["pars"] = _pars(p)
        loss = hy.t_event(delta, direction=hy.event_direction.negative)
        t0 = time.perf_counter()
        self.ta_c = hy.taylor_adaptive(contact, [0.0] * n, t_events=[loss], **kw)
        self.ta_f = hy.taylor_adaptive(free, [0.0] * n, **kw)
        self.build_s = time.perf_counter() - t0
        self.p = p

    def _reset(self, p):
        ta_c, ta_f = self.ta_c, self.ta_f
        if self.variant == "pars":
            ta_c.pars[:] = _pars(p)
            ta_f.pars[:] = _pars(p)
        elif p is not self.p:
            raise ValueError("the const variant is built for one parameter set")
        ta_c.time = 0.0
        ta_c.state[:] = 0.0
        ta_c.reset_cooldowns()

    def series(self, p, t_eval):
        """x on t_eval (t_eval[0] = 0, sorted) and the separation time."""
        self._reset(p)
        x = np.empty(len(t_eval))
        t_geo = math.asin(p.w_d / p.R) / p.omega
        i = _grid_phase(self.ta_c, t_eval, 0, t_geo, x)
        t_s = self.ta_c.time
        self.ta_f.time = t_s
        self.ta_f.state[:] = self.ta_c.state
        _grid_phase(self.ta_f, t_eval, i, t_eval[-1], x)
        return x, t_s

    def summary(self, p, t_end):
        """(separation time, release state, final state): propagate_until only."""
        self._reset(p)
        ta_c, ta_f = self.ta_c, self.ta_f
        ta_c.propagate_until(math.asin(p.w_d / p.R) / p.omega)
        t_s = ta_c.time
        release = ta_c.state.copy()
        ta_f.time = t_s
        ta_f.state[:] = release
        ta_f.propagate_until(t_end)
        return t_s, release, ta_f.state.copy()


class HeyokaPeriodic:
    """Periodic plucking from rest with the contact law of DESIGN.md, event-driven: a free
    integrator without events outside the zone, inside it a free integrator with a terminal
    event on delta rising (contact start) and a contact integrator with one on delta falling
    (loss); the zone entries and exits are known times (grid ends)."""

    def __init__(self, p, tol, variant="pars"):
        import heyoka as hy

        self.variant, self.p = variant, p
        contact, free, delta = _model(hy, p, variant, phi0=p.phi0)
        kw = {"tol": tol}
        if variant == "pars":
            kw["pars"] = _pars(p)
        up = hy.t_event(delta, direction=hy.event_direction.positive)
        down = hy.t_event(delta, direction=hy.event_direction.negative)
        t0 = time.perf_counter()
        self.ta_out = hy.taylor_adaptive(free, [0.0] * 3, **kw)
        self.ta_in = hy.taylor_adaptive(free, [0.0] * 3, t_events=[up], **kw)
        self.ta_c = hy.taylor_adaptive(contact, [0.0] * 3, t_events=[down], **kw)
        self.build_s = time.perf_counter() - t0

    def run(self, entries, exits, t_end, t_eval):
        """x on t_eval (sorted, from 0) and the number of contact episodes."""
        x = np.empty(len(t_eval))
        state = np.zeros(3)
        t, i = 0.0, 0  # current time and the next sample
        n_contacts = 0

        def go(ta, stop):
            nonlocal t, i, state
            ta.time = t
            ta.state[:] = state
            if ta.with_events:
                ta.reset_cooldowns()
            i = _grid_phase(ta, t_eval, i, stop, x)
            t, state = ta.time, ta.state.copy()
            return t < stop  # stopped by the event

        for a, b in zip(entries, exits, strict=True):
            if a >= t_end:
                break
            if a > t:
                go(self.ta_out, a)
            b = min(b, t_end)
            contact = False
            while t < b:
                if not go(self.ta_c if contact else self.ta_in, b):
                    break
                contact = not contact
                n_contacts += contact
        if t < t_end:
            go(self.ta_out, t_end)
        return x, n_contacts
