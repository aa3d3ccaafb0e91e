"""Parameter validation and the contact zone in closed form (the CLI: tests/test_cli.py)."""

import math

import numpy as np
import pytest

import plectrum
from plectrum import ParameterError
from plectrum.kernels.contact import zone_passes
from plectrum.parameters import Parameters


def test_baseline_is_section_3_3():
    b = plectrum.baseline()
    assert (b.eta, b.gamma, b.kappa, b.R, b.omega, b.w_d, b.rho, b.theta_e) == (
        0.0146, 0.0, 316.23, 300.0, 0.1, 3.0, 4.78, 0.035)
    assert b.plucking_speed == pytest.approx(30.0)


@pytest.mark.parametrize(("field", "value"), [
    ("kappa", 0.0), ("R", -1.0), ("omega", 0.0), ("rho", -4.0), ("theta_e", 0.0),
    ("eta", -0.1), ("w_d", 0.0), ("w_d", 300.0), ("gamma", math.nan), ("phi0", math.inf),
    ("kappa", "stiff"),
])
def test_invalid_parameter_names_field_and_value(field, value):
    with pytest.raises(ParameterError) as info:
        plectrum.baseline(**{field: value})
    assert info.value.name == field
    assert field in str(info.value) and repr(value if not isinstance(value, float) else
                                             float(value)) in str(info.value)


def test_kernel_array_is_the_batch_row():
    """The one-model packing (floats) and the batch's (arrays) give the same bits."""
    from plectrum.parameters import FIELD_NAMES, kernel_rows

    models = [plectrum.baseline(), plectrum.baseline(gamma=-0.02, eta=0.0, phi0=5.5,
                                                     n_plectra=3, rho=0.7, theta_e=0.2)]
    rows = kernel_rows({name: np.array([float(getattr(m, name)) for m in models])
                        for name in FIELD_NAMES})
    for m, row in zip(models, rows, strict=True):
        p = m.kernel_array()
        assert p.dtype == np.float64 and p.flags.c_contiguous
        np.testing.assert_array_equal(p, row)


def test_parameters_are_frozen():
    b = plectrum.baseline()
    with pytest.raises(AttributeError):
        b.eta = 1.0
    assert isinstance(b, Parameters)


def test_speed_through_omega_or_radius():
    b = plectrum.baseline()
    assert b.with_speed(24.0).omega == pytest.approx(0.08)
    assert b.with_speed(24.0, vary="radius").R == pytest.approx(240.0)
    with pytest.raises(ParameterError):
        b.with_speed(24.0, vary="kappa")


@pytest.mark.parametrize("zone", ["rising", "symmetric"])
def test_zone_passes_closed_form(zone):
    b = plectrum.baseline(omega=0.05)
    entry, exit_ = zone_passes(b, zone, 0.0, 4)
    a = math.asin(b.w_d / b.R)
    u_in = b.R * np.sin(b.omega * entry + b.phi0)
    u_out = b.R * np.sin(b.omega * exit_ + b.phi0)
    np.testing.assert_allclose(u_out, b.w_d, rtol=1e-12)
    expected_in = 0.0 if zone == "rising" else -b.w_d
    np.testing.assert_allclose(u_in[1:], expected_in, atol=1e-10)
    np.testing.assert_allclose(np.diff(entry[1:]), 2 * math.pi / b.omega, rtol=1e-12)
    assert entry[0] == 0.0 and exit_[0] == pytest.approx(a / b.omega)


def test_config_baseline_is_the_library_baseline():
    """The workflow's config and plectrum.baseline() hold the same section 3.3 values."""
    from pathlib import Path

    import yaml

    cfg = yaml.safe_load((Path(__file__).parents[1] / "config/config.yaml").read_text())
    assert plectrum.Parameters(**cfg["baseline"]) == plectrum.baseline()
