"""A sweep of single plucks over plucking speed or overlap -> CSV (one row per pluck)."""

import sys

import numpy as np

import plectrum
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # warnings and progress bars go to the job log
g = sm.params.grid
grid = np.linspace(g["min"], g["max"], g["n"])
base = plectrum.Parameters(**sm.params.base)
kw = {{"speed": "speeds", "w_d": "overlaps"}[sm.params.axis]: grid}  # pluck_sweep's keywords
table = plectrum.simulate.pluck_sweep(base, t_end=sm.params.t_end, vary=sm.params.vary,
                                      progress=True, **kw, **sm.params.solver)
extra = {"axis": sm.params.axis}
if sm.params.axis != "speed":  # the fixed plucking speed: a scenario parameter claims name
    extra["speed"] = base.R * base.omega
write_table(table, sm.output[0], params=base, method="rk", extra=extra)
