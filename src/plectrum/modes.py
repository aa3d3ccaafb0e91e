"""The beam's higher bending modes in the model's units: the N-mode model (issue "More than one
mode").

The paper's model (eq. 6) keeps the first mode alone. With N modes of the beam (mass-normalised
shapes psi_i, frequencies omega_i, couplings chi_i, `plectrum.physical.beam_modes`), the
dimensionless model on mode 1 (time 1/omega_1; q_i = psi_1(L) r_i / W, so the tip deflection
is x = sum_i phi_i q_i with phi_1 = 1) reads

    q_1'' + eta q_1' + q_1 + gamma q_1^3 - y        = f,
    q_i'' + eta_i q_i' + Omega_i^2 q_i - a_i y      = phi_i f        (i = 2..N),
    y' + rho y + theta_e sum_i a_i q_i'             = 0,
    f = kappa (u - x) in contact,

with Omega_i = omega_i / omega_1, eta_i = 2 zeta_i Omega_i, phi_i = psi_i(L) / psi_1(L) (the
shape at the plectrum's contact point, the tip) and a_i = chi_i / chi_1 (each mode's coupling,
from its slope difference across the electrode). The Duffing term gamma stays on mode 1, as in
the paper: it stands for the first mode's own hardening (large deflection, the piezo's
nonlinear elasticity), measured on that mode; the higher modes' amplitudes are small, so
their cubic terms are dropped. N = 1 is the paper's model.

Stored energy E = sum_i (q_i'^2 + Omega_i^2 q_i^2) / 2 + gamma q_1^4 / 4 + y^2 / (2 theta_e):
dE/dt = f x' - sum_i eta_i q_i'^2 - (rho / theta_e) y^2, the same balance as N = 1.

The event loop carries the tip (x, x') in the state's first two entries, so the contact law,
its events and the output samples are those of N = 1; the higher modes' (q_i, q_i') follow the
seven entries of N = 1 (`plectrum.kernels.model`). The clamp's curvature is sum_i c_i q_i
in units of mode 1's per unit tip deflection, c_i = psi_i''(0) / psi_1''(0) (c_1 = 1):
`clamp_curvature`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .parameters import ParameterError

__all__ = ["MODE_FIELDS", "Modes", "check_mode_count", "clamp_curvature", "modal_coordinates",
           "mode_energies"]

# The higher modes' fields, in the order the kernel tail packs them per mode
MODE_FIELDS = ("omega", "eta", "tip", "coupling", "curvature")


@dataclass(frozen=True)
class Modes:
    """Modes 2..N of the beam, relative to mode 1 (see the module docstring).

    Attributes
    ----------
    omega : tuple of float
        Omega_i = omega_i / omega_1 [ND], increasing, each > 1.
    eta : tuple of float
        eta_i = 2 zeta_i Omega_i [ND] (>= 0).
    tip : tuple of float
        phi_i = psi_i(L) / psi_1(L), the shape at the tip [ND] (finite).
    coupling : tuple of float
        a_i = chi_i / chi_1 [ND] (finite).
    curvature : tuple of float
        c_i = psi_i''(0) / psi_1''(0), the clamp curvature relative to mode 1's [ND].
    """

    omega: tuple = ()
    eta: tuple = ()
    tip: tuple = ()
    coupling: tuple = ()
    curvature: tuple = ()

    def __post_init__(self):
        lengths = set()
        for name in MODE_FIELDS:
            raw = getattr(self, name)
            values = tuple(float(v) for v in np.atleast_1d(np.asarray(raw, dtype=float)))
            if not all(math.isfinite(v) for v in values):
                raise ParameterError(f"modes.{name}", raw, "must be finite")
            object.__setattr__(self, name, values)
            lengths.add(len(values))
        if len(lengths) != 1:
            raise ParameterError("modes", self, "every field needs one value per higher mode")
        if any(v < 0.0 for v in self.eta):
            raise ParameterError("modes.eta", self.eta, "must be >= 0")
        previous = 1.0
        for w in self.omega:
            if not w > previous:
                raise ParameterError("modes.omega", self.omega,
                                     "must increase from mode 1's 1.0 (Omega_i > Omega_i-1)")
            previous = w

    @property
    def n_modes(self) -> int:
        """N: mode 1 and the higher modes [ND]."""
        return 1 + len(self.omega)

    @property
    def n_state(self) -> int:
        """Entries of the event loop's state: 7 and (q_i, q_i') per higher mode [ND]."""
        return 7 + 2 * len(self.omega)

    def kernel_tail(self) -> np.ndarray:
        """What the kernels read after the parameter array's slots (``P_MODES``).

        Returns
        -------
        numpy.ndarray
            The count of higher modes, then (Omega_i^2, eta_i, phi_i, a_i, c_i) per mode
            [ND] (`plectrum.kernels.model`; c_i for the clamp curvature the event loop
            tracks, `plectrum.kernels.engine`).
        """
        rows = [(w * w, e, t, a, c) for w, e, t, a, c in zip(
            self.omega, self.eta, self.tip, self.coupling, self.curvature, strict=True)]
        return np.array([float(len(rows))] + [v for r in rows for v in r], dtype=np.float64)


def check_mode_count(n, limit: int | None = None, name: str = "modes") -> int:
    """``n`` as a mode count: a whole number >= 1 and, given ``limit``, at most ``limit``.

    Parameters
    ----------
    n : int or float
        The count [ND] (a float must be whole).
    limit : int, optional
        The most modes allowed [ND].
    name : str, default "modes"
        The name a refusal gives [ND] (the command line's ``--modes``).

    Returns
    -------
    int
        The count [ND].

    Raises
    ------
    ParameterError
        Naming ``name``.
    """
    if isinstance(n, bool) or not isinstance(n, int | float | np.integer | np.floating):
        raise ParameterError(name, n, "must be a whole number >= 1")
    if not (math.isfinite(float(n)) and float(n) == int(n) and int(n) >= 1):
        raise ParameterError(name, n, "must be a whole number >= 1")
    if limit is not None and int(n) > limit:
        raise ParameterError(name, n, f"must be at most {limit}")
    return int(n)


def modal_coordinates(x, v, extra, modes: Modes):
    """(q, q') of every mode from the tip (x, x') and the higher modes' columns.

    Parameters
    ----------
    x, v : float or numpy.ndarray
        Tip displacement [W] and velocity [W/T].
    extra : numpy.ndarray
        The higher modes' (q_i, q_i') columns, last axis 2 (N - 1) [W, W/T].
    modes : Modes
        The higher modes [ND].

    Returns
    -------
    tuple of list of numpy.ndarray
        ([q_1, ..., q_N] [W], [q_1', ..., q_N'] [W/T]), q_1 = x - sum phi_i q_i.
    """
    k = len(modes.omega)
    q = [np.asarray(extra[..., 2 * i], dtype=float) for i in range(k)]
    dq = [np.asarray(extra[..., 2 * i + 1], dtype=float) for i in range(k)]
    q1 = np.asarray(x, dtype=float) - sum((modes.tip[i] * q[i] for i in range(k)), 0.0)
    dq1 = np.asarray(v, dtype=float) - sum((modes.tip[i] * dq[i] for i in range(k)), 0.0)
    return [q1, *q], [dq1, *dq]


def mode_energies(x, v, extra, modes: Modes, gamma: float = 0.0) -> np.ndarray:
    """Kinetic and potential energy of each mode, (q_i'^2 + Omega_i^2 q_i^2) / 2 (mode 1 with
    gamma q_1^4 / 4) [E], last axis one entry per mode.

    Parameters
    ----------
    x, v : float or numpy.ndarray
        Tip displacement [W] and velocity [W/T].
    extra : numpy.ndarray
        The higher modes' (q_i, q_i') columns, last axis 2 (N - 1) [W, W/T].
    modes : Modes
        The higher modes [ND].
    gamma : float, default 0
        The cubic stiffness of mode 1 [1/W^2].

    Returns
    -------
    numpy.ndarray
        Each mode's energy [E], the last axis one entry per mode (mode 1 first).
    """
    q, dq = modal_coordinates(x, v, np.asarray(extra, dtype=float), modes)
    omegas = (1.0, *modes.omega)
    e = [0.5 * dq[i] ** 2 + 0.5 * (omegas[i] * q[i]) ** 2 for i in range(len(q))]
    e[0] = e[0] + 0.25 * gamma * q[0] ** 4
    return np.stack(e, axis=-1)


def clamp_curvature(x, v, extra, modes: Modes) -> np.ndarray:
    """The clamp curvature sum_i c_i q_i in units of mode 1's per unit tip deflection (times
    `plectrum.physical.clamp_strain_per_tip` and W: the clamp strain).

    Parameters
    ----------
    x, v : float or numpy.ndarray
        Tip displacement [W] and velocity [W/T].
    extra : numpy.ndarray
        The higher modes' (q_i, q_i') columns, last axis 2 (N - 1) [W, W/T].
    modes : Modes
        The higher modes [ND].

    Returns
    -------
    numpy.ndarray
        sum_i c_i q_i [W] (c_1 = 1: the tip deflection for N = 1).
    """
    q, _ = modal_coordinates(x, v, np.asarray(extra, dtype=float), modes)
    curv = (1.0, *modes.curvature)
    return sum((curv[i] * q[i] for i in range(len(q))), np.zeros_like(q[0]))
