"""The paper's two-stage MDTM as an event-driven run: one Laplace-Pade closed form per phase.

A release phase is one closed form from its start (rest, or a separation) until the next
contact, however many passes that spans; a contact phase is one closed form from the plucking
time (eqs. 23-25). Plucking times and separations follow the contact law of
`plectrum.kernels.contact`, searched on the closed forms by `plectrum.kernels.closedform`.
"""

from __future__ import annotations

import math

import numpy as np

from ..parameters import Parameters
from .closedform import ClosedForm, gauss_legendre
from .columns import N_SAMPLE_COLS, S_FORCE, S_HARVESTED, S_IMPULSE, S_V, S_X, S_Y
from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    ZONE_ENTRY,
    ZONE_EXIT,
    geometric_separation_time,
    plectrum_displacement,
    starts_at_entry,
)
from .metrics import closed_form_impulse, nonneg
from .model import N_STATE
from .pade import phase_closed_forms
from .trajectory import Trajectory

__all__ = ["mdtm_run", "mdtm_single_pluck"]


def _state(cx: ClosedForm, cy: ClosedForm, t) -> np.ndarray:
    return np.array([cx(t)[0], cx.derivative(t)[0], cy(t)[0]])


class _Run:
    """Accumulates samples, events and the running quadratures of one MDTM run."""

    def __init__(self, params: Parameters, t_samples):
        self.p = params
        self.p_arr = params.kernel_array()
        self.t = np.asarray(t_samples, dtype=float)
        self.samples = np.full((len(self.t), N_SAMPLE_COLS), np.nan)
        self.events = []
        self.phases = []
        self.impulse = self.work = self.dissipated = self.harvested = 0.0

    def impulse_between(self, cx: ClosedForm, t0, t1):
        """Impulse of the contact phase cx from t0 to each t1 (an array)."""
        t1 = np.atleast_1d(np.asarray(t1, dtype=float))
        return closed_form_impulse(self.p_arr, t0, t1, cx.integral(t1))

    def close_phase(self, cx, cy, contact, t_stop):
        """Sample the phase on (its start, t_stop] and add its quadratures to the totals."""
        p, t0 = self.p, cx.t0
        m = (self.t <= t_stop) if not self.phases else (self.t > t0) & (self.t <= t_stop)
        tt = self.t[m]
        x, v, _ = cx.samples(tt, square=False)
        y, _, q = cy.samples(tt)
        ratio = p.rho / p.theta_e
        self.samples[m, S_X], self.samples[m, S_V], self.samples[m, S_Y] = x, v, y
        # integrals of squares: a phase adds >= 0 even where rounding says less (metrics.nonneg)
        self.samples[m, S_HARVESTED] = self.harvested + ratio * np.maximum(q, 0.0)
        if contact:
            self.samples[m, S_FORCE] = p.kappa * (plectrum_displacement(tt, p) - x)
            self.samples[m, S_IMPULSE] = self.impulse + self.impulse_between(cx, t0, tt)
            self.impulse += float(self.impulse_between(cx, t0, t_stop)[0])
            self.work += gauss_legendre(
                lambda s_: p.kappa * (plectrum_displacement(s_, p) - cx(s_)) * cx.derivative(s_),
                t0, t_stop)
        else:
            self.samples[m, S_FORCE] = 0.0
            self.samples[m, S_IMPULSE] = self.impulse
        self.dissipated += p.eta * nonneg(
            gauss_legendre(lambda s_: cx.derivative(s_) ** 2, t0, t_stop))
        self.harvested += ratio * nonneg(float(cy.square_integral(t_stop)[0]))
        self.phases.append((t0, t_stop, contact, cx, cy))

    def log(self, kind, t, k, state, max_force=0.0):
        self.events.append([kind, t, k, *state, self.impulse, self.work, self.dissipated,
                            self.harvested, max_force, math.nan, math.nan])  # no circuit


