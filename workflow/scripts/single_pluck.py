"""One single pluck -> its time series (Parquet) with the summary in the table metadata."""

import sys

import plectrum
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # warnings and progress bars go to the job log
method = sm.params.get("method", None) or sm.wildcards.get("method", "rk")
res = plectrum.single_pluck(plectrum.Parameters(**sm.params.base), sm.params.speed,
                            t_end=sm.params.t_end, n_samples=sm.params.n_samples,
                            vary=sm.params.vary, method=method, **sm.params.solver)
write_table(res.series, sm.output[0], params=res.params, method=method,
            extra={"summary": res.summary(), "speed": res.speed})

if "contact" in sm.output.keys():
    # the contact phase on a fine grid of its own (Figs. 3a, 5a): 1001 samples to 1.2 t_geo
    from plectrum.kernels.contact import geometric_separation_time

    t_fine = 1.2 * geometric_separation_time(res.params)
    fine = plectrum.single_pluck(res.params, t_end=t_fine, n_samples=1001, method=method,
                                 **sm.params.solver)
    write_table(fine.series, sm.output.contact, params=res.params, method=method,
                extra={"summary": res.summary(), "speed": res.speed})
