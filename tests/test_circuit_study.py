"""The circuit studies (plectrum.design.circuit_study) against the drivers they stand on, and
the SI mapping of the charging study against the circuit's own stored energy."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import plectrum
from plectrum import circuits as C
from plectrum import physical
from plectrum.design import circuit_study as cs

BASE = plectrum.baseline()
TOL = {"rtol": 1e-10, "atol": 1e-12}


def test_compare_rows_are_the_drivers_results():
    circuits = {"r": C.Resistor(BASE.rho), "b": C.Battery(0.2), "s": C.SECE()}
    df = cs.compare(BASE, circuits, t_single=100.0, revolutions=3, **TOL)
    assert list(df.columns) == list(cs.COMPARE_COLUMNS)
    assert df.loc[0, "relative_to_resistor"] == 1.0
    for row, circuit in zip(df.itertuples(), circuits.values(), strict=True):
        one = plectrum.single_pluck(BASE, t_end=100.0, n_samples=2, method="taylor",
                                    circuit=circuit, **TOL)
        run = plectrum.periodic_pluck(BASE, revolutions=3, method="taylor", circuit=circuit,
                                      **TOL)
        assert row.single_pluck_energy == one.harvested_energy
        assert row.mean_power == run.harvested_energy / run.stats["t_end"]
        assert row.circuit_loss == run.circuit_loss


def test_voltage_sweep_cells_equal_periodic_runs():
    omegas = [0.06, 0.12]
    df = cs.voltage_sweep(BASE, {"omega": omegas}, [0.1, 0.4], revolutions=3, kind="sshi",
                          inversion=0.6, **TOL)
    assert len(df) == 4 and set(df["voltage"]) == {0.1, 0.4}
    for r in df.itertuples():  # gamma = 0: the study's cells run the closed form (auto)
        ref = plectrum.periodic_pluck(BASE, omega=r.omega, revolutions=3, method="exact",
                                      circuit=C.SSHI(0.6, r.voltage), dt_sample=1e3, **TOL)
        assert r.harvested_energy == pytest.approx(ref.harvested_energy, rel=1e-12)
        assert r.mean_power == pytest.approx(ref.harvested_energy / ref.stats["t_end"],
                                             rel=1e-12)


def test_best_voltage_and_its_grid_edge():
    sweep = pd.DataFrame({"omega": [1, 1, 1, 2, 2, 2], "voltage": [0.1, 0.2, 0.3] * 2,
                          "mean_power": [1.0, 3.0, 2.0, 1.0, 2.0, 5.0]})
    best = cs.best_voltage(sweep)
    assert best["voltage_opt"].tolist() == [0.2, 0.3]
    assert best["at_grid_edge"].tolist() == [False, True]


def test_pluck_voltage_sweep_is_single_plucks():
    df = cs.pluck_voltage_sweep(BASE, [20.0], [0.3], t_end=80.0, **TOL)
    ref = plectrum.single_pluck(BASE, 20.0, t_end=80.0, n_samples=2, method="taylor",
                                circuit=C.Battery(0.3), **TOL)
    assert df["single_pluck_energy"].iloc[0] == ref.harvested_energy
    assert df["omega"].iloc[0] == pytest.approx(20.0 / BASE.R)


def test_gain_map_is_the_best_over_the_voltage_grid():
    volts = [0.05, 0.2, 0.8]
    df = cs.gain_map(BASE, [0.08, 0.15], [2.0, 3.0], volts, revolutions=3, inversion=0.7,
                     sece=C.SECE(), **TOL)
    assert len(df) == 4
    sweep = cs.voltage_sweep(BASE, {"omega": df["omega"].to_numpy(),
                                    "w_d": df["w_d"].to_numpy()}, volts, revolutions=3, **TOL)
    best = sweep.groupby(["omega", "w_d"], sort=False)["mean_power"].max().to_numpy()
    np.testing.assert_array_equal(df["bridge_power"].to_numpy(), best)
    np.testing.assert_allclose(df["sece_gain"], df["sece_power"] / df["bridge_power"])
    assert df["speed"].tolist() == (df["omega"] * BASE.R).tolist()


def test_charging_in_si_matches_the_circuit_energy():
    series, summary = cs.charging("1", BASE, 10e-6, 3.3, 2, dt_sample=0.05, **TOL)
    params, scales = physical.si_model("1", BASE)
    c = C.from_si("storage", physical.circuit_scales(scales), capacitance_ratio=10e-6,
                  load=np.inf)
    run = plectrum.periodic_pluck(params, revolutions=2, method="taylor", circuit=c,
                                  dt_sample=0.05, **TOL)
    stored = run.electrical_state["stored_energy"]  # c_s y_s^2 / (2 theta_e)
    joules = scales.energy(stored, params.rho, params.theta_e)  # the load energy's scale
    assert series["stored_energy_uj"].iloc[-1] == pytest.approx(joules * 1e6, rel=1e-12)
    assert summary["final_voltage_v"] == pytest.approx(
        run.electrical_state["storage_voltage"] * scales.V, rel=1e-12)
    t = summary["time_to_target_s"]
    assert np.isfinite(t)
    assert np.interp(t, series["t_s"], series["storage_voltage_v"]) == pytest.approx(3.3,
                                                                                    rel=1e-9)
    assert summary["capacitance_ratio"] == pytest.approx(
        10e-6 / scales.modal.capacitance_f, rel=1e-12)


@pytest.fixture(scope="module")
def baseline_comparison():
    """config/config.yaml's circuits block computed the way `snakemake circuits` does: the
    comparison table (by circuit) and the config."""
    from pathlib import Path

    import yaml

    from plectrum import design

    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    c, base = cfg["circuits"], plectrum.Parameters(**cfg["baseline"])
    volts = design.axis_values(c["voltages"])
    kw = {"method": c["method"], **cfg["solver"]}
    sweep = pd.concat([cs.pluck_voltage_sweep(base, [base.plucking_speed], volts, kind=k,
                                              diode_drop=c["diode_drop"], t_end=c["t_single"],
                                              inversion=c["sshi"]["inversion"], **kw)
                       .assign(circuit=k) for k in ("battery", "sshi")])
    circuits = cs.comparison_circuits(sweep, base, storage=c["storage"], sece=c["sece"],
                                      inversion=c["sshi"]["inversion"],
                                      diode_drop=c["diode_drop"])
    df = cs.compare(base, circuits, t_single=c["t_single"], revolutions=c["revolutions"],
                    zone=cfg["periodic"]["zone"], **kw).set_index("circuit")
    return df, c, sweep


def _comparison_phrases(df, c):
    """(one pluck's energy, the periodic mean power), each over the resistor's."""
    one = df["single_pluck_energy"] / df.loc["resistor", "single_pluck_energy"]
    return one, df["relative_to_resistor"]


def test_readme_states_the_baseline_circuit_comparison(baseline_comparison):
    """The README's circuit finding, recomputed from config/config.yaml's circuits block the
    way `snakemake circuits` computes it (each number to the digits quoted)."""
    import re
    from pathlib import Path

    df, c, _ = baseline_comparison
    root = Path(__file__).resolve().parents[1]
    text = " ".join((root / "README.md").read_text().split("**Interface circuits**")[1]
                    .split("## ")[0].split())
    one, _ = _comparison_phrases(df, c)
    quoted = {f"{one['sece']:.2f}× the resistor's energy into SECE",
              f"{one['sshi']:.2f}× into SSHI (q = {c['sshi']['inversion']:g})",
              f"{one['battery']:.2f}× into a diode bridge",
              f"{one['storage']:.2f}× into a storage capacitor (c_s = "
              f"{c['storage']['capacitance_ratio']:g}, ρ_s = {c['storage']['load']:g})",
              f"Over {c['revolutions']} passes from rest",
              f"SSHI ({df.loc['sshi', 'relative_to_resistor']:.2f}×)",
              f"SECE ({df.loc['sece', 'relative_to_resistor']:.2f}×)",
              f"bridge ({df.loc['battery', 'relative_to_resistor']:.2f}×)",
              f"capacitor ({df.loc['storage', 'relative_to_resistor']:.2f}×)",
              f"({df.loc['resistor', 'n_plucked']} of {df.loc['resistor', 'passes']} with the "
              "resistor", f"{df.loc['battery', 'n_plucked']} with the bridge",
              f"{df.loc['sshi', 'n_plucked']} with SSHI"}
    missing = sorted(q for q in quoted if q not in text)
    assert not missing, (missing, text)
    assert len(re.findall(r"\d+\.\d+×", text)) == 8  # no number the test does not check


def test_design_page_states_the_same_comparison(baseline_comparison):
    """docs/design.md's one-pluck and periodic bullets: the same comparison, to the digits
    quoted (the resistor's energy and the bridge's best voltage too)."""
    from pathlib import Path

    df, c, sweep = baseline_comparison
    root = Path(__file__).resolve().parents[1]
    page = " ".join((root / "docs/design.md").read_text().split())
    one, rel = _comparison_phrases(df, c)
    y_b = float(cs.best_voltage(sweep[sweep["circuit"] == "battery"],
                                quantity="single_pluck_energy")["voltage_opt"].iloc[0])
    quoted = {f"SECE {one['sece']:.2f}×, SSHI (q = {c['sshi']['inversion']:g}) "
              f"{one['sshi']:.2f}×",
              f"(c_s = {c['storage']['capacitance_ratio']:g}, ρ_s = {c['storage']['load']:g}) "
              f"{one['storage']:.2f}×",
              f"(y_b = {y_b:.3g}) {one['battery']:.2f}× the resistor's "
              f"{df.loc['resistor', 'single_pluck_energy']:.0f}",
              f"({c['revolutions']} passes from rest) reorders them: SSHI {rel['sshi']:.2f}×, "
              f"SECE {rel['sece']:.2f}×, the bridge {rel['battery']:.2f}×, the capacitor "
              f"{rel['storage']:.2f}×",
              f"({df.loc['resistor', 'n_plucked']} of {df.loc['resistor', 'passes']} with the "
              f"resistor, {df.loc['battery', 'n_plucked']} with the bridge, "
              f"{df.loc['sece', 'n_plucked']} with SECE, {df.loc['sshi', 'n_plucked']} with SSHI)"}
    missing = sorted(q for q in quoted if q not in page)
    assert not missing, missing


def test_design_page_states_the_speed_and_charging_findings():
    """docs/design.md's best-voltage-per-speed sentence and its SI charging bullet, computed
    from config/config.yaml the way `snakemake circuits` computes its speeds and charging
    tables (to the digits quoted)."""
    from pathlib import Path

    import yaml

    from plectrum import design

    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    c, base = cfg["circuits"], plectrum.Parameters(**cfg["baseline"])
    page = " ".join((root / "docs/design.md").read_text().split())

    speeds = design.axis_values(c["speeds"]["omega"]) * base.R
    sweep = cs.pluck_voltage_sweep(base, speeds, design.axis_values(c["voltages"]),
                                   kind="battery", diode_drop=c["diode_drop"],
                                   t_end=c["t_single"], method=c["method"], **cfg["solver"])
    best = cs.best_voltage(sweep.assign(circuit="battery"), ("circuit", "omega", "speed"),
                           "single_pluck_energy").sort_values("speed")
    top = best[best["voltage_opt"] == best["voltage_opt"].max()]["speed"]
    last = best.iloc[-1]
    peak = best.loc[best["single_pluck_energy"].idxmax(), "speed"]
    speed_text = (f"rises with the plucking speed to {best['voltage_opt'].max():.3g} at v_p = "
                  f"{top.min():g}–{top.max():g} and falls to {last['voltage_opt']:.3g} at v_p "
                  f"= {last['speed']:g} (the energy of one pluck at the best voltage peaks near "
                  f"v_p = {peak:g})")

    ch = c["charging"]
    _, s = cs.charging(ch["harvester"], base, ch["capacitance_uf"] * 1e-6, ch["target_v"],
                       ch["passes"], diode_drop_v=0.0, dt_sample=ch["dt_sample"],
                       zone=cfg["periodic"]["zone"], method=c["method"], **cfg["solver"])
    first = ("(within the first pluck) " if s["time_to_target_s"] < s["pass_period_s"]
             else "")
    charging_text = (f"the Table {ch['harvester']} harvester at the baseline rotation rate "
                     f"({s['rpm']:.0f} rpm) charges a {ch['capacitance_uf']:g} µF capacitor "
                     f"from 0 V to {ch['target_v']:g} V in {s['time_to_target_s'] * 1e3:.1f} ms "
                     f"{first}and to {s['final_voltage_v']:.0f} V in {ch['passes']} passes")
    missing = [t for t in (speed_text, charging_text) if t not in page]
    assert not missing, missing


def test_design_page_states_the_gain_map():
    """docs/design.md's v_p x w_d bullet, from config/config.yaml's gain block the way
    `snakemake circuits` computes its gain table (~20-35 s: 180 cells of periodic runs)."""
    from pathlib import Path

    import yaml

    from plectrum import design

    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    c, base = cfg["circuits"], plectrum.Parameters(**cfg["baseline"])
    page = " ".join((root / "docs/design.md").read_text().split())
    gain = cs.gain_map(base, design.axis_values(c["gain"]["omega"]),
                       design.axis_values(c["gain"]["w_d"]), design.axis_values(c["voltages"]),
                       diode_drop=c["diode_drop"], inversion=c["sshi"]["inversion"],
                       sece=C.SECE(**c["sece"]), revolutions=c["revolutions"],
                       zone=cfg["periodic"]["zone"], **cfg["solver"])
    stats = {}
    for key in ("sece_gain", "sshi_gain"):
        g = gain[key].replace([np.inf, -np.inf], np.nan).dropna()
        stats[key] = (len(g), 100.0 * float((g > 1.0).mean()), float(g.median()))
    (n, sshi_share, sshi_median), (_, sece_share, sece_median) = (stats["sshi_gain"],
                                                                 stats["sece_gain"])
    text = (f"SSHI beats the bridge in {sshi_share:.0f} % of the {n} cells (median "
            f"{sshi_median:.2g}×), SECE in {sece_share:.0f} % (median {sece_median:.2g}×)")
    assert text in page, text
