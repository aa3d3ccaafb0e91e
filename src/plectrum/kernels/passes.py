"""The per-pass table: one row per pass of the plectrum through the zone, from an event log.

Every driver (``periodic_pluck`` for all four methods) and the batch kernel behind the design
maps build their per-pass summaries with `pass_table`, so a pass means the same thing
everywhere. The columns (``PASS_COLUMNS``; docs/architecture.md, "Vocabulary"):

* ``plucked`` (1/0), ``n_contacts``: contact episodes that started in the pass;
* ``contact_start``, ``separation_time``: the first episode's start and the last one's end
  (NaN if not plucked); ``contact_end``: the last episode's ending as an event kind
  (``contact.CONTACT_LOSS`` or ``CONTACT_GEOMETRIC``; NaN if not plucked);
* ``impulse``: the integral of f over the pass's contacts;
* ``max_contact_force``: the largest contact force of the pass (0 if not plucked);
* ``pass_harvested_energy``: the load energy from this pass's zone entry to the next one's (the
  last logged pass: to the end of the run);
* ``beam_work``: the work done by the contact force on the beam, the integral of f x';
* ``plectrum_work``: the work done by the plectrum drive, the integral of f u'. They differ by
  the elastic energy kappa delta^2/2 the contact spring holds when the plectrum leaves the zone
  still in contact (a geometric release): f u' - f x' = kappa delta delta', and delta = 0 where
  an episode starts and where contact is lost;
* ``entry_delta``: the indentation delta = u - x at the pass's zone entry (NaN if the entry is
  not in the log). Its sign decides many passes of the rising zone (delta > 0: the plectrum
  enters above the beam and cannot catch it from below); |entry_delta| / w_d small is a pass
  a tiny perturbation flips (the design maps' ``entry_margin``).

A pass whose zone entry is not in the log (it lies at or after the run's end) has NaN energies
and zero contacts; the drivers leave such passes out of their tables.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..parameters import P_KAPPA
from .columns import EV_HARVESTED, EV_IMPULSE, EV_KIND, EV_MAX_FORCE, EV_PASS, EV_T, EV_WORK, EV_X
from .contact import CONTACT_GEOMETRIC, CONTACT_LOSS, CONTACT_START, ZONE_ENTRY, plectrum_u
from .model import I_LOAD

__all__ = ["PASS_COLUMNS", "PT_BEAM_WORK", "PT_CONTACT_END", "PT_CONTACT_START", "PT_ENERGY",
           "PT_ENTRY_DELTA", "PT_IMPULSE", "PT_MAX_FORCE", "PT_N_CONTACTS", "PT_PLECTRUM_WORK",
           "PT_PLUCKED", "PT_SEPARATION", "pass_table", "release_spring_energy"]

PASS_COLUMNS = ("plucked", "n_contacts", "contact_start", "separation_time", "contact_end",
                "impulse", "max_contact_force", "pass_harvested_energy", "beam_work",
                "plectrum_work", "entry_delta")
(PT_PLUCKED, PT_N_CONTACTS, PT_CONTACT_START, PT_SEPARATION, PT_CONTACT_END, PT_IMPULSE,
 PT_MAX_FORCE, PT_ENERGY, PT_BEAM_WORK, PT_PLECTRUM_WORK,
 PT_ENTRY_DELTA) = range(len(PASS_COLUMNS))


@njit(cache=True)
def release_spring_energy(t, x, p):
    """kappa delta^2 / 2 at a geometric release (t, x): the plectrum's work that never reached
    the beam (see the module docstring)."""
    d = plectrum_u(t, p) - x
    return 0.5 * p[P_KAPPA] * d * d


@njit(cache=True)
def pass_table(events, n_ev, final, p, per_pass):
    """Fill ``per_pass`` (n_passes x PASS_COLUMNS) from the first ``n_ev`` rows of an event
    log whose run ended in the state ``final``; returns the run's total plectrum work minus
    its beam work (the sum of `release_spring_energy` over geometric releases)."""
    n_pass = per_pass.shape[0]
    entry_q = np.full(n_pass, np.nan)
    per_pass[:, :] = 0.0
    for k in range(n_pass):
        per_pass[k, PT_CONTACT_START] = np.nan
        per_pass[k, PT_SEPARATION] = np.nan
        per_pass[k, PT_CONTACT_END] = np.nan
        per_pass[k, PT_ENTRY_DELTA] = np.nan
    i_start = w_start = 0.0
    extra = 0.0
    for r in range(n_ev):
        kind, k = int(events[r, EV_KIND]), int(events[r, EV_PASS])
        if kind == ZONE_ENTRY:
            entry_q[k] = events[r, EV_HARVESTED]
            per_pass[k, PT_ENTRY_DELTA] = plectrum_u(events[r, EV_T], p) - events[r, EV_X]
        elif kind == CONTACT_START:
            if per_pass[k, PT_N_CONTACTS] == 0.0:
                per_pass[k, PT_CONTACT_START] = events[r, EV_T]
            per_pass[k, PT_PLUCKED] = 1.0
            per_pass[k, PT_N_CONTACTS] += 1.0
            i_start, w_start = events[r, EV_IMPULSE], events[r, EV_WORK]
        elif kind == CONTACT_LOSS or kind == CONTACT_GEOMETRIC:
            w = events[r, EV_WORK] - w_start
            per_pass[k, PT_SEPARATION] = events[r, EV_T]
            per_pass[k, PT_CONTACT_END] = kind
            per_pass[k, PT_IMPULSE] += events[r, EV_IMPULSE] - i_start
            per_pass[k, PT_MAX_FORCE] = max(per_pass[k, PT_MAX_FORCE], events[r, EV_MAX_FORCE])
            per_pass[k, PT_BEAM_WORK] += w
            per_pass[k, PT_PLECTRUM_WORK] += w
            if kind == CONTACT_GEOMETRIC:
                e = release_spring_energy(events[r, EV_T], events[r, EV_X], p)
                per_pass[k, PT_PLECTRUM_WORK] += e
                extra += e
    for k in range(n_pass):
        nxt = entry_q[k + 1] if k + 1 < n_pass else np.nan
        per_pass[k, PT_ENERGY] = (nxt if not np.isnan(nxt) else final[I_LOAD]) - entry_q[k]
    return extra
