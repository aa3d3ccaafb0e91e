"""The scorecard: claims measured from the cached tables (no number of the paper in code)."""

import sys
from pathlib import Path

import yaml

from plectrum import scorecard
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
claims = yaml.safe_load(open(sm.input.claims))["claims"]
root = Path(sm.output[0]).parent  # results/tables
write_table(scorecard.evaluate(claims, root), sm.output[0],
            extra={"claims": sm.input.claims})
