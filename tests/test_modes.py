"""N modes of the stepped beam (plectrum.physical.beam): frequencies against the uniform
clamped-free beam's roots, the tip-mass frequency equation and Hermite finite elements;
mass-normalised shapes against their closed forms and their orthogonality."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from plectrum import ParameterError
from plectrum import physical as ph
from plectrum.physical import SteppedBeam

EI, M, L1, L2 = 2.0, 0.5, 0.03, 0.02  # a uniform beam cut into two equal-section segments
L = L1 + L2


def _roots(f, n, step=0.05):
    """The first n roots of f on (0.5, ...) by a sign scan and brentq (the oracle)."""
    out, a = [], 0.5
    while len(out) < n:
        b = a + step
        if np.sign(f(a)) != np.sign(f(b)):
            out.append(brentq(f, a, b, xtol=1e-15, rtol=1e-15))
        a = b
    return np.array(out)


def test_uniform_beam_frequency_ratios():
    lam = _roots(lambda x: 1.0 + math.cos(x) * math.cosh(x), 6)  # beta L of clamped-free
    w = SteppedBeam(EI, M, L1, EI, M, L2).natural_frequencies(6)
    # omega = (beta L)^2 sqrt(EI / (m L^4)); the determinant's root to ~1e-14
    np.testing.assert_allclose(w, lam**2 * math.sqrt(EI / (M * L**4)), rtol=1e-10)
    np.testing.assert_allclose((w / w[0])[:4], [1.0, 6.267, 17.547, 34.39], rtol=2e-4)


@pytest.mark.parametrize("mu", [0.1, 1.0, 5.0])
def test_tip_mass_frequency_equation(mu):
    """1 + cos(l) cosh(l) + mu l (cos(l) sinh(l) - sin(l) cosh(l)) = 0, mu = M_t/(m L)."""
    def equation(x):
        return (1.0 + math.cos(x) * math.cosh(x) + mu * x * (
            math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))) / math.cosh(x)
    lam = _roots(equation, 4)
    w = SteppedBeam(EI, M, L1, EI, M, L2, tip_mass=mu * M * L).natural_frequencies(4)
    np.testing.assert_allclose(w, lam**2 * math.sqrt(EI / (M * L**4)), rtol=1e-10)


def _with_tip_mass(h, grams):
    from dataclasses import replace

    return replace(h, tip_mass=grams * 1e-3)


@pytest.mark.parametrize("name", ["1", "A1", "pzt5h"])
@pytest.mark.parametrize("tip_g", [0.0, 0.5])
def test_stepped_beams_against_hermite_elements(name, tip_g):
    """Every returned mode within 0.1 % of 120 Hermite elements (measured: <= 2.6e-6 over
    eight modes of the three beams; more elements lose digits to the FE matrices'
    conditioning, 3e-4 on mode 1 at 400 elements)."""
    h = _with_tip_mass(ph.harvester(name), tip_g)
    n = 8
    f = ph.natural_frequencies(h, n)
    fe = ph.hermite_fe_frequencies(h, n, 120) / (2.0 * math.pi)
    assert np.all(np.abs(f / fe - 1.0) <= 1e-3), f / fe - 1.0
    assert np.all(np.diff(f) > 0)
    assert f[0] == ph.natural_frequency(h) / (2.0 * math.pi)


def test_mass_normalised_shapes():
    """Uniform clamped-free beam: phi_i(L) = 2 / sqrt(m L) for every mode; the shapes of a
    stepped beam with a tip mass are orthonormal in its mass (1e-8, trapezoid on 20 001
    points per segment)."""
    from dataclasses import replace

    h = ph.harvester("pzt5h")  # piezo over the whole length: a uniform section
    modes = ph.beam_modes(h, 5)
    _, m = h.covered
    np.testing.assert_allclose(modes.tip, 2.0 / math.sqrt(m * h.substrate.length), rtol=1e-9)
    h = replace(ph.harvester("1"), tip_mass=2e-4)
    modes = ph.beam_modes(h, 4)
    (_, m1), (_, m2) = h.covered, h.bare
    Lp, Lt = h.piezo.length, h.substrate.length
    x1 = np.linspace(0.0, Lp, 20001)
    x2 = np.linspace(Lp, Lt, 20001)  # phi is continuous at Lp: either side's value
    gram = np.empty((4, 4))
    for i, a in enumerate(modes.shapes):
        for j, b in enumerate(modes.shapes):
            gram[i, j] = (m1 * np.trapezoid(a(x1) * b(x1), x1)
                          + m2 * np.trapezoid(a(x2) * b(x2), x2)
                          + h.tip_mass * a(Lt)[0] * b(Lt)[0])
    np.testing.assert_allclose(gram, np.eye(4), atol=1e-8)
    assert np.all(modes.tip > 0)
    for i, phi in enumerate(modes.shapes):  # the listed values are the shapes'
        assert modes.clamp_curvature[i] == phi.derivative(0.0, 2)[0]
        assert modes.electrode_slope[i] == phi.derivative(Lp, 1)[0]
    p, s = h.piezo, h.substrate
    np.testing.assert_allclose(modes.coupling, h.e31 * p.width * 0.5 * (
        p.thickness + s.thickness) * modes.electrode_slope, rtol=1e-15)


def test_the_euler_bernoulli_limit_on_modes():
    """A mode is resolved while Timoshenko's correction 0.17 (beta h)^2 is <= 2 %."""
    for name, expected in (("1", 5), ("A1", 6), ("pzt5h", 9)):
        h = ph.harvester(name)
        n = ph.max_modes(h)
        assert n == expected
        w = 2.0 * math.pi * ph.natural_frequencies(h, n + 1)
        assert ph.shear_correction(h, w[n - 1]) <= ph.MAX_SHEAR_CORRECTION
        assert ph.shear_correction(h, w[n]) > ph.MAX_SHEAR_CORRECTION
    with pytest.raises(ParameterError, match="must be a whole number"):
        ph.natural_frequencies(ph.harvester("1"), 0)


