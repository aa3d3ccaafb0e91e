"""Best design under limits (differential evolution + pattern search) and its grid check; the
robust optimum over a speed band beside it, with both designs' power across the band."""

import sys

import pandas as pd

import plectrum
from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
cfg = sm.params.design
c, rb = cfg["optimum"], cfg["robust"]
kw = {"method": cfg["method"], "dt_sample": cfg["dt_sample"], **sm.params.solver}
zone = cfg["zones"][0]
search = {"seed": c["seed"], "popsize": c["popsize"], "maxiter": c["maxiter"],
          "polish_step": c["polish_step"]}
res = design.best_design(base, c["bounds"], c["limits"], c["revolutions"], zone, **search, **kw)
band = {"speed_band": rb["speed_band"], "band_points": rb["band_points"]}
robust = design.best_design(base, c["bounds"],
                            {**c["limits"], "min_pluck_fraction": rb["min_pluck_fraction"]},
                            c["revolutions"], zone, **search, **band, **kw)
# (the table below: 'feasible' = the limits hold at every band point, 'nominal_feasible' = at
# the design's own speed, every pass plucking, as the nominal optimum requires)
# every design's band columns, so the table compares them on one footing
X = [[r[k] for k in design.DESIGN_VARS] for r in (res["optimum"], robust["optimum"],
                                                   res["de"], res["baseline"])]
robust_limits = {**c["limits"], "min_pluck_fraction": rb["min_pluck_fraction"]}
table = design.design_table(base, X, robust_limits, c["revolutions"], zone, **band, **kw)
table.insert(0, "design", ["optimum", "robust_optimum", "differential_evolution", "baseline"])
table["nominal_feasible"] = [bool(res["optimum"]["feasible"]), bool(robust["optimum"][
    "feasible"]), bool(res["de"]["feasible"]), bool(res["baseline"]["feasible"])]
table["gain_over_baseline"] = table["mean_power"] / res["baseline"]["mean_power"]
grid = design.grid_check(base, res["optimum"], c["bounds"], c["limits"], c["revolutions"],
                         zone, rel_width=c["grid"]["rel_width"], n=c["grid"]["n"], **kw)
profile = design.band_profile(base, {"optimum": res["optimum"],
                                     "robust_optimum": robust["optimum"]},
                              rb["speed_band"], c["revolutions"], zone,
                              n=rb["profile_points"], **kw)
extra = {"optimum": c, "robust": rb, "zone": zone, "nfev": res["nfev"], "nit": res["nit"],
         "polish_nfev": res["polish_nfev"], "message": res["message"],
         "robust_nfev": robust["nfev"], "robust_polish_nfev": robust["polish_nfev"]}
write_table(table, sm.output.optimum, params=base, method=cfg["method"], extra=extra)
write_table(grid, sm.output.grid, params=base, method=cfg["method"], extra=extra)
write_table(pd.DataFrame(profile), sm.output.robust, params=base, method=cfg["method"],
            extra=extra)
