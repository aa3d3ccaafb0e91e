"""One circuit study (plectrum.design.circuit_study), named by its output file."""

import sys
from pathlib import Path

import pandas as pd

from plectrum import design
from plectrum.circuits import SECE
from plectrum.design import circuit_study as cs
from plectrum.parameters import Parameters
from plectrum.tables import read_table, write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
cfg, zone = sm.params.circuits, sm.params.zone
base = Parameters(**sm.params.base)
study = Path(sm.output[0]).stem
voltages = design.axis_values(cfg["voltages"])
yd = cfg["diode_drop"]
kw = {"revolutions": cfg["revolutions"], "zone": zone, **sm.params.solver}
extra = {"circuits": cfg, "zone": zone}

pluck = {"t_end": cfg["t_single"], "method": cfg["method"], **sm.params.solver}
if study == "baseline_voltages":  # the bridge and SSHI against y_b at the baseline omega
    parts = []
    for kind in ("battery", "sshi"):
        q = cfg["sshi"]["inversion"]
        periodic = cs.voltage_sweep(base, {"omega": [base.omega]}, voltages, kind=kind,
                                    diode_drop=yd, inversion=q, **kw)
        one = cs.pluck_voltage_sweep(base, [base.plucking_speed], voltages, kind=kind,
                                     diode_drop=yd, inversion=q, **pluck)
        periodic[["single_pluck_energy", "single_pluck_loss"]] = one[
            ["single_pluck_energy", "single_pluck_loss"]].to_numpy()
        parts.append(periodic.assign(circuit=kind))
    write_table(pd.concat(parts, ignore_index=True), sm.output[0], params=base,
                method=cfg["method"], extra=extra)
elif study == "compare":  # every circuit at the baseline; bridge and SSHI at their best y_b
    sweep, _ = read_table(sm.input.voltages)
    circuits = cs.comparison_circuits(sweep, base, storage=cfg["storage"], sece=cfg["sece"],
                                      inversion=cfg["sshi"]["inversion"], diode_drop=yd)
    df = cs.compare(base, circuits, t_single=cfg["t_single"], method=cfg["method"], **kw)
    write_table(df, sm.output[0], params=base, method=cfg["method"], extra=extra)
elif study == "speeds":  # the bridge's (and SSHI's) best y_b for one pluck, per speed
    speeds = design.axis_values(cfg["speeds"]["omega"]) * base.R
    parts = [cs.pluck_voltage_sweep(base, speeds, voltages, kind=kind, diode_drop=yd,
                                    inversion=cfg["sshi"]["inversion"], **pluck)
             .assign(circuit=kind) for kind in ("battery", "sshi")]
    write_table(pd.concat(parts, ignore_index=True), sm.output[0], params=base,
                method=cfg["method"], extra=extra)
elif study == "gain":  # SECE and SSHI over the bridge across v_p and w_d
    df = cs.gain_map(base, design.axis_values(cfg["gain"]["omega"]),
                     design.axis_values(cfg["gain"]["w_d"]), voltages, diode_drop=yd,
                     inversion=cfg["sshi"]["inversion"], sece=SECE(**cfg["sece"]), **kw)
    write_table(df, sm.output[0], params=base, method=cfg["method"], extra=extra)
elif study == "charging":  # a harvester charging a capacitor from 0 V, in SI
    ch = cfg["charging"]
    series, summary = cs.charging(ch["harvester"], base, ch["capacitance_uf"] * 1e-6,
                                  ch["target_v"], ch["passes"], diode_drop_v=0.0,
                                  dt_sample=ch["dt_sample"], zone=zone, method=cfg["method"],
                                  **sm.params.solver)
    write_table(series, sm.output[0], params=base, method=cfg["method"],
                extra={**extra, "summary": summary})
else:
    raise SystemExit(f"unknown circuit study {study!r}")
