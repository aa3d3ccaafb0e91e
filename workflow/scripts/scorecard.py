"""The scorecard: claims measured from this run's tables (no number of the paper in code)."""

import hashlib
import sys
from pathlib import Path

import yaml

from plectrum.presentation import scorecard
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
claims = yaml.safe_load(open(sm.input.claims))["claims"]
root = Path(sm.output[0]).parent  # results/tables
names = [Path(p).relative_to(root).as_posix() for p in sm.input.tables]
digest = hashlib.sha256(Path(sm.input.claims).read_bytes()).hexdigest()[:16]
write_table(scorecard.evaluate(claims, root, names), sm.output[0],
            extra={"claims": sm.params.provenance["claims"], "claims_sha256": digest})
