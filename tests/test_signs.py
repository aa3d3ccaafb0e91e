"""Energies that cannot decrease (the harvested energy, damping's dissipation, energy into a
battery or a diode) come out >= 0 and non-decreasing in every method at the edges of its
domain, where their values sit at the level of the tolerances (before: rk gave -5.7e-19 for
one pluck at w_d = 1e-6, a design map at 1e-9 mm a best mean power of -3.5e-29 mW)."""

import warnings

import numpy as np
import pytest

import plectrum
from plectrum import circuits
from plectrum.kernels.closedform import min_overlap
from plectrum.kernels.model import I_DISS, I_LOAD

BASE = plectrum.baseline()
SPEED = 24.0


def _edges(method):
    """(name, params) at the edges of the method's domain: the smallest overlap it accepts,
    a slow and a fast pluck, a stiff and a soft load."""
    w_min = 1e-6 if method in ("rk", "taylor") else 1.01 * min_overlap(SPEED, BASE.kappa)
    yield "smallest overlap", BASE.replace(w_d=w_min)
    yield "smallest overlap, stiff load", BASE.replace(w_d=w_min, rho=500.0)
    yield "slow pluck", BASE.replace(w_d=0.05, omega=0.005)
    yield "soft load", BASE.replace(w_d=0.05, rho=1e-3)


def _check_series(harvested, final_load, final_diss, what):
    assert final_load >= 0.0 and final_diss >= 0.0, what
    h = np.asarray(harvested)
    assert np.all(h >= 0.0), (what, h.min())
    assert np.all(np.diff(h) >= 0.0), (what, np.diff(h).min())  # never decreasing


@pytest.mark.parametrize("method", ["rk", "taylor", "exact", "mdtm"])
def test_single_plucks_at_the_domain_edges(method):
    for name, p in _edges(method):
        speed = SPEED if name != "slow pluck" else p.R * p.omega
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # mdtm's accuracy warning outside its box
            res = plectrum.single_pluck(p, speed=speed, t_end=60.0, method=method)
        fs = res.trajectory.final_state
        _check_series(res.series["harvested_energy"], fs[I_LOAD], fs[I_DISS],
                      (method, name))
        assert res.harvested_energy >= 0.0


@pytest.mark.parametrize("method", ["rk", "taylor", "exact"])
def test_periodic_runs_and_circuits_at_the_smallest_overlap(method):
    w_min = 1e-6 if method != "exact" else 1.01 * min_overlap(BASE.R * 0.05, BASE.kappa)
    p = BASE.replace(w_d=w_min, omega=0.05)
    for circuit in (None, circuits.Battery(1e-3), circuits.SSHI(0.8, 1e-3),
                    circuits.Storage(10.0, 0.5)):
        res = plectrum.periodic_pluck(p, revolutions=3, method=method, circuit=circuit)
        fs = res.trajectory.final_state
        _check_series(res.series["harvested_energy"], fs[I_LOAD], fs[I_DISS],
                      (method, circuit))
        assert np.all(res.passes["pass_harvested_energy"] >= -1e-300)


def test_batch_cells_and_a_design_map_at_a_vanishing_overlap():
    out = plectrum.periodic_cells(BASE, {"w_d": [1e-6, 1e-3, 3.0], "omega": 0.05},
                                  revolutions=3)
    assert np.all(out["harvested_energy"] >= 0.0)
    from plectrum.design import devices
    from plectrum.physical import HARVESTER_DIR

    device = devices.load_device(HARVESTER_DIR / "pzt5h_bimorph.yaml")
    df = devices.si_design_map(device, [300.0], [1e-9, 0.2], revolutions=2)
    assert np.all(df["mean_power_mw"] >= 0.0) and np.all(df["energy_per_pluck_uj"] >= 0.0)
