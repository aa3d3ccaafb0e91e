"""Sums of exponentials x(t) = Re sum_i r_i (t - t0)^m_i exp(p_i (t - t0)): values, samples,
integrals, and the contact-law searches on them.

Every closed form in plectrum has this shape: the exact gamma = 0 phases
(`plectrum.kernels.exact`, from eigensystems) and the paper's Laplace-Pade phases
(`plectrum.kernels.pade`, from DTM series).
This module knows nothing about where the poles came from.

* `cf_value` -- one value (or time derivative);
* `sample_simple` -- value, derivative and int x^2 on a sorted grid. On a uniform grid each
  sample costs one complex multiply per pole, z_{k+1} = z_k e^{p dt}, re-anchored with an exact
  exponential every ``REANCHOR`` samples so rounding stays below ~1e-13;
* `exp_sum_integrals` -- int x dt and int x^2 dt in closed form;
* `first_switch` / `max_indentation` / `max_abs` -- the first crossing of
  delta = u - x that switches the contact state (`plectrum.kernels.contact.is_switch`), the
  largest delta (peak force) and the largest |x| on an interval: a sign scan, then Illinois
  (`plectrum.kernels.roots`) on the function or on its derivative, both in closed form.

Each of these public functions allocates a `Scratch` and calls its kernel (``..._kernel``,
``_square_kernel``), which
allocates nothing and runs without numba's runtime (``workspace.KERNEL``, no reference
counts); `plectrum.kernels.exact` calls the kernels directly with one scratch per run.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..parameters import P_OMEGA, P_R
from .contact import hidden_crossing, is_switch, plectrum_du, plectrum_phase, plectrum_u
from .roots import MAX_ITER, bracket_small, illinois_update, secant_point
from .workspace import KERNEL

__all__ = ["ClosedForm", "MAX_CANCELLATION", "REANCHOR", "SCAN_CHUNK", "Scratch",
           "cancellation_measure", "cf_value", "closed_form_accurate", "e_integral",
           "exp_integral", "exp_mode", "exp_sum_integrals", "first_fall_kernel", "first_switch",
           "first_switch_kernel",
           "gauss_legendre", "grid_cells", "integral_at", "max_abs", "max_abs_kernel",
           "max_indentation", "max_indentation_kernel", "min_overlap", "new_scratch",
           "sample_rows", "sample_rows_kernel", "sample_simple", "sample_simple_kernel",
           "square_integral", "square_integrals_at", "square_kernel"]

# The cancellation limit of every closed form of a contact phase (exact, mdtm). A contact
# phase is the particular solution of the plectrum's forcing (velocity amplitude ~v_p) plus
# free modes that cancel it at the phase's start; where the indentation grows slowly compared
# with v_p, the state and its integrals are small differences of O(v_p) terms. Measured on 80
# plucks from rest (kappa 10 ... 1000, v_p 0.5 ... 90, w_d 1e-3 ... 3, against taylor at
# rtol 1e-13): the relative error of the impulse and the harvested energy grows as g^2,
# g = v_p^2 / (kappa w_d^2), with error / g^2 <= 1.3e-15 (w_d = 1e-6 at v_p = 24 gave an
# impulse of 9.7e-16 for 6.6e-12). At g <= MAX_CANCELLATION the largest error, over a
# second sample of 110 plucks near the limit (kappa 10 ... 1000, v_p 0.5 ... 90; rk and
# taylor agree to 5e-11 there), was 1.2e-7, at v_p <= 1 (slow plucks lose a few more digits);
# <= 1.1e-8 at v_p >= 3; above the limit errors reach 1e-6 ... 1e-2. Beyond the limit the
# closed-form methods are refused (plectrum.validation) or, in the batch's auto mode, not
# used; tests/test_validation.py samples the accepted range against taylor.
MAX_CANCELLATION = 3e3


def cancellation_measure(speed, kappa, w_d):
    """g = v_p^2 / (kappa w_d^2), the closed forms' cancellation measure (numpy-friendly).

    Parameters
    ----------
    speed : float or numpy.ndarray
        Plucking speed v_p [W/T].
    kappa : float or numpy.ndarray
        Contact stiffness [ND].
    w_d : float or numpy.ndarray
        Overlap [W].

    Returns
    -------
    float or numpy.ndarray
        g [ND], elementwise.
    """
    return speed * speed / (kappa * w_d * w_d)


def closed_form_accurate(speed, kappa, w_d):
    """Inside the cancellation limit (g <= MAX_CANCELLATION): the one test every caller of the
    closed forms applies (numpy-friendly).

    Parameters
    ----------
    speed : float or numpy.ndarray
        Plucking speed v_p [W/T].
    kappa : float or numpy.ndarray
        Contact stiffness [ND].
    w_d : float or numpy.ndarray
        Overlap [W].

    Returns
    -------
    bool or numpy.ndarray
        True where g <= MAX_CANCELLATION [ND], elementwise.
    """
    return cancellation_measure(speed, kappa, w_d) <= MAX_CANCELLATION


def min_overlap(speed, kappa):
    """The smallest overlap the closed forms accept at this plucking speed and stiffness.

    Parameters
    ----------
    speed : float
        Plucking speed v_p [W/T].
    kappa : float
        Contact stiffness [ND].

    Returns
    -------
    float
        |v_p| / sqrt(kappa MAX_CANCELLATION), the w_d at which g = MAX_CANCELLATION [W].
    """
    return abs(speed) / math.sqrt(kappa * MAX_CANCELLATION)


REANCHOR = 256  # samples between exact exponentials on a uniform grid
DEAD, MAX_DECAY = 1e-100, 460.0  # a decayed mode; the largest fall e^-x within one block
EXP_CLIP = 700.0  # exponent clip: the result never overflows (a last guard)
PEAK_TOL = 1e-12  # a maximum's location, relative: its value is then exact to ~1e-24
CELLS_PER_PERIOD = 16  # sign-scan cells per period of the fastest mode
SCAN_CHUNK = 2 * 256  # scan points per pass over the scratch row (a multiple of REANCHOR)
SMALL_POLES, SMALL_ROWS = 4, 4  # the fast sampler's sizes (the exact method: 3-4 poles)

# The scratch arrays of the searches and samplers, so that they allocate nothing and compile
# without numba's runtime (workspace.KERNEL): per-sample factors and exponentials of n poles,
# the padded poles and rows of _sample_small, the pair kernel of square_kernel, and one chunk
# of a sign scan. The public functions below allocate one and call the ``_`` kernel;
# plectrum.kernels.exact keeps one per run.
Scratch = namedtuple("Scratch", ["step", "z", "P", "A", "K1", "K2", "scan"])
Scratch.__doc__ = """Scratch arrays of the closed-form searches and samplers (`new_scratch`).

