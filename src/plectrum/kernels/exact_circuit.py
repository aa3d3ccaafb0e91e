"""The exact method (gamma = 0) with an interface circuit: a closed form per circuit phase.

Every phase of every circuit (`plectrum.kernels.circuit`) is linear with constant
coefficients: with the phase's electrical law y' = -e_rho y - e_theta x' + e_c
(`plectrum.parameters.PHASE_SLOTS`) the state z = (x, v, y) obeys

    z' = A z + b R sin(omega t + phi0) + (0, 0, e_c),
    A = [[0, 1, 0], [-1 - kappa c, -eta, 1], [0, -e_theta, -e_rho]],  b = (0, kappa, 0),

c = 1 in contact, 0 out of it. Its solution from z(t0) is the forced term of
`plectrum.kernels.exact` (in contact), the constant particular solution
z_p = (y_p / (1 + kappa c), 0, y_p), y_p = e_c / e_rho (e_c = 0 wherever e_rho = 0), and the
modes V e^{Lambda (t - t0)} V^-1 (z(t0) - forced(t0) - z_p): a sum of exponentials with at most
four terms (a conjugate pair, a real mode, i omega, the constant at pole 0). A circuit has two
electrical matrices (blocked; conducting), so four eigensystems (`circuit_systems`).

The guards are exponential sums on the same poles: y's threshold minus +-y (the storage
capacitor's decaying voltage adds its pole -rho_s / c_s), x' for a conduction's end or a switch,
the storage bridge current c_s (-sigma theta_e x') + rho_s y_s. `run_kernel` finds the
first of the contact switch (`plectrum.kernels.closedform.first_switch_kernel`) and the
active guards (`plectrum.kernels.closedform.first_fall_kernel`), advances the closed form
to it (samples, and the quadratures in closed form: impulse, work, damping,
(q_rho / theta_e) int (y - q_y)^2), applies the event with the circuit's own law
(`plectrum.kernels.circuit.apply_event`, the zone boundaries of
`plectrum.kernels.engine.cross_boundaries`) and starts the next phase from the new state.
The event log, samples and final circuit state have the event loop's layout, so every driver
and table reads them alike. The resistor keeps `plectrum.kernels.exact`.
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ..parameters import (
    P_E_CONST,
    P_E_RHO,
    P_E_THETA,
    P_ETA,
    P_KAPPA,
    P_OMEGA,
    P_Q_OFFSET,
    P_Q_RHO,
    P_R,
    P_THETA,
    ParameterError,
)
from . import circuit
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
    SECE,
    SSHI,
    STORAGE,
)
from .closedform import (
    cf_value,
    exp_integral,
    exp_mode,
    first_fall_kernel,
    first_switch_kernel,
    grid_cells,
    integral_at,
    max_indentation_kernel,
    new_scratch,
    sample_rows_kernel,
    sample_simple_kernel,
    square_integrals_at,
)
from .columns import (
    N_EVENT_COLS,
    N_SAMPLE_COLS,
    S_FORCE,
    S_HARVESTED,
    S_IMPULSE,
    S_LOSS,
    S_STORAGE,
    S_X,
    S_Y,
    log_event,
)
from .contact import CONTACT_LOSS, CONTACT_START, plectrum_phase, plectrum_u
from .engine import cross_boundaries, next_boundary
from .exact import forced_amplitude, modal_terms, mode_weights, plectrum_work
from .metrics import closed_form_impulse, nonneg
from .model import I_DISS, I_IMPULSE, I_LOAD, I_WORK, IV, IX, IY, N_STATE
from .trajectory import Trajectory
from .workspace import KERNEL

__all__ = ["CircuitSystems", "circuit_systems", "exact_circuit_run", "run_kernel"]

# The eigensystems of the four (circuit phase, contact) pairs, index 2 * conducting + contact:
# eigenvalues, eigenvectors, their inverses, the pair weights of exact.mode_weights, A, and
# each phase's number of exponential terms.
CircuitSystems = namedtuple("CircuitSystems", ["lam", "V", "V_inv", "w", "A", "n_terms"])
CircuitSystems.__doc__ = """The eigensystems of a circuit's four (phase, contact) pairs
(`circuit_systems`), index ``2 * conducting + contact``.

