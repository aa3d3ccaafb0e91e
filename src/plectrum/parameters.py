"""Dimensionless parameters of the plucked harvester, eqs. (6)-(9) of the paper.

x'' + eta x' + x + gamma x^3 - y = f,      y' + rho y + theta_e x' = 0,
f = kappa (u - x) in contact,              u = R sin(omega t + phi0).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

__all__ = ["KERNEL_FIELDS", "MAX_PHASE", "MAX_PLECTRA", "PHASE_SLOTS", "ParameterError",
           "Parameters", "SimulationError", "baseline"]


class ParameterError(ValueError):
    """A parameter has a value outside its domain. ``name`` and ``value`` say which."""

    def __init__(self, name: str, value, reason: str):
        self.name = name
        self.value = value
        super().__init__(f"invalid {name}={value!r}: {reason}")


class SimulationError(RuntimeError):
    """A run could not finish (step limit, step underflow, a method outside its domain)."""


# |phi0| beyond this has no meaningful value mod 2 pi: the spacing of doubles near 1e6 is
# 1.2e-10 rad (the phase to ~1e-10), near 1e16 it is 2 rad, near 1e300 ~1e284 rad.
MAX_PHASE = 1e6
MAX_PLECTRA = 64  # plectra on one rotor (more leave zones narrower than pi/64 rad)


@dataclass(frozen=True)
class Parameters:
    """Dimensionless model parameters of eqs. (6)-(9), validated when built.

    The model: x'' + eta x' + x + gamma x^3 - y = f, y' + rho y + theta_e x' = 0,
    f = kappa (u - x) in contact, u = R sin(omega t + phi0).

    Attributes
    ----------
    eta : float
        Viscous damping eta = 2 zeta [ND] (>= 0).
    gamma : float
        Cubic (Duffing) stiffness [1/W^2] (any finite value).
    kappa : float
        Linear contact stiffness [ND] (in units of the beam's modal stiffness; > 0).
    R : float
        Radius of the plectrum's circular motion [W] (> 0).
    omega : float
        Plectrum angular frequency [1/T] (> 0).
    phi0 : float
        Plectrum phase at t = 0 [rad] (|phi0| <= MAX_PHASE; reduced mod 2 pi when
        |phi0| >= 2 pi).
    w_d : float
        Overlap length, the contact zone's half-height [W] (0 < w_d < R).
    rho : float
        Circuit time-constant ratio 1 / (R_load C_p omega_n) [ND] (> 0).
    theta_e : float
        Electromechanical coupling [ND] (> 0).
    n_plectra : int, default 1
        Plectra evenly spaced on the rotor [ND] (N = 1 is the paper's model): N zone passes
        per revolution, each plectrum's own u = R sin(psi - 2 pi k / N) (asin(w_d / R) <
        pi / N, so zones do not overlap).
    """

    eta: float
    gamma: float
    kappa: float
    R: float
    omega: float
    phi0: float
    w_d: float
    rho: float
    theta_e: float
    n_plectra: int = 1

    def __post_init__(self):
        n = self.n_plectra
        if isinstance(n, bool) or not isinstance(n, int | float | np.integer | np.floating) \
                or not math.isfinite(n) or n != int(n) or not 1 <= n <= MAX_PLECTRA:
            raise ParameterError("n_plectra", n, f"must be an integer in 1..{MAX_PLECTRA}")
        object.__setattr__(self, "n_plectra", int(n))
        for f in fields(self):
            if f.name == "n_plectra":
                continue
            value = getattr(self, f.name)
            if isinstance(value, bool | str | bytes):  # float() would accept True and "3"
                raise ParameterError(f.name, value, "must be a real number")
            try:
                as_float = float(value)
            except (TypeError, ValueError):
                raise ParameterError(f.name, value, "must be a real number") from None
            if not math.isfinite(as_float):
                raise ParameterError(f.name, value, "must be finite")
            object.__setattr__(self, f.name, as_float)
        if abs(self.phi0) > MAX_PHASE:
            raise ParameterError("phi0", self.phi0, f"must satisfy |phi0| <= {MAX_PHASE:g} rad: "
                                 "beyond, its value mod 2 pi is lost to rounding (the spacing "
                                 f"of doubles near {self.phi0:.3g} is "
                                 f"{math.ulp(self.phi0):.3g} rad); give the phase in [0, 2 pi)")
        if abs(self.phi0) >= 2.0 * math.pi:
            # u(t) is the same for phi0 and phi0 mod 2 pi; reducing once keeps every phase
            # omega t + phi0 resolvable (phi0 = 1e300 would leave omega t below its ulp)
            object.__setattr__(self, "phi0", math.fmod(self.phi0, 2.0 * math.pi))
        for name in ("kappa", "R", "omega", "rho", "theta_e"):
            if getattr(self, name) <= 0.0:
                raise ParameterError(name, getattr(self, name), "must be > 0")
        if self.eta < 0.0:
            raise ParameterError("eta", self.eta, "must be >= 0")
        if not 0.0 < self.w_d < self.R:
            raise ParameterError("w_d", self.w_d, f"must satisfy 0 < w_d < R (R={self.R})")
        if self.n_plectra > 1 and math.asin(self.w_d / self.R) >= math.pi / self.n_plectra:
            raise ParameterError("n_plectra", self.n_plectra,
                                 f"leaves zones that overlap: asin(w_d/R) = "
                                 f"{math.asin(self.w_d / self.R):.4g} rad must be < pi/N = "
                                 f"{math.pi / self.n_plectra:.4g} rad")

    # -- convenience -------------------------------------------------------------------------
    @property
    def plucking_speed(self) -> float:
        """v_p = R omega, eq. (10)."""
        return self.R * self.omega

    @property
    def period(self) -> float:
        """Revolution period T = 2 pi / omega (with N plectra a pass every T / N)."""
        return 2.0 * math.pi / self.omega

    @property
    def pass_period(self) -> float:
        """Time between two zone passes, 2 pi / (N omega)."""
        return self.period / self.n_plectra

    def replace(self, **changes) -> Parameters:
        """A copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            name = sorted(unknown)[0]
            raise ParameterError(name, changes[name], "is not a model parameter")
        return replace(self, **changes)

    def with_speed(self, speed: float, vary: str = "omega") -> Parameters:
        """Parameters with plucking speed v_p = R omega = ``speed``.

        ``vary="omega"`` keeps R and sets omega = speed / R (the project default,
        docs/architecture.md);
        ``vary="radius"`` keeps omega and sets R = speed / omega.
        """
        speed = float(speed)
        if not (math.isfinite(speed) and speed > 0.0):
            raise ParameterError("speed", speed, "must be finite and > 0")
        if vary == "omega":
            return self.replace(omega=speed / self.R)
        if vary == "radius":
            return self.replace(R=speed / self.omega)
        raise ParameterError("vary", vary, "must be 'omega' or 'radius'")

    def as_dict(self) -> dict:
        return asdict(self)

    def kernel_array(self) -> np.ndarray:
        """Packed float64 array for the numba kernels: ``KERNEL_FIELDS`` in order, then the
        electrical phase's coefficients (``PHASE_SLOTS``) set for the resistive load, eq. (7)."""
        values = [getattr(self, name) for name in KERNEL_FIELDS]
        return np.array(values + [self.rho, self.theta_e, 0.0, self.rho, 0.0], dtype=np.float64)


# Order of the packed array the numba kernels read (w_d is not needed inside: the contact
# zone reaches the kernels as precomputed entry/exit times).
KERNEL_FIELDS = ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho", "theta_e", "n_plectra")
(P_ETA, P_GAMMA, P_KAPPA, P_R, P_OMEGA, P_PHI0, P_RHO, P_THETA,
 P_NPLECTRA) = range(len(KERNEL_FIELDS))
# The electrical law of the circuit phase the event loop is in (plectrum.kernels.circuit writes
# them): y' = -e_rho y - e_theta x' + e_const, and the harvested power in the load quadrature
# (q_rho / theta_e) (y - q_offset)^2. The resistor's phase is (rho, theta_e, 0, rho, 0).
PHASE_SLOTS = ("e_rho", "e_theta", "e_const", "q_rho", "q_offset")
P_E_RHO, P_E_THETA, P_E_CONST, P_Q_RHO, P_Q_OFFSET = range(
    len(KERNEL_FIELDS), len(KERNEL_FIELDS) + len(PHASE_SLOTS))


def baseline(**changes) -> Parameters:
    """The paper's baseline values (section 3.3), optionally with some fields changed.

    phi0 = 0: the paper's text uses 2 pi/3 for Fig. 2 but its caption says 0; the phase only
    shifts the time origin of a pluck from rest (see the report's errata).

    Parameters
    ----------
    **changes
        Fields of `Parameters` to change, in its units [W, 1/T, rad, ND].

    Returns
    -------
    Parameters
        eta 0.0146, gamma 0, kappa 316.23, R 300, omega 0.1, phi0 0, w_d 3, rho 4.78,
        theta_e 0.035 [ND], with ``changes`` applied (validated).
    """
    base = Parameters(
        eta=0.0146,
        gamma=0.0,
        kappa=316.23,
        R=300.0,
        omega=0.1,
        phi0=0.0,
        w_d=3.0,
        rho=4.78,
        theta_e=0.035,
    )
    return base.replace(**changes) if changes else base
