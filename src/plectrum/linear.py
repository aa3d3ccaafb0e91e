"""Exact single plucks for gamma = 0: the fast path for sweeps and design maps.

With gamma = 0 both phases are linear with constant coefficients, so the exact solution is a
sum of exponentials (the same closed form the paper's MDTM reaches through Laplace-Pade, here
from the eigendecomposition directly):

    contact  z' = A_c z + b R sin(omega t),  z = (x, v, y), b = (0, kappa, 0):
             z(t) = V_c e^{Lambda t} c + Im(w e^{i omega t}),  (i omega - A_c) w = b R,
             c = -V_c^-1 Im(w)   (at rest at t = 0);
    release  z(tau) = V_f e^{M tau} V_f^-1 z_s.

A pluck is then a handful of complex exponentials: the loss of contact is the first downward
root of delta = R sin(omega t) - x(t) before the zone exit (Illinois on the closed form), the
impulse and the load energy are closed-form integrals. :func:`sweep` runs a whole
(speed, overlap) grid in one numba loop. The eigendecompositions depend only on eta, kappa,
rho and theta_e, so they are computed once per sweep.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numba import njit

from .pade import exp_sum_integrals, first_crossing, simple_pole_samples
from .parameters import P_KAPPA, P_OMEGA, P_R, P_RHO, P_THETA, ParameterError, Parameters

SUMMARY_COLUMNS = ("separation_time", "loss", "impulse", "release_x", "release_v",
                   "release_y", "rms_voltage", "harvested_energy")


def system_matrices(p: Parameters):
    if p.gamma != 0.0:
        raise ParameterError("gamma", p.gamma, "the exact linear path needs gamma = 0")
    contact = np.array([[0, 1, 0], [-1 - p.kappa, -p.eta, 1], [0, -p.theta_e, -p.rho]],
                       dtype=np.complex128)
    free = np.array([[0, 1, 0], [-1, -p.eta, 1], [0, -p.theta_e, -p.rho]],
                    dtype=np.complex128)
    lam, Vc = np.linalg.eig(contact)
    mu, Vf = np.linalg.eig(free)
    return contact, lam, Vc, np.linalg.inv(Vc), mu, Vf, np.linalg.inv(Vf)


@njit(cache=True)
def _contact(p, w_d, A_c, lam, Vc, Vc_inv):
    """The contact phase in closed form: poles q (3 modes + i omega), residues of x, v, y
    (rows of Rz), the separation time, whether contact was lost, and the state there."""
    R, om, kap = p[P_R], p[P_OMEGA], p[P_KAPPA]
    M = -A_c.copy()
    for k in range(3):
        M[k, k] += 1j * om
    rhs = np.zeros(3, np.complex128)
    rhs[1] = kap * R
    w = np.linalg.solve(M, rhs)  # particular solution Im(w e^{i omega t})
    c = -(Vc_inv @ (w.imag + 0j))  # at rest at t = 0
    q = np.empty(4, np.complex128)
    Rz = np.empty((3, 4), np.complex128)
    for j in range(3):
        q[j] = lam[j]
    q[3] = 1j * om
    for row in range(3):
        for j in range(3):
            Rz[row, j] = Vc[row, j] * c[j]
        Rz[row, 3] = -1j * w[row]  # Im(a e^{i om t}) = Re(-i a e^{i om t})
    t_geo = math.asin(w_d / R) / om
    fastest = 1.0
    for j in range(3):
        fastest = max(fastest, abs(lam[j].imag))
    n_grid = max(16, int(math.ceil(t_geo * fastest / (2 * math.pi) * 16)))
    powers = np.zeros(4, np.int64)
    t_s = first_crossing(0.0, q, Rz[0], powers, p, 0.0, t_geo, n_grid, -1)
    loss = not math.isnan(t_s)
    if not loss:
        t_s = t_geo
    zs = np.empty(3)
    for row in range(3):
        acc = 0.0
        for k in range(4):
            acc += (Rz[row, k] * np.exp(q[k] * t_s)).real
        zs[row] = acc
    return q, Rz, t_s, loss, zs


@njit(cache=True)
def _release(zs, mu, Vf, Vf_inv):
    """Residues of x, v, y (rows) on the free modes mu from the separation state zs."""
    cf = Vf_inv @ (zs + 0j)
    Rf = np.empty((3, 3), np.complex128)
    for row in range(3):
        for j in range(3):
            Rf[row, j] = Vf[row, j] * cf[j]
    return Rf


@njit(cache=True)
def pluck(p, w_d, t_end, A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv, out):
    """One exact single pluck from rest (tau = 0 at first contact, phi0 = 0). Fills ``out``
    with SUMMARY_COLUMNS; RMS voltage over (0, t_end)."""
    R, om, kap = p[P_R], p[P_OMEGA], p[P_KAPPA]
    q, Rz, t_s, loss, zs = _contact(p, w_d, A_c, lam, Vc, Vc_inv)
    at = np.array([t_s])
    ix = np.empty(1)
    exp_sum_integrals(0.0, q, Rz[0], at, ix, False)
    iy = np.empty(1)
    exp_sum_integrals(0.0, q, Rz[2], at, iy, True)
    Rf = _release(zs, mu, Vf, Vf_inv)
    jy = np.empty(1)
    exp_sum_integrals(0.0, mu, Rf[2], np.array([t_end - t_s]), jy, True)
    q_total = iy[0] + jy[0]
    out[0] = t_s
    out[1] = 1.0 if loss else 0.0
    out[2] = kap * (R * (1.0 - math.cos(om * t_s)) / om - ix[0])
    out[3] = zs[0]
    out[4] = zs[1]
    out[5] = zs[2]
    out[6] = math.sqrt(max(q_total, 0.0) / t_end)
    out[7] = p[P_RHO] / p[P_THETA] * q_total


@njit(cache=True)
def _sweep(p_base, speeds, overlaps, t_end, A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv, out):
    p = p_base.copy()
    k = 0
    for i in range(speeds.shape[0]):
        p[P_OMEGA] = speeds[i] / p[P_R]
        for j in range(overlaps.shape[0]):
            pluck(p, overlaps[j], t_end, A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv, out[k])
            k += 1


def sweep(base: Parameters, speeds, overlaps, t_end: float = 500.0) -> pd.DataFrame:
    """Exact single plucks (gamma = 0) on the grid speeds x overlaps; speed through omega at
    the base's R. One row per pluck: speed, w_d and SUMMARY_COLUMNS."""
    speeds = np.ascontiguousarray(speeds, dtype=np.float64)
    overlaps = np.ascontiguousarray(overlaps, dtype=np.float64)
    if np.any(speeds <= 0) or np.any(overlaps <= 0) or np.any(overlaps >= base.R):
        raise ParameterError("sweep", (speeds, overlaps), "need speeds > 0, 0 < w_d < R")
    A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv = system_matrices(base)
    out = np.empty((len(speeds) * len(overlaps), len(SUMMARY_COLUMNS)))
    _sweep(base.replace(phi0=0.0).kernel_array(), speeds, overlaps, float(t_end), A_c, lam, Vc,
           Vc_inv, mu, Vf, Vf_inv, out)
    df = pd.DataFrame(out, columns=list(SUMMARY_COLUMNS))
    df.insert(0, "w_d", np.tile(overlaps, len(speeds)))
    df.insert(0, "speed", np.repeat(speeds, len(overlaps)))
    df["loss"] = df["loss"].astype(bool)
    return df


