"""Best design under limits (differential evolution + pattern search) and its grid check."""

import sys

import pandas as pd

import plectrum
from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
cfg = sm.params.design
c = cfg["optimum"]
kw = {"method": cfg["method"], "dt_sample": cfg["dt_sample"], **sm.params.solver}
zone = cfg["zones"][0]
res = design.best_design(base, c["bounds"], c["limits"], c["revolutions"], zone,
                         seed=c["seed"], popsize=c["popsize"], maxiter=c["maxiter"],
                         polish_step=c["polish_step"], **kw)
table = pd.DataFrame([res["optimum"], res["de"], res["baseline"]])
table.insert(0, "design", ["optimum", "differential_evolution", "baseline"])
table["gain_over_baseline"] = table["mean_power"] / res["baseline"]["mean_power"]
grid = design.grid_check(base, res["optimum"], c["bounds"], c["limits"], c["revolutions"],
                         zone, rel_width=c["grid"]["rel_width"], n=c["grid"]["n"], **kw)
extra = {"optimum": c, "zone": zone, "nfev": res["nfev"], "nit": res["nit"],
         "polish_nfev": res["polish_nfev"], "message": res["message"]}
write_table(table, sm.output.optimum, params=base, method=cfg["method"], extra=extra)
write_table(grid, sm.output.grid, params=base, method=cfg["method"], extra=extra)