Attributes
----------
lam : numpy.ndarray
    Eigenvalues, 4 x 3 [1/T].
V, V_inv : numpy.ndarray
    Eigenvectors and their inverses, 4 x 3 x 3 [ND].
w : numpy.ndarray
    Pair weights of `plectrum.kernels.exact.mode_weights`, 4 x 3 [ND].
A : numpy.ndarray
    The phase matrices, 4 x 3 x 3 [1/T].
n_terms : numpy.ndarray
    Exponential terms of each phase [ND].
"""

ZERO_EIG = 1e-13  # |lambda| below this (relative to the largest) is the exact 0 it stands for
MAX_TERMS = 4  # exponential terms of one phase: a pair, a real mode, i omega, the constant
GUARD_TERMS = MAX_TERMS + 1  # a guard adds the storage capacitor's decay


def circuit_systems(params, circ) -> CircuitSystems:
    """The eigensystems of ``circ``'s blocked and conducting phases, out of and in contact
    (gamma must be 0). Kept for the last 256 (eta, kappa, theta_e, circuit); the arrays are
    shared and no kernel writes to them.

    Parameters
    ----------
    params : Parameters
        The model [ND]; only eta, kappa and theta_e enter (the circuit sets the electrical
        law).
    circ : plectrum.circuits.Circuit
        The interface circuit [ND].

    Returns
    -------
    CircuitSystems
        Per (phase, contact) pair, index ``2 * conducting + contact``: eigenvalues [1/T],
        eigenvectors, their inverses, pair weights, the matrix A and the number of
        exponential terms [ND].

    Raises
    ------
    ParameterError
        ``gamma`` is not 0.
    """
    if params.gamma != 0.0:
        raise ParameterError("gamma", params.gamma, "the exact method needs gamma = 0")
    return _systems(float(params.eta), float(params.kappa), float(params.theta_e), circ)


@functools.lru_cache(maxsize=256)
def _systems(eta, kappa, theta_e, circ) -> CircuitSystems:
    from ..circuits import circuit_array

    # each phase's (e_rho, e_theta) as circuit.set_phase writes them: the one home of the laws
    p = np.zeros(P_Q_OFFSET + 1)
    p[P_THETA] = theta_e
    c = circuit_array(circ)
    cs = np.zeros(len(CS_FIELDS))
    lam = np.zeros((4, 3), np.complex128)
    V = np.zeros((4, 3, 3), np.complex128)
    V_inv = np.zeros((4, 3, 3), np.complex128)
    w = np.zeros((4, 3))
    A = np.zeros((4, 3, 3), np.complex128)
    n_terms = np.zeros(4, np.int64)
    for conducting in (0, 1):
        circuit.set_phase(p, c, cs, float(conducting), 0.0, 0.0, 0.0)
        e_rho, e_theta = float(p[P_E_RHO]), float(p[P_E_THETA])
        for contact in (0, 1):
            k = 2 * conducting + contact
            A[k] = [[0, 1, 0], [-1 - kappa * contact, -eta, 1], [0, -e_theta, -e_rho]]
            ev, vec = np.linalg.eig(A[k])
            # a singular phase (e_rho = 0: the open circuit conserves y + theta_e x, the
            # battery holds y) has an eigenvalue 0 that LAPACK returns as ~1e-17: made exact,
            # so its mode is the constant it is
            scale = max(1.0, float(np.abs(ev).max()))
            ev = np.where(np.abs(ev) <= ZERO_EIG * scale, 0.0, ev)
            lam[k], V[k], w[k] = mode_weights(ev, vec)
            V_inv[k] = np.linalg.inv(V[k])
            # the modes (a pair counts once), i omega in contact, a constant unless a mode is
            has_zero = bool(np.any((w[k] != 0.0) & (lam[k] == 0.0)))
            n_terms[k] = np.count_nonzero(w[k]) + contact + (0 if has_zero else 1)
    return CircuitSystems(lam, V, V_inv, w, A, n_terms)


# --- one phase --------------------------------------------------------------------------------


@njit(**KERNEL)
def _build_phase(p, sys, k, t0, z, q, R, E):
    """Poles q and residue rows R (x, v, y) of phase k from the state z at t0, and E's rows
    (v, y - q_y): the damping's and the load's integrands. Returns the constant's slot."""
    lam, V, V_inv, w = sys.lam[k], sys.V[k], sys.V_inv[k], sys.w[k]
    contact = k % 2 == 1
    e_rho, e_c = p[P_E_RHO], p[P_E_CONST]
    y_p = e_c / e_rho if e_c != 0.0 else 0.0
    zp0 = y_p / (1.0 + p[P_KAPPA]) if contact else y_p
    w0 = w1 = w2 = 0j
    if contact:
        rot = np.exp(1j * plectrum_phase(t0, p))
        w0, w1, w2 = forced_amplitude(sys.A[k], p[P_OMEGA], p[P_KAPPA] * p[P_R])
        w0, w1, w2 = w0 * rot, w1 * rot, w2 * rot
    a0 = z[IX] - w0.imag - zp0 + 0j
    a1 = z[IV] - w1.imag + 0j
    a2 = z[IY] - w2.imag - y_p + 0j
    m = modal_terms(lam, V, V_inv, w, a0, a1, a2, q, R)
    zero = -1
    for i in range(m):
        if q[i] == 0.0:  # a mode that is a constant (exact 0 eigenvalue): the constant's slot
            zero = i
    if contact:
        q[m] = 1j * p[P_OMEGA]
        R[0, m], R[1, m], R[2, m] = -1j * w0, -1j * w1, -1j * w2
        m += 1
    if zero < 0:
        zero = m
        q[m] = 0.0
        R[0, m] = R[1, m] = R[2, m] = 0.0
    R[0, zero] += zp0
    R[2, zero] += y_p
    for i in range(q.shape[0]):
        E[0, i] = R[1, i]
        E[1, i] = R[2, i]
    E[1, zero] -= p[P_Q_OFFSET]
    return zero


