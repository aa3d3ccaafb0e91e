"""Issue 22: robust designs, fragile and unconverged cells, maps that resolve their stripes,
harvester and device files in SI, clamp strain, and the design command.

Small grids and few passes; every reference is an explicit computation of its own (runs at the
band points, an independent scipy run for the entry states, a 10x finer grid, literals of the
paper's tables, the uniform-beam formulas)."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

import plectrum
from plectrum import design, physical
from plectrum.cli import main
from plectrum.design import devices
from plectrum.physical import Harvester, Layer
from tests.oracle import passes, scipy_run

BASE = plectrum.baseline()


# --- the speed band ---------------------------------------------------------------------------


def test_band_columns_equal_explicit_runs_at_the_band_points():
    b, n = 0.05, 5
    cells = {"omega": [0.05, 0.12], "w_d": [3.0, 5.0]}
    df = design.evaluate_cells(BASE, cells, 8, speed_band=b, band_points=n)
    s = np.linspace(-b, b, n)
    for i in range(2):
        om, wd = cells["omega"][i], cells["w_d"][i]
        runs = [plectrum.periodic_pluck(BASE.replace(omega=om * (1 + si), w_d=wd),
                                        revolutions=8, method="exact") for si in s]
        power = [r.harvested_energy / r.stats["t_end"] for r in runs]
        row = df.iloc[i]
        assert row["band_mean_power"] == pytest.approx(np.mean(power), rel=1e-10)
        assert row["band_min_power"] == pytest.approx(np.min(power), rel=1e-10)
        assert row["band_max_contact_force"] == pytest.approx(
            max(r.passes["max_contact_force"].max() for r in runs), rel=1e-10)
        assert row["band_min_pluck_fraction"] == min(len(r.plucked_passes) / 8 for r in runs)
        # the nominal columns are the cell's own run (s = 0 is the middle band point)
        assert row["omega"] == om
        assert row["mean_power"] == pytest.approx(power[n // 2], rel=1e-14)
    # an even count has no s = 0: the nominal cells run apart and agree all the same
    even = design.evaluate_cells(BASE, cells, 8, speed_band=b, band_points=4)
    np.testing.assert_allclose(even["mean_power"], df["mean_power"], rtol=1e-14)


@pytest.mark.parametrize(("band", "points", "field"), [(0.6, 9, "speed_band"),
                                                       (-0.1, 9, "speed_band"),
                                                       (math.nan, 9, "speed_band"),
                                                       (0.05, 1, "band_points"),
                                                       (0.05, 2.5, "band_points")])
def test_bad_bands_are_refused(band, points, field):
    with pytest.raises(plectrum.ParameterError, match=field):
        design.band_offsets(band, points)


# --- fragility and convergence --------------------------------------------------------------


def test_entry_margin_against_an_independent_run():
    om, wd, n = 0.085, 3.0, 8
    row = design.evaluate_cells(BASE, {"omega": [om], "w_d": [wd]}, n).iloc[0]
    p = BASE.replace(omega=om, w_d=wd)
    zp = passes(p.R, p.omega, p.phi0, p.w_d, "rising", n)
    d = {k: getattr(p, k) for k in ("eta", "gamma", "kappa", "R", "omega", "phi0", "rho",
                                    "theta_e")}
    entries = np.array([a for a, _ in zp])
    _, x_entry, _ = scipy_run(d, zp, zp[-1][1] + 1.0, entries)
    u_entry = p.R * np.sin(p.omega * entries + p.phi0)  # 0 on the rising side, up to round-off
    margin = np.min(np.abs(u_entry - x_entry)[1:]) / wd
    assert 1e-3 < margin < 1.0  # a case whose margin is not round-off
    assert row["entry_margin"] == pytest.approx(margin, rel=1e-6)
    assert not row["fragile"]


def test_a_pass_decided_at_round_off_is_fragile():
    # omega = 0.005: pass 2 fails because the beam sits 5e-7 below the plectrum's entry
    row = design.evaluate_cells(BASE, {"omega": [0.005], "w_d": [3.0]}, 6).iloc[0]
    assert row["entry_margin"] < 1e-5 and row["fragile"]


def test_a_chaotic_cell_is_unconverged_and_a_regular_one_converged():
    b = plectrum.baseline(gamma=0.05, rho=2.5, theta_e=0.06)
    df = design.evaluate_cells(b, {"omega": [0.1666, 0.1], "w_d": [3.3, 3.0]}, 30,
                               check=True)
    assert df["converged"].tolist() == [False, True]
    # the recomputation disagrees by percents, not by round-off
    assert abs(df["check_mean_power"][0] / df["mean_power"][0] - 1) > 1e-3
    # gamma = 0: exact against taylor at rtol 1e-12
    lin = design.evaluate_cells(BASE, {"omega": [0.05, 0.17], "w_d": [3.0, 3.0]}, 10,
                                check=True)
    assert lin["converged"].all()
    np.testing.assert_allclose(lin["check_mean_power"], lin["mean_power"], rtol=1e-6)


LIMITS = {"max_contact_force": 600.0, "max_displacement": 40.0}
BOUNDS = {"omega": [0.03, 0.1], "w_d": [2.0, 6.0], "rho": [0.5, 5.0]}


def test_the_robust_optimum_is_converged_and_feasible_across_its_band():
    res = design.best_design(BASE, BOUNDS, {**LIMITS, "min_pluck_fraction": 0.0}, 12,
                             popsize=6, maxiter=4, polish_iter=10, speed_band=0.05,
                             band_points=5)
    opt = res["optimum"]
    assert bool(opt["converged"]) and bool(opt["band_converged"]) and bool(opt["feasible"])
    assert opt["objective"] == opt["band_mean_power"]
    assert opt["band_max_contact_force"] <= LIMITS["max_contact_force"]
    # the robust optimum's own band, recomputed explicitly
    s = np.linspace(-0.05, 0.05, 5)
    p = [plectrum.periodic_pluck(BASE.replace(omega=opt["omega"] * (1 + si), w_d=opt["w_d"],
                                              rho=opt["rho"]), revolutions=12, method="exact")
         for si in s]
    assert opt["band_mean_power"] == pytest.approx(
        np.mean([r.harvested_energy / r.stats["t_end"] for r in p]), rel=1e-10)


def test_the_optimiser_refuses_to_return_an_unconverged_design():
    with pytest.raises(plectrum.SimulationError, match="feasible, converged"):
        design.best_design(BASE, BOUNDS, {"max_contact_force": 1e-3, "max_displacement": 1e-3},
                           6, popsize=4, maxiter=2, polish_iter=2)


# --- maps that resolve their stripes --------------------------------------------------------


def test_refined_best_is_within_one_percent_of_a_ten_times_finer_grid():
    omega = np.linspace(0.005, 0.3, 30)
    fine = np.linspace(0.005, 0.3, 291)
    wd = [3.0, 8.0]
    coarse = design.pluck_map(BASE, omega, wd)
    refined = design.refine_map(BASE, coarse)
    best_fine = design.pluck_map(BASE, fine, wd)["mean_power"].max()
    best = max(coarse["mean_power"].max(), refined["mean_power"].max())
    assert best >= 0.99 * best_fine
    assert coarse["mean_power"].max() < 0.9 * best_fine  # the coarse map alone aliases
    assert refined["refined"].all()
    # refinement points are the finer grid's own points, inside differing intervals only
    assert np.isin(np.round(refined["omega"], 12), np.round(fine, 12)).all()


# --- harvester files ------------------------------------------------------------------------

# The paper's Tables 1 and A1 as literals (SI), the values the library used before the files
TABLE_1 = Harvester("1", Layer(48.8e-3, 12.7e-3, 0.60e-3, 7640.0, 167e9),
                    Layer(13.2e-3, 12.7e-3, 0.277e-3, 7520.0, 46e9), 10.8, 25.1e-9)
TABLE_A1 = Harvester("A1", Layer(56.8e-3, 10.5e-3, 0.6e-3, 8363.0, 75e9),
                     Layer(46.4e-3, 6.5e-3, 0.2e-3, 7488.0, 40e9), 186e-12 * 40e9, 19.52e-9)


@pytest.mark.parametrize(("name", "literal"), [("1", TABLE_1), ("A1", TABLE_A1)])
def test_table_files_reproduce_the_parameter_tables(name, literal):
    from_file = physical.parameter_report(physical.load_harvester(name), BASE)
    expected = physical.parameter_report(literal, BASE)
    for key, value in expected.items():
        if key in ("natural_frequency_fe_hz", "fe_relative_difference"):
            # the finite-element cross-check: its stiffness matrix's condition number (~1e9)
            # turns the files' last-digit rounding (48.8 * 1e-3 vs 48.8e-3) into ~1e-7
            assert from_file[key] == pytest.approx(value, rel=1e-6, abs=1e-6), key
        elif isinstance(value, float):
            assert from_file[key] == pytest.approx(value, rel=1e-12, abs=0.0), key


def test_cli_params_with_a_harvester_file_gives_the_table_numbers(capsys):
    path = physical.HARVESTER_DIR / "table_1.yaml"
    assert main(["params", "--harvester", str(path), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert main(["params", "--table", "1", "--json"]) == 0
    want = json.loads(capsys.readouterr().out)
    for key in ("natural_frequency_hz", "rho", "theta_e", "eta", "kappa", "capacitance_f",
                "coupling_n_per_v", "plectrum_radius_m", "load_ohm"):
        assert got[key] == pytest.approx(want[key], rel=1e-12), key


def _file(**edits):
    data, _ = physical.read_yaml("pzt5h")
    data = copy.deepcopy(data)
    for path, value in edits.items():
        node = data
        *parents, leaf = path.split("__")
        for p in parents:
            node = node[p]
        if value is KeyError:
            del node[leaf]
        else:
            node[leaf] = value
    return data


BAD_FILES = [
    ({"piezo__thickness_mm": -0.1}, "piezo.thickness_mm"),
    ({"piezo__thickness_mm": "thin"}, "piezo.thickness_mm"),
    ({"substrate__density_kg_m3": KeyError}, "substrate.density_kg_m3"),
    ({"substrate__colour": "red"}, "substrate.colour"),
    ({"layers": 3}, "layers"),
    ({"damping_ratio": 1.5}, "damping_ratio"),
    ({"piezo__e31_c_m2": 10.0}, "e31_c_m2|d31_pm_v"),
    ({"piezo__eps33t_relative": KeyError}, "eps33_nf_m|eps33t_relative"),
    ({"piezo__eps33t_relative": 1.0}, "eps33t_relative"),
    ({"piezo__length_mm": 50.0}, "piezo.length"),
    ({"rotor__plectra": 0}, "rotor.plectra"),
    ({"rotor__rpm": [500.0, 100.0]}, "rotor.rpm"),
    ({"rotor__contact_stiffness_n_m": 1e4}, "kappa|contact_stiffness_n_m"),
    ({"limits__max_strain": -1.0}, "limits.max_strain"),
    ({"limits__max_stress": 1.0}, "limits.max_stress"),
    ({"load_kohm": 0.0}, "load_kohm"),
    ({"surname": "x"}, "surname"),
]


@pytest.mark.parametrize(("edits", "field"), BAD_FILES)
def test_bad_device_files_are_refused_naming_the_field(edits, field):
    with pytest.raises(plectrum.ParameterError) as err:
        devices.load_device(_file(**edits))
    assert field in str(err.value)


def test_the_cli_names_the_file_and_field(tmp_path, capsys):
    import yaml

    bad = tmp_path / "mine.yaml"
    bad.write_text(yaml.safe_dump(_file(piezo__width_mm=0)))
    assert main(["design", "--harvester", str(bad), "--rpm", "100:200:2",
                 "--overlap-mm", "0.1:0.2:2"]) == 2
    err = capsys.readouterr().err
    assert "--harvester" in err and "mine.yaml.piezo.width_mm" in err


# --- strain and SI ------------------------------------------------------------------------


def test_clamp_strain_of_a_uniform_cantilever():
    # piezo over the whole length: one uniform section of total thickness h
    h = Harvester("uniform", Layer(40e-3, 10e-3, 0.2e-3, 8000.0, 100e9),
                  Layer(40e-3, 10e-3, 0.15e-3, 7800.0, 60e9), 10.0, 20e-9)
    L, h_tot, tip = 40e-3, 0.2e-3 + 2 * 0.15e-3, 1e-3
    static = physical.clamp_strain_per_tip(h, "static") * tip
    assert static == pytest.approx(3 * h_tot * tip / (2 * L**2), rel=1e-12)
    mode = physical.clamp_strain_per_tip(h, "mode") * tip
    assert mode == pytest.approx(physical.UNIFORM_ROOT**2 * h_tot * tip / (2 * L**2), rel=1e-6)


def test_si_design_map_converts_every_column():
    dev = devices.load_device("pzt5h")
    df = devices.si_design_map(dev, [300.0, 600.0], [0.2], revolutions=6)
    p, sc = devices.device_model(dev, 600.0, 0.2)
    assert p.n_plectra == 4 and df["plectra"].eq(4).all()
    row = df.iloc[1]
    run = plectrum.periodic_pluck(p, revolutions=6, method="exact")
    joules = sc.energy(run.harvested_energy, p.rho, p.theta_e)
    assert row["mean_power_mw"] == pytest.approx(joules / (run.stats["t_end"] * sc.T) * 1e3,
                                                 rel=1e-10)
    assert row["power_density_mw_cm3"] == pytest.approx(row["mean_power_mw"] / dev.volume_cm3)
    K = sc.modal.modal_stiffness_n_per_m
    assert row["max_contact_force_n"] == pytest.approx(
        run.passes["max_contact_force"].max() * K * sc.W, rel=1e-10)
    assert row["peak_strain"] == pytest.approx(
        row["max_tip_displacement_mm"] * 1e-3 * physical.clamp_strain_per_tip(dev.harvester))
    lim = dev.limits
    assert row["feasible"] == (row["max_contact_force_n"] <= lim.max_contact_force_n
                               and row["max_tip_displacement_mm"]
                               <= lim.max_tip_displacement_mm
                               and row["peak_strain"] <= lim.max_strain)
    # W only sets units: a different length scale gives the same SI map
    other = devices.si_design_map(dev, [300.0, 600.0], [0.2], revolutions=6,
                                  length_scale=5e-5)
    np.testing.assert_allclose(other["mean_power_mw"], df["mean_power_mw"], rtol=1e-9)


def test_design_command_end_to_end(tmp_path, capsys):
    out, plot = tmp_path / "map.csv", tmp_path / "map.png"
    assert main(["design", "--harvester", "pzt5h", "--rpm", "100:600:4", "--overlap-mm",
                 "0.05:0.3:3", "--speed-band", "0.05", "--band-points", "3",
                 "--revolutions", "8", "--out", str(out), "--plot", str(plot), "--json",
                 "--no-progress", "--check"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["cells"] == 12 and out.exists() and plot.stat().st_size > 10_000
    assert summary["unconverged"] == 0
    from plectrum.tables import read_table

    table, _ = read_table(out)
    assert {"band_mean_power_mw", "peak_strain", "fragile"} <= set(table.columns)
    if summary["best_rpm"] is not None:
        ok = table[table["feasible"]]
        assert summary["best_band_mean_power_mw"] == pytest.approx(
            ok["band_mean_power_mw"].max())
    for argv, option in ((["--rpm", "-5:10:2"], "--rpm"), (["--speed-band", "0.7"],
                                                            "--speed-band"),
                         (["--plectra", "400"], "--plectra"),
                         (["--overlap-mm", "30:40:2"], "--overlap-mm")):
        args = {"--rpm": "100:600:2", "--overlap-mm": "0.1:0.2:2"}
        args.update(dict(zip(argv[::2], argv[1::2], strict=True)))
        flat = [f"{k}={v}" for k, v in args.items()]
        assert main(["design", "--harvester", "pzt5h", *flat]) == 2
        assert option in capsys.readouterr().err


def test_sweep_omegas_with_overlaps_is_the_pluck_map(tmp_path):
    out = tmp_path / "map.csv"
    assert main(["sweep", "--omegas", "0.05,0.17", "--overlaps", "3", "--revolutions", "5",
                 "--method", "taylor", "--out", str(out), "--no-progress"]) == 0
    from plectrum.tables import read_table

    got, _ = read_table(out)
    want = design.pluck_map(BASE, [0.05, 0.17], [3.0], 5, method="taylor")
    assert got["plucked_passes"].tolist() == want["plucked_passes"].tolist() == ["1,3,5", "1"]


# --- sampled max |x| at gamma > 0 ----------------------------------------------------------


def test_sampled_max_displacement_at_gamma_above_zero():
    b = plectrum.baseline(gamma=0.01)
    cells = {"omega": [0.0456, 0.1, 0.3], "w_d": [0.75, 3.0, 7.5]}
    ref = design.simulate_cells(b, cells, 30, method="taylor", dt_sample=0.005)
    used = design.simulate_cells(b, cells, 30, method="taylor")  # dt_sample = 0.1
    fine = design.simulate_cells(b, cells, 30, method="taylor", dt_sample=0.02)
    np.testing.assert_allclose(used["max_displacement"], ref["max_displacement"], rtol=3e-4)
    np.testing.assert_allclose(fine["max_displacement"], ref["max_displacement"], rtol=1e-5)


@pytest.mark.parametrize("passes_", [1, 4, 12, 30])
def test_vectorised_patterns_equal_the_per_row_rules(passes_):
    rng = np.random.default_rng(passes_)
    P = rng.random((400, passes_)) < 0.5
    P[:100] = np.resize([True, False, False], (100, passes_))
    P[100:150] = True
    P[150:200] = False
    P[200:300] = np.resize([True, True, False, True, False], (100, passes_))
    names, periods = design.classify_patterns(P, 10)
    assert names == [design.classify_pattern(r, 10) for r in P]
    tail = [design.pattern_period(r[design.maps.transient_passes(passes_, 10):]) for r in P]
    assert periods.tolist() == tail
    assert design.plucked_pass_strings(P) == [",".join(str(j + 1) for j in np.flatnonzero(r))
                                              for r in P]
