"""The interface circuits' law, in numba: phases, their guards and their events.

The one home of the circuit rules (docs/architecture.md, "Circuits"; the parameter objects are
`plectrum.circuits`). Every circuit phase is linear in (x', y): the event loop
(`plectrum.kernels.engine`) integrates it with the phase's coefficients written into the
parameter array (`plectrum.parameters.PHASE_SLOTS`, by `set_phase`), watches the
phase's guards on each step's dense output and applies the events here:

* blocked (j = 0, y' = -theta_e x'): ``G_UP`` / ``G_DOWN`` = (y_b + y_d) - (+-y), or with a
  storage capacitor (y_s(t) + y_d) - (+-y), y_s(t) = y_s0 exp(-(rho_s / c_s)(t - t0));
  reaching 0 starts conduction on that side (``CONDUCTION_START``);
* conducting on side sigma: the battery holds y = sigma (y_b + y_d), j = -theta_e x', guard
  ``G_END`` = -sigma x' (the current into the bridge); the storage capacitor ties
  y = sigma (y_s + y_d), (1 + c_s) y_s' = -sigma theta_e x' - rho_s y_s, guard the bridge
  current c_s y_s' + rho_s y_s (scaled by 1 + c_s); reaching 0 ends it (``CONDUCTION_END``);
* switching (SECE, SSHI): ``G_SWITCH`` = s_ref x', s_ref the sign x' took after the last switch;
  reaching 0 fires the switch once (``SWITCH``): SECE extracts y^2 / (2 theta_e), SSHI ends
  conduction if any and inverts y -> -q y. s_ref = 0 (the rest state, or a switch that left
  x' = x'' = 0) keeps the guard off until x' moves.

Every guard is positive while its phase lasts; an event is a step on which it falls to <= 0
(``boundary``: the rest state of an empty storage capacitor with ideal diodes sits on both
thresholds, and a guard that then goes negative starts conduction at once). Energies the
quadrature does not carry (the battery's y_b |dx|, the diodes' y_d |dq|, the storage load's
energy while blocked, the switches' jumps) are accumulated here, in closed form per phase.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..parameters import P_E_CONST, P_E_RHO, P_E_THETA, P_Q_OFFSET, P_Q_RHO, P_RHO, P_THETA
from .columns import EV_HARVESTED, EV_LOSS, EV_STORAGE, log_event
from .contact import CONDUCTION_END, CONDUCTION_START, SWITCH
from .metrics import nonneg
from .model import I_LOAD, IV, IX, IY, rhs

__all__ = ["BATTERY", "C_FIELDS", "CS_FIELDS", "EVENTS_PER_TIME", "G_DOWN", "G_END", "G_SWITCH",
           "G_UP", "RESISTOR", "SECE", "SSHI", "STORAGE", "apply_event", "finish", "guard",
           "is_resistor",
           "guard_rate", "guards", "patch_events",
           "running", "set_phase", "start_state", "storage_voltage", "switch", "end_conduction",
           "start_conduction"]

RESISTOR, BATTERY, STORAGE, SECE, SSHI = range(5)

# The circuit array (plectrum.circuits.circuit_array)
C_FIELDS = ("kind", "voltage", "diode_drop", "capacitance_ratio", "load", "voltage0",
            "efficiency", "inversion", "rho")
(C_KIND, C_VOLTAGE, C_DIODE, C_CAP, C_LOAD, C_V0, C_EFF, C_Q, C_RHO) = range(len(C_FIELDS))

# The circuit state the loop carries: the phase (0 blocked, +-1 conducting on that side), where
# it began, the storage voltage then, the energies accumulated outside the load quadrature, the
# switch's sign reference and the boundary flag.
CS_FIELDS = ("phase", "t0", "x0", "y0", "ys0", "harvested", "loss", "sref", "boundary")
(CS_PHASE, CS_T0, CS_X0, CS_Y0, CS_YS0, CS_HARVESTED, CS_LOSS, CS_SREF,
 CS_BOUNDARY) = range(len(CS_FIELDS))

G_UP, G_DOWN, G_END, G_SWITCH = range(4)

# event-log rows a circuit needs per unit time: up to 3 events (a conduction's start and
# end, a switch) per half period pi of the beam, with room to spare
EVENTS_PER_TIME = 2.0


@njit(cache=True)
def start_state(p, c, cs, t, x, v, y):
    """The circuit state at the start of a run (blocked, the storage at voltage0), the
    blocked phase's coefficients in p."""
    for i in range(cs.shape[0]):
        cs[i] = 0.0
    cs[CS_T0], cs[CS_X0], cs[CS_Y0] = t, x, y
    cs[CS_YS0] = c[C_V0]
    cs[CS_SREF] = 0.0 if v == 0.0 else math.copysign(1.0, v)
    kind = int(c[C_KIND])
    if kind == STORAGE and c[C_V0] + c[C_DIODE] == 0.0 and y == 0.0:
        cs[CS_BOUNDARY] = 1.0
    set_phase(p, c, cs, 0.0, t, x, y)