@njit(**KERNEL)
def _guard_terms(c, cs, which, p, t0, q, R, zero, y_now, gq, gr):
    """The guard ``which`` of the current phase as an exponential sum on q (and the storage
    decay): poles into gq, residues into gr; returns their number."""
    n = q.shape[0]
    for i in range(n):
        gq[i] = q[i]
    kind, ph, th = int(c[C_KIND]), cs[CS_PHASE], p[P_THETA]
    if which == G_SWITCH:
        for i in range(n):
            gr[i] = cs[CS_SREF] * R[1, i]
        return n
    if which == G_END:
        if kind == STORAGE:  # c_s (-sigma theta_e x') + rho_s (sigma y - y_d)
            for i in range(n):
                gr[i] = -ph * c[C_CAP] * th * R[1, i] + c[C_LOAD] * ph * R[2, i]
            gr[zero] -= c[C_LOAD] * c[C_DIODE]
        else:
            for i in range(n):
                gr[i] = -ph * R[1, i]
        return n
    side = 1.0 if which == G_UP else -1.0
    for i in range(n):
        gr[i] = -side * R[2, i]
    if kind != STORAGE:
        gr[zero] += c[C_VOLTAGE] + c[C_DIODE]
        return n
    ys = circuit.storage_voltage(c, cs, t0, y_now)
    gr[zero] += c[C_DIODE]
    if c[C_LOAD] == 0.0:
        gr[zero] += ys
        return n
    gq[n] = -c[C_LOAD] / c[C_CAP]
    gr[n] = ys
    return n + 1


@njit(**KERNEL)
def _sample(p, c, cs, t0, q, R, E, contact, s0, t_samples, lo, hi, out, cw):
    """Samples lo..hi-1 of the phase from (t0, s0) (the event loop's columns)."""
    if hi <= lo:
        return
    t = t_samples[lo:hi]
    rows = out[lo:hi]
    # int (y - q_y)^2 first into S_HARVESTED (the value into S_Y, overwritten next)
    sample_simple_kernel(t0, q, E[1], t, rows[:, S_Y], rows[:, S_Y], rows[:, S_HARVESTED],
                         False, True, cw)
    sample_rows_kernel(t0, q, R, t, rows[:, S_X:S_Y + 1], cw)
    ratio = p[P_Q_RHO] / p[P_THETA]
    storage = c[C_KIND] == STORAGE
    for i in range(hi - lo):
        r = lo + i
        ts = t[i]
        out[r, S_HARVESTED] = s0[I_LOAD] + ratio * nonneg(out[r, S_HARVESTED])
        if contact:
            out[r, S_FORCE] = p[P_KAPPA] * (plectrum_u(ts, p) - out[r, S_X])
            ix = exp_integral(t0, q, R[0], ts, False)
            out[r, S_IMPULSE] = s0[I_IMPULSE] + closed_form_impulse(p, t0, ts, ix)
        else:
            out[r, S_FORCE] = 0.0
            out[r, S_IMPULSE] = s0[I_IMPULSE]
        harvested, loss = circuit.running(c, cs, ts, out[r, S_X], out[r, S_Y], p[P_THETA])
        out[r, S_HARVESTED] += harvested
        out[r, S_LOSS] = loss
        if storage:
            out[r, S_STORAGE] = circuit.storage_voltage(c, cs, ts, out[r, S_Y])


