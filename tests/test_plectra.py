"""N plectra evenly spaced on the rotor: N zone passes per revolution, each plectrum with its
own phase. Oracle: the scipy event-driven run of tests/oracle.py with the zone passes and the
per-pass plectrum phase computed independently (a two- and a three-zone run)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import plectrum
from plectrum.parameters import ParameterError
from tests.oracle import passes, scipy_run

RTOL, ATOL = 1e-12, 1e-14


def _oracle(p, zone, n):
    d = {k: getattr(p, k) for k in ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho",
                                    "theta_e", "n_plectra")}
    zp = passes(p.R, p.omega, p.phi0, p.w_d, zone, n, p.n_plectra)
    return d, zp


@pytest.mark.parametrize("method", ["exact", "rk", "taylor"])
@pytest.mark.parametrize(("n_plectra", "omega", "gamma", "zone"),
                         [(2, 0.05, 0.0, "rising"), (2, 0.07, 0.0, "symmetric"),
                          (3, 0.03, 0.0, "rising"), (2, 0.08, 0.02, "rising"),
                          (3, 0.14, 0.02, "symmetric")])
def test_plectra_match_an_explicit_multi_zone_run(n_plectra, omega, gamma, zone, method):
    if method == "exact" and gamma != 0.0:
        pytest.skip("exact is the gamma = 0 method")
    p = plectrum.baseline(omega=omega, gamma=gamma, n_plectra=n_plectra, phi0=0.3)
    n = 8 if gamma == 0.0 else 6  # gamma > 0: a pluck's error grows ~10x per later pluck
    res = plectrum.periodic_pluck(p, revolutions=n, zone=zone, method=method, rtol=RTOL,
                                  atol=ATOL)
    d, zp = _oracle(p, zone, n)
    # the passes: N per revolution, spaced 2 pi / (N omega)
    np.testing.assert_allclose(res.passes["zone_entry"], [a for a, _ in zp], rtol=1e-13,
                               atol=0)
    assert res.stats["t_end"] == pytest.approx(zp[-1][1] + math.pi / (n_plectra * omega),
                                               rel=1e-14)
    episodes, _, final = scipy_run(d, zp, res.stats["t_end"], np.array([0.0]))
    assert len(res.episodes) == len(episodes)
    for row, (start, end, ending, imp) in zip(res.episodes.itertuples(), episodes, strict=True):
        # event times to 1e-10 relative (rtol 1e-12 of the integrators, grown over ~300
        # time units of a lightly damped oscillator)
        assert row.contact_start == pytest.approx(start, rel=1e-10, abs=1e-10)
        assert row.separation_time == pytest.approx(end, rel=1e-10, abs=1e-10)
        assert row.contact_end == ending
        assert row.impulse == pytest.approx(imp, rel=1e-6)  # as the one-plectrum oracle
    # the load energy over the whole run (oracle's state column 4) to 1e-8 relative
    assert res.harvested_energy == pytest.approx(final[4], rel=1e-8)
    assert len(res.plucked_passes) >= 3  # the case exercises later plectra, not pass 1 only


def test_one_plectrum_is_the_default_and_the_paper_model():
    b = plectrum.baseline()
    assert b.n_plectra == 1
    r1 = plectrum.periodic_pluck(b, omega=0.05, revolutions=3, method="exact")
    r2 = plectrum.periodic_pluck(b.replace(n_plectra=1), omega=0.05, revolutions=3,
                                 method="exact")
    assert r1.harvested_energy == r2.harvested_energy


def test_batch_cells_with_plectra_equal_periodic_pluck():
    from plectrum.batch import periodic_cells

    b = plectrum.baseline(n_plectra=2)
    omega = np.array([0.03, 0.11, 0.17])
    for method in ("exact", "taylor"):
        out = periodic_cells(b, {"omega": omega}, 6, "rising", method=method)
        for i, om in enumerate(omega):
            r = plectrum.periodic_pluck(b, omega=float(om), revolutions=6, method=method)
            assert out["harvested_energy"][i] == pytest.approx(r.harvested_energy, rel=1e-9)
            assert out["t_end"][i] == pytest.approx(r.stats["t_end"], rel=1e-14)


@pytest.mark.parametrize(("value", "words"), [(0, "integer in 1..64"), (2.5, "integer"),
                                              (True, "integer"), ("2", "integer"),
                                              (65, "integer in 1..64")])
def test_bad_plectra_counts_are_refused(value, words):
    with pytest.raises(ParameterError, match=f"n_plectra.*{words}"):
        plectrum.baseline(n_plectra=value)


def test_overlapping_zones_and_mdtm_are_refused():
    with pytest.raises(ParameterError, match="n_plectra.*overlap"):
        plectrum.baseline(R=10.0, w_d=9.0, n_plectra=3)  # asin(0.9) = 1.12 > pi/3
    with pytest.raises(ParameterError, match="n_plectra.*mdtm"):
        plectrum.periodic_pluck(plectrum.baseline(n_plectra=2), omega=0.1, revolutions=2,
                                method="mdtm")
