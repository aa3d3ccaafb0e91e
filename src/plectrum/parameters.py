"""Dimensionless parameters of the plucked harvester, eqs. (6)-(9) of the paper.

x'' + eta x' + x + gamma x^3 - y = f,      y' + rho y + theta_e x' = 0,
f = kappa (u - x) in contact,              u = R sin(omega t + phi0).
"""

from __future__ import annotations

import math
import operator
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

__all__ = ["KERNEL_FIELDS", "MAX_PHASE", "MAX_PLECTRA", "MIN_ZONE_ANGLE", "PHASE_SLOTS",
           "ParameterError", "Parameters", "SimulationError", "ZONES_OVERLAP", "baseline"]


class ParameterError(ValueError):
    """A parameter has a value outside its domain. ``name`` and ``value`` say which, and
    ``cell`` which cell of a batch (None: not a batch's cell)."""

    def __init__(self, name: str, value, reason: str, cell: int | None = None):
        self.name = name
        self.value = value
        self.reason = reason
        self.cell = cell
        where = "" if cell is None else f" (cell {cell})"
        super().__init__(f"invalid {name}={value!r}{where}: {reason}")


class SimulationError(RuntimeError):
    """A run could not finish (step limit, step underflow, a method outside its domain)."""


# |phi0| beyond this has no meaningful value mod 2 pi: the spacing of doubles near 1e6 is
# 1.2e-10 rad (the phase to ~1e-10), near 1e16 it is 2 rad, near 1e300 ~1e284 rad.
MAX_PHASE = 1e6
MAX_PLECTRA = 64  # plectra on one rotor (more leave zones narrower than pi/64 rad)
# The zone's angle asin(w_d/R) below this is lost in the phase's rounding (an ulp of 2 pi is
# 8.9e-16 rad: pass times to ~1e-3 relative at 1e-12 rad), and u's Taylor coefficients
# R omega^k / k! overflow at the R that reach it with w_d ~ 1 (R = 1e300 gave NaN energies).
MIN_ZONE_ANGLE = 1e-12
ZONES_OVERLAP = "leaves zones that overlap"  # n_plectra's refusal for an overlap too wide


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
        for name in FIELD_NAMES:
            value = getattr(self, name)
            if isinstance(value, bool | str | bytes):  # float() would accept True and "3"
                if name == "n_plectra":
                    raise ParameterError("n_plectra", value, N_PLECTRA_RULE)
                raise ParameterError(name, value, "must be a real number")
            if name == "n_plectra" and not isinstance(value, int | float | np.integer |
                                                       np.floating):
                raise ParameterError("n_plectra", value, N_PLECTRA_RULE)
            try:
                as_float = float(value)
            except (TypeError, ValueError):
                raise ParameterError(name, value, "must be a real number") from None
            object.__setattr__(self, name, as_float)
        checked = check_fields(self.__dict__)
        object.__setattr__(self, "n_plectra", int(self.n_plectra))
        object.__setattr__(self, "phi0", checked["phi0"])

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
        # built from floats, not through kernel_rows: this runs on every driver call, and the
        # one-cell arrays cost ~25 us (tests/test_parameters_cli.py checks the two agree)
        return np.array([getattr(self, name) for name in KERNEL_FIELDS]
                        + _resistor_phase(self.rho, self.theta_e, 0.0), dtype=np.float64)


FIELD_NAMES = tuple(f.name for f in fields(Parameters))
N_PLECTRA_RULE = f"must be an integer in 1..{MAX_PLECTRA}"
POSITIVE_FIELDS = ("kappa", "R", "omega", "rho", "theta_e")


class _ScalarOps:
    """The operations the rules use, on Python floats (one model: `Parameters`)."""
    isfinite = staticmethod(math.isfinite)
    fmod = staticmethod(math.fmod)
    invert = staticmethod(operator.not_)

    @staticmethod
    def bad(flag):  # -> index of the first offending value, or None
        return 0 if flag else None

    @staticmethod
    def where(cond, a, b):
        return a if cond else b

    @staticmethod
    def integral(x):
        return math.isfinite(x) and x == math.floor(x)

    @staticmethod
    def asin(x):
        return math.asin(x)


class _ArrayOps:
    """The same operations elementwise on float arrays (many cells: `plectrum.batch`)."""
    isfinite = staticmethod(np.isfinite)
    fmod = staticmethod(np.fmod)
    where = staticmethod(np.where)
    invert = staticmethod(np.logical_not)

    @staticmethod
    def bad(flag):
        flag = np.ravel(flag)
        return int(np.flatnonzero(flag)[0]) if flag.any() else None

    @staticmethod
    def integral(x):
        with np.errstate(invalid="ignore"):
            return np.isfinite(x) & (x == np.floor(x))

    @staticmethod
    def asin(x):
        with np.errstate(invalid="ignore"):
            return np.arcsin(x)