@njit(cache=True, inline="always")
def is_resistor(c):
    """Whether the packed circuit ``c`` is the resistor (eq. 7): what
    `plectrum.circuits.Circuit.is_resistor` says of its object, for the kernels."""
    return c[C_KIND] == RESISTOR


@njit(cache=True)
def set_phase(p, c, cs, phase, t, x, y):
    """Enter ``phase`` at (t, x, y): the circuit state and the phase's coefficients in p."""
    cs[CS_PHASE], cs[CS_T0], cs[CS_X0], cs[CS_Y0] = phase, t, x, y
    kind = int(c[C_KIND])
    th = p[P_THETA]
    if is_resistor(c):
        p[P_E_RHO], p[P_E_THETA], p[P_E_CONST] = p[P_RHO], th, 0.0
        p[P_Q_RHO], p[P_Q_OFFSET] = p[P_RHO], 0.0
        return
    e_rho, e_theta, e_const, q_rho, q_offset = 0.0, th, 0.0, 0.0, 0.0
    if phase != 0.0:
        if kind == STORAGE:
            den = 1.0 + c[C_CAP]
            e_rho, e_theta = c[C_LOAD] / den, th / den
            e_const = phase * c[C_LOAD] * c[C_DIODE] / den
            q_rho, q_offset = c[C_LOAD], phase * c[C_DIODE]
        else:  # the battery holds y
            e_theta = 0.0
    p[P_E_RHO], p[P_E_THETA], p[P_E_CONST] = e_rho, e_theta, e_const
    p[P_Q_RHO], p[P_Q_OFFSET] = q_rho, q_offset


@njit(cache=True, inline="always")
def storage_voltage(c, cs, t, y):
    """A storage capacitor's y_s at t: tied to y while conducting, decaying through rho_s
    while blocked (the storage circuit only)."""
    if cs[CS_PHASE] != 0.0:
        return cs[CS_PHASE] * y - c[C_DIODE]
    if c[C_LOAD] == 0.0:
        return cs[CS_YS0]
    return cs[CS_YS0] * math.exp(-c[C_LOAD] / c[C_CAP] * (t - cs[CS_T0]))