@njit(**KERNEL)
def _close(p, t0, q, R, E, contact, t1, s, z, sq):
    """Add the phase's quadratures over [t0, t1] to s (whose x, v, y are the state at t0)
    and set x, v, y to the state at t1."""
    tau = t1 - t0
    if tau <= 0.0:
        return
    n = q.shape[0]
    for i in range(n):
        z[i] = exp_mode(q[i] * tau)
    x1 = v1 = y1 = 0.0
    for i in range(n):
        x1 += (R[0, i] * z[i]).real
        v1 += (R[1, i] * z[i]).real
        y1 += (R[2, i] * z[i]).real
    if contact:
        s[I_IMPULSE] += closed_form_impulse(p, t0, t1, integral_at(q, R[0], z, tau))
        s[I_WORK] += plectrum_work(p, t0, q, R, z, tau, s[IX], x1)
    square_integrals_at(q, E, z, tau, sq)  # int v^2, int (y - q_y)^2
    s[I_DISS] += p[P_ETA] * nonneg(sq[0])
    s[I_LOAD] += p[P_Q_RHO] / p[P_THETA] * nonneg(sq[1])
    s[IX], s[IV], s[IY] = x1, v1, y1


# --- the run ----------------------------------------------------------------------------------

# The event search runs one window at a time: an event is rarely more than half a period of
# the beam away, and a scan computes a chunk of points (closedform.SCAN_CHUNK) before it looks
# at them.
WINDOW = 2.0 * math.pi
NEXT_BOUNDARY, NEXT_CONTACT = -1, -2  # what ends a phase besides a guard G_*


@njit(**KERNEL)
def _stays_positive(gq, gr):
    """A guard that cannot fall to 0 in the phase: its constant exceeds what every other term
    can take away, |Re r e^{q tau}| <= |r| for Re q <= 0 (a positive decaying real term, the
    storage capacitor's voltage, takes nothing). No bound with a growing term."""
    bound = 0.0
    for i in range(gq.shape[0]):
        qi, ri = gq[i], gr[i]
        if qi.real > 0.0:
            return False
        if qi == 0.0:
            bound += ri.real
        elif not (qi.imag == 0.0 and ri.imag == 0.0 and ri.real >= 0.0):
            bound -= abs(ri)
    return bound > 0.0


@njit(**KERNEL)
def _first_event(p, c, cs, t, q, R, zero, y, contact, in_zone, t_b, h0, gq, gr, n_g, powers,
                 p0, cw):
    """The first event of the phase that starts at t: (time, what), what a guard G_*,
    NEXT_CONTACT or NEXT_BOUNDARY (at t_b). Every candidate is searched one window at a
    time, so the search ends in the window of the first event."""
    mask = circuit.guards(c, cs)
    for which in range(4):
        n_g[which] = 0
        if (mask >> which) & 1:
            n = _guard_terms(c, cs, which, p, t, q, R, zero, y, gq[which], gr[which])
            if not _stays_positive(gq[which, :n], gr[which, :n]):
                n_g[which] = n
    if cs[CS_BOUNDARY] != 0.0:
        # an empty capacitor with ideal diodes: both thresholds at 0, and the side whose
        # guard goes negative conducts at once (the event loop's rule)
        for which in (G_UP, G_DOWN):
            n = n_g[which]
            if n > 0 and cf_value(t, gq[which, :n], gr[which, :n], powers[:n], t + h0, 0) < 0.0:
                return t, which
            n_g[which] = 0
    n_q = q.shape[0]
    a = t
    while a < t_b:
        w = min(t_b, a + WINDOW)
        t_next, what = w, NEXT_BOUNDARY
        if in_zone:
            ts = first_switch_kernel(t, q, R[0], powers[:n_q], p, a, w, contact, cw)
            if not math.isnan(ts):
                t_next, what = ts, NEXT_CONTACT
        for which in range(4):
            n = n_g[which]
            if n == 0 or t_next <= a:
                continue
            # a guard starts at t (just reached, for the event that began the phase): no
            # dip check in its first cell
            tg = first_fall_kernel(t, gq[which, :n], gr[which, :n], powers[:n], p0, a,
                                   t_next, a > t, cw)
            if not math.isnan(tg) and tg < t_next:
                t_next, what = tg, which
        if what != NEXT_BOUNDARY:
            return t_next, what
        a = w
    return t_b, NEXT_BOUNDARY


