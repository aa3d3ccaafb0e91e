"""Error study of the paper's method -> long error table (Parquet) and horizons (CSV)."""

import sys

import plectrum
from plectrum.replication.accuracy import error_study, usable_horizon
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
st = sm.params.study
base = plectrum.Parameters(**sm.params.base)
table = error_study(base, sm.params.speed, t_end=st["t_end"], n_samples=st["n_samples"],
                    gammas=st["gammas"], pade_orders=st["pade_orders"])
meta = {"speed": sm.params.speed, "study": st}
write_table(table, sm.output.errors, params=base, method="mdtm,taylor vs rk", extra=meta)
write_table(usable_horizon(table, st["horizon_fraction"]), sm.output.horizons, params=base,
            method="mdtm,taylor vs rk", extra=meta)
