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
  problem) are removed.

The closed form is x(t) = Re sum_i r_i (t - t0)^m_i e^{p_i (t - t0)}, evaluated in numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.linalg import toeplitz

from . import dtm
from .contact import (
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    ZONE_ENTRY,
    ZONE_EXIT,
)
from .model import N_STATE
from .parameters import Parameters

PADE_TOL = 1e-14
REPEATED_TOL = 1e-6
FROISSART_TOL = 1e-10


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

    def derivative(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty(t.shape)
        eval_closed_form(self.t0, self.poles, self.residues, self.powers, t, out, 1)
        return out


@njit(cache=True)
def eval_closed_form(t0, poles, residues, powers, t, out, deriv):
    """out[k] = Re sum r (t-t0)^m e^{p (t-t0)} (deriv = 0) or its time derivative (deriv = 1).

    Exponents are clipped at 700 so the result never overflows (spurious growing poles are
    removed before this point; the clip is a last guard)."""
    for k in range(t.shape[0]):
        tau = t[k] - t0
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
        out[k] = acc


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


def robust_pade(c, L, M, tol=PADE_TOL):
    """Pade [L/M] of sum c_k z^k by SVD (Gonnet, Guettel & Trefethen 2013, Alg. 2).

    Returns (a, b, condition) with b[0] = 1; degrees may come back lower than asked.
    """
    c = np.asarray(c, dtype=float)
    c = np.concatenate([c, np.zeros(max(0, L + M + 1 - len(c)))])[: L + M + 1]
    ts = tol * np.linalg.norm(c)
    if np.all(np.abs(c[: L + 1]) <= ts):
        return np.zeros(1), np.ones(1), 1.0
    row = np.zeros(M + 1)
    row[0] = c[0]
    col = c
    cond = 1.0
    while True:
        if M == 0:
            a, b = c[: L + 1].copy(), np.ones(1)
            break
        Z = toeplitz(col[: L + M + 1], row[: M + 1])
        C = Z[L + 1: L + M + 1, :]
        sv = np.linalg.svd(C, compute_uv=False)
        rank = int(np.sum(sv > ts))
        cond = float(sv[0] / sv[-1]) if sv[-1] > 0 else math.inf
        if rank == M:
            _, _, vh = np.linalg.svd(C)
            b = vh[-1, :].copy()
            # reweighted QR for a null vector with small leading entries (GGT, sec. 3)
            D = np.diag(np.abs(b) + math.sqrt(np.finfo(float).eps))
            Q, _ = np.linalg.qr((C @ D).T, mode="complete")
            b = D @ Q[:, M]
            b /= np.linalg.norm(b)
            a = Z[: L + 1, : M + 1] @ b
            break
        L -= M - rank
        M = rank
        if L < 0:
            return np.zeros(1), np.ones(1), cond
    # strip leading zeros of b (common factors z^lam), trailing zeros of a and b
    lam = int(np.argmax(np.abs(b) > tol))
    b = b[lam:]
    a = a[lam:]
    nz = np.flatnonzero(np.abs(a) > ts)
    a = a[: nz[-1] + 1] if nz.size else np.zeros(1)
    nz = np.flatnonzero(np.abs(b) > tol)
    b = b[: nz[-1] + 1]
    a = a / b[0]
    b = b / b[0]
    return a, b, cond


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
    module docstring. ``damped=True`` treats poles with Re p > 1e-9 |p| as spurious.
    """
    coeffs = np.asarray(coeffs, dtype=float)
    n = len(coeffs)
    L = M - 1
    fact = np.array([math.factorial(k) for k in range(n)], dtype=float)
    a, b, cond = robust_pade(coeffs * fact, L, M)
    if len(b) == 1:  # no poles: the series is (numerically) zero
        return ClosedForm(t0, np.zeros(0, complex), np.zeros(0, complex), np.zeros(0, np.int64),
                          cond, (len(a) - 1, 0), 0)
    m_deg = len(b) - 1
    # B(p) = p^M b(1/p): coefficients b_0 p^M + b_1 p^(M-1) + ... (highest first for np.roots)
    poles_s = np.roots(b)  # np.roots reads b[0] as the top power: sum b_k p^(M-k) = B(p)
    A_p = np.zeros(m_deg)  # A(p) = p^(M-1) a(1/p) -> coefficients a_0 p^(M-1) + ...
    A_p[: min(len(a), m_deg)] = a[: m_deg]
    # group repeated poles
    order = np.argsort(np.abs(poles_s))
    poles_s = poles_s[order]
    powers = np.zeros(len(poles_s), dtype=np.int64)
    for i in range(1, len(poles_s)):
        for j in range(i):
            if abs(poles_s[i] - poles_s[j]) <= REPEATED_TOL * max(1.0, abs(poles_s[j])):
                poles_s[i] = poles_s[j]
                powers[i] = powers[: i][poles_s[:i] == poles_s[j]].max() + 1
                break
    repeated = bool(np.any(powers > 0))
    if not repeated:
        dB = np.polyder(np.asarray(b, dtype=complex))
        res = np.polyval(A_p.astype(complex), poles_s) / np.polyval(dB, poles_s)
    else:
        res = None
    keep = np.ones(len(poles_s), dtype=bool)
    scale = max(np.max(np.abs(coeffs)), 1e-300)
    if damped:
        keep &= ~(poles_s.real > 1e-9 * np.maximum(1.0, np.abs(poles_s)))
    if res is not None:
        keep &= np.abs(res) > FROISSART_TOL * scale
    dropped = int(np.sum(~keep))
    if repeated or dropped:
        poles_s, powers = poles_s[keep], powers[keep]
        if len(poles_s):
            basis = _basis(poles_s, powers, n)
            res, *_ = np.linalg.lstsq(basis, coeffs.astype(complex), rcond=None)
        else:
            res = np.zeros(0, complex)
    # back to physical time: s = (t - t0)/h, (t-t0)^m e^{p s} scaling
    poles_t = poles_s / h
    res_t = res / h ** powers
    return ClosedForm(float(t0), poles_t.astype(complex), res_t.astype(complex), powers, cond,
                      (m_deg - 1, m_deg), dropped)


def series_scale(params: Parameters, in_contact: bool, x0: float) -> float:
    """Time scale h making the DTM coefficients O(1): 1 / (largest rate of the system)."""
    k = params.kappa if in_contact else 0.0
    stiff = math.sqrt(1.0 + k + 3.0 * abs(params.gamma) * x0 * x0)
    return 1.0 / max(stiff, params.rho, params.omega, 1.0)


def phase_closed_forms(params: Parameters, t0, state, in_contact, M=5, order=None):
    """Closed forms (x, y) of one phase (contact or release) starting at (t0, state)."""
    n = order if order is not None else 2 * M + 4
    h = series_scale(params, in_contact, state[0])
    X = np.zeros(n + 3)
    Y = np.zeros(n + 3)
    dtm.dtm_series(float(t0), float(state[0]), float(state[1]), float(state[2]), h, n,
                   in_contact, params.kernel_array(), X, Y)
    cx = closed_form_from_series(X[: n + 1], h, t0, M)
    cy = closed_form_from_series(Y[: n + 1], h, t0, M)
    return cx, cy


def _first_root(fun, a, b, direction, n_grid):
    """First root of fun on (a, b] crossing in ``direction`` (+1 up, -1 down), or None."""
    from scipy.optimize import brentq

    grid = np.linspace(a, b, n_grid + 1)
    vals = fun(grid)
    for i in range(1, len(grid)):
        lo, hi = vals[i - 1], vals[i]
        if direction < 0 and lo > 0.0 >= hi or direction > 0 and lo < 0.0 <= hi:
            if hi == 0.0:
                return grid[i]
            return brentq(lambda t: fun(np.array([t]))[0], grid[i - 1], grid[i],
                          xtol=1e-15, rtol=4 * np.finfo(float).eps)
    return None


def mdtm_single_pluck(params: Parameters, t_end, t_samples, M=5, order=None):
    """The paper's two-stage MDTM for a single pluck from rest (eqs. 23-24).

    Contact phase: one closed form from tau = 0; separation at the first downward root of
    R sin(omega tau) - x(tau) in the zone, else the geometric end asin(w_d/R)/omega (eq. 24).
    Release phase: one closed form from the separation state to t_end. Returns a
    :class:`plectrum.simulate.Trajectory` like the event loop's.
    """
    from .contact import geometric_separation_time
    from .simulate import Trajectory

    p = params
    t_geo = geometric_separation_time(p)
    state0 = np.zeros(3)
    cx, cy = phase_closed_forms(p, 0.0, state0, True, M, order)

    def delta(t):
        return p.R * np.sin(p.omega * t + p.phi0) - cx(t)

    period = 2 * math.pi / max(abs(cx.poles.imag).max(initial=1.0), 1.0)
    n_grid = max(16, int(math.ceil(t_geo / period * 16)))
    t_loss = _first_root(delta, 0.0, t_geo, -1, n_grid)
    t_s, kind = (t_loss, CONTACT_LOSS) if t_loss is not None else (t_geo, CONTACT_GEOMETRIC)
    release = np.array([cx(t_s)[0], cx.derivative(t_s)[0], cy(t_s)[0]])
    rx, ry = phase_closed_forms(p, t_s, release, False, M, order)

    t = np.asarray(t_samples, dtype=float)
    c = t <= t_s
    tc, tr = t[c], t[~c]  # each closed form is evaluated on its own phase only
    x = np.concatenate([cx(tc), rx(tr)])
    v = np.concatenate([cx.derivative(tc), rx.derivative(tr)])
    y = np.concatenate([cy(tc), ry(tr)])
    force = np.concatenate([p.kappa * delta(tc), np.zeros(len(tr))])
    # quadratures on the closed forms: impulse over contact, cumulative load energy
    def impulse_to(tt):
        return p.kappa * (p.R * (math.cos(p.phi0) - np.cos(p.omega * tt + p.phi0)) / p.omega
                          - cx.integral(tt))

    impulse_s = float(impulse_to(t_s)[0])
    imp = np.concatenate([impulse_to(tc), np.full(len(tr), impulse_s)])
    ratio = p.rho / p.theta_e
    q_s = float(cy.square_integral(t_s)[0])
    energy = ratio * np.concatenate([cy.square_integral(tc), q_s + ry.square_integral(tr)])
    samples = np.column_stack([x, v, y, force, imp, energy])
    grid = np.linspace(0.0, t_s, 257)
    i = int(np.argmax(delta(grid)))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    from scipy.optimize import minimize_scalar

    opt = minimize_scalar(lambda tt: -delta(np.array([tt]))[0], bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-13})
    max_force = float(p.kappa * max(-opt.fun, delta(grid).max()))
    work = _integrate(lambda tt: p.kappa * delta(tt) * cx.derivative(tt), 0.0, t_s)
    e_end = ratio * (q_s + float(ry.square_integral(t_end)[0]))
    final = np.zeros(N_STATE)
    final[:3] = rx(t_end)[0], rx.derivative(t_end)[0], ry(t_end)[0]
    final[3], final[4], final[6] = impulse_s, work, e_end
    ev_rows = []
    e_s = ratio * q_s
    for kind_, tt, st, imp_, mf in ((ZONE_ENTRY, 0.0, state0, 0.0, 0.0),
                                    (CONTACT_START, 0.0, state0, 0.0, 0.0),
                                    (kind, t_s, release, impulse_s, max_force)):
        ev_rows.append([kind_, tt, 0, *st, imp_, work if tt > 0 else 0.0, np.nan,
                        e_s if tt > 0 else 0.0, mf])
    if t_end >= t_geo:
        ev_rows.append([ZONE_EXIT, t_geo, 0, np.nan, np.nan, np.nan, impulse_s, work, np.nan,
                        np.nan, 0.0])
    return Trajectory(p, "mdtm", t, samples, np.array(ev_rows, dtype=float), final,
                      float(t_end), 0, 0,
                      {"contact_x": cx, "contact_y": cy, "release_x": rx, "release_y": ry})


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


