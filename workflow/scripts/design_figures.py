"""Every design figure from the design tables (PNG + PDF, fixed metadata)."""

import sys
from pathlib import Path

import pandas as pd

from plectrum import design
from plectrum.presentation import design_plots
from plectrum.presentation.plotting import save
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
cfg = sm.params.design
points = [tuple(p) for p in cfg["paper_points"]]


def table(path):
    df, meta = read_table(path)
    df.attrs["transient"] = cfg["transient"]
    return df, meta


tables = {Path(p).stem: table(p) for p in sm.input.maps}
maps = {meta["zone"]: df for name, (df, meta) in tables.items() if name.startswith("map_")}
load = next(df for name, (df, _) in tables.items() if name.startswith("load_"))
gmap = next(df for name, (df, _) in tables.items() if name.startswith("gamma_"))
allmaps = pd.concat(maps.values(), ignore_index=True)
every = design.optimum_per_overlap(allmaps, every_pass=True)
anyp = design.optimum_per_overlap(allmaps)
out = Path(sm.output.design_pattern_map).parent
figures = {
    "design_pattern_map": design_plots.pattern_map(maps, points),
    "design_power_map": design_plots.power_map(maps, every, points),
    "design_optimum_omega": design_plots.optimum_omega(anyp, every),
    "design_load": design_plots.load_coupling(load, read_table(sm.input.si)[0], sm.params.base),
    "design_gamma": design_plots.gamma_study(read_table(sm.input.gamma_single)[0], gmap, points),
    "design_sensitivity": design_plots.sensitivity(read_table(sm.input.sobol)[0]),
    "design_optimum": design_plots.optimum(read_table(sm.input.optimum)[0],
                                           read_table(sm.input.optimum_grid)[0]),
    "design_robust": design_plots.robust(read_table(sm.input.robust)[0],
                                         read_table(sm.input.optimum)[0]),
}
device, device_meta = read_table(sm.input.device)
band = "band_mean_power_mw" if "band_mean_power_mw" in device else "mean_power_mw"
figures["design_device"] = design_plots.si_map(device, device_meta["harvester"], band,
                                              cfg["fragile_margin"])
for name, fig in figures.items():
    save(fig, out / name)
