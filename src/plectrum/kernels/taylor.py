"""Differential transform method: the recurrences of eqs. (13)-(16), in numba.

Time is scaled, t = t0 + h s, so the coefficients stay O(1): the arrays hold
X~(k) = X(k) h^k, where X(k) = x^(k)(t0)/k! is the paper's transform (eq. 11). In the scaled
variable eqs. (14)-(15) read

    (k+1)(k+2) X~(k+2) = -eta h (k+1) X~(k+1) + h^2 [-X~(k) + Y~(k) - gamma C(k) + F~(k)],
    (k+1) Y~(k+1)      = -rho h Y~(k) - theta_e (k+1) X~(k+1),

with ``C = X~*X~*X~`` computed as two Cauchy products (O(N^2), not the triple sum printed in
Table 2), F~(k) = kappa (U~(k) - X~(k)) in contact and 0 in release (eq. 16), and the plectrum
U~(k) = R (omega h)^k / k! sin(omega t0 + phi0 + k pi/2) (Table 2).

The multistage variant (``taylor``) restarts this series every step: `taylor_prepare` and
`taylor_stepper_step` are the stepper the event loop of `plectrum.kernels.engine` calls.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..parameters import (
    MODE_SLOTS,
    P_E_CONST,
    P_E_RHO,
    P_E_THETA,
    P_ETA,
    P_GAMMA,
    P_KAPPA,
    P_MODES,
    P_OMEGA,
    P_Q_OFFSET,
    P_Q_RHO,
    P_R,
    P_RHO,
    P_THETA,
)
from .contact import plectrum_phase
from .model import (
    I_DISS,
    I_IMPULSE,
    I_LOAD,
    I_WORK,
    IV,
    IX,
    IY,
    N_STATE,
    dynamic,
    higher_modes,
    n_dynamic,
)

__all__ = ["INV", "MAX_ORDER", "MIN_ORDER", "cauchy", "cauchy_square", "dtm_series",
           "natural_step", "plectrum_coefficients", "taylor_order", "taylor_poly",
           "taylor_prepare", "taylor_stepper_step"]

# 1/k for k = 1.. (a division costs ~20 multiplies; the recurrences need many per step)
INV = 1.0 / np.arange(1, 64, dtype=np.float64)


@njit(cache=True, inline="always")
def plectrum_coefficients(t0, h, n, p, out):
    """U~(k), k = 0..n-1, of u = R sin(omega t + phi0) about t0 in the scaled time."""
    wh = p[P_OMEGA] * h
    base = plectrum_phase(t0, p)
    sb, cb = math.sin(base), math.cos(base)
    c = p[P_R]
    for k in range(n):
        # sin(base + k pi/2) cycles through sin, cos, -sin, -cos
        r = k % 4
        out[k] = c * (sb if r == 0 else cb if r == 1 else -sb if r == 2 else -cb)
        c *= wh * INV[k]


@njit(cache=True)
def dtm_series(t0, x0, v0, y0, h, n, in_contact, p, X, Y):
    """X~(k), Y~(k) for k = 0..n (arrays of length >= n + 2; X is filled to n + 1 so that the
    velocity series V~(k) = (k+1) X~(k+1) / h exists up to n). Eqs. (13)-(16)."""
    U = np.empty(n + 2)
    plectrum_coefficients(t0, h, n + 2, p, U)
    _series_with_forcing(x0, v0, y0, h, n, in_contact, p, U, X, Y)


@njit(cache=True)
def _series_with_forcing(x0, v0, y0, h, n, in_contact, p, U, X, Y):
    """The recurrences given the plectrum coefficients U~ (so callers that need U~ too
    compute it once)."""
    m = n + 2
    Q = np.zeros(m)  # X~ * X~
    eta, gam, kap, rho, th = p[P_ETA], p[P_GAMMA], p[P_KAPPA], p[P_RHO], p[P_THETA]
    X[0] = x0
    X[1] = v0 * h
    Y[0] = y0
    for k in range(n):
        c3 = 0.0
        if gam != 0.0:  # Cauchy products up to index k (X~ known to k + 1)
            Q[k] = cauchy_square(X, k)
            c3 = cauchy(Q, X, k)
        f = kap * (U[k] - X[k]) if in_contact else 0.0
        X[k + 2] = (-eta * h * (k + 1) * X[k + 1]
                    + h * h * (-X[k] + Y[k] - gam * c3 + f)) * INV[k] * INV[k + 1]
        Y[k + 1] = (-rho * h * Y[k] - th * (k + 1) * X[k + 1]) * INV[k]
    # last voltage coefficient (needs X~(n+1), now known)
    Y[n + 1] = (-rho * h * Y[n] - th * (n + 1) * X[n + 1]) * INV[n]


@njit(cache=True)
def cauchy(a, b, k):
    """Coefficient k of the product of two series."""
    acc = 0.0
    for r in range(k + 1):
        acc += a[r] * b[k - r]
    return acc


@njit(cache=True)
def cauchy_square(a, k):
    """Coefficient k of the square of a series (each cross term once, doubled)."""
    acc = 0.0
    for r in range((k + 1) // 2):
        acc += a[r] * a[k - r]
    acc *= 2.0
    if k % 2 == 0:
        acc += a[k // 2] * a[k // 2]
    return acc


@njit(cache=True, inline="always")
def taylor_poly(t0, s, h, n, in_contact, p, X, Y, poly, scratch):
    """Taylor polynomials of all seven state components in theta = (t - t0)/h, degree n.

    poly[j, k] is the coefficient of theta^k. The quadratures (impulse, work, dissipation,
    load energy) follow from Cauchy products of the same series. ``scratch`` (3 x >= n + 2) holds
    the plectrum series U~, ``X~*X~`` and the contact force series: this runs once per Taylor step,
    so it allocates nothing and writes its recurrences and Cauchy products out. (Measured:
    calling _series_with_forcing and cauchy / cauchy_square here, inlined or not, made a
    Taylor pluck 1.8-2x slower; the recurrences are the same as _series_with_forcing's, which
    tests/test_kernels.py checks through the Taylor step against expm.)
    """
    if s.shape[0] > N_STATE:
        return _taylor_poly_modes(t0, s, h, n, in_contact, p, X, Y, poly, scratch)
    eta, gam, kap = p[P_ETA], p[P_GAMMA], p[P_KAPPA]
    rho, th, ec = p[P_E_RHO], p[P_E_THETA], p[P_E_CONST]  # the circuit phase's law
    U, Q, F = scratch[0], scratch[1], scratch[2]
    if in_contact:  # the plectrum acts only in contact
        plectrum_coefficients(t0, h, n + 2, p, U)
    X[0] = s[IX]
    X[1] = s[IV] * h
    Y[0] = s[IY]
    for k in range(n):  # eqs. (14)-(15), as in _series_with_forcing
        c3 = 0.0
        if gam != 0.0:
            q = 0.0
            for r in range((k + 1) // 2):
                q += X[r] * X[k - r]
            q *= 2.0
            if k % 2 == 0:
                q += X[k // 2] * X[k // 2]
            Q[k] = q
            for r in range(k + 1):
                c3 += Q[r] * X[k - r]
        f = kap * (U[k] - X[k]) if in_contact else 0.0
        X[k + 2] = (-eta * h * (k + 1) * X[k + 1]
                    + h * h * (-X[k] + Y[k] - gam * c3 + f)) * INV[k] * INV[k + 1]
        Y[k + 1] = (-rho * h * Y[k] - th * (k + 1) * X[k + 1]) * INV[k]
        if k == 0 and ec != 0.0:
            Y[1] += ec * h
    inv_h = 1.0 / h
    V = poly[IV]
    for k in range(n + 1):
        poly[IX, k] = X[k]
        V[k] = (k + 1) * X[k + 1] * inv_h
        poly[IY, k] = Y[k]
        F[k] = kap * (U[k] - X[k]) if in_contact else 0.0
    poly[I_IMPULSE, 0] = s[I_IMPULSE]
    poly[I_WORK, 0] = s[I_WORK]
    poly[I_DISS, 0] = s[I_DISS]
    poly[I_LOAD, 0] = s[I_LOAD]
    ratio = p[P_Q_RHO] / p[P_THETA]
    if p[P_Q_OFFSET] != 0.0:  # the load power's (y - q_offset)^2 (scratch Y: poly holds y)
        Y[0] -= p[P_Q_OFFSET]
    for k in range(n):
        hk = h * INV[k]
        vv = 0.0
        yy = 0.0
        for r in range((k + 1) // 2):
            vv += V[r] * V[k - r]
            yy += Y[r] * Y[k - r]
        vv *= 2.0
        yy *= 2.0
        if k % 2 == 0:
            vv += V[k // 2] * V[k // 2]
            yy += Y[k // 2] * Y[k // 2]
        fv = 0.0
        if in_contact:
            for r in range(k + 1):
                fv += F[r] * V[k - r]
        poly[I_IMPULSE, k + 1] = hk * F[k]
        poly[I_WORK, k + 1] = hk * fv
        poly[I_DISS, k + 1] = hk * eta * vv
        poly[I_LOAD, k + 1] = hk * ratio * yy
    return n + 1


@njit(cache=True)
def _taylor_poly_modes(t0, s, h, n, in_contact, p, X, Y, poly, scratch):
    """`taylor_poly` with the beam's higher modes (`plectrum.modes`): one recurrence per
    mode, mode 1 (scratch row 3) with gamma, the tip X~ = sum phi_i Q~_i, the voltage driven
    by sum a_i Q~_i'. Each higher mode's series is built in its own rows of poly (Q~_i to
    n + 1 in the displacement row, then its velocity in the next)."""
    eta, gam, kap = p[P_ETA], p[P_GAMMA], p[P_KAPPA]
    rho, th, ec = p[P_E_RHO], p[P_E_THETA], p[P_E_CONST]
    U, Q, F, Q1 = scratch[0], scratch[1], scratch[2], scratch[3]
    nm = higher_modes(p)
    if in_contact:
        plectrum_coefficients(t0, h, n + 2, p, U)
    X[0] = s[IX]
    X[1] = s[IV] * h
    Y[0] = s[IY]
    q1, dq1 = s[IX], s[IV]
    for i in range(nm):
        r, b = N_STATE + 2 * i, P_MODES + 1 + MODE_SLOTS * i
        poly[r, 0] = s[r]
        poly[r, 1] = s[r + 1] * h
        q1 -= p[b + 2] * s[r]
        dq1 -= p[b + 2] * s[r + 1]
    Q1[0] = q1
    Q1[1] = dq1 * h
    hh = h * h
    for k in range(n):
        c3 = 0.0
        if gam != 0.0:
            Q[k] = cauchy_square(Q1, k)
            c3 = cauchy(Q, Q1, k)
        f = kap * (U[k] - X[k]) if in_contact else 0.0
        inv2 = INV[k] * INV[k + 1]
        Q1[k + 2] = (-eta * h * (k + 1) * Q1[k + 1]
                     + hh * (-Q1[k] + Y[k] - gam * c3 + f)) * inv2
        x2 = Q1[k + 2]
        cur = Q1[k + 1]
        for i in range(nm):
            r, b = N_STATE + 2 * i, P_MODES + 1 + MODE_SLOTS * i
            w2, e, phi, a = p[b], p[b + 1], p[b + 2], p[b + 3]
            qi = poly[r]
            qi[k + 2] = (-e * h * (k + 1) * qi[k + 1]
                         + hh * (-w2 * qi[k] + a * Y[k] + phi * f)) * inv2
            x2 += phi * qi[k + 2]
            cur += a * qi[k + 1]
        X[k + 2] = x2
        Y[k + 1] = (-rho * h * Y[k] - th * (k + 1) * cur) * INV[k]
        if k == 0 and ec != 0.0:
            Y[1] += ec * h
    inv_h = 1.0 / h
    V = poly[IV]
    V1 = Q  # X~ * X~ is no longer needed: mode 1's velocity series
    for k in range(n + 1):
        poly[IX, k] = X[k]
        V[k] = (k + 1) * X[k + 1] * inv_h
        V1[k] = (k + 1) * Q1[k + 1] * inv_h
        poly[IY, k] = Y[k]
        F[k] = kap * (U[k] - X[k]) if in_contact else 0.0
    for i in range(nm):
        r = N_STATE + 2 * i
        for k in range(n + 1):
            poly[r + 1, k] = (k + 1) * poly[r, k + 1] * inv_h
    poly[I_IMPULSE, 0] = s[I_IMPULSE]
    poly[I_WORK, 0] = s[I_WORK]
    poly[I_DISS, 0] = s[I_DISS]
    poly[I_LOAD, 0] = s[I_LOAD]
    ratio = p[P_Q_RHO] / p[P_THETA]
    if p[P_Q_OFFSET] != 0.0:
        Y[0] -= p[P_Q_OFFSET]
    for k in range(n):
        hk = h * INV[k]
        diss = eta * cauchy_square(V1, k)
        for i in range(nm):
            diss += p[P_MODES + 1 + MODE_SLOTS * i + 1] * cauchy_square(poly[N_STATE + 2 * i
                                                                             + 1], k)
        fv = cauchy(F, V, k) if in_contact else 0.0
        poly[I_IMPULSE, k + 1] = hk * F[k]
        poly[I_WORK, k + 1] = hk * fv
        poly[I_DISS, k + 1] = hk * diss
        poly[I_LOAD, k + 1] = hk * ratio * cauchy_square(Y, k)
    return n + 1


# Jorba & Zou (2005), as heyoka: order from the tolerance, step from the last two coefficients.
MIN_ORDER, MAX_ORDER = 8, 30
STEP_SAFETY = math.exp(-2.0)  # h = rho e^-2 e^{-0.7/(p-1)}: truncation error ~ tolerance


@njit(cache=True, inline="always")
def taylor_order(rtol):
    """Order p = ceil(-ln(tol)/2 + 1), kept within MIN_ORDER..MAX_ORDER."""
    return min(MAX_ORDER, max(MIN_ORDER, int(math.ceil(-math.log(rtol) / 2.0 + 1.0))))


@njit(cache=True, inline="always")
def natural_step(s, poly, n, rtol, atol):
    """Jorba-Zou step from the unscaled Taylor coefficients of x, v, y (poly with h = 1):
    rho = min over k in {n-1, n} of (M / ||c_k||_inf)^(1/k), M = max(||s||_inf, atol/rtol)
    (relative error control above atol/rtol, absolute below)."""
    m = atol / rtol
    n_dyn = n_dynamic(s.shape[0])
    for i in range(n_dyn):
        m = max(m, abs(s[dynamic(i)]))
    rho = math.inf
    for k in (n - 1, n):
        c = 0.0
        for i in range(n_dyn):
            c = max(c, abs(poly[dynamic(i), k]))
        if c > 0.0:
            rho = min(rho, (m / c) ** (1.0 / k))
    return rho * STEP_SAFETY * math.exp(-0.7 / (n - 1))


# --- the stepper interface of the event loop (plectrum.kernels.engine) --------------------


@njit(cache=True)
def taylor_prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max):
    """Nothing carries over between Taylor steps: each chooses its own size."""
    return h_max


@njit(cache=True, inline="always")
def taylor_stepper_step(t, s, h, in_contact, p, ws, rtol, atol):
    """One multistage-DTM (Taylor) step of at most h from (t, s). Returns (err, n_coef,
    h_done, h_next) like every stepper: h_done = min(h, natural step), always accepted (err 0);
    the dense output is the step's own Taylor polynomial in theta = (t' - t)/h_done."""
    n = taylor_order(rtol)
    poly, s_new = ws.poly, ws.s_new  # one reference each (a tuple field read costs a refcount)
    n_coef = taylor_poly(t, s, 1.0, n, in_contact, p, ws.X, ws.Y, poly, ws.series)
    # (unscaled first)
    h_nat = natural_step(s, poly, n, rtol, atol)
    if not h_nat > 0.0 or not math.isfinite(poly[IX, n]):
        return 2.0, n_coef, h, 0.0  # the series blew up (an escaping softening spring): the
        # loop sees a rejected step with no size left and stops with "step size underflow"
    h_done = min(h, h_nat)
    scale = 1.0
    n_state = s.shape[0]
    for k in range(n_coef):
        for j in range(n_state):
            poly[j, k] *= scale
        scale *= h_done
    for j in range(n_state):  # the polynomial at theta = 1, smallest terms first
        acc = 0.0
        for k in range(n_coef - 1, -1, -1):
            acc += poly[j, k]
        s_new[j] = acc
    return 0.0, n_coef, h_done, h_nat
