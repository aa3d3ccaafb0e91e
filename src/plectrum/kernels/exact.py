"""The exact method for gamma = 0 (``method="exact"``): every phase a sum of exponentials.

With gamma = 0 both phases are linear with constant coefficients, so the solution is exact
(the same closed form the paper's MDTM reaches through Laplace-Pade, here from the
eigendecompositions directly):

    contact  z' = A_c z + b R sin(omega t + phi0),  z = (x, v, y), b = (0, kappa, 0):
             z(t) = V_c e^{Lambda (t - t_c)} c + Im(w e^{i (omega t + phi0)}),
             (i omega - A_c) w = b R,   c = V_c^-1 (z(t_c) - Im(w e^{i (omega t_c + phi0)}));
    release  z(t) = V_f e^{M (t - t_s)} V_f^-1 z(t_s).

`exact_kernel` chains the phases through the zone passes with the contact law of
`plectrum.kernels.contact` (contact starts, losses, re-contacts, geometric ends), all in one
numba call: crossings by `plectrum.kernels.closedform.first_switch`, impulse, work,
dissipation and load energy as closed-form integrals, samples by the per-sample recurrence of
`plectrum.kernels.closedform.sample_rows`. It writes the event log and samples of the event
loop (`plectrum.kernels.columns`), so every driver and table builder reads it alike.
`sweep` runs many single plucks in one numba call, and `plectrum.batch` many periodic
runs (cells on numba's threads, `plectrum.kernels.workspace.over_cells`; each cell is computed
alone, so results do not depend on the thread count).
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple

import numpy as np
import pandas as pd
from numba import njit

from ..parameters import P_ETA, P_KAPPA, P_OMEGA, P_R, P_RHO, P_THETA, ParameterError
from .closedform import (
    SMALL_POLES,
    closed_form_accurate,
    e_integral,
    exp_integral,
    exp_mode,
    first_switch_kernel,
    integral_at,
    max_abs_kernel,
    max_indentation_kernel,
    min_overlap,
    new_scratch,
    sample_rows_kernel,
    sample_simple_kernel,
    square_integrals_at,
)
from .columns import (
    EV_KIND,
    EV_MAX_FORCE,
    EV_T,
    EV_X,
    N_EVENT_COLS,
    N_SAMPLE_COLS,
    S_FORCE,
    S_HARVESTED,
    S_IMPULSE,
    S_X,
    S_Y,
    log_event,
)
from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    EVENT_NAMES,
    ZONE_ENTRY,
    ZONE_EXIT,
    plectrum_phase,
    plectrum_u,
    starts_at_entry,
    zone_angle,
)
from .metrics import closed_form_impulse, nonneg
from .model import I_DISS, I_IMPULSE, I_LOAD, I_WORK, N_STATE
from .trajectory import Trajectory
from .workspace import CELLS, KERNEL, over_cells

__all__ = ["ExactPluck", "System", "SUMMARY_COLUMNS", "exact_kernel", "exact_run",
           "forced_amplitude", "modal_terms", "mode_weights", "plectrum_work", "sweep",
           "system"]

# the sweep's columns after speed and w_d: the same as pluck_sweep's (docs/architecture.md,
# "Vocabulary"); contact_end is an event kind in the kernel, its name in the table
SUMMARY_COLUMNS = ("separation_time", "contact_end", "impulse", "max_contact_force",
                   "release_x", "release_v", "release_y", "rms_voltage", "harvested_energy")

# The eigensystems of both phases; they depend only on eta, kappa, rho and theta_e.
# w_c, w_f: the weight of each mode's term (:func:`mode_weights`).
System = namedtuple("System", ["A_c", "lam", "Vc", "Vc_inv", "mu", "Vf", "Vf_inv", "w_c",
                               "w_f"])
System.__doc__ = """The eigensystems of the contact and release phases (`system`).

Attributes
----------
A_c : numpy.ndarray
    The contact matrix of z = (x, v, y) [1/T].
lam, mu : numpy.ndarray
    Eigenvalues in contact and in release [1/T], ordered by `mode_weights`.
Vc, Vc_inv, Vf, Vf_inv : numpy.ndarray
    Their eigenvectors and the inverses [ND].
