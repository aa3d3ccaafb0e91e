"""Laplace-Pade resummation (eqs. 18-21) and the two-stage MDTM of the paper.

Series -> Laplace transform -> Pade -> partial fractions -> closed form:

* For x~(s) = sum_k X~(k) s^k (scaled time t = t0 + h s) the Laplace transform is
  ``L[x~](p) = sum_k X~(k) k! p^-(k+1)``. The paper's eq. (18) prints X(k)/k!, which is
  wrong: ``L[t^k] = k!/p^(k+1)``.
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

The result is a `plectrum.kernels.closedform.ClosedForm` (a sum of exponentials); the MDTM
driver that chains one closed form per phase is `plectrum.kernels.mdtm`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..parameters import Parameters
from . import taylor
from .closedform import ClosedForm

__all__ = ["closed_form_from_series", "pade_poles_residues", "phase_closed_forms",
           "robust_pade", "series_scale"]

PADE_TOL = 1e-14
REPEATED_TOL = 1e-6
FROISSART_TOL = 1e-10
# Poles this close to the imaginary axis (relative, in scaled time) are the undamped forcing
# poles +-i omega computed with round-off: snapped onto the axis, not dropped as growing.
AXIS_TOL = 1e-6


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
    module docstring.

    Parameters
    ----------
    coeffs : array_like of float
        The scaled Taylor coefficients X~(k), k = 0, 1, ..., in the function's unit (x [W],
        y [V]).
    h : float
        The series' time scale, t = t0 + h s [T].
    t0 : float, default 0
        The expansion point [T].
    M : int, default 5
        Pade denominator degree [ND] (it may come back lower).
    damped : bool, default True
        Treat poles with Re p > AXIS_TOL max(1, |p|) (scaled time) as spurious and snap
        those just right of the imaginary axis onto it [ND].

    Returns
    -------
    ClosedForm
        The closed form [ND]: poles [1/T], residues in the function's unit (per T^m for a
        term (t - t0)^m), the Pade fit's condition number, degree and dropped poles.
    """
    coeffs = np.ascontiguousarray(coeffs, dtype=np.float64)
    poles_s, res, cond, m_deg = pade_poles_residues(coeffs, int(M), PADE_TOL)
    powers = np.zeros(m_deg, dtype=np.int64)
    if m_deg == 0:  # no poles: the series is (numerically) zero
        return ClosedForm(float(t0), poles_s, res, powers, float(cond), (0, 0), 0)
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
    """Time scale h making the DTM coefficients O(1): 1 / (largest rate of the system).

    The rates are sqrt(1 + kappa + 3 |gamma| x0^2) (kappa in contact only), rho, omega and 1.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    in_contact : bool
        A contact phase (the contact stiffness counts) [ND].
    x0 : float
        Displacement at the phase's start, for the cubic stiffness [W].

    Returns
    -------
    float
        h [T].
    """
    k = params.kappa if in_contact else 0.0
    stiff = math.sqrt(1.0 + k + 3.0 * abs(params.gamma) * x0 * x0)
    return 1.0 / max(stiff, params.rho, params.omega, 1.0)


def phase_closed_forms(params: Parameters, t0, state, in_contact, M=5, order=None):
    """Closed forms (x, y) of one phase (contact or release) starting at (t0, state).

    The phase's DTM series about t0 (``taylor.dtm_series``, time scale ``series_scale``),
    resummed by ``closed_form_from_series``; a free phase at rest is zero without a fit.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    t0 : float
        Start of the phase [T].
    state : array_like of float
        (x [W], v [W/T], y [V]) at t0.
    in_contact : bool
        A contact phase (f = kappa delta) or a release (f = 0) [ND].
    M : int, default 5
        Pade denominator degree [ND].
    order : int, optional
        Order of the DTM series [ND]; default 2 M + 4.

    Returns
    -------
    tuple of (ClosedForm, ClosedForm)
        x(t) [W] and y(t) [V] of the phase, for t >= t0.
    """
    if not in_contact and not np.any(state):  # at rest and free: x = y = 0, no Pade needed
        return ClosedForm.zero(t0), ClosedForm.zero(t0)
    n = order if order is not None else 2 * M + 4
    h = series_scale(params, in_contact, state[0])
    X = np.zeros(n + 3)
    Y = np.zeros(n + 3)
    taylor.dtm_series(float(t0), float(state[0]), float(state[1]), float(state[2]), h, n,
                   in_contact, params.kernel_array(), X, Y)
    cx = closed_form_from_series(X[: n + 1], h, t0, M)
    cy = closed_form_from_series(Y[: n + 1], h, t0, M)
    return cx, cy
