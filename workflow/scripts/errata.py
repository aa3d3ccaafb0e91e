"""E2-E6: the simulations behind the errata section of the report."""

import sys

import plectrum
from plectrum.replication import errata
from plectrum.tables import write_table

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
base = plectrum.Parameters(**sm.params.base)
e, solver = sm.params.errata, sm.params.solver
tables = {
    "zone_comparison": errata.zone_comparison(base, e["zone_cases"], **solver),
    "phase_comparison": errata.phase_comparison(base, **solver),
    "laplace_coefficients": errata.laplace_coefficients(base, e["laplace_speed"]),
    "speed_parametrisation": errata.speed_parametrisation(base, sm.params.speeds, **solver),
    "critical_overlap": errata.critical_overlap(base, e["overlap_speeds"], **solver),
}
for name, table in tables.items():
    write_table(table, sm.output[name], params=base, method="rk")