def test_device_files_take_a_tip_mass_and_damping_per_mode(tmp_path):
    import yaml

    data = yaml.safe_load((ph.HARVESTER_DIR / "pzt5h_bimorph.yaml").read_text())
    data["tip_mass_g"] = 0.5
    data["damping_ratio"] = [0.01, 0.012, 0.015]
    path = tmp_path / "device.yaml"
    path.write_text(yaml.safe_dump(data))
    h = ph.load_device(path).harvester
    assert h.tip_mass == 0.5e-3 and h.damping_ratio == 0.01
    assert h.damping_of(5) == (0.01, 0.012, 0.015, 0.015, 0.015)
    assert ph.harvester("1").damping_of(3) == (ph.harvester("1").damping_ratio,) * 3
    for bad, key in (([0.01, 1.5], "damping_ratio[1]"), ([], "damping_ratio"),
                     ("x", "damping_ratio")):
        data["damping_ratio"] = bad
        path.write_text(yaml.safe_dump(data))
        with pytest.raises(ph.HarvesterFileError, match=key.replace("[", r"\[")):
            ph.load_device(path)


def test_the_docs_table_of_modes_is_computed():
    """docs/physical.md's table of the shipped beams' modes, recomputed."""
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "physical.md").read_text()
    names = {"Table 1 (short patch)": "1", "Table A1": "A1", "PZT-5H bimorph (uniform)": "pzt5h"}
    seen = 0
    table = doc[doc.index("| beam | f_1"):].split("\n\n")[0]  # not the modes' energy table
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("| ") and cells[0] in names:
            h = ph.harvester(names[cells[0]])
            f = ph.natural_frequencies(h, 6)
            np.testing.assert_allclose([float(v) for v in cells[1].split(",")], f, atol=0.051)
            ratios = [float(v) for v in cells[2].split(":")]
            np.testing.assert_allclose(ratios, f / f[0], rtol=6e-4)
            assert int(cells[3]) == ph.max_modes(h)
            seen += 1
    assert seen == 3
