"""The N-mode model against an independent finite-element beam (tests/fe_oracle.py): one pluck
of each shipped device, the energy harvested by N modes against the FE beam's, recomputed
and compared with the table of docs/physical.md ("How many modes"); the FE oracle itself
against an adaptive scipy solve; and the modal series converging to the FE beam."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
from fe_oracle import fe_matrices, fe_pluck

import plectrum as pl
from plectrum import physical
from plectrum.design import devices
from plectrum.modes import Modes

DOC = Path(__file__).resolve().parents[1] / "docs" / "physical.md"
NAMES = {"Table 1": "table_1", "Table A1": "table_A1", "PZT-5H bimorph": "pzt5h_bimorph"}
OVERLAP_MM, T_END = 0.5, 200.0


def _case(name, rpm):
    dev = devices.load_device(physical.HARVESTER_DIR / f"{name}.yaml")
    params, sc = devices.device_model(dev, rpm, OVERLAP_MM)
    return dev, params, sc


def _fe(dev, sc, rpm, n_elements=32):
    h = dev.harvester
    k_c = dev.kappa() * physical.modal_model(h).modal_stiffness_n_per_m
    return fe_pluck(h, h.damping_ratio, k_c, dev.rotor.radius_mm * 1e-3,
                    rpm * 2 * math.pi / 60, OVERLAP_MM * 1e-3, sc.load_ohm, T_END * sc.T,
                    n_elements=n_elements)


def _modal_energy(params, sc, modes):
    r = pl.single_pluck(params, t_end=T_END, n_samples=3, method="taylor", modes=modes)
    return sc.energy(r.harvested_energy, params.rho, params.theta_e)


def _doc_rows():
    text = DOC.read_text()
    table = text[text.index("| device | rpm | FE [µJ]"):].split("\n\n")[0]
    rows = []
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        errs = [float(c.replace("−", "-").rstrip(" %")) for c in cells[3:] if c]
        rows.append((NAMES[cells[0]], float(cells[1]), float(cells[2]), errs))
    return rows


ROWS = _doc_rows()


@pytest.mark.parametrize(("name", "rpm", "fe_uj", "errors"), ROWS,
                         ids=[f"{r[0]}-{r[1]:g}" for r in ROWS])
def test_the_docs_table_of_modes_against_the_fe_beam(name, rpm, fe_uj, errors):
    """Every cell of the table to its printed digits (the FE energy to 4 figures, each error
    to 0.01 %: the two computations are deterministic to ~1e-8), one column per resolved
    mode, and the default (every resolved mode) within 1 % of the FE beam except Table 1 at
    600 rpm, which the docs say is out of reach (+5.6 %)."""
    dev, params, sc = _case(name, rpm)
    energy, _, _ = _fe(dev, sc, rpm)
    assert float(f"{energy * 1e6:.4g}") == pytest.approx(fe_uj, rel=1e-12)
    h = dev.harvester
    assert len(errors) == physical.max_modes(h)
    got = [(_modal_energy(params, sc, physical.dimensionless_modes(h, n)) / energy - 1) * 100
           for n in range(1, len(errors) + 1)]
    np.testing.assert_allclose(got, errors, rtol=0, atol=0.0051)
    if (name, rpm) != ("table_1", 600.0):
        assert abs(got[-1]) < 1.0


def test_the_modal_series_converges_to_the_fe_beam():
    """Table 1 at 600 rpm past its resolved modes: the Euler-Bernoulli modal series goes to
    the FE beam (the same physics), 16 modes within 0.5 % (measured 0.21 %), 8 within 1.5 %
    (1.15 %): the +5.6 % at 5 modes is truncation, not a wrong model."""
    dev, params, sc = _case("table_1", 600.0)
    energy, _, _ = _fe(dev, sc, 600.0)
    h = dev.harvester
    out = {}
    for n in (8, 16):
        bm = physical.beam_modes(h, n)
        om = bm.omega / bm.omega[0]
        m = Modes(omega=om[1:], eta=2.0 * h.damping_ratio * om[1:], tip=bm.tip[1:] / bm.tip[0],
                  coupling=bm.coupling[1:] / bm.coupling[0],
                  curvature=bm.clamp_curvature[1:] / bm.clamp_curvature[0])
        out[n] = _modal_energy(params, sc, m) / energy - 1.0
    assert abs(out[8]) < 0.015 and abs(out[16]) < 0.005
    assert abs(out[16]) < abs(out[8])


def test_fe_oracle_converges_and_its_frequencies_are_the_beams():
    """The oracle's own checks: its first modes are the stepped beam's (independent
    determinant) to 1e-5, and its pluck energy converges in the elements (32 against 64:
    1e-4)."""
    from scipy.linalg import eigh

    dev, params, sc = _case("table_1", 600.0)
    h = dev.harvester
    K, M, _ = fe_matrices(h, 32)
    w = np.sqrt(eigh(K, M, eigvals_only=True, subset_by_index=(0, 3)))
    np.testing.assert_allclose(w, 2 * math.pi * physical.natural_frequencies(h, 4), rtol=1e-5)
    e32, _, _ = _fe(dev, sc, 600.0, 32)
    e64, _, _ = _fe(dev, sc, 600.0, 64)
    assert e32 == pytest.approx(e64, rel=1e-4)


def test_docs_table_names_every_shipped_device():
    assert {r[0] for r in ROWS} == set(NAMES.values())
    assert re.search(r"every resolved mode", DOC.read_text())
