"""Laplace-Pade resummation (eqs. 18-21) and the two-stage MDTM of the paper.

Series -> Laplace transform -> Pade -> partial fractions -> closed form:

* For x~(s) = sum_k X~(k) s^k (scaled time t = t0 + h s) the Laplace transform is
  L[x~](p) = sum_k X~(k) k! p^-(k+1). The paper's eq. (18) prints X(k)/k!, which is wrong:
  L[t^k] = k!/p^(k+1).
* With z = 1/p, L = z g(z), g(z) = sum_k c_k z^k, c_k = k! X~(k). A Pade approximant
  g ~ a(z)/b(z) of type [L/M], L = M - 1, gives L(p) = p^(M-1-L) A(p)/B(p) with
  A(p) = p^L a(1/p), B(p) = p^M b(1/p): a proper rational function whose inverse Laplace
  transform is a sum of exponentials. The paper's "b0 is set to be zero for normalization"
  cannot be right either (b0 = 0 makes g(0) = a0/0); b0 = 1 is the normalisation used here.
* The Pade approximant is computed robustly by the SVD algorithm of Gonnet, Guettel & Trefethen
  (SIAM Review 55 (2013) 101-117): the degrees drop when the Toeplitz block is rank deficient,
  so asking for more poles than the problem has returns the problem's own poles.
* Partial fractions: poles are the roots of B; simple poles get residues A(p_i)/B'(p_i); poles
  that coincide to 1e-6 (repeated) are grouped and their terms t^m e^{p t} fitted to the Taylor
  coefficients by least squares, as are all residues when spurious poles were dropped.
  Spurious poles (Froissart doublets: relative residue < 1e-10; or Re p > 0 in a damped
  problem) are removed; poles within 1e-6 (relative, scaled time) of the imaginary axis are
  the undamped forcing poles +-i omega and are put on the axis instead.

The closed form is x(t) = Re sum_i r_i (t - t0)^m_i e^{p_i (t - t0)}, evaluated in numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import dtm
from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    ZONE_ENTRY,
    ZONE_EXIT,
    plectrum_u,
)
from .model import N_STATE
from .parameters import Parameters

PADE_TOL = 1e-14
REPEATED_TOL = 1e-6
FROISSART_TOL = 1e-10
# Poles this close to the imaginary axis (relative, in scaled time) are the undamped forcing
# poles +-i omega computed with round-off: snapped onto the axis, not dropped as growing.
AXIS_TOL = 1e-6


@dataclass(frozen=True)
class ClosedForm:
    """x(t) = Re sum_i r_i (t - t0)^m_i exp(p_i (t - t0)) for t >= t0 (p in 1/time units)."""

    t0: float
    poles: np.ndarray  # complex
    residues: np.ndarray  # complex
    powers: np.ndarray  # int, multiplicity index m_i (0 for simple poles)
    condition: float  # condition number of the Pade Toeplitz block (diagnostic)
    degree: tuple  # (L, M) actually used after degree reduction
    dropped: int  # number of spurious poles removed

    def __call__(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty(t.shape)
        eval_closed_form(self.t0, self.poles, self.residues, self.powers, t, out, 0)
        return out

    def integral(self, t):
        """int_{t0}^{t} x dt' (closed form)."""
        return self._integrals(t, False)

    def square_integral(self, t):
        """int_{t0}^{t} x^2 dt' (closed form; quadrature when a pole is repeated)."""
        return self._integrals(t, True)

    def _integrals(self, t, square):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if np.any(self.powers > 0):  # t^m e^{pt} terms: Gauss-Legendre on the closed form
            f = (lambda tt: self(tt) ** 2) if square else self
            return np.array([_integrate(f, self.t0, ti) for ti in t])
        out = np.empty(t.shape)
        exp_sum_integrals(self.t0, self.poles, self.residues, t, out, square)
        return out

    def samples(self, t, square=True):
        """(x, x', int_{t0}^t x^2) at every t, sharing one exponential table; the third is
        None unless ``square``."""
        t = np.ascontiguousarray(np.atleast_1d(t), dtype=np.float64)
        if np.any(self.powers > 0):
            return self(t), self.derivative(t), self.square_integral(t) if square else None
        val, der, sq = np.empty(t.shape), np.empty(t.shape), np.empty(t.shape)
        simple_pole_samples(self.t0, self.poles, self.residues, t, val, der, sq, square)
        return val, der, sq if square else None

    def derivative(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty(t.shape)
        eval_closed_form(self.t0, self.poles, self.residues, self.powers, t, out, 1)
        return out


@njit(cache=True)
def cf_value(t0, poles, residues, powers, t, deriv):
    """Re sum r (t-t0)^m e^{p (t-t0)} (deriv = 0) or its time derivative (deriv = 1).

    Exponents are clipped at 700 so the result never overflows (spurious growing poles are
    removed before this point; the clip is a last guard)."""
    tau = t - t0
    acc = 0.0
    for i in range(poles.shape[0]):
        z = poles[i] * tau
        if z.real > 700.0:
            z = complex(700.0, z.imag)
        e = np.exp(z) * residues[i]
        m = powers[i]
        if deriv == 0:
            term = e * tau**m if m > 0 else e
        else:
            term = e * poles[i] * tau**m if m > 0 else e * poles[i]
            if m > 0:
                term += e * m * tau ** (m - 1)
        acc += term.real
    return acc


@njit(cache=True)
def eval_closed_form(t0, poles, residues, powers, t, out, deriv):
    for k in range(t.shape[0]):
        out[k] = cf_value(t0, poles, residues, powers, t[k], deriv)


@njit(cache=True)
def exp_table(t0, poles, t):
    """E[k, i] = exp(p_i (t_k - t0)); on a uniform grid by recurrence, re-anchored every
    64 samples with an exact exponential (error ~ 64 eps)."""
    nt, npl = t.shape[0], poles.shape[0]
    E = np.empty((nt, npl), np.complex128)
    uniform = nt > 2
    dt = t[1] - t[0] if nt > 1 else 0.0
    for k in range(1, nt):
        if abs(t[k] - t[k - 1] - dt) > 1e-9 * abs(dt):
            uniform = False
            break
    step = np.empty(npl, np.complex128)
    for i in range(npl):
        step[i] = np.exp(poles[i] * dt)
    for k in range(nt):
        if not uniform or k % 64 == 0:
            for i in range(npl):
                z = poles[i] * (t[k] - t0)
                if z.real > 700.0:
                    z = complex(700.0, z.imag)
                E[k, i] = np.exp(z)
        else:
            for i in range(npl):
                E[k, i] = E[k - 1, i] * step[i]
    return E


@njit(cache=True)
def simple_pole_samples(t0, poles, residues, t, val, der, sq, want_sq):
    """Value, time derivative and int_{t0}^t (.)^2 of Re sum r e^{p (t - t0)} at every t,
    from one exponential table (simple poles only); ``sq`` is filled only if ``want_sq``.

    x^2 = Re sum_ij [r_i r_j e^{(p_i+p_j) tau} + r_i conj(r_j) e^{(p_i+conj p_j) tau}] / 2, so
    int x^2 = Re sum K_ij (E_i E_j - 1) + ... with K = r r / (2 q) precomputed per pair; pairs
    with q = 0 (undamped forcing poles +-i omega) integrate to c tau."""
    n = poles.shape[0]
    K1 = np.zeros((n, n), np.complex128)  # pairs (p_i + p_j)
    K2 = np.zeros((n, n), np.complex128)  # pairs (p_i + conj p_j)
    lin = 0.0  # coefficient of tau from the q = 0 pairs
    for i in range(n):
        for j in range(n):
            q1 = poles[i] + poles[j]
            q2 = poles[i] + np.conj(poles[j])
            c1 = 0.5 * residues[i] * residues[j]
            c2 = 0.5 * residues[i] * np.conj(residues[j])
            if abs(q1) > 1e-13:
                K1[i, j] = c1 / q1
            else:
                lin += c1.real
            if abs(q2) > 1e-13:
                K2[i, j] = c2 / q2
            else:
                lin += c2.real
    k_sum = 0.0
    for i in range(n):
        for j in range(n):
            k_sum += (K1[i, j] + K2[i, j]).real
    E = exp_table(t0, poles, t)
    for k in range(t.shape[0]):
        v = 0.0
        d = 0.0
        q = 0.0
        for i in range(n):
            w = residues[i] * E[k, i]
            v += w.real
            d += (w * poles[i]).real
            if want_sq:
                acc = 0.0 + 0.0j
                for j in range(n):
                    acc += K1[i, j] * E[k, j] + K2[i, j] * np.conj(E[k, j])
                q += (E[k, i] * acc).real
        val[k] = v
        der[k] = d
        if want_sq:
            sq[k] = q - k_sum + lin * (t[k] - t0)


@njit(cache=True)
def first_crossing(t0, poles, residues, powers, p, a, b, n_grid, direction):
    """First zero of delta = u - x on (a, b] crossing downward (direction -1) or upward
    (+1), x the closed form; NaN if none. Sign scan on n_grid cells, then Illinois."""
    h = (b - a) / n_grid
    ta = a
    da = plectrum_u(ta, p) - cf_value(t0, poles, residues, powers, ta, 0)
    for i in range(1, n_grid + 1):
        tb = a + i * h if i < n_grid else b
        db = plectrum_u(tb, p) - cf_value(t0, poles, residues, powers, tb, 0)
        if (direction < 0 and da > 0.0 >= db) or (direction > 0 and da < 0.0 <= db):
            if db == 0.0:
                return tb
            lo, flo, hi, fhi = ta, da, tb, db
            side = 0
            for _ in range(200):
                c = (lo * fhi - hi * flo) / (fhi - flo)
                fc = plectrum_u(c, p) - cf_value(t0, poles, residues, powers, c, 0)
                if fc == 0.0:
                    return c
                if (fc > 0.0) == (fhi > 0.0):
                    hi, fhi = c, fc
                    if side == -1:
                        flo *= 0.5
                    side = -1
                else:
                    lo, flo = c, fc
                    if side == 1:
                        fhi *= 0.5
                    side = 1
                if hi - lo <= 4e-16 * max(1.0, abs(hi)):
                    break
            return (lo * fhi - hi * flo) / (fhi - flo)
        ta, da = tb, db
    return np.nan


@njit(cache=True)
def max_indentation(t0, poles, residues, powers, p, a, b, n_grid):
    """max of delta = u - x on [a, b]: grid scan, then golden section around the best cell."""
    h = (b - a) / n_grid
    best, i_best = -np.inf, 0
    for i in range(n_grid + 1):
        t = a + i * h
        d = plectrum_u(t, p) - cf_value(t0, poles, residues, powers, t, 0)
        if d > best:
            best, i_best = d, i
    lo = a + max(i_best - 1, 0) * h
    hi = a + min(i_best + 1, n_grid) * h
    g = 0.6180339887498949
    c = hi - g * (hi - lo)
    d = lo + g * (hi - lo)
    fc = plectrum_u(c, p) - cf_value(t0, poles, residues, powers, c, 0)
    fd = plectrum_u(d, p) - cf_value(t0, poles, residues, powers, d, 0)
    for _ in range(80):
        if fc > fd:
            hi, d, fd = d, c, fc
            c = hi - g * (hi - lo)
            fc = plectrum_u(c, p) - cf_value(t0, poles, residues, powers, c, 0)
        else:
            lo, c, fc = c, d, fd
            d = lo + g * (hi - lo)
            fd = plectrum_u(d, p) - cf_value(t0, poles, residues, powers, d, 0)
        if hi - lo < 1e-14 * max(1.0, hi):
            break
    return max(best, fc, fd)


@njit(cache=True)
def _e_int(q, tau, e):
    """int_0^tau e^{q t} dt given e = e^{q tau}."""
    if abs(q) * tau < 1e-8:
        return tau * (1.0 + 0.5 * q * tau)
    return (e - 1.0) / q


@njit(cache=True)
def exp_sum_integrals(t0, poles, residues, t, out, square):
    """int_{t0}^{t} x (square = False) or x^2 (square = True), x = Re sum r e^{p (t - t0)}.

    Re(a) Re(b) = Re(a b + a conj(b)) / 2 turns x^2 into pairs of exponentials."""
    n = poles.shape[0]
    e = np.empty(n, dtype=np.complex128)
    for k in range(t.shape[0]):
        tau = t[k] - t0
        for i in range(n):
            e[i] = np.exp(poles[i] * tau)
        acc = 0.0
        if not square:
            for i in range(n):
                acc += (residues[i] * _e_int(poles[i], tau, e[i])).real
        else:
            for i in range(n):
                for j in range(n):
                    rr = residues[i] * residues[j]
                    rc = residues[i] * np.conj(residues[j])
                    acc += 0.5 * (rr * _e_int(poles[i] + poles[j], tau, e[i] * e[j])).real
                    acc += 0.5 * (rc * _e_int(poles[i] + np.conj(poles[j]), tau,
                                              e[i] * np.conj(e[j]))).real
        out[k] = acc


@njit(cache=True)
def robust_pade(c, L, M, tol=PADE_TOL):
    """Pade [L/M] of sum c_k z^k by SVD (Gonnet, Guettel & Trefethen 2013, Alg. 2), in numba.

    Returns (a, b, condition) with b[0] = 1; degrees may come back lower than asked. The
    reweighted null vector of GGT's section 3 is taken from the SVD of C D (their QR of
    (C D)^T gives the same vector up to sign).
    """
    n = L + M + 1
    cc = np.zeros(n)
    m = min(n, c.shape[0])
    cc[:m] = c[:m]
    ts = tol * np.sqrt(np.sum(cc * cc))
    if np.all(np.abs(cc[: L + 1]) <= ts):
        return np.zeros(1), np.ones(1), 1.0
    cond = 1.0
    while True:
        if M == 0:
            a = cc[: L + 1].copy()
            b = np.ones(1)
            break
        Z = np.zeros((L + M + 1, M + 1))
        for i in range(L + M + 1):
            for j in range(min(i, M) + 1):
                Z[i, j] = cc[i - j]
        C = Z[L + 1: L + M + 1, :].copy()
        _, sv, _ = np.linalg.svd(C)
        rank = 0
        for x in sv:
            if x > ts:
                rank += 1
        cond = sv[0] / sv[-1] if sv[-1] > 0.0 else np.inf
        if rank == M:
            _, _, vh = np.linalg.svd(C)
            b = vh[M].copy()
            D = np.abs(b) + np.sqrt(np.finfo(np.float64).eps)
            _, _, vh2 = np.linalg.svd(C * D.reshape(1, -1))
            b = D * vh2[M]
            b /= np.sqrt(np.sum(b * b))
            a = Z[: L + 1, :].copy() @ b
            break
        L -= M - rank
        M = rank
        if L < 0:
            return np.zeros(1), np.ones(1), cond
    # strip leading zeros of b (common factors z^lam), trailing zeros of a and b
    lam = 0
    while lam < b.shape[0] - 1 and abs(b[lam]) <= tol:
        lam += 1
    b = b[lam:]
    a = a[lam:] if lam < a.shape[0] else np.zeros(1)
    na = a.shape[0]
    while na > 1 and abs(a[na - 1]) <= ts:
        na -= 1
    nb = b.shape[0]
    while nb > 1 and abs(b[nb - 1]) <= tol:
        nb -= 1
    b0 = b[0]
    return a[:na] / b0, b[:nb] / b0, cond


@njit(cache=True)
def _horner(coef, z):
    acc = 0.0 + 0.0j
    for k in range(coef.shape[0]):
        acc = acc * z + coef[k]
    return acc


@njit(cache=True)
def pade_poles_residues(coeffs, M, tol):
    """Poles and simple-pole residues of the Laplace-Pade [M-1/M] form of a scaled series.

    L(p) = A(p)/B(p) with B(p) = sum b_k p^(M-k), A(p) = sum a_k p^(M-1-k); residues
    A(p_i)/B'(p_i). Returns (poles, residues, condition, degree M actually used)."""
    n = coeffs.shape[0]
    c = np.empty(n)
    f = 1.0
    for k in range(n):
        c[k] = coeffs[k] * f
        f *= k + 1
    a, b, cond = robust_pade(c, M - 1, M, tol)
    m_deg = b.shape[0] - 1
    if m_deg == 0:
        return np.zeros(0, np.complex128), np.zeros(0, np.complex128), cond, 0
    poles = np.roots(b.astype(np.complex128))
    A = np.zeros(m_deg, np.complex128)
    for k in range(min(a.shape[0], m_deg)):
        A[k] = a[k]
    dB = np.empty(m_deg, np.complex128)
    for k in range(m_deg):
        dB[k] = b[k] * (m_deg - k)
    res = np.empty(m_deg, np.complex128)
    for i in range(m_deg):
        res[i] = _horner(A, poles[i]) / _horner(dB, poles[i])
    return poles, res, cond, m_deg


@njit(cache=True)
def needs_cleanup(coeffs, poles, residues, damped):
    """Any repeated pole, growing pole (if damped) or Froissart doublet among the poles?"""
    n = poles.shape[0]
    scale = max(np.max(np.abs(coeffs)), 1e-300)
    for i in range(n):
        if damped and poles[i].real > AXIS_TOL * max(1.0, abs(poles[i])):
            return True
        if abs(residues[i]) <= FROISSART_TOL * scale:
            return True
        for j in range(i):
            if abs(poles[i] - poles[j]) <= REPEATED_TOL * max(1.0, abs(poles[j])):
                return True
    return False


def _basis(poles, powers, n):
    """Taylor coefficients (rows k = 0..n-1) of s^m e^{p s}: p^(k-m)/(k-m)! for k >= m."""
    B = np.zeros((n, len(poles)), dtype=complex)
    for i, (p, m) in enumerate(zip(poles, powers, strict=True)):
        term = 1.0 + 0j
        for k in range(m, n):
            B[k, i] = term
            term = term * p / (k - m + 1)
    return B


def closed_form_from_series(coeffs, h, t0=0.0, M=5, damped=True):
    """Closed form of the function whose scaled Taylor coefficients are ``coeffs``.

    ``coeffs[k]`` = X~(k) (coefficient of s^k, t = t0 + h s). Pade type [M-1/M] of the
    Laplace transform; degree reduction, Froissart-doublet and growing-pole removal as in the
    module docstring. ``damped=True`` treats poles with Re p > AXIS_TOL |p| as spurious.
    """
    coeffs = np.ascontiguousarray(coeffs, dtype=np.float64)
    poles_s, res, cond, m_deg = pade_poles_residues(coeffs, int(M), PADE_TOL)
    powers = np.zeros(m_deg, dtype=np.int64)
    if m_deg == 0:  # no poles: the series is (numerically) zero
        return ClosedForm(float(t0), poles_s, res, powers, cond, (0, 0), 0)
    if damped:
        near_axis = (poles_s.real > 0) & (poles_s.real <= AXIS_TOL * np.maximum(1.0,
                                                                               np.abs(poles_s)))
        poles_s = np.where(near_axis, 1j * poles_s.imag, poles_s)
    if not needs_cleanup(coeffs, poles_s, res, damped):  # the common case, all in numba
        return ClosedForm(float(t0), poles_s / h, res, powers, float(cond), (m_deg - 1, m_deg), 0)
    # repeated poles: group them (multiplicity index m in s^m e^{p s})
    gap = np.abs(poles_s[:, None] - poles_s[None, :])
    close = gap <= REPEATED_TOL * np.maximum(1.0, np.abs(poles_s))[None, :]
    repeated = bool(np.any(np.triu(close, 1)))
    if repeated:
        order = np.argsort(np.abs(poles_s))
        poles_s = poles_s[order]
        for i in range(1, m_deg):
            for j in range(i):
                if abs(poles_s[i] - poles_s[j]) <= REPEATED_TOL * max(1.0, abs(poles_s[j])):
                    poles_s[i] = poles_s[j]
                    powers[i] = powers[:i][poles_s[:i] == poles_s[j]].max() + 1
                    break
    keep = np.ones(m_deg, dtype=bool)
    if damped:
        keep &= ~(poles_s.real > AXIS_TOL * np.maximum(1.0, np.abs(poles_s)))
    if not repeated:
        keep &= np.abs(res) > FROISSART_TOL * max(np.max(np.abs(coeffs)), 1e-300)
    dropped = int(m_deg - np.count_nonzero(keep))
    if repeated or dropped:
        poles_s, powers = poles_s[keep], powers[keep]
        if len(poles_s):
            basis = _basis(poles_s, powers, len(coeffs))
            res, *_ = np.linalg.lstsq(basis, coeffs.astype(complex), rcond=None)
        else:
            res = np.zeros(0, complex)
    # back to physical time: s = (t - t0)/h, (t-t0)^m e^{p s} scaling
    return ClosedForm(float(t0), poles_s / h, res / h ** powers, powers, float(cond),
                      (m_deg - 1, m_deg), dropped)


def series_scale(params: Parameters, in_contact: bool, x0: float) -> float:
    """Time scale h making the DTM coefficients O(1): 1 / (largest rate of the system)."""
    k = params.kappa if in_contact else 0.0
    stiff = math.sqrt(1.0 + k + 3.0 * abs(params.gamma) * x0 * x0)
    return 1.0 / max(stiff, params.rho, params.omega, 1.0)


def phase_closed_forms(params: Parameters, t0, state, in_contact, M=5, order=None):
    """Closed forms (x, y) of one phase (contact or release) starting at (t0, state)."""
    if not in_contact and not np.any(state):  # at rest and free: x = y = 0, no Pade needed
        zero = ClosedForm(float(t0), np.zeros(0, complex), np.zeros(0, complex),
                          np.zeros(0, np.int64), 1.0, (0, 0), 0)
        return zero, zero
    n = order if order is not None else 2 * M + 4
    h = series_scale(params, in_contact, state[0])
    X = np.zeros(n + 3)
    Y = np.zeros(n + 3)
    dtm.dtm_series(float(t0), float(state[0]), float(state[1]), float(state[2]), h, n,
                   in_contact, params.kernel_array(), X, Y)
    cx = closed_form_from_series(X[: n + 1], h, t0, M)
    cy = closed_form_from_series(Y[: n + 1], h, t0, M)
    return cx, cy


def _grid_cells(cf: ClosedForm, a: float, b: float) -> int:
    """Sign-scan cells for a crossing search: 16 per shortest period of the closed form
    (or of the unit natural period), at least 16."""
    fastest = max(float(np.max(np.abs(cf.poles.imag), initial=0.0)), 1.0)
    return max(16, int(math.ceil((b - a) * fastest / (2 * math.pi) * 16)))


def _crossing(cf: ClosedForm, p_arr, a, b, direction):
    t = first_crossing(cf.t0, cf.poles, cf.residues, cf.powers, p_arr, a, b,
                       _grid_cells(cf, a, b), direction)
    return None if math.isnan(t) else float(t)


def _state(cx: ClosedForm, cy: ClosedForm, t) -> np.ndarray:
    return np.array([cx(t)[0], cx.derivative(t)[0], cy(t)[0]])


def mdtm_run(params: Parameters, entries, exits, t_end, t_samples, M=5, order=None):
    """The paper's MDTM as an event-driven run: one closed form per phase (eqs. 23-25).

    A release phase is one closed form from its start (rest, or a separation) until the next
    contact, however many passes that spans; a contact phase is one closed form from the
    plucking time. Plucking times are the upward roots of R sin(omega t + phi0) - x(t) in a
    zone pass (or the entry itself when delta = 0 there and rising); separation is the first
    downward root in the pass, else the zone exit (geometric): the contact law of
    :mod:`plectrum.contact`. Returns a :class:`plectrum.simulate.Trajectory`.
    """
    from .simulate import Trajectory

    p = params
    p_arr = p.kernel_array()
    ratio = p.rho / p.theta_e
    t_samples = np.asarray(t_samples, dtype=float)
    samples = np.full((len(t_samples), 6), np.nan)
    events = []
    phases = []
    totals = {"impulse": 0.0, "work": 0.0, "energy": 0.0}

    def release_from(t0, state):
        return (*phase_closed_forms(p, t0, state, False, M, order), False)

    def impulse_between(cx, t0, tt):
        return p.kappa * (p.R * (np.cos(p.omega * t0 + p.phi0) - np.cos(p.omega * tt + p.phi0))
                          / p.omega - cx.integral(tt))

    def close_phase(phase, t_stop):
        """Sample the phase (cx, cy, contact) on (its start, t_stop]; update the totals."""
        cx, cy, contact = phase
        t0 = cx.t0
        m = (t_samples <= t_stop) if not phases else (t_samples > t0) & (t_samples <= t_stop)
        tt = t_samples[m]
        x, v, _ = cx.samples(tt, square=False)
        y, _, q = cy.samples(tt)
        samples[m, 0], samples[m, 1], samples[m, 2] = x, v, y
        samples[m, 5] = totals["energy"] + ratio * q
        if contact:
            u = p.R * np.sin(p.omega * tt + p.phi0)
            samples[m, 3] = p.kappa * (u - x)
            samples[m, 4] = totals["impulse"] + impulse_between(cx, t0, tt)
            totals["impulse"] += float(impulse_between(cx, t0, np.array([t_stop]))[0])
            totals["work"] += _integrate(
                lambda s_: p.kappa * (p.R * np.sin(p.omega * s_ + p.phi0) - cx(s_))
                * cx.derivative(s_), t0, t_stop)
        else:
            samples[m, 3] = 0.0
            samples[m, 4] = totals["impulse"]
        totals["energy"] += ratio * float(cy.square_integral(t_stop)[0])
        phases.append((t0, t_stop, contact, cx, cy))

    def log(kind, t, k, state, max_force=0.0):
        events.append([kind, t, k, *state, totals["impulse"], totals["work"], np.nan,
                       totals["energy"], max_force])

    phase = release_from(0.0, np.zeros(3))
    for k, (t_in, t_out) in enumerate(zip(entries, exits, strict=True)):
        if t_in >= t_end:
            break
        t_out = min(t_out, t_end)
        cx, cy, _ = phase
        state = _state(cx, cy, t_in)
        log(ZONE_ENTRY, t_in, k, state)
        d_in = p.R * math.sin(p.omega * t_in + p.phi0) - state[0]
        rate = p.R * p.omega * math.cos(p.omega * t_in + p.phi0) - state[1]
        if abs(d_in) <= 1e-12 * (1.0 + abs(state[0]) + p.w_d) and rate > 0.0:
            start = t_in
        else:
            start = _crossing(cx, p_arr, t_in, t_out, +1)
        while start is not None:
            close_phase(phase, start)
            cx, cy, _ = phase
            state = _state(cx, cy, start)
            log(CONTACT_START, start, k, state)
            ccx, ccy = phase_closed_forms(p, start, state, True, M, order)
            end = _crossing(ccx, p_arr, start, t_out, -1)
            kind = CONTACT_LOSS if end is not None else CONTACT_GEOMETRIC
            end = end if end is not None else t_out
            max_force = p.kappa * max_indentation(ccx.t0, ccx.poles, ccx.residues, ccx.powers,
                                                  p_arr, start, end, _grid_cells(ccx, start, end))
            close_phase((ccx, ccy, True), end)
            state = _state(ccx, ccy, end)
            log(kind, end, k, state, max_force)
            phase = release_from(end, state)
            if kind == CONTACT_GEOMETRIC:
                break
            start = _crossing(phase[0], p_arr, end, t_out, +1)
        cx, cy, _ = phase
        log(ZONE_EXIT, t_out, k, _state(cx, cy, t_out))
    close_phase(phase, t_end)
    cx, cy, _ = phase
    final = np.zeros(N_STATE)
    final[:3] = _state(cx, cy, t_end)
    final[3], final[4], final[5], final[6] = (totals["impulse"], totals["work"], np.nan,
                                              totals["energy"])
    closed = {"phases": phases}
    contact = [ph for ph in phases if ph[2]]
    if contact:
        closed.update(contact_x=contact[0][3], contact_y=contact[0][4])
        after = [ph for ph in phases if not ph[2] and ph[0] >= contact[0][1]]
        if after:
            closed.update(release_x=after[0][3], release_y=after[0][4])
    return Trajectory(p, "mdtm", t_samples, samples, np.array(events, dtype=float), final,
                      float(t_end), 0, 0, closed)


def mdtm_single_pluck(params: Parameters, t_end, t_samples, M=5, order=None):
    """The paper's two-stage MDTM for a single pluck from rest (eqs. 23-24): one closed form
    for the contact phase from tau = 0, one for the whole release phase."""
    from .contact import geometric_separation_time

    return mdtm_run(params, [0.0], [geometric_separation_time(params)], t_end, t_samples, M,
                    order)


_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def _integrate(fun, a, b, panels=None):
    """Composite 20-point Gauss-Legendre quadrature of a smooth closed form on [a, b]."""
    if b <= a:
        return 0.0
    n = panels or max(1, int(math.ceil((b - a) / 0.5)))
    edges = np.linspace(a, b, n + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    half = 0.5 * (edges[1:] - edges[:-1])
    pts = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
    vals = fun(pts).reshape(n, -1)
    return float(np.sum(vals @ _GL_W * half))