@njit(cache=True, inline="always")
def running(c, cs, t, x, y, theta_e):
    """(harvested, loss) outside the load quadrature up to (t, x, y): the accumulated part
    plus the current phase's closed form."""
    h, loss = cs[CS_HARVESTED], cs[CS_LOSS]
    kind, ph = int(c[C_KIND]), cs[CS_PHASE]
    # each phase's energy into the battery, the diodes or the drained load is >= 0: rounding
    # (a conduction whose x barely moved) cannot make it negative (metrics.nonneg)
    if kind == BATTERY or kind == SSHI:
        if ph != 0.0:
            dx = x - cs[CS_X0]
            h += nonneg(-ph * c[C_VOLTAGE] * dx)
            loss += nonneg(-ph * c[C_DIODE] * dx)
    elif kind == STORAGE:
        if ph != 0.0:  # y_d times the bridge charge sigma (-dx - dy / theta_e)
            loss += nonneg(ph * c[C_DIODE] * (-(x - cs[CS_X0]) - (y - cs[CS_Y0]) / theta_e))
        else:  # the load drains the capacitor: its energy drop
            ys = storage_voltage(c, cs, t, y)
            h += nonneg(c[C_CAP] * (cs[CS_YS0] * cs[CS_YS0] - ys * ys) / (2.0 * theta_e))
    return h, loss


@njit(cache=True, inline="always")
def guards(c, cs):
    """Which guards the current phase watches, as a bit mask of 1 << G_*."""
    kind, ph = int(c[C_KIND]), cs[CS_PHASE]
    mask = 0
    if kind == SECE or kind == SSHI:
        if cs[CS_SREF] != 0.0:
            mask |= 1 << G_SWITCH
    if kind == BATTERY or kind == STORAGE or kind == SSHI:
        if ph == 0.0:
            mask |= (1 << G_UP) | (1 << G_DOWN)
        elif kind != SSHI:  # SSHI's conduction ends at its switch
            mask |= 1 << G_END
    return mask


@njit(cache=True, inline="always")
def guard(c, cs, which, t, v, y, theta_e):
    """The guard ``which`` at (t, x', y): positive while the phase lasts."""
    kind = int(c[C_KIND])
    if which == G_SWITCH:
        return cs[CS_SREF] * v
    if which == G_END:
        ph = cs[CS_PHASE]
        if kind == STORAGE:
            ys = ph * y - c[C_DIODE]
            return c[C_CAP] * (-ph * theta_e * v) + c[C_LOAD] * ys
        return -ph * v
    side = 1.0 if which == G_UP else -1.0
    if kind == STORAGE:
        thr = storage_voltage(c, cs, t, y) + c[C_DIODE]
    else:
        thr = c[C_VOLTAGE] + c[C_DIODE]
    return thr - side * y


@njit(cache=True, inline="always")
def guard_rate(c, cs, which, t, v, y, dv, dy, theta_e):
    """d/dt of `guard` given x'' = dv and y' = dy (Newton's polish of an event)."""
    kind = int(c[C_KIND])
    if which == G_SWITCH:
        return cs[CS_SREF] * dv
    if which == G_END:
        ph = cs[CS_PHASE]
        if kind == STORAGE:
            return -c[C_CAP] * ph * theta_e * dv + c[C_LOAD] * ph * dy
        return -ph * dv
    side = 1.0 if which == G_UP else -1.0
    rate = -side * dy
    if kind == STORAGE and c[C_LOAD] != 0.0:
        rate -= c[C_LOAD] / c[C_CAP] * storage_voltage(c, cs, t, y)
    return rate


@njit(cache=True)
def start_conduction(p, c, cs, side, t, s_x, s_y):
    """Blocked -> conducting on ``side`` at (t, x, y): the blocked phase's storage energy is
    booked, y is put on the threshold it reached; returns the new y."""
    kind = int(c[C_KIND])
    if kind == STORAGE:
        ys = storage_voltage(c, cs, t, s_y)
        cs[CS_HARVESTED] += c[C_CAP] * (cs[CS_YS0] * cs[CS_YS0] - ys * ys) / (2.0 * p[P_THETA])
        y = side * (ys + c[C_DIODE])
    else:
        y = side * (c[C_VOLTAGE] + c[C_DIODE])
    cs[CS_BOUNDARY] = 0.0
    set_phase(p, c, cs, side, t, s_x, y)
    return y


