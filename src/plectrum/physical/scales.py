"""The dimensionless groups of eqs. (4)-(5) and their SI scales.

For a load R_load: eta = 2 zeta, rho = 1/(R_load C_p omega_n) and theta_e = theta^2 / (M C_p
omega_n^2) (eq. 5 prints 2 theta^2/(C_p omega_n^2): the factor 2 and the missing M are
examined in the report). Scales: T = 1/omega_n, a length W (free for gamma = 0), V =
omega_n^2 W M / theta, and the contact stiffness k_c = kappa K.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..modes import Modes, check_mode_count
from ..parameters import ParameterError, Parameters
from .beam import ModalModel, beam_modes, max_modes, modal_model
from .harvester import Harvester

__all__ = ["Scales", "dimensionless", "dimensionless_modes", "load_for_rho"]


# --- dimensionless groups ----------------------------------------------------------------


@dataclass(frozen=True)
class Scales:
    """SI scales of the dimensionless model: t~ = T t, w~ = W x, V~ = V y.

    Attributes
    ----------
    T : float
        Time scale 1 / omega_n [s].
    W : float
        Length scale of the tip displacement [m].
    V : float
        Voltage scale omega_n^2 W M / theta [V].
    load_ohm : float
        The load resistance [Ω].
    modal : ModalModel
        The harvester's single-mode model [ND].
    """

    T: float  # s
    W: float  # m
    V: float  # V
    load_ohm: float
    modal: ModalModel

    def time(self, t):
        """Time [s] of dimensionless time t [T]."""
        return np.asarray(t) * self.T

    def displacement(self, x):
        """Tip displacement [m] of dimensionless x [W]."""
        return np.asarray(x) * self.W

    def voltage(self, y):
        """Piezo voltage [V] of dimensionless y (in units of the voltage scale)."""
        return np.asarray(y) * self.V

    def power(self, y):
        """Load power V~^2 / R_load [W] of dimensionless y."""
        return (np.asarray(y) * self.V) ** 2 / self.load_ohm

    def energy(self, q_dimensionless, rho, theta_e):
        """Harvested energy [J] from the dimensionless load energy Q = int (rho/theta_e) y^2."""
        return self.V**2 * self.T / self.load_ohm * theta_e / rho * q_dimensionless


def dimensionless(h: Harvester, load_ohm: float, zeta: float, length_scale: float,
                  kappa: float, R: float, omega: float, w_d: float, phi0: float = 0.0,
                  beta: float = 0.0, factor_two: bool = False) -> tuple[Parameters, Scales]:
    """Parameters of eqs. (6)-(9) for harvester ``h`` with a load and a plectrum.

    ``R`` and ``w_d`` are dimensionless (in units of ``length_scale``), ``omega`` is the
    dimensionless plectrum frequency Omega/omega_n, ``kappa`` the contact stiffness over the
    modal stiffness. ``factor_two`` applies eq. (5)'s printed factor 2 to theta_e.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    load_ohm : float
        The load resistance [Ω] (> 0): rho = 1 / (R_load C_p omega_n).
    zeta : float
        The damping ratio [ND] (>= 0): eta = 2 zeta.
    length_scale : float
        The length scale W [m] (> 0).
    kappa : float
        Contact stiffness over the modal stiffness [ND].
    R : float
        The plectrum's radius [W].
    omega : float
        The plectrum's rotation rate Omega / omega_n [1/T].
    w_d : float
        The overlap [W].
    phi0 : float, default 0
        The plectrum's phase at t = 0 [rad].
    beta : float, default 0
        Cubic stiffness per modal mass, the SI coefficient of x~^3 in the modal equation
        [1/(m^2 s^2)]: gamma = beta W^2 / omega_n^2.
    factor_two : bool, default False
        Double theta_e as eq. (5) prints it [ND].

    Returns
    -------
    params : Parameters
        The dimensionless model [ND] (one plectrum).
    scales : Scales
        Its SI scales [ND]: T [s], W [m], V [V], the load [Ω] and the modal model.

    Raises
    ------
    ParameterError
        load_ohm or length_scale not finite and > 0, zeta not finite and >= 0, or the
        resulting parameters invalid (e.g. w_d >= R).
    """
    for name, value in (("load_ohm", load_ohm), ("length_scale", length_scale)):
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(name, value, "must be finite and > 0")
    if not (math.isfinite(zeta) and zeta >= 0):
        raise ParameterError("zeta", zeta, "must be finite and >= 0")
    mm = modal_model(h)
    w = mm.omega_n
    theta_e = mm.coupling_n_per_v**2 / (mm.modal_mass_kg * mm.capacitance_f * w**2)
    if factor_two:
        theta_e *= 2.0
    params = Parameters(eta=2.0 * zeta, gamma=beta / w**2 * length_scale**2, kappa=kappa, R=R,
                        omega=omega, phi0=phi0, w_d=w_d,
                        rho=1.0 / (load_ohm * mm.capacitance_f * w), theta_e=theta_e)
    V = w**2 * length_scale * mm.modal_mass_kg / mm.coupling_n_per_v
    return params, Scales(1.0 / w, length_scale, V, load_ohm, mm)


def load_for_rho(h: Harvester, rho: float) -> float:
    """The load resistance [ohm] that gives the dimensionless rho = 1/(R C_p omega_n).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    rho : float
        The dimensionless load [ND].

    Returns
    -------
    float
        R_load = 1 / (rho C_p omega_n) [Ω].
    """
    mm = modal_model(h)
    return 1.0 / (rho * mm.capacitance_f * mm.omega_n)


def dimensionless_modes(h: Harvester, n_modes: int, name: str = "modes") -> Modes:
    """Modes 2..N of the harvester's beam in the model's units (`plectrum.modes`):
    Omega_i = omega_i / omega_1, eta_i = 2 zeta_i Omega_i (`Harvester.damping_of`), and the
    tip value, coupling and clamp curvature of each mode over mode 1's
    (`plectrum.physical.beam_modes`, mass-normalised).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n_modes : int
        N, mode 1 included [ND]: a whole number from 1 to `max_modes` (the modes the
        Euler-Bernoulli beam resolves, shear correction <= 2 %).
    name : str, default "modes"
        The name a refusal gives the count [ND] (the command line's ``--modes``).

    Returns
    -------
    Modes
        The higher modes [ND] (none for N = 1).

    Raises
    ------
    ParameterError
        ``n_modes`` not a whole number >= 1, or more modes than the beam model resolves.
    """
    limit = max_modes(h)
    try:
        n = check_mode_count(n_modes, limit, name)
    except ParameterError as exc:
        if "at most" not in exc.reason:
            raise
        raise ParameterError(name, n_modes, f"must be at most {limit} for {h.name}: mode "
                             f"{limit + 1} and above need shear and rotary inertia (their "
                             "Timoshenko correction exceeds 2 %), which the Euler-Bernoulli "
                             "beam leaves out") from None
    if n == 1:
        return Modes()
    bm = beam_modes(h, n)
    zeta = bm.damping_ratio
    omega = bm.omega / bm.omega[0]
    return Modes(omega=omega[1:], eta=2.0 * zeta[1:] * omega[1:],
                 tip=bm.tip[1:] / bm.tip[0], coupling=bm.coupling[1:] / bm.coupling[0],
                 curvature=bm.clamp_curvature[1:] / bm.clamp_curvature[0])