w_c, w_f : numpy.ndarray
    Mode weights (2 a pair, 1 a real mode, 0 a pair's partner) [ND].
"""

# The arrays of one run (:func:`exact_kernel` allocates them, its kernel allocates nothing):
# poles and residue rows of a release (its terms: 2 or 3) and of a contact (+ i omega), zero
# multiplicities, exponentials, the two square integrals, two states with quadratures, and the
# closed forms' scratch.
ExactWork = namedtuple("ExactWork", ["q_free", "R_free", "q_contact", "R_contact", "powers",
                                     "z", "sq", "s", "s_tmp", "z3", "cw"])


@njit(cache=True)
def new_exact_work(n_free, n_contact):
    return ExactWork(np.empty(n_free, np.complex128), np.empty((3, n_free), np.complex128),
                     np.empty(n_contact, np.complex128),
                     np.empty((3, n_contact), np.complex128),
                     np.zeros(SMALL_POLES, np.int64), np.empty(SMALL_POLES, np.complex128),
                     np.empty(2), np.zeros(N_STATE), np.zeros(N_STATE), np.empty(3),
                     new_scratch(SMALL_POLES))


def mode_weights(ev, V):
    """(eigenvalues, eigenvectors, weights) that fold each conjugate pair into one term: for a
    real solution the pair's residues are conjugate too, and
    Re(r e^{l t} + conj(r) e^{conj(l) t}) = Re(2 r e^{l t}). Weight 2 for the member with
    Im l > 0, 0 for its partner, 1 for a real eigenvalue, whose imaginary part (LAPACK's
    rounding) is set to exactly 0 so that its exponential is a real one. Every closed-form
    evaluation then costs one complex exponential per pair instead of two. The modes are
    reordered: pairs first, then real ones (the samplers' fast path), then the partners.

    Parameters
    ----------
    ev : array_like of complex
        Eigenvalues of a phase matrix [1/T].
    V : numpy.ndarray
        Its eigenvectors, one per column [ND].

    Returns
    -------
    tuple of numpy.ndarray
        (eigenvalues [1/T], eigenvectors [ND], weights [ND]), reordered alike.

    Raises
    ------
    RuntimeError
        A complex eigenvalue without its conjugate (no real matrix has one).
    """
    ev = np.array(ev, dtype=np.complex128)
    w = np.ones(len(ev))
    tol = 1e-12 * max(1.0, float(np.abs(ev).max()))
    for i in range(len(ev)):
        for j in range(i + 1, len(ev)):
            if (w[i] == 1.0 and w[j] == 1.0 and abs(ev[i].imag) > tol
                    and abs(ev[i] - np.conj(ev[j])) <= tol):
                hi, lo = (i, j) if ev[i].imag > 0 else (j, i)
                w[hi], w[lo] = 2.0, 0.0
    if np.any(np.abs(ev[w == 1.0].imag) > tol):  # a real matrix has none: fail loudly
        raise RuntimeError(f"an eigenvalue without its conjugate: {ev}")
    ev[w == 1.0] = ev[w == 1.0].real
    order = np.argsort(-np.where(w == 0.0, -1.0, w), kind="stable")  # 2s, 1s, then 0s
    return ev[order], np.ascontiguousarray(V[:, order]), w[order]


def system(p) -> System:
    """Eigendecompositions of the contact and release matrices of ``p`` (gamma must be 0).
    Kept for the last 1024 (eta, kappa, rho, theta_e): maps and sweeps ask for few distinct
    ones many times. The arrays are shared: no kernel writes to them, and neither may a
    caller (flagging them read-only would make numba compile every kernel a second time).

    Parameters
    ----------
    p : Parameters
        The model [ND]; only eta, kappa, rho and theta_e enter.

    Returns
    -------
    System
        The contact matrix A_c and both phases' eigenvalues [1/T], eigenvectors, their
        inverses and mode weights [ND].

    Raises
    ------
    ParameterError
        ``gamma`` is not 0.
    """
    if p.gamma != 0.0:
        raise ParameterError("gamma", p.gamma, "the exact method needs gamma = 0")
    return _system(float(p.eta), float(p.kappa), float(p.rho), float(p.theta_e))


@functools.lru_cache(maxsize=1024)
def _system(eta, kappa, rho, theta_e) -> System:
    contact = np.array([[0, 1, 0], [-1 - kappa, -eta, 1], [0, -theta_e, -rho]],
                       dtype=np.complex128)
    free = np.array([[0, 1, 0], [-1, -eta, 1], [0, -theta_e, -rho]], dtype=np.complex128)
    lam, Vc, w_c = mode_weights(*np.linalg.eig(contact))
    mu, Vf, w_f = mode_weights(*np.linalg.eig(free))
    return System(contact, lam, Vc, np.linalg.inv(Vc), mu, Vf, np.linalg.inv(Vf), w_c, w_f)


# --- one phase --------------------------------------------------------------------------------


@njit(**KERNEL, inline="always")
def forced_amplitude(A, om, f):
    """w solving (i omega I - A) w = (0, f, 0), by Cramer's rule (a 3 x 3 system: LAPACK's
    call overhead is ~20x the arithmetic); its three entries."""
    m00, m01, m02 = 1j * om - A[0, 0], -A[0, 1], -A[0, 2]
    m10, m11, m12 = -A[1, 0], 1j * om - A[1, 1], -A[1, 2]
    m20, m21, m22 = -A[2, 0], -A[2, 1], 1j * om - A[2, 2]
    det = (m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20)
           + m02 * (m10 * m21 - m11 * m20))
    return (-f * (m01 * m22 - m02 * m21) / det, f * (m00 * m22 - m02 * m20) / det,
            -f * (m00 * m21 - m01 * m20) / det)


@njit(**KERNEL, inline="always")
def _mat_vec(M, a0, a1, a2, j):
    """(M @ a)[j] for a 3 x 3 M."""
    return M[j, 0] * a0 + M[j, 1] * a1 + M[j, 2] * a2


@njit(**KERNEL)
def _contact_phase(p, sys, t_c, z_c, q, Rz):
    """Poles (the modes' terms, then i omega) and residue rows of x, v, y of a contact from
    (t_c, z_c[:3]), into q and Rz (3 x len(q))."""
    om = p[P_OMEGA]
    rot = np.exp(1j * plectrum_phase(t_c, p))
    w0, w1, w2 = forced_amplitude(sys.A_c, om, p[P_KAPPA] * p[P_R])
    w0, w1, w2 = w0 * rot, w1 * rot, w2 * rot
    # the homogeneous part takes what forcing misses: c = Vc^-1 (z_c - Im w)
    a0, a1, a2 = z_c[0] - w0.imag + 0j, z_c[1] - w1.imag + 0j, z_c[2] - w2.imag + 0j
    m = modal_terms(sys.lam, sys.Vc, sys.Vc_inv, sys.w_c, a0, a1, a2, q, Rz)
    q[m] = 1j * om
    Rz[0, m] = -1j * w0  # Im(a e^{i om tau}) = Re(-i a e^{i om tau})
    Rz[1, m] = -1j * w1
    Rz[2, m] = -1j * w2


@njit(**KERNEL)
def _release_phase(sys, z_s, q, Rf):
    """Poles and residue rows of x, v, y of a free vibration from the state z_s[:3], into
    q and Rf (3 x len(q)): one term per real mode and per conjugate pair."""
    modal_terms(sys.mu, sys.Vf, sys.Vf_inv, sys.w_f, z_s[0] + 0j, z_s[1] + 0j, z_s[2] + 0j,
                 q, Rf)


@njit(**KERNEL, inline="always")
def modal_terms(lam, V, V_inv, w, a0, a1, a2, q, R):
    """The modes' terms of z = V e^{Lambda tau} V^-1 a into q and the first columns of R: one
    per real mode and per conjugate pair (weights w, `mode_weights`). Returns their
    number."""
    m = 0
    for j in range(3):
        if w[j] == 0.0:  # the partner of a pair: folded into its twin
            continue
        q[m] = lam[j]
        c = _mat_vec(V_inv, a0, a1, a2, j) * w[j]
        for row in range(3):
            R[row, m] = V[row, j] * c
        m += 1
    return m


@njit(**KERNEL)
def _state_at(t0, q, Rz, t, z):
    for row in range(3):
        acc = 0.0
        for k in range(q.shape[0]):
            acc += (Rz[row, k] * np.exp(q[k] * (t - t0))).real
        z[row] = acc


@njit(**KERNEL)
def plectrum_work(p, t0, q, Rz, z, tau, x0, x1):
    """int f v dt over a contact phase: kappa int u v dt - kappa (x1^2 - x0^2)/2, with
    u = Re(U e^{i omega tau}) and v = Re sum r_v e^{q tau}: Re(a) Re(b) = Re(ab + a conj b)/2;
    z_k = e^{q_k tau}, so e^{(i omega + q_k) tau} = e^{i omega tau} z_k."""
    om = p[P_OMEGA]
    U = -1j * p[P_R] * np.exp(1j * plectrum_phase(t0, p))
    spin = np.exp(1j * om * tau)
    acc = 0.0
    for k in range(q.shape[0]):
        acc += 0.5 * (U * Rz[1, k] * e_integral(1j * om + q[k], tau, spin * z[k])).real
        acc += 0.5 * (U * np.conj(Rz[1, k]) * e_integral(1j * om + np.conj(q[k]), tau,
                                                     spin * np.conj(z[k]))).real
    return p[P_KAPPA] * (acc - 0.5 * (x1 * x1 - x0 * x0))


@njit(**KERNEL)
def _close_phase(p, t0, q, Rz, t1, s, contact, ws):
    """Add one phase's quadratures (impulse, work, dissipation, load energy) to s, whose
    x, v, y are the state at t0; then set x, v, y to the state at t1. One exponential per
    pole serves every integral."""
    tau = t1 - t0
    if tau == 0.0:  # an empty phase (a contact from the zone entry): nothing to add
        return
    n = q.shape[0]
    z, z1, sq = ws.z[:n], ws.z3, ws.sq
    for i in range(n):
        z[i] = exp_mode(q[i] * tau)
    for row in range(3):
        z1[row] = 0.0
        for i in range(n):
            z1[row] += (Rz[row, i] * z[i]).real
    if contact:
        ix = integral_at(q, Rz[0], z, tau)
        s[I_IMPULSE] += closed_form_impulse(p, t0, t1, ix)
        s[I_WORK] += plectrum_work(p, t0, q, Rz, z, tau, s[0], z1[0])
    square_integrals_at(q, Rz[1:], z, tau, sq)  # int v^2, int y^2
    s[I_DISS] += p[P_ETA] * nonneg(sq[0])
    s[I_LOAD] += p[P_RHO] / p[P_THETA] * nonneg(sq[1])
    for row in range(3):
        s[row] = z1[row]


# --- samples ------------------------------------------------------------------------------


@njit(**KERNEL)
def _sample_phase(p, t0, q, Rz, contact, s0, t_samples, lo, hi, out, lean, cw):
    """Fill the samples of one phase (rows lo..hi-1); s0 = the state and quadratures at t0.
    ``lean``: ``out`` has two columns, x and y, written in place. Else the columns are
    filled in place too: int y^2 first into S_HARVESTED (y into S_Y, overwritten next),
    then x, v, y."""
    t = t_samples[lo:hi]
    n = t.shape[0]
    if n == 0:
        return
    rows = out[lo:hi]
    if lean:
        sample_rows_kernel(t0, q, Rz[::2], t, rows, cw)
        return
    sample_simple_kernel(t0, q, Rz[2], t, rows[:, S_Y], rows[:, S_Y], rows[:, S_HARVESTED], False,
                   True, cw)
    sample_rows_kernel(t0, q, Rz, t, rows[:, S_X:S_Y + 1], cw)
    ratio = p[P_RHO] / p[P_THETA]
    for k in range(n):
        r = lo + k
        out[r, S_HARVESTED] = s0[I_LOAD] + ratio * nonneg(out[r, S_HARVESTED])
        if contact:
            out[r, S_FORCE] = p[P_KAPPA] * (plectrum_u(t[k], p) - out[r, S_X])
            ix = exp_integral(t0, q, Rz[0], t[k], False)
            out[r, S_IMPULSE] = s0[I_IMPULSE] + closed_form_impulse(p, t0, t[k], ix)
        else:
            out[r, S_FORCE] = 0.0
            out[r, S_IMPULSE] = s0[I_IMPULSE]


# --- the event-driven run -----------------------------------------------------------------


@njit(**KERNEL)
def _advance(p, ph_t0, q, Rz, contact, s_start, t1, t_samples, isamp, samples, lean, out, ws):
    """Sample the phase up to t1; write the state at t1 with quadratures to ``out`` (which
    may be s_start itself). Returns the next sample."""
    hi = isamp
    while hi < t_samples.shape[0] and t_samples[hi] <= t1:
        hi += 1
    _sample_phase(p, ph_t0, q, Rz, contact, s_start, t_samples, isamp, hi, samples, lean,
                  ws.cw)
    for j in range(s_start.shape[0]):
        out[j] = s_start[j]
    _close_phase(p, ph_t0, q, Rz, t1, out, contact, ws)
    return hi


FREE_WINDOW = 2.0 * math.pi  # release phases: max |x| searched one natural period at a time


@njit(**KERNEL)
def _phase_max_abs_x(p, t0, q, Rz, contact, t1, ws):
    """max |x| over the phase [t0, t1]. A release only loses energy, and |x| <= sqrt(2 E)
    (gamma = 0), so its search stops once that bound falls below the maximum found."""
    powers = ws.powers[:q.shape[0]]
    if contact:
        return max_abs_kernel(t0, q, Rz[0], powers, t0, t1, ws.cw)
    best = 0.0
    a = t0
    z = ws.z3
    while a < t1:
        b = min(a + FREE_WINDOW, t1)
        best = max(best, max_abs_kernel(t0, q, Rz[0], powers, a, b, ws.cw))
        _state_at(t0, q, Rz, b, z)
        if 2.0 * (0.5 * z[0] ** 2 + 0.5 * z[1] ** 2 + 0.5 * z[2] ** 2 / p[P_THETA]) <= best**2:
            break
        a = b
    return best


@njit(cache=True)
def exact_kernel(p, sys, entries, exits, t_end, t_samples, samples, events, track_x, lean):
    """From rest at t = 0 through the passes to t_end. Returns (n_events, final state,
    max |x| over the run if ``track_x`` else NaN). ``lean`` samples x and y only, into the
    two columns of ``samples`` (else it has N_SAMPLE_COLS). Jitted callers pass both flags
    through ``bool()``: a literal ``True``/``False`` argument makes numba compile a separate
    specialisation of this kernel and all it calls for each combination (~10 s each), while
    ``bool(...)`` is a plain boolean, so every caller runs the same compiled code."""
    s_fin = np.empty(N_STATE)
    n_ev, x_max = _run_kernel(p, sys, entries, exits, t_end, t_samples, samples, events,
                              track_x, lean, _work_for(sys), s_fin)
    return n_ev, s_fin, x_max


@njit(cache=True)
def _work_for(sys):
    """The ExactWork of a system: its release has one term per mode weight, its contact one
    more (the plectrum's forcing)."""
    n_free, n_contact = 0, 1
    for j in range(3):
        n_free += sys.w_f[j] != 0.0
        n_contact += sys.w_c[j] != 0.0
    return new_exact_work(n_free, n_contact)


@njit(**KERNEL)
def _run_kernel(p, sys, entries, exits, t_end, t_samples, samples, events, track_x, lean, ws,
                s_fin):
    """`exact_kernel` on the arrays of ``ws`` (no reference counts: workspace.KERNEL);
    the final state into s_fin. Returns (n_events, max |x|)."""
    s, s_tmp = ws.s, ws.s_tmp  # s: state and quadratures at the start of the current phase
    # the phase kind as a plain boolean (a literal would compile _advance once per value)
    free, contact = bool(False), bool(True)  # noqa: UP018 - not literals (see exact_kernel)
    for j in range(s.shape[0]):
        s[j] = 0.0
    powers3, powers4 = ws.powers[:ws.q_free.shape[0]], ws.powers[:ws.q_contact.shape[0]]
    t0 = 0.0
    q, Rz = ws.q_free, ws.R_free
    _release_phase(sys, s, q, Rz)
    isamp = int(0)  # noqa: UP018 - not a literal 0: one compiled _advance for every call
    n_ev = 0
    x_max = 0.0 if track_x else np.nan
    for k in range(entries.shape[0]):
        t_in = entries[k]
        if t_in >= t_end:
            break
        t_out = min(exits[k], t_end)
        isamp = _advance(p, t0, q, Rz, free, s, t_in, t_samples, isamp, samples, lean, s_tmp,
                         ws)
        n_ev = log_event(events, n_ev, ZONE_ENTRY, t_in, k, s_tmp, 0.0)
        if starts_at_entry(t_in, s_tmp[0], s_tmp[1], p):
            start = t_in
        else:
            start = first_switch_kernel(t0, q, Rz[0], powers3, p, t_in, t_out, free, ws.cw)
        while not math.isnan(start):
            if track_x:
                x_max = max(x_max, _phase_max_abs_x(p, t0, q, Rz, free, start, ws))
            isamp = _advance(p, t0, q, Rz, free, s, start, t_samples, isamp, samples, lean, s,
                             ws)
            n_ev = log_event(events, n_ev, CONTACT_START, start, k, s, 0.0)
            t0 = start
            q, Rz = ws.q_contact, ws.R_contact
            _contact_phase(p, sys, t0, s, q, Rz)
            end = first_switch_kernel(t0, q, Rz[0], powers4, p, t0, t_out, contact, ws.cw)
            kind = CONTACT_GEOMETRIC if math.isnan(end) else CONTACT_LOSS
            end = t_out if math.isnan(end) else end
            peak = p[P_KAPPA] * max_indentation_kernel(t0, q, Rz[0], powers4, p, t0, end, ws.cw)
            if track_x:
                x_max = max(x_max, _phase_max_abs_x(p, t0, q, Rz, contact, end, ws))
            isamp = _advance(p, t0, q, Rz, contact, s, end, t_samples, isamp, samples, lean, s, ws)
            n_ev = log_event(events, n_ev, kind, end, k, s, peak)
            t0 = end
            q, Rz = ws.q_free, ws.R_free
            _release_phase(sys, s, q, Rz)
            if kind == CONTACT_GEOMETRIC:
                break
            start = first_switch_kernel(t0, q, Rz[0], powers3, p, t0, t_out, free, ws.cw)
        isamp = _advance(p, t0, q, Rz, free, s, t_out, t_samples, isamp, samples, lean, s_tmp,
                         ws)
        n_ev = log_event(events, n_ev, ZONE_EXIT, t_out, k, s_tmp, 0.0)
    if track_x:
        x_max = max(x_max, _phase_max_abs_x(p, t0, q, Rz, free, t_end, ws))
    _advance(p, t0, q, Rz, free, s, t_end, t_samples, isamp, samples, lean, s_fin, ws)
    return n_ev, x_max


def exact_run(params, entries, exits, t_end, t_samples):
    """The exact method as a `plectrum.kernels.trajectory.Trajectory` (method "exact").

    From rest at t = 0 through the zone passes to t_end, the piezo on the resistor
    ``params.rho`` (other circuits: ``exact_circuit.exact_circuit_run``).

    Parameters
    ----------
    params : Parameters
        The model [ND] (gamma = 0).
    entries, exits : array_like of float
        Zone entry and exit times of each pass [T]; passes from t_end on are skipped.
    t_end : float
        End of the run [T].
    t_samples : array_like of float
        Sorted sample times [T].

    Returns
    -------
    Trajectory
        The run, method "exact" [ND] (no steps: n_steps = n_rejected = 0).

    Raises
    ------
    ParameterError
        ``gamma`` is not 0.
    """
    sys = system(params)
    entries = np.ascontiguousarray(entries, dtype=np.float64)
    exits = np.ascontiguousarray(exits, dtype=np.float64)
    t_samples = np.ascontiguousarray(t_samples, dtype=np.float64)
    samples = np.full((len(t_samples), N_SAMPLE_COLS), np.nan)
    capacity = 8 * (len(entries) + 1)
    while True:
        events = np.empty((capacity, N_EVENT_COLS))
        n_ev, final, _ = exact_kernel(params.kernel_array(), sys, entries, exits, float(t_end),
                                      t_samples, samples, events, False, False)
        if n_ev <= capacity:
            break
        capacity = 2 * n_ev
    return Trajectory(params, "exact", t_samples, samples, events[:n_ev], final, float(t_end),
                      0, 0)

# --- many runs in one call --------------------------------------------------------------------

SWEEP_EVENTS = 256  # event rows per single pluck: the zone entry and exit and 2 per contact
SWEEP_EPISODES = SWEEP_EVENTS // 2 - 1  # episodes a pluck may have (more: flagged)


@njit(cache=True)
def _summary_arrays(sys):
    """The arrays of `_summary_into` (``_sweep`` allocates them once for all its cells: ~25
    small allocations a pluck were ~1/4 of its time): the pass (entry 0, exit), the event
    log, no samples, the final state and the run's ExactWork."""
    return (np.zeros(1), np.zeros(1), np.empty((SWEEP_EVENTS, N_EVENT_COLS)), np.zeros(0),
            np.zeros((0, N_SAMPLE_COLS)), np.empty(N_STATE), _work_for(sys))


@njit(cache=True)
def _summary_into(p, sys, w_d, t_end, out, arrays):
    """One exact single pluck from rest (tau = 0 at first contact, phi0 = 0); fills ``out``
    with SUMMARY_COLUMNS (RMS voltage over (0, t_end)), a NaN row if the event log overflows.
    On the arrays of `_summary_arrays`, reused as an earlier pluck left them: the run only
    reads the entries (0) and writes the rest before it reads them."""
    entries, exits, events, t_samples, samples, final, ws = arrays
    exits[0] = zone_angle(w_d, p[P_R]) / p[P_OMEGA]
    # plain booleans: a literal would compile _run_kernel (and all under it) once more
    n_ev, _ = _run_kernel(p, sys, entries, exits, t_end, t_samples, samples, events,
                          bool(False), bool(False), ws, final)  # noqa: UP018 - see above
    out[:] = np.nan
    if n_ev > SWEEP_EVENTS:
        return
    peak = 0.0
    last = -1
    for r in range(n_ev):
        kind = int(events[r, EV_KIND])
        if kind == CONTACT_LOSS or kind == CONTACT_GEOMETRIC:
            peak = max(peak, events[r, EV_MAX_FORCE])
            last = r
    if last >= 0:
        out[0] = events[last, EV_T]
        out[1] = events[last, EV_KIND]
        out[4], out[5], out[6] = events[last, EV_X], events[last, EV_X + 1], \
            events[last, EV_X + 2]
    out[2] = final[I_IMPULSE]
    out[3] = peak
    out[7] = math.sqrt(max(final[I_LOAD], 0.0) * p[P_THETA] / p[P_RHO] / t_end)
    out[8] = final[I_LOAD]


@njit(**CELLS)
def _sweep(start, step, p_base, sys, speeds, overlaps, t_end, out):
    """Cells start, start + step, ... of the grid speeds x overlaps (workspace.over_cells)."""
    n_o = overlaps.shape[0]
    arrays = _summary_arrays(sys)  # every cell's run reuses them (the same system)
    p = p_base.copy()
    for c in range(start, speeds.shape[0] * n_o, step):
        p[:] = p_base
        p[P_OMEGA] = speeds[c // n_o] / p[P_R]
        _summary_into(p, sys, overlaps[c % n_o], t_end, out[c], arrays)


def sweep(base, speeds, overlaps, t_end: float = 500.0) -> pd.DataFrame:
    """Exact single plucks (gamma = 0) on the grid speeds x overlaps, in one numba call.

    Parameters
    ----------
    base : Parameters
        The model [ND] (gamma = 0); the speed changes through omega at the base's R.
    speeds : array_like
        Plucking speeds v_p [W/T] (> 0).
    overlaps : array_like
        Overlaps w_d [W] (0 < w_d < R, and within the closed form's cancellation limit).
    t_end : float, default 500
        End of each pluck [T].

    Returns
    -------
    pandas.DataFrame
        One row per pluck, speed-major [ND]: speed [W/T], w_d [W] and SUMMARY_COLUMNS (the
        whole pluck, re-contacts included): separation_time [T] (the end of the last
        contact), contact_end, impulse [W/T], max_contact_force [W], release_x [W],
        release_v [W/T], release_y [V], rms_voltage [V] over (0, t_end), harvested_energy
        [E].

    Raises
    ------
    ParameterError
        ``gamma`` is not 0, a speed is not finite and > 0, an overlap is outside (0, R) or
        below the closed form's cancellation limit at the fastest speed (``min_overlap``).
    RuntimeError
        A pluck overflowed its event log (too many contact episodes).
    """
    speeds = np.ascontiguousarray(speeds, dtype=np.float64)
    overlaps = np.ascontiguousarray(overlaps, dtype=np.float64)
    if np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ParameterError("speeds", speeds, "need finite speeds > 0")
    if np.any(~np.isfinite(overlaps)) or np.any(overlaps <= 0) or np.any(overlaps >= base.R):
        raise ParameterError("overlaps", overlaps, f"need 0 < w_d < R = {base.R}")
    w_min = min_overlap(speeds.max(initial=0.0), base.kappa)
    if overlaps.size and not closed_form_accurate(speeds.max(), base.kappa, overlaps.min()):
        raise ParameterError("overlaps", float(overlaps.min()), f"need w_d >= {w_min:.3g} at the "
                             f"fastest speed {speeds.max():g} (the closed form's "
                             "cancellation limit, closedform.MAX_CANCELLATION); use rk or "
                             "taylor sweeps below it")
    out = np.empty((len(speeds) * len(overlaps), len(SUMMARY_COLUMNS)))
    over_cells(_sweep, out.shape[0], base.replace(phi0=0.0).kernel_array(), system(base),
               speeds, overlaps, float(t_end), out)
    if np.isnan(out[:, 0]).any():
        raise RuntimeError(f"a pluck has more than {SWEEP_EPISODES} contact episodes")
    # one DataFrame from whole columns (inserting columns and mapping names row by row cost
    # ~0.4 ms per call, most of a small sweep)
    cols = {"speed": np.repeat(speeds, len(overlaps)), "w_d": np.tile(overlaps, len(speeds))}
    cols.update({name: out[:, i] for i, name in enumerate(SUMMARY_COLUMNS)})
    cols["contact_end"] = np.array(EVENT_NAMES, dtype=object)[
        cols["contact_end"].astype(np.int64)]
    return pd.DataFrame(cols)


@njit(cache=True)
def _series(p, sys, w_d, t, xy):
    """x and y (the columns of xy) of an exact pluck on the sorted sample times t (from
    tau = 0)."""
    entries = np.zeros(1)
    exits = np.array([zone_angle(w_d, p[P_R]) / p[P_OMEGA]])
    events = np.empty((SWEEP_EVENTS, N_EVENT_COLS))  # log_event writes whole rows
    n_ev, _, _ = exact_kernel(p, sys, entries, exits, t[-1], t, xy, events,
                              bool(False), bool(True))  # noqa: UP018 - plain booleans, see exact_kernel
    if n_ev > SWEEP_EVENTS:
        return -math.inf  # the event log overflowed (the caller raises)
    for r in range(n_ev - 1, -1, -1):
        kind = int(events[r, EV_KIND])
        if kind == CONTACT_LOSS or kind == CONTACT_GEOMETRIC:
            return events[r, EV_T]
    return np.nan


class ExactPluck:
    """Exact gamma = 0 single plucks at fixed eta, kappa, rho, theta_e: the eigensystems are
    computed once, each `series` call is one numba kernel (for benchmarks and maps).

    Parameters
    ----------
    base : Parameters
        The model [ND] (gamma = 0); its phi0 is set to 0 (first contact at tau = 0) and each
        speed is reached through omega at its R.

    Raises
    ------
    ParameterError
        ``gamma`` is not 0.
    """

    def __init__(self, base):
        self.base = base.replace(phi0=0.0)
        self._sys = system(base)
        self._p = self.base.kernel_array()

    def series(self, speed: float, w_d: float, t):
        """(x, y) on the sample times t (tau = 0 at first contact) and the separation time.

        Parameters
        ----------
        speed : float
            Plucking speed v_p [W/T] (finite, > 0).
        w_d : float
            Overlap [W].
        t : array_like of float
            Sorted sample times from 0 [T]; the pluck runs to t[-1].

        Returns
        -------
        tuple of (numpy.ndarray, numpy.ndarray, float)
            x [W] and y [V] at t, and the end of the last contact [T] (NaN if none).

        Raises
        ------
        ParameterError
            ``speed`` is not finite and > 0.
        RuntimeError
            The pluck has more than SWEEP_EPISODES contact episodes (its event log is full).
        """
        speed = float(speed)
        if not (math.isfinite(speed) and speed > 0.0):
            raise ParameterError("speed", speed, "must be finite and > 0")
        p = self._p.copy()  # as base.with_speed(speed), without a Parameters per call
        p[P_OMEGA] = speed / self.base.R
        t = np.ascontiguousarray(t, dtype=np.float64)
        xy = np.empty((len(t), 2))
        t_s = _series(p, self._sys, float(w_d), t, xy)
        if t_s == -math.inf:
            raise RuntimeError(f"the pluck has more than {SWEEP_EPISODES} contact episodes")
        return xy[:, 0], xy[:, 1], t_s
