"""One harvester table -> its dimensional and dimensionless parameters (one row, CSV)."""

import sys

import pandas as pd

import plectrum
from plectrum import physical
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
report = physical.parameter_report(sm.wildcards.table, base,
                                   length_scale=sm.params.length_scale)
write_table(pd.DataFrame([report]), sm.output[0], params=base, method="stepped-beam determinant",
            extra={"table": sm.wildcards.table})
