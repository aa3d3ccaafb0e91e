"""Gather the chunks of one design map (in chunk order) into one table."""

import sys

from plectrum import design
from plectrum.tables import read_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
parts = [read_table(p) for p in sm.input]
design.write_gathered([df for df, _ in parts], parts[0][1], sm.output[0])
