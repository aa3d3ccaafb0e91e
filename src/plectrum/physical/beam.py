"""The stepped beam's bending modes and the single-mode model of Appendix A.

Covered and bare segments make a two-segment clamped-free Euler-Bernoulli beam: the 8x8
characteristic determinant (built with sympy, solved numerically) gives omega_n and the
mode shape phi, normalised to phi(L) = 1 so the modal coordinate is the tip deflection.
Modal mass M = int m phi^2, stiffness K = omega_n^2 M = int EI phi''^2; C_p and theta of eq.
(A5); a Hermite finite-element model as an independent check; the clamp strain per unit tip
deflection.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from ..parameters import ParameterError
from .harvester import Harvester

__all__ = ["BeamModes", "MAX_SHEAR_CORRECTION", "ModalModel", "ModeShape", "SHEAR_FACTOR",
           "SteppedBeam", "UNIFORM_ROOT", "beam_modes", "clamp_strain_per_tip",
           "hermite_fe_frequencies", "hermite_fe_frequency", "max_modes", "modal_model",
           "mode_shape", "natural_frequencies", "natural_frequency", "shear_correction",
           "stepped_beam"]

UNIFORM_ROOT = 1.8751040687119611  # beta L of a uniform clamped-free beam, first mode


# --- the characteristic determinant -------------------------------------------------------


@lru_cache(maxsize=1)
def _determinant_matrix():
    """The 8x8 matrix of the two-segment clamped-free beam, built symbolically once.

    Unknowns: (A, B, C, D) of phi_i = A cos(b_i s) + B sin(b_i s) + C cosh(b_i s) + D sinh(b_i s)
    on each segment (local coordinate s from the segment's left end). Rows: clamp (phi, phi'),
    continuity at the step (phi, phi', EI phi'', EI phi'''), free end (phi'', phi''').
    Rows are divided by powers of b1 so the entries stay O(1). A point mass M_t at the free
    end enters its shear condition, EI phi''' + M_t omega^2 phi = 0, as mt = M_t / m_2 (a
    length): phi'''/b2^3 + mt b2 phi = 0. Returns a numpy function M(b1, b2, L1, L2, EI2/EI1,
    mt).
    """
    import sympy as sp

    b1, b2, L1, L2, ei_ratio = sp.symbols("b1 b2 L1 L2 ei_ratio", positive=True)
    mt = sp.symbols("mt", nonnegative=True)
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
        zero4 + [a + mt * b2 * c for a, c in zip(d(f2, 3, L2, b2), d(f2, 0, L2, b2),
                                                 strict=True)],
    ]
    matrix = sp.Matrix(rows)
    return sp.lambdify((b1, b2, L1, L2, ei_ratio, mt), matrix, "numpy")


@dataclass(frozen=True)
class SteppedBeam:
    """Two-segment clamped-free beam: (EI, m, length) of the root and tip segments.

    Attributes
    ----------
    ei1, ei2 : float
        Bending stiffness EI of the root (covered) and tip (bare) segment [N m^2].
    m1, m2 : float
        Mass per length of each [kg/m].
    L1, L2 : float
        Length of each [m].
    tip_mass : float, default 0
        A point mass at the free end [kg].
    """

    ei1: float
    m1: float
    L1: float
    ei2: float
    m2: float
    L2: float
    tip_mass: float = 0.0

    def wavenumbers(self, omega):
        """(b1, b2) = (m_i omega^2 / EI_i)^(1/4) of the two segments at ``omega`` [rad/s],
        in [1/m]."""
        return ((self.m1 * omega**2 / self.ei1) ** 0.25, (self.m2 * omega**2 / self.ei2) ** 0.25)

    def matrix(self, omega: float) -> np.ndarray:
        """The 8x8 characteristic matrix at ``omega`` [rad/s] (rows scaled to O(1))."""
        b1, b2 = self.wavenumbers(omega)
        return np.array(_determinant_matrix()(b1, b2, self.L1, self.L2, self.ei2 / self.ei1,
                                              self.tip_mass / self.m2), dtype=float)

    def det(self, omega: float) -> float:
        """Its determinant at ``omega`` [rad/s]: zero at a natural frequency."""
        return float(np.linalg.det(self.matrix(omega)))

    def _guesses(self, root: float) -> list[float]:
        """omega of a uniform beam of either segment's section at beta L = root [rad/s]."""
        L = self.L1 + self.L2
        return [root**2 * math.sqrt(ei / (m * L**4))
                for ei, m in ((self.ei1, self.m1), (self.ei2, self.m2))]

    def _roots(self, grid, n) -> list[float]:
        vals = np.array([self.det(w) for w in grid])
        idx = np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))
        return [brentq(self.det, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-15)
                for i in idx[:n]]

    def natural_frequency(self) -> float:
        """First root omega_n [rad/s] of the characteristic determinant."""
        guesses = self._guesses(UNIFORM_ROOT)
        roots = self._roots(np.geomspace(0.2 * min(guesses), 3.0 * max(guesses), 400), 1)
        if not roots:
            raise RuntimeError("no root of the characteristic determinant found")
        return roots[0]

    def natural_frequencies(self, n: int) -> np.ndarray:
        """The first ``n`` roots of the characteristic determinant [rad/s], the first equal to
        `natural_frequency`. The scan runs 200 points per mode (geometric) up to 3 times the
        n-th uniform-beam estimate of either section (beta L = (2k - 1) pi / 2 beyond the
        first), far finer than the spacing of consecutive roots."""
        first = self.natural_frequency()
        if n == 1:
            return np.array([first])
        top = max(self._guesses((2 * n - 1) * math.pi / 2))
        grid = np.geomspace(first * 1.01, 3.0 * top, 200 * n)  # past the first root
        roots = [first, *self._roots(grid, n - 1)]
        if len(roots) < n:
            raise RuntimeError(f"found {len(roots)} roots of the characteristic determinant, "
                               f"not {n}")
        return np.array(roots)


def stepped_beam(h: Harvester) -> SteppedBeam:
    """The harvester as a two-segment beam: the covered root over the piezo length, the bare
    substrate beyond.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].

    Returns
    -------
    SteppedBeam
        Its segments [ND], fields in SI.
    """
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    return SteppedBeam(ei1, m1, h.piezo.length, ei2, m2, h.substrate.length - h.piezo.length,
                       h.tip_mass)


@lru_cache(maxsize=64)  # a determinant root search (~0.4 s); Harvester is frozen, hashable
def natural_frequency(h: Harvester) -> float:
    """First bending natural frequency omega_n [rad/s] from the characteristic determinant.

    Cached per harvester (a root search of ~0.4 s).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].

    Returns
    -------
    float
        omega_n [rad/s].

    Raises
    ------
    RuntimeError
        No sign change of the determinant in its scan (from 0.2 times the smaller to 3
        times the larger estimate of a uniform beam of either segment's section).
    """
    return stepped_beam(h).natural_frequency()


@dataclass(frozen=True)
class ModeShape:
    """phi on the two segments (normalised phi(L) = 1), with derivatives.

    On segment i, phi = A cos(b_i s) + B sin(b_i s) + C cosh(b_i s) + D sinh(b_i s), s from
    the segment's left end. Call it at x [m] from the clamp for phi [ND];
    ``derivative(x, n)`` (n = 0 … 3) gives the n-th derivative [1/m^n].

    Attributes
    ----------
    h : Harvester
        The harvester [ND].
    omega : float
        The mode's natural frequency [rad/s].
    coeffs : numpy.ndarray
        The 8 coefficients (A, B, C, D) of segment 1, then segment 2 [ND] (`mode_shape`
        scales them so that phi(L) = 1).
    """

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
    """The mode shape at ``omega``: the null vector of the characteristic matrix (its
    smallest singular value's), normalised to phi(L) = 1 at the tip.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    omega : float, optional
        The frequency [rad/s]; default `natural_frequency` (the first mode).

    Returns
    -------
    ModeShape
        phi(x) [ND] of x [m], with its derivatives.
    """
    omega = natural_frequency(h) if omega is None else omega
    # the null vector of the matrix (right singular vector of the smallest singular value)
    _, _, vh = np.linalg.svd(stepped_beam(h).matrix(omega))
    coeffs = vh[-1]
    shape = ModeShape(h, omega, coeffs)
    tip = shape(h.substrate.length)[0]
    return ModeShape(h, omega, coeffs / tip)


@dataclass(frozen=True)
class ModalModel:
    """Single-mode model of eqs. (1)-(2), SI units, referred to the tip deflection.

    Attributes
    ----------
    harvester : str
        The harvester's name [ND].
    natural_frequency_hz : float
        f_n = omega_n / (2 pi) [Hz].
    omega_n : float
        First natural frequency [rad/s].
    modal_mass_kg : float
        M = int m phi^2 [kg].
    modal_stiffness_n_per_m : float
        K = omega_n^2 M [N/m].
    stiffness_from_curvature_n_per_m : float
        int EI phi''^2 [N/m], a check: equals K up to quadrature error.
    capacitance_f : float
        C_p = eps33 b L_p / (2 h_p) of the series-connected layers [F].
    coupling_n_per_v : float
        theta of eq. (A5) [N/V] (= C/m).
    """

    harvester: str
    natural_frequency_hz: float
    omega_n: float  # rad/s
    modal_mass_kg: float
    modal_stiffness_n_per_m: float
    stiffness_from_curvature_n_per_m: float  # int EI phi''^2: equals the above (check)
    capacitance_f: float
    coupling_n_per_v: float  # theta of eq. (A5), C/m = N/V

    def as_dict(self):
        """The fields as a dict, each in the unit its name states."""
        return asdict(self)


@lru_cache(maxsize=64)  # ~0.8 s per harvester; every SI conversion asks for it again
def modal_model(h: Harvester, n_quad: int = 4001) -> ModalModel:
    """The single-mode model of a harvester: omega_n, the mode shape, and the modal mass,
    stiffness, capacitance and coupling of Appendix A (see the module docstring).

    Cached per (harvester, n_quad).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n_quad : int, default 4001
        Trapezoid points per segment of the modal integrals [ND].

    Returns
    -------
    ModalModel
        The model [ND], fields in SI (kg, N/m, F, N/V, rad/s, Hz).
    """
    omega = natural_frequency(h)
    phi = mode_shape(h, omega)
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    L, Lp = h.substrate.length, h.piezo.length
    x1 = np.linspace(0.0, Lp, n_quad)
    x2 = np.linspace(Lp, L, n_quad)[1:]
    x2 = np.concatenate([[Lp * (1 + 1e-15)], x2])

    def integ(x, y):
        return float(np.trapezoid(y, x))

    # the tip mass moves with phi(L) = 1 (stepped_beam's frequency equation has it too)
    mass = m1 * integ(x1, phi(x1) ** 2) + m2 * integ(x2, phi(x2) ** 2) + h.tip_mass
    curv = (ei1 * integ(x1, phi.derivative(x1, 2) ** 2)
            + ei2 * integ(x2, phi.derivative(x2, 2) ** 2))
    p, s = h.piezo, h.substrate
    cp = h.eps33 * p.width * p.length / (2.0 * p.thickness)
    theta = float(h.e31 * p.width * 0.5 * (p.thickness + s.thickness) * abs(
        phi.derivative(Lp, 1)[0]))
    return ModalModel(h.name, omega / (2 * math.pi), omega, mass, omega**2 * mass, curv, cp,
                      theta)


@lru_cache(maxsize=64)
def _frequencies(h: Harvester, n: int) -> tuple[float, ...]:
    return tuple(float(w) for w in stepped_beam(h).natural_frequencies(n))


def natural_frequencies(h: Harvester, n: int) -> np.ndarray:
    """The first ``n`` bending natural frequencies [Hz] of the stepped beam (with the
    harvester's tip mass), the first equal to ``natural_frequency(h) / (2 pi)``.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n : int
        The number of modes [ND] (>= 1).

    Returns
    -------
    numpy.ndarray
        f_1 < f_2 < ... < f_n [Hz].

    Raises
    ------
    ParameterError
        ``n`` not a whole number >= 1.
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ParameterError("n", n, "must be a whole number >= 1")
    omegas = _frequencies(h, int(n))
    first = natural_frequency(h)
    return np.array([first, *omegas[1:]]) / (2.0 * math.pi)


# Euler-Bernoulli leaves out shear and rotary inertia; Timoshenko's first correction lowers a
# mode's frequency by about (1 + E/(k G)) (beta r)^2 / 2, r = h/sqrt(12) the radius of
# gyration, E/(kG) = 2 (1 + nu)/k ~ 3.1 (nu = 0.3, k = 5/6): ~0.17 (beta h)^2 with h the
# covered section's thickness. A mode is resolved while that is <= 2 %.
MAX_SHEAR_CORRECTION = 0.02
SHEAR_FACTOR = 0.5 * (1.0 + 2.0 * 1.3 / (5.0 / 6.0)) / 12.0  # (1 + E/kG) / 24 ~ 0.171


def shear_correction(h: Harvester, omega: float) -> float:
    """Timoshenko's relative frequency correction of a mode at ``omega`` [rad/s] on the
    covered section (the thicker one): SHEAR_FACTOR (beta h)^2, beta = (m omega^2/EI)^(1/4).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    omega : float
        The mode's frequency [rad/s].

    Returns
    -------
    float
        The estimated relative error of the Euler-Bernoulli frequency [ND].
    """
    ei, m = h.covered
    thick = h.substrate.thickness + 2.0 * h.piezo.thickness
    beta = (m * omega**2 / ei) ** 0.25
    return SHEAR_FACTOR * (beta * thick) ** 2


def max_modes(h: Harvester, limit: int = 16) -> int:
    """The most modes the Euler-Bernoulli beam resolves for this harvester: those whose
    `shear_correction` is at most MAX_SHEAR_CORRECTION (2 %), at least 1 and at most
    ``limit``.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    limit : int, default 16
        The most modes asked about [ND].

    Returns
    -------
    int
        The number of resolved modes [ND].
    """
    omegas = _frequencies(h, limit)
    good = [shear_correction(h, w) <= MAX_SHEAR_CORRECTION for w in omegas]
    return max(1, good.index(False) if False in good else limit)


@dataclass(frozen=True)
class BeamModes:
    """The first n modes of a stepped beam, mass-normalised: int m phi_i^2 dx + M_t
    phi_i(L)^2 = 1 kg, so q_i (with x(s, t) = sum phi_i(s) q_i(t)) is in m sqrt(kg).

    Attributes
    ----------
    omega : numpy.ndarray
        Natural frequencies [rad/s].
    shapes : tuple of ModeShape
        phi_i(x) [1/sqrt(kg)] of x [m], mass-normalised, phi_i(L) > 0.
    tip : numpy.ndarray
        phi_i(L), the shapes at the plectrum's contact point (the tip) [1/sqrt(kg)].
    clamp_curvature : numpy.ndarray
        phi_i''(0) [1/(m^2 sqrt(kg))].
    electrode_slope : numpy.ndarray
        phi_i'(L_p) - phi_i'(0) = phi_i'(L_p), the slope difference across the electrode
        [1/(m sqrt(kg))]: each mode's coupling is theta_i = e31 b (h_p + h_s)/2 times it.
    coupling : numpy.ndarray
        theta_i [N/(V sqrt(kg))] (series-connected layers, eq. A5 per mode).
    damping_ratio : numpy.ndarray
        zeta_i [ND] (`Harvester.damping_of`).
    """

    omega: np.ndarray
    shapes: tuple
    tip: np.ndarray
    clamp_curvature: np.ndarray
    electrode_slope: np.ndarray
    coupling: np.ndarray
    damping_ratio: np.ndarray


def _mass_integral(h: Harvester, phi: ModeShape, n_quad: int) -> float:
    """int m phi^2 dx + M_t phi(L)^2 by Gauss-Legendre on each segment (exact to round-off
    for these smooth shapes at n_quad = 64: the trapezoid's 4001 points reach 1e-8)."""
    (_, m1), (_, m2) = h.covered, h.bare
    L, Lp = h.substrate.length, h.piezo.length
    nodes, weights = np.polynomial.legendre.leggauss(n_quad)
    total = 0.0
    for m, a, b in ((m1, 0.0, Lp), (m2, Lp, L)):
        if b <= a:
            continue
        x = 0.5 * (b - a) * nodes + 0.5 * (a + b)  # interior points: no segment ambiguity
        total += m * 0.5 * (b - a) * float(np.dot(weights, phi(x) ** 2))
    return total + h.tip_mass * float(phi(L)[0]) ** 2


@lru_cache(maxsize=64)
def beam_modes(h: Harvester, n: int, n_quad: int = 64) -> BeamModes:
    """The first ``n`` modes of the harvester's beam: frequencies, mass-normalised shapes,
    their tip values, clamp curvatures, electrode slopes, couplings and damping.

    Parameters
    ----------
    h : Harvester
        The harvester [ND] (its tip mass included).
    n : int
        The number of modes [ND] (>= 1).
    n_quad : int, default 64
        Gauss-Legendre points per segment of the mass integral [ND].

    Returns
    -------
    BeamModes
        The modes [rad/s, 1/sqrt(kg), N/(V sqrt(kg)), ND].
    """
    omegas = 2.0 * math.pi * natural_frequencies(h, n)
    shapes = []
    for w in omegas:
        phi = mode_shape(h, float(w))  # phi(L) = 1
        scale = 1.0 / math.sqrt(_mass_integral(h, phi, n_quad))
        shapes.append(ModeShape(h, float(w), phi.coeffs * scale))
    L, Lp = h.substrate.length, h.piezo.length
    p, s = h.piezo, h.substrate
    tip = np.array([float(phi(L)[0]) for phi in shapes])
    curv = np.array([float(phi.derivative(0.0, 2)[0]) for phi in shapes])
    slope = np.array([float(phi.derivative(Lp, 1)[0]) for phi in shapes])
    coupling = h.e31 * p.width * 0.5 * (p.thickness + s.thickness) * slope
    return BeamModes(omegas, tuple(shapes), tip, curv, slope, coupling,
                     np.array(h.damping_of(n)))


def hermite_fe_frequencies(h: Harvester, n: int, n_elements: int = 80) -> np.ndarray:
    """Independent cross-check of `natural_frequencies`: the first ``n`` eigenfrequencies
    [rad/s] of Hermite cubic beam finite elements (the tip mass on the last node).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n : int
        The number of modes [ND].
    n_elements : int, default 80
        Elements over the beam [ND], shared between the segments by length.

    Returns
    -------
    numpy.ndarray
        The lowest ``n`` eigenfrequencies of the clamped FE model [rad/s].
    """
    K, M = _fe_matrices(h, n_elements)
    from scipy.linalg import eigh

    free = slice(2, K.shape[0])  # clamp: w = w' = 0 at the root
    vals = eigh(K[free, free], M[free, free], eigvals_only=True, subset_by_index=(0, n - 1))
    return np.sqrt(vals)


def hermite_fe_frequency(h: Harvester, n_elements: int = 80) -> float:
    """Independent cross-check: first natural frequency [rad/s] by Hermite cubic beam FE.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n_elements : int, default 80
        Elements over the beam [ND], shared between the segments by length (at least 2 on
        the covered one).

    Returns
    -------
    float
        The lowest eigenfrequency of the clamped FE model [rad/s].
    """
    return float(hermite_fe_frequencies(h, 1, n_elements)[0])


def _fe_matrices(h: Harvester, n_elements: int):
    """The global stiffness and mass matrices of the Hermite beam FE (2 dofs per node: w,
    w'), the tip mass on the last node's w."""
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
    M[ndof - 2, ndof - 2] += h.tip_mass
    return K, M


def clamp_strain_per_tip(h: Harvester, shape: str = "mode") -> float:
    """Peak surface strain of the piezoelectric layers at the clamp per metre of tip deflection
    [1/m]: the outer surface's distance from the (symmetric) neutral axis, h_s/2 + h_p, times
    the curvature at the clamp per tip deflection.

    ``shape="mode"``: the first mode's curvature |phi''(0)| with phi(L) = 1 (the single-mode
    model's own shape; (beta L)^2 / L^2 = 3.516 / L^2 for a uniform beam). ``shape="static"``:
    the static shape under a tip load, L / (EI_1 int_0^L (L - x)^2 / EI(x) dx) (3 / L^2 for a
    uniform beam, so the strain is 3 h delta / (2 L^2) with h the total thickness).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    shape : {"mode", "static"}
        The deflected shape [ND].

    Returns
    -------
    float
        Clamp strain per tip deflection [1/m].

    Raises
    ------
    ParameterError
        Any other ``shape``.
    """
    c = 0.5 * h.substrate.thickness + h.piezo.thickness
    if shape == "mode":
        return c * abs(float(mode_shape(h).derivative(0.0, 2)[0]))
    if shape == "static":
        (ei1, _), (ei2, _) = h.covered, h.bare
        L, Lp = h.substrate.length, h.piezo.length
        compliance = (L**3 - (L - Lp) ** 3) / (3.0 * ei1) + (L - Lp) ** 3 / (3.0 * ei2)
        return c * (L / ei1) / compliance
    raise ParameterError("shape", shape, "must be 'mode' or 'static'")
