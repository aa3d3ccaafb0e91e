"""A map's stripes resolved: the refinement rows of one pluck map (plectrum.design.refine_map)."""

import sys

import plectrum
from plectrum import design
from plectrum.tables import read_table, write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
cfg = sm.params.design
base = plectrum.Parameters(**sm.params.base)
grid, meta = read_table(sm.input.grid)
rows = design.refine_map(base, grid, int(meta["grid"]["revolutions"]), cfg["refine"]["factor"],
                         method=cfg["method"], dt_sample=cfg["dt_sample"],
                         transient=cfg["transient"], fragile_margin=cfg["fragile_margin"],
                         **sm.params.solver)
write_table(rows, sm.output[0], params=base, method=cfg["method"],
            extra={"zone": sm.wildcards.zone, "refine": cfg["refine"],
                   "grid_best_mean_power": float(grid["mean_power"].max())})
