"""The RK event loop against independent oracles (scipy DOP853 at rtol 1e-12; exact linear)."""

import math

import numpy as np
import pytest
from oracle import exact_linear_pluck, passes, scipy_run

import plectrum
from plectrum.kernels.contact import geometric_separation_time
from plectrum.kernels.model import stored_energy as energy

RTOL, ATOL = 1e-12, 1e-14
T_END = 100.0
T_EVAL = np.linspace(0.0, T_END, 201)

# (speed, overlap, gamma): loss endings (slow), geometric endings (fast), re-contact (v_p <= 1)
SINGLE_CASES = [
    (15.0, 3.0, 0.0),
    (24.0, 3.0, 0.0),
    (40.0, 3.0, 0.0),
    (8.0, 3.0, 0.01),
    (30.0, 0.6, 0.01),
    (30.0, 3.0, 0.05),
    (12.0, 1.3, 0.0),
    (5.0, 2.8, 0.01),
    (50.0, 2.0, 0.0),
    (20.0, 3.0, 0.02),
    (0.5, 3.0, 0.0),  # six contact episodes: five losses and a geometric end
    (30.0, 5.5, 0.0),
]


def _oracle_params(p):
    return {k: getattr(p, k) for k in ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho",
                                       "theta_e")}


@pytest.mark.parametrize("method", ["rk", "taylor", "mdtm"])
@pytest.mark.parametrize(("speed", "w_d", "gamma"), SINGLE_CASES)
def test_single_pluck_matches_scipy(speed, w_d, gamma, method):
    if method == "mdtm" and gamma != 0.0:
        pytest.skip("single-stage Laplace-Pade is exact only for gamma = 0 (see test_mdtm)")
    base = plectrum.baseline(w_d=w_d, gamma=gamma)
    res = plectrum.single_pluck(base, speed=speed, t_end=T_END, n_samples=len(T_EVAL),
                                rtol=RTOL, atol=ATOL, method=method)
    p = res.params
    t_geo = geometric_separation_time(p)
    episodes, x_ref, _ = scipy_run(_oracle_params(p), [(0.0, t_geo)], T_END, T_EVAL)
    eps = res.episodes
    assert len(eps) == len(episodes)
    # mdtm chains one closed form per phase; the six-episode case accumulates ~1e-9
    tol_t, tol_i, tol_x = (5e-9, 1e-6, 5e-8) if method == "mdtm" else (1e-9, 1e-8, 1e-8)
    for row, (start, end, ending, impulse) in zip(eps.itertuples(), episodes, strict=True):
        assert row.contact_start == pytest.approx(start, abs=tol_t)
        assert row.separation_time == pytest.approx(end, abs=tol_t)
        assert row.contact_end == ending
        assert row.impulse == pytest.approx(impulse, rel=tol_i)
    np.testing.assert_allclose(res.series["x"], x_ref, rtol=0, atol=tol_x)


@pytest.mark.parametrize(("speed", "w_d"), [(15.0, 3.0), (24.0, 3.0), (40.0, 0.6), (5.0, 2.0)])
def test_linear_case_matches_exact_solution(speed, w_d):
    base = plectrum.baseline(w_d=w_d)
    res = plectrum.single_pluck(base, speed=speed, t_end=T_END, n_samples=len(T_EVAL),
                                rtol=RTOL, atol=ATOL)
    t_s, ending, release, x = exact_linear_pluck(_oracle_params(res.params), w_d, T_EVAL)
    assert res.contact_end == ending
    assert res.separation_time == pytest.approx(t_s, abs=1e-10)
    np.testing.assert_allclose(res.release_state, release, rtol=0, atol=1e-8)
    np.testing.assert_allclose(res.series["x"], x, rtol=0, atol=1e-8)


@pytest.mark.parametrize("speed", [24.0, 40.0, 100.0])
def test_geometric_separation_time_is_exact(speed):
    res = plectrum.single_pluck(plectrum.baseline(), speed=speed, t_end=10.0)
    assert res.contact_end == "geometric"
    expected = math.asin(3.0 / 300.0) / (speed / 300.0)
    assert abs(res.separation_time - expected) <= 1e-12


@pytest.mark.parametrize("gamma", [0.0, 0.01, 0.05])
def test_energy_balance(gamma):
    """E(t_end) - E(0) = int f x' - int eta x'^2 - int P (DESIGN.md), to 1e-8 relative."""
    base = plectrum.baseline(gamma=gamma, w_d=0.6)
    res = plectrum.single_pluck(base, speed=30.0, t_end=200.0, rtol=RTOL, atol=ATOL)
    from plectrum.kernels.model import I_DISS, I_LOAD, I_WORK, IV, IX, IY

    s = res.trajectory.final_state
    e_end = energy(s[IX], s[IV], s[IY], gamma, base.theta_e)
    balance = s[I_WORK] - s[I_DISS] - s[I_LOAD]
    assert abs(e_end - balance) <= 1e-8 * s[I_WORK]
    assert s[I_LOAD] == pytest.approx(res.harvested_energy)


PERIODIC_CASES = [(0.01, 3), (0.05, 5), (0.17, 5)]


@pytest.mark.parametrize("method", ["rk", "taylor", "mdtm"])
@pytest.mark.parametrize("zone", ["rising", "symmetric"])
@pytest.mark.parametrize(("omega", "revolutions"), PERIODIC_CASES)
def test_periodic_matches_scipy(omega, revolutions, zone, method):
    base = plectrum.baseline()
    res = plectrum.periodic_pluck(base, omega=omega, revolutions=revolutions, zone=zone,
                                  rtol=RTOL, atol=ATOL, method=method)
    p = res.params
    zp = passes(p.R, p.omega, p.phi0, p.w_d, zone, revolutions)
    t_end = res.stats["t_end"]
    episodes, _, _ = scipy_run(_oracle_params(p), zp, t_end, np.array([0.0]))
    # same plucked revolutions
    ref_revs = sorted({1 + next(i for i, (a, b) in enumerate(zp) if a - 1e-9 <= s <= b + 1e-9)
                       for s, *_ in episodes})
    assert res.plucked_passes == ref_revs
    # impulses per revolution to 1e-6 relative
    ref_imp = {}
    for start, _, _, imp in episodes:
        r = 1 + next(i for i, (a, b) in enumerate(zp) if a - 1e-9 <= start <= b + 1e-9)
        ref_imp[r] = ref_imp.get(r, 0.0) + imp
    for rev, imp in zip(res.plucked_passes, res.summary()["impulses"], strict=True):
        assert imp == pytest.approx(ref_imp[rev], rel=1e-6)
    assert len(res.episodes) == len(episodes)
    for row, (start, end, ending, _) in zip(res.episodes.itertuples(), episodes, strict=True):
        assert row.contact_start == pytest.approx(start, abs=1e-9)
        assert row.separation_time == pytest.approx(end, abs=1e-9)
        assert row.contact_end == ending
