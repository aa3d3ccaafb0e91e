"""Dormand-Prince 5(4) with FSAL and its 4th-order dense output, in numba.

One small unit, as in scipy.integrate._ivp.rk: the tableau as constants, a step function, and
the dense output written as a polynomial in theta = (t - t_n)/h so that the event loop
(`plectrum.kernels.engine`) can root-find and sample on it without knowing the method.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .model import dynamic, n_dynamic, rhs
from .workspace import CARRY, CARRY_NONE, CARRY_PENDING, CARRY_RESTART, CARRY_VALID, REJECTED

__all__ = ["dp_prepare", "dp_step", "dp_stepper_step"]

# Dormand & Prince (1980); dense output coefficients from Shampine (1986), as in scipy RK45.
C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933,
         87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408,
         701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)
N_STAGES = 7
ORDER = 5
DENSE_DEGREE = 4

# Step-size controller (Hairer, Norsett & Wanner, sec. II.4; scipy's RK45 uses the same).
SAFETY = 0.9
MIN_FACTOR = 0.2  # after an accepted step
MAX_FACTOR = 5.0
REJECT_MIN_FACTOR = 0.1  # after a rejected one


@njit(cache=True)
def error_scale(a, b, rtol, atol):
    return atol + rtol * max(abs(a), abs(b))


@njit(cache=True)
def dp_step(t, s, h, in_contact, p, K, s_new, tmp, rtol, atol):
    """One Dormand-Prince step from (t, s) of size h. K[0] must hold rhs(t, s) (FSAL).

    Fills K[1:7] and s_new; returns the RMS norm of the scaled error estimate over x, v, y
    (and the higher modes' q_i, q_i': `model.dynamic`) with the mixed test atol + rtol
    max(|s|, |s_new|) (as ode45 and scipy); <= 1 accepts. The RMS norm (scipy's choice)
    rejects fewer steps than the max norm on this oscillator.
    """
    n = s.shape[0]
    for i in range(1, 6):
        for j in range(n):
            acc = 0.0
            for m in range(i):
                acc += A[i, m] * K[m, j]
            tmp[j] = s[j] + h * acc
        rhs(t + C[i] * h, tmp, in_contact, p, K[i])
    for j in range(n):
        acc = 0.0
        for m in range(6):
            acc += B[m] * K[m, j]
        s_new[j] = s[j] + h * acc
    rhs(t + h, s_new, in_contact, p, K[6])
    err = 0.0
    n_dyn = n_dynamic(n)
    for i in range(n_dyn):
        j = dynamic(i)
        e = 0.0
        for m in range(N_STAGES):
            e += E[m] * K[m, j]
        e = h * e / error_scale(s[j], s_new[j], rtol, atol)
        err += e * e
    return math.sqrt(err / n_dyn)


@njit(cache=True)
def dp_dense_poly(s, h, K, poly):
    """Dense output on the last step as s_j(theta) = sum_k poly[j, k] theta^k, k = 0..4."""
    for j in range(s.shape[0]):
        poly[j, 0] = s[j]
        for r in range(DENSE_DEGREE):
            acc = 0.0
            for m in range(N_STAGES):
                acc += K[m, j] * P[m, r]
            poly[j, r + 1] = h * acc
    return DENSE_DEGREE + 1


@njit(cache=True)
def dp_initial_step(t, s, in_contact, p, f0, tmp, f1, rtol, atol, h_max):
    """Initial step size (Hairer, Norsett & Wanner, sec. II.4; scipy's select_initial_step)."""
    d0 = 0.0
    d1 = 0.0
    n_dyn = n_dynamic(s.shape[0])
    for i in range(n_dyn):
        j = dynamic(i)
        sc = atol + rtol * abs(s[j])
        d0 = max(d0, abs(s[j]) / sc)
        d1 = max(d1, abs(f0[j]) / sc)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, h_max)
    for j in range(s.shape[0]):
        tmp[j] = s[j] + h0 * f0[j]
    rhs(t + h0, tmp, in_contact, p, f1)
    d2 = 0.0
    for i in range(n_dyn):
        j = dynamic(i)
        sc = atol + rtol * abs(s[j])
        d2 = max(d2, abs(f1[j] - f0[j]) / sc / h0)
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / ORDER)
    return min(100.0 * h0, h1, h_max)


@njit(cache=True)
def _accept_factor(err):
    if err == 0.0:
        return MAX_FACTOR
    return min(MAX_FACTOR, max(MIN_FACTOR, SAFETY * math.pow(err, -1.0 / ORDER)))


# --- the stepper interface of the event loop (plectrum.kernels.engine) --------------------


@njit(cache=True)
def dp_prepare(t, s, h, in_contact, p, ws, rtol, atol, h_max):
    """Before a step from (t, s): make stage 0 valid; on a restart pick the initial step."""
    if ws.flags[CARRY] == CARRY_PENDING:  # FSAL: the last step's stage 6 is rhs(t, s)
        K = ws.K
        for j in range(K.shape[1]):  # (a slice assignment would need numba's runtime)
            K[0, j] = K[6, j]
    elif ws.flags[CARRY] == CARRY_NONE:
        rhs(t, s, in_contact, p, ws.K[0])
        h = dp_initial_step(t, s, in_contact, p, ws.K[0], ws.tmp, ws.f1, rtol, atol, h_max)
    elif ws.flags[CARRY] == CARRY_RESTART:  # a new circuit phase: stage 0 again, same h
        rhs(t, s, in_contact, p, ws.K[0])
    ws.flags[CARRY] = CARRY_VALID
    return h


@njit(cache=True)
def dp_stepper_step(t, s, h, in_contact, p, ws, rtol, atol):
    """Try a step of size h. Returns (err, n_coef, h_done, h_next): accepted iff err <= 1;
    h_next is the controller's proposal (smaller after a rejection)."""
    err = dp_step(t, s, h, in_contact, p, ws.K, ws.s_new, ws.tmp, rtol, atol)
    n_coef = dp_dense_poly(s, h, ws.K, ws.poly)
    if err <= 1.0:
        fac = _accept_factor(err)
        if ws.flags[REJECTED]:
            fac = min(fac, 1.0)  # no growth right after a rejection
        ws.flags[REJECTED] = 0
        return err, n_coef, h, h * fac
    ws.flags[REJECTED] = 1
    return err, n_coef, h, h * max(REJECT_MIN_FACTOR, SAFETY * math.pow(err, -1.0 / ORDER))
