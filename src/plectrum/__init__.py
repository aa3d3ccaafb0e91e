"""plectrum: a plucked piezoelectric energy harvester (Sensors 2023, 23(13), 5978).

Quick use::

    import plectrum
    res = plectrum.single_pluck(plectrum.baseline(), speed=24.0)
    res.separation_time, res.impulse, res.rms_voltage
"""

__version__ = "0.1.0"

import os as _os
from pathlib import Path as _Path

# One numba cache per checkout: a source checkout (src/ layout) caches its compiled kernels in
# <checkout>/.numba_cache, as make and Snakemake do, instead of numba's default
# src/plectrum/__pycache__. An installed package, or an explicit NUMBA_CACHE_DIR, is left alone.
_checkout = _Path(__file__).resolve().parents[2]
if "NUMBA_CACHE_DIR" not in _os.environ and (_checkout / "pyproject.toml").exists():
    _os.environ["NUMBA_CACHE_DIR"] = str(_checkout / ".numba_cache")

from .parameters import ParameterError, Parameters, baseline  # noqa: E402 - after the cache
from .simulate import (  # noqa: E402 - after the cache directory is set
    PeriodicPluck,
    SimulationError,
    SinglePluck,
    periodic_pluck,
    single_pluck,
)

__all__ = [
    "Parameters",
    "ParameterError",
    "PeriodicPluck",
    "SimulationError",
    "SinglePluck",
    "baseline",
    "periodic_pluck",
    "single_pluck",
]