@njit(cache=True)
def _series(p, w_d, t, A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv, x_out, y_out):
    """x and y of an exact pluck on the sorted sample times t (from tau = 0)."""
    q, Rz, t_s, _, zs = _contact(p, w_d, A_c, lam, Vc, Vc_inv)
    Rf = _release(zs, mu, Vf, Vf_inv)
    n_c = 0
    while n_c < t.shape[0] and t[n_c] <= t_s:
        n_c += 1
    scratch = np.empty(t.shape[0])
    for phase_t0, poles, res, lo, hi in ((0.0, q, Rz, 0, n_c), (t_s, mu, Rf, n_c, t.shape[0])):
        simple_pole_samples(phase_t0, poles, res[0], t[lo:hi], x_out[lo:hi], scratch[lo:hi],
                            scratch[lo:hi], False)
        simple_pole_samples(phase_t0, poles, res[2], t[lo:hi], y_out[lo:hi], scratch[lo:hi],
                            scratch[lo:hi], False)
    return t_s


class ExactPluck:
    """Exact gamma = 0 single plucks at fixed eta, kappa, rho, theta_e: the eigensystems are
    computed once, each :meth:`series` call is one numba kernel (for benchmarks and maps)."""

    def __init__(self, base: Parameters):
        self.base = base.replace(phi0=0.0)
        self._sys = system_matrices(base)

    def series(self, speed: float, w_d: float, t):
        """(x, y) on the sample times t (tau = 0 at first contact) and the separation time."""
        p = self.base.with_speed(speed).kernel_array()
        t = np.ascontiguousarray(t, dtype=np.float64)
        x, y = np.empty(len(t)), np.empty(len(t))
        t_s = _series(p, float(w_d), t, *self._sys, x, y)
        return x, y, t_s