Attributes
----------
step, z : numpy.ndarray
    Per-sample factors e^{p dt} and exponentials e^{p tau} of up to n poles [ND].
P, A : numpy.ndarray
    The small sampler's padded poles [1/T] and residue rows [ND].
K1, K2 : numpy.ndarray
    The pair kernel of `square_kernel` (n x n) [ND].
scan : numpy.ndarray
    One chunk of a sign scan, 2 x (SCAN_CHUNK + 1) [ND].
"""


@njit(cache=True)
def new_scratch(n):
    """Scratch for closed forms of up to n poles."""
    m = max(n, SMALL_POLES)
    return Scratch(np.empty(m, np.complex128), np.empty(m, np.complex128),
                   np.zeros(SMALL_POLES, np.complex128),
                   np.zeros((SMALL_ROWS, SMALL_POLES), np.complex128),
                   np.zeros((m, m), np.complex128), np.zeros((m, m), np.complex128),
                   np.empty((2, SCAN_CHUNK + 1)))


@njit(**KERNEL)
def exp_mode(z):
    """e^z, its real part clipped at EXP_CLIP; a real z (a real pole) costs no sin/cos."""
    if z.imag == 0.0:
        return complex(math.exp(min(z.real, EXP_CLIP)), 0.0)
    if z.real > EXP_CLIP:
        z = complex(EXP_CLIP, z.imag)
    return np.exp(z)


@njit(**KERNEL)
def cf_value(t0, poles, residues, powers, t, deriv):
    """Re sum r (t-t0)^m e^{p (t-t0)} (deriv = 0) or its time derivative (deriv = 1)."""
    tau = t - t0
    acc = 0.0
    for i in range(poles.shape[0]):
        e = exp_mode(poles[i] * tau) * residues[i]
        m = powers[i]
        if deriv == 0:
            term = e * tau**m if m > 0 else e
        else:
            term = e * poles[i] * tau**m if m > 0 else e * poles[i]
            if m > 0:
                term += e * m * tau ** (m - 1)
        acc += term.real
    return acc


@njit(**KERNEL)
def eval_closed_form(t0, poles, residues, powers, t, out, deriv):
    for k in range(t.shape[0]):
        out[k] = cf_value(t0, poles, residues, powers, t[k], deriv)


@njit(cache=True)
def square_kernel(poles, residues):
    """x^2 = Re sum_ij [r_i r_j e^{(p_i+p_j) tau} + r_i conj(r_j) e^{(p_i+conj p_j) tau}] / 2:
    the pair coefficients K = c / q, the constant sum K, and the coefficient of tau from the
    pairs with q = 0 (undamped forcing poles +-i omega)."""
    n = poles.shape[0]
    K1 = np.zeros((n, n), np.complex128)
    K2 = np.zeros((n, n), np.complex128)
    k_sum, lin = _square_kernel(poles, residues, K1, K2)
    return K1, K2, k_sum, lin


@njit(**KERNEL)
def _square_kernel(poles, residues, K1, K2):
    """`square_kernel` into K1, K2 (n x n at least); returns (k_sum, lin)."""
    n = poles.shape[0]
    lin = 0.0
    k_sum = 0.0
    for i in range(n):
        for j in range(n):
            q1 = poles[i] + poles[j]
            q2 = poles[i] + np.conj(poles[j])
            c1 = 0.5 * residues[i] * residues[j]
            c2 = 0.5 * residues[i] * np.conj(residues[j])
            K1[i, j] = 0.0
            K2[i, j] = 0.0
            if abs(q1) > 1e-13:
                K1[i, j] = c1 / q1
            else:
                lin += c1.real
            if abs(q2) > 1e-13:
                K2[i, j] = c2 / q2
            else:
                lin += c2.real
            k_sum += (K1[i, j] + K2[i, j]).real
    return k_sum, lin


@njit(**KERNEL)
def square_integral(K1, K2, k_sum, lin, z, tau):
    """int_0^tau x^2 given the pair kernel of `square_kernel` and z_i = e^{p_i tau}."""
    q = 0.0
    for i in range(z.shape[0]):
        acc = 0.0 + 0.0j
        for j in range(z.shape[0]):
            acc += K1[i, j] * z[j] + K2[i, j] * np.conj(z[j])
        q += (z[i] * acc).real
    return q - k_sum + lin * tau


@njit(**KERNEL)
def _is_uniform(t):
    if t.shape[0] < 3:
        return False
    dt = t[1] - t[0]
    for k in range(2, t.shape[0]):
        if abs(t[k] - t[k - 1] - dt) > 1e-9 * abs(dt):
            return False
    return True


@njit(**KERNEL)
def _steps(poles, dt, step):
    """The per-sample factors e^{p_i dt} of a uniform grid, into step."""
    for i in range(poles.shape[0]):
        step[i] = np.exp(poles[i] * dt)


@njit(**KERNEL)
def _anchor(z, poles, tau):
    """z_i = e^{p_i tau}, exactly (the start of a block of the recurrence); below DEAD it is
    set to 0 (a decayed mode: its term is lost in the rounding of any other)."""
    for i in range(poles.shape[0]):
        z[i] = exp_mode(poles[i] * tau)
        if z[i].real * z[i].real + z[i].imag * z[i].imag < DEAD * DEAD:  # (abs: a hypot)
            z[i] = 0.0


@njit(**KERNEL)
def _block(poles, dt, uniform):
    """Samples per block of the recurrence: REANCHOR, fewer where a fast-decaying mode would
    fall by more than e^-MAX_DECAY within a block (so a live mode, >= DEAD at the anchor,
    never reaches the subnormal numbers, whose arithmetic is ~100x slower, before the next
    anchor); 1 (an exponential per sample) off a uniform grid."""
    if not uniform:
        return 1
    fastest = 0.0
    for i in range(poles.shape[0]):
        fastest = max(fastest, -poles[i].real * abs(dt))
    if fastest * REANCHOR <= MAX_DECAY:
        return REANCHOR
    return max(1, int(MAX_DECAY / fastest))


@njit(**KERNEL)
def _recurrence(poles, t, uniform, step):
    """Samples per block of the recurrence on the sorted grid t; the per-sample factors
    e^{p_i dt} into step."""
    dt = t[1] - t[0] if t.shape[0] > 1 else 0.0
    _steps(poles, dt, step)
    return _block(poles, dt, uniform)


@njit(**KERNEL, inline="always")
def _next(z, step, advance):
    """One step of the recurrence, z_i <- z_i e^{p_i dt} (if ``advance``: not at an anchor)."""
    if advance:
        for i in range(z.shape[0]):
            z[i] *= step[i]


@njit(**KERNEL, inline="always")
def _terms(residues, poles, z, want_slope):
    """(Re sum r_i z_i, Re sum r_i p_i z_i): value and slope from the exponentials z."""
    v = 0.0
    d = 0.0
    for i in range(poles.shape[0]):
        w = residues[i] * z[i]
        v += w.real
        if want_slope:
            d += (w * poles[i]).real
    return v, d


@njit(cache=True)
def sample_simple(t0, poles, residues, t, val, der, sq, want_der, want_sq):
    """x, x' and int_{t0}^t x^2 at every sorted t (simple poles only); ``der``/``sq`` are
    written only when asked. Recurrence on a uniform grid, an exponential per sample else."""
    sample_simple_kernel(t0, poles, residues, t, val, der, sq, want_der, want_sq,
                   new_scratch(poles.shape[0]))


@njit(**KERNEL)
def sample_simple_kernel(t0, poles, residues, t, val, der, sq, want_der, want_sq, cw):
    """`sample_simple` with the scratch cw."""
    nt = t.shape[0]
    if nt == 0:
        return
    n = poles.shape[0]
    K1, K2, step, z = cw.K1, cw.K2, cw.step[:n], cw.z[:n]
    k_sum = lin = 0.0
    if want_sq:
        k_sum, lin = _square_kernel(poles, residues, K1, K2)
    block = _recurrence(poles, t, _is_uniform(t), step)
    for k0 in range(0, nt, block):
        _anchor(z, poles, t[k0] - t0)
        for k in range(k0, min(k0 + block, nt)):
            _next(z, step, k > k0)
            v, d = _terms(residues, poles, z, want_der)
            val[k] = v
            if want_der:
                der[k] = d
            if want_sq:
                sq[k] = square_integral(K1, K2, k_sum, lin, z, t[k] - t0)


@njit(cache=True)
def sample_rows(t0, poles, rows, t, out):
    """out[k, r] = Re sum_i rows[r, i] e^{p_i (t_k - t0)} for several residue rows that share
    the poles (x, v, y of one phase): one recurrence of the exponentials serves every row.

    Up to SMALL_POLES poles and SMALL_ROWS rows on a uniform grid take
    `_sample_small` (everything in registers, ~5 ns per sample); the rest the
    array loop below."""
    sample_rows_kernel(t0, poles, rows, t, out, new_scratch(poles.shape[0]))


@njit(**KERNEL)
def sample_rows_kernel(t0, poles, rows, t, out, cw):
    """`sample_rows` with the scratch cw."""
    n, nt, nr = poles.shape[0], t.shape[0], rows.shape[0]
    if nt == 0 or nr == 0:
        return
    uniform = _is_uniform(t)
    if uniform and n <= SMALL_POLES and nr <= SMALL_ROWS:
        _sample_small(t0, poles, rows, t, out, cw)
        return
    step, z = cw.step[:n], cw.z[:n]
    block = _recurrence(poles, t, uniform, step)
    for k0 in range(0, nt, block):
        _anchor(z, poles, t[k0] - t0)
        for k in range(k0, min(k0 + block, nt)):
            _next(z, step, k > k0)
            for r in range(nr):
                acc = 0.0
                for i in range(n):
                    acc += rows[r, i].real * z[i].real - rows[r, i].imag * z[i].imag
                out[k, r] = acc


@njit(**KERNEL)
def _sample_small(t0, poles, rows, t, out, cw):
    """`sample_rows` for <= 4 poles and <= 4 rows on a uniform grid, unrolled: the
    poles and residues padded with zeros sit in scalars, so the loop keeps them in registers
    (an array loop of this size runs ~4x slower: its trip counts are too short to vectorise
    and every store to ``out`` may alias the state)."""
    n, nt, nr = poles.shape[0], t.shape[0], rows.shape[0]
    P, A, step, z = cw.P, cw.A, cw.step[:SMALL_POLES], cw.z[:SMALL_POLES]
    for i in range(SMALL_POLES):
        P[i] = poles[i] if i < n else 0.0
        for r in range(SMALL_ROWS):
            A[r, i] = rows[r, i] if i < n and r < nr else 0.0
    dt = t[1] - t[0]
    block = _block(P, dt, True)
    _steps(P, dt, step)
    s0, s1, s2, s3 = step[0], step[1], step[2], step[3]
    a0, a1, a2, a3 = A[0, 0], A[0, 1], A[0, 2], A[0, 3]
    b0, b1, b2, b3 = A[1, 0], A[1, 1], A[1, 2], A[1, 3]
    c0, c1, c2, c3 = A[2, 0], A[2, 1], A[2, 2], A[2, 3]
    d0, d1, d2, d3 = A[3, 0], A[3, 1], A[3, 2], A[3, 3]
    four = n == 4
    if n == 2 and nr <= 2 and P[1].imag == 0.0:  # (then e^{P[1] dt} is real too)
        # a free phase sampled lean (x, y), one conjugate pair (folded) and one real mode:
        # the bulk of a long run; the real mode's recurrence is a real multiply
        s1r = step[1].real
        a1r, b1r = a1.real, b1.real
        for k0 in range(0, nt, block):
            _anchor(z, P, t[k0] - t0)
            z0, z1r = z[0], z[1].real
            for k in range(k0, min(k0 + block, nt)):
                out[k, 0] = (a0 * z0).real + a1r * z1r
                if nr > 1:
                    out[k, 1] = (b0 * z0).real + b1r * z1r
                z0 *= s0
                z1r *= s1r
        return
    if n <= 3 and nr <= 2:  # a lean free phase of other modes
        for k0 in range(0, nt, block):
            _anchor(z, P, t[k0] - t0)
            z0, z1, z2 = z[0], z[1], z[2]
            for k in range(k0, min(k0 + block, nt)):
                out[k, 0] = (a0 * z0).real + (a1 * z1).real + (a2 * z2).real
                if nr > 1:
                    out[k, 1] = (b0 * z0).real + (b1 * z1).real + (b2 * z2).real
                z0 *= s0
                z1 *= s1
                z2 *= s2
        return
    for k0 in range(0, nt, block):
        _anchor(z, P, t[k0] - t0)
        z0, z1, z2, z3 = z[0], z[1], z[2], z[3]
        for k in range(k0, min(k0 + block, nt)):
            r0 = (a0 * z0).real + (a1 * z1).real + (a2 * z2).real
            r1 = (b0 * z0).real + (b1 * z1).real + (b2 * z2).real
            if four:
                r0 += (a3 * z3).real
                r1 += (b3 * z3).real
            out[k, 0] = r0
            if nr > 1:
                out[k, 1] = r1
            if nr > 2:
                r2 = (c0 * z0).real + (c1 * z1).real + (c2 * z2).real
                if four:
                    r2 += (c3 * z3).real
                out[k, 2] = r2
            if nr > 3:
                r3 = (d0 * z0).real + (d1 * z1).real + (d2 * z2).real
                if four:
                    r3 += (d3 * z3).real
                out[k, 3] = r3
            z0 *= s0
            z1 *= s1
            z2 *= s2
            z3 *= s3


@njit(**KERNEL)
def e_integral(q, tau, e):
    """int_0^tau e^{q t} dt given e = e^{q tau}."""
    if (q.real * q.real + q.imag * q.imag) * tau * tau < 1e-16:  # |q| tau < 1e-8, no hypot
        return tau * (1.0 + 0.5 * q * tau)
    return (e - 1.0) / q


@njit(**KERNEL)
def exp_integral(t0, poles, residues, t, square):
    """int_{t0}^{t} x (square = False) or x^2 (square = True), x = Re sum r e^{p (t - t0)}.

    Re(a) Re(b) = Re(a b + a conj(b)) / 2 turns x^2 into pairs of exponentials."""
    n = poles.shape[0]
    tau = t - t0
    acc = 0.0
    for i in range(n):
        ei = np.exp(poles[i] * tau)
        if not square:
            acc += (residues[i] * e_integral(poles[i], tau, ei)).real
            continue
        for j in range(n):
            ej = np.exp(poles[j] * tau)
            rr = residues[i] * residues[j]
            rc = residues[i] * np.conj(residues[j])
            acc += 0.5 * (rr * e_integral(poles[i] + poles[j], tau, ei * ej)).real
            acc += 0.5 * (rc * e_integral(poles[i] + np.conj(poles[j]), tau,
                                      ei * np.conj(ej))).real
    return acc


@njit(**KERNEL)
def integral_at(poles, residues, z, tau):
    """int_0^tau Re sum_i r_i e^{p_i t} dt from the exponentials z_i = e^{p_i tau} a caller
    already has (`exp_integral` computes them itself)."""
    acc = 0.0
    for i in range(poles.shape[0]):
        acc += (residues[i] * e_integral(poles[i], tau, z[i])).real
    return acc


@njit(**KERNEL)
def square_integrals_at(poles, rows, z, tau, out):
    """out[r] = int_0^tau (Re sum_i rows[r, i] e^{p_i t})^2 dt for every row, from the
    exponentials z_i = e^{p_i tau}: each pair integral once for all rows
    (they share the poles: v and y of one phase)."""
    n = poles.shape[0]
    for r in range(rows.shape[0]):
        out[r] = 0.0
    for i in range(n):
        for j in range(i, n):
            w = 0.5 if i == j else 1.0
            e1 = e_integral(poles[i] + poles[j], tau, z[i] * z[j])
            e2 = e_integral(poles[i] + np.conj(poles[j]), tau, z[i] * np.conj(z[j]))
            for r in range(rows.shape[0]):
                ri, rj = rows[r, i], rows[r, j]
                out[r] += w * ((ri * rj * e1).real + (ri * np.conj(rj) * e2).real)


@njit(**KERNEL)
def exp_sum_integrals(t0, poles, residues, t, out, square):
    """`exp_integral` at every t."""
    for k in range(t.shape[0]):
        out[k] = exp_integral(t0, poles, residues, t[k], square)


# --- the contact law on a closed form -------------------------------------------------------


@njit(**KERNEL)
def _delta(t, t0, poles, residues, powers, p):
    """delta = u - x at t, x the closed form."""
    return plectrum_u(t, p) - cf_value(t0, poles, residues, powers, t, 0)


@njit(**KERNEL)
def _root(t0, poles, residues, powers, p, a, fa, b, fb, slope=False):
    """The zero of delta (or of its slope) in [a, b] (fa, fb of opposite sign), by Illinois.
    (Newton on delta, delta' converges in fewer evaluations but lands on the other side of
    the root as often as not; in a grazing chatter that ulp decides whether the next scan
    sees a re-contact at once, so the bracket-keeping Illinois stays.)"""
    side = 0
    for _ in range(MAX_ITER):
        c = secant_point(a, fa, b, fb)
        fc = (_ddelta(c, t0, poles, residues, powers, p) if slope
              else _delta(c, t0, poles, residues, powers, p))
        if fc == 0.0:
            return c
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, side, c, fc)
        if bracket_small(a, b, 4e-16):
            break
    return secant_point(a, fa, b, fb)


@njit(**KERNEL)
def _ddelta(t, t0, poles, residues, powers, p):
    """d delta / dt = u' - x'."""
    return plectrum_du(t, p) - cf_value(t0, poles, residues, powers, t, 1)


@njit(**KERNEL)
def _peak(t0, poles, residues, powers, p, lo, hi, row_abs):
    """The largest delta (or |x| if ``row_abs``) on [lo, hi], a bracket around the best grid
    point: where the derivative changes sign inside it, its root (Illinois), else an end."""
    if row_abs:
        s_lo = cf_value(t0, poles, residues, powers, lo, 1)
        s_hi = cf_value(t0, poles, residues, powers, hi, 1)
        sign = 1.0 if cf_value(t0, poles, residues, powers, 0.5 * (lo + hi), 0) >= 0 else -1.0
        f_lo, f_hi = sign * s_lo, sign * s_hi
    else:
        f_lo = _ddelta(lo, t0, poles, residues, powers, p)
        f_hi = _ddelta(hi, t0, poles, residues, powers, p)
        sign = 1.0
    if not (f_lo > 0.0 > f_hi):
        return -np.inf  # monotone in the bracket: the grid already holds its maximum
    side = 0
    a, fa, b, fb = lo, f_lo, hi, f_hi
    for _ in range(MAX_ITER):
        c = secant_point(a, fa, b, fb)
        if row_abs:
            fc = sign * cf_value(t0, poles, residues, powers, c, 1)
        else:
            fc = _ddelta(c, t0, poles, residues, powers, p)
        if fc == 0.0:
            break
        a, fa, b, fb, side = illinois_update(a, fa, b, fb, side, c, fc)
        if bracket_small(a, b, PEAK_TOL):
            break
    c = secant_point(a, fa, b, fb)
    if row_abs:
        return abs(cf_value(t0, poles, residues, powers, c, 0))
    return _delta(c, t0, poles, residues, powers, p)


@njit(**KERNEL)
def grid_cells(poles, a, b):
    """Sign-scan cells on [a, b]: CELLS_PER_PERIOD per period of the fastest mode (or of the
    unit natural period), at least CELLS_PER_PERIOD."""
    fastest = 1.0
    for i in range(poles.shape[0]):
        fastest = max(fastest, abs(poles[i].imag))
    return max(CELLS_PER_PERIOD,
               int(math.ceil((b - a) * fastest / (2 * math.pi) * CELLS_PER_PERIOD)))


# what _scan_chunk evaluates: delta (and its slope), |x|, or x and its slope
SCAN_DELTA, SCAN_DELTA_SLOPE, SCAN_ABS, SCAN_VALUE_SLOPE = 0, 1, 2, 3


@njit(**KERNEL)
def _scan_chunk(t0, poles, residues, powers, p, a, b, n_grid, c0, c1, mode, cw):
    """Points c0..c1 of the scan of [a, b] at a + i (b - a)/n_grid, i = 0..n_grid (the last
    exactly b), into columns 0..c1-c0 of cw.scan: rows (delta, delta') for SCAN_DELTA_SLOPE,
    delta for SCAN_DELTA, |x| for SCAN_ABS, (x, x') for SCAN_VALUE_SLOPE (these two read no
    plectrum: p may be any array). c0 and, below n_grid, c1 are multiples of the
    block of the recurrence, so a chunked scan computes the same points as one pass.

    The points are a uniform grid, so the exponentials follow the recurrence of
    `sample_rows` and the plectrum u = R Im e^{i(omega t + phi0)} a rotation (~30x
    cheaper than an exponential per pole and point); repeated poles are evaluated point by
    point. The end point is evaluated exactly."""
    out = cw.scan
    n = poles.shape[0]
    h = (b - a) / n_grid
    simple = True
    for i in range(n):
        simple = simple and powers[i] == 0
    last = c1 if c1 < n_grid else n_grid - 1  # the points of the recurrence
    if simple:
        block = _block(poles, h, True)
        step, z = cw.step[:n], cw.z[:n]
        _steps(poles, h, step)
        R, om = 0.0, 0.0
        plain = mode == SCAN_ABS or mode == SCAN_VALUE_SLOPE  # no plectrum
        if not plain:
            R, om = p[P_R], p[P_OMEGA]
        rot = complex(math.cos(om * h), math.sin(om * h))
        for k0 in range(c0, last + 1, block):
            ta = a + k0 * h
            _anchor(z, poles, ta - t0)
            ph = plectrum_phase(ta, p) if not plain else 0.0
            w = complex(math.cos(ph), math.sin(ph))
            for k in range(k0, min(k0 + block, last + 1)):
                if k > k0:
                    w *= rot
                _next(z, step, k > k0)
                x, dx = _terms(residues, poles, z,
                               mode == SCAN_DELTA_SLOPE or mode == SCAN_VALUE_SLOPE)
                if mode == SCAN_ABS:
                    out[0, k - c0] = abs(x)
                elif mode == SCAN_VALUE_SLOPE:
                    out[0, k - c0] = x
                    out[1, k - c0] = dx
                else:
                    out[0, k - c0] = R * w.imag - x
                    out[1, k - c0] = R * om * w.real - dx
    for k in range(c0 if not simple else last + 1, c1 + 1):
        t = a + k * h if k < n_grid else b
        if mode == SCAN_ABS:
            out[0, k - c0] = _abs_value(t, t0, poles, residues, powers)
        elif mode == SCAN_VALUE_SLOPE:
            out[0, k - c0] = cf_value(t0, poles, residues, powers, t, 0)
            out[1, k - c0] = cf_value(t0, poles, residues, powers, t, 1)
        else:
            out[0, k - c0] = _delta(t, t0, poles, residues, powers, p)
            if mode == SCAN_DELTA_SLOPE:
                out[1, k - c0] = _ddelta(t, t0, poles, residues, powers, p)


@njit(**KERNEL)
def _chunk(poles, h, powers):
    """Scan points per chunk: a multiple of the recurrence's block, at most SCAN_CHUNK."""
    for i in range(poles.shape[0]):
        if powers[i] != 0:
            return SCAN_CHUNK
    block = _block(poles, h, True)
    return block * max(1, SCAN_CHUNK // block)


@njit(cache=True)
def first_switch(t0, poles, residues, powers, p, a, b, in_contact):
    """First crossing of delta on (a, b] that switches the contact state (downward if
    ``in_contact``, upward otherwise); NaN if none.

    A sign scan on cells (`_scan_chunk`), then Illinois. A pair of crossings inside one
    cell leaves the cell's end signs equal; it is caught by the slope of delta changing sign
    there (a dip below zero between two non-negative ends, or a hump above zero between two
    negative ends): the extremum is located and, where it lies on the other side, the
    crossing is bracketed by it. This is what finds the re-contact that follows a loss of
    contact within a fraction of a cell when the plectrum moves slowly."""
    return first_switch_kernel(t0, poles, residues, powers, p, a, b, in_contact,
                         new_scratch(poles.shape[0]))


@njit(**KERNEL)
def first_switch_kernel(t0, poles, residues, powers, p, a, b, in_contact, cw):
    """`first_switch` with the scratch cw."""
    n_grid = grid_cells(poles, a, b)
    h = (b - a) / n_grid
    chunk = _chunk(poles, h, powers)
    scan = cw.scan
    for c0 in range(0, n_grid, chunk):
        c1 = min(c0 + chunk, n_grid)
        _scan_chunk(t0, poles, residues, powers, p, a, b, n_grid, c0, c1, SCAN_DELTA_SLOPE, cw)
        for i in range(c0 + 1, c1 + 1):
            ta = a + (i - 1) * h
            tb = a + i * h if i < n_grid else b
            da, db = scan[0, i - 1 - c0], scan[0, i - c0]
            sa, sb = scan[1, i - 1 - c0], scan[1, i - c0]
            if is_switch(da, db, in_contact):
                if db == 0.0:
                    return tb
                return _root(t0, poles, residues, powers, p, ta, da, tb, db)
            dip, hump = hidden_crossing(da, db, sa, sb, in_contact)
            if dip or hump:
                tm = _root(t0, poles, residues, powers, p, ta, sa, tb, sb, True)
                dm = _delta(tm, t0, poles, residues, powers, p)
                if dip and dm < 0.0:  # down through zero before tm, up again after it
                    if in_contact:
                        return _root(t0, poles, residues, powers, p, ta, max(da, 1e-300), tm,
                                     dm)
                    return _root(t0, poles, residues, powers, p, tm, dm, tb, db)
                if hump and dm >= 0.0:
                    return _root(t0, poles, residues, powers, p, ta, da, tm, dm)
    return np.nan


@njit(**KERNEL)
def first_fall_kernel(t0, poles, residues, powers, p0, a, b, first_dip, cw):
    """The first t on (a, b] where x = Re sum r (t-t0)^m e^{p (t-t0)} falls from > 0 to <= 0
    (an interface circuit's guard, `plectrum.kernels.circuit`); NaN if none.

    The sign scan and the dip check of `first_switch_kernel` on x itself: a dip below
    zero between two non-negative cell ends is located by the root of x' and bracketed by
    it. ``first_dip`` False skips that check in the first cell, for a guard that starts on
    zero at a (just reached by the event that began the phase) and moves up: its value there
    is rounding, whose sign must not count as a crossing. ``p0``: a parameter array with
    R = 0, so that the contact search's root finder `_root`, whose delta = u - x is
    then -x, finds x's roots (its bracket values are -x's)."""
    n_grid = grid_cells(poles, a, b)
    h = (b - a) / n_grid
    chunk = _chunk(poles, h, powers)
    scan = cw.scan
    for c0 in range(0, n_grid, chunk):
        c1 = min(c0 + chunk, n_grid)
        _scan_chunk(t0, poles, residues, powers, p0, a, b, n_grid, c0, c1, SCAN_VALUE_SLOPE,
                    cw)
        for i in range(c0 + 1, c1 + 1):
            ta = a + (i - 1) * h
            tb = a + i * h if i < n_grid else b
            ga, gb = scan[0, i - 1 - c0], scan[0, i - c0]
            sa, sb = scan[1, i - 1 - c0], scan[1, i - c0]
            if ga > 0.0 and gb <= 0.0:
                if gb == 0.0:
                    return tb
                return _root(t0, poles, residues, powers, p0, ta, -ga, tb, -gb)
            if (i > 1 or first_dip) and ga >= 0.0 and gb >= 0.0 and sa < 0.0 < sb:
                tm = _root(t0, poles, residues, powers, p0, ta, -sa, tb, -sb, True)
                gm = cf_value(t0, poles, residues, powers, tm, 0)
                if gm < 0.0:
                    return _root(t0, poles, residues, powers, p0, ta, -max(ga, 1e-300), tm,
                                 -gm)
    return np.nan


@njit(**KERNEL)
def _best_point(t0, poles, residues, powers, p, a, b, mode, cw):
    """(largest scan value on [a, b], its index, n_grid, h): the first of equals."""
    n_grid = grid_cells(poles, a, b)
    h = (b - a) / n_grid
    chunk = _chunk(poles, h, powers)
    best, i_best = -np.inf, 0
    for c0 in range(0, n_grid, chunk):
        c1 = min(c0 + chunk, n_grid)
        _scan_chunk(t0, poles, residues, powers, p, a, b, n_grid, c0, c1, mode, cw)
        for i in range(c0 if c0 == 0 else c0 + 1, c1 + 1):
            if cw.scan[0, i - c0] > best:
                best, i_best = cw.scan[0, i - c0], i
    return best, i_best, n_grid, h


@njit(cache=True)
def max_indentation(t0, poles, residues, powers, p, a, b):
    """max of delta on [a, b]: grid scan, then the root of delta' around the best cell."""
    return max_indentation_kernel(t0, poles, residues, powers, p, a, b, new_scratch(poles.shape[0]))


@njit(**KERNEL)
def max_indentation_kernel(t0, poles, residues, powers, p, a, b, cw):
    """`max_indentation` with the scratch cw."""
    best, i_best, n_grid, h = _best_point(t0, poles, residues, powers, p, a, b, SCAN_DELTA, cw)
    lo = a + max(i_best - 1, 0) * h
    hi = a + min(i_best + 1, n_grid) * h
    return max(best, _peak(t0, poles, residues, powers, p, lo, hi, False))


@njit(**KERNEL)
def _abs_value(t, t0, poles, residues, powers):
    return abs(cf_value(t0, poles, residues, powers, t, 0))


@njit(cache=True)
def max_abs(t0, poles, residues, powers, a, b):
    """max |x| on [a, b]: grid scan, then the root of x' around the best cell."""
    return max_abs_kernel(t0, poles, residues, powers, a, b, new_scratch(poles.shape[0]))


@njit(**KERNEL)
def max_abs_kernel(t0, poles, residues, powers, a, b, cw):
    """`max_abs` with the scratch cw (its searches take no plectrum: any row serves as
    the unused parameter array)."""
    no_p = cw.scan[1]
    best, i_best, n_grid, h = _best_point(t0, poles, residues, powers, no_p, a, b, SCAN_ABS,
                                          cw)
    lo = a + max(i_best - 1, 0) * h
    hi = a + min(i_best + 1, n_grid) * h
    return max(best, _peak(t0, poles, residues, powers, no_p, lo, hi, True))


# --- the Python-side object -------------------------------------------------------------------

_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def gauss_legendre(fun, a, b, panel: float = 0.5):
    """Composite 20-point Gauss-Legendre quadrature of a smooth function on [a, b].

    Parameters
    ----------
    fun : callable
        The integrand of time, vectorised: an array of times [T] to an array of values [ND]
        (any unit).
    a, b : float
        The interval [T]; b <= a gives 0.
    panel : float, default 0.5
        Largest panel length [T]: ceil((b - a) / panel) panels.

    Returns
    -------
    float
        int_a^b fun dt, in fun's unit times [T].
    """
    if b <= a:
        return 0.0
    n = max(1, int(math.ceil((b - a) / panel)))
    edges = np.linspace(a, b, n + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    half = 0.5 * (edges[1:] - edges[:-1])
    pts = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
    vals = fun(pts).reshape(n, -1)
    return float(np.sum(vals @ _GL_W * half))


@dataclass(frozen=True)
class ClosedForm:
    """x(t) = Re sum_i r_i (t - t0)^m_i exp(p_i (t - t0)) for t >= t0 (p in 1/time units).

    ``condition``, ``degree`` and ``dropped`` describe the Pade fit that produced it (if any).
    Calling it gives x(t); ``derivative``, ``integral``, ``square_integral`` and ``samples``
    the rest, ``first_switch`` and ``max_indentation`` the contact law's searches.

    Attributes
    ----------
    t0 : float
        The time origin [T].
    poles : numpy.ndarray
        Complex poles p_i [1/T].
    residues : numpy.ndarray
        Complex residues r_i, in x's unit (per T^m_i) [ND].
    powers : numpy.ndarray
        Integer multiplicity index m_i, 0 for simple poles [ND].
    condition : float, default 1
        Condition number of the Pade fit [ND].
    degree : tuple of int, default (0, 0)
        Pade type (L, M) used [ND].
    dropped : int, default 0
        Spurious poles removed [ND].
    """

    t0: float
    poles: np.ndarray  # complex
    residues: np.ndarray  # complex
    powers: np.ndarray  # int, multiplicity index m_i (0 for simple poles)
    condition: float = 1.0
    degree: tuple = (0, 0)
    dropped: int = 0

    @classmethod
    def zero(cls, t0: float) -> ClosedForm:
        """The closed form x = 0 (no poles) from t0 [T]."""
        return cls(float(t0), np.zeros(0, complex), np.zeros(0, complex),
                   np.zeros(0, np.int64))

    @property
    def simple(self) -> bool:
        """Every pole is simple (all m_i = 0)."""
        return not np.any(self.powers > 0)

    def __call__(self, t):
        return self._eval(t, 0)

    def derivative(self, t):
        """x'(t) at every t [T], an array (in x's unit per T)."""
        return self._eval(t, 1)

    def _eval(self, t, deriv):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty(t.shape)
        eval_closed_form(self.t0, self.poles, self.residues, self.powers, t, out, deriv)
        return out

    def integral(self, t):
        """int_{t0}^{t} x dt'."""
        return self._integrals(t, False)

    def square_integral(self, t):
        """int_{t0}^{t} x^2 dt' (quadrature when a pole is repeated)."""
        return self._integrals(t, True)

    def _integrals(self, t, square):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if not self.simple:  # t^m e^{pt} terms: Gauss-Legendre on the closed form
            f = (lambda tt: self(tt) ** 2) if square else self
            return np.array([gauss_legendre(f, self.t0, ti) for ti in t])
        out = np.empty(t.shape)
        exp_sum_integrals(self.t0, self.poles, self.residues, t, out, square)
        return out

    def samples(self, t, square=True):
        """(x, x', int_{t0}^t x^2) at every t; the third is None unless ``square``."""
        t = np.ascontiguousarray(np.atleast_1d(t), dtype=np.float64)
        if not self.simple:
            return self(t), self.derivative(t), self.square_integral(t) if square else None
        val, der, sq = np.empty(t.shape), np.empty(t.shape), np.empty(t.shape)
        sample_simple(self.t0, self.poles, self.residues, t, val, der, sq, True, square)
        return val, der, sq if square else None

    def first_switch(self, p, a, b, in_contact):
        """First contact-switching crossing of delta = u - x on (a, b], or None."""
        t = first_switch(self.t0, self.poles, self.residues, self.powers, p, a, b, in_contact)
        return None if math.isnan(t) else float(t)

    def max_indentation(self, p, a, b):
        """The largest delta = u - x over a <= t <= b, in [W]; p is the kernel parameter
        array."""
        return float(max_indentation(self.t0, self.poles, self.residues, self.powers, p, a, b))