@njit(cache=True)
def end_conduction(p, c, cs, t, x, y):
    """Conducting -> blocked at (t, x, y): the phase's closed-form energies are booked."""
    h, loss = running(c, cs, t, x, y, p[P_THETA])
    if int(c[C_KIND]) == STORAGE:
        cs[CS_YS0] = storage_voltage(c, cs, t, y)
    cs[CS_HARVESTED], cs[CS_LOSS] = h, loss
    set_phase(p, c, cs, 0.0, t, x, y)


@njit(cache=True)
def switch(p, c, cs, t, x, y):
    """The switching action at a zero of x' (SECE: extraction; SSHI: inversion, after ending
    a conduction); returns the new y. The caller sets the sign reference afterwards."""
    e = y * y / (2.0 * p[P_THETA])
    if int(c[C_KIND]) == SECE:
        cs[CS_HARVESTED] += c[C_EFF] * e
        cs[CS_LOSS] += (1.0 - c[C_EFF]) * e
        y_new = 0.0
    else:
        q = c[C_Q]
        cs[CS_LOSS] += (1.0 - q * q) * e
        y_new = -q * y
    set_phase(p, c, cs, 0.0, t, x, y_new)
    return y_new


@njit(cache=True)
def patch_events(events, lo, hi, c, cs, t, s, theta_e):
    """Event rows lo..hi-1 logged at (t, s): the circuit's energies and storage voltage."""
    harvested, loss = running(c, cs, t, s[IX], s[IY], theta_e)
    ys = storage_voltage(c, cs, t, s[IY]) if c[C_KIND] == STORAGE else np.nan
    for r in range(lo, min(hi, events.shape[0])):
        events[r, EV_HARVESTED] += harvested
        events[r, EV_LOSS] = loss
        events[r, EV_STORAGE] = ys


@njit(cache=True)
def apply_event(which, t, s, in_contact, p, f, c, cs, events, n_events, pass_index):
    """Apply the circuit event ``which`` (a guard G_*) at (t, s) (s updated in place) and log
    it; ``f`` is scratch for the right-hand side. Returns the new event count."""
    th = p[P_THETA]
    if which == G_UP or which == G_DOWN:
        s[IY] = start_conduction(p, c, cs, 1.0 if which == G_UP else -1.0, t, s[IX], s[IY])
        n0 = n_events
        n_events = log_event(events, n_events, CONDUCTION_START, t, pass_index, s, 0.0)
        patch_events(events, n0, n_events, c, cs, t, s, th)
        return n_events
    if which == G_END or (c[C_KIND] == SSHI and cs[CS_PHASE] != 0.0):
        end_conduction(p, c, cs, t, s[IX], s[IY])
        n0 = n_events
        n_events = log_event(events, n_events, CONDUCTION_END, t, pass_index, s, 0.0)
        patch_events(events, n0, n_events, c, cs, t, s, th)
        if which == G_END:
            return n_events
    s[IY] = switch(p, c, cs, t, s[IX], s[IY])
    rhs(t, s, in_contact, p, f)  # x' moves off zero in the direction of x'' now
    a = f[IV]
    cs[CS_SREF] = 0.0 if a == 0.0 else math.copysign(1.0, a)
    n0 = n_events
    n_events = log_event(events, n_events, SWITCH, t, pass_index, s, 0.0)
    patch_events(events, n0, n_events, c, cs, t, s, th)
    return n_events


@njit(cache=True)
def finish(c, cs, t, s, p, s_out, c_out):
    """The final state and circuit state (the circuit's closed-form energies folded in)."""
    for j in range(s.shape[0]):
        s_out[j] = s[j]
    for j in range(cs.shape[0]):
        c_out[j] = cs[j]
    if not is_resistor(c):
        harvested, loss = running(c, cs, t, s[IX], s[IY], p[P_THETA])
        s_out[I_LOAD] += harvested
        c_out[CS_HARVESTED], c_out[CS_LOSS] = harvested, loss
        c_out[CS_YS0] = (storage_voltage(c, cs, t, s[IY]) if c[C_KIND] == STORAGE
                         else np.nan)
