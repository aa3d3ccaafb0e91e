"""From the harvester's tables to the model: a stepped bimorph cantilever in SI units.

The beam is a substrate of length L whose clamped end is covered over L_p by two identical
piezoelectric layers (Tables 1 and A1). Covered and bare segments have their own bending
stiffness EI and mass per length m, so the first bending mode is that of a two-segment
clamped-free Euler-Bernoulli beam: the 8x8 characteristic determinant (built with sympy,
solved numerically) gives omega_n and the mode shape phi, normalised to phi(L) = 1 so the
modal coordinate is the tip deflection.

Modal mass M = int m phi^2, stiffness K = omega_n^2 M = int EI phi''^2. Appendix A (eq. A5),
series-connected layers: C_p = eps33 b L_p / (2 h_p), theta = e31 b (h_p + h_s)/2 phi'(L_p)
(the integral of phi'' from the clamp, phi'(0) = 0), with e31 = d31 E_p where a table gives
d31, and the table's permittivity taken as eps33^S.

Dimensionless groups (eqs. 4-5) for a load R_load: eta = 2 zeta, rho = 1/(R_load C_p omega_n),
and, dividing eq. (1) by M so its coupling is theta/M while eq. (2) keeps theta,
theta_e = theta^2 / (M C_p omega_n^2). Eq. (5) prints theta_e = 2 theta^2/(C_p omega_n^2): the
factor 2 (and the missing M) are examined in the report. Scales: T = 1/omega_n, a length W
(free for gamma = 0; chosen in config), V = omega_n^2 W M / theta, and a contact stiffness
k_c = kappa K for the tip force.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .parameters import ParameterError, Parameters

__all__ = ["DEFAULT_LENGTH_SCALE", "Harvester", "Layer", "ModalModel", "ModeShape", "Scales",
           "SteppedBeam", "TABLES", "TABLE_1", "TABLE_A1", "UNIFORM_ROOT", "dimensionless",
           "harvester", "hermite_fe_frequency", "load_for_rho", "modal_model", "mode_shape",
           "natural_frequency", "parameter_report", "periodic_summary_si", "si_model",
           "single_summary_si", "stepped_beam"]

UNIFORM_ROOT = 1.8751040687119611  # beta L of a uniform clamped-free beam, first mode


@dataclass(frozen=True)
class Layer:
    length: float  # m
    width: float  # m
    thickness: float  # m
    density: float  # kg/m^3
    youngs_modulus: float  # Pa


@dataclass(frozen=True)
class Harvester:
    """A bimorph cantilever: substrate plus two identical piezoelectric layers from the clamp."""

    name: str
    substrate: Layer
    piezo: Layer
    e31: float  # C/m^2 (magnitude is what enters theta^2)
    eps33: float  # F/m
    source: str = ""

    def __post_init__(self):
        for part in ("substrate", "piezo"):
            for key, value in asdict(getattr(self, part)).items():
                if not (math.isfinite(value) and value > 0):
                    raise ParameterError(f"{part}.{key}", value, "must be finite and > 0")
        if self.piezo.length > self.substrate.length:
            raise ParameterError("piezo.length", self.piezo.length,
                                 "must not exceed the substrate length")

    # -- sections ---------------------------------------------------------------------------
    @property
    def covered(self) -> tuple[float, float]:
        """(EI, m) of the segment with both piezo layers (perfect bonding, symmetric)."""
        s, p = self.substrate, self.piezo
        ei = s.youngs_modulus * s.width * s.thickness**3 / 12.0 + 2.0 * p.youngs_modulus * (
            p.width * p.thickness**3 / 12.0
            + p.width * p.thickness * (0.5 * (s.thickness + p.thickness)) ** 2)
        m = s.density * s.width * s.thickness + 2.0 * p.density * p.width * p.thickness
        return ei, m

    @property
    def bare(self) -> tuple[float, float]:
        s = self.substrate
        return (s.youngs_modulus * s.width * s.thickness**3 / 12.0,
                s.density * s.width * s.thickness)


def _harvester(name, sub, pz, e31, eps, source):
    return Harvester(name, Layer(*sub), Layer(*pz), e31, eps, source)


# Table 1 (PSI-5H5E bimorph) and Table A1 (the harvester of the paper's Ref. [37]). SI units.
TABLE_1 = _harvester(
    "1", (48.8e-3, 12.7e-3, 0.60e-3, 7640.0, 167e9), (13.2e-3, 12.7e-3, 0.277e-3, 7520.0, 46e9),
    10.8, 25.1e-9, "Sensors 2023, 23, 5978, Table 1 (e31 = -10.8 C/m^2; magnitude used)")
TABLE_A1 = _harvester(
    "A1", (56.8e-3, 10.5e-3, 0.6e-3, 8363.0, 75e9), (46.4e-3, 6.5e-3, 0.2e-3, 7488.0, 40e9),
    186e-12 * 40e9, 19.52e-9,
    "Sensors 2023, 23, 5978, Table A1; e31 = d31 E_p = 186 pm/V x 40 GPa = 7.44 C/m^2")
TABLES = {"1": TABLE_1, "A1": TABLE_A1}


def harvester(table: str) -> Harvester:
    if str(table) not in TABLES:
        raise ParameterError("table", table, f"must be one of {', '.join(TABLES)}")
    return TABLES[str(table)]


# --- the characteristic determinant -------------------------------------------------------


@lru_cache(maxsize=1)
def _determinant_matrix():
    """The 8x8 matrix of the two-segment clamped-free beam, built symbolically once.

    Unknowns: (A, B, C, D) of phi_i = A cos(b_i s) + B sin(b_i s) + C cosh(b_i s) + D sinh(b_i s)
    on each segment (local coordinate s from the segment's left end). Rows: clamp (phi, phi'),
    continuity at the step (phi, phi', EI phi'', EI phi'''), free end (phi'', phi''').
    Rows are divided by powers of b1 so the entries stay O(1). Returns a numpy function
    M(b1, b2, L1, L2, EI2/EI1).
    """
    import sympy as sp

    b1, b2, L1, L2, ei_ratio = sp.symbols("b1 b2 L1 L2 ei_ratio", positive=True)
    s = sp.symbols("s")

    def basis(b):
        return [sp.cos(b * s), sp.sin(b * s), sp.cosh(b * s), sp.sinh(b * s)]

    f1, f2 = basis(b1), basis(b2)

    def d(fs, n, at, b):
        return [sp.diff(f, s, n).subs(s, at) / b**n for f in fs]

    zero4 = [0, 0, 0, 0]
    # continuity rows scaled by b1^n on the left, the right side by b1^n too:
    # phi2^(n)(0) / b1^n = (b2/b1)^n * [phi2^(n)(0)/b2^n]
    q = b2 / b1
    rows = [
        d(f1, 0, 0, b1) + zero4,
        d(f1, 1, 0, b1) + zero4,
        d(f1, 0, L1, b1) + [-x for x in d(f2, 0, 0, b2)],
        d(f1, 1, L1, b1) + [-q * x for x in d(f2, 1, 0, b2)],
        d(f1, 2, L1, b1) + [-ei_ratio * q**2 * x for x in d(f2, 2, 0, b2)],
        d(f1, 3, L1, b1) + [-ei_ratio * q**3 * x for x in d(f2, 3, 0, b2)],
        zero4 + d(f2, 2, L2, b2),
        zero4 + d(f2, 3, L2, b2),
    ]
    matrix = sp.Matrix(rows)
    return sp.lambdify((b1, b2, L1, L2, ei_ratio), matrix, "numpy")


@dataclass(frozen=True)
class SteppedBeam:
    """Two-segment clamped-free beam: (EI, m, length) of the root and tip segments."""

    ei1: float
    m1: float
    L1: float
    ei2: float
    m2: float
    L2: float

    def wavenumbers(self, omega):
        return ((self.m1 * omega**2 / self.ei1) ** 0.25, (self.m2 * omega**2 / self.ei2) ** 0.25)

    def matrix(self, omega: float) -> np.ndarray:
        b1, b2 = self.wavenumbers(omega)
        return np.array(_determinant_matrix()(b1, b2, self.L1, self.L2, self.ei2 / self.ei1),
                        dtype=float)

    def det(self, omega: float) -> float:
        return float(np.linalg.det(self.matrix(omega)))

    def natural_frequency(self) -> float:
        """First root omega_n [rad/s] of the characteristic determinant."""
        L = self.L1 + self.L2
        guesses = [UNIFORM_ROOT**2 * math.sqrt(ei / (m * L**4))
                   for ei, m in ((self.ei1, self.m1), (self.ei2, self.m2))]
        grid = np.geomspace(0.2 * min(guesses), 3.0 * max(guesses), 400)
        vals = np.array([self.det(w) for w in grid])
        idx = np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))
        if idx.size == 0:
            raise RuntimeError("no root of the characteristic determinant found")
        i = idx[0]
        return brentq(self.det, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-15)


def stepped_beam(h: Harvester) -> SteppedBeam:
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    return SteppedBeam(ei1, m1, h.piezo.length, ei2, m2, h.substrate.length - h.piezo.length)


def natural_frequency(h: Harvester) -> float:
    """First bending natural frequency omega_n [rad/s] from the characteristic determinant."""
    return stepped_beam(h).natural_frequency()


@dataclass(frozen=True)
class ModeShape:
    """phi on the two segments (normalised phi(L) = 1), with derivatives."""

    h: Harvester
    omega: float
    coeffs: np.ndarray  # 8 coefficients (segment 1, segment 2)

    def _eval(self, x, n):
        x = np.atleast_1d(np.asarray(x, dtype=float))
        beam = stepped_beam(self.h)
        b1, b2 = beam.wavenumbers(self.omega)
        L1 = beam.L1
        out = np.empty_like(x)
        for seg, (b, s, c) in enumerate(((b1, x, self.coeffs[:4]), (b2, x - L1,
                                                                     self.coeffs[4:]))):
            z = b * s
            funcs = [
                (np.cos(z), np.sin(z), np.cosh(z), np.sinh(z)),
                (-np.sin(z), np.cos(z), np.sinh(z), np.cosh(z)),
                (-np.cos(z), -np.sin(z), np.cosh(z), np.sinh(z)),
                (np.sin(z), -np.cos(z), np.sinh(z), np.cosh(z)),
            ][n]
            val = b**n * sum(ci * fi for ci, fi in zip(c, funcs, strict=True))
            mask = x <= L1 if seg == 0 else x > L1
            out[mask] = val[mask]
        return out

    def __call__(self, x):
        return self._eval(x, 0)

    def derivative(self, x, n=1):
        return self._eval(x, n)


def mode_shape(h: Harvester, omega: float | None = None) -> ModeShape:
    omega = natural_frequency(h) if omega is None else omega
    # the null vector of the matrix (right singular vector of the smallest singular value)
    _, _, vh = np.linalg.svd(stepped_beam(h).matrix(omega))
    coeffs = vh[-1]
    shape = ModeShape(h, omega, coeffs)
    tip = shape(h.substrate.length)[0]
    return ModeShape(h, omega, coeffs / tip)


@dataclass(frozen=True)
class ModalModel:
    """Single-mode model of eqs. (1)-(2), SI units, referred to the tip deflection."""

    harvester: str
    natural_frequency_hz: float
    omega_n: float  # rad/s
    modal_mass_kg: float
    modal_stiffness_n_per_m: float
    stiffness_from_curvature_n_per_m: float  # int EI phi''^2: equals the above (check)
    capacitance_f: float
    coupling_n_per_v: float  # theta of eq. (A5), C/m = N/V

    def as_dict(self):
        return asdict(self)


def modal_model(h: Harvester, n_quad: int = 4001) -> ModalModel:
    omega = natural_frequency(h)
    phi = mode_shape(h, omega)
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    L, Lp = h.substrate.length, h.piezo.length
    x1 = np.linspace(0.0, Lp, n_quad)
    x2 = np.linspace(Lp, L, n_quad)[1:]
    x2 = np.concatenate([[Lp * (1 + 1e-15)], x2])

    def integ(x, y):
        return float(np.trapezoid(y, x))

    mass = m1 * integ(x1, phi(x1) ** 2) + m2 * integ(x2, phi(x2) ** 2)
    curv = (ei1 * integ(x1, phi.derivative(x1, 2) ** 2)
            + ei2 * integ(x2, phi.derivative(x2, 2) ** 2))
    p, s = h.piezo, h.substrate
    cp = h.eps33 * p.width * p.length / (2.0 * p.thickness)
    theta = float(h.e31 * p.width * 0.5 * (p.thickness + s.thickness) * abs(
        phi.derivative(Lp, 1)[0]))
    return ModalModel(h.name, omega / (2 * math.pi), omega, mass, omega**2 * mass, curv, cp,
                      theta)


def hermite_fe_frequency(h: Harvester, n_elements: int = 80) -> float:
    """Independent cross-check: first natural frequency [rad/s] by Hermite cubic beam FE."""
    L, Lp = h.substrate.length, h.piezo.length
    n1 = max(2, round(n_elements * Lp / L))
    nodes = np.concatenate([np.linspace(0.0, Lp, n1 + 1), np.linspace(Lp, L,
                                                                        n_elements - n1 + 1)[1:]])
    ndof = 2 * len(nodes)
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    for e in range(len(nodes) - 1):
        le = nodes[e + 1] - nodes[e]
        mid = 0.5 * (nodes[e] + nodes[e + 1])
        ei, m = h.covered if mid < Lp else h.bare
        k = ei / le**3 * np.array([[12, 6 * le, -12, 6 * le],
                                   [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                                   [-12, -6 * le, 12, -6 * le],
                                   [6 * le, 2 * le**2, -6 * le, 4 * le**2]])
        mm = m * le / 420 * np.array([[156, 22 * le, 54, -13 * le],
                                      [22 * le, 4 * le**2, 13 * le, -3 * le**2],
                                      [54, 13 * le, 156, -22 * le],
                                      [-13 * le, -3 * le**2, -22 * le, 4 * le**2]])
        idx = slice(2 * e, 2 * e + 4)
        K[idx, idx] += k
        M[idx, idx] += mm
    from scipy.linalg import eigh

    free = slice(2, ndof)  # clamp: w = w' = 0 at the root
    vals = eigh(K[free, free], M[free, free], eigvals_only=True, subset_by_index=(0, 0))
    return math.sqrt(vals[0])


# --- dimensionless groups ----------------------------------------------------------------


@dataclass(frozen=True)
class Scales:
    """SI scales of the dimensionless model: t~ = T t, w~ = W x, V~ = V y."""

    T: float  # s
    W: float  # m
    V: float  # V
    load_ohm: float
    modal: ModalModel

    def time(self, t):
        return np.asarray(t) * self.T

    def displacement(self, x):
        return np.asarray(x) * self.W

    def voltage(self, y):
        return np.asarray(y) * self.V

    def power(self, y):
        """Load power V~^2 / R_load [W]."""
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
    """The load resistance [ohm] that gives the dimensionless rho = 1/(R C_p omega_n)."""
    mm = modal_model(h)
    return 1.0 / (rho * mm.capacitance_f * mm.omega_n)


# --- the bridge used by the CLI and the workflow -----------------------------------------

# Not in the paper's tables: the damping ratio follows from the paper's eta (= 2 zeta), the
# load from its rho, and the length scale W is a choice (with gamma = 0 it only sets units:
# W = 0.1 mm makes the baseline overlap w_d = 3 a 0.3 mm overlap and R = 300 a 30 mm radius).
DEFAULT_LENGTH_SCALE = 1e-4


def si_model(table: str, base: Parameters, load_ohm: float | None = None,
             length_scale: float = DEFAULT_LENGTH_SCALE, factor_two: bool = False):
    """(Parameters, Scales) for a tabulated harvester with the plectrum of ``base``.

    eta, kappa, R, omega, w_d, phi0, gamma come from ``base`` (dimensionless); rho and theta_e
    from the table and the load. ``load_ohm=None`` picks the load that gives base.rho."""
    h = harvester(table)
    load = load_for_rho(h, base.rho) if load_ohm is None else float(load_ohm)
    params, scales = dimensionless(h, load, base.eta / 2.0, length_scale, base.kappa, base.R,
                                   base.omega, base.w_d, base.phi0, factor_two=factor_two)
    return params.replace(gamma=base.gamma), scales


def single_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The CLI's single-pluck keys in SI units (s, N s, mm, m/s, N, V, uJ)."""
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "separation_time_s": summary["separation_time"] * scales.T,
        "contact_end": summary["contact_end"],
        "impulse_n_s": summary["impulse"] * K * scales.W * scales.T,
        "release_displacement_mm": summary["release_displacement"] * scales.W * 1e3,
        "release_velocity_m_per_s": summary["release_velocity"] * scales.W / scales.T,
        "max_contact_force_n": summary["max_contact_force"] * K * scales.W,
        "rms_voltage_v": summary["rms_voltage"] * scales.V,
        "rms_window_s": [w * scales.T for w in summary["rms_window"]],
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "load_ohm": scales.load_ohm,
    }


def periodic_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "plucked_passes": summary["plucked_passes"],
        "impulses_n_s": [i * K * scales.W * scales.T for i in summary["impulses"]],
        "rms_voltage_v": summary["rms_voltage"] * scales.V,
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "passes": summary["passes"],
        "load_ohm": scales.load_ohm,
        # former names, kept for one release (docs/cli.md)
        "plucked_revolutions": summary["plucked_passes"],
        "revolutions": summary["passes"],
    }


def parameter_report(table: str, base: Parameters, load_ohm: float | None = None,
                     length_scale: float = DEFAULT_LENGTH_SCALE) -> dict:
    """Dimensional and dimensionless parameters of a tabulated harvester (``plectrum params``)."""
    h = harvester(table)
    params, scales = si_model(table, base, load_ohm, length_scale)
    mm = scales.modal
    fe = hermite_fe_frequency(h)
    return {
        "table": h.name,
        "source": h.source,
        **{k: v for k, v in mm.as_dict().items() if k != "harvester"},
        "natural_frequency_fe_hz": fe / (2 * math.pi),
        "fe_relative_difference": fe / mm.omega_n - 1.0,
        "e31_c_per_m2": h.e31,
        "load_ohm": scales.load_ohm,
        "eta": params.eta,
        "rho": params.rho,
        "theta_e": params.theta_e,
        "theta_e_with_factor_two": 2.0 * params.theta_e,
        "kappa": params.kappa,
        "contact_stiffness_n_per_m": params.kappa * mm.modal_stiffness_n_per_m,
        "time_scale_s": scales.T,
        "length_scale_m": scales.W,
        "voltage_scale_v": scales.V,
        "plectrum_radius_m": params.R * scales.W,
        "overlap_m": params.w_d * scales.W,
    }
