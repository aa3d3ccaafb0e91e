"""The electromechanical model, eqs. (6)-(7), as a first-order system with its quadratures.

State s = (x, v, y, I, W, D, Q):
    x, v, y   tip displacement, velocity, voltage
    I = int f dt               linear impulse delivered by the plectrum
    W = int f v dt             work done by the plectrum
    D = int eta v^2 dt         mechanical dissipation
    Q = int (rho/theta_e) y^2  energy delivered to the load (the harvested energy)

With E = v^2/2 + x^2/2 + gamma x^4/4 + y^2/(2 theta_e) the model gives
dE/dt = f v - eta v^2 - (rho/theta_e) y^2, i.e. E(t) - E(0) = W - D - Q (docs/architecture.md).
The load power P and the harvested energy Q live in `plectrum.kernels.metrics`.

With the beam's higher modes (`plectrum.modes`; their data after ``P_MODES`` in p) the state
goes on with (q_i, q_i') for i = 2..N, and x, v stay the tip's: mode 1 is q_1 = x - sum phi_i
q_i, the dissipation D sums every mode's eta_i q_i'^2, and the circuit sees sum_i a_i q_i'
(a_1 = 1). Error control covers x, v, y and every (q_i, q_i') (`dynamic`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..parameters import (
    MODE_SLOTS,
    P_E_CONST,
    P_E_RHO,
    P_E_THETA,
    P_ETA,
    P_GAMMA,
    P_MODES,
    P_Q_OFFSET,
    P_Q_RHO,
    P_THETA,
)
from .contact import contact_force

__all__ = ["IV", "IX", "IY", "I_DISS", "I_IMPULSE", "I_LOAD", "I_WORK", "N_DYN", "N_STATE",
           "dynamic", "higher_modes", "n_dynamic", "rhs", "stored_energy"]

N_STATE = 7
N_DYN = 3  # x, v, y: the components under error control; the rest are passive quadratures
IX, IV, IY, I_IMPULSE, I_WORK, I_DISS, I_LOAD = range(N_STATE)


@njit(cache=True, inline="always")
def higher_modes(p):
    """The number of higher modes p carries (0: the paper's one-mode model)."""
    return int(p[P_MODES]) if p.shape[0] > P_MODES else 0


@njit(cache=True, inline="always")
def n_dynamic(n_state):
    """How many entries of a state of n_state are under error control."""
    return N_DYN + n_state - N_STATE


@njit(cache=True, inline="always")
def dynamic(i):
    """The state index of the i-th entry under error control: x, v, y, then the modes'."""
    return i if i < N_DYN else i - N_DYN + N_STATE


@njit(cache=True)
def rhs(t, s, in_contact, p, out):
    if s.shape[0] > N_STATE:
        _rhs_modes(t, s, in_contact, p, out)
        return
    x = s[IX]
    v = s[IV]
    y = s[IY]
    f = contact_force(t, x, in_contact, p)
    out[IX] = v
    out[IV] = -p[P_ETA] * v - x - p[P_GAMMA] * x * x * x + y + f
    # the circuit phase's electrical law (parameters.PHASE_SLOTS; the resistor: eq. 7)
    out[IY] = -p[P_E_RHO] * y - p[P_E_THETA] * v + p[P_E_CONST]
    out[I_IMPULSE] = f
    out[I_WORK] = f * v
    out[I_DISS] = p[P_ETA] * v * v
    yq = y - p[P_Q_OFFSET]
    out[I_LOAD] = p[P_Q_RHO] / p[P_THETA] * yq * yq


@njit(cache=True)
def _rhs_modes(t, s, in_contact, p, out):
    """rhs with the higher modes: the tip's acceleration is mode 1's plus sum phi_i q_i''."""
    x, v, y = s[IX], s[IV], s[IY]
    f = contact_force(t, x, in_contact, p)
    q1, dq1, current, acc, diss = x, v, 0.0, 0.0, 0.0
    for i in range(higher_modes(p)):
        b = P_MODES + 1 + MODE_SLOTS * i
        q, dq = s[N_STATE + 2 * i], s[N_STATE + 2 * i + 1]
        w2, eta, phi, a = p[b], p[b + 1], p[b + 2], p[b + 3]
        ddq = -eta * dq - w2 * q + a * y + phi * f
        out[N_STATE + 2 * i] = dq
        out[N_STATE + 2 * i + 1] = ddq
        q1 -= phi * q
        dq1 -= phi * dq
        acc += phi * ddq
        current += a * dq
        diss += eta * dq * dq
    ddq1 = -p[P_ETA] * dq1 - q1 - p[P_GAMMA] * q1 * q1 * q1 + y + f
    out[IX] = v
    out[IV] = ddq1 + acc
    out[IY] = -p[P_E_RHO] * y - p[P_E_THETA] * (dq1 + current) + p[P_E_CONST]
    out[I_IMPULSE] = f
    out[I_WORK] = f * v
    out[I_DISS] = p[P_ETA] * dq1 * dq1 + diss
    yq = y - p[P_Q_OFFSET]
    out[I_LOAD] = p[P_Q_RHO] / p[P_THETA] * yq * yq


def stored_energy(x, v, y, gamma: float, theta_e: float):
    """Stored energy E = v^2/2 + x^2/2 + gamma x^4/4 + y^2/(2 theta_e).

    Parameters
    ----------
    x : float or array_like
        Tip displacement [W].
    v : float or array_like
        Tip velocity [W/T].
    y : float or array_like
        Piezo voltage [V].
    gamma : float
        Cubic (Duffing) stiffness [1/W^2].
    theta_e : float
        Electromechanical coupling [ND].

    Returns
    -------
    numpy.ndarray
        The stored energy, elementwise over the broadcast inputs [E].
    """
    x, v, y = (np.asarray(a, dtype=float) for a in (x, v, y))
    return 0.5 * v**2 + 0.5 * x**2 + 0.25 * gamma * x**4 + y**2 / (2.0 * theta_e)
