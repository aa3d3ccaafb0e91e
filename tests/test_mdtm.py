"""The paper's method: DTM recurrences, robust Laplace-Pade closed forms, multistage DTM."""

import math

import numpy as np
import pytest
import sympy as sp
from oracle import exact_linear_pluck, linear_contact_matrix, linear_free_matrix

import plectrum
from plectrum.kernels import pade, taylor

T_EVAL = np.linspace(0.0, 500.0, 5001)


def _oracle(p):
    return {k: getattr(p, k) for k in ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho",
                                       "theta_e")}


@pytest.mark.parametrize("in_contact", [True, False])
def test_dtm_series_equals_exact_taylor_coefficients(in_contact):
    """gamma = 0: X(k) = [A^k z0]_x / k! exactly (sympy, rational arithmetic), k = 0..14."""
    q = {"eta": sp.Rational(146, 10000), "kappa": sp.Rational(31623, 100), "R": 300,
         "omega": sp.Rational(8, 100), "rho": sp.Rational(478, 100), "theta_e":
         sp.Rational(35, 1000)}
    z0 = sp.Matrix([sp.Rational(1, 3), sp.Rational(-2, 7), sp.Rational(1, 11), 0, 1])
    kap = q["kappa"] if in_contact else 0
    A = sp.Matrix([[0, 1, 0, 0, 0], [-1 - kap, -q["eta"], 1, kap * q["R"], 0],
                   [0, -q["theta_e"], -q["rho"], 0, 0], [0, 0, 0, 0, q["omega"]],
                   [0, 0, 0, -q["omega"], 0]])
    n = 14
    exact_x, exact_y, z = [], [], z0
    for k in range(n + 1):
        exact_x.append(float(z[0] / sp.factorial(k)))
        exact_y.append(float(z[2] / sp.factorial(k)))
        z = A * z
    p = plectrum.baseline(omega=0.08).kernel_array()
    X, Y = np.zeros(n + 3), np.zeros(n + 3)
    taylor.dtm_series(0.0, 1 / 3, -2 / 7, 1 / 11, 1.0, n, in_contact, p, X, Y)
    np.testing.assert_allclose(X[: n + 1], exact_x, rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(Y[: n + 1], exact_y, rtol=1e-11, atol=1e-300)


def test_cubic_term_by_cauchy_products():
    """gamma != 0, release, h = 1: X(2) and X(3) from the ODE by hand."""
    base = plectrum.baseline(gamma=0.3)
    p = base.kernel_array()
    X, Y = np.zeros(8), np.zeros(8)
    x0, v0, y0 = 0.7, -0.4, 0.2
    taylor.dtm_series(0.0, x0, v0, y0, 1.0, 5, False, p, X, Y)
    a0 = -base.eta * v0 - x0 - base.gamma * x0**3 + y0  # x''(0)
    ydot = -base.rho * y0 - base.theta_e * v0
    jerk = -base.eta * a0 - v0 - 3 * base.gamma * x0**2 * v0 + ydot  # x'''(0)
    assert X[2] == pytest.approx(a0 / 2, rel=1e-14)
    assert X[3] == pytest.approx(jerk / 6, rel=1e-14)


def test_robust_pade_reduces_degree_and_finds_double_pole():
    # t e^{-2t} + 0.5 e^{-t}: poles -2 (double) and -1; ask for M = 6
    n = 20
    coeffs = np.array([(k * (-2.0) ** (k - 1) if k else 0.0) / math.factorial(k)
                       + 0.5 * (-1.0) ** k / math.factorial(k) for k in range(n)])
    cf = pade.closed_form_from_series(coeffs, 1.0, 0.0, M=6)
    assert cf.degree[1] == 3
    assert sorted(np.round(cf.poles.real, 6)) == [-2.0, -2.0, -1.0]
    t = np.linspace(0, 20, 101)
    # A double pole is ill-conditioned: a perturbation e of the Pade's linear system moves it
    # by ~sqrt(e). With OpenBLAS's SkylakeX kernels the poles come out as -2.0 to 1e-11 and
    # the function to 7.8e-11; with its Haswell, Sandybridge, Nehalem or Prescott kernels (and
    # on an AMD EPYC) as -1.99999994 (sqrt(u) = 1.5e-8 relative) and 1.56e-8. 1e-7: 6x that.
    np.testing.assert_allclose(cf(t), t * np.exp(-2 * t) + 0.5 * np.exp(-t), atol=1e-7)


@pytest.mark.parametrize("speed", [15.0, 24.0, 40.0])
def test_mdtm_linear_has_the_physical_poles_and_is_exact(speed):
    base = plectrum.baseline()
    res = plectrum.single_pluck(base, speed=speed, t_end=500.0, n_samples=len(T_EVAL),
                                method="mdtm")
    cf = res.trajectory.closed_forms
    o = _oracle(res.params)
    expected = np.linalg.eigvals(linear_contact_matrix(o))
    got = cf["contact_x"].poles
    assert len(got) == 5
    for lam in expected:
        assert np.min(np.abs(got - lam)) <= 1e-8 * abs(lam)
    for lam in np.linalg.eigvals(linear_free_matrix(o)):
        assert np.min(np.abs(cf["release_x"].poles - lam)) <= 1e-8 * abs(lam)
    # the printed poles of the issue: -0.008 +- 17.81i, -4.78, +-omega i
    assert np.any(np.abs(got - complex(-0.0075, 17.8119)) < 1e-3)

    t_s, ending, release, x = exact_linear_pluck(o, base.w_d, T_EVAL)
    assert res.contact_end == ending
    in_contact = T_EVAL <= t_s
    np.testing.assert_allclose(res.series["x"][in_contact], x[in_contact], atol=1e-10)
    np.testing.assert_allclose(res.series["x"], x, atol=1e-9)
    rk = plectrum.single_pluck(base, speed=speed, t_end=10.0, rtol=1e-13, atol=1e-15)
    assert abs(res.separation_time - rk.separation_time) <= 1e-10
    assert res.impulse == pytest.approx(rk.impulse, rel=1e-9)


def test_oversized_pade_order_has_no_growing_mode():
    base = plectrum.baseline()
    res = plectrum.single_pluck(base, speed=24.0, t_end=500.0, n_samples=len(T_EVAL),
                                method="mdtm", M=8)
    cf = res.trajectory.closed_forms
    assert np.all(cf["release_x"].poles.real < 0.0)
    _, _, _, x = exact_linear_pluck(_oracle(res.params), base.w_d, T_EVAL)
    np.testing.assert_allclose(res.series["x"], x, atol=1e-8)


def test_taylor_matches_rk_for_fig2_case():
    """gamma = 0.01, w_d = 0.6, v_p = 30: multistage DTM within 1e-9 of RK over 500."""
    base = plectrum.baseline(w_d=0.6, gamma=0.01)
    ref = plectrum.single_pluck(base, speed=30.0, t_end=500.0, rtol=1e-13, atol=1e-15)
    tay = plectrum.single_pluck(base, speed=30.0, t_end=500.0, method="taylor", rtol=1e-15,
                                atol=1e-15)
    np.testing.assert_allclose(tay.series["x"], ref.series["x"], atol=1e-9)
    assert tay.separation_time == pytest.approx(ref.separation_time, abs=1e-12)
    mdtm = plectrum.single_pluck(base, speed=30.0, t_end=500.0, method="mdtm")
    err = np.max(np.abs(mdtm.series["x"] - ref.series["x"]))
    assert np.isfinite(err)  # the single-stage closed form stays finite ...
    assert err > 1e-3  # ... but is far off for gamma != 0: reported, not hidden


def test_mdtm_closed_form_never_overflows():
    base = plectrum.baseline(gamma=0.05)
    res = plectrum.single_pluck(base, speed=30.0, t_end=2000.0, method="mdtm", M=10)
    assert np.all(np.isfinite(res.series[["x", "v", "y", "harvested_energy"]].to_numpy()))


def test_error_study_table_and_horizon():
    from plectrum.replication.accuracy import error_study, usable_horizon

    study = error_study(plectrum.baseline(w_d=0.6), 30.0, t_end=50.0, n_samples=51,
                        gammas=(0.0, 0.01), pade_orders=(5,))
    assert list(study.columns) == ["gamma", "method", "M", "N", "t", "x_ref", "error"]
    h = usable_horizon(study).set_index(["gamma", "method"])
    assert h.loc[(0.0, "mdtm"), "max_error"] < 1e-9
    assert h.loc[(0.01, "taylor"), "max_error"] < 1e-9
    # single-stage Laplace-Pade loses the release phase for gamma = 0.01 within 50 time units
    assert h.loc[(0.01, "mdtm"), "horizon"] < 50.0


@pytest.mark.parametrize("speed", [1.0, 3.0])
def test_mdtm_slow_plucking_keeps_the_forcing_poles(speed):
    """omega = speed/R is tiny: the +-i omega poles come out of the Pade with |Re p| ~ 1e-9
    and must be put on the axis, not dropped as growing (the voltage went wrong when they
    were)."""
    base = plectrum.baseline()
    res = plectrum.single_pluck(base, speed=speed, t_end=50.0, n_samples=501, method="mdtm")
    cy = res.trajectory.closed_forms["contact_y"]
    assert len(cy.poles) == 5 and cy.dropped == 0
    assert np.min(np.abs(cy.poles - 1j * res.params.omega)) < 1e-8
    t_s, _, release, x = exact_linear_pluck(_oracle(res.params), base.w_d,
                                            res.series["t"].to_numpy())
    assert res.episodes["separation_time"].iloc[0] == pytest.approx(t_s, abs=1e-10)
    np.testing.assert_allclose(
        [res.episodes["release_x"].iloc[0], res.episodes["release_v"].iloc[0],
         res.episodes["release_y"].iloc[0]], release, atol=1e-9)


def test_mdtm_periodic_matches_rk():
    base = plectrum.baseline()
    for omega, n in ((0.05, 5), (0.17, 5)):
        rk = plectrum.periodic_pluck(base, omega=omega, revolutions=n, rtol=1e-12, atol=1e-14)
        md = plectrum.periodic_pluck(base, omega=omega, revolutions=n, method="mdtm")
        assert md.plucked_passes == rk.plucked_passes
        np.testing.assert_allclose(md.summary()["impulses"], rk.summary()["impulses"],
                                   rtol=1e-8)
        np.testing.assert_allclose(md.series["x"], rk.series["x"], atol=1e-7)
        assert md.harvested_energy == pytest.approx(rk.harvested_energy, rel=1e-8)
