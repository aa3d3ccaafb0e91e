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

__all__ = ["ModalModel", "ModeShape", "SteppedBeam", "UNIFORM_ROOT", "clamp_strain_per_tip",
           "hermite_fe_frequency", "modal_model", "mode_shape", "natural_frequency",
           "stepped_beam"]

UNIFORM_ROOT = 1.8751040687119611  # beta L of a uniform clamped-free beam, first mode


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
    """Two-segment clamped-free beam: (EI, m, length) of the root and tip segments.

    Attributes
    ----------
    ei1, ei2 : float
        Bending stiffness EI of the root (covered) and tip (bare) segment [N m^2].
    m1, m2 : float
        Mass per length of each [kg/m].
    L1, L2 : float
        Length of each [m].
    """

    ei1: float
    m1: float
    L1: float
    ei2: float
    m2: float
    L2: float

    def wavenumbers(self, omega):
        """(b1, b2) = (m_i omega^2 / EI_i)^(1/4) of the two segments at ``omega`` [rad/s],
        in [1/m]."""
        return ((self.m1 * omega**2 / self.ei1) ** 0.25, (self.m2 * omega**2 / self.ei2) ** 0.25)

    def matrix(self, omega: float) -> np.ndarray:
        """The 8x8 characteristic matrix at ``omega`` [rad/s] (rows scaled to O(1))."""
        b1, b2 = self.wavenumbers(omega)
        return np.array(_determinant_matrix()(b1, b2, self.L1, self.L2, self.ei2 / self.ei1),
                        dtype=float)

    def det(self, omega: float) -> float:
        """Its determinant at ``omega`` [rad/s]: zero at a natural frequency."""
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
    return SteppedBeam(ei1, m1, h.piezo.length, ei2, m2, h.substrate.length - h.piezo.length)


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
