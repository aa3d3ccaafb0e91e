"""One pluck and a periodic run of your own device from the command line (--harvester,
--rpm, --overlap-mm): SI keys with their units, the file's limits judged, the same
numbers as the design map's cell, and every refusal naming the option given."""

import json
import math

import pytest

from plectrum import cli
from plectrum.design import devices
from plectrum.physical import HARVESTER_DIR, clamp_strain_per_tip

DEVICE = ["--harvester", "pzt5h", "--rpm", "300", "--overlap-mm", "0.2"]


def _json(capsys, *args):
    assert cli.main([*args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_single_pluck_of_a_device_in_si(capsys):
    out = _json(capsys, "single", *DEVICE, "--method", "exact", "--modes", "1")
    for key in ("harvested_energy_uj", "peak_voltage_v", "max_contact_force_n",
                "max_tip_displacement_mm", "max_clamp_strain", "separation_time_s"):
        assert math.isfinite(out[key]) and out[key] > 0, key
    device = devices.load_device(HARVESTER_DIR / "pzt5h_bimorph.yaml")
    strain = out["max_tip_displacement_mm"] * 1e-3 * clamp_strain_per_tip(device.harvester)
    assert out["max_clamp_strain"] == pytest.approx(strain, rel=1e-12)
    lim = out["limits"]
    assert set(lim) == {"max_contact_force_n", "max_tip_displacement_mm", "max_strain"}
    assert lim["max_strain"]["value"] == out["max_clamp_strain"]
    assert out["within_limits"] == all(v["value"] <= v["limit"] for v in lim.values())
    assert out["load_ohm"] == 47e3 and out["rpm"] == 300.0


def test_periodic_run_of_a_device_is_the_design_map_cell(capsys):
    """Two entry points, one model: the periodic run's harvested energy over its span is
    the design map's mean power at that cell (both exact at gamma = 0)."""
    out = _json(capsys, "periodic", *DEVICE, "--revolutions", "6", "--method", "exact",
                "--modes", "1")
    device = devices.load_device(HARVESTER_DIR / "pzt5h_bimorph.yaml")
    df = devices.si_design_map(device, [300.0], [0.2], revolutions=6)
    params, scales = devices.device_model(device, 300.0, 0.2)
    from plectrum.simulate import periodic_pluck

    t_end = periodic_pluck(params, revolutions=6, method="exact").stats["t_end"] * scales.T
    power_mw = out["harvested_energy_uj"] * 1e-6 / t_end * 1e3
    assert power_mw == pytest.approx(float(df["mean_power_mw"].iloc[0]), rel=1e-9)
    assert out["max_contact_force_n"] == pytest.approx(float(df["max_contact_force_n"].iloc[0]),
                                                       rel=1e-9)


BAD = [
    (["single", "--harvester", "pzt5h", "--rpm", "300"], "--overlap-mm"),
    (["single", "--harvester", "pzt5h", "--overlap-mm", "0.2"], "--rpm"),
    (["single", *DEVICE, "--speed", "3"], "--speed"),
    (["periodic", *DEVICE, "--omega", "0.1"], "--omega"),
    (["single", "--rpm", "300", "--speed", "3"], "--rpm"),
    (["single", "--overlap-mm", "0.2", "--speed", "3"], "--overlap-mm"),
    (["single", *DEVICE, "--kappa", "3"], "--kappa"),
    (["single", *DEVICE, "--rho", "3"], "--rho"),
    (["single", *DEVICE, "--units", "si", "--table", "1"], "--harvester"),
    (["single", *DEVICE, "--load-kohm", "1e-5"], "--load-kohm"),
    (["single", "--harvester", "pzt5h", "--rpm", "300", "--overlap-mm", "19"], "--overlap-mm"),
    (["single", *DEVICE, "--method", "mdtm", "--modes", "1"], "--plectra"),
    (["single", *DEVICE, "--method", "exact"], "--method"),
    (["single", *DEVICE, "--modes", "0"], "--modes"),
    (["single", *DEVICE, "--modes", "10"], "--modes"),
    (["single", *DEVICE, "--circuit", "sece"], "--circuit"),
    (["single", "--speed", "3", "--modes", "2"], "--modes"),
    (["single", *DEVICE, "--plectra", "0"], "--plectra"),
    (["periodic", *DEVICE, "--revolutions", "1000000"], "--revolutions"),
    (["periodic", "--harvester", "pzt5h", "--rpm", "1e-4", "--overlap-mm", "0.2"], "--rpm"),
    (["single", "--harvester", "missing.yaml", "--rpm", "300", "--overlap-mm", "0.2"],
     "--harvester"),
    (["single", "--harvester", "pzt5h", "--rpm", "-3", "--overlap-mm", "0.2"], "--rpm"),
    (["single"], "--speed"),
    (["periodic"], "--omega"),
]


@pytest.mark.parametrize(("args", "option"), BAD)
def test_bad_device_runs_name_the_option(capsys, args, option):
    try:
        code = cli.main(args)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err, err
    assert err.startswith(f"plectrum: error: {option}") or f"argument {option}" in err, err


def test_a_device_runs_every_mode_its_beam_resolves_by_default(capsys):
    """No --modes: physical.max_modes of the file (9 for the PZT-5H bimorph), each mode's
    energy at release; --modes 1 is the paper's model, whose clamp strain is the tip's."""
    from plectrum.physical import max_modes

    device = devices.load_device(HARVESTER_DIR / "pzt5h_bimorph.yaml")
    out = _json(capsys, "single", *DEVICE, "--method", "taylor")
    assert out["modes"] == max_modes(device.harvester) == 9
    energies = out["mode_energies_at_release_uj"]
    assert len(energies) == 9 and min(energies) >= 0.0
    one = _json(capsys, "single", *DEVICE, "--method", "taylor", "--modes", "1")
    assert one["modes"] == 1 and len(one["mode_energies_at_release_uj"]) == 1
    # the clamp's curvature is tracked on the dense output: at least the sampled tip's, and
    # within the samples' spacing of it (dt = 0.1 of a period 2 pi: (0.05)^2 / 2 ~ 1e-3)
    strain = one["max_tip_displacement_mm"] * 1e-3 * clamp_strain_per_tip(device.harvester)
    assert strain <= one["max_clamp_strain"] <= strain * (1.0 + 2e-3)
    # the higher modes take part of the released energy: less reaches the load
    assert out["harvested_energy_uj"] < one["harvested_energy_uj"]


def test_design_runs_every_resolved_mode_by_default(capsys):
    grid = ["design", "--harvester", "pzt5h", "--rpm", "300,900", "--overlap-mm", "0.3",
            "--revolutions", "4", "--no-progress"]
    out = _json(capsys, *grid)
    assert out["modes"] == 9
    one = _json(capsys, *grid, "--modes", "1")
    assert one["modes"] == 1 and one["cells"] == out["cells"] == 2
    for bad in (["--modes", "0"], ["--modes", "10"]):
        assert cli.main([*grid, *bad]) == 2
        assert capsys.readouterr().err.startswith("plectrum: error: --modes")
    assert cli.main([*grid, "--circuit", "sece"]) == 2
    assert "--circuit" in capsys.readouterr().err
