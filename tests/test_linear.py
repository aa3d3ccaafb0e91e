"""The exact gamma = 0 fast path against the RK event loop and the matrix-exponential oracle."""

import numpy as np
import pytest
from oracle import exact_linear_pluck

import plectrum
from plectrum.kernels import exact


def test_linear_sweep_matches_rk():
    base = plectrum.baseline()
    speeds, overlaps = np.array([0.8, 5.0, 15.0, 24.0, 40.0]), np.array([0.5, 3.0, 6.0])
    df = exact.sweep(base, speeds, overlaps, t_end=300.0)
    loss = df["contact_end"] == "loss"
    assert len(df) == 15 and loss.any() and (~loss).any()
    assert len(plectrum.single_pluck(base, 0.8, t_end=300.0, n_samples=2).episodes) > 1
    for row in df.itertuples():
        r = plectrum.single_pluck(base.replace(w_d=row.w_d), row.speed, t_end=300.0,
                                  n_samples=2, rtol=1e-13, atol=1e-15)
        # the whole pluck, re-contacts included (v_p = 0.8 has several episodes)
        assert row.separation_time == pytest.approx(r.separation_time, abs=1e-10)
        assert row.contact_end == r.contact_end
        assert row.max_contact_force == pytest.approx(r.max_contact_force, rel=1e-7)
        assert row.impulse == pytest.approx(r.impulse, rel=1e-9)
        assert row.rms_voltage == pytest.approx(r.rms_voltage, rel=1e-9)
        assert row.harvested_energy == pytest.approx(r.harvested_energy, rel=1e-9)


def test_sweep_cells_do_not_see_each_other():
    """A sweep reuses one set of arrays for all its cells: every row is bit for bit the
    one-cell sweep of that cell, whatever ran before it (multi-episode and geometric plucks
    interleaved)."""
    base = plectrum.baseline()
    speeds, overlaps = np.array([0.8, 40.0, 2.0, 24.0]), np.array([6.0, 0.5, 3.0])
    df = exact.sweep(base, speeds, overlaps, t_end=300.0)
    assert {"loss", "geometric"} <= set(df["contact_end"])
    for row in df.itertuples(index=False):
        alone = exact.sweep(base, [row.speed], [row.w_d], t_end=300.0).iloc[0]
        assert tuple(alone) == tuple(row), (row.speed, row.w_d)


def test_linear_pluck_matches_matrix_exponential():
    base = plectrum.baseline()
    for speed, w_d in ((15.0, 3.0), (40.0, 0.6)):
        row = exact.sweep(base, [speed], [w_d]).iloc[0]
        o = {k: getattr(base.with_speed(speed), k)
             for k in ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho", "theta_e")}
        t_s, ending, release, _ = exact_linear_pluck(o, w_d, np.array([0.0]))
        assert row.separation_time == pytest.approx(t_s, abs=1e-12)
        np.testing.assert_allclose([row.release_x, row.release_v, row.release_y], release,
                                   atol=1e-10)


def test_linear_rejects_nonlinear_and_bad_grids():
    with pytest.raises(plectrum.ParameterError):
        exact.sweep(plectrum.baseline(gamma=0.01), [10.0], [1.0])
    with pytest.raises(plectrum.ParameterError):
        exact.sweep(plectrum.baseline(), [10.0], [400.0])


def test_exact_series_matches_rk():
    base = plectrum.baseline()
    ex = exact.ExactPluck(base)
    for speed, w_d in ((15.0, 3.0), (24.0, 3.0), (40.0, 0.6)):
        r = plectrum.single_pluck(base.replace(w_d=w_d), speed, t_end=200.0, n_samples=2001,
                                  rtol=1e-13, atol=1e-15)
        x, y, t_s = ex.series(speed, w_d, r.series["t"].to_numpy())
        assert t_s == pytest.approx(r.separation_time, abs=1e-10)
        np.testing.assert_allclose(x, r.series["x"], atol=1e-9)
        np.testing.assert_allclose(y, r.series["y"], atol=1e-11)
