"""Periodic plucking -> time series (Parquet) and the per-pass table (CSV)."""

import sys

import plectrum
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # warnings and progress bars go to the job log
case = sm.params.case
res = plectrum.periodic_pluck(plectrum.Parameters(**sm.params.base), omega=case["omega"],
                              revolutions=case["revolutions"], zone=sm.params.zone,
                              dt_sample=sm.params.dt_sample, **sm.params.solver)
extra = {"summary": res.summary(), "zone": res.zone, "revolutions": case["revolutions"]}
write_table(res.series, sm.output.series, params=res.params, method=res.method, extra=extra)
write_table(res.passes, sm.output.passes, params=res.params, method=res.method,
            extra=extra)