# The arrays of one run (run_kernel allocates them, its loop allocates nothing): per phase kind
# the poles, residue rows (x, v, y) and integrand rows (v, y - q_y); the guards as exponential
# sums; the run's state, circuit state, zone state and scratch.
CircuitWork = namedtuple("CircuitWork", ["qs", "Rs", "Es", "gq", "gr", "n_g", "powers", "z",
                                         "sq", "cw", "zone", "cs", "s", "f", "p0"])


@njit(cache=True)
def run_kernel(p_in, c, sys, entries, exits, t_end, t_samples, samples, events, s_out, c_out):
    """From rest at t = 0 through the zone passes to t_end, the piezo loaded by the circuit
    ``c``; the final state (harvested energy with the circuit's closed-form energies) into
    s_out, the final circuit state into c_out. Returns the number of events (more than the
    log holds: the caller retries with more room)."""
    n = sys.n_terms
    c128 = np.complex128
    ws = CircuitWork(
        (np.empty(n[0], c128), np.empty(n[1], c128), np.empty(n[2], c128),
         np.empty(n[3], c128)),
        (np.empty((3, n[0]), c128), np.empty((3, n[1]), c128), np.empty((3, n[2]), c128),
         np.empty((3, n[3]), c128)),
        (np.empty((2, n[0]), c128), np.empty((2, n[1]), c128), np.empty((2, n[2]), c128),
         np.empty((2, n[3]), c128)),
        np.zeros((4, GUARD_TERMS), c128), np.zeros((4, GUARD_TERMS), c128),
        np.zeros(4, np.int64), np.zeros(GUARD_TERMS, np.int64), np.empty(GUARD_TERMS, c128),
        np.empty(2), new_scratch(GUARD_TERMS), np.array([0, 0, -1, 0]),
        np.zeros(len(CS_FIELDS)), np.zeros(N_STATE), np.zeros(N_STATE),
        np.zeros(p_in.shape[0]))  # p0: no plectrum, for the guards' root finder
    return _loop(p_in.copy(), c, sys, entries, exits, t_end, t_samples, samples, events, s_out,
                 c_out, ws)