def check_fields(values: dict) -> dict:
    """The rules of `Parameters`, on one model's floats or on arrays with one value per cell:
    `Parameters.__post_init__` and the batch kernel's cells (`plectrum.batch`) both apply
    them, so a cell is valid exactly when its `Parameters` would be.

    Parameters
    ----------
    values : dict of str to float or numpy.ndarray
        Every field of `Parameters` -> Python floats, or float64 arrays of one shape, in the
        fields' units [W, 1/T, rad, ND].

    Returns
    -------
    dict of str to float or numpy.ndarray
        ``values`` with phi0 reduced mod 2 pi where |phi0| >= 2 pi [rad] (the rest as given).

    Raises
    ------
    ParameterError
        The first field, in the order of the rules, with a value outside its domain (that
        value in the message).
    """
    ops = _ScalarOps if type(values["omega"]) is float else _ArrayOps  # noqa: E721

    def first(name, flag, reason):
        if flag is False:  # a rule that holds for one model (the common case, kept cheap)
            return
        i = ops.bad(flag)
        if i is not None:
            value = _scalar(values[name], i)
            if name == "n_plectra" and value.is_integer():
                value = int(value)
            raise ParameterError(name, value, reason(i) if callable(reason) else reason,
                                 None if ops is _ScalarOps else i)

    n = values["n_plectra"]
    first("n_plectra", ops.invert(ops.integral(n) & (n >= 1) & (n <= MAX_PLECTRA)),
          N_PLECTRA_RULE)
    for name, v in values.items():
        first(name, ops.invert(ops.isfinite(v)), "must be finite")
    phi0 = values["phi0"]
    first("phi0", abs(phi0) > MAX_PHASE, lambda i: (
        f"must satisfy |phi0| <= {MAX_PHASE:g} rad: beyond, its value mod 2 pi is lost to "
        f"rounding (the spacing of doubles near {_scalar(phi0, i):.3g} is "
        f"{math.ulp(_scalar(phi0, i)):.3g} rad); give the phase in [0, 2 pi)"))
    # u(t) is the same for phi0 and phi0 mod 2 pi; reducing once keeps every phase omega t +
    # phi0 resolvable (phi0 = 1e300 would leave omega t below its ulp)
    values = dict(values, phi0=ops.where(abs(phi0) >= 2.0 * math.pi,
                                         ops.fmod(phi0, 2.0 * math.pi), phi0))
    for name in POSITIVE_FIELDS:
        first(name, values[name] <= 0.0, "must be > 0")
    first("eta", values["eta"] < 0.0, "must be >= 0")
    w_d, R = values["w_d"], values["R"]
    first("w_d", (w_d <= 0.0) | (w_d >= R), lambda i: f"must satisfy 0 < w_d < R (R="
          f"{_scalar(R, i)})")
    zone = ops.asin(w_d / R)  # 0 < w_d < R now
    first("w_d", zone < MIN_ZONE_ANGLE, lambda i: (
        f"must satisfy asin(w_d/R) >= {MIN_ZONE_ANGLE:g} rad (R={_scalar(R, i)}): a narrower "
        "zone is lost in the plectrum phase's rounding"))
    first("n_plectra", (n > 1) & (zone >= math.pi / n), lambda i: (
        f"{ZONES_OVERLAP}: asin(w_d/R) = {_scalar(zone, i):.4g} rad must be < pi/N "
        f"= {math.pi / _scalar(n, i):.4g} rad"))
    return values


def _scalar(a, i):
    """Element i of a (broadcast) array, or a scalar, as a Python float."""
    return float(np.ravel(a)[i]) if np.ndim(a) else float(a)


def kernel_rows(values: dict) -> np.ndarray:
    """`Parameters.kernel_array` for many cells at once: (cells, kernel width) float64.

    Parameters
    ----------
    values : dict of str to numpy.ndarray
        Every field of `Parameters` -> 1-D arrays of one length, checked (`check_fields`)
        [W, 1/T, rad, ND].

    Returns
    -------
    numpy.ndarray
        One packed row per cell [ND]: KERNEL_FIELDS, then the resistor's PHASE_SLOTS.
    """
    cols = [values[name] for name in KERNEL_FIELDS]
    rho = values["rho"]
    return np.ascontiguousarray(np.stack(cols + _resistor_phase(rho, values["theta_e"],
                                                               np.zeros_like(rho)), axis=-1),
                                dtype=np.float64)


def _resistor_phase(rho, theta_e, zero):
    """PHASE_SLOTS of the resistive load, eq. (7): y' = -rho y - theta_e x', power rho y^2."""
    return [rho, theta_e, zero, rho, zero]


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
# The beam's modes, after the phase slots when a run is given them: the count of higher
# modes, then (Omega_i^2, eta_i, phi_i, a_i, c_i) per mode (plectrum.modes.Modes.kernel_tail;
# with a count of 0 the model is the paper's, and the event loop tracks the clamp
# curvature). An array that ends before P_MODES is the paper's one-mode model.
P_MODES = P_Q_OFFSET + 1
MODE_SLOTS = 5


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
