"""Parameter validation, the contact zone in closed form, and the CLI contract."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import plectrum
from plectrum import ParameterError
from plectrum.contact import zone_passes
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


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "plectrum.cli", *args], capture_output=True,
                          text=True, timeout=300)


def test_cli_single_json_keys():
    out = _cli("single", "--speed", "24", "--t-end", "50", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data) == {"separation_time", "contact_end", "impulse", "release_displacement",
                         "release_velocity", "max_contact_force", "rms_voltage", "rms_window",
                         "harvested_energy"}
    assert data["contact_end"] == "geometric"
    assert data["separation_time"] == pytest.approx(math.asin(0.01) / 0.08, abs=1e-12)


def test_cli_periodic_json_and_parquet(tmp_path):
    path = tmp_path / "series.parquet"
    out = _cli("periodic", "--omega", "0.17", "--revolutions", "3", "--json", "--out", str(path))
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data) == {"plucked_revolutions", "impulses", "rms_voltage", "harvested_energy",
                         "revolutions"}
    assert data["revolutions"] == 3 and len(data["impulses"]) == len(data["plucked_revolutions"])
    from plectrum.tables import read_table

    df, meta = read_table(path)
    assert list(df.columns) == ["t", "x", "v", "y", "u", "force", "power", "impulse",
                                "harvested_energy"]
    assert meta["params"]["omega"] == 0.17 and meta["method"] == "rk"


@pytest.mark.parametrize(("args", "name"), [
    (["single", "--speed", "-3"], "speed"),
    (["single", "--speed", "24", "--overlap", "400"], "w_d"),
    (["single", "--speed", "24", "--t-end", "0"], "t_end"),
    (["periodic", "--omega", "0", "--revolutions", "2"], "omega"),
    (["periodic", "--omega", "0.1", "--revolutions", "0"], "revolutions"),
    (["single", "--speed", "nan"], "--speed"),
    (["periodic", "--omega", "0.1", "--zone", "sideways"], "--zone"),
])
def test_cli_bad_input_one_line_exit_2(args, name):
    out = _cli(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0]
    assert "Traceback" not in out.stderr


def test_config_baseline_is_the_library_baseline():
    """The workflow's config and plectrum.baseline() hold the same section 3.3 values."""
    from pathlib import Path

    import yaml

    cfg = yaml.safe_load((Path(__file__).parents[1] / "config/config.yaml").read_text())
    assert plectrum.Parameters(**cfg["baseline"]) == plectrum.baseline()
