"""The run options every driver and the command line share: method names, zones, tolerances.

This module imports nothing heavy (no numba, pandas or matplotlib), so ``plectrum --help``
and a bad command line answer without loading the kernels. `plectrum.kernels.contact` and
`plectrum.simulate` re-export these names where they have always been.
"""

from __future__ import annotations

__all__ = ["CIRCUIT_SUPPORT", "DEFAULT_ATOL", "DEFAULT_RTOL", "FRAGILE_MARGIN", "METHODS",
           "MODE_SUPPORT", "ZONES", "circuit_methods"]

METHODS = ("rk", "taylor", "mdtm", "exact")  # exact: gamma = 0 only (plectrum.kernels.exact)
ZONES = ("rising", "symmetric")  # the contact zone: eq. (24) rising side, eq. (25) |u| <= w_d
DEFAULT_RTOL = 1e-10  # relative tolerance of the rk and taylor steppers
DEFAULT_ATOL = 1e-12  # absolute tolerance (dimensionless state units)
# a design-map cell is fragile where a pass is decided by |delta at zone entry| / w_d below this
FRAGILE_MARGIN = 2e-3

# Which circuits each method runs, per kind of entry point: "any" (every interface circuit of
# plectrum.circuits) or "resistor" (eq. 7's load only). The one table of it: validation, the
# batch kernel, the design maps, the command line's help and the docs read it.
#   single, periodic: single_pluck, periodic_pluck (and the CLI's single, periodic, sweep)
#   batch: plectrum.periodic_cells (auto: exact where it can, taylor elsewhere)
#   map: plectrum.design's maps (auto, exact, taylor: the batch kernel; rk: a periodic run
#   per cell)
CIRCUIT_SUPPORT = {
    "single": {"rk": "any", "taylor": "any", "exact": "any", "mdtm": "resistor"},
    "periodic": {"rk": "any", "taylor": "any", "exact": "any", "mdtm": "resistor"},
    "batch": {"auto": "any", "taylor": "any", "exact": "any"},
    "map": {"auto": "any", "taylor": "any", "rk": "any", "exact": "any", "mdtm": "resistor"},
}


# Which methods run the beam's higher modes (plectrum.modes) and with which circuits; the
# others solve the one-mode model (eq. 6) only. The one table of it (validation.check_modes).
MODE_SUPPORT = {"rk": "resistor", "taylor": "resistor"}


def circuit_methods(entry: str) -> tuple[str, ...]:
    """The methods of an entry point that run every circuit (`CIRCUIT_SUPPORT`).

    Parameters
    ----------
    entry : {"single", "periodic", "batch", "map"}
        The kind of entry point [ND].

    Returns
    -------
    tuple of str
        Its methods whose support is "any", in the table's order [ND].
    """
    return tuple(m for m, which in CIRCUIT_SUPPORT[entry].items() if which == "any")
