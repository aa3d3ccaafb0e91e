"""An independent finite-element beam for the N-mode model: Hermite cubic elements of the
stepped bimorph in SI units, the piezo's charge from the slope difference across the
electrode, modal damping on every FE mode, the plectrum's one-sided contact spring on the tip
node and the resistor, propagated exactly (gamma = 0: the model is linear in each contact
phase) by matrix exponentials, the contact events by brentq on the exact solution.

Nothing here uses plectrum's numerics: it reads only the harvester's data (geometry, materials,
damping) and the operating point, and builds its own matrices.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh


def fe_matrices(h, n_elements):
    """Stiffness, mass (tip mass on the last node) and the piezo coupling vector of the
    clamped stepped beam, the clamp's two dofs removed; dofs (w, w') per node."""
    s, p = h.substrate, h.piezo
    L, Lp = s.length, p.length
    ei_bare = s.youngs_modulus * s.width * s.thickness**3 / 12.0
    m_bare = s.density * s.width * s.thickness
    d = 0.5 * (s.thickness + p.thickness)  # each layer's mid-plane from the neutral axis
    ei_cov = ei_bare + 2.0 * p.youngs_modulus * (p.width * p.thickness**3 / 12.0
                                                 + p.width * p.thickness * d * d)
    m_cov = m_bare + 2.0 * p.density * p.width * p.thickness
    n1 = max(2, round(n_elements * Lp / L)) if Lp < L else n_elements
    nodes = np.linspace(0.0, Lp, n1 + 1)
    if Lp < L:
        nodes = np.concatenate([nodes, np.linspace(Lp, L, n_elements - n1 + 1)[1:]])
    ndof = 2 * len(nodes)
    K, M = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for e in range(len(nodes) - 1):
        le = nodes[e + 1] - nodes[e]
        covered = 0.5 * (nodes[e] + nodes[e + 1]) < Lp
        ei, m = (ei_cov, m_cov) if covered else (ei_bare, m_bare)
        k = ei / le**3 * np.array([[12, 6 * le, -12, 6 * le], [6 * le, 4 * le**2, -6 * le,
                                                                 2 * le**2],
                                   [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le**2, -6 * le,
                                                                  4 * le**2]])
        mm = m * le / 420 * np.array([[156, 22 * le, 54, -13 * le], [22 * le, 4 * le**2,
                                                                     13 * le, -3 * le**2],
                                      [54, 13 * le, 156, -22 * le], [-13 * le, -3 * le**2,
                                                                     -22 * le, 4 * le**2]])
        sl = slice(2 * e, 2 * e + 4)
        K[sl, sl] += k
        M[sl, sl] += mm
    M[-2, -2] += h.tip_mass
    # series-connected layers: charge e31 b (h_p + h_s)/2 (w'(L_p) - w'(0)); w'(0) = 0
    theta = np.zeros(ndof)
    theta[2 * n1 + 1] = h.e31 * p.width * d
    free = slice(2, ndof)
    return K[free, free], M[free, free], theta[free]


def fe_pluck(h, zeta, k_contact, radius, spin, overlap, load_ohm, t_end, n_elements=24,
             steps_per_period=400):
    """One pluck from rest, u(t) = radius sin(spin t) rising from 0, contact in the zone
    0 <= u <= overlap: (harvested energy [J], separation time [s], contact episodes). All
    inputs in SI (N/m, m, rad/s, m, ohm, s).

    The FE model is linear in each contact phase, so it is propagated exactly: the state
    (w, w', V, sin, cos) by the matrix exponential over a fixed step (the step only spaces
    the checks of delta's sign), each contact event by brentq on the exact solution, and
    the harvested energy int V^2 / R over each step by Van Loan's block
    exponential (exact for the quadratic form)."""
    from scipy.linalg import expm
    from scipy.optimize import brentq

    K, M, theta = fe_matrices(h, n_elements)
    w2, phi = eigh(K, M)  # mass-normalised FE modes
    omega = np.sqrt(w2)
    C = M @ phi @ np.diag(2.0 * zeta * omega) @ phi.T @ M  # every FE mode damped by zeta
    n = K.shape[0]
    tip, iv, isn, ics = n - 2, 2 * n, 2 * n + 1, 2 * n + 2
    cp = h.eps33 * h.piezo.width * h.piezo.length / (2.0 * h.piezo.thickness)
    minv = np.linalg.inv(M)
    t_geo = math.asin(overlap / radius) / spin

    def generator(contact):
        A = np.zeros((2 * n + 3, 2 * n + 3))
        A[:n, n:2 * n] = np.eye(n)
        Kc = K.copy()
        if contact:
            Kc[tip, tip] += k_contact
            A[n:2 * n, isn] = minv[:, tip] * k_contact * radius
        A[n:2 * n, :n] = -minv @ Kc
        A[n:2 * n, n:2 * n] = -minv @ C
        A[n:2 * n, iv] = minv @ theta
        A[iv, n:2 * n] = -theta / cp
        A[iv, iv] = -1.0 / (load_ohm * cp)
        A[isn, ics], A[ics, isn] = spin, -spin  # (sin, cos)(spin t)' = spin (cos, -sin)
        return A

    dt = 2.0 * math.pi / omega[0] / steps_per_period
    m = 2 * n + 3
    sel = np.zeros((m, m))
    sel[iv, iv] = 1.0 / load_ohm
    prop = {}
    for contact in (True, False):
        A = generator(contact)
        block = np.zeros((2 * m, 2 * m))
        block[:m, :m], block[:m, m:], block[m:, m:] = -A.T, sel, A
        F = expm(block * dt)
        prop[contact] = (A, F[m:, m:], F[m:, m:].T @ F[:m, m:])

    def delta(z):
        return radius * z[isn] - z[tip]

    z = np.zeros(m)
    z[ics] = 1.0
    t, energy, contact, episodes, separation = 0.0, 0.0, True, 0, t_geo
    while t < t_end - 1e-15 * t_end:
        A, P, G = prop[contact]
        step = min(dt, t_end - t)
        if step < dt:
            P, G = _exact_step(A, sel, step)
        z_new = P @ z
        if t < t_geo:
            limit = min(step, t_geo - t)
            z_lim = z_new if limit == step else expm(A * limit) @ z
            d0, d1 = delta(z), delta(z_lim)
            crossed = (d1 < 0.0) if contact else (d1 > 0.0 and d0 <= 0.0)
            if crossed:
                tau = brentq(lambda s, A=A, z=z: delta(expm(A * s) @ z), 0.0, limit,
                             xtol=1e-18, rtol=1e-14) if d0 != 0.0 else 0.0
                _, G_tau = _exact_step(A, sel, tau)
                energy += z @ G_tau @ z
                z, t = expm(A * tau) @ z, t + tau
                if contact:
                    episodes, separation = episodes + 1, t
                contact = not contact
                continue
            if limit < step:  # land on the zone exit: contact ends there, geometrically
                _, G_lim = _exact_step(A, sel, limit)
                energy += z @ G_lim @ z
                z, t = z_lim, t + limit
                if contact:
                    episodes, separation, contact = episodes + 1, t, False
                continue
        energy += z @ G @ z
        z, t = z_new, t + step
    return float(energy), separation, episodes


def _exact_step(A, sel, step):
    """(exp(A step), int_0^step exp(A's)' sel exp(A s) ds) by Van Loan's block exponential."""
    from scipy.linalg import expm

    m = A.shape[0]
    block = np.zeros((2 * m, 2 * m))
    block[:m, :m], block[:m, m:], block[m:, m:] = -A.T, sel, A
    F = expm(block * step)
    return F[m:, m:], F[m:, m:].T @ F[:m, m:]
