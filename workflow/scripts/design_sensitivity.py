"""Sobol sensitivity of mean power and energy per pluck (SALib)."""

import sys

import plectrum
from plectrum import design
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
cfg = sm.params.design
c = cfg["sensitivity"]
indices, samples = design.sobol_indices(
    base, c["ranges"], c["n_base"], c["revolutions"], cfg["zones"][0], seed=c["seed"],
    num_resamples=c["num_resamples"], conf_level=c["conf_level"], method="taylor",
    dt_sample=cfg["dt_sample"], **sm.params.solver)
extra = {"sensitivity": c, "zone": cfg["zones"][0], "n_runs": len(samples)}
write_table(indices, sm.output.indices, params=base, method="taylor", extra=extra)
write_table(samples, sm.output.samples, params=base, method="taylor", extra=extra)
