"""Stepped-beam parameters, Appendix A groups, and the SI <-> dimensionless round trip."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import plectrum
from plectrum import physical as ph


def test_uniform_beam_limit_is_exact():
    """Equal segments: omega_n = 1.8751^2 sqrt(EI / (m L^4)) to 1e-10."""
    for split in (0.1, 0.5, 0.9):
        L, ei, m = 0.05, 2.3, 0.04
        beam = ph.SteppedBeam(ei, m, split * L, ei, m, (1 - split) * L)
        expected = ph.UNIFORM_ROOT**2 * math.sqrt(ei / (m * L**4))
        assert beam.natural_frequency() == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("table", ["1", "A1"])
def test_determinant_agrees_with_hermite_fe(table):
    h = ph.harvester(table)
    w_det = ph.natural_frequency(h)
    w_fe = ph.hermite_fe_frequency(h)
    assert abs(w_fe / w_det - 1) <= 5e-3  # the 0.5 %; measured ~2e-7
    mm = ph.modal_model(h)
    # K = omega^2 M equals the strain-energy form int EI phi''^2
    assert mm.stiffness_from_curvature_n_per_m == pytest.approx(mm.modal_stiffness_n_per_m,
                                                                rel=1e-6)
    phi = ph.mode_shape(h)
    assert phi(h.substrate.length)[0] == pytest.approx(1.0)
    assert abs(phi(0.0)[0]) < 1e-12 and abs(phi.derivative(0.0)[0]) < 1e-9


def test_groups_and_load():
    h = ph.TABLE_1
    load = ph.load_for_rho(h, 4.78)
    p, sc = ph.dimensionless(h, load, 0.0073, 1e-4, 316.23, 300.0, 0.1, 3.0)
    assert p.rho == pytest.approx(4.78, rel=1e-12)
    assert p.eta == pytest.approx(0.0146)
    mm = sc.modal
    assert p.theta_e == pytest.approx(
        mm.coupling_n_per_v**2 / (mm.modal_mass_kg * mm.capacitance_f * mm.omega_n**2))
    p2, _ = ph.dimensionless(h, load, 0.0073, 1e-4, 316.23, 300.0, 0.1, 3.0, factor_two=True)
    assert p2.theta_e == pytest.approx(2 * p.theta_e)
    assert h.piezo.width * h.piezo.length * h.eps33 / (2 * h.piezo.thickness) == \
        pytest.approx(mm.capacitance_f)


def test_si_round_trip_matches_dimensionless_run():
    """Eqs. (1)-(2) integrated in SI by scipy equal the dimensionless run after scaling."""
    base = plectrum.baseline(w_d=0.6).with_speed(24.0)
    p, sc = ph.si_model("1", base)
    mm = sc.modal
    M, K, w, th, cp, load = (mm.modal_mass_kg, mm.modal_stiffness_n_per_m, mm.omega_n,
                             mm.coupling_n_per_v, mm.capacitance_f, sc.load_ohm)
    zeta, k_c = p.eta / 2, p.kappa * K
    R_si, Om = p.R * sc.W, p.omega * w
    t_geo = math.asin(p.w_d / p.R) / Om  # geometric end (v_p = 24 > critical: no loss)

    def rhs(t, s, contact):
        wt, vt, V = s
        f = k_c * (R_si * math.sin(Om * t) - wt) if contact else 0.0
        return [vt, -2 * zeta * w * vt - w**2 * wt + th / M * V + f / M,
                (-V / load - th * vt) / cp]

    n = 201
    t_nd = np.linspace(0.0, 60.0, n)
    a = solve_ivp(rhs, (0, t_geo), [0, 0, 0], args=(True,), rtol=1e-12, atol=1e-18,
                  method="DOP853")
    b = solve_ivp(rhs, (t_geo, t_nd[-1] * sc.T), a.y[:, -1], args=(False,), rtol=1e-12,
                  atol=1e-18, method="DOP853", dense_output=True)
    res = plectrum.single_pluck(p, t_end=60.0, n_samples=n, rtol=1e-13, atol=1e-15)
    assert res.contact_end == "geometric"
    late = t_nd * sc.T > t_geo
    w_si, v_si = b.sol(t_nd[late] * sc.T)[[0, 2]]
    x, y = res.series["x"].to_numpy()[late], res.series["y"].to_numpy()[late]
    np.testing.assert_allclose(w_si / sc.W, x, rtol=0, atol=1e-9 * np.max(np.abs(x)))
    np.testing.assert_allclose(v_si / sc.V, y, rtol=0, atol=1e-9 * np.max(np.abs(y)))


def test_table1_pluck_is_of_literature_magnitude():
    """Tens of volts, and 0.1-1 mJ per pluck for millimetre deflections (energy ~ x^2)."""
    p, sc = ph.si_model("1", plectrum.baseline())
    res = plectrum.single_pluck(p, t_end=500.0)
    peak_v = np.max(np.abs(res.series["y"])) * sc.V
    peak_mm = np.max(np.abs(res.series["x"])) * sc.W * 1e3
    energy_mj = sc.energy(res.harvested_energy, p.rho, p.theta_e) * 1e3
    assert 10.0 < peak_v < 100.0
    assert 0.05 < energy_mj / peak_mm**2 < 1.0


def test_cli_params_json():
    out = subprocess.run([sys.executable, "-m", "plectrum.cli", "params", "--table", "A1",
                          "--json"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    for key in ("natural_frequency_hz", "modal_mass_kg", "modal_stiffness_n_per_m",
                "capacitance_f", "coupling_n_per_v", "eta", "rho", "theta_e"):
        assert math.isfinite(data[key])
    assert data["rho"] == pytest.approx(4.78)


def test_si_model_keeps_the_plectra_of_base():
    p, _ = ph.si_model("1", plectrum.baseline(n_plectra=3))
    assert p.n_plectra == 3