def _contact_episode(run: _Run, release, start, t_out, k, M, order):
    """Close the release at ``start``, run one contact phase; return (next release, kind)."""
    cx, cy = release
    run.close_phase(cx, cy, False, start)
    state = _state(cx, cy, start)
    run.log(CONTACT_START, start, k, state)
    ccx, ccy = phase_closed_forms(run.p, start, state, True, M, order)
    end = ccx.first_switch(run.p_arr, start, t_out, True)
    kind = CONTACT_LOSS if end is not None else CONTACT_GEOMETRIC
    end = end if end is not None else t_out
    max_force = run.p.kappa * ccx.max_indentation(run.p_arr, start, end)
    run.close_phase(ccx, ccy, True, end)
    state = _state(ccx, ccy, end)
    run.log(kind, end, k, state, max_force)
    return phase_closed_forms(run.p, end, state, False, M, order), kind, end


def mdtm_run(params: Parameters, entries, exits, t_end, t_samples, M=5, order=None):
    """MDTM from rest at t = 0 through the zone passes (entries[i], exits[i]) to t_end.

    Parameters
    ----------
    params : Parameters
        The model [ND] (resistive load).
    entries, exits : array_like of float
        Zone entry and exit times of each pass, increasing [T]; passes from t_end on are
        skipped, an exit past t_end is cut to it.
    t_end : float
        End of the run [T].
    t_samples : array_like of float
        Sorted sample times [T].
    M : int, default 5
        Pade denominator degree [ND]: type [M-1/M], at most M poles per closed form.
    order : int, optional
        Order of each phase's DTM series [ND]; default 2 M + 4.

    Returns
    -------
    Trajectory
        The run, method "mdtm" [ND]; its ``closed_forms`` holds every phase's closed forms
        (x [W], y [V]).
    """
    run = _Run(params, t_samples)
    release = phase_closed_forms(params, 0.0, np.zeros(3), False, M, order)
    for k, (t_in, t_out) in enumerate(zip(entries, exits, strict=True)):
        if t_in >= t_end:
            break
        t_out = min(t_out, t_end)
        state = _state(*release, t_in)
        run.log(ZONE_ENTRY, t_in, k, state)
        if starts_at_entry(t_in, state[0], state[1], run.p_arr):
            start = t_in
        else:
            start = release[0].first_switch(run.p_arr, t_in, t_out, False)
        while start is not None:
            release, kind, end = _contact_episode(run, release, start, t_out, k, M, order)
            if kind == CONTACT_GEOMETRIC:
                break
            start = release[0].first_switch(run.p_arr, end, t_out, False)
        run.log(ZONE_EXIT, t_out, k, _state(*release, t_out))
    run.close_phase(*release, False, t_end)
    final = np.zeros(N_STATE)
    final[:3] = _state(*release, t_end)
    final[3:] = run.impulse, run.work, run.dissipated, run.harvested
    return Trajectory(params, "mdtm", run.t, run.samples, np.array(run.events, dtype=float),
                      final, float(t_end), 0, 0, _closed_forms(run.phases))


def _closed_forms(phases) -> dict:
    """The phases, and the first contact and the release after it by name (Fig. 2)."""
    closed = {"phases": phases}
    contact = [ph for ph in phases if ph[2]]
    if contact:
        closed.update(contact_x=contact[0][3], contact_y=contact[0][4])
        after = [ph for ph in phases if not ph[2] and ph[0] >= contact[0][1]]
        if after:
            closed.update(release_x=after[0][3], release_y=after[0][4])
    return closed


def mdtm_single_pluck(params: Parameters, t_end, t_samples, M=5, order=None):
    """The paper's two-stage MDTM for a single pluck from rest (eqs. 23-24).

    One zone pass, from t = 0 to the geometric separation time asin(w_d/R)/omega.

    Parameters
    ----------
    params : Parameters
        The model [ND]; the pass is the rising zone's only with phi0 = 0 (u(0) = 0), which
        ``single_pluck`` sets.
    t_end : float
        End of the run [T].
    t_samples : array_like of float
        Sorted sample times [T].
    M : int, default 5
        Pade denominator degree [ND] (type [M-1/M]).
    order : int, optional
        Order of each phase's DTM series [ND]; default 2 M + 4.

    Returns
    -------
    Trajectory
        The run, method "mdtm" [ND] (``mdtm_run``).
    """
    return mdtm_run(params, [0.0], [geometric_separation_time(params)], t_end, t_samples, M,
                    order)