@njit(**KERNEL)
def _loop(p, c, sys, entries, exits, t_end, t_samples, samples, events, s_out, c_out, ws):
    """run_kernel's loop on the arrays of ``ws`` (no reference counts: workspace.KERNEL)."""
    qs, Rs, Es, gq, gr, n_g = ws.qs, ws.Rs, ws.Es, ws.gq, ws.gr, ws.n_g
    powers, z, sq, cw, zone, cs, s, f = (ws.powers, ws.z, ws.sq, ws.cw, ws.zone, ws.cs, ws.s,
                                         ws.f)
    kind = int(c[C_KIND])
    switching = kind == SECE or kind == SSHI
    circuit.start_state(p, c, cs, 0.0, 0.0, 0.0, 0.0)
    t = 0.0
    max_force = 0.0
    n_ev = 0
    isamp = 0
    while True:
        n0 = n_ev
        n_ev, changed = cross_boundaries(t, s, p, t_end, entries, exits, zone, events, n_ev,
                                         max_force)
        if n_ev > n0:
            circuit.patch_events(events, n0, n_ev, c, cs, t, s, p[P_THETA])
        if changed:
            max_force = 0.0
        if n_ev > events.shape[0] or t >= t_end:
            break
        contact = zone[1] == 1
        k = 2 * (cs[CS_PHASE] != 0.0) + contact
        q, R, E = qs[k], Rs[k], Es[k]
        zero = _build_phase(p, sys, k, t, s, q, R, E)
        t_b = next_boundary(zone, entries, exits, t_end)
        h0 = (t_b - t) / grid_cells(q, t, t_b)  # the scans' first cell
        if switching and cs[CS_SREF] == 0.0:  # the switch arms once x' leaves rest
            v_next = s[IV] if s[IV] != 0.0 else cf_value(t, q, R[1], powers[:q.shape[0]], t + h0,
                                                             0)
            if v_next != 0.0:
                cs[CS_SREF] = math.copysign(1.0, v_next)
        t_next, what = _first_event(p, c, cs, t, q, R, zero, s[IY], contact, zone[0] == 1,
                                    t_b, h0, gq, gr, n_g, powers, ws.p0, cw)
        # the phase up to t_next: samples, peak force, quadratures and state
        hi = isamp
        while hi < t_samples.shape[0] and t_samples[hi] <= t_next:
            hi += 1
        _sample(p, c, cs, t, q, R, E, contact, s, t_samples, isamp, hi, samples, cw)
        isamp = hi
        if contact and t_next > t:
            max_force = max(max_force, p[P_KAPPA] * max_indentation_kernel(
                t, q, R[0], powers[:q.shape[0]], p, t, t_next, cw))
        _close(p, t, q, R, E, contact, t_next, s, z, sq)
        t = t_next
        if what == NEXT_CONTACT:
            n0 = n_ev
            n_ev = log_event(events, n_ev, CONTACT_LOSS if contact else CONTACT_START, t,
                             zone[2], s, max_force if contact else 0.0)
            circuit.patch_events(events, n0, n_ev, c, cs, t, s, p[P_THETA])
            zone[1] = 0 if contact else 1
            max_force = 0.0
        elif what >= 0:
            n_ev = circuit.apply_event(what, t, s, contact, p, f, c, cs, events, n_ev, zone[2])
    circuit.finish(c, cs, t, s, p, s_out, c_out)
    return n_ev


def exact_circuit_run(params, circ, entries, exits, t_end, t_samples) -> Trajectory:
    """The exact method with the circuit ``circ`` as a
    `plectrum.kernels.trajectory.Trajectory` (method "exact").

    From rest at t = 0 through the zone passes to t_end; the event log grows until the run
    fits.

    Parameters
    ----------
    params : Parameters
        The model [ND] (gamma = 0).
    circ : plectrum.circuits.Circuit
        The interface circuit [ND] (``simulate`` sends the resistor to ``exact.exact_run``).
    entries, exits : array_like of float
        Zone entry and exit times of each pass [T].
    t_end : float
        End of the run [T].
    t_samples : array_like of float
        Sorted sample times [T].

    Returns
    -------
    Trajectory
        The run, method "exact" [ND], with the circuit's columns and its final
        ``circuit_state``.

    Raises
    ------
    ParameterError
        ``gamma`` is not 0.
    """
    from ..circuits import circuit_array
    from .circuit import EVENTS_PER_TIME

    sys = circuit_systems(params, circ)
    entries = np.ascontiguousarray(entries, dtype=np.float64)
    exits = np.ascontiguousarray(exits, dtype=np.float64)
    t_samples = np.ascontiguousarray(t_samples, dtype=np.float64)
    samples = np.full((len(t_samples), N_SAMPLE_COLS), np.nan)
    capacity = 64 * (len(entries) + 1) + int(EVENTS_PER_TIME * max(float(t_end), 0.0))
    c_arr = circuit_array(circ)
    while True:
        events = np.zeros((capacity, N_EVENT_COLS))
        s_out = np.empty(N_STATE)
        c_out = np.zeros(len(CS_FIELDS))
        n_ev = run_kernel(params.kernel_array(), c_arr, sys, entries, exits, float(t_end),
                          t_samples, samples, events, s_out, c_out)
        if n_ev <= capacity:
            break
        capacity = 2 * n_ev
    return Trajectory(params, "exact", t_samples, samples, events[:n_ev], s_out, float(t_end),
                      0, 0, circuit=circ,
                      circuit_state=dict(zip(CS_FIELDS, c_out.tolist(), strict=True)))
