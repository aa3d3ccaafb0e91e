"""The run options every driver and the command line share: method names, zones, tolerances.

This module imports nothing heavy (no numba, pandas or matplotlib), so ``plectrum --help``
and a bad command line answer without loading the kernels. `plectrum.kernels.contact` and
`plectrum.simulate` re-export these names where they have always been.
"""

from __future__ import annotations

__all__ = ["DEFAULT_ATOL", "DEFAULT_RTOL", "FRAGILE_MARGIN", "METHODS", "ZONES"]

METHODS = ("rk", "taylor", "mdtm", "exact")  # exact: gamma = 0 only (plectrum.kernels.exact)
ZONES = ("rising", "symmetric")  # the contact zone: eq. (24) rising side, eq. (25) |u| <= w_d
DEFAULT_RTOL = 1e-10  # relative tolerance of the rk and taylor steppers
DEFAULT_ATOL = 1e-12  # absolute tolerance (dimensionless state units)
# a design-map cell is fragile where a pass is decided by |delta at zone entry| / w_d below this
FRAGILE_MARGIN = 2e-3
